//! `montecarlo`: the JSON and table report, reproducibility, the spread against the design, the
//! per-trial file, and its refusals.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use serde_json::Value;

mod common;

use common::*;

/// The statistics of a Monte Carlo report: everything but the wall time and the thread count.
fn statistics(v: &Value) -> Value {
    let mut v = v.clone();
    let map = v.as_object_mut().unwrap();
    map.remove("wall_s");
    map.remove("threads");
    v
}

#[test]
fn montecarlo_json_contract() {
    let r = ok(paper_cmd(
        "montecarlo",
        &["--trials", "10", "--method", "paper", "--json"],
    ));
    let v = r.json();
    assert_eq!(v["trials"].as_u64(), Some(10), "{v:#}");
    assert_eq!(v["method"].as_str(), Some("paper"), "{v:#}");
    let n = 10.0;
    for key in STAT_KEYS {
        let s = &v[key];
        assert!(s.is_object(), "`{key}` is not an object: {v:#}");
        let (mean, std, rms, max_abs) = (
            num(s, "mean"),
            num(s, "std"),
            num(s, "rms"),
            num(s, "max_abs"),
        );
        for x in [mean, std, rms, max_abs] {
            assert!(x.is_finite(), "`{key}`: {s}");
        }
        assert!(std > 0.0 && rms > 0.0, "`{key}`: noise gives a spread: {s}");
        assert!(
            max_abs >= mean.abs() && max_abs >= rms * (1.0 - 1e-12),
            "`{key}`: {s}"
        );
        // rms² = mean² + (n−1)/n · std² whichever way std is normalised, up to that factor.
        let lo = mean * mean + (n - 1.0) / n * std * std;
        let hi = mean * mean + std * std;
        assert!(
            rms * rms >= lo * (1.0 - 1e-9) && rms * rms <= hi * (1.0 + 1e-9),
            "`{key}`: rms, mean and std are inconsistent: {s}"
        );
    }
    let crlb = num(&v, "azimuth_crlb_arcmin");
    assert!((crlb - 0.2694).abs() < 1e-3, "CRLB {crlb}′, want ≈ 0.2694′");
    let wall = num(&v, "wall_s");
    assert!(wall.is_finite() && wall >= 0.0, "wall_s {wall}");
}

#[test]
fn montecarlo_is_reproducible_and_seed_dependent() {
    let a = montecarlo_json(10, 5, "paper");
    let b = montecarlo_json(10, 5, "paper");
    assert_eq!(
        statistics(&a),
        statistics(&b),
        "same seed, different statistics"
    );
    let c = montecarlo_json(10, 6, "paper");
    for key in STAT_KEYS {
        assert_ne!(
            a[key], c[key],
            "`{key}`: seeds 5 and 6 give the same statistics"
        );
    }
}

#[test]
fn montecarlo_does_not_depend_on_the_thread_count() {
    let with = |threads: &str| {
        let r = run_with(
            paper_cmd("montecarlo", &["--trials", "24", "--seed", "11", "--json"]),
            |c| {
                c.env("RAYON_NUM_THREADS", threads);
            },
        );
        assert_eq!(r.code, Some(0), "{}", r.describe());
        statistics(&r.json())
    };
    assert_eq!(with("1"), with("3"));
}

#[test]
fn montecarlo_table_lists_each_trial_then_the_summary() {
    let args = paper_cmd(
        "montecarlo",
        &["--trials", "10", "--seed", "4", "--method", "paper"],
    );
    let table = ok(&args);
    let json = {
        let mut a = args.clone();
        a.push("--json".into());
        ok(a).json()
    };
    let mut trial_rows = Vec::new();
    let mut summary = Vec::new();
    for line in table.stdout.lines() {
        let tokens: Vec<&str> = line.split_whitespace().collect();
        if tokens.len() != 6 || tokens[1..].iter().any(|t| t.parse::<f64>().is_err()) {
            continue;
        }
        let values: Vec<f64> = tokens[1..].iter().map(|t| t.parse().unwrap()).collect();
        if let Ok(i) = tokens[0].parse::<u64>() {
            assert!(
                summary.is_empty(),
                "trial row after the summary:\n{}",
                table.stdout
            );
            trial_rows.push(i);
        } else {
            summary.push((tokens[0].to_owned(), values));
        }
    }
    assert_eq!(trial_rows, (1..=10).collect::<Vec<_>>(), "{}", table.stdout);
    let labels: Vec<&str> = summary.iter().map(|(l, _)| l.as_str()).collect();
    assert_eq!(labels, ["mean", "std", "RMS", "max"], "{}", table.stdout);
    // The error columns of the summary are the JSON statistics, to the printed 4 decimals.
    for ((_, values), stat) in summary.iter().zip(["mean", "std", "rms", "max_abs"]) {
        for (col, key) in STAT_KEYS[..3].iter().enumerate() {
            let want = num(&json[key], stat);
            assert!(
                (values[col] - want).abs() <= 0.5e-4 + 1e-9,
                "{stat} of {key}: table {} vs JSON {want}",
                values[col]
            );
        }
    }
}

