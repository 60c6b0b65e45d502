//! The page's skeleton — head, stylesheet, header and navigation, the sections in order — and
//! the HTML helpers the sections share.

use anyhow::Result;
use northfinder_sim::study::budget::{Budget, BudgetError};
use northfinder_sim::study::montecarlo::Outcome;
use northfinder_sim::study::sweep::SweepOutcome;
use northfinder_sim::Scenario;
use northfinder_solve::Method;

use super::sweeps::PageSweep;
use super::Args;

/// Everything the page shows.
pub(super) struct Page<'a> {
    pub(super) args: &'a Args,
    pub(super) scenario: &'a Scenario,
    pub(super) methods: &'a [Method],
    pub(super) budgets: &'a [(Method, Result<Budget, BudgetError>)],
    pub(super) outcomes: &'a [Outcome],
    pub(super) sweeps: &'a [PageSweep],
    pub(super) swept: &'a [SweepOutcome],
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
    pub(super) fn render(&self) -> Result<String> {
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
}

/// Items joined by commas.
pub(super) fn list(items: impl Iterator<Item = String>) -> String {
    items.collect::<Vec<_>>().join(", ")
}

/// A number as a data sheet would print it: shortest exact decimal, or a power of ten for the
/// very small and very large.
pub(super) fn fmt_value(v: f64) -> String {
    if v == 0.0 {
        "0".to_owned()
    } else if (1e-3..1e7).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// HTML-escapes text.
pub(super) fn esc(text: &str) -> String {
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
pub(super) fn inline_svg(svg: &str) -> &str {
    svg.find("<svg").map_or(svg, |i| &svg[i..]).trim_end()
}

/// A number cell.
pub(super) fn num(v: f64, decimals: usize) -> String {
    // `+ 0.0` turns −0 into 0.
    format!("<td class=\"n\">{:.*}</td>", decimals, v + 0.0)
}
