//! Integration tests of the `northfinder` binary: the data contracts of DESIGN.md §8, noise-free
//! and independent-vector accuracy, the Monte Carlo report, and the handling of bad input.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;
use tempfile::TempDir;

const BIN: &str = env!("CARGO_BIN_EXE_northfinder");
const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// One arcminute and one arcsecond, in degrees.
const ARCMIN_DEG: f64 = 1.0 / 60.0;
const ARCSEC_DEG: f64 = 1.0 / 3600.0;

fn root() -> PathBuf {
    PathBuf::from(ROOT)
}

fn paper_scenario() -> PathBuf {
    root().join("scenarios/paper.toml")
}

fn tmp() -> TempDir {
    tempfile::Builder::new()
        .prefix("northfinder-cli-test-")
        .tempdir()
        .expect("create a temporary directory")
}

/// What one run of the binary gave.
#[derive(Debug)]
struct Run {
    args: String,
    code: Option<i32>,
    stdout: String,
    stderr: String,
}

impl Run {
    fn describe(&self) -> String {
        format!(
            "northfinder {}\nexit code {:?}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            self.args, self.code, self.stdout, self.stderr
        )
    }

    fn json(&self) -> Value {
        serde_json::from_str(&self.stdout)
            .unwrap_or_else(|e| panic!("stdout is not one JSON object ({e}):\n{}", self.describe()))
    }
}

fn run_with<I, S>(args: I, configure: impl FnOnce(&mut Command)) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let args: Vec<_> = args.into_iter().map(|a| a.as_ref().to_owned()).collect();
    let mut cmd = Command::new(BIN);
    cmd.args(&args).stdin(Stdio::null());
    configure(&mut cmd);
    let out = cmd.output().expect("run the northfinder binary");
    Run {
        args: args
            .iter()
            .map(|a| a.to_string_lossy().into_owned())
            .collect::<Vec<_>>()
            .join(" "),
        code: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

fn run<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    run_with(args, |_| {})
}

/// Runs and requires success.
fn ok<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let r = run(args);
    assert_eq!(r.code, Some(0), "expected success:\n{}", r.describe());
    r
}

/// Runs and requires a clean failure: non-zero exit, no panic, a message on stderr that contains
/// every one of `needles`. Returns the run.
fn fails<I, S>(args: I, needles: &[&str]) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let r = run(args);
    assert_clean_failure(&r, needles);
    r
}

fn assert_clean_failure(r: &Run, needles: &[&str]) {
    assert!(
        r.code.is_some_and(|c| c != 0),
        "expected a non-zero exit:\n{}",
        r.describe()
    );
    assert!(
        !r.stderr.contains("panicked"),
        "the binary panicked:\n{}",
        r.describe()
    );
    assert_ne!(
        r.code,
        Some(101),
        "exit code 101 is a panic:\n{}",
        r.describe()
    );
    assert!(
        !r.stderr.trim().is_empty(),
        "no message on stderr:\n{}",
        r.describe()
    );
    for needle in needles {
        assert!(
            r.stderr.contains(needle),
            "stderr does not mention {needle:?}:\n{}",
            r.describe()
        );
    }
}

fn p(path: &Path) -> &str {
    path.to_str().expect("UTF-8 temporary path")
}

/// Simulates the paper scenario with `seed` into `dir`: returns the record and the truth.
fn paper_record(dir: &Path, seed: u64) -> (PathBuf, Value) {
    let csv = dir.join("rec.csv");
    let truth = dir.join("truth.json");
    ok([
        "simulate",
        "--scenario",
        p(&paper_scenario()),
        "--seed",
        &seed.to_string(),
        "--out",
        p(&csv),
        "--truth",
        p(&truth),
    ]);
    let truth: Value =
        serde_json::from_str(&fs::read_to_string(&truth).expect("read the truth file"))
            .expect("the truth file is JSON");
    (csv, truth)
}

/// `solve RECORD` with the paper site and skew.
fn solve_paper_args(record: &Path) -> Vec<String> {
    [
        "solve",
        p(record),
        "--latitude-deg",
        "30",
        "--height-m",
        "50",
        "--skew-deg",
        "54.7356",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
}

fn solve_paper_json(record: &Path) -> Value {
    let mut args = solve_paper_args(record);
    args.push("--json".into());
    ok(args).json()
}

fn num(v: &Value, key: &str) -> f64 {
    v.get(key)
        .unwrap_or_else(|| panic!("no key `{key}` in {v:#}"))
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {v:#}"))
}

/// a − b in degrees, wrapped to (−180, 180].
fn angle_diff_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

fn lines(path: &Path) -> Vec<String> {
    fs::read_to_string(path)
        .expect("read a record")
        .lines()
        .map(str::to_owned)
        .collect()
}

fn write_lines(path: &Path, lines: &[String]) {
    let mut text = lines.join("\n");
    text.push('\n');
    fs::write(path, text).expect("write a record");
}

/// Writes `lines` of the record with `edit` applied, into `dir/name`.
fn edited(dir: &Path, name: &str, base: &[String], edit: impl FnOnce(&mut Vec<String>)) -> PathBuf {
    let mut l = base.to_vec();
    edit(&mut l);
    let path = dir.join(name);
    write_lines(&path, &l);
    path
}

/// Replaces field `col` (0-based) of 1-based file line `line`.
fn set_field(lines: &mut [String], line: usize, col: usize, value: &str) {
    let mut fields: Vec<String> = lines[line - 1].split(',').map(str::to_owned).collect();
    fields[col] = value.to_owned();
    lines[line - 1] = fields.join(",");
}

fn field(lines: &[String], line: usize, col: usize) -> f64 {
    lines[line - 1]
        .split(',')
        .nth(col)
        .unwrap()
        .parse()
        .unwrap()
}

const REQUIRED_SOLVE_KEYS: [&str; 8] = [
    "azimuth_deg",
    "pitch_deg",
    "roll_deg",
    "gyro_bias_deg_h",
    "accel_bias_ug",
    "revolutions",
    "samples_used",
    "method",
];

const STAT_KEYS: [&str; 5] = [
    "azimuth_error_arcmin",
    "pitch_error_arcsec",
    "roll_error_arcsec",
    "gyro_bias_error_deg_h",
    "accel_bias_error_ug",
];

// ---------------------------------------------------------------------------------------------
// 1. Contracts: simulate and solve (DESIGN.md §8)
// ---------------------------------------------------------------------------------------------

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
    let r = ok([
        "simulate",
        "--scenario",
        p(&paper_scenario()),
        "--seed",
        "7",
    ]);
    assert!(r
        .stdout
        .starts_with("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n"));
    assert_eq!(
        r.stdout,
        fs::read_to_string(&csv).unwrap(),
        "stdout differs from the --out file of the same seed"
    );
    // A different seed draws different noise.
    let other = ok([
        "simulate",
        "--scenario",
        p(&paper_scenario()),
        "--seed",
        "8",
    ]);
    assert_ne!(other.stdout, r.stdout);
}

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
    assert_eq!(s["method"].as_str(), Some("paper"), "{s:#}");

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
}

