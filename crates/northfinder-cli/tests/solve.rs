//! `solve`: the JSON and table contract of DESIGN.md §8, noise-free and independent-vector
//! accuracy, the record's layouts it accepts, and the options it refuses.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;
use std::path::Path;

use serde_json::Value;

mod common;

use common::*;

#[test]
fn solve_json_contract_on_the_paper_record() {
    let dir = tmp();
    let (csv, truth) = paper_record(dir.path(), 7);
    let s = solve_paper_json(&csv);
    for key in REQUIRED_SOLVE_KEYS {
        assert!(s.get(key).is_some(), "no `{key}` in {s:#}");
    }
    for key in &REQUIRED_SOLVE_KEYS[..5] {
        assert!(num(&s, key).is_finite(), "`{key}` not finite: {s:#}");
    }
    assert_eq!(s["revolutions"].as_u64(), Some(1), "{s:#}");
    assert_eq!(s["samples_used"].as_u64(), Some(7200), "{s:#}");
    // The default method and its window on a still base (its choice, here the rectangular one
    // at the bound).
    assert_eq!(s["method"].as_str(), Some("optimal"), "{s:#}");
    assert!(
        matches!(s["window"].as_str(), Some("rectangular" | "tapered")),
        "{s:#}"
    );

    let az = num(&s, "azimuth_deg");
    assert!((0.0..360.0).contains(&az), "azimuth {az} outside [0, 360)");
    let daz = angle_diff_deg(az, num(&truth, "azimuth_deg"));
    assert!(
        daz.abs() < 2.0 * ARCMIN_DEG,
        "azimuth error {:.4}′ beyond 2′ (σ ≈ 0.3′)",
        daz / ARCMIN_DEG
    );
    for key in ["pitch_deg", "roll_deg"] {
        let d = num(&s, key) - num(&truth, key);
        assert!(
            d.abs() < 5.0 * ARCSEC_DEG,
            "{key} error {:.3}″ beyond 5″",
            d / ARCSEC_DEG
        );
    }
    // The drifts: σ ≈ 0.0007 °/h and 0.17 µg (Monte Carlo of the paper scenario).
    let dg = num(&s, "gyro_bias_deg_h") - num(&truth, "gyro_bias_deg_h");
    assert!(dg.abs() < 0.005, "gyro drift error {dg} °/h");
    let da = num(&s, "accel_bias_ug") - num(&truth, "accel_bias_ug");
    assert!(da.abs() < 2.0, "accel bias error {da} µg");
}

#[test]
fn solve_table_agrees_with_json() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let json = solve_paper_json(&csv);
    let table = ok(solve_paper_args(&csv));
    let az_line = table
        .stdout
        .lines()
        .find(|l| l.trim_start().starts_with("azimuth"))
        .unwrap_or_else(|| panic!("no azimuth line:\n{}", table.describe()));
    let printed: f64 = az_line.split_whitespace().nth(1).unwrap().parse().unwrap();
    assert!(
        (printed - num(&json, "azimuth_deg")).abs() < 6e-5,
        "table azimuth {printed} vs JSON {}",
        num(&json, "azimuth_deg")
    );
    assert!(
        table.stdout.contains("1 whole revolution"),
        "{}",
        table.describe()
    );
    // Uncalibrated, the drift's share of the gyro's scale and skew errors at this spin, by
    // hand: the gyro reads cos β·ω, ω = 5 °/s = 18 000 °/h, β = 54.7356°: a ppm of scale is
    // 18 000·cos β·10⁻⁶ = 0.010392 °/h, an arcsecond of skew 18 000·sin β·4.8481·10⁻⁶ =
    // 0.071255 °/h.
    assert!(
        table.stdout.contains(
            "  uncalibrated drift + 0.0104 °/h a ppm of gyro scale error, 0.0713 °/h an \
             arcsecond of skew error (`northfinder calibrate`)"
        ),
        "{}",
        table.describe()
    );
}

/// Simulates the south scenario into `dir` and solves it.
fn solve_south(dir: &Path, wrapped: bool) -> Value {
    let scenario = write_scenario(
        dir,
        &format!("south-{wrapped}.toml"),
        &south_scenario(wrapped),
    );
    let csv = dir.join(format!("south-{wrapped}.csv"));
    simulate_to(&scenario, &csv);
    assert_eq!(lines(&csv).len(), 1 + 18500);
    solve_south_record(&csv, true).json()
}

