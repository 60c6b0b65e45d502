//! `simulate`: the record and truth files of DESIGN.md §8, and the scenario files it refuses
//! (refused by `montecarlo` alike).
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;
use std::path::Path;

mod common;

use common::*;

#[test]
fn simulate_writes_the_record_and_the_truth() {
    let dir = tmp();
    let (csv, truth) = paper_record(dir.path(), 7);
    let l = lines(&csv);
    assert_eq!(l[0], "time_s,encoder_rad,gyro_rad_s,accel_m_s2");
    assert_eq!(l.len(), 1 + 7200, "72 s at 100 Hz is 7200 samples");
    for key in [
        "azimuth_deg",
        "pitch_deg",
        "roll_deg",
        "gyro_bias_deg_h",
        "accel_bias_ug",
        "latitude_deg",
        "height_m",
        "gyro_skew_deg",
        "accel_skew_deg",
    ] {
        assert!(num(&truth, key).is_finite(), "truth `{key}`: {truth:#}");
    }
    let close = |key: &str, want: f64| {
        let got = num(&truth, key);
        assert!(
            (got - want).abs() < 1e-9,
            "truth `{key}` = {got}, want {want}"
        );
    };
    close("azimuth_deg", 60.0);
    close("pitch_deg", 1.5);
    close("roll_deg", -2.0);
    close("gyro_bias_deg_h", 0.01);
    close("accel_bias_ug", 100.0);
    close("latitude_deg", 30.0);
    close("height_m", 50.0);
    close("gyro_skew_deg", 54.7356);
    close("accel_skew_deg", 54.7356);
}

#[test]
fn simulate_without_out_writes_the_csv_to_stdout() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let r = ok(paper_cmd("simulate", &["--seed", "7"]));
    assert!(r
        .stdout
        .starts_with("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n"));
    assert_eq!(
        r.stdout,
        fs::read_to_string(&csv).unwrap(),
        "stdout differs from the --out file of the same seed"
    );
    // A different seed draws different noise.
    let other = ok(paper_cmd("simulate", &["--seed", "8"]));
    assert_ne!(other.stdout, r.stdout);
}

#[test]
fn simulate_into_a_missing_directory_says_why() {
    let dir = tmp();
    let missing = dir.path().join("no-such-dir");
    let out = missing.join("rec.csv");
    fails(
        paper_cmd("simulate", &["--out", p(&out)]),
        &["rec.csv", "No such file or directory"],
    );
    // The truth file's message must give the cause too, not only the file name.
    let truth = missing.join("truth.json");
    fails(
        paper_cmd(
            "simulate",
            &["--out", p(&dir.path().join("ok.csv")), "--truth", p(&truth)],
        ),
        &["truth.json", "No such file or directory"],
    );
}

/// `simulate` and `montecarlo --trials TRIALS` of `scenario` both fail cleanly, naming every one
/// of `needles`.
fn simulate_and_montecarlo_refuse(scenario: &Path, trials: &str, needles: &[&str]) {
    fails(["simulate", "--scenario", p(scenario)], needles);
    fails(
        ["montecarlo", "--scenario", p(scenario), "--trials", trials],
        needles,
    );
}

#[test]
fn scenario_with_an_unknown_key() {
    let dir = tmp();
    let text = paper_scenario_with("height_m = 50.0", "height_m = 50.0\naltitude_ft = 164.0");
    let scenario = write_scenario(dir.path(), "unknown.toml", &text);
    simulate_and_montecarlo_refuse(&scenario, "2", &["unknown.toml", "altitude_ft"]);
}

#[test]
fn scenario_with_an_out_of_range_value() {
    let dir = tmp();
    let text = paper_scenario_with("latitude_deg = 30.0", "latitude_deg = 95");
    let scenario = write_scenario(dir.path(), "lat95.toml", &text);
    simulate_and_montecarlo_refuse(&scenario, "2", &["lat95.toml", "latitude_deg", "95"]);
}

#[test]
fn missing_scenario_file() {
    let dir = tmp();
    let scenario = dir.path().join("no-such-scenario.toml");
    simulate_and_montecarlo_refuse(&scenario, "3", &["no-such-scenario.toml"]);
}
