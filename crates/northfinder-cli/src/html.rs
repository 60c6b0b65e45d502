//! `northfinder report`: one self-contained HTML page about a scenario — its parameters in
//! data-sheet units, the error budget, the Monte Carlo, sweeps of duration and spin rate, and
//! the histogram of the azimuth errors.
//!
//! The page holds inline SVG and a small inline stylesheet only: no scripts, no links, no
//! external fonts, nothing fetched. It carries no date and (unless `--timings`) no wall time, so
//! the same inputs give the same bytes.

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use northfinder_core::units::{ARCMIN, ARCSEC, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::scenario::keys::{Group, Key, Value, KEYS, LISTS};
use northfinder_sim::study::budget::{budget, Budget, BudgetError};
use northfinder_sim::study::montecarlo::{self, Outcome};
use northfinder_sim::study::stats::quantile;
use northfinder_sim::study::sweep::{Source, Sweep, SweepOutcome};
use northfinder_sim::Scenario;
use northfinder_solve::Method;

use crate::{emit, report, sweep, MethodArg};

/// Write one self-contained HTML page about a scenario: its parameters in data-sheet units, the
/// error budget and the Monte Carlo of each method, sweeps of the duration and the spin rate,
/// and the histogram of the first method's azimuth errors.
///
/// The page is reproducible: the same inputs give the same bytes (no date; wall times only with
/// `--timings`).
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    input: crate::ScenarioArgs,
    /// The HTML file to write.
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    out: PathBuf,
    /// Monte Carlo trials of each method.
    #[arg(long, default_value_t = 500)]
    trials: u64,
    /// Seed; trial i uses the random stream (seed, i), in every Monte Carlo and sweep point.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Methods, comma-separated [default: paper,optimal; indexed for an indexing platform].
    #[arg(long, value_enum, value_delimiter = ',')]
    method: Vec<MethodArg>,
    /// Trials at each point of the sweeps, for each method.
    #[arg(long, default_value_t = 100)]
    sweep_trials: u64,
    /// Also put the wall times into the page (which then differs from run to run).
    #[arg(long)]
    timings: bool,
}

/// Whole revolutions at the points of the duration sweep.
const REVOLUTIONS: [u32; 4] = [1, 2, 4, 8];

/// Candidate spin rates of the rate sweep, °/s (those giving a whole revolution are kept).
const RATES: [f64; 8] = [1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 20.0, 40.0];

pub fn run(args: Args) -> Result<()> {
    if args.trials == 0 {
        return Err(anyhow!("--trials must be at least 1"));
    }
    if args.sweep_trials == 0 {
        return Err(anyhow!("--sweep-trials must be at least 1"));
    }
    check_output(&args.out)?;
    let scenario = args.input.read()?;
    let methods = methods(&args, &scenario);
    let source = Source::read_path(&args.input.scenario, args.input.set.clone())?;
    let sweeps = sweeps(&scenario, &methods, &args);
    // Every point of every sweep is checked before the first trial runs.
    for s in &sweeps {
        s.sweep.scenarios(&source)?;
    }
    let total = args.trials * methods.len() as u64
        + sweeps.iter().map(|s| s.sweep.total_trials()).sum::<u64>();
    let bar = report::Progress::new(total, false);
    let result = (|| -> Result<_> {
        let start = Instant::now();
        let mut outcomes = Vec::new();
        for &m in &methods {
            let o = montecarlo::run_with(&scenario, m, args.trials, args.seed, &|| bar.inc())
                .with_context(|| {
                    format!(
                        "scenario `{}`, {} method",
                        args.input.scenario.display(),
                        m.name()
                    )
                })?;
            outcomes.push(o);
        }
        let mc_s = start.elapsed().as_secs_f64();
        let start = Instant::now();
        let mut swept = Vec::new();
        for s in &sweeps {
            swept.push(s.sweep.run_with(&source, &|| bar.inc())?);
        }
        Ok((outcomes, mc_s, swept, start.elapsed().as_secs_f64()))
    })();
    bar.finish();
    let (outcomes, mc_s, swept, sweep_s) = result?;
    let budgets: Vec<(Method, Result<Budget, BudgetError>)> =
        methods.iter().map(|&m| (m, budget(&scenario, m))).collect();
    let page = Page {
        args: &args,
        scenario: &scenario,
        methods: &methods,
        budgets: &budgets,
        outcomes: &outcomes,
        sweeps: &sweeps,
        swept: &swept,
    }
    .render()?;
    std::fs::write(&args.out, page)
        .with_context(|| format!("cannot write report `{}`", args.out.display()))?;
    emit(&format!(
        "northfinder report: {} → {} (Monte Carlo {:.2} s, sweeps {:.2} s on {} threads)\n",
        args.input.scenario.display(),
        args.out.display(),
        mc_s,
        sweep_s,
        rayon::current_num_threads()
    ))
}

