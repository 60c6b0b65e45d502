//! `northfinder sweep`.

use std::path::{Path, PathBuf};

use anyhow::{anyhow, Context, Result};
use northfinder_core::units::{ARCMIN, ARCSEC};
use northfinder_sim::scenario::keys;
use northfinder_sim::study::stats::Stats;
use northfinder_sim::study::sweep::{self, Point, Sweep, SweepOutcome};
use northfinder_solve::Method;
use serde_json::json;

use crate::{emit, text, MethodArg};

/// Sweep one numeric scenario key through a list of values: a Monte Carlo of each method at
/// each value, its azimuth σ, RMS, bias and 95th percentile of |error| beside the predicted σ
/// (the error budget's, or the Cramér–Rao bound where the budget cannot treat the scenario).
///
/// Every point uses the same seed (common random numbers), so trial i sees the same noise
/// stream at every value and for every method: differences between points are the parameter's,
/// not a new draw's.
#[derive(clap::Args, Debug)]
#[command(group(clap::ArgGroup::new("points").required(true).args(["values", "range"])))]
pub struct Args {
    #[command(flatten)]
    input: crate::ScenarioArgs,
    /// The numeric scenario key to sweep, `table.key` in the file's units
    /// (`sampling.duration_s`, `platform.rate_deg_s`, `site.latitude_deg`, …; a `[[base.motion]]`,
    /// `[[base.sway]]` or `[[base.vibration]]` entry's by its index, `base.motion.0.frequency_hz`,
    /// `base.sway.0.rms_arcsec`).
    #[arg(long, value_name = "KEY")]
    param: String,
    /// The values, comma-separated.
    #[arg(long, value_name = "A,B,C", allow_hyphen_values = true)]
    values: Option<String>,
    /// The values as a range: STEPS points from START to STOP, both included.
    #[arg(long, value_name = "START:STOP:STEPS", allow_hyphen_values = true)]
    range: Option<String>,
    /// Space the range's points geometrically (equal ratios) instead of equally; both ends must
    /// be positive.
    #[arg(long, requires = "range")]
    log: bool,
    /// Trials (simulated records) at each value, for each method.
    #[arg(long)]
    trials: u64,
    /// Methods, comma-separated.
    #[arg(long, value_enum, value_delimiter = ',', default_value = "optimal")]
    method: Vec<MethodArg>,
    /// Seed of every point; trial i uses the random stream (seed, i).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Also write the results as CSV: one row per (value, method), columns named with units.
    #[arg(long, value_name = "FILE")]
    csv: Option<PathBuf>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Plot σ and the predicted σ against the value, per method (SVG or PNG, by extension).
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
}

pub fn run(args: Args) -> Result<()> {
    if args.trials == 0 {
        return Err(anyhow!("--trials must be at least 1"));
    }
    let values = match (&args.values, &args.range) {
        (Some(list), _) => sweep::parse_values(list)?,
        (None, Some(range)) => sweep::parse_range(range, args.log)?,
        (None, None) => unreachable!("clap requires --values or --range"),
    };
    let source = args.input.source()?;
    let sweep = Sweep {
        key: args.param.trim().to_owned(),
        values,
        methods: methods(&args.method),
        trials: args.trials,
        seed: args.seed,
    };
    // Every value's scenario is checked before the first trial (and before the bar appears).
    sweep.scenarios(&source)?;
    let bar = text::Progress::new(sweep.total_trials(), args.json);
    let outcome = sweep.run_with(&source, &|| bar.inc());
    bar.finish();
    let outcome = outcome?;
    if let Some(path) = &args.csv {
        write_csv(path, &outcome)?;
    }
    if args.json {
        emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&to_json(&outcome))?
        ))?;
    } else {
        emit(&table(&outcome))?;
    }
    // After the results are out, so that a plot that fails loses nothing.
    match &args.plot {
        Some(path) => plot(path, &outcome),
        None => Ok(()),
    }
}