#[test]
fn noise_free_south_clockwise_three_revolutions() {
    let dir = tmp();
    let s = solve_south(dir.path(), true);
    let az = num(&s, "azimuth_deg");
    assert!(
        angle_diff_deg(az, 300.0).abs() < 1e-6,
        "azimuth {az}, want 300 within 1e-6°"
    );
    assert_eq!(s["revolutions"].as_u64(), Some(3), "{s:#}");
    // 60 s a revolution at 6 °/s and 100 Hz.
    assert_eq!(s["samples_used"].as_u64(), Some(18000), "{s:#}");
    assert!((num(&s, "pitch_deg") + 4.0).abs() < 1e-6, "{s:#}");
    assert!((num(&s, "roll_deg") - 3.0).abs() < 1e-6, "{s:#}");
    assert!((num(&s, "gyro_bias_deg_h") - 0.01).abs() < 1e-5, "{s:#}");
    assert!((num(&s, "accel_bias_ug") - 100.0).abs() < 0.01, "{s:#}");
}

#[test]
fn unwrapped_encoder_gives_the_same_answer() {
    let dir = tmp();
    let wrapped = solve_south(dir.path(), true);
    let unwrapped = solve_south(dir.path(), false);
    for key in ["azimuth_deg", "pitch_deg", "roll_deg"] {
        let d = angle_diff_deg(num(&wrapped, key), num(&unwrapped, key));
        assert!(d.abs() < 1e-8, "{key}: {wrapped:#} vs {unwrapped:#}");
    }
    assert_eq!(wrapped["revolutions"], unwrapped["revolutions"]);
    assert_eq!(wrapped["samples_used"], unwrapped["samples_used"]);
}

/// The records of `vectors/` against the answers of an independent implementation.
#[test]
fn solve_agrees_with_the_independent_vectors() {
    let dir = root().join("vectors");
    let text = fs::read_to_string(dir.join("vectors.json")).expect("vectors/vectors.json");
    let vectors: Value = serde_json::from_str(&text).unwrap();
    for v in vectors.as_array().unwrap() {
        let record = dir.join(v["record"].as_str().unwrap());
        let noisy = num(&v["noise"], "gyro_white_deg_h_per_sample") > 0.0;
        for method in ["paper", "sine"] {
            let s = ok([
                "solve",
                p(&record),
                "--latitude-deg",
                &num(&v["site"], "latitude_deg").to_string(),
                "--height-m",
                &num(&v["site"], "height_m").to_string(),
                "--method",
                method,
                "--json",
            ])
            .json();
            let want = &v["expected"][method];
            let what = format!("{} ({method})", record.display());
            assert_eq!(s["method"].as_str(), Some(method), "{what}");
            assert_eq!(s["revolutions"], want["revolutions"], "{what}: {s:#}");
            // Noisy: a correct implementation agrees to ≈ 0.001′ (README); noise-free: exact.
            let (az_tol, tilt_tol) = if noisy {
                (0.01 * ARCMIN_DEG, 0.01 * ARCSEC_DEG)
            } else {
                (0.001 * ARCSEC_DEG, 0.01 * ARCSEC_DEG)
            };
            let daz = angle_diff_deg(num(&s, "azimuth_deg"), num(want, "azimuth_deg"));
            assert!(
                daz.abs() < az_tol,
                "{what}: azimuth {} vs independent {} ({:.5}′)",
                num(&s, "azimuth_deg"),
                num(want, "azimuth_deg"),
                daz / ARCMIN_DEG
            );
            for key in ["pitch_deg", "roll_deg"] {
                let d = num(&s, key) - num(want, key);
                assert!(
                    d.abs() < tilt_tol,
                    "{what}: {key} differs by {:.5}″",
                    d / ARCSEC_DEG
                );
            }
            let dg = num(&s, "gyro_bias_deg_h") - num(want, "gyro_bias_deg_h");
            assert!(dg.abs() < 1e-4, "{what}: gyro drift differs by {dg} °/h");
            let da = num(&s, "accel_bias_ug") - num(want, "accel_bias_ug");
            assert!(da.abs() < 0.01, "{what}: accel bias differs by {da} µg");
        }
    }
}

#[test]
fn columns_in_another_order_with_an_extra_column_give_the_same_answer() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let original = solve_paper_json(&csv);
    let path = edited(dir.path(), "reordered.csv", &lines(&csv), |l| {
        for (i, line) in l.iter_mut().enumerate() {
            let f: Vec<&str> = line.split(',').collect();
            let note = if i == 0 {
                "note".to_owned()
            } else {
                format!("row{i}")
            };
            // accel, note, encoder, time, gyro
            *line = [f[3], &note, f[1], f[0], f[2]].join(",");
        }
    });
    assert!(lines(&path)[0].starts_with("accel_m_s2,note,encoder_rad"));
    assert_eq!(solve_paper_json(&path), original);
}

#[test]
fn crlf_line_endings_and_a_byte_order_mark_give_the_same_answer() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let original = solve_paper_json(&csv);
    let path = dir.path().join("windows.csv");
    let text = format!("\u{feff}{}", lines(&csv).join("\r\n") + "\r\n");
    fs::write(&path, text).unwrap();
    assert_eq!(solve_paper_json(&path), original);
}

