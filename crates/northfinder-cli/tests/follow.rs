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

/// The methods `--follow` runs are the batch solve's: a triad record followed combines its three
/// channels and ends as the batch solve to the bit; the band-pass and the static baseline, which
/// need the whole record, are refused by name before anything is read.
#[test]
fn follow_runs_the_method_asked_for_or_refuses_it() {
    let dir = tmp();
    let record = dir.path().join("triad.csv");
    ok(paper_cmd(
        "simulate",
        &["--set", "triad.enabled=true", "--out", p(&record)],
    ));
    let options = ["--json", "--latitude-deg", "30", "--height-m", "50"];
    let mut follow = vec!["solve", p(&record), "--follow", "--idle-s", "0"];
    follow.extend(options);
    let followed = ok(&follow);
    let last: Value = serde_json::from_str(followed.stdout.lines().last().unwrap()).unwrap();
    let mut batch = vec!["solve", p(&record)];
    batch.extend(options);
    let batch = ok(batch).json();
    for key in [
        "azimuth_deg",
        "pitch_deg",
        "roll_deg",
        "azimuth_sigma_deg",
        "gyro_bias_deg_h",
        "accel_bias_ug",
    ] {
        assert_eq!(num(&last, key), num(&batch, key), "{key}");
    }
    assert_eq!(last["channels"].as_u64(), Some(3));
    for (method, why) in [
        ("paper-bandpass", "band-passes the whole record"),
        ("indexed", "fits the dwells of the whole record"),
    ] {
        let mut args = follow.clone();
        args.extend(["--method", method]);
        fails(
            &args,
            &[
                method,
                "cannot follow a record as it grows",
                why,
                "without --follow",
            ],
        );
    }
}

/// A file that shrinks while it is followed is refused, naming what happened; a last line
/// without its line feed is taken, and warned of.
#[test]
fn follow_says_so_when_the_file_is_cut() {
    let dir = tmp();
    let (record, _) = paper_record(dir.path(), 3);
    let text = fs::read_to_string(&record).unwrap();
    // The last line without its line feed.
    let cut = dir.path().join("cut.csv");
    fs::write(&cut, text.trim_end()).unwrap();
    let r = ok([
        "solve",
        p(&cut),
        "--follow",
        "--idle-s",
        "0",
        "--latitude-deg",
        "30",
        "--height-m",
        "50",
    ]);
    assert!(
        r.stderr
            .contains("warning: last line: line 7201 ends without a line feed"),
        "{}",
        r.describe()
    );
    // Truncated while followed: a writer that shrinks the file after the reader has read it.
    let shrinking = dir.path().join("shrinking.csv");
    fs::write(&shrinking, &text[..text.len() / 2]).unwrap();
    let child = std::process::Command::new(BIN)
        .args([
            "solve",
            p(&shrinking),
            "--follow",
            "--idle-s",
            "5",
            "--latitude-deg",
            "30",
        ])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(800));
    fs::write(&shrinking, &text[..1000]).unwrap();
    let out = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_ne!(out.status.code(), Some(0), "{stderr}");
    assert!(
        stderr.contains("was truncated while it was being followed"),
        "{stderr}"
    );
}
