//! `calibrate`: a campaign's manifest in, a calibration file out; `--calibration` applying it;
//! and every bad manifest or file refused by name.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

mod common;

use std::path::{Path, PathBuf};

use common::*;

/// The paper's instrument (white noise only, so fast) with a 15″ gyro azimuth-offset error (its
/// §4.3 case), at 4 headings 90° apart, each spun both ways.
fn campaign(dir: &Path) -> PathBuf {
    let mut text = std::fs::read_to_string(paper_scenario()).unwrap();
    text = text.replace("[gyro]", "[gyro]\nazimuth_offset_error_arcsec = 15.0");
    for h in [0.0, 90.0, 180.0, 270.0] {
        for r in [5.0, -5.0] {
            text += &format!("\n[[campaign.position]]\nheading_deg = {h}\nrate_deg_s = {r}\n");
        }
    }
    let scenario = write_scenario(dir, "campaign.toml", &text);
    let out = dir.join("campaign");
    ok([
        "simulate",
        "--scenario",
        p(&scenario),
        "--campaign",
        p(&out),
    ]);
    out.join("manifest.toml")
}

fn calibrate(manifest: &Path, out: &Path, extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> = [
        "calibrate",
        p(manifest),
        "--latitude-deg",
        "30",
        "--height-m",
        "50",
        "--skew-deg",
        "54.7356",
        "-o",
        p(out),
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// The file is written and read back; the JSON gives each method's parameters against the
/// simulated truth, the 15″ offset within 4σ of it (a normal error beyond 4σ has odds of 6e-5),
/// and the refusals one spin rate implies; `solve --calibration` says which file it applied.
#[test]
fn a_campaign_calibrates_and_the_calibration_applies() {
    let dir = tmp();
    let manifest = campaign(dir.path());
    let file = dir.path().join("calibration.toml");
    let v = ok(calibrate(&manifest, &file, &["--json", "--serial", "NF-7"])).json();
    let methods = v["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 3);
    let optimal = methods.iter().find(|m| m["method"] == "optimal").unwrap();
    let offset = optimal["parameters"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "gyro.azimuth_offset")
        .unwrap();
    let (value, sigma, truth) = (
        num(offset, "value"),
        num(offset, "sigma"),
        num(offset, "truth"),
    );
    assert_eq!(offset["unit"], "arcsec");
    assert!((truth - 15.0).abs() < 1e-9, "{truth}");
    assert!(
        (value - truth).abs() < 4.0 * sigma,
        "{value} ± {sigma} against {truth}"
    );
    let refused: Vec<&str> = optimal["refused"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["name"].as_str().unwrap())
        .collect();
    assert!(refused.contains(&"gyro.spin.inverse") && refused.contains(&"gyro.skew_error"));
    let text = std::fs::read_to_string(&file).unwrap();
    assert!(text.contains("serial = \"NF-7\"") && text.contains("version = 1"));
    let record = dir.path().join("campaign/position-01.csv");
    let mut args = solve_paper_args(&record);
    args.extend(["--calibration".into(), p(&file).into(), "--json".into()]);
    let solved = ok(args).json();
    assert_eq!(solved["calibration"]["file"], p(&file));
    assert_eq!(solved["calibration"]["serial"], "NF-7");
    let human = ok([
        solve_paper_args(&record),
        vec!["--calibration".into(), p(&file).into()],
    ]
    .concat());
    assert!(human.stdout.contains("calibration"), "{}", human.stdout);
    // Calibrated, its drift is the drift: no word of the scale's and skew's share.
    assert!(!human.stdout.contains("uncalibrated"), "{}", human.stdout);
}

/// Rewrites the manifest with `edit` and requires calibrate to fail naming `needles`.
fn bad_manifest(edit: impl FnOnce(String) -> String, needles: &[&str]) {
    let dir = tmp();
    let manifest = campaign(dir.path());
    let text = std::fs::read_to_string(&manifest).unwrap();
    std::fs::write(&manifest, edit(text)).unwrap();
    let out = dir.path().join("calibration.toml");
    fails(calibrate(&manifest, &out, &[]), needles);
    assert!(
        !out.exists(),
        "a calibration was written from a bad manifest"
    );
}

#[test]
fn a_missing_record_is_named_with_its_line() {
    bad_manifest(
        |t| t.replace("position-03.csv", "position-33.csv"),
        &[
            "manifest.toml line",
            "position 3",
            "position-33.csv",
            "does not exist",
        ],
    );
}

#[test]
fn a_repeated_position_is_refused() {
    bad_manifest(
        |t| t.replacen("heading_deg = 90.0", "heading_deg = 0.0", 1),
        &["position 3 repeats position 1", "must differ"],
    );
}

#[test]
fn a_record_spinning_the_other_way_is_refused() {
    bad_manifest(
        |t| t.replacen("rate_deg_s = -5.0", "rate_deg_s = 5.5", 1),
        &[
            "position 2",
            "spins at -5.0000 °/s",
            "the manifest says +5.5 °/s",
        ],
    );
}

#[test]
fn a_record_of_another_sample_rate_is_refused() {
    bad_manifest(
        |t| t.replace("sample_rate_hz = 100.0", "sample_rate_hz = 200.0"),
        &["position 1", "sampled at 100.000 Hz", "200 Hz"],
    );
}

#[test]
fn a_record_of_another_heading_is_refused() {
    bad_manifest(
        |t| t.replacen("heading_deg = 90.0", "heading_deg = 100.0", 1),
        &["position 3", "the manifest says 100°", "heading mistyped"],
    );
}

/// A calibration file that is not one, of another version, with a parameter it cannot hold,
/// or made against another skew: each a clear error naming the file.
#[test]
fn bad_calibration_files_are_refused() {
    let dir = tmp();
    let manifest = campaign(dir.path());
    let file = dir.path().join("calibration.toml");
    ok(calibrate(&manifest, &file, &[]));
    let text = std::fs::read_to_string(&file).unwrap();
    let record = dir.path().join("campaign/position-01.csv");
    let solve_with = |path: &Path, extra: &[&str]| {
        let mut args = solve_paper_args(&record);
        args.extend(["--calibration".into(), p(path).into()]);
        args.extend(extra.iter().map(|s| s.to_string()));
        args
    };
    let bad = dir.path().join("bad.toml");
    for (edited, needles) in [
        ("hello".to_string(), vec!["is not a calibration file"]),
        (
            text.replace("version = 1", "version = 2"),
            vec!["format version 2", "reads version 1"],
        ),
        (
            text.replacen("name = \"gyro.gain\"", "name = \"gyro.wobble\"", 1),
            vec!["`gyro.wobble` is not a calibration parameter"],
        ),
        (
            text.replacen("unit = \"arcsec\"", "unit = \"deg\"", 1),
            vec!["it must be in `arcsec`"],
        ),
    ] {
        std::fs::write(&bad, &edited).unwrap();
        let mut all = vec!["bad.toml"];
        all.extend(needles);
        fails(solve_with(&bad, &[]), &all);
    }
    let mut args = solve_with(&file, &[]);
    let at = args.iter().position(|a| a == "54.7356").unwrap();
    args[at] = "50".into();
    fails(args, &["nominal gyro skew of 54.7356°", "told 50.0000°"]);
    fails(
        solve_with(&file, &["--method", "paper-bandpass"]),
        &["no terms for the paper-bandpass method"],
    );
    fails(
        [
            "simulate",
            "--scenario",
            p(&paper_scenario()),
            "--calibration",
            p(&file),
        ],
        &["--calibration applies to solving"],
    );
}
