//! `northfinder table3`.

use std::path::PathBuf;

use anyhow::{anyhow, Result};
use northfinder_core::angle::wrap_pi;
use northfinder_core::units::{ARCMIN, ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::study::montecarlo::{self, Outcome, Trial};
use northfinder_sim::study::stats::Stats;
use northfinder_sim::Scenario;
use northfinder_solve::Method;
use serde_json::json;

use crate::{emit, text};

/// The paper's Table 3: ten groups (simulated records) of the paper scenario solved with the
/// paper's method, each group's estimated azimuth, pitch, roll, gyro constant drift and
/// accelerometer constant bias with its attitude errors, then their mean and std.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (TOML, data-sheet units; see scenarios/README.md).
    #[arg(long, value_name = "FILE", default_value = "scenarios/paper.toml")]
    scenario: PathBuf,
    /// Override a scenario key, `table.key=value` (as for `montecarlo`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// Seed; group k is Monte Carlo trial k − 1 of this seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Number of groups (the paper's table has ten).
    #[arg(long, default_value_t = 10)]
    groups: u64,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

/// The columns: estimates (°, °, °, °/h, µg), then errors (′, ″, ″).
const COLUMNS: usize = 8;

pub fn run(args: Args) -> Result<()> {
    if args.groups == 0 {
        return Err(anyhow!("--groups must be at least 1"));
    }
    let scenario = Scenario::read_path_with(&args.scenario, &args.set)?;
    let bar = text::Progress::new(args.groups, args.json);
    let outcome = montecarlo::run_with(&scenario, Method::Paper, args.groups, args.seed, &|| {
        bar.inc()
    });
    bar.finish();
    let outcome = outcome?;
    let summary = Summary::of(&outcome, &scenario);
    if args.json {
        emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&to_json(&args, &scenario, &summary))?
        ))
    } else {
        emit(&table(&args, &scenario, &summary))
    }
}

/// One group's row, in the table's units.
fn row(t: &Trial) -> [f64; COLUMNS] {
    let a = &t.solution.attitude;
    [
        a.azimuth / DEG,
        a.pitch / DEG,
        a.roll / DEG,
        t.solution.gyro_drift / DEG_PER_HOUR,
        t.solution.accel_bias / MICRO_G,
        t.azimuth_error / ARCMIN,
        t.pitch_error / ARCSEC,
        t.roll_error / ARCSEC,
    ]
}

/// The rows and their mean and std.
struct Summary {
    rows: Vec<[f64; COLUMNS]>,
    mean: [f64; COLUMNS],
    std: [f64; COLUMNS],
}

impl Summary {
    fn of(o: &Outcome, scenario: &Scenario) -> Self {
        let rows: Vec<_> = o.trials.iter().map(row).collect();
        let mut mean = [0.0; COLUMNS];
        let mut std = [0.0; COLUMNS];
        for c in 0..COLUMNS {
            let s = Stats::of(rows.iter().map(|r| r[c])).expect("at least one group");
            (mean[c], std[c]) = (s.mean, s.std);
        }
        // The estimated attitude's mean is the truth plus the mean error (an azimuth near north
        // would otherwise average 0.1° and 359.9° to 180°); its std is the error's.
        let v = &scenario.vehicle;
        let az = text::stats_of(&o.trials, |t| t.azimuth_error, DEG);
        mean[0] = (wrap_pi(v.azimuth_deg * DEG + az.mean * DEG) / DEG).rem_euclid(360.0);
        std[0] = az.std;
        Self { rows, mean, std }
    }
}

fn table(args: &Args, scenario: &Scenario, s: &Summary) -> String {
    let mut out = String::new();
    outln!(
        out,
        "northfinder table3: {}, paper method, {} groups, seed {} (the paper's Table 3)",
        args.scenario.display(),
        s.rows.len(),
        args.seed
    );
    outln!(out, "{}", text::truth_line(scenario));
    outln!(out);
    let head = |cells: [&str; COLUMNS + 1]| {
        let mut line = format!("  {:>5}", cells[0]);
        for (i, c) in cells[1..].iter().enumerate() {
            line += &format!(" {:>w$}", c, w = WIDTHS[i]);
        }
        line + "\n"
    };
    out += &head([
        "group",
        "azimuth",
        "pitch",
        "roll",
        "gyro drift",
        "accel bias",
        "azimuth err",
        "pitch err",
        "roll err",
    ]);
    out += &head([
        "", "(°)", "(°)", "(°)", "(°/h)", "(µg)", "(′)", "(″)", "(″)",
    ]);
    let line = |label: &str, v: &[f64; COLUMNS]| {
        let mut line = format!("  {label:>5}");
        for (i, x) in v.iter().enumerate() {
            line += &format!(" {:>w$.p$}", x + 0.0, w = WIDTHS[i], p = DECIMALS[i]);
        }
        line + "\n"
    };
    for (k, r) in s.rows.iter().enumerate() {
        out += &line(&(k + 1).to_string(), r);
    }
    outln!(
        out,
        "  {}",
        "-".repeat(5 + WIDTHS.iter().map(|w| w + 1).sum::<usize>())
    );
    out += &line("mean", &s.mean);
    out += &line("std", &s.std);
    out
}

const WIDTHS: [usize; COLUMNS] = [11, 9, 9, 11, 11, 12, 10, 10];
const DECIMALS: [usize; COLUMNS] = [5, 5, 5, 5, 3, 4, 4, 4];

/// The keys of a row in JSON.
const KEYS: [&str; COLUMNS] = [
    "azimuth_deg",
    "pitch_deg",
    "roll_deg",
    "gyro_bias_deg_h",
    "accel_bias_ug",
    "azimuth_error_arcmin",
    "pitch_error_arcsec",
    "roll_error_arcsec",
];

fn object(v: &[f64; COLUMNS]) -> serde_json::Map<String, serde_json::Value> {
    KEYS.iter()
        .zip(v)
        .map(|(k, x)| ((*k).to_owned(), json!(x)))
        .collect()
}

fn to_json(args: &Args, scenario: &Scenario, s: &Summary) -> serde_json::Value {
    let v = &scenario.vehicle;
    let groups: Vec<_> = s
        .rows
        .iter()
        .enumerate()
        .map(|(k, r)| {
            let mut o = object(r);
            o.insert("group".into(), json!(k + 1));
            serde_json::Value::Object(o)
        })
        .collect();
    json!({
        "scenario": args.scenario.display().to_string(),
        "method": Method::Paper.name(),
        "seed": args.seed,
        "truth": {
            "azimuth_deg": v.azimuth_deg,
            "pitch_deg": v.pitch_deg,
            "roll_deg": v.roll_deg,
            "gyro_bias_deg_h": scenario.gyro.constant_drift_deg_h,
            "accel_bias_ug": scenario.accelerometer.constant_bias_ug,
        },
        "groups": groups,
        "mean": object(&s.mean),
        "std": object(&s.std),
    })
}