// ---------------------------------------------------------------------------------------------
// 2. Noise-free accuracy, and the independent vectors
// ---------------------------------------------------------------------------------------------

/// A noise-free scenario in the southern hemisphere, spinning clockwise, 3 revolutions and a bit.
fn south_scenario(wrapped: bool) -> String {
    format!(
        "\
[site]
latitude_deg = -42.5
height_m = 0.0

[vehicle]
azimuth_deg = 300.0
pitch_deg = -4.0
roll_deg = 3.0

[platform]
rate_deg_s = -6.0
start_deg = 200.0

[sampling]
rate_hz = 100.0
duration_s = 185.0

[encoder]
wrapped = {wrapped}

[gyro]
skew_deg = 54.7356
azimuth_offset_deg = 0.0
constant_drift_deg_h = 0.01
white_noise_deg_h = 0.0

[accelerometer]
skew_deg = 54.7356
azimuth_offset_deg = 0.0
constant_bias_ug = 100.0
white_noise_ug = 0.0
"
    )
}

fn solve_south(dir: &Path, wrapped: bool) -> Value {
    let scenario = dir.join(format!("south-{wrapped}.toml"));
    fs::write(&scenario, south_scenario(wrapped)).unwrap();
    let csv = dir.join(format!("south-{wrapped}.csv"));
    ok(["simulate", "--scenario", p(&scenario), "--out", p(&csv)]);
    assert_eq!(lines(&csv).len(), 1 + 18500);
    ok([
        "solve",
        p(&csv),
        "--latitude-deg",
        "-42.5",
        "--skew-deg",
        "54.7356",
        "--json",
    ])
    .json()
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

// ---------------------------------------------------------------------------------------------
// 3. Monte Carlo
// ---------------------------------------------------------------------------------------------

fn montecarlo_json(trials: u64, seed: u64, method: &str) -> Value {
    ok([
        "montecarlo",
        "--scenario",
        p(&paper_scenario()),
        "--trials",
        &trials.to_string(),
        "--seed",
        &seed.to_string(),
        "--method",
        method,
        "--json",
    ])
    .json()
}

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
    let r = ok([
        "montecarlo",
        "--scenario",
        p(&paper_scenario()),
        "--trials",
        "10",
        "--method",
        "paper",
        "--json",
    ]);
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
            [
                "montecarlo",
                "--scenario",
                p(&paper_scenario()),
                "--trials",
                "24",
                "--seed",
                "11",
                "--json",
            ],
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
    let scenario = paper_scenario();
    let args = [
        "montecarlo",
        "--scenario",
        p(&scenario),
        "--trials",
        "10",
        "--seed",
        "4",
        "--method",
        "paper",
    ];
    let table = ok(args);
    let json = {
        let mut a = args.to_vec();
        a.push("--json");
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
    let mc = ok([
        "montecarlo",
        "--scenario",
        p(&paper_scenario()),
        "--trials",
        "1",
        "--seed",
        "7",
        "--json",
    ])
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
        let text = fs::read_to_string(paper_scenario())
            .unwrap()
            .replace("azimuth_deg = 60.0", &format!("azimuth_deg = {azimuth}"));
        assert!(text.contains(&format!("azimuth_deg = {azimuth}")));
        let scenario = dir.path().join("north.toml");
        fs::write(&scenario, text).unwrap();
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

// ---------------------------------------------------------------------------------------------
// 4. Bad input
// ---------------------------------------------------------------------------------------------

fn solve_fails(record: &Path, needles: &[&str]) -> Run {
    fails(["solve", p(record), "--latitude-deg", "30"], needles)
}

#[test]
fn missing_record_file() {
    let dir = tmp();
    let path = dir.path().join("no-such-record.csv");
    solve_fails(&path, &["no-such-record.csv"]);
}

#[test]
fn empty_record_file() {
    let dir = tmp();
    let path = dir.path().join("empty.csv");
    fs::write(&path, "").unwrap();
    solve_fails(&path, &["empty.csv", "empty"]);
}

#[test]
fn header_only_record() {
    let dir = tmp();
    let path = dir.path().join("header.csv");
    fs::write(&path, "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n").unwrap();
    solve_fails(&path, &["header.csv", "empty"]);
}

#[test]
fn record_missing_a_column() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let base = lines(&csv);
    // Drop gyro_rad_s (the third column) from every row.
    let path = edited(dir.path(), "no-gyro.csv", &base, |l| {
        for line in l.iter_mut() {
            let f: Vec<&str> = line.split(',').collect();
            *line = [f[0], f[1], f[3]].join(",");
        }
    });
    solve_fails(&path, &["no-gyro.csv", "gyro_rad_s"]);
}

#[test]
fn record_with_a_non_numeric_value() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "abc.csv", &lines(&csv), |l| {
        set_field(l, 5, 3, "abc")
    });
    solve_fails(&path, &["abc.csv", "line 5", "accel_m_s2", "abc"]);
}

#[test]
fn record_with_a_nan_value() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "nan.csv", &lines(&csv), |l| {
        set_field(l, 1234, 2, "NaN")
    });
    solve_fails(&path, &["nan.csv", "line 1234", "gyro_rad_s"]);
}