/// The `--plot` image: the azimuth σ against the key, one solid line a method (the Monte Carlo)
/// and one dashed line its prediction (the budget or the bound).
fn plot(path: &Path, outcome: &SweepOutcome) -> Result<()> {
    chart(outcome).write(path)?;
    Ok(())
}

/// The sweep's chart: log axes where the values (or the σ) span a decade or more; each method's
/// Monte Carlo σ solid, its prediction dashed in the same colour, and the Cramér–Rao bound as
/// points.
pub fn chart(outcome: &SweepOutcome) -> northfinder_plot::Chart {
    let curves = outcome.curves();
    let spans_decade = |v: &mut dyn Iterator<Item = f64>| {
        let (lo, hi) = v.fold((f64::INFINITY, 0.0f64), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        });
        lo > 0.0 && hi >= 10.0 * lo
    };
    let log_x = spans_decade(&mut outcome.values.iter().copied());
    let log_y = spans_decade(
        &mut curves
            .iter()
            .flat_map(|c| c.sigma.iter().chain(&c.predicted))
            .copied(),
    );
    let name = Path::new(&outcome.file).file_name().map_or_else(
        || outcome.file.clone(),
        |n| n.to_string_lossy().into_owned(),
    );
    let mut chart = northfinder_plot::Chart::new(
        format!("Azimuth σ: {name}, {} trials a point", outcome.trials),
        key_label(&outcome.key),
        "azimuth error σ (′)",
    )
    .log_x(log_x)
    .log_y(log_y);
    for (j, c) in curves.iter().enumerate() {
        let points = |v: &[f64]| {
            c.values
                .iter()
                .zip(v)
                .map(|(x, y)| (*x, y / ARCMIN))
                .collect::<Vec<_>>()
        };
        chart.push(
            northfinder_plot::Series::line(
                format!("{} (Monte Carlo)", c.method.name()),
                points(&c.sigma),
            )
            .colour(j),
        );
        let source = if c.sources.iter().all(|s| s.name() == "budget") {
            "budget"
        } else if c.sources.iter().all(|s| s.name() == "crlb") {
            "Cramér–Rao bound"
        } else {
            "budget or bound"
        };
        chart.push(
            northfinder_plot::Series::dashed(
                format!("{} ({source})", c.method.name()),
                points(&c.predicted),
            )
            .colour(j),
        );
    }
    // The Cramér–Rao bound of the white gyro noise, the floor no method beats (the same for
    // every dynamic method: the first method's points carry it).
    if let Some(first) = outcome.methods.first() {
        let bound: Vec<(f64, f64)> = outcome
            .series(*first)
            .filter(|p| p.crlb > 0.0)
            .map(|p| (p.value, p.crlb / ARCMIN))
            .collect();
        let all_bound = curves
            .iter()
            .all(|c| c.sources.iter().all(|s| s.name() == "crlb"));
        if !bound.is_empty() && !all_bound {
            chart.push(
                northfinder_plot::Series::points("Cramér–Rao bound (white gyro noise)", bound)
                    .colour(curves.len()),
            );
        }
    }
    chart
}

/// An axis label for a scenario key, from the key table: its label, the key as `--param` spells
/// it and its unit (`duration: sampling.duration_s (s)`, `term 0 frequency:
/// base.motion.0.frequency_hz (Hz)`); the key itself if the table has no such key.
pub fn key_label(path: &str) -> String {
    let Some((key, entry)) = keys::find(path) else {
        return path.to_owned();
    };
    let label = match key.list() {
        Some(list) => format!("{} {entry} {}", list.entry, key.label),
        None => key.label.to_owned(),
    };
    match key.unit {
        "" => format!("{label}: {path}"),
        unit => format!("{label}: {path} ({unit})"),
    }
}

