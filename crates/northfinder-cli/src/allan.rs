//! `northfinder allan`: the Allan deviation of a static sensor log and its IEEE Std 952 terms.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use northfinder_core::units::{ARCSEC, DEG_PER_HOUR};
use northfinder_plot::{Chart, Panels, Series, Style};
use northfinder_sim::study::allan::log::{analyse_path, Analysis, Column, Kind};
use northfinder_sim::study::allan::terms::{self, Band, Fit, Reading, Term};
use northfinder_solve::output::write_atomic;
use serde_json::{json, Value};

use crate::emit;

/// The Allan deviation of a static sensor log, with the IEEE Std 952 noise terms read off it.
///
/// The log is CSV with `time_s` and sensor columns whose names end in their unit: `_rad_s` a
/// rate, `_rad` an angle increment per sample, `_m_s2` an acceleration (a north-finder record
/// taken with the platform still is one). The overlapping Allan deviation is computed in one
/// pass in bounded memory, at log-spaced τ, each with its 95% interval from the equivalent
/// degrees of freedom (NIST SP 1065); gyros in °/h, accelerometers in µg. The terms are fitted
/// to the whole curve and each read, with its 95% interval, where it is seen best; a term the log
/// is too short or too noisy to show is reported as not seen.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The log (CSV; `-` reads standard input).
    pub log: PathBuf,
    /// Analyse only this column (repeatable; default: every sensor column).
    #[arg(long, value_name = "NAME")]
    pub column: Vec<String>,
    /// Averaging times per decade.
    #[arg(long, default_value_t = 10, value_name = "N",
          value_parser = clap::value_parser!(u16).range(1..=100))]
    pub per_decade: u16,
    /// Print one JSON object instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Write the curves to this CSV file (column, tau_s, adev, lo, hi, edf, unit).
    #[arg(long, value_name = "FILE")]
    pub csv: Option<PathBuf>,
    /// Plot the curves, their bands and the fitted terms (SVG or PNG by extension).
    #[arg(long, value_name = "FILE")]
    pub plot: Option<PathBuf>,
    /// Write the fitted terms as a scenario's `[gyro]` and `[accelerometer]` keys (TOML).
    #[arg(long, value_name = "FILE")]
    pub scenario_out: Option<PathBuf>,
}

/// A term as a scenario spells it: its key and the factor from the curve's unit (°/h or µg,
/// times the term's power of s) to the key's.
pub fn key(kind: Kind, term: Term) -> (&'static str, f64) {
    if kind.is_gyro() {
        match term {
            // Q in °/h·s is arcsec; a counter of pulse q has Q = q/√12.
            Term::Quantization => ("pulse_arcsec", 12f64.sqrt()),
            // °/h·√s → °/√h: 1 °/√h = 60 °/h·√s.
            Term::RandomWalk => ("angle_random_walk_deg_rt_h", 1.0 / 60.0),
            Term::BiasInstability => ("bias_instability_deg_h", 1.0),
            // °/h/√s → °/h/√h.
            Term::RateRandomWalk => ("rate_random_walk_deg_h_rt_h", 60.0),
            // °/h/s → °/h/h.
            Term::RateRamp => ("rate_ramp_deg_h_h", 3600.0),
        }
    } else {
        match term {
            Term::Quantization => ("quantization_ug_s", 1.0),
            // µg·√s is µg/√Hz.
            Term::RandomWalk => ("velocity_random_walk_ug_rt_hz", 1.0),
            Term::BiasInstability => ("bias_instability_ug", 1.0),
            Term::RateRandomWalk => ("rate_random_walk_ug_rt_s", 1.0),
            Term::RateRamp => ("rate_ramp_ug_s", 1.0),
        }
    }
}

/// The scenario keys `--scenario-out` writes, for each kind.
fn scenario_keys(kind: Kind) -> &'static [Term] {
    match kind {
        Kind::Increment => &[
            Term::Quantization,
            Term::RandomWalk,
            Term::BiasInstability,
            Term::RateRandomWalk,
        ],
        Kind::Rate => &[
            Term::RandomWalk,
            Term::BiasInstability,
            Term::RateRandomWalk,
        ],
        Kind::Acceleration => &[Term::RandomWalk, Term::BiasInstability],
    }
}

