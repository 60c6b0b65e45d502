//! The error budget section: `northfinder budget`'s table, a column a method.

use northfinder_sim::study::budget::Budget;

use super::page::{esc, num, Page};

impl Page<'_> {
    pub(super) fn budget_section(&self, out: &mut String) {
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
}
