//! `northfinder montecarlo`.

use anyhow::{anyhow, Result};
use northfinder_core::units::{ARCMIN, ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::study::budget::Budget;
use northfinder_sim::study::montecarlo::{self, Outcome};
use northfinder_sim::study::stats::Stats;
use northfinder_sim::Scenario;
use northfinder_solve::Method;
use serde_json::json;

use crate::{emit, text, MethodArg};

/// Run a Monte Carlo of a scenario: simulate and solve N records, summarise the errors.
///
/// Errors are estimate − truth; the azimuth error is wrapped to (−180°, 180°].
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    input: crate::ScenarioArgs,
    /// Number of trials (simulated records).
    #[arg(long)]
    trials: u64,
    /// Seed; trial i uses the random stream (seed, i), whatever the number of threads.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Solution method.
    #[arg(long, value_enum, default_value_t = MethodArg::Optimal)]
    method: MethodArg,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Trials listed one per row in the table (the statistics always cover all of them).
    #[arg(long, default_value_t = 20)]
    rows: usize,
    /// Also write every trial to this CSV: its truth, its estimate, its own σ and its errors
    /// (columns named with their units).
    #[arg(long, value_name = "FILE")]
    per_trial: Option<std::path::PathBuf>,
    /// Also draw a histogram of the trials' azimuth errors (arcminutes, ′) with its normal fit
    /// (mean and σ in the legend) into this image; its extension chooses the format: .svg or
    /// .png.
    #[arg(long, value_name = "FILE")]
    histogram: Option<std::path::PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    if args.trials == 0 {
        return Err(anyhow!("--trials must be at least 1"));
    }
    if let Some(path) = &args.histogram {
        // A wrong extension is said before the trials run.
        northfinder_plot::Format::of_path(path)?;
    }
    let scenario = args.input.read()?;
    let method = Method::from(args.method);
    let bar = text::Progress::new(args.trials, args.json);
    let outcome = montecarlo::run_with(&scenario, method, args.trials, args.seed, &|| bar.inc());
    bar.finish();
    let outcome = outcome?;
    // The prediction is a courtesy: a scenario it cannot treat still gets its Monte Carlo.
    let predicted = northfinder_sim::study::budget::budget(&scenario, method).ok();
    if let Some(path) = &args.per_trial {
        write_trials(path, &outcome, &scenario)?;
    }
    if let Some(path) = &args.histogram {
        histogram(&outcome, &args.input.scenario).write(path)?;
    }
    if args.json {
        let name = args.input.scenario.display().to_string();
        let json =
            serde_json::to_string_pretty(&summary_json(&outcome, predicted.as_ref(), &name))?;
        emit(&format!("{json}\n"))
    } else {
        emit(&table(&outcome, &predicted, &args, &scenario))
    }
}

/// What `montecarlo --json` prints of a Monte Carlo of the scenario named `scenario` (and the
/// Python package's `montecarlo` returns as its summary), with the budget's prediction.
pub fn summary_json(o: &Outcome, b: Option<&Budget>, scenario: &str) -> serde_json::Value {
    let crlb = o.azimuth_crlb / ARCMIN;
    json!({
        "scenario": scenario,
        "trials": o.trials.len(),
        "method": o.method.name(),
        "seed": o.seed,
        "azimuth_error_arcmin": o.azimuth.in_unit(ARCMIN),
        "pitch_error_arcsec": o.pitch.in_unit(ARCSEC),
        "roll_error_arcsec": o.roll.in_unit(ARCSEC),
        "gyro_bias_error_deg_h": o.gyro_drift.in_unit(DEG_PER_HOUR),
        "accel_bias_error_ug": o.accel_bias.in_unit(MICRO_G),
        "azimuth_crlb_arcmin": crlb,
        "azimuth_expected_sigma_arcmin": expected_sigma(o.method, crlb),
        "azimuth_reported_sigma_arcmin": o.azimuth_reported_sigma / ARCMIN,
        "azimuth_budget_sigma_arcmin": b.map(|b| b.sigma() / ARCMIN),
        "azimuth_budget_bias_arcmin": b.map(|b| b.bias() / ARCMIN + 0.0),
        "azimuth_within_2sigma_fraction": o.azimuth_within_2sigma,
        "base_motion_warned_fraction": o.base_motion_warned,
        "sway_warned_fraction": o.sway_warned,
        "tapered_fraction": o.tapered,
        "wall_s": o.wall_s,
        "threads": rayon::current_num_threads(),
    })
}

