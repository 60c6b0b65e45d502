//! The histogram section: the first method's azimuth errors with their normal fit.

use anyhow::{Context, Result};

use super::page::{inline_svg, Page};

impl Page<'_> {
    pub(super) fn histogram_section(&self, out: &mut String) -> Result<()> {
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