/// Refuses, before anything runs, an output path that cannot be a file: a directory, or one in
/// a directory that does not exist.
fn check_output(path: &Path) -> Result<()> {
    if path.is_dir() {
        return Err(anyhow!(
            "cannot write report `{}`: it is a directory",
            path.display()
        ));
    }
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    if !parent.is_dir() {
        return Err(anyhow!(
            "cannot write report `{}`: directory `{}` does not exist",
            path.display(),
            parent.display()
        ));
    }
    Ok(())
}

/// The methods asked for, each once, or the default for the scenario's platform.
fn methods(args: &Args, scenario: &Scenario) -> Vec<Method> {
    let mut methods: Vec<Method> = Vec::new();
    for m in args.method.iter().map(|&m| Method::from(m)) {
        if !methods.contains(&m) {
            methods.push(m);
        }
    }
    if methods.is_empty() {
        methods = if scenario.platform.index.is_some() {
            vec![Method::Indexed]
        } else {
            vec![Method::Paper, Method::Optimal]
        };
    }
    methods
}

/// One sweep of the page, with what its caption says.
struct PageSweep {
    sweep: Sweep,
    id: &'static str,
    title: &'static str,
    caption: String,
    /// What to look for in this sweep.
    how: &'static str,
}

/// The duration and spin-rate sweeps (none for an indexing platform, whose record is not made
/// of revolutions).
fn sweeps(scenario: &Scenario, methods: &[Method], args: &Args) -> Vec<PageSweep> {
    if scenario.platform.index.is_some() {
        return Vec::new();
    }
    let fs = scenario.sampling.rate_hz;
    let rate = scenario.platform.rate_deg_s;
    let spin_up = scenario.platform.spin_up_s;
    let revolution = 360.0 / rate.abs();
    let make = |key: &str, values: Vec<f64>| Sweep {
        key: key.to_owned(),
        values,
        methods: methods.to_vec(),
        trials: args.sweep_trials,
        seed: args.seed,
    };
    let mut out = Vec::new();
    // Whole revolutions at the scenario's own rate, rounded up to whole samples.
    let durations: Vec<f64> = REVOLUTIONS
        .iter()
        .map(|&k| ((spin_up + f64::from(k) * revolution) * fs - 1e-6).ceil() / fs)
        .collect();
    out.push(PageSweep {
        caption: format!(
            "The record's length stepped through {} whole revolutions at the scenario's own \
             spin rate ({} °/s, {} s a revolution{}), every other key as in the scenario; \
             {} trials a point, the same seed at every point.",
            list(REVOLUTIONS.iter().map(|k| k.to_string())),
            fmt_value(rate),
            fmt_value(revolution),
            if spin_up > 0.0 {
                format!(", after the {} s spin-up", fmt_value(spin_up))
            } else {
                String::new()
            },
            args.sweep_trials
        ),
        sweep: make("sampling.duration_s", durations),
        id: "sweep-duration",
        title: "Sweep: duration",
        how: "White noise alone gives σ ∝ 1/√T (T the time of the whole revolutions): half \
              the σ for four times the record. A curve that flattens above its prediction is \
              an error that does not average down (bias instability, sway near the rotation \
              frequency).",
    });
    // Rates that give at least one whole revolution in the scenario's own duration.
    let duration = scenario.samples() as f64 / fs - spin_up;
    let min_rate = 360.0 / duration;
    let mut rates: Vec<f64> = RATES
        .iter()
        .copied()
        .chain([rate.abs()])
        .filter(|&r| r * duration >= 360.0 * (1.0 - 1e-12) && r <= 45.0 * fs && r <= 360.0)
        .collect();
    rates.sort_by(f64::total_cmp);
    rates.dedup();
    if rates.len() >= 2 {
        out.push(PageSweep {
            caption: format!(
                "The spin rate stepped through {} °/s (turning the scenario's way), the \
                 scenario's duration ({} s) kept: only rates that give at least one whole \
                 revolution in it are used (≥ {} °/s), so the number of revolutions grows \
                 with the rate; {} trials a point, the same seed at every point.",
                list(rates.iter().map(|&r| fmt_value(r))),
                fmt_value(scenario.sampling.duration_s),
                fmt_value((min_rate * 1000.0).ceil() / 1000.0),
                args.sweep_trials
            ),
            sweep: make(
                "platform.rate_deg_s",
                rates.iter().map(|r| r.copysign(rate)).collect(),
            ),
            id: "sweep-rate",
            title: "Sweep: spin rate",
            how: "With the duration fixed, white noise gives the same σ at every rate that \
                  fills the record with whole revolutions; a rate that leaves a part-revolution \
                  unused (the solver ignores it) loses time and σ grows as 1/√T. Rate-dependent \
                  errors (ripple, lock-in, pulse quantization, centripetal terms, sway caught by \
                  the square wave's harmonics) show as departures from the prediction.",
        });
    }
    out
}

