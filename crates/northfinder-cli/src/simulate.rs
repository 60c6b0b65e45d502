//! `northfinder simulate`.

use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use northfinder_sim::campaign;
use northfinder_sim::simulate::{rng, Simulator};
use northfinder_sim::Scenario;
use northfinder_solve::output::write_atomic;
use northfinder_solve::record::{write_rows, write_rows_path};
use serde_json::json;

/// Simulate a record of a scenario and write it as CSV.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    input: crate::ScenarioArgs,
    /// Seed of the noise (the record equals Monte Carlo trial 0 of this seed).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Where to write the record CSV (default: standard output).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Where to write the truth as JSON: azimuth_deg, pitch_deg, roll_deg, gyro_bias_deg_h,
    /// accel_bias_ug, latitude_deg, height_m, gyro_skew_deg, accel_skew_deg.
    #[arg(long, value_name = "FILE")]
    truth: Option<PathBuf>,
    /// Simulate the scenario's calibration campaign (`[[campaign.position]]`) into DIR: a record
    /// per position (`position-01.csv`, …; position k is trial k of the seed, its noise fresh,
    /// the instrument's errors the same), `manifest.toml` (which record was taken at which known
    /// heading, tilt, spin rate and length) and `truth.toml` (the scenario the records were made
    /// from: every instrument error in it).
    #[arg(long, value_name = "DIR", conflicts_with_all = ["out", "truth"])]
    campaign: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    if args.input.calibration.is_some() {
        anyhow::bail!(
            "simulate writes records as the instrument makes them: --calibration applies to \
             solving them (solve, montecarlo, sweep, budget, report, design)"
        );
    }
    let scenario = args.input.read()?;
    if let Some(dir) = &args.campaign {
        let name = args.input.scenario.display().to_string();
        return campaign(&scenario, &name, dir, args.seed);
    }
    let sim = Simulator::new(&scenario);
    // Written as generated, a row at a time: a record of any length in bounded memory.
    let rows = sim.readings(rng(args.seed, 0));
    match &args.out {
        Some(path) => write_rows_path(path, sim.layout(), rows)?,
        None => write_rows(std::io::stdout().lock(), sim.layout(), rows)
            .context("cannot write the record to standard output")?,
    }
    if let Some(path) = &args.truth {
        let truth = truth_json(&scenario, args.seed);
        write_atomic(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &truth)?;
            writeln!(w)
        })
        .with_context(|| format!("cannot write truth file `{}`", path.display()))?;
    }
    Ok(())
}

/// What `simulate --truth` writes (and the Python package's `simulate` returns beside the
/// record): the truth in the scenario's own units, as written in its file.
pub fn truth_json(scenario: &Scenario, seed: u64) -> serde_json::Value {
    let (v, g, a) = (&scenario.vehicle, &scenario.gyro, &scenario.accelerometer);
    json!({
        "azimuth_deg": v.azimuth_deg,
        "pitch_deg": v.pitch_deg,
        "roll_deg": v.roll_deg,
        "gyro_bias_deg_h": g.constant_drift_deg_h,
        "accel_bias_ug": a.constant_bias_ug,
        "latitude_deg": scenario.site.latitude_deg,
        "height_m": scenario.site.height_m,
        "gyro_skew_deg": g.skew_deg,
        "accel_skew_deg": a.skew_deg,
        "seed": seed,
    })
}

/// `--campaign DIR`: every position's record, the manifest and the truth.
fn campaign(scenario: &Scenario, name: &str, dir: &Path, seed: u64) -> Result<()> {
    if scenario.campaign.is_empty() {
        anyhow::bail!(
            "scenario `{name}` has no `[[campaign.position]]`: there is no campaign to simulate \
             into `{}`",
            dir.display()
        );
    }
    let positions = campaign::positions(scenario)?;
    std::fs::create_dir_all(dir)
        .with_context(|| format!("cannot make the campaign directory `{}`", dir.display()))?;
    let width = positions.len().to_string().len().max(2);
    let mut entries = Vec::new();
    for (k, s) in positions.iter().enumerate() {
        let record = format!("position-{:0width$}.csv", k + 1);
        let sim = Simulator::new(s);
        write_rows_path(
            &dir.join(&record),
            sim.layout(),
            sim.readings(rng(seed, k as u64)),
        )?;
        entries.push(campaign::Entry::of(s, record));
    }
    let mut truth = scenario.clone();
    truth.campaign = Default::default();
    let truth_text = format!(
        "# The truth of the campaign in manifest.toml: the scenario its records were made from\n\
         # (`{name}`, its overrides applied), every instrument error in it.\n{}",
        toml::to_string(&truth)?
    );
    write_text(&dir.join(TRUTH), &truth_text)?;
    let manifest = campaign::Manifest {
        version: campaign::MANIFEST_VERSION,
        scenario: name.to_owned(),
        seed,
        truth: TRUTH.to_owned(),
        sample_rate_hz: scenario.sampling.rate_hz,
        headings: campaign::HeadingsSpec::Absolute,
        position: entries,
    };
    let manifest_text = format!(
        "# A calibration campaign simulated by `northfinder simulate --campaign`: each record\n\
         # beside this file, at its known position (degrees, °/s, s).\n{}",
        toml::to_string(&manifest)?
    );
    write_text(&dir.join(MANIFEST), &manifest_text)
}

/// The campaign's manifest, in its directory.
pub const MANIFEST: &str = "manifest.toml";

/// The campaign's truth, in its directory.
pub const TRUTH: &str = "truth.toml";

fn write_text(path: &Path, text: &str) -> Result<()> {
    write_atomic(path, |w| w.write_all(text.as_bytes()))
        .with_context(|| format!("cannot write `{}`", path.display()))
}