#[test]
fn montecarlo_trial_zero_is_the_simulated_record() {
    // `simulate --help`: "the record equals Monte Carlo trial 0 of this seed".
    let dir = tmp();
    let (csv, truth) = paper_record(dir.path(), 7);
    let s = solve_paper_json(&csv);
    let mc = ok(paper_cmd(
        "montecarlo",
        &["--trials", "1", "--seed", "7", "--json"],
    ))
    .json();
    let az_err = angle_diff_deg(num(&s, "azimuth_deg"), num(&truth, "azimuth_deg")) * 60.0;
    let mc_az = num(&mc["azimuth_error_arcmin"], "mean");
    assert!(
        (mc_az - az_err).abs() < 1e-6,
        "trial 0 azimuth error {mc_az}′, simulate+solve {az_err}′"
    );
    let pitch_err = (num(&s, "pitch_deg") - num(&truth, "pitch_deg")) * 3600.0;
    let mc_pitch = num(&mc["pitch_error_arcsec"], "mean");
    assert!(
        (mc_pitch - pitch_err).abs() < 1e-6,
        "{mc_pitch} vs {pitch_err}"
    );
}

#[test]
fn montecarlo_azimuth_error_is_wrapped_near_north() {
    let dir = tmp();
    for azimuth in ["0.0", "359.99"] {
        let text = paper_scenario_with("azimuth_deg = 60.0", &format!("azimuth_deg = {azimuth}"));
        assert!(text.contains(&format!("azimuth_deg = {azimuth}")));
        let scenario = write_scenario(dir.path(), "north.toml", &text);
        let v = ok([
            "montecarlo",
            "--scenario",
            p(&scenario),
            "--trials",
            "30",
            "--json",
        ])
        .json();
        let max = num(&v["azimuth_error_arcmin"], "max_abs");
        assert!(
            max < 3.0,
            "azimuth {azimuth}: max |error| {max}′ (not wrapped?)"
        );
    }
}

#[test]
fn montecarlo_spread_matches_the_design() {
    // DESIGN.md §6: azimuth σ ≈ 0.299′ for the square wave, the CRLB 0.269′ for the sine.
    let n = 400.0;
    for (method, sigma) in [("paper", 0.299), ("sine", 0.2694)] {
        let v = montecarlo_json(400, 2024, method);
        let az = &v["azimuth_error_arcmin"];
        let std = num(az, "std");
        // The sample σ of 400 draws is within ±15% (> 4 standard errors).
        assert!(
            (std / sigma - 1.0).abs() < 0.15,
            "{method}: azimuth σ {std}′, expected ≈ {sigma}′"
        );
        let mean = num(az, "mean");
        assert!(
            mean.abs() < 4.0 * sigma / f64::sqrt(n),
            "{method}: azimuth bias {mean}′"
        );
        for key in ["pitch_error_arcsec", "roll_error_arcsec"] {
            assert!(num(&v[key], "std") < 1.0, "{method}: {key}: {}", v[key]);
        }
    }
}

#[test]
fn scenario_of_less_than_one_revolution_fails_the_montecarlo_cleanly() {
    let dir = tmp();
    let text = paper_scenario_with("duration_s = 72.0", "duration_s = 30.0");
    let scenario = write_scenario(dir.path(), "short.toml", &text);
    fails(
        ["montecarlo", "--scenario", p(&scenario), "--trials", "3"],
        &["revolution"],
    );
}

