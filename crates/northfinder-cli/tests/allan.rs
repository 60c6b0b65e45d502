//! `allan`: the Allan deviation of a static log and its noise terms.
//!
//! Every test runs the real binary in a fresh temporary directory.

mod common;

use common::*;

/// A reading against its truth, at one fixed seed: a 95% interval misses 5% of the time by
/// design (its coverage is `bench/allan.sh`'s and `sim/tests/allan.rs`'s to measure), so the
/// test asks for 4 of its standard errors, σ ≈ (hi − lo)/(2 × 1.96) (a two-sided normal tail
/// of 6·10⁻⁵), and an interval narrower than `widest` (hi/lo) to be worth having.
fn within_four_sigma(t: &serde_json::Value, truth: f64, widest: f64) {
    let (lo, hi, value) = (num(t, "lo"), num(t, "hi"), num(t, "value"));
    let sigma = (hi - lo) / (2.0 * 1.96);
    assert!(
        (value - truth).abs() <= 4.0 * sigma,
        "{truth} more than 4σ from {t}"
    );
    assert!(
        hi / lo < widest,
        "an interval too wide to tell anything: {t}"
    );
}

/// A static record of the navigation-grade instrument (the platform held at one index position
/// for the whole record): `seconds` long, seed 7.
fn static_record(dir: &std::path::Path, seconds: u32) -> std::path::PathBuf {
    let out = dir.join("static.csv");
    ok([
        "simulate",
        "--scenario",
        p(&root().join("scenarios/navigation-grade.toml")),
        "--seed",
        "7",
        "--set",
        &format!("sampling.duration_s={seconds}"),
        "--set",
        "platform.index={positions=2,dwell_s=1e6,move_s=1}",
        "--out",
        p(&out),
    ]);
    out
}

/// One hour of the navigation-grade instrument standing still: the accelerometer's
/// velocity random walk (5 µg/√Hz) and bias-instability floor (7 µg) are read within 4σ of the
/// scenario's values ([`within_four_sigma`]); the gyro's counter of 1.6″ pulses is found from its
/// lattice, exactly, and warned of; the curve is in µg and °/h with ν on each point; the
/// scenario keys, the CSV and the plot are written.
#[test]
fn a_static_hour_gives_the_scenarios_terms() {
    let dir = tmp();
    let log = static_record(dir.path(), 3600);
    let toml = dir.path().join("fitted.toml");
    let csv = dir.path().join("adev.csv");
    let svg = dir.path().join("adev.svg");
    let r = ok([
        "allan",
        p(&log),
        "--json",
        "--scenario-out",
        p(&toml),
        "--csv",
        p(&csv),
        "--plot",
        p(&svg),
    ]);
    let v = r.json();
    assert_eq!(v["rows"], 360_000);
    assert!((num(&v, "dt_s") - 0.01).abs() < 1e-12);
    let columns = v["columns"].as_array().unwrap();
    assert_eq!(columns.len(), 2, "{v}");
    let accel = &columns[1];
    assert_eq!(accel["column"], "accel_m_s2");
    assert_eq!(accel["unit"], "µg");
    let holds = |t: &serde_json::Value, truth: f64, widest: f64| {
        let (lo, hi) = (num(t, "lo"), num(t, "hi"));
        assert!(lo <= truth && truth <= hi, "{truth} not in {t}");
        assert!(
            hi / lo < widest,
            "an interval too wide to tell anything: {t}"
        );
    };
    holds(&accel["terms"]["velocity_random_walk_ug_rt_hz"], 5.0, 1.05);
    holds(&accel["terms"]["bias_instability_ug"], 7.0, 1.5);
    assert!(accel["terms"]["rate_ramp_ug_s"].is_null());
    let gyro = &columns[0];
    assert_eq!(gyro["unit"], "°/h");
    let pulse = &gyro["terms"]["pulse_arcsec"];
    assert!((num(pulse, "value") - 1.6).abs() < 1e-9, "{pulse}");
    assert_eq!(pulse["from"], "lattice");
    // An hour is too short to see the gyro's ARW above its pulses' rounding; if it is
    // seen, its interval holds 0.002 °/√h.
    let arw = &gyro["terms"]["angle_random_walk_deg_rt_h"];
    if !arw.is_null() {
        holds(arw, 0.002, 3.0);
    }
    let warnings = v["warnings"].as_array().unwrap();
    assert!(
        warnings
            .iter()
            .any(|w| w.as_str().unwrap().contains("counts pulses of 1.6000″")),
        "{v}"
    );
    // The curve: τ from dt up to a third of the record, ν decreasing, intervals about it.
    let adev = accel["adev"].as_array().unwrap();
    assert!((num(&adev[0], "tau_s") - 0.01).abs() < 1e-12);
    assert!(num(adev.last().unwrap(), "tau_s") <= 1200.0);
    for a in adev {
        assert!(num(a, "lo") < num(a, "adev") && num(a, "adev") < num(a, "hi"));
    }
    // At τ = dt the accelerometer's deviation is its white noise, 5 µg·√s/√0.01 s = 50 µg.
    assert!(
        (num(&adev[0], "adev") / 50.0 - 1.0).abs() < 0.02,
        "{}",
        adev[0]
    );
    let written = std::fs::read_to_string(&toml).unwrap();
    let parsed: toml::Table = written.parse().expect("the scenario keys are TOML");
    let vrw = parsed["accelerometer"]["velocity_random_walk_ug_rt_hz"]
        .as_float()
        .unwrap();
    assert!((vrw - num(&accel["terms"]["velocity_random_walk_ug_rt_hz"], "value")).abs() < 1e-5);
    assert!((parsed["gyro"]["pulse_arcsec"].as_float().unwrap() - 1.6).abs() < 1e-6);
    let rows = lines(&csv);
    assert_eq!(rows[0], "column,tau_s,adev,lo,hi,edf,unit");
    assert_eq!(rows.len(), 1 + 2 * adev.len());
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert!(picture.contains("<svg") && picture.contains("velocity_random_walk_ug_rt_hz"));
}