#[test]
fn record_with_time_not_increasing() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "time.csv", &lines(&csv), |l| {
        set_field(l, 100, 0, "0.5")
    });
    solve_fails(&path, &["time.csv", "line 100"]);
}

#[test]
fn record_with_the_encoder_going_backwards() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "back.csv", &lines(&csv), |l| {
        let previous = field(l, 3000, 1);
        set_field(l, 3001, 1, &(previous - 1e-4).to_string());
    });
    solve_fails(&path, &["back.csv", "line 3001", "backwards"]);
}

/// The record reader skips blank lines, and counts them in its own messages' line numbers;
/// a sample refused by the solver must be named by its line of the file too.
#[test]
fn encoder_error_names_the_file_line_despite_blank_lines() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "back-blank.csv", &lines(&csv), |l| {
        let previous = field(l, 3000, 1);
        set_field(l, 3001, 1, &(previous - 1e-4).to_string());
        l.insert(1, String::new()); // the bad row is now on line 3002
    });
    assert_eq!(
        lines(&path)[3001].split(',').nth(1).unwrap(),
        (field(&lines(&csv), 3000, 1) - 1e-4).to_string()
    );
    solve_fails(&path, &["back-blank.csv", "line 3002", "backwards"]);
}

#[test]
fn more_bad_records_fail_cleanly() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let base = lines(&csv);
    // The encoder stands still.
    let path = edited(dir.path(), "stall.csv", &base, |l| {
        let previous = l[499].split(',').nth(1).unwrap().to_owned();
        set_field(l, 501, 1, &previous);
    });
    solve_fails(&path, &["stall.csv", "line 501"]);
    // A row with a field missing.
    let path = edited(dir.path(), "short-row.csv", &base, |l| {
        let f: Vec<&str> = l[41].split(',').collect();
        l[41] = f[..3].join(",");
    });
    solve_fails(&path, &["short-row.csv", "line 42"]);
    // Infinite and overflowing values.
    for bad in ["inf", "-1e999"] {
        let path = edited(dir.path(), "inf.csv", &base, |l| set_field(l, 77, 1, bad));
        solve_fails(&path, &["inf.csv", "line 77", bad]);
    }
    // A directory instead of a file.
    solve_fails(dir.path(), &[p(dir.path())]);
    // Non-UTF-8 bytes.
    let path = dir.path().join("binary.csv");
    let mut bytes = fs::read(&csv).unwrap();
    bytes[100] = 0xff;
    fs::write(&path, bytes).unwrap();
    solve_fails(&path, &["binary.csv"]);
}

#[test]
fn record_of_less_than_one_revolution() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "short.csv", &lines(&csv), |l| l.truncate(3001));
    solve_fails(&path, &["short.csv", "revolution"]);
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
    // 89° itself is still accepted.
    ok(["solve", p(&csv), "--latitude-deg", "89", "--json"]);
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
fn scenario_with_an_unknown_key() {
    let dir = tmp();
    let text = fs::read_to_string(paper_scenario())
        .unwrap()
        .replace("height_m = 50.0", "height_m = 50.0\naltitude_ft = 164.0");
    let scenario = dir.path().join("unknown.toml");
    fs::write(&scenario, text).unwrap();
    fails(
        ["simulate", "--scenario", p(&scenario)],
        &["unknown.toml", "altitude_ft"],
    );
    fails(
        ["montecarlo", "--scenario", p(&scenario), "--trials", "2"],
        &["unknown.toml", "altitude_ft"],
    );
}

#[test]
fn scenario_with_an_out_of_range_value() {
    let dir = tmp();
    let text = fs::read_to_string(paper_scenario())
        .unwrap()
        .replace("latitude_deg = 30.0", "latitude_deg = 95");
    let scenario = dir.path().join("lat95.toml");
    fs::write(&scenario, text).unwrap();
    fails(
        ["simulate", "--scenario", p(&scenario)],
        &["lat95.toml", "latitude_deg", "95"],
    );
    fails(
        ["montecarlo", "--scenario", p(&scenario), "--trials", "2"],
        &["lat95.toml", "latitude_deg", "95"],
    );
}

#[test]
fn scenario_of_less_than_one_revolution_fails_the_montecarlo_cleanly() {
    let dir = tmp();
    let text = fs::read_to_string(paper_scenario())
        .unwrap()
        .replace("duration_s = 72.0", "duration_s = 30.0");
    let scenario = dir.path().join("short.toml");
    fs::write(&scenario, text).unwrap();
    fails(
        ["montecarlo", "--scenario", p(&scenario), "--trials", "3"],
        &["revolution"],
    );
}

#[test]
fn missing_scenario_file() {
    let dir = tmp();
    let scenario = dir.path().join("no-such-scenario.toml");
    fails(
        ["simulate", "--scenario", p(&scenario)],
        &["no-such-scenario.toml"],
    );
    fails(
        ["montecarlo", "--scenario", p(&scenario), "--trials", "3"],
        &["no-such-scenario.toml"],
    );
}

