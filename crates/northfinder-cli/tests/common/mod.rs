//! Helpers shared by the integration tests of the `northfinder` binary: running it, the paper
//! scenario and its record, reading and editing records, and the JSON's numbers.
#![allow(dead_code)]

use std::ffi::OsStr;
use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use serde_json::Value;
use tempfile::TempDir;

pub const BIN: &str = env!("CARGO_BIN_EXE_northfinder");

pub const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

/// One arcminute and one arcsecond, in degrees.
pub const ARCMIN_DEG: f64 = 1.0 / 60.0;

pub const ARCSEC_DEG: f64 = 1.0 / 3600.0;

pub fn root() -> PathBuf {
    PathBuf::from(ROOT)
}

pub fn paper_scenario() -> PathBuf {
    root().join("scenarios/paper.toml")
}

pub fn tmp() -> TempDir {
    tempfile::Builder::new()
        .prefix("northfinder-cli-test-")
        .tempdir()
        .expect("create a temporary directory")
}

/// What one run of the binary gave.
#[derive(Debug)]
pub struct Run {
    pub args: String,
    pub code: Option<i32>,
    pub stdout: String,
    pub stderr: String,
}

impl Run {
    pub fn describe(&self) -> String {
        format!(
            "northfinder {}\nexit code {:?}\n--- stdout ---\n{}\n--- stderr ---\n{}",
            self.args, self.code, self.stdout, self.stderr
        )
    }

    pub fn json(&self) -> Value {
        serde_json::from_str(&self.stdout)
            .unwrap_or_else(|e| panic!("stdout is not one JSON object ({e}):\n{}", self.describe()))
    }
}

pub fn run_with<I, S>(args: I, configure: impl FnOnce(&mut Command)) -> Run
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

pub fn run<I, S>(args: I) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    run_with(args, |_| {})
}

/// Runs and requires success.
pub fn ok<I, S>(args: I) -> Run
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
pub fn fails<I, S>(args: I, needles: &[&str]) -> Run
where
    I: IntoIterator<Item = S>,
    S: AsRef<OsStr>,
{
    let r = run(args);
    assert_clean_failure(&r, needles);
    r
}