pub fn run(args: Args) -> Result<()> {
    let name = args.log.display().to_string();
    let bar = progress(args.json);
    let tick = |rows: u64| {
        if let Some(bar) = &bar {
            bar.set_position(rows);
        }
    };
    let (analysis, fits) = analyse(&args.log, &args.column, args.per_decade, tick)?;
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    if let Some(path) = &args.csv {
        write_csv(path, &analysis, &fits)?;
    }
    if let Some(path) = &args.plot {
        plot(&name, &analysis, &fits).write(path)?;
    }
    if let Some(path) = &args.scenario_out {
        let text = scenario_text(&name, &analysis, &fits)?;
        write_atomic(path, |w| w.write_all(text.as_bytes()))
            .with_context(|| format!("cannot write `{}`", path.display()))?;
    }
    for w in &analysis.warnings {
        if !args.json {
            eprintln!("northfinder: warning: {w}");
        }
    }
    if args.json {
        emit(&format!(
            "{}\n",
            serde_json::to_string_pretty(&allan_json(&name, &analysis, &fits))?
        ))
    } else {
        emit(&table(&name, &analysis, &fits))
    }
}

/// The Allan deviation of the log at `log` (its `columns`, or every sensor column), at
/// `per_decade` τ a decade, with the terms fitted to each column's curve; `tick(rows)` is told
/// of the rows read so far.
pub fn analyse(
    log: &Path,
    columns: &[String],
    per_decade: u16,
    tick: impl FnMut(u64),
) -> Result<(Analysis, Vec<Fit>)> {
    let analysis = analyse_path(log, columns, usize::from(per_decade), tick)?;
    let mut warnings = analysis.warnings.clone();
    let fits: Vec<Fit> = analysis
        .columns
        .iter()
        .map(|c| {
            let from = rounded_below(c);
            if let (Some(l), true) = (c.lattice, from > 0.0) {
                let from = if from.is_finite() {
                    format!("below τ = {} s", format_tau(from))
                } else {
                    "at every τ of this log".to_string()
                };
                warnings.push(format!(
                    "column `{}` counts pulses of {:.4}″ ({:.3e} a sample): {from} its rounding \
                     could hold a quarter of the variance, so no term is read there; the pulse \
                     is read from the lattice",
                    c.name,
                    l.pulse / ARCSEC,
                    l.per_sample,
                ));
            }
            // A counter's rounding, Q = q/√12, in °/h·s = arcsec.
            let q = c.lattice.map_or(0.0, |l| l.pulse / ARCSEC / 12f64.sqrt());
            let mut known = [0.0; 5];
            known[Term::Quantization as usize] = q * q;
            let mut fit = terms::fit_with(&c.points, analysis.rows as usize, from, known);
            if c.lattice.is_some() {
                fit.terms[Term::Quantization as usize] = Some(Reading {
                    value: q,
                    lo: q,
                    hi: q,
                    tau: analysis.dt,
                    share: f64::NAN,
                });
            }
            fit
        })
        .collect();
    let analysis = Analysis {
        warnings,
        ..analysis
    };
    Ok((analysis, fits))
}

/// Where a pulse counter's rounding stops shaping the curve: above the last τ at which its
/// white-rounding level ([`northfinder_sim::study::allan::log::Lattice::rounding`]) exceeds
/// half the measured deviation (a quarter of the variance); 0 for a column without a lattice.
fn rounded_below(c: &Column) -> f64 {
    let Some(l) = c.lattice else { return 0.0 };
    let rounded = |p: &northfinder_sim::study::allan::Point| {
        l.rounding(p.tau) / DEG_PER_HOUR > 0.5 * p.deviation
    };
    match c.points.iter().rposition(rounded) {
        None => 0.0,
        Some(last) => c.points.get(last + 1).map_or(f64::INFINITY, |p| p.tau),
    }
}

/// A spinner counting rows on stderr, when it is a terminal and the output is not JSON.
fn progress(json: bool) -> Option<ProgressBar> {
    if json || !std::io::stderr().is_terminal() {
        return None;
    }
    let style = ProgressStyle::with_template("{spinner} [{elapsed_precise}] {human_pos} rows read")
        .unwrap_or_else(|_| ProgressStyle::default_spinner());
    Some(ProgressBar::no_length().with_style(style))
}