/// The azimuth σ white gyro noise alone predicts for the method: the bound times the method's
/// factor ([`Method::white_noise_factor`]).
pub fn expected_sigma(method: Method, crlb: f64) -> f64 {
    crlb * method.white_noise_factor()
}

fn table(o: &Outcome, b: &Option<Budget>, args: &Args, scenario: &Scenario) -> String {
    let mut out = String::new();
    outln!(
        out,
        "northfinder montecarlo: {}, {} method, {} trials, seed {}",
        args.input.scenario.display(),
        o.method.name(),
        o.trials.len(),
        o.seed
    );
    outln!(out, "{}", text::truth_line(scenario));
    outln!(out);
    outln!(
        out,
        "  {:>6} {:>14} {:>14} {:>14} {:>16} {:>16}",
        "group",
        "azimuth err",
        "pitch err",
        "roll err",
        "gyro drift",
        "accel bias"
    );
    outln!(
        out,
        "  {:>6} {:>14} {:>14} {:>14} {:>16} {:>16}",
        "",
        "(′)",
        "(″)",
        "(″)",
        "(°/h)",
        "(µg)"
    );
    let row = |label: &str, v: [f64; 5]| {
        format!(
            "  {:>6} {:>14.4} {:>14.4} {:>14.4} {:>16.6} {:>16.3}\n",
            label, v[0], v[1], v[2], v[3], v[4]
        )
    };
    for t in o.trials.iter().take(args.rows) {
        out += &row(
            &(t.index + 1).to_string(),
            [
                t.azimuth_error / ARCMIN,
                t.pitch_error / ARCSEC,
                t.roll_error / ARCSEC,
                t.solution.gyro_drift / DEG_PER_HOUR,
                t.solution.accel_bias / MICRO_G,
            ],
        );
    }
    if o.trials.len() > args.rows {
        outln!(
            out,
            "  {:>6} ({} more trials; --rows N lists more)",
            "…",
            o.trials.len() - args.rows
        );
    }
    // The drift columns hold estimates, so their statistics are those of the estimates:
    // the errors' shifted by the truth (std and max are taken of the estimates themselves).
    let gyro = text::stats_of(&o.trials, |t| t.solution.gyro_drift, DEG_PER_HOUR);
    let accel = text::stats_of(&o.trials, |t| t.solution.accel_bias, MICRO_G);
    let (az, pitch, roll) = (
        o.azimuth.in_unit(ARCMIN),
        o.pitch.in_unit(ARCSEC),
        o.roll.in_unit(ARCSEC),
    );
    outln!(out, "  {}", "-".repeat(86));
    for (label, pick) in [
        ("mean", (|s: &Stats| s.mean) as fn(&Stats) -> f64),
        ("std", |s: &Stats| s.std),
        ("RMS", |s: &Stats| s.rms),
        ("max", |s: &Stats| s.max_abs),
    ] {
        out += &row(
            label,
            [
                pick(&az),
                pick(&pitch),
                pick(&roll),
                pick(&gyro),
                pick(&accel),
            ],
        );
    }
    let crlb = o.azimuth_crlb / ARCMIN;
    outln!(out);
    outln!(
        out,
        "  azimuth σ {:.4}′ against the Cramér–Rao bound {:.4}′ (white gyro noise, tilt known); \
         expected for this method {:.4}′",
        az.std,
        crlb,
        expected_sigma(o.method, crlb)
    );
    if let Some(b) = b {
        outln!(
            out,
            "  budget (`northfinder budget`): σ {:.4}′, bias {:+.4}′ (encoder noise, jitter and \
             spin-up not in it)",
            b.sigma() / ARCMIN,
            b.bias() / ARCMIN + 0.0
        );
    }
    outln!(
        out,
        "  each trial's own σ: {:.4}′ on average; |error| < 2σ in {:.1}% of trials (95.4% if honest)",
        o.azimuth_reported_sigma / ARCMIN,
        100.0 * o.azimuth_within_2sigma
    );
    if o.base_motion_warned > 0.0 {
        outln!(
            out,
            "  base motion: {:.1}% of trials would be warned by `solve` (the gyro's σ beyond 3× \
             what its white noise alone would give)",
            100.0 * o.base_motion_warned
        );
    }
    if o.sway_warned > 0.0 {
        outln!(
            out,
            "  base motion at twice the rotation frequency: {:.1}% of trials would be warned by \
             `solve` (a line at three times it)",
            100.0 * o.sway_warned
        );
    }
    if let Some(window) = scenario.window {
        outln!(
            out,
            "  window: {} in every trial (`--window`)",
            match window {
                northfinder_core::window::Window::Tapered => "tapered",
                _ => "rectangular",
            }
        );
    } else if o.tapered > 0.0 {
        outln!(
            out,
            "  window: tapered in {:.1}% of trials (where the record showed the rectangular one's \
             heading σ the larger by {:.0}%), rectangular in the others",
            100.0 * o.tapered,
            100.0 * (northfinder_core::window::PREFERENCE - 1.0)
        );
    }
    outln!(
        out,
        "  max |azimuth error| {:.4}′; wall time {:.3} s on {} threads",
        az.max_abs,
        o.wall_s,
        rayon::current_num_threads()
    );
    out
}