/// The methods asked for, each once, in the order first given.
pub fn methods(args: &[MethodArg]) -> Vec<Method> {
    let mut methods: Vec<Method> = Vec::new();
    for m in args.iter().map(|&m| Method::from(m)) {
        if !methods.contains(&m) {
            methods.push(m);
        }
    }
    methods
}

fn stats_json(s: &Stats) -> serde_json::Value {
    json!({
        "mean": s.mean,
        "std": s.std,
        "rms": s.rms,
        "p95_abs": s.p95_abs,
        "max_abs": s.max_abs,
    })
}

fn point_json(p: &Point) -> serde_json::Value {
    json!({
        "value": p.value,
        "method": p.method.name(),
        "azimuth_error_arcmin": stats_json(&p.azimuth.in_unit(ARCMIN)),
        "pitch_error_arcsec": stats_json(&p.pitch.in_unit(ARCSEC)),
        "roll_error_arcsec": stats_json(&p.roll.in_unit(ARCSEC)),
        "predicted_azimuth_sigma_arcmin": p.predicted.sigma / ARCMIN,
        "predicted_source": p.predicted.source.name(),
        "predicted_azimuth_bias_arcmin": p.predicted.bias.map(|b| b / ARCMIN + 0.0),
        "azimuth_crlb_arcmin": p.crlb / ARCMIN,
        "azimuth_reported_sigma_arcmin": p.reported_sigma / ARCMIN,
        "azimuth_within_2sigma_fraction": p.within_2sigma,
        "wall_s": p.wall_s,
    })
}

/// A swept value for the table: six significant digits, trailing zeros dropped (the CSV and the
/// JSON keep every digit).
pub fn significant(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return x.to_string();
    }
    let decimals = (5 - x.abs().log10().floor() as i32).clamp(0, 12) as usize;
    let text = format!("{x:.decimals$}");
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    }
}

fn to_json(o: &SweepOutcome) -> serde_json::Value {
    json!({
        "scenario": o.file,
        "overrides": o.overrides,
        "parameter": o.key,
        "values": o.values,
        "methods": o.methods.iter().map(|m| m.name()).collect::<Vec<_>>(),
        "trials": o.trials,
        "seed": o.seed,
        "points": o.points.iter().map(point_json).collect::<Vec<_>>(),
        "refused": o
            .refused
            .iter()
            .map(|r| json!({"value": r.value, "method": r.method.name(), "reason": r.reason}))
            .collect::<Vec<_>>(),
        "wall_s": o.wall_s,
        "threads": rayon::current_num_threads(),
    })
}

fn table(o: &SweepOutcome) -> String {
    let mut out = String::new();
    outln!(
        out,
        "northfinder sweep: {}, `{}` over {} values, {} trials per point, seed {} (the same for \
         every point)",
        o.file,
        o.key,
        o.values.len(),
        o.trials,
        o.seed
    );
    if !o.overrides.is_empty() {
        outln!(out, "  base overrides: {}", o.overrides.join(" "));
    }
    outln!(out);
    let header = |cells: [&str; 11]| {
        format!(
            "  {:>12} {:<14} {:>9} {:>9} {:>9} {:>9} {:>10} {:<7} {:>9} {:>9} {:>9}\n",
            cells[0],
            cells[1],
            cells[2],
            cells[3],
            cells[4],
            cells[5],
            cells[6],
            cells[7],
            cells[8],
            cells[9],
            cells[10]
        )
    };
    out += &header([
        "value",
        "method",
        "az σ",
        "az RMS",
        "az bias",
        "az p95",
        "predicted",
        "from",
        "rep. σ",
        "pitch σ",
        "roll σ",
    ]);
    out += &header([
        "", "", "(′)", "(′)", "(′)", "(′)", "σ (′)", "", "(′)", "(″)", "(″)",
    ]);
    for (i, &v) in o.values.iter().enumerate() {
        for &m in &o.methods {
            if let Some(r) = o.refusal(i, m) {
                outln!(
                    out,
                    "  {:>12} {:<14} refused: {}",
                    significant(v),
                    m.name(),
                    r.reason
                );
            }
            let Some(p) = o.point(i, m) else { continue };
            row(&mut out, p);
        }
    }
    outln!(out);
    table_notes(&mut out, o);
    out
}

