//! `northfinder simulate`.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Context, Result};
use northfinder_sim::simulate::{rng, Simulator};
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
}

pub fn run(args: Args) -> Result<()> {
    let scenario = args.input.read()?;
    let sim = Simulator::new(&scenario);
    // Written as generated, a row at a time: a record of any length in bounded memory.
    let rows = sim.readings(rng(args.seed, 0));
    match &args.out {
        Some(path) => write_rows_path(path, sim.layout(), rows)?,
        None => write_rows(std::io::stdout().lock(), sim.layout(), rows)
            .context("cannot write the record to standard output")?,
    }
    if let Some(path) = &args.truth {
        // The truth in the scenario's own units, as written in the file.
        let (v, g, a) = (&scenario.vehicle, &scenario.gyro, &scenario.accelerometer);
        let truth = json!({
            "azimuth_deg": v.azimuth_deg,
            "pitch_deg": v.pitch_deg,
            "roll_deg": v.roll_deg,
            "gyro_bias_deg_h": g.constant_drift_deg_h,
            "accel_bias_ug": a.constant_bias_ug,
            "latitude_deg": scenario.site.latitude_deg,
            "height_m": scenario.site.height_m,
            "gyro_skew_deg": g.skew_deg,
            "accel_skew_deg": a.skew_deg,
            "seed": args.seed,
        });
        write_atomic(path, |w| {
            serde_json::to_writer_pretty(&mut *w, &truth)?;
            writeln!(w)
        })
        .with_context(|| format!("cannot write truth file `{}`", path.display()))?;
    }
    Ok(())
}
