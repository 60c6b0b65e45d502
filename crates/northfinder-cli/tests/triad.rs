//! Triad records (columns gyro1…3, accel1…3): simulated, solved combined or by pair.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

mod common;

use common::*;

/// A triad record (columns gyro1…3, accel1…3): `simulate` writes it, `solve` combines the three
/// channels (σ ≈ the single pair's /√3: each channel's σ is its noise beside the rotation
/// frequency, 12 degrees of freedom, times 1.1157, so (σ·√3/(1.1157 × 0.2694′))²·36 is χ²₃₆,
/// inside its 0.5% and 99.5% points [17.89, 61.58] but for 1% of seeds) or solves one pairing
/// with `--pair`, and refuses a bad pairing and `--pair` on a single pair.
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
    let scaled = (sigma * 3f64.sqrt() / (1.115_674 * 0.26936)).powi(2) * 36.0;
    assert!(
        (17.89..61.58).contains(&scaled),
        "σ {sigma}′: χ²₃₆ {scaled}"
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