#[test]
fn zero_trials_is_refused() {
    fails(
        [
            "montecarlo",
            "--scenario",
            p(&paper_scenario()),
            "--trials",
            "0",
        ],
        &["--trials"],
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

#[test]
fn simulate_into_a_missing_directory_says_why() {
    let dir = tmp();
    let missing = dir.path().join("no-such-dir");
    let out = missing.join("rec.csv");
    fails(
        [
            "simulate",
            "--scenario",
            p(&paper_scenario()),
            "--out",
            p(&out),
        ],
        &["rec.csv", "No such file or directory"],
    );
    // The truth file's message must give the cause too, not only the file name.
    let truth = missing.join("truth.json");
    fails(
        [
            "simulate",
            "--scenario",
            p(&paper_scenario()),
            "--out",
            p(&dir.path().join("ok.csv")),
            "--truth",
            p(&truth),
        ],
        &["truth.json", "No such file or directory"],
    );
}

/// Writing the answer to a closed pipe (`northfinder … | head -0`, a reader that went away)
/// must end in an error message, not in a panic.
#[test]
fn closed_stdout_is_an_error_not_a_panic() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let scenario = paper_scenario();
    let cases: Vec<Vec<&str>> = vec![
        vec!["simulate", "--scenario", p(&scenario)],
        vec!["solve", p(&csv), "--latitude-deg", "30"],
        vec!["solve", p(&csv), "--latitude-deg", "30", "--json"],
        vec!["montecarlo", "--scenario", p(&scenario), "--trials", "3"],
        vec![
            "montecarlo",
            "--scenario",
            p(&scenario),
            "--trials",
            "3",
            "--json",
        ],
    ];
    let mut panicked = Vec::new();
    for args in cases {
        let r = run_with(&args, |c| {
            let (reader, writer) = std::io::pipe().expect("create a pipe");
            drop(reader);
            c.stdout(writer);
        });
        if r.code == Some(0) || r.code == Some(101) || r.stderr.contains("panicked") {
            panicked.push(r.describe());
        }
    }
    assert!(
        panicked.is_empty(),
        "writing to a closed stdout panicked (or claimed success):\n{}",
        panicked.join("\n")
    );
}

// ---------------------------------------------------------------------------------------------
// Help
// ---------------------------------------------------------------------------------------------

#[test]
fn help_of_each_subcommand_names_the_units() {
    let top = ok(["--help"]);
    for sub in ["simulate", "solve", "montecarlo"] {
        assert!(top.stdout.contains(sub), "{}", top.describe());
    }
    for (sub, needles) in [
        ("simulate", &["deg"][..]),
        ("solve", &["degrees", "metres"][..]),
        ("montecarlo", &["°"][..]),
    ] {
        let r = ok([sub, "--help"]);
        for needle in needles {
            assert!(
                r.stdout.contains(needle),
                "{sub} --help lacks {needle:?}:\n{}",
                r.stdout
            );
        }
    }
}

/// `simulate --help` and `montecarlo --help` send the user to `scenarios/README.md` for the
/// scenario keys; that file must exist.
#[test]
fn help_refers_to_files_that_exist() {
    for sub in ["simulate", "montecarlo"] {
        let r = ok([sub, "--help"]);
        if r.stdout.contains("scenarios/README.md") {
            assert!(
                root().join("scenarios/README.md").is_file(),
                "`{sub} --help` refers to scenarios/README.md, which does not exist"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// 5. Column order and extra columns
// ---------------------------------------------------------------------------------------------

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
    let scenario = dir.path().join("almost-north.toml");
    fs::write(
        &scenario,
        south_scenario(true).replace("azimuth_deg = 300.0", "azimuth_deg = 359.99999"),
    )
    .unwrap();
    let csv = dir.path().join("almost-north.csv");
    ok(["simulate", "--scenario", p(&scenario), "--out", p(&csv)]);
    let r = ok([
        "solve",
        p(&csv),
        "--latitude-deg",
        "-42.5",
        "--skew-deg",
        "54.7356",
    ]);
    let line = r
        .stdout
        .lines()
        .find(|l| l.trim_start().starts_with("azimuth"))
        .unwrap();
    assert!(!line.contains("360"), "azimuth shown as 360°: {line}");
}

// ---------------------------------------------------------------------------------------------
// 6. Increment records (gyro_dtheta_rad)
// ---------------------------------------------------------------------------------------------

/// Simulates `scenario` (noise-free) into `dir/NAME-rate.csv` with the binary, and writes the
/// increment record of the same physical signal into `dir/NAME-dtheta.csv`: the same rows with
/// the gyro column replaced by the exact integral of the gyro's reading over (t_{k−1}, t_k].
///
/// With the platform at α = α₀ + ω·t the reading is g(α) = A + s(α), A its mean (the average of
/// g at α and α + π) and s a sinusoid of unit frequency in α, and for such an s
/// `∫_{m−c}^{m+c} s dα = 2 sin(c)·s(m)`, so `Δθ_k = A·Δt + (2 sin(ωΔt/2)/ω)·s(α at mid-interval)`
/// (northfinder-sim's tests/increments.rs checks this against a Simpson rule).
fn rate_and_increment_records(dir: &Path, name: &str, scenario: &str) -> (PathBuf, PathBuf) {
    use northfinder_core::model::Inputs;
    use northfinder_core::units::DEG;
    use northfinder_sim::record::GyroOutput;
    use northfinder_sim::{Record, Scenario};

    let toml = dir.join(format!("{name}.toml"));
    fs::write(&toml, scenario).unwrap();
    let rate_csv = dir.join(format!("{name}-rate.csv"));
    ok(["simulate", "--scenario", p(&toml), "--out", p(&rate_csv)]);

    let sc = Scenario::from_toml(scenario, name).unwrap();
    let truth = sc.truth();
    let inputs = Inputs::at(&truth.site, &truth.attitude);
    let (alpha0, omega) = (sc.platform.start_deg * DEG, sc.platform.rate_deg_s * DEG);
    let dt = 1.0 / sc.sampling.rate_hz;
    let g = |alpha: f64| inputs.gyro(&truth.geometry.gyro, alpha, omega) + truth.gyro_drift;
    let mean = 0.5 * (g(0.3) + g(0.3 + std::f64::consts::PI));
    let increment = |t_a: f64, t_b: f64| {
        let mid = alpha0 + omega * 0.5 * (t_a + t_b);
        let half = 0.5 * omega * (t_b - t_a);
        mean * (t_b - t_a) + 2.0 * half.sin() / omega * (g(mid) - mean)
    };

    let rate = Record::read_path(&rate_csv).unwrap();
    assert_eq!(rate.gyro, GyroOutput::Rate);
    let samples = rate
        .samples
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let before = if k == 0 {
                s.time - dt
            } else {
                rate.samples[k - 1].time
            };
            northfinder_core::Sample {
                gyro: increment(before, s.time),
                ..*s
            }
        })
        .collect();
    let dtheta_csv = dir.join(format!("{name}-dtheta.csv"));
    Record::with_output(samples, GyroOutput::Increment)
        .write_path(&dtheta_csv)
        .unwrap();
    (rate_csv, dtheta_csv)
}

fn solve_south_record(record: &Path, json: bool) -> Run {
    let mut args = vec![
        "solve",
        p(record),
        "--latitude-deg",
        "-42.5",
        "--skew-deg",
        "54.7356",
    ];
    if json {
        args.push("--json");
    }
    ok(args)
}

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
    let scenario = dir.path().join("paper-increments.toml");
    fs::write(
        &scenario,
        text.replace("[gyro]\n", "[gyro]\noutput = \"increments\"\n"),
    )
    .unwrap();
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
        let previous = field(l, 3000, 1);
        set_field(l, 3001, 1, &(previous + 1e-4).to_string()); // the spin is clockwise
    });
    solve_fails(&path, &["dtheta-back.csv", "line 3001", "backwards"]);
    let path = edited(dir.path(), "dtheta-stall.csv", &base, |l| {
        let previous = l[499].split(',').nth(1).unwrap().to_owned();
        set_field(l, 501, 1, &previous);
    });
    solve_fails(&path, &["dtheta-stall.csv", "line 501"]);
    let path = edited(dir.path(), "dtheta-blank.csv", &base, |l| {
        let previous = field(l, 3000, 1);
        set_field(l, 3001, 1, &(previous + 1e-4).to_string());
        l.insert(1, String::new()); // the bad row is now on line 3002
    });
    solve_fails(&path, &["dtheta-blank.csv", "line 3002", "backwards"]);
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
        for line in l.iter_mut() {
            let f: Vec<&str> = line.split(',').collect();
            *line = [f[0], f[1], f[3]].join(",");
        }
    });
    solve_fails(
        &path,
        &["neither.csv", "`gyro_rad_s`", "`gyro_dtheta_rad`", "either"],
    );
}

