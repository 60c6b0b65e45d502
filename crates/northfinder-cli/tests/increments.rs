//! Increment records (`gyro_dtheta_rad`): solved like the rate record of the same signal, and
//! the gyro column's choice.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;

use serde_json::Value;

mod common;

use common::*;

#[test]
fn increment_record_gives_the_rate_records_answer() {
    let dir = tmp();
    let (rate_csv, dtheta_csv) =
        rate_and_increment_records(dir.path(), "south", &south_scenario(true));
    assert_eq!(
        lines(&dtheta_csv)[0],
        "time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2"
    );
    let rate = solve_south_record(&rate_csv, true).json();
    let inc = solve_south_record(&dtheta_csv, true).json();
    assert_eq!(rate["gyro_column"].as_str(), Some("gyro_rad_s"), "{rate:#}");
    assert_eq!(
        inc["gyro_column"].as_str(),
        Some("gyro_dtheta_rad"),
        "{inc:#}"
    );
    // Every key of the rate record's report, and no other.
    let keys = |v: &Value| {
        let mut k: Vec<String> = v.as_object().unwrap().keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(keys(&inc), keys(&rate));

    let daz = angle_diff_deg(num(&inc, "azimuth_deg"), num(&rate, "azimuth_deg"));
    assert!(daz.abs() < 1e-5, "azimuths differ by {daz:e}°");
    assert!(
        angle_diff_deg(num(&inc, "azimuth_deg"), 300.0).abs() < 1e-5,
        "{inc:#}"
    );
    for key in ["pitch_deg", "roll_deg"] {
        let d = num(&inc, key) - num(&rate, key);
        assert!(d.abs() < 1e-5, "{key} differs by {d:e}°");
    }
    assert!(
        (num(&inc, "gyro_bias_deg_h") - 0.01).abs() < 1e-5,
        "{inc:#}"
    );
    assert!((num(&inc, "accel_bias_ug") - 100.0).abs() < 0.01, "{inc:#}");
    assert_eq!(inc["revolutions"].as_u64(), Some(3), "{inc:#}");
    // All 18500 rows were read; the solver saw one midpoint sample a row, and the 3 revolutions
    // hold as many of them as of the rate record's samples, give or take the one that the half
    // step between the two grids moves across a revolution boundary.
    assert_eq!(inc["samples_total"].as_u64(), Some(18500), "{inc:#}");
    let used = inc["samples_used"].as_u64().unwrap();
    let rate_used = rate["samples_used"].as_u64().unwrap();
    assert_eq!(rate_used, 18000, "{rate:#}");
    assert!(used.abs_diff(rate_used) <= 1, "{inc:#}");

    // The table says which column it used, and how it was read.
    let table = solve_south_record(&dtheta_csv, false);
    assert!(
        table.stdout.lines().any(|l| l.contains("gyro column")
            && l.contains("gyro_dtheta_rad")
            && l.contains("mid-interval")),
        "{}",
        table.describe()
    );
    let table = solve_south_record(&rate_csv, false);
    assert!(
        table
            .stdout
            .lines()
            .any(|l| l.contains("gyro column") && l.contains("gyro_rad_s")),
        "{}",
        table.describe()
    );
}

/// The paper's record of exactly one revolution (72 s at 5 °/s, 7200 rows), simulated with the
/// gyro reporting increments: every row's increment is used, so it solves with its one whole
/// revolution and all 7200 samples, as the rate record does (centred rates, which dropped the
/// first and the last row, left it 2 samples short of a revolution). With the same seed both
/// records carry the same noise draws, one per row, so their headings agree far inside the
/// heading's σ of 0.3′: the increments' midpoints sit half a sample from the rates' instants, and
/// the noise's effect moves with that by a small fraction.
#[test]
fn paper_increment_record_solves_with_its_one_revolution() {
    let dir = tmp();
    let (rate_csv, truth) = paper_record(dir.path(), 11);
    let text = fs::read_to_string(paper_scenario()).unwrap();
    assert!(text.contains("[gyro]\n"));
    let scenario = write_scenario(
        dir.path(),
        "paper-increments.toml",
        &text.replace("[gyro]\n", "[gyro]\noutput = \"increments\"\n"),
    );
    let dtheta_csv = dir.path().join("paper-dtheta.csv");
    ok([
        "simulate",
        "--scenario",
        p(&scenario),
        "--seed",
        "11",
        "--out",
        p(&dtheta_csv),
    ]);
    let l = lines(&dtheta_csv);
    assert_eq!(l[0], "time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2");
    assert_eq!(l.len(), 1 + 7200);

    let rate = solve_paper_json(&rate_csv);
    let inc = solve_paper_json(&dtheta_csv);
    assert_eq!(
        inc["gyro_column"].as_str(),
        Some("gyro_dtheta_rad"),
        "{inc:#}"
    );
    for v in [&rate, &inc] {
        assert_eq!(v["revolutions"].as_u64(), Some(1), "{v:#}");
        assert_eq!(v["samples_used"].as_u64(), Some(7200), "{v:#}");
        assert_eq!(v["samples_total"].as_u64(), Some(7200), "{v:#}");
    }
    let want = num(&truth, "azimuth_deg");
    let (az_rate, az_inc) = (num(&rate, "azimuth_deg"), num(&inc, "azimuth_deg"));
    assert!(
        angle_diff_deg(az_inc, want).abs() < 2.0 / 60.0,
        "azimuth {az_inc}, truth {want}"
    );
    // 2 × 10⁻⁴′ for this seed: bounded at 0.01′, a thirtieth of σ.
    let d = angle_diff_deg(az_inc, az_rate) * 60.0;
    assert!(d.abs() < 0.01, "increment vs rate azimuth differ by {d}′");
}

/// The increment conversion turns rows k − 1 and k into the solver's sample k, and checks each
/// row before: its messages must name the line of the faulty row, also for faults (a stalled
/// encoder) that the interpolated samples alone would not show.
#[test]
fn increment_record_errors_name_the_file_line() {
    let dir = tmp();
    let (_, dtheta_csv) = rate_and_increment_records(dir.path(), "south", &south_scenario(true));
    let base = lines(&dtheta_csv);
    let path = edited(dir.path(), "dtheta-back.csv", &base, |l| {
        step_encoder(l, 3001, 0.05); // the spin is clockwise: 2.9° back
    });
    solve_fails(&path, &["dtheta-back.csv", "line 3001", "turned back"]);
    // One reading 2.9° back and the next on the turn again: a read-out's glitch, put back on
    // the turn and named; the answer that of the record without it (this record's platform
    // turns steadily and its encoder is noise-free: the turn's reading is the true one).
    let path = edited(dir.path(), "dtheta-glitch.csv", &base, |l| {
        let back = field(l, 3000, 1) + 0.05;
        set_field(l, 3001, 1, &back.to_string());
    });
    let json = |r: Run| serde_json::from_str::<Value>(&r.stdout).unwrap();
    let (clean, glitch) = (
        json(solve_south_record(&dtheta_csv, true)),
        json(solve_south_record(&path, true)),
    );
    let warned = glitch["warnings"].as_array().unwrap().iter().any(|w| {
        let w = w.as_str().unwrap();
        w.contains("encoder: 1 reading(s) off the platform's turn") && w.contains("line 3001")
    });
    assert!(warned, "{glitch}");
    let moved = angle_diff_deg(num(&glitch, "azimuth_deg"), num(&clean, "azimuth_deg"));
    assert!(moved.abs() < 1e-9, "{moved}°");
    let path = edited(dir.path(), "dtheta-stall.csv", &base, |l| {
        stall_encoder(l, 501, 1001)
    });
    // The platform stood still for rows 501–1501 and turned again at line 1502.
    solve_fails(
        &path,
        &[
            "dtheta-stall.csv",
            "line 1502",
            "stood still for 10.00 s (1001 rows",
        ],
    );
    let path = edited(dir.path(), "dtheta-blank.csv", &base, |l| {
        step_encoder(l, 3001, 0.05);
        l.insert(1, String::new()); // the bad row is now on line 3002
    });
    solve_fails(&path, &["dtheta-blank.csv", "line 3002", "turned back"]);
    let path = edited(dir.path(), "dtheta-nan.csv", &base, |l| {
        set_field(l, 1234, 2, "NaN")
    });
    solve_fails(&path, &["dtheta-nan.csv", "line 1234", "gyro_dtheta_rad"]);
}

#[test]
fn record_with_both_gyro_columns_is_refused() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "both.csv", &lines(&csv), |l| {
        for (i, line) in l.iter_mut().enumerate() {
            line.push_str(if i == 0 {
                ",gyro_dtheta_rad"
            } else {
                ",0.0005"
            });
        }
    });
    let r = solve_fails(&path, &["both.csv", "gyro_rad_s", "gyro_dtheta_rad"]);
    assert!(r.stdout.is_empty(), "{}", r.describe());
}

#[test]
fn record_with_neither_gyro_column_names_both() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "neither.csv", &lines(&csv), |l| {
        drop_gyro_column(l)
    });
    solve_fails(
        &path,
        &["neither.csv", "`gyro_rad_s`", "`gyro_dtheta_rad`", "either"],
    );
}
