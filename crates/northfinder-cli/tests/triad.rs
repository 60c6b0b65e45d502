//! Triad records (columns gyro1…3, accel1…3): simulated, solved combined or by pair.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

mod common;

use common::*;

/// A triad record (columns gyro1…3, accel1…3): `simulate` writes it, `solve` combines the three
/// channels (σ ≈ the single pair's /√3: 0.2694′/√3 = 0.156′, the estimate's scatter ±5% allowed)
/// or solves one pairing with `--pair`, and refuses a bad pairing and `--pair` on a single pair.
#[test]
fn triad_records_solve_combined_or_by_pair() {
    let dir = tmp();
    let record = dir.path().join("triad.csv");
    ok(paper_cmd(
        "simulate",
        &["--set", "triad.enabled=true", "--out", p(&record)],
    ));
    assert!(lines(&record)[0].starts_with("time_s,encoder_rad,gyro1_rad_s,gyro2_rad_s"));
    let base = [
        "solve",
        p(&record),
        "--latitude-deg",
        "30",
        "--height-m",
        "50",
    ];
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--method", "optimal", "--json"]);
    let v = ok(&args).json();
    let sigma = num(&v, "azimuth_sigma_deg") * 60.0;
    assert!(
        (sigma / (0.26936 / 3f64.sqrt()) - 1.0).abs() < 0.05,
        "σ {sigma}′"
    );
    assert!(angle_diff_deg(num(&v, "azimuth_deg"), 60.0).abs() * 60.0 < 4.0 * sigma);
    assert_eq!(v["channels"], 3);
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--method", "optimal", "--json", "--pair", "2,3"]);
    let v = ok(&args).json();
    assert_eq!(v["pair"], serde_json::json!([2, 3]));
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--pair", "0,1"]);
    fails(&args, &["--pair", "1, 2 or 3"]);
    let (single, _) = paper_record(dir.path(), 1);
    let mut args = solve_paper_args(&single);
    args.extend(["--pair".into(), "1,2".into()]);
    fails(args, &["triad record"]);
}