fn reading_json(r: Option<Reading>, factor: f64) -> Value {
    match r {
        Some(r) if r.share.is_nan() => json!({
            "value": r.value * factor,
            "lo": r.lo * factor,
            "hi": r.hi * factor,
            "from": "lattice",
        }),
        Some(r) => json!({
            "value": r.value * factor,
            "lo": r.lo * factor,
            "hi": r.hi * factor,
            "tau_s": r.tau,
            "share": r.share,
            "from": "curve",
        }),
        None => Value::Null,
    }
}

fn column_json(c: &Column, fit: &Fit) -> Value {
    let adev: Vec<Value> = fit
        .bands
        .iter()
        .map(|b| {
            json!({
                "tau_s": b.point.tau,
                "adev": b.point.deviation,
                "lo": b.lo,
                "hi": b.hi,
                "edf": b.edf,
            })
        })
        .collect();
    let terms: serde_json::Map<String, Value> = Term::ALL
        .iter()
        .map(|&t| {
            let (k, f) = key(c.kind, t);
            (k.to_string(), reading_json(fit.term(t), f))
        })
        .collect();
    json!({ "column": c.name, "unit": c.kind.unit(), "adev": adev, "terms": terms })
}

/// The JSON: `columns` (each `{column, unit, adev, terms}`), and, where one column is
/// analysed, its `adev` and `terms` at the top level too.
/// (`allan --json`, and what the Python package's `allan` returns.)
pub fn allan_json(name: &str, a: &Analysis, fits: &[Fit]) -> Value {
    let columns: Vec<Value> = a
        .columns
        .iter()
        .zip(fits)
        .map(|(c, f)| column_json(c, f))
        .collect();
    let mut out = json!({
        "log": name,
        "rows": a.rows,
        "dt_s": a.dt,
        "confidence": terms::LEVEL,
        "warnings": a.warnings,
    });
    if let [only] = &columns[..] {
        out["adev"] = only["adev"].clone();
        out["terms"] = only["terms"].clone();
        out["unit"] = only["unit"].clone();
    }
    out["columns"] = Value::Array(columns);
    out
}

fn table(name: &str, a: &Analysis, fits: &[Fit]) -> String {
    let mut out = String::new();
    let hours = a.rows as f64 * a.dt / 3600.0;
    outln!(
        out,
        "log `{name}`: {} rows at dt = {} s ({hours:.2} h)",
        a.rows,
        a.dt
    );
    for (c, fit) in a.columns.iter().zip(fits) {
        let unit = c.kind.unit();
        outln!(out);
        outln!(
            out,
            "{} — overlapping Allan deviation, {unit}, 95% intervals",
            c.name
        );
        outln!(
            out,
            "  {:>12}  {:>11}  {:>25}  {:>10}",
            "τ (s)",
            "ADEV",
            "interval",
            "ν"
        );
        for b in &fit.bands {
            outln!(
                out,
                "  {:>12}  {:>11.4e}  [{:>11.4e}, {:>11.4e}]  {:>10.1}",
                format_tau(b.point.tau),
                b.point.deviation,
                b.lo,
                b.hi,
                b.edf
            );
        }
        outln!(
            out,
            "  terms (IEEE Std 952), each read where it is seen best:"
        );
        for t in Term::ALL {
            let (k, f) = key(c.kind, t);
            match fit.term(t) {
                Some(r) if r.share.is_nan() => outln!(
                    out,
                    "    {k:<30} {:>11.4e}  (exact: the counter's lattice)",
                    r.value * f
                ),
                Some(r) => outln!(
                    out,
                    "    {k:<30} {:>11.4e}  [{:.4e}, {:.4e}]  at τ = {} s ({:.0}% of the variance)",
                    r.value * f,
                    r.lo * f,
                    r.hi * f,
                    format_tau(r.tau),
                    100.0 * r.share
                ),
                None => outln!(
                    out,
                    "    {k:<30} not seen (nowhere half the variance, or within its confidence of 0)"
                ),
            }
        }
    }
    out
}

/// Four significant digits, without an exponent for the values a data sheet shows.
fn significant(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let decimals = (3 - v.abs().log10().floor() as i32).clamp(0, 12) as usize;
    format!("{v:.decimals$}")
}

fn format_tau(tau: f64) -> String {
    if tau >= 100.0 {
        format!("{tau:.0}")
    } else {
        format!("{tau:.3}")
            .trim_end_matches('0')
            .trim_end_matches('.')
            .to_string()
    }
}