/// One solved point's row.
fn row(out: &mut String, p: &Point) {
    let az = p.azimuth.in_unit(ARCMIN);
    outln!(
        out,
        "  {:>12} {:<14} {:>9.4} {:>9.4} {:>+9.4} {:>9.4} {:>10.4} {:<7} {:>9.4} {:>9.4} {:>9.4}",
        significant(p.value),
        p.method.name(),
        az.std,
        az.rms,
        az.mean + 0.0,
        az.p95_abs,
        p.predicted.sigma / ARCMIN,
        p.predicted.source.name(),
        p.reported_sigma / ARCMIN,
        p.pitch.std / ARCSEC,
        p.roll.std / ARCSEC
    );
}

fn table_notes(out: &mut String, o: &SweepOutcome) {
    outln!(
        out,
        "  az σ, RMS, bias: the azimuth errors' std, root mean square and mean; p95: the 95th \
         percentile of |error|"
    );
    outln!(
        out,
        "  predicted: the error budget's σ (`budget`: its random terms) or, where it cannot be \
         made, the Cramér–Rao bound (`crlb`); rep. σ: the mean of each trial's own σ"
    );
    outln!(
        out,
        "  a sample σ of {} trials is uncertain by ±{:.1}% (1σ); wall time {:.3} s on {} threads",
        o.trials,
        text::sigma_uncertainty_percent(o.trials),
        o.wall_s,
        rayon::current_num_threads()
    );
    if !o.refused.is_empty() {
        outln!(
            out,
            "  refused: {} of {} points, whose records cannot support a solution (left out of \
             the CSV and the plot)",
            o.refused.len(),
            o.values.len() * o.methods.len()
        );
    }
}

/// The `--csv` file: one row per (value, method), in sweep order.
fn write_csv(path: &Path, o: &SweepOutcome) -> Result<()> {
    use std::io::Write;
    // Whole or not at all: a temporary file beside it, renamed over it.
    northfinder_solve::output::write_atomic(path, |w| {
        write!(w, "parameter,value,method,trials,seed")?;
        for (angle, unit) in [
            ("azimuth", "arcmin"),
            ("pitch", "arcsec"),
            ("roll", "arcsec"),
        ] {
            for stat in ["std", "rms", "bias", "p95_abs", "max_abs"] {
                write!(w, ",{angle}_{stat}_{unit}")?;
            }
        }
        writeln!(
            w,
            ",predicted_azimuth_sigma_arcmin,predicted_source,predicted_azimuth_bias_arcmin,\
             azimuth_crlb_arcmin,\
             azimuth_reported_sigma_arcmin,azimuth_within_2sigma_fraction,wall_s"
        )?;
        for p in &o.points {
            write!(
                w,
                "{},{},{},{},{}",
                o.key,
                p.value,
                p.method.name(),
                o.trials,
                o.seed
            )?;
            for s in [
                p.azimuth.in_unit(ARCMIN),
                p.pitch.in_unit(ARCSEC),
                p.roll.in_unit(ARCSEC),
            ] {
                write!(
                    w,
                    ",{},{},{},{},{}",
                    s.std, s.rms, s.mean, s.p95_abs, s.max_abs
                )?;
            }
            writeln!(
                w,
                ",{},{},{},{},{},{},{}",
                p.predicted.sigma / ARCMIN,
                p.predicted.source.name(),
                p.predicted
                    .bias
                    .map_or(String::new(), |b| (b / ARCMIN + 0.0).to_string()),
                p.crlb / ARCMIN,
                p.reported_sigma / ARCMIN,
                p.within_2sigma,
                p.wall_s
            )?;
        }
        w.flush()
    })
    .with_context(|| format!("cannot write CSV file `{}`", path.display()))
}
