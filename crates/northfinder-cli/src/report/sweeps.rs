//! The sweep sections: the points of the duration and spin-rate sweeps, and each sweep's chart
//! and table.

use anyhow::{Context, Result};
use northfinder_core::units::ARCMIN;
use northfinder_sim::study::sweep::{Sweep, SweepOutcome};
use northfinder_sim::Scenario;
use northfinder_solve::Method;

use super::page::{esc, fmt_value, inline_svg, list, num, Page};
use super::Args;
use crate::{sweep, text};

/// Whole revolutions at the points of the duration sweep.
const REVOLUTIONS: [u32; 4] = [1, 2, 4, 8];

/// Candidate spin rates of the rate sweep, °/s (those giving a whole revolution are kept).
const RATES: [f64; 8] = [1.0, 2.0, 3.0, 5.0, 7.0, 10.0, 20.0, 40.0];

/// One sweep of the page, with what its caption says.
pub(super) struct PageSweep {
    pub(super) sweep: Sweep,
    pub(super) id: &'static str,
    pub(super) title: &'static str,
    caption: String,
    /// What to look for in this sweep.
    how: &'static str,
}

/// The duration and spin-rate sweeps (none for an indexing platform, whose record is not made
/// of revolutions).
pub(super) fn sweeps(scenario: &Scenario, methods: &[Method], args: &Args) -> Vec<PageSweep> {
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

impl Page<'_> {
    pub(super) fn sweep_sections(&self, out: &mut String) -> Result<()> {
        for (s, o) in self.sweeps.iter().zip(self.swept) {
            outln!(out, "<h2 id=\"{}\">{}</h2>", s.id, s.title);
            outln!(
                out,
                "<p class=\"how\">How to read this: the solid lines are each method's Monte \
                 Carlo σ at each point, the dashed ones the σ predicted for it (the budget's \
                 random terms, or the Cramér–Rao bound; the legend says which). Every point uses \
                 the same seed, so the curve's shape is the parameter's, while its level shares \
                 one draw's luck (±{:.0}% for {} trials). {}</p>",
                text::sigma_uncertainty_percent(o.trials),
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
}
