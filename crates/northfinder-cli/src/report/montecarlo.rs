//! The Monte Carlo section: each method's figures, beside the budget's prediction and the bound.

use northfinder_core::units::{ARCMIN, ARCSEC, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::study::budget::Budget;
use northfinder_sim::study::montecarlo::Outcome;

use super::page::{num, Page};
use crate::text;

impl Page<'_> {
    pub(super) fn montecarlo_section(&self, out: &mut String) {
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
             (encoder noise, jitter, spin-up). The bound is the white gyro noise's floor; no method \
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
        row("azimuth σ", "′", 4, &|o, _| Some(o.azimuth.std / ARCMIN));
        row("azimuth RMS", "′", 4, &|o, _| {
            Some(o.azimuth.rms / ARCMIN)
        });
        row("azimuth bias (mean error)", "′", 4, &|o, _| {
            Some(o.azimuth.mean / ARCMIN)
        });
        row("azimuth p95 of |error|", "′", 4, &|o, _| {
            Some(o.azimuth.p95_abs / ARCMIN)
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
        outln!(
            out,
            "<p>A sample σ of {} trials is itself uncertain by ±{:.1}% (1σ), a bias by ±σ/√{}.{}</p>",
            self.args.trials,
            text::sigma_uncertainty_percent(self.args.trials),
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
}