fn write_csv(path: &Path, a: &Analysis, fits: &[Fit]) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "column,tau_s,adev,lo,hi,edf,unit")?;
        for (c, fit) in a.columns.iter().zip(fits) {
            for b in &fit.bands {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{}",
                    c.name,
                    b.point.tau,
                    b.point.deviation,
                    b.lo,
                    b.hi,
                    b.edf,
                    c.kind.unit()
                )?;
            }
        }
        Ok(())
    })
    .with_context(|| format!("cannot write CSV file `{}`", path.display()))
}

/// One panel a column: the curve, its 95% band (dashed) and each seen term as its straight
/// line (dashed), labelled with its value and slope.
fn plot(name: &str, a: &Analysis, fits: &[Fit]) -> Panels {
    let mut panels = Panels::new(format!("Allan deviation of `{name}`"), "τ (s)").log_x(true);
    for (c, fit) in a.columns.iter().zip(fits) {
        let taus: Vec<f64> = fit.bands.iter().map(|b| b.point.tau).collect();
        // One of the curve's values at every τ where it is positive (a log axis), in colour 0.
        let curve = |label: &str, style: Style, value: fn(&Band) -> f64| {
            let points = fit
                .bands
                .iter()
                .map(|b| (b.point.tau, value(b)))
                .filter(|&(_, v)| v > 0.0);
            Series::new(label, points, style).colour(0)
        };
        let mut chart = Chart::new(
            c.name.clone(),
            "τ (s)",
            format!("Allan deviation ({})", c.kind.unit()),
        )
        .log_y(true)
        .series(curve("ADEV", Style::Line, |b| b.point.deviation))
        .series(curve("95% band", Style::Dashed, |b| b.lo))
        .series(curve("", Style::Dashed, |b| b.hi));
        for (i, t) in Term::ALL.into_iter().enumerate() {
            let Some(r) = fit.term(t) else { continue };
            let (k, f) = key(c.kind, t);
            let c2 = r.value * r.value;
            let line = taus.iter().map(|&tau| (tau, (c2 * t.shape(tau)).sqrt()));
            chart.push(
                Series::dashed(
                    format!(
                        "{k} = {} (slope {})",
                        significant(r.value * f),
                        t.slope_text()
                    ),
                    line,
                )
                .colour(i + 1),
            );
        }
        panels.push(chart);
    }
    panels
}

/// The fitted terms as scenario keys: for the first gyro and the first accelerometer column
/// (more than one of a kind is refused: say which with `--column`); a term not seen is left
/// as a comment, so that pasting keeps the scenario's own value.
fn scenario_text(name: &str, a: &Analysis, fits: &[Fit]) -> Result<String> {
    let mut out = format!(
        "# The noise terms of `{name}` ({} rows at dt = {} s), fitted by `northfinder allan`:\n\
         # each value as read, with its 95% interval; paste into a scenario.\n",
        a.rows, a.dt
    );
    for (section, gyro) in [("gyro", true), ("accelerometer", false)] {
        let of_kind: Vec<(&Column, &Fit)> = a
            .columns
            .iter()
            .zip(fits)
            .filter(|(c, _)| c.kind.is_gyro() == gyro)
            .collect();
        let (c, fit) =
            match &of_kind[..] {
                [] => continue,
                [one] => *one,
                _ => anyhow::bail!(
                "--scenario-out: the log has {} {section} columns ({}); choose one with --column",
                of_kind.len(),
                of_kind.iter().map(|(c, _)| c.name.as_str()).collect::<Vec<_>>().join(", ")
            ),
            };
        out += &format!("\n[{section}]   # from column `{}`\n", c.name);
        for &t in scenario_keys(c.kind) {
            let (k, f) = key(c.kind, t);
            match fit.term(t) {
                Some(r) if r.share.is_nan() => {
                    out += &format!(
                        "{k} = {:.6e}   # exact: the counter's lattice\n",
                        r.value * f
                    )
                }
                Some(r) => {
                    out += &format!(
                        "{k} = {:.6e}   # 95%: {:.3e} … {:.3e}, read at τ = {} s\n",
                        r.value * f,
                        r.lo * f,
                        r.hi * f,
                        format_tau(r.tau)
                    )
                }
                None => out += &format!("# {k}: not seen in this log\n"),
            }
        }
    }
    Ok(out)
}