fn list(items: impl Iterator<Item = String>) -> String {
    items.collect::<Vec<_>>().join(", ")
}

/// A number as a data sheet would print it: shortest exact decimal, or a power of ten for the
/// very small and very large.
fn fmt_value(v: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// HTML-escapes text.
fn esc(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            c => out.push(c),
        }
    }
    out
}

/// An SVG document as an element to inline: anything before `<svg` (an XML declaration, a
/// doctype) dropped.
fn inline_svg(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..]).trim_end()
}

/// A number cell.
fn num(v: f64, decimals: usize) -> String {
    // `+ 0.0` turns −0 into 0.
    format!("<td class=\"n\">{:.*}</td>", decimals, v + 0.0)
}

/// One scenario parameter: where it is, its name, its value and unit, whether it is the default.
struct Param {
    key: String,
    name: String,
    value: String,
    unit: &'static str,
    default: bool,
}

/// A value as the page shows it: numbers as a data sheet prints them, words unquoted.
fn value_text(v: Value) -> String {
    match v {
        Value::Number(x) => fmt_value(x),
        Value::Whole(n) => n.to_string(),
        Value::Flag(b) => b.to_string(),
        Value::Word(w) => w.to_owned(),
    }
}

/// The scenario's parameters, part by part, each key of the key table the scenario has (a
/// `[[base.motion]]` term's keys term by term) with its label, data-sheet unit and whether it is
/// at its default.
fn parameters(scenario: &Scenario) -> Vec<(Group, Vec<Param>)> {
    let param = |key: &Key, entry: usize, name: String| {
        key.get(scenario, entry).map(|value| Param {
            key: key.spelled(entry),
            name,
            value: value_text(value),
            unit: key.unit,
            default: key.default == Some(value),
        })
    };
    let mut groups = Vec::new();
    for group in Group::ALL {
        let mut params: Vec<Param> = Vec::new();
        for key in KEYS
            .iter()
            .filter(|k| k.group() == group && k.list().is_none())
        {
            // A key of a table inside the part's (`platform.index`) is named after it.
            let name = match key.table().split_once('.') {
                Some((_, inner)) => format!("{}: {}", inner.replace('.', " "), key.label),
                None => key.label.to_owned(),
            };
            params.extend(param(key, 0, name));
        }
        for list in LISTS
            .iter()
            .filter(|l| l.path.split('.').next() == Some(group.name()))
        {
            if list.is_empty(scenario) {
                params.push(Param {
                    key: list.path.to_owned(),
                    name: list.label.to_owned(),
                    value: list.empty.to_owned(),
                    unit: "",
                    default: true,
                });
            }
            for entry in 0..list.len(scenario) {
                for key in list.keys() {
                    let name = format!("{} {entry}: {}", list.entry, key.label);
                    params.extend(param(key, entry, name));
                }
            }
        }
        if !params.is_empty() {
            groups.push((group, params));
        }
    }
    groups
}