/// The `--histogram` image: the trials' azimuth errors in arcminutes, with their normal fit.
pub fn histogram(o: &Outcome, scenario: &std::path::Path) -> northfinder_plot::Histogram {
    let name = scenario.file_name().map_or_else(
        || scenario.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    northfinder_plot::Histogram::new(
        format!(
            "Azimuth errors: {name}, {} method, {} trials, seed {}",
            o.method.name(),
            o.trials.len(),
            o.seed
        ),
        "azimuth error, estimate − truth (′)",
        o.trials.iter().map(|t| t.azimuth_error / ARCMIN),
    )
    .unit("′")
}

/// The `--per-trial` CSV: one row a trial, in trial order.
fn write_trials(path: &std::path::Path, o: &Outcome, scenario: &Scenario) -> Result<()> {
    use anyhow::Context;
    use std::io::Write;
    // Whole or not at all: a temporary file beside it, renamed over it.
    northfinder_solve::output::write_atomic(path, |w| {
        let v = &scenario.vehicle;

        writeln!(
            w,
            "trial,truth_azimuth_deg,truth_pitch_deg,truth_roll_deg,azimuth_deg,pitch_deg,roll_deg,\
             azimuth_sigma_arcmin,pitch_sigma_arcsec,roll_sigma_arcsec,azimuth_error_arcmin,\
             pitch_error_arcsec,roll_error_arcsec,gyro_bias_deg_h,accel_bias_ug,\
             gyro_bias_error_deg_h,accel_bias_error_ug,revolutions"
        )?;
        for t in &o.trials {
            let (a, s) = (&t.solution.attitude, &t.solution.sigma);
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                t.index,
                v.azimuth_deg,
                v.pitch_deg,
                v.roll_deg,
                a.azimuth / DEG,
                a.pitch / DEG,
                a.roll / DEG,
                s.azimuth / ARCMIN,
                s.pitch / ARCSEC,
                s.roll / ARCSEC,
                t.azimuth_error / ARCMIN,
                t.pitch_error / ARCSEC,
                t.roll_error / ARCSEC,
                t.solution.gyro_drift / DEG_PER_HOUR,
                t.solution.accel_bias / MICRO_G,
                t.gyro_drift_error / DEG_PER_HOUR,
                t.accel_bias_error / MICRO_G,
                t.solution.demodulation.revolutions
            )?;
        }
        w.flush()
    })
    .with_context(|| format!("cannot write per-trial file `{}`", path.display()))
}