/// `budget --json`: for the paper scenario, the optimal method's predicted σ is the Cramér–Rao
/// bound 0.2694′ (DESIGN.md §6; Parseval to 0.5%), the paper method's 1.111 × it; a bad override
/// is refused, naming it.
#[test]
fn budget_predicts_the_bound() {
    let r = ok(["budget", "--scenario", p(&paper_scenario()), "--json"]);
    let v = r.json();
    let optimal = num(&v["methods"]["optimal"], "azimuth_sigma_arcmin");
    let paper = num(&v["methods"]["paper"], "azimuth_sigma_arcmin");
    assert!((optimal / 0.26936 - 1.0).abs() < 5e-3, "optimal {optimal}′");
    assert!(
        (paper / (0.26936 * 1.1107) - 1.0).abs() < 5e-3,
        "paper {paper}′"
    );
    fails(
        [
            "budget",
            "--scenario",
            p(&paper_scenario()),
            "--set",
            "gyro.bogus=1",
        ],
        &["bogus"],
    );
}

/// `solve --json` reports a σ with every answer, and `--method optimal` solves: on the paper
/// record the σ estimated from the record is the bound's 0.2694′ within the ≈ 1% an estimate from
/// 7200 samples allows (4 SE: 5%), and the optimal heading is within 4σ of the truth.
#[test]
fn solve_reports_its_sigma() {
    let dir = tmp();
    let (record, truth) = paper_record(dir.path(), 3);
    let mut args = solve_paper_args(&record);
    args.extend(["--json".into(), "--method".into(), "optimal".into()]);
    let v = ok(args).json();
    let sigma = num(&v, "azimuth_sigma_deg") * 60.0;
    assert!((sigma / 0.26936 - 1.0).abs() < 0.05, "σ {sigma}′");
    assert!(num(&v, "pitch_sigma_deg") > 0.0 && num(&v, "roll_sigma_deg") > 0.0);
    let err = angle_diff_deg(num(&v, "azimuth_deg"), num(&truth, "azimuth_deg")) * 60.0;
    assert!(err.abs() < 4.0 * sigma, "error {err}′");
    assert_eq!(v["method"], "optimal");
}

