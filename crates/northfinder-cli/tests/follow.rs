//! `solve --follow`: a record solved as it arrives, one answer a revolution.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;
use std::process::Stdio;

use serde_json::Value;

mod common;

use common::*;

/// `solve --follow` on standard input: one JSON line per whole revolution as it completes (the
/// last one completes with the record's end), then the final answer, which equals the batch
/// solve of the same file bit for bit; each revolution's σ shrinks as 1/√revolutions (3 SE of
/// the σ estimate's ≈ 1% scatter allowed).
#[test]
fn follow_prints_each_revolution_and_ends_as_the_batch_solve() {
    let dir = tmp();
    let record = dir.path().join("three.csv");
    let truth = dir.path().join("truth.json");
    ok(paper_cmd(
        "simulate",
        &[
            "--set",
            "sampling.duration_s=216.0",
            "--out",
            p(&record),
            "--truth",
            p(&truth),
        ],
    ));
    let options = [
        "--json",
        "--latitude-deg",
        "30",
        "--height-m",
        "50",
        "--method",
        "optimal",
    ];
    let mut args = vec!["solve", "-", "--follow"];
    args.extend(options);
    let file = fs::File::open(&record).unwrap();
    let r = run_with(&args, |c| {
        c.stdin(Stdio::from(file));
    });
    assert_eq!(r.code, Some(0), "{}", r.describe());
    let objects: Vec<Value> = r
        .stdout
        .lines()
        .map(|l| serde_json::from_str(l).unwrap_or_else(|e| panic!("{l}: {e}")))
        .collect();
    assert_eq!(objects.len(), 3, "{}", r.stdout);
    let (first, second, last) = (&objects[0], &objects[1], &objects[2]);
    assert_eq!(
        (first["revolution"].as_u64(), second["revolution"].as_u64()),
        (Some(1), Some(2))
    );
    let ratio = num(second, "azimuth_sigma_deg") / num(first, "azimuth_sigma_deg");
    assert!((ratio - 0.5f64.sqrt()).abs() < 0.03, "σ ratio {ratio}");
    let mut args = vec!["solve", p(&record)];
    args.extend(options);
    let batch = ok(args).json();
    for key in [
        "azimuth_deg",
        "pitch_deg",
        "roll_deg",
        "azimuth_sigma_deg",
        "gyro_bias_deg_h",
    ] {
        assert_eq!(num(last, key), num(&batch, key), "{key}");
    }
    assert_eq!(last["revolutions"].as_u64(), Some(3));
}

/// `solve --follow` names a bad row by its line, as the batch solve does.
#[test]
fn follow_names_a_bad_row() {
    let dir = tmp();
    let (record, _) = paper_record(dir.path(), 4);
    let base = lines(&record);
    let bad = edited(dir.path(), "bad.csv", &base, |l| {
        set_field(l, 100, 2, "nan")
    });
    let mut args = solve_paper_args(&bad);
    args.extend(["--follow".into(), "--idle-s".into(), "0".into()]);
    fails(args, &["bad.csv", "line 100", "gyro_rad_s"]);
}