/// Bad logs: each refused with its line and what to do, never a curve.
#[test]
fn bad_logs_are_refused_by_line() {
    let dir = tmp();
    let write = |name: &str, text: &str| {
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        path
    };
    let rows = |f: &dyn Fn(usize) -> f64| -> String {
        (0..100)
            .map(|k| format!("{},{:e}\n", f(k), 1e-5 * ((k * 7) % 5) as f64))
            .collect()
    };
    let gap = write(
        "gap.csv",
        &format!(
            "time_s,gyro_rad_s\n{}",
            rows(&|k| if k < 50 {
                k as f64 * 0.01
            } else {
                2.0 + k as f64 * 0.01
            })
        ),
    );
    fails(
        ["allan", p(&gap)],
        &["gap.csv", "line 52", "a gap of 2", "split it"],
    );
    let irregular = write(
        "irregular.csv",
        &format!(
            "time_s,gyro_rad_s\n{}",
            rows(&|k| k as f64 * 0.01 + if k == 30 { 0.004 } else { 0.0 })
        ),
    );
    fails(
        ["allan", p(&irregular)],
        &["line 32", "not regularly sampled"],
    );
    let short = write("short.csv", "time_s,gyro_rad_s\n0,1\n0.01,1\n");
    fails(["allan", p(&short)], &["too short", "2 rows"]);
    let text = write("text.csv", "time_s,gyro_rad_s\n0,1\n0.01,x\n0.02,1\n");
    fails(["allan", p(&text)], &["line 3", "`gyro_rad_s`", "`x`"]);
    let unit = write("unit.csv", "time_s,gyro_deg_h\n0,1\n0.01,1\n0.02,1\n");
    fails(["allan", p(&unit)], &["no sensor column", "gyro_deg_h"]);
    let good = write(
        "good.csv",
        &format!("time_s,gyro_rad_s\n{}", rows(&|k| k as f64 * 0.01)),
    );
    fails(
        ["allan", p(&good), "--column", "accel_m_s2"],
        &["no column `accel_m_s2`"],
    );
    fails(
        ["allan", p(&dir.path().join("missing.csv"))],
        &["cannot open log", "missing.csv"],
    );
    ok(["allan", p(&good)]);
}

/// A spinning record: its fitted signal (1× and 2× the rotation, the gyro's platform rate as
/// the encoder measures it) removed, the residual is the sensors' white noise, the paper
/// scenario's 0.05 °/h and 20 µg a sample at 100 Hz: ARW 0.05 °/h·√0.01 s = 0.005 °/h·√s =
/// 8.33e-5 °/√h, VRW 20 µg·√0.01 s = 2 µg/√Hz, each within 4σ ([`within_four_sigma`]).
#[test]
fn a_spinning_record_gives_its_sensors_noise() {
    let dir = tmp();
    let (record, _) = paper_record(dir.path(), 3);
    let r = ok(["allan", p(&record), "--json"]);
    let v = r.json();
    assert!(
        v["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("a spinning record")),
        "{v}"
    );
    let columns = v["columns"].as_array().unwrap();
    let term = |c: usize, key: &str| columns[c]["terms"][key].clone();
    for (c, key, truth) in [
        (0, "angle_random_walk_deg_rt_h", 0.005 / 60.0),
        (1, "velocity_random_walk_ug_rt_hz", 2.0),
    ] {
        within_four_sigma(&term(c, key), truth, 1.2);
    }
    // From standard input it cannot be read twice: refused, saying so.
    let r = run_with(["allan", "-"], |cmd| {
        cmd.stdin(std::fs::File::open(&record).unwrap());
    });
    assert_clean_failure(&r, &["spinning record", "give it as a file"]);
}