/// Everything the page shows.
struct Page<'a> {
    args: &'a Args,
    scenario: &'a Scenario,
    methods: &'a [Method],
    budgets: &'a [(Method, Result<Budget, BudgetError>)],
    outcomes: &'a [Outcome],
    sweeps: &'a [PageSweep],
    swept: &'a [SweepOutcome],
}

const STYLE: &str = "\
body { font-family: \"DejaVu Sans\", sans-serif; color: #222; background: #fff; max-width: 1120px; \
margin: 1.5em auto; padding: 0 1em; line-height: 1.45; font-size: 15px; }
h1 { font-size: 1.6em; margin-bottom: 0.2em; }
h2 { font-size: 1.25em; margin-top: 2em; border-bottom: 2px solid #ccd; padding-bottom: 0.2em; }
h3 { font-size: 1.05em; margin: 0.6em 0 0.3em; }
table { border-collapse: collapse; margin: 0.4em 0 1em; }
th, td { padding: 0.2em 0.7em; border-bottom: 1px solid #e2e2e2; text-align: left; vertical-align: top; }
th { background: #f0f2f5; font-weight: bold; }
td.n, th.n { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
td.k { font-family: \"DejaVu Sans Mono\", monospace; font-size: 0.8em; color: #667; }
tr.default td { color: #9a9a9a; }
tr.total td { font-weight: bold; border-top: 2px solid #999; }
.parts { display: flex; flex-wrap: wrap; gap: 0 2.5em; align-items: flex-start; }
.parts table { min-width: 30em; }
p.how { background: #f4f7f9; border-left: 4px solid #8ab; padding: 0.5em 1em; }
figure { margin: 1em 0; }
figcaption { font-size: 0.9em; color: #444; margin-top: 0.3em; }
svg { max-width: 100%; height: auto; }
dl.head { display: grid; grid-template-columns: max-content auto; gap: 0.1em 1.2em; }
dl.head dt { font-weight: bold; }
dl.head dd { margin: 0; }
nav a { margin-right: 1em; }
";

impl Page<'_> {
    fn render(&self) -> Result<String> {
        let mut out = String::new();
        out += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
        outln!(
            out,
            "<title>northfinder report: {}</title>",
            esc(&self.args.input.scenario.display().to_string())
        );
        outln!(out, "<style>\n{STYLE}</style>\n</head>\n<body>");
        self.header(&mut out);
        self.scenario_section(&mut out);
        self.budget_section(&mut out);
        self.montecarlo_section(&mut out);
        self.sweep_sections(&mut out)?;
        self.histogram_section(&mut out)?;
        out += "</body>\n</html>\n";
        Ok(out)
    }

    fn header(&self, out: &mut String) {
        let a = self.args;
        let v = &self.scenario.vehicle;
        outln!(out, "<h1>northfinder report</h1>");
        outln!(out, "<dl class=\"head\">");
        let row = |out: &mut String, k: &str, v: String| outln!(out, "<dt>{k}</dt><dd>{v}</dd>");
        row(
            out,
            "scenario",
            format!(
                "<code>{}</code>",
                esc(&a.input.scenario.display().to_string())
            ),
        );
        row(
            out,
            "overrides",
            if a.input.set.is_empty() {
                "none".to_owned()
            } else {
                a.input
                    .set
                    .iter()
                    .map(|s| format!("<code>--set {}</code>", esc(s)))
                    .collect::<Vec<_>>()
                    .join(" ")
            },
        );
        row(
            out,
            "truth",
            format!(
                "azimuth {}°, pitch {}°, roll {}°, gyro drift {} °/h, accelerometer bias {} µg",
                fmt_value(v.azimuth_deg),
                fmt_value(v.pitch_deg),
                fmt_value(v.roll_deg),
                fmt_value(self.scenario.gyro.constant_drift_deg_h),
                fmt_value(self.scenario.accelerometer.constant_bias_ug)
            ),
        );
        row(
            out,
            "methods",
            list(self.methods.iter().map(|m| m.name().to_owned())),
        );
        row(
            out,
            "trials",
            format!(
                "{} a method (Monte Carlo), {} a method and point (sweeps)",
                a.trials, a.sweep_trials
            ),
        );
        row(
            out,
            "seed",
            format!(
                "{} (trial i uses the random stream (seed, i) everywhere)",
                a.seed
            ),
        );
        row(
            out,
            "tool",
            format!("northfinder {}", env!("CARGO_PKG_VERSION")),
        );
        outln!(out, "</dl>");
        let mut nav = vec![
            ("scenario", "Scenario"),
            ("budget", "Error budget"),
            ("montecarlo", "Monte Carlo"),
        ];
        nav.extend(self.sweeps.iter().map(|s| (s.id, s.title)));
        nav.push(("histogram", "Histogram"));
        outln!(
            out,
            "<nav>{}</nav>",
            nav.iter()
                .map(|(id, t)| format!("<a href=\"#{id}\">{t}</a>"))
                .collect::<String>()
        );
    }

    fn scenario_section(&self, out: &mut String) {
        outln!(out, "<h2 id=\"scenario\">Scenario</h2>");
        outln!(
            out,
            "<p class=\"how\">How to read this: every key of the scenario, after the overrides, \
             in the units of the parts' data sheets; grey rows are at their defaults (the error \
             is off). The last column is the key as <code>--set</code> and \
             <code>sweep --param</code> spell it (a <code>[[base.motion]]</code> term by its index, \
             from 0 in the file's order).</p>"
        );
        outln!(out, "<div class=\"parts\">");
        for (group, params) in parameters(self.scenario) {
            outln!(out, "<div>\n<h3>{}</h3>", esc(group.title()));
            outln!(
                out,
                "<table>\n<tr><th>parameter</th><th class=\"n\">value</th><th>unit</th>\
                 <th>key</th></tr>"
            );
            for p in params {
                outln!(
                    out,
                    "<tr{}><td>{}</td><td class=\"n\">{}</td><td>{}</td><td class=\"k\">{}</td></tr>",
                    if p.default { " class=\"default\"" } else { "" },
                    esc(&p.name),
                    esc(&p.value),
                    esc(p.unit),
                    esc(&p.key)
                );
            }
            outln!(out, "</table>\n</div>");
        }
        outln!(out, "</div>");
    }

    fn budget_section(&self, out: &mut String) {
        outln!(out, "<h2 id=\"budget\">Error budget (azimuth, ′)</h2>");
        outln!(
            out,
            "<p class=\"how\">How to read this: what <code>northfinder budget</code> predicts \
             without a Monte Carlo. σ terms are random (from each noise's spectrum through the \
             lock-in's window) and add in quadrature; bias terms are deterministic (one \
             noise-free simulation with only that error on) and add. The total σ is what the \
             Monte Carlo's σ should approach, the total bias its mean error; the RMS is \
             √(σ² + bias²). Not predicted: {}.</p>",
            esc(crate::budget::NOT_PREDICTED)
        );
        let ok: Vec<Budget> = self
            .budgets
            .iter()
            .filter_map(|(_, b)| b.as_ref().ok().cloned())
            .collect();
        if !ok.is_empty() {
            *out += "<table>\n<tr><th>term</th><th>kind</th>";
            for b in &ok {
                outln!(out, "<th class=\"n\">{}</th>", b.method.name());
            }
            *out += "</tr>\n";
            for row in crate::budget::rows(&ok) {
                *out += &format!(
                    "<tr{}><td>{}</td><td>{}</td>",
                    if row.total { " class=\"total\"" } else { "" },
                    esc(row.label),
                    row.kind
                );
                for v in row.values {
                    *out += &num(v.unwrap_or(0.0), 4);
                }
                *out += "</tr>\n";
            }
            *out += "</table>\n";
        }
        for (m, b) in self.budgets {
            if let Err(e) = b {
                outln!(
                    out,
                    "<p>No budget for the {} method: {}.</p>",
                    m.name(),
                    esc(&e.to_string())
                );
            }
        }
    }

    fn montecarlo_section(&self, out: &mut String) {
        outln!(
            out,
            "<h2 id=\"montecarlo\">Monte Carlo ({} trials a method, seed {})</h2>",
            self.args.trials,
            self.args.seed
        );
        outln!(
            out,
            "<p class=\"how\">How to read this: errors are estimate − truth over the trials. \
             σ (the std) is the random part, the bias (the mean) the systematic part a \
             calibration could remove; the RMS holds both, p95 is the |error| 95% of trials stay \
             within. The predicted σ is the budget's (or the Cramér–Rao bound's where no budget \
             can be made): the Monte Carlo σ well above it means an error the budget leaves out \
             (sway, encoder noise, jitter). The bound is the white gyro noise's floor; no method \
             beats it on white noise. The reported σ is each trial's own estimate from its \
             record: if it is honest, 95.4% of trials fall within twice it.</p>"
        );
        *out += "<table>\n<tr><th>figure</th><th>unit</th>";
        for o in self.outcomes {
            outln!(out, "<th class=\"n\">{}</th>", o.method.name());
        }
        *out += "</tr>\n";
        let mut row = |label: &str,
                       unit: &str,
                       decimals: usize,
                       f: &dyn Fn(&Outcome, Option<&Budget>) -> Option<f64>| {
            out.push_str(&format!("<tr><td>{label}</td><td>{unit}</td>"));
            for o in self.outcomes {
                let b = self
                    .budgets
                    .iter()
                    .find(|(m, _)| *m == o.method)
                    .and_then(|(_, b)| b.as_ref().ok());
                match f(o, b) {
                    Some(v) => out.push_str(&num(v, decimals)),
                    None => out.push_str("<td class=\"n\">—</td>"),
                }
            }
            out.push_str("</tr>\n");
        };
        let p95 = |o: &Outcome| quantile(o.trials.iter().map(|t| t.azimuth_error.abs()), 0.95);
        row("azimuth σ", "′", 4, &|o, _| Some(o.azimuth.std / ARCMIN));
        row("azimuth RMS", "′", 4, &|o, _| {
            Some(o.azimuth.rms / ARCMIN)
        });
        row("azimuth bias (mean error)", "′", 4, &|o, _| {
            Some(o.azimuth.mean / ARCMIN)
        });
        row("azimuth p95 of |error|", "′", 4, &|o, _| {
            p95(o).map(|p| p / ARCMIN)
        });
        row("azimuth max |error|", "′", 4, &|o, _| {
            Some(o.azimuth.max_abs / ARCMIN)
        });
        row("predicted σ (budget)", "′", 4, &|_, b| {
            b.map(|b| b.sigma() / ARCMIN)
        });
        row("predicted bias (budget)", "′", 4, &|_, b| {
            b.map(|b| b.bias() / ARCMIN)
        });
        row(
            "Cramér–Rao bound (white gyro noise)",
            "′",
            4,
            &|o, _| Some(o.azimuth_crlb / ARCMIN),
        );
        row(
            "expected σ for the method (white noise)",
            "′",
            4,
            &|o, _| Some(crate::montecarlo::expected_sigma(o.method, o.azimuth_crlb) / ARCMIN),
        );
        row("mean reported σ (each trial's own)", "′", 4, &|o, _| {
            Some(o.azimuth_reported_sigma / ARCMIN)
        });
        row("|error| within 2 × own σ", "%", 1, &|o, _| {
            Some(100.0 * o.azimuth_within_2sigma)
        });
        row("pitch σ", "″", 4, &|o, _| Some(o.pitch.std / ARCSEC));
        row("pitch bias", "″", 4, &|o, _| Some(o.pitch.mean / ARCSEC));
        row("roll σ", "″", 4, &|o, _| Some(o.roll.std / ARCSEC));
        row("roll bias", "″", 4, &|o, _| Some(o.roll.mean / ARCSEC));
        row("gyro drift estimate error, mean", "°/h", 6, &|o, _| {
            Some(o.gyro_drift.mean / DEG_PER_HOUR)
        });
        row("gyro drift estimate error, σ", "°/h", 6, &|o, _| {
            Some(o.gyro_drift.std / DEG_PER_HOUR)
        });
        row(
            "accelerometer bias estimate error, mean",
            "µg",
            3,
            &|o, _| Some(o.accel_bias.mean / MICRO_G),
        );
        row(
            "accelerometer bias estimate error, σ",
            "µg",
            3,
            &|o, _| Some(o.accel_bias.std / MICRO_G),
        );
        row("trials", "", 0, &|o, _| Some(o.trials.len() as f64));
        if self.args.timings {
            row("wall time", "s", 3, &|o, _| Some(o.wall_s));
        }
        out.push_str("</table>\n");
        let n = self.args.trials.max(2) as f64;
        outln!(
            out,
            "<p>A sample σ of {} trials is itself uncertain by ±{:.1}% (1σ), a bias by ±σ/√{}.{}</p>",
            self.args.trials,
            100.0 / (2.0 * (n - 1.0)).sqrt(),
            self.args.trials,
            if self.args.timings {
                format!(" Wall times on {} threads.", rayon::current_num_threads())
            } else {
                " Wall times are left out so that the page is reproducible (<code>--timings</code> \
                 puts them in)."
                    .to_owned()
            }
        );
    }

    fn sweep_sections(&self, out: &mut String) -> Result<()> {
        for (s, o) in self.sweeps.iter().zip(self.swept) {
            outln!(out, "<h2 id=\"{}\">{}</h2>", s.id, s.title);
            outln!(
                out,
                "<p class=\"how\">How to read this: the solid lines are each method's Monte \
                 Carlo σ at each point, the dashed ones the σ predicted for it (the budget's \
                 random terms, or the Cramér–Rao bound; the legend says which). Every point uses \
                 the same seed, so the curve's shape is the parameter's, while its level shares \
                 one draw's luck (±{:.0}% for {} trials). {}</p>",
                100.0 / (2.0 * (o.trials.max(2) as f64 - 1.0)).sqrt(),
                o.trials,
                s.how
            );
            let svg = sweep::chart(o)
                .to_svg()
                .with_context(|| format!("cannot draw the chart of `{}`", o.key))?;
            outln!(
                out,
                "<figure>\n{}\n<figcaption>{}</figcaption>\n</figure>",
                inline_svg(&svg),
                esc(&s.caption)
            );
            self.sweep_table(out, o);
        }
        Ok(())
    }

    fn sweep_table(&self, out: &mut String, o: &SweepOutcome) {
        *out += "<table>\n<tr>";
        outln!(
            out,
            "<th class=\"n\">{}</th>",
            esc(&sweep::key_label(&o.key))
        );
        for m in &o.methods {
            outln!(
                out,
                "<th class=\"n\">{0} σ (′)</th><th class=\"n\">{0} predicted (′)</th>\
                 <th class=\"n\">{0} bias (′)</th>",
                m.name()
            );
        }
        *out += "</tr>\n";
        for (i, v) in o.values.iter().enumerate() {
            *out += &format!("<tr><td class=\"n\">{}</td>", sweep::significant(*v));
            for &m in &o.methods {
                if let Some(p) = o.point(i, m) {
                    *out += &num(p.azimuth.std / ARCMIN, 4);
                    *out += &num(p.predicted.sigma / ARCMIN, 4);
                    *out += &format!("<td class=\"n\">{:+.4}</td>", p.azimuth.mean / ARCMIN + 0.0);
                } else if let Some(r) = o.refusal(i, m) {
                    *out += &format!(
                        "<td colspan=\"3\" class=\"refused\">refused: {}</td>",
                        esc(&r.reason)
                    );
                }
            }
            *out += "</tr>\n";
        }
        *out += "</table>\n";
    }

    fn histogram_section(&self, out: &mut String) -> Result<()> {
        let Some(o) = self.outcomes.first() else {
            return Ok(());
        };
        outln!(
            out,
            "<h2 id=\"histogram\">Azimuth errors of the {} method</h2>",
            o.method.name()
        );
        outln!(
            out,
            "<p class=\"how\">How to read this: the {} trials' azimuth errors (estimate − \
             truth, ′) with the normal distribution of their mean and σ. A centre away from zero \
             is the bias; heavy tails or several humps mean non-Gaussian errors (a deterministic \
             error that changes from trial to trial with a random phase, such as sway), which σ \
             alone understates — compare p95 with 1.96 σ.</p>",
            o.trials.len()
        );
        let svg = crate::montecarlo::histogram(o, &self.args.input.scenario)
            .to_svg()
            .context("cannot draw the histogram")?;
        outln!(out, "<figure>\n{}\n</figure>", inline_svg(&svg));
        Ok(())
    }
}