/// `solve --follow` on standard input: one JSON line per whole revolution as it completes (the
/// last one completes with the record's end), then the final answer, which equals the batch
/// solve of the same file bit for bit; each revolution's σ shrinks as 1/√revolutions (3 SE of
/// the σ estimate's ≈ 1% scatter allowed).
#[test]
fn follow_prints_each_revolution_and_ends_as_the_batch_solve() {
    let dir = tmp();
    let record = dir.path().join("three.csv");
    let truth = dir.path().join("truth.json");
    ok([
        "simulate",
        "--scenario",
        p(&paper_scenario()),
        "--set",
        "sampling.duration_s=216.0",
        "--out",
        p(&record),
        "--truth",
        p(&truth),
    ]);
    let mut args = vec!["solve".to_owned(), "-".to_owned()];
    args.extend(
        [
            "--follow",
            "--json",
            "--latitude-deg",
            "30",
            "--height-m",
            "50",
            "--method",
            "optimal",
        ]
        .map(String::from),
    );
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
    let batch = ok([
        "solve",
        p(&record),
        "--json",
        "--latitude-deg",
        "30",
        "--height-m",
        "50",
        "--method",
        "optimal",
    ])
    .json();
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

/// A triad record (columns gyro1…3, accel1…3): `simulate` writes it, `solve` combines the three
/// channels (σ ≈ the single pair's /√3: 0.2694′/√3 = 0.156′, the estimate's scatter ±5% allowed)
/// or solves one pairing with `--pair`, and refuses a bad pairing and `--pair` on a single pair.
#[test]
fn triad_records_solve_combined_or_by_pair() {
    let dir = tmp();
    let record = dir.path().join("triad.csv");
    ok([
        "simulate",
        "--scenario",
        p(&paper_scenario()),
        "--set",
        "triad.enabled=true",
        "--out",
        p(&record),
    ]);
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
    assert!(
        (sigma / (0.26936 / 3f64.sqrt()) - 1.0).abs() < 0.05,
        "σ {sigma}′"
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

/// `montecarlo --per-trial`: one row a trial, whose errors agree with the summary (the mean of
/// the azimuth errors column is the JSON's mean, to the CSV's printing precision).
#[test]
fn montecarlo_writes_every_trial() {
    let dir = tmp();
    let file = dir.path().join("trials.csv");
    let v = ok([
        "montecarlo",
        "--scenario",
        p(&paper_scenario()),
        "--trials",
        "12",
        "--json",
        "--per-trial",
        p(&file),
    ])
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

// ---------------------------------------------------------------------------------------------
// sweep, table3 and the progress bar
// ---------------------------------------------------------------------------------------------

fn sweep_args(extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> = ["sweep", "--scenario", p(&paper_scenario())]
        .iter()
        .map(|s| s.to_string())
        .collect();
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// The rows of a sweep table: (value, method, the numeric cells).
fn sweep_rows(stdout: &str) -> Vec<(f64, String, Vec<f64>)> {
    stdout
        .lines()
        .filter_map(|line| {
            let t: Vec<&str> = line.split_whitespace().collect();
            if t.len() != 11 {
                return None;
            }
            let value = t[0].parse::<f64>().ok()?;
            let cells: Option<Vec<f64>> = t[2..]
                .iter()
                .filter(|c| !matches!(**c, "budget" | "crlb"))
                .map(|c| c.parse::<f64>().ok())
                .collect();
            Some((value, t[1].to_owned(), cells?))
        })
        .collect()
}

#[test]
fn sweep_values_table_lists_every_value_and_method() {
    let r = ok(sweep_args(&[
        "--param",
        "gyro.white_noise_deg_h",
        "--values",
        "0.02,0.05,0.1",
        "--trials",
        "8",
        "--method",
        "paper,optimal",
    ]));
    let rows = sweep_rows(&r.stdout);
    let got: Vec<(f64, &str)> = rows.iter().map(|(v, m, _)| (*v, m.as_str())).collect();
    assert_eq!(
        got,
        [
            (0.02, "paper"),
            (0.02, "optimal"),
            (0.05, "paper"),
            (0.05, "optimal"),
            (0.1, "paper"),
            (0.1, "optimal"),
        ],
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("gyro.white_noise_deg_h"), "{}", r.stdout);
    assert!(r.stdout.contains("budget"), "{}", r.stdout);
    // White noise only, common random numbers: σ and the prediction both scale with the noise.
    for m in ["paper", "optimal"] {
        let sigma: Vec<f64> = rows.iter().filter(|r| r.1 == m).map(|r| r.2[0]).collect();
        assert!(sigma[0] < sigma[1] && sigma[1] < sigma[2], "{m}: {sigma:?}");
    }
}

#[test]
fn sweep_range_json_and_csv() {
    let dir = tmp();
    let csv = dir.path().join("sweep.csv");
    let v = ok(sweep_args(&[
        "--param",
        "sampling.duration_s",
        "--range",
        "72:216:3",
        "--trials",
        "6",
        "--seed",
        "9",
        "--method",
        "sine",
        "--json",
        "--csv",
        p(&csv),
    ]))
    .json();
    assert_eq!(
        v["parameter"].as_str(),
        Some("sampling.duration_s"),
        "{v:#}"
    );
    assert_eq!(
        v["values"],
        serde_json::json!([72.0, 144.0, 216.0]),
        "{v:#}"
    );
    assert_eq!(v["methods"], serde_json::json!(["sine"]), "{v:#}");
    assert_eq!(v["trials"].as_u64(), Some(6));
    assert_eq!(v["seed"].as_u64(), Some(9));
    let points = v["points"].as_array().expect("points");
    assert_eq!(points.len(), 3, "{v:#}");
    for (point, value) in points.iter().zip([72.0, 144.0, 216.0]) {
        assert_eq!(num(point, "value"), value);
        assert_eq!(point["method"].as_str(), Some("sine"));
        assert_eq!(point["predicted_source"].as_str(), Some("budget"));
        for key in [
            "predicted_azimuth_sigma_arcmin",
            "azimuth_crlb_arcmin",
            "azimuth_reported_sigma_arcmin",
        ] {
            assert!(num(point, key) > 0.0, "{key}: {point:#}");
        }
        for key in [
            "azimuth_error_arcmin",
            "pitch_error_arcsec",
            "roll_error_arcsec",
        ] {
            for stat in ["mean", "std", "rms", "p95_abs", "max_abs"] {
                assert!(
                    num(&point[key], stat).is_finite(),
                    "{key}.{stat}: {point:#}"
                );
            }
        }
    }
    // The predicted σ falls as 1/√T.
    let pred: Vec<f64> = points
        .iter()
        .map(|p| num(p, "predicted_azimuth_sigma_arcmin"))
        .collect();
    assert!((pred[0] / pred[2] - 3f64.sqrt()).abs() < 1e-3, "{pred:?}");

    let rows = lines(&csv);
    assert_eq!(rows.len(), 4, "{rows:#?}");
    let header: Vec<&str> = rows[0].split(',').collect();
    for column in [
        "parameter",
        "value",
        "method",
        "azimuth_std_arcmin",
        "azimuth_rms_arcmin",
        "azimuth_bias_arcmin",
        "azimuth_p95_abs_arcmin",
        "predicted_azimuth_sigma_arcmin",
        "predicted_source",
        "predicted_azimuth_bias_arcmin",
        "azimuth_reported_sigma_arcmin",
        "pitch_std_arcsec",
        "roll_std_arcsec",
    ] {
        assert!(header.contains(&column), "no `{column}` in {header:?}");
    }
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    for (row, point) in rows[1..].iter().zip(points) {
        let cells: Vec<&str> = row.split(',').collect();
        assert_eq!(cells.len(), header.len(), "{row}");
        assert_eq!(cells[col("parameter")], "sampling.duration_s");
        let std: f64 = cells[col("azimuth_std_arcmin")].parse().unwrap();
        assert!((std - num(&point["azimuth_error_arcmin"], "std")).abs() < 1e-12);
    }
}

#[test]
fn sweep_log_range_is_geometric() {
    let v = ok(sweep_args(&[
        "--param",
        "gyro.white_noise_deg_h",
        "--range",
        "0.01:1:3",
        "--log",
        "--trials",
        "2",
        "--json",
    ]))
    .json();
    let values: Vec<f64> = v["values"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(values.len(), 3);
    assert!((values[1] - 0.1).abs() < 1e-12, "{values:?}");
}

#[test]
fn sweep_refuses_bad_keys_values_and_ranges() {
    let base = ["--trials", "2"];
    let with = |extra: &[&str]| {
        let mut a = extra.to_vec();
        a.extend(base);
        sweep_args(&a)
    };
    fails(
        with(&["--param", "sampling.durations", "--values", "72"]),
        &["`sampling.durations`", "no such scenario key", "duration_s"],
    );
    fails(
        with(&["--param", "gyro.output", "--values", "1"]),
        &["`gyro.output`", "not a number"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--values", "30,95"]),
        &["`site.latitude_deg` = 95", "out of range"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--values", "30,x"]),
        &["`x`", "not a finite number"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--range", "0:10"]),
        &["`0:10`", "START:STOP:STEPS"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--range", "0:10:3", "--log"]),
        &["`0:10:3`", "positive"],
    );
    fails(
        with(&["--param", "site.latitude_deg", "--range", "0:10:1"]),
        &["`0:10:1`", "at least 2"],
    );
    // Half a revolution cannot be solved: the value and the method are named.
    fails(
        with(&["--param", "sampling.duration_s", "--values", "36"]),
        &["`sampling.duration_s` = 36", "paper method", "revolution"],
    );
    // Neither --values nor --range; both.
    fails(with(&["--param", "site.latitude_deg"]), &["--range"]);
    fails(
        with(&[
            "--param",
            "site.latitude_deg",
            "--values",
            "1",
            "--range",
            "1:2:2",
        ]),
        &["cannot be used with"],
    );
}

#[test]
fn sweep_plot_writes_the_chart_after_the_results() {
    let dir = tmp();
    let svg = dir.path().join("sweep.svg");
    let r = ok(sweep_args(&[
        "--param",
        "gyro.white_noise_deg_h",
        "--values",
        "0.05",
        "--trials",
        "2",
        "--plot",
        p(&svg),
    ]));
    assert_eq!(sweep_rows(&r.stdout).len(), 1, "{}", r.describe());
    let text = fs::read_to_string(&svg).expect("the plot is written");
    assert!(
        text.contains("gyro.white_noise_deg_h (°/h)"),
        "no axis label with its unit"
    );
}

#[test]
fn table3_prints_ten_groups_then_mean_and_std() {
    let r = ok(["table3", "--scenario", p(&paper_scenario()), "--seed", "3"]);
    let mut groups = Vec::new();
    let mut summary = Vec::new();
    for line in r.stdout.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.len() != 9 || t[1..].iter().any(|c| c.parse::<f64>().is_err()) {
            continue;
        }
        match t[0].parse::<u64>() {
            Ok(k) => groups.push(k),
            Err(_) => summary.push(t[0].to_owned()),
        }
    }
    assert_eq!(groups, (1..=10).collect::<Vec<_>>(), "{}", r.stdout);
    assert_eq!(summary, ["mean", "std"], "{}", r.stdout);
    assert!(r.stdout.contains("truth: azimuth 60°"), "{}", r.stdout);
    assert!(r.stderr.is_empty(), "{}", r.describe());

    let v = ok([
        "table3",
        "--scenario",
        p(&paper_scenario()),
        "--seed",
        "3",
        "--json",
    ])
    .json();
    let groups = v["groups"].as_array().expect("groups");
    assert_eq!(groups.len(), 10, "{v:#}");
    assert_eq!(v["method"].as_str(), Some("paper"));
    assert_eq!(num(&v["truth"], "azimuth_deg"), 60.0);
    // Group k is Monte Carlo trial k − 1 of the seed.
    let mc = montecarlo_json(10, 3, "paper");
    let mean_err = groups
        .iter()
        .map(|g| num(g, "azimuth_error_arcmin"))
        .sum::<f64>()
        / 10.0;
    assert!((mean_err - num(&mc["azimuth_error_arcmin"], "mean")).abs() < 1e-9);
    assert!((num(&v["mean"], "azimuth_error_arcmin") - mean_err).abs() < 1e-9);
    for g in groups {
        let err = angle_diff_deg(num(g, "azimuth_deg"), 60.0) * 60.0;
        assert!((err - num(g, "azimuth_error_arcmin")).abs() < 1e-6, "{g}");
        assert!(num(g, "pitch_error_arcsec").abs() < 5.0, "{g}");
    }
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
    let r = ok(sweep_args(&[
        "--param",
        "gyro.white_noise_deg_h",
        "--values",
        "0.05",
        "--trials",
        "4",
    ]));
    assert!(r.stderr.is_empty(), "stderr not empty:\n{}", r.describe());
}

// ---------------------------------------------------------------------------------------------
// Plots
// ---------------------------------------------------------------------------------------------

/// Width and height from a PNG's header, after checking its signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(
        bytes.len() > 24,
        "too short for a PNG: {} bytes",
        bytes.len()
    );
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

/// `plot RECORD -o OUT` with the paper site and skew.
fn plot_paper_args(record: &Path, out: &Path) -> Vec<String> {
    let mut args = solve_paper_args(record);
    args[0] = "plot".into();
    args.extend(["-o".to_owned(), p(out).to_owned()]);
    args
}

#[test]
fn plot_draws_the_signals_as_svg_and_png() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 5);
    let svg = dir.path().join("signals.svg");
    let r = ok(plot_paper_args(&csv, &svg));
    assert!(r.stdout.is_empty(), "{}", r.describe());
    let text = fs::read_to_string(&svg).expect("the SVG was written");
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(200)]);
    for needle in [
        "platform angle α (encoder, °)",
        "gyro (°/h)",
        "gyro residual (°/h)",
        "accel (mg)",
        "accel residual (µg)",
        "readings",
        "fit D + I·cos(α+δ) + Q·sin(α+δ)",
        "paper method",
        // 7200 samples, at most 2000 drawn: every 4th.
        "every 4th of 7200 samples shown",
    ] {
        assert!(text.contains(needle), "the SVG lacks {needle:?}");
    }
    let png = dir.path().join("signals.PNG");
    ok(plot_paper_args(&csv, &png));
    let (w, h) = png_size(&fs::read(&png).expect("the PNG was written"));
    assert_eq!(w, 900);
    assert!(h > 900, "four panels: {w}×{h}");
    // Another method, and every sample drawn.
    let sine = dir.path().join("sine.svg");
    let mut args = plot_paper_args(&csv, &sine);
    args.extend(["--method", "sine", "--max-points", "10000"].map(String::from));
    ok(args);
    let text = fs::read_to_string(&sine).unwrap();
    assert!(text.contains("sine method") && !text.contains("samples shown"));
}

#[test]
fn plot_of_an_increment_record() {
    let dir = tmp();
    let (_, dtheta) = rate_and_increment_records(dir.path(), "south", &south_scenario(true));
    let out = dir.path().join("dtheta.svg");
    ok([
        "plot",
        p(&dtheta),
        "--latitude-deg",
        "-42.5",
        "--skew-deg",
        "54.7356",
        "-o",
        p(&out),
    ]);
    assert!(fs::read_to_string(&out).unwrap().contains("gyro (°/h)"));
}

#[test]
fn plot_of_a_bad_record_fails_as_solve_does() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let nan = edited(dir.path(), "nan.csv", &lines(&csv), |l| {
        set_field(l, 1234, 2, "NaN")
    });
    let out = dir.path().join("out.svg");
    fails(
        plot_paper_args(&nan, &out),
        &["nan.csv", "line 1234", "gyro_rad_s"],
    );
    let abc = edited(dir.path(), "abc.csv", &lines(&csv), |l| {
        set_field(l, 5, 3, "abc")
    });
    fails(
        plot_paper_args(&abc, &out),
        &["abc.csv", "line 5", "accel_m_s2", "abc"],
    );
    fails(
        plot_paper_args(&dir.path().join("no-such.csv"), &out),
        &["no-such.csv"],
    );
    assert!(!out.exists(), "no image for a bad record");
    // An unknown image format is refused before the record is solved.
    let jpg = dir.path().join("out.jpg");
    fails(plot_paper_args(&csv, &jpg), &["out.jpg", ".svg or .png"]);
    assert!(!jpg.exists());
    // An image that cannot be written names its path.
    let nowhere = dir.path().join("missing-dir/out.png");
    fails(plot_paper_args(&csv, &nowhere), &["missing-dir/out.png"]);
}

#[test]
fn montecarlo_writes_a_histogram() {
    let dir = tmp();
    for name in ["errors.svg", "errors.png"] {
        let file = dir.path().join(name);
        ok([
            "montecarlo",
            "--scenario",
            p(&paper_scenario()),
            "--trials",
            "40",
            "--histogram",
            p(&file),
        ]);
        let bytes = fs::read(&file).expect("the histogram was written");
        if name.ends_with(".png") {
            assert_eq!(png_size(&bytes), (800, 500));
        } else {
            let text = String::from_utf8(bytes).unwrap();
            for needle in [
                "azimuth error, estimate − truth (′)",
                "40 trials",
                "normal fit: mean",
                "count",
            ] {
                assert!(text.contains(needle), "the SVG lacks {needle:?}");
            }
        }
    }
    let gif = dir.path().join("errors.gif");
    fails(
        [
            "montecarlo",
            "--scenario",
            p(&paper_scenario()),
            "--trials",
            "4",
            "--histogram",
            p(&gif),
        ],
        &["errors.gif", ".svg or .png"],
    );
}

#[test]
fn plot_help_names_the_formats_and_units() {
    let r = ok(["plot", "--help"]);
    for needle in [".svg", ".png", "°/h", "µg", "degrees", "--max-points"] {
        assert!(
            r.stdout.contains(needle),
            "plot --help lacks {needle:?}:\n{}",
            r.stdout
        );
    }
    let r = ok(["montecarlo", "--help"]);
    assert!(r.stdout.contains("--histogram"), "{}", r.stdout);
}

// ---------------------------------------------------------------------------------------------
// `report`: one self-contained HTML page.

/// The arguments of a small, fast report of the paper scenario into `out`.
fn report_args(out: &Path) -> Vec<String> {
    [
        "report",
        "--scenario",
        p(&paper_scenario()),
        "-o",
        p(out),
        "--trials",
        "20",
        "--sweep-trials",
        "4",
        "--seed",
        "3",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect()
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

/// A value the solver cannot support is refused and the sweep goes on; only a sweep with
/// nothing solved fails, naming the first refusal.
#[test]
fn sweep_refuses_points_it_cannot_solve_and_goes_on() {
    let dir = tmp();
    let csv = dir.path().join("sweep.csv");
    // 36 s at 5 °/s is half a revolution.
    let r = ok(sweep_args(&[
        "--param",
        "sampling.duration_s",
        "--values",
        "36,72",
        "--trials",
        "4",
        "--csv",
        p(&csv),
    ]));
    assert!(
        r.stdout
            .contains("refused: Monte Carlo trial 0: the record holds 0.5000 revolutions"),
        "{}",
        r.stdout
    );
    assert!(r.stdout.contains("refused: 1 of 2 points"), "{}", r.stdout);
    let rows = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(
        rows.lines().count(),
        2,
        "header and the one solved point:\n{rows}"
    );
    let r = ok(sweep_args(&[
        "--param",
        "sampling.duration_s",
        "--values",
        "36,72",
        "--trials",
        "4",
        "--json",
    ]));
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["points"].as_array().unwrap().len(), 1);
    assert_eq!(v["refused"][0]["value"], 36.0);
    assert_eq!(v["refused"][0]["method"], "paper");
    fails(
        sweep_args(&[
            "--param",
            "sampling.duration_s",
            "--values",
            "18,36",
            "--trials",
            "4",
        ]),
        &["sampling.duration_s", "= 18", "revolution"],
    );
}