pub fn assert_clean_failure(r: &Run, needles: &[&str]) {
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

pub fn p(path: &Path) -> &str {
    path.to_str().expect("UTF-8 temporary path")
}

/// Simulates the paper scenario with `seed` into `dir`: returns the record and the truth.
pub fn paper_record(dir: &Path, seed: u64) -> (PathBuf, Value) {
    let csv = dir.join("rec.csv");
    let truth = dir.join("truth.json");
    ok(paper_cmd(
        "simulate",
        &[
            "--seed",
            &seed.to_string(),
            "--out",
            p(&csv),
            "--truth",
            p(&truth),
        ],
    ));
    let truth: Value =
        serde_json::from_str(&fs::read_to_string(&truth).expect("read the truth file"))
            .expect("the truth file is JSON");
    (csv, truth)
}

/// `solve RECORD` with the paper site and skew.
pub fn solve_paper_args(record: &Path) -> Vec<String> {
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

pub fn solve_paper_json(record: &Path) -> Value {
    let mut args = solve_paper_args(record);
    args.push("--json".into());
    ok(args).json()
}

pub fn num(v: &Value, key: &str) -> f64 {
    v.get(key)
        .unwrap_or_else(|| panic!("no key `{key}` in {v:#}"))
        .as_f64()
        .unwrap_or_else(|| panic!("`{key}` is not a number in {v:#}"))
}

/// a − b in degrees, wrapped to (−180, 180].
pub fn angle_diff_deg(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(360.0);
    if d > 180.0 {
        d - 360.0
    } else {
        d
    }
}

pub fn lines(path: &Path) -> Vec<String> {
    fs::read_to_string(path)
        .expect("read a record")
        .lines()
        .map(str::to_owned)
        .collect()
}

pub fn write_lines(path: &Path, lines: &[String]) {
    let mut text = lines.join("\n");
    text.push('\n');
    fs::write(path, text).expect("write a record");
}

/// Writes `lines` of the record with `edit` applied, into `dir/name`.
pub fn edited(
    dir: &Path,
    name: &str,
    base: &[String],
    edit: impl FnOnce(&mut Vec<String>),
) -> PathBuf {
    let mut l = base.to_vec();
    edit(&mut l);
    let path = dir.join(name);
    write_lines(&path, &l);
    path
}

/// Replaces field `col` (0-based) of 1-based file line `line`.
pub fn set_field(lines: &mut [String], line: usize, col: usize, value: &str) {
    let mut fields: Vec<String> = lines[line - 1].split(',').map(str::to_owned).collect();
    fields[col] = value.to_owned();
    lines[line - 1] = fields.join(",");
}

pub fn field(lines: &[String], line: usize, col: usize) -> f64 {
    lines[line - 1]
        .split(',')
        .nth(col)
        .unwrap()
        .parse()
        .unwrap()
}

/// Turns the encoder (column 1) by `delta` from 1-based file line `line − 1` to `line`, and
/// every reading after it with it: the platform stepping by `delta` there and turning on from
/// where it stepped to (a single reading off and back is a read-out's glitch, which the screen
/// puts back on the turn).
pub fn step_encoder(lines: &mut [String], line: usize, delta: f64) {
    let shift = field(lines, line - 1, 1) + delta - field(lines, line, 1);
    for l in line..=lines.len() {
        if lines[l - 1].is_empty() {
            continue;
        }
        let moved = field(lines, l, 1) + shift;
        set_field(lines, l, 1, &moved.to_string());
    }
}

/// Sets the encoder (column 1) of the `count` 1-based file lines from `line` on to that of line
/// `line − 1`: an encoder that stands still.
pub fn stall_encoder(lines: &mut [String], line: usize, count: usize) {
    let previous = lines[line - 2].split(',').nth(1).unwrap().to_owned();
    for l in line..line + count {
        set_field(lines, l, 1, &previous);
    }
}

/// Drops the third column (the gyro's) from every line of a record.
pub fn drop_gyro_column(lines: &mut [String]) {
    for line in lines.iter_mut() {
        let f: Vec<&str> = line.split(',').collect();
        *line = [f[0], f[1], f[3]].join(",");
    }
}

/// An edit that spoils the paper record, the file the spoilt record is written to, and what the
/// refusal must name.
pub struct BadEdit {
    pub file: &'static str,
    pub edit: fn(&mut Vec<String>),
    pub needles: &'static [&'static str],
}

impl BadEdit {
    /// Writes `base` with the edit applied into `dir/file`.
    pub fn write(&self, dir: &Path, base: &[String]) -> PathBuf {
        edited(dir, self.file, base, self.edit)
    }
}

/// A non-numeric accelerometer value on line 5.
pub const ABC_ACCEL: BadEdit = BadEdit {
    file: "abc.csv",
    edit: |l| set_field(l, 5, 3, "abc"),
    needles: &["abc.csv", "line 5", "accel_m_s2", "abc"],
};

/// A NaN gyro value on line 1234.
pub const NAN_GYRO: BadEdit = BadEdit {
    file: "nan.csv",
    edit: |l| set_field(l, 1234, 2, "NaN"),
    needles: &["nan.csv", "line 1234", "gyro_rad_s"],
};

pub const REQUIRED_SOLVE_KEYS: [&str; 8] = [
    "azimuth_deg",
    "pitch_deg",
    "roll_deg",
    "gyro_bias_deg_h",
    "accel_bias_ug",
    "revolutions",
    "samples_used",
    "method",
];

pub const STAT_KEYS: [&str; 5] = [
    "azimuth_error_arcmin",
    "pitch_error_arcsec",
    "roll_error_arcsec",
    "gyro_bias_error_deg_h",
    "accel_bias_error_ug",
];

/// A noise-free scenario in the southern hemisphere, spinning clockwise, 3 revolutions and a bit.
pub fn south_scenario(wrapped: bool) -> String {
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

/// `solve RECORD` with the south scenario's site and skew, with `--json` if `json`.
pub fn solve_south_record(record: &Path, json: bool) -> Run {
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

/// `solve RECORD --latitude-deg 30` must fail cleanly, naming every one of `needles`.
pub fn solve_fails(record: &Path, needles: &[&str]) -> Run {
    fails(["solve", p(record), "--latitude-deg", "30"], needles)
}

pub fn montecarlo_json(trials: u64, seed: u64, method: &str) -> Value {
    ok(paper_cmd(
        "montecarlo",
        &[
            "--trials",
            &trials.to_string(),
            "--seed",
            &seed.to_string(),
            "--method",
            method,
            "--json",
        ],
    ))
    .json()
}

/// `COMMAND --scenario scenarios/paper.toml EXTRA…`.
pub fn paper_cmd(command: &str, extra: &[&str]) -> Vec<String> {
    let mut args: Vec<String> = [command, "--scenario", p(&paper_scenario())]
        .iter()
        .map(|s| s.to_string())
        .collect();
    args.extend(extra.iter().map(|s| s.to_string()));
    args
}

/// The paper scenario's text with `from` replaced by `to`.
pub fn paper_scenario_with(from: &str, to: &str) -> String {
    fs::read_to_string(paper_scenario())
        .unwrap()
        .replace(from, to)
}

/// Writes the scenario `text` into `dir/name` and returns its path.
pub fn write_scenario(dir: &Path, name: &str, text: &str) -> PathBuf {
    let scenario = dir.join(name);
    fs::write(&scenario, text).unwrap();
    scenario
}

/// `simulate --scenario SCENARIO --out CSV` (the scenario's own seed).
pub fn simulate_to(scenario: &Path, csv: &Path) {
    ok(["simulate", "--scenario", p(scenario), "--out", p(csv)]);
}

/// Simulates `scenario` (noise-free) into `dir/NAME-rate.csv` with the binary, and writes the
/// increment record of the same physical signal into `dir/NAME-dtheta.csv`: the same rows with
/// the gyro column replaced by the exact integral of the gyro's reading over (t_{k−1}, t_k].
///
/// With the platform at α = α₀ + ω·t the reading is g(α) = A + s(α), A its mean (the average of
/// g at α and α + π) and s a sinusoid of unit frequency in α, and for such an s
/// `∫_{m−c}^{m+c} s dα = 2 sin(c)·s(m)`, so `Δθ_k = A·Δt + (2 sin(ωΔt/2)/ω)·s(α at mid-interval)`
/// (northfinder-sim's tests/increments.rs checks this against a Simpson rule).
pub fn rate_and_increment_records(dir: &Path, name: &str, scenario: &str) -> (PathBuf, PathBuf) {
    use northfinder_core::model::Inputs;
    use northfinder_core::units::DEG;
    use northfinder_sim::Scenario;
    use northfinder_solve::{GyroOutput, Record};

    let toml = write_scenario(dir, &format!("{name}.toml"), scenario);
    let rate_csv = dir.join(format!("{name}-rate.csv"));
    simulate_to(&toml, &rate_csv);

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
    assert_eq!(rate.layout.gyro, GyroOutput::Rate);
    let samples: Vec<_> = rate.samples(0, 0).collect();
    let increments: Vec<_> = samples
        .iter()
        .enumerate()
        .map(|(k, s)| {
            let before = if k == 0 {
                s.time - dt
            } else {
                samples[k - 1].time
            };
            northfinder_core::Sample {
                gyro: increment(before, s.time),
                ..*s
            }
        })
        .collect();
    let dtheta_csv = dir.join(format!("{name}-dtheta.csv"));
    Record::pair(increments, GyroOutput::Increment)
        .write_path(&dtheta_csv)
        .unwrap();
    (rate_csv, dtheta_csv)
}