#[test]
fn zero_trials_is_refused() {
    fails(paper_cmd("montecarlo", &["--trials", "0"]), &["--trials"]);
}

/// A trial count no run can hold (each trial's solution is kept, ~250 bytes) is refused at once
/// by every command that runs trials, naming the limit: not an abort for memory, not a panic.
#[test]
fn trial_counts_beyond_the_limit_are_refused() {
    for (command, flag) in [
        ("montecarlo", "--trials"),
        ("table3", "--groups"),
        ("sweep", "--trials"),
        ("report", "--trials"),
    ] {
        for count in ["1048577", "1000000000", "18446744073709551615"] {
            let mut args = vec![flag, count];
            if command == "sweep" {
                args.extend(["--param", "gyro.white_noise_deg_h", "--values", "0.01,0.02"]);
            }
            if command == "report" {
                args.extend(["-o", "report.html"]);
            }
            fails(paper_cmd(command, &args), &[count, "at most 1048576"]);
        }
    }
}

/// `montecarlo --per-trial`: one row a trial, whose errors agree with the summary (the mean of
/// the azimuth errors column is the JSON's mean, to the CSV's printing precision).
#[test]
fn montecarlo_writes_every_trial() {
    let dir = tmp();
    let file = dir.path().join("trials.csv");
    let v = ok(paper_cmd(
        "montecarlo",
        &["--trials", "12", "--json", "--per-trial", p(&file)],
    ))
    .json();
    let rows = lines(&file);
    assert_eq!(rows.len(), 13);
    let header: Vec<&str> = rows[0].split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "azimuth_error_arcmin")
        .unwrap();
    let mean: f64 = rows[1..]
        .iter()
        .map(|r| r.split(',').nth(col).unwrap().parse::<f64>().unwrap())
        .sum::<f64>()
        / 12.0;
    let json_mean = num(&v["azimuth_error_arcmin"], "mean");
    assert!((mean - json_mean).abs() < 1e-9, "{mean} vs {json_mean}");
    assert!(header.contains(&"azimuth_sigma_arcmin"));
}

#[test]
fn montecarlo_shows_no_progress_bar_when_stderr_is_not_a_terminal() {
    // The tests capture stderr (a pipe): the bar must leave no trace there, table or JSON.
    let scenario = paper_scenario();
    for json in [false, true] {
        let mut args = vec!["montecarlo", "--scenario", p(&scenario), "--trials", "20"];
        if json {
            args.push("--json");
        }
        let r = ok(&args);
        assert!(r.stderr.is_empty(), "stderr not empty:\n{}", r.describe());
    }
    let r = ok(paper_cmd(
        "sweep",
        &[
            "--param",
            "gyro.white_noise_deg_h",
            "--values",
            "0.05",
            "--trials",
            "4",
        ],
    ));
    assert!(r.stderr.is_empty(), "stderr not empty:\n{}", r.describe());
}

/// `--window` forces the lock-ins' window in every trial, as `solve --window` does a record's:
/// on a base swaying by a tone that leaks through the rectangular window (so that `auto` tapers
/// every trial), every trial tapered, or none, and the human report says it was forced.
#[test]
fn montecarlo_window_is_forced_in_every_trial() {
    let sway = "base.motion=[{axis=\"pitch\",amplitude_arcsec=20.0,frequency_hz=0.47}]";
    let fraction = |window: &str| {
        let r = ok(paper_cmd(
            "montecarlo",
            &[
                "--trials", "12", "--window", window, "--set", sway, "--json",
            ],
        ));
        r.json()["tapered_fraction"].as_f64().unwrap()
    };
    assert_eq!(fraction("tapered"), 1.0);
    assert_eq!(fraction("rectangular"), 0.0);
    assert_eq!(fraction("auto"), 1.0);
    let r = ok(paper_cmd(
        "montecarlo",
        &["--trials", "4", "--window", "tapered"],
    ));
    assert!(
        r.stdout
            .contains("window: tapered in every trial (`--window`)"),
        "{}",
        r.stdout
    );
    fails(
        paper_cmd("montecarlo", &["--trials", "4", "--window", "hann"]),
        &["hann"],
    );
}