/// The human table shows the azimuth in [0°, 360°) (DESIGN.md §2) — rounding for display must
/// not print 360°.
#[test]
fn table_never_prints_an_azimuth_of_360() {
    let dir = tmp();
    let scenario = write_scenario(
        dir.path(),
        "almost-north.toml",
        &south_scenario(true).replace("azimuth_deg = 300.0", "azimuth_deg = 359.99999"),
    );
    let csv = dir.path().join("almost-north.csv");
    simulate_to(&scenario, &csv);
    let r = solve_south_record(&csv, false);
    let line = r
        .stdout
        .lines()
        .find(|l| l.trim_start().starts_with("azimuth"))
        .unwrap();
    assert!(!line.contains("360"), "azimuth shown as 360°: {line}");
}

/// `solve --json` reports a σ with every answer, and `--method optimal` solves: on the paper
/// record (white noise) the σ is the noise beside the rotation frequency, 12 degrees of freedom,
/// times the coverage factor 1.1157: (σ/(1.1157 × the bound's 0.2694′))² is χ²₁₂/12, inside
/// [3.074, 28.30]/12 (its 0.5% and 99.5% points) but for 1% of seeds; and the optimal heading is
/// within 4σ of the truth.
#[test]
fn solve_reports_its_sigma() {
    let dir = tmp();
    let (record, truth) = paper_record(dir.path(), 3);
    let mut args = solve_paper_args(&record);
    args.extend(["--json".into(), "--method".into(), "optimal".into()]);
    let v = ok(args).json();
    let sigma = num(&v, "azimuth_sigma_deg") * 60.0;
    let scaled = (sigma / (1.115_674 * 0.26936)).powi(2) * 12.0;
    assert!(
        (3.074..28.30).contains(&scaled),
        "σ {sigma}′: χ²₁₂ {scaled}"
    );
    assert!(num(&v, "pitch_sigma_deg") > 0.0 && num(&v, "roll_sigma_deg") > 0.0);
    let err = angle_diff_deg(num(&v, "azimuth_deg"), num(&truth, "azimuth_deg")) * 60.0;
    assert!(err.abs() < 4.0 * sigma, "error {err}′");
    assert_eq!(v["method"], "optimal");
}

#[test]
fn latitude_too_close_to_a_pole_is_refused() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    for lat in ["89.5", "-89.5"] {
        fails(
            ["solve", p(&csv), "--latitude-deg", lat],
            &["latitude", lat],
        );
    }
    for lat in ["nan", "inf"] {
        fails(["solve", p(&csv), "--latitude-deg", lat], &["latitude"]);
    }
    // 89° itself is still accepted as a latitude: this 30° record is then refused for what it
    // shows, 50× the horizontal Earth rate 89° implies, not for the latitude.
    fails(
        ["solve", p(&csv), "--latitude-deg", "89", "--json"],
        &["Earth rate", "latitude 89.000°"],
    );
    let sim = write_scenario(
        dir.path(),
        "north.toml",
        &std::fs::read_to_string(paper_scenario())
            .unwrap()
            .replace("latitude_deg = 30.0", "latitude_deg = 89.0"),
    );
    let north = dir.path().join("north.csv");
    simulate_to(&sim, &north);
    ok(["solve", p(&north), "--latitude-deg", "89", "--json"]);
}

#[test]
fn skew_out_of_range_is_refused() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    for skew in ["0", "95", "nan"] {
        fails(
            ["solve", p(&csv), "--latitude-deg", "30", "--skew-deg", skew],
            &["skew"],
        );
    }
}

/// `--height-m` sets the normal gravity, hence pitch and roll, hence (through tan φ) the
/// azimuth; the scenario files accept −1000…20 000 m. `solve` must not take a NaN, an infinity
/// or a height far off the Earth and answer (or fail with a message about something else).
#[test]
fn solve_refuses_a_non_physical_height() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let mut wrong = Vec::new();
    for h in ["nan", "inf", "1e7"] {
        let r = run([
            "solve",
            p(&csv),
            "--latitude-deg",
            "30",
            "--height-m",
            h,
            "--json",
        ]);
        if r.code == Some(0) || !r.stderr.contains("height") || r.stderr.contains("panicked") {
            wrong.push(r.describe());
        }
    }
    assert!(
        wrong.is_empty(),
        "accepted a non-physical --height-m, or refused it without naming it:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn solve_without_latitude_is_a_usage_error() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let r = run(["solve", p(&csv)]);
    assert_eq!(r.code, Some(2), "{}", r.describe());
    assert!(r.stderr.contains("--latitude-deg"), "{}", r.describe());
    assert!(!r.stderr.contains("panicked"), "{}", r.describe());
}
