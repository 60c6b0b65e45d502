//! `report`: one self-contained HTML page.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;
use std::path::Path;

mod common;

use common::*;

/// The arguments of a small, fast report of the paper scenario into `out`.
fn report_args(out: &Path) -> Vec<String> {
    paper_cmd(
        "report",
        &[
            "-o",
            p(out),
            "--trials",
            "20",
            "--sweep-trials",
            "4",
            "--seed",
            "3",
        ],
    )
}

#[test]
fn report_writes_one_self_contained_page() {
    let dir = tmp();
    let out = dir.path().join("report.html");
    ok(report_args(&out));
    let html = fs::read_to_string(&out).expect("the report is written");
    assert!(html.starts_with("<!DOCTYPE html>"), "{}", &html[..100]);
    for heading in [
        "<h1>northfinder report</h1>",
        "id=\"scenario\">Scenario</h2>",
        "id=\"budget\">Error budget",
        "id=\"montecarlo\">Monte Carlo",
        "id=\"sweep-duration\">Sweep: duration</h2>",
        "id=\"sweep-rate\">Sweep: spin rate</h2>",
        "id=\"histogram\">Azimuth errors of the paper method</h2>",
    ] {
        assert!(html.contains(heading), "no {heading:?} in the page");
    }
    assert!(html.matches("<svg").count() >= 3, "fewer than 3 SVGs");
    // The scenario in data-sheet units, the version, the seed; nothing fetched from anywhere.
    for needle in [
        "white noise, 1σ per sample",
        "°/h",
        "µg",
        "gyro.white_noise_deg_h",
        "total σ",
        "optimal",
        env!("CARGO_PKG_VERSION"),
        "seed",
    ] {
        assert!(html.contains(needle), "no {needle:?} in the page");
    }
    let without_ns = html.replace("xmlns=\"http://www.w3.org/2000/svg\"", "");
    for banned in ["http://", "https://", "<script", "<link", "@import", "url("] {
        assert!(
            !without_ns.contains(banned),
            "the page holds {banned:?}: it must be self-contained"
        );
    }
}

#[test]
fn report_is_reproducible() {
    let dir = tmp();
    let (a, b) = (dir.path().join("a.html"), dir.path().join("b.html"));
    ok(report_args(&a));
    ok(report_args(&b));
    let (a, b) = (fs::read(&a).unwrap(), fs::read(&b).unwrap());
    assert!(a == b, "the same inputs gave different pages");
}

#[test]
fn report_refuses_a_bad_scenario_and_an_unwritable_output() {
    let dir = tmp();
    let missing = dir.path().join("missing.toml");
    let out = dir.path().join("report.html");
    let mut args = report_args(&out);
    args[2] = p(&missing).to_owned();
    fails(&args, &["missing.toml"]);
    assert!(!out.exists(), "a failed report left a file");

    let bad = dir.path().join("bad.toml");
    fs::write(&bad, "[site]\nlatitude_deg = 95.0\n").unwrap();
    args[2] = p(&bad).to_owned();
    fails(&args, &["bad.toml"]);

    let nowhere = dir.path().join("no-such-dir").join("report.html");
    fails(report_args(&nowhere), &["no-such-dir", "report.html"]);
    fails(
        report_args(dir.path()),
        &["cannot write report", "directory"],
    );
}

#[test]
fn report_names_the_sweep_point_it_cannot_solve() {
    let dir = tmp();
    let out = dir.path().join("report.html");
    // Long enough for the band-pass on the scenario itself, not at the sweep's one revolution:
    // that point is refused, named on the page, and the rest of the page is made.
    let mut args = report_args(&out);
    args[6] = "2".into(); // --trials
    args[8] = "1".into(); // --sweep-trials
    args.extend(
        [
            "--method",
            "paper-bandpass",
            "--set",
            "sampling.duration_s=720.0",
        ]
        .map(String::from),
    );
    ok(&args);
    let html = std::fs::read_to_string(&out).unwrap();
    assert!(
        html.contains("refused: Monte Carlo trial 0"),
        "no refusal on the page"
    );
    assert!(
        html.contains("at least one whole revolution"),
        "no reason on the page"
    );
}
