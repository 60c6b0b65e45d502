//! `northfinder budget`.

use anyhow::Result;
use northfinder_core::units::ARCMIN;
use northfinder_sim::study::budget::{budgets as budgets_of, Budget};
use northfinder_solve::Method;
use serde_json::json;

use crate::emit;

/// Predict a scenario's azimuth error, term by term, for each method, without a Monte Carlo.
///
/// Random terms (σ) come from each noise's spectrum through the lock-in's exact window; the
/// deterministic ones (biases) from one noise-free simulation with only that error on (the
/// quantizations and the vehicle's motion, whose phases fall anew each record, from 32: a σ).
/// Encoder noise, jitter and spin-up are not predicted (run `montecarlo`).
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    input: crate::ScenarioArgs,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let scenario = args.input.read()?;
    let budgets = budgets(&scenario, &args.input.scenario.display().to_string())?;
    if args.json {
        let out = budgets_json(&budgets, &args.input.scenario.display().to_string());
        emit(&format!("{}\n", serde_json::to_string_pretty(&out)?))
    } else {
        emit(&table(&budgets, &args))
    }
}

/// The budget of every method the scenario (named `name`) allows that can solve it; refused,
/// with the first method's reason, when none can.
pub fn budgets(scenario: &northfinder_sim::Scenario, name: &str) -> Result<Vec<Budget>> {
    let mut refusal = None;
    // Every noise-free record made once, solved by all the methods.
    let budgets: Vec<Budget> = budgets_of(scenario, &methods_for(scenario))
        .into_iter()
        .filter_map(|b| b.map_err(|e| refusal.get_or_insert(e)).ok())
        .collect();
    if budgets.is_empty() {
        // The first method's refusal is the cause.
        let context = format!("no method can solve the noise-free record of `{name}`");
        return Err(match refusal {
            Some(e) => anyhow::Error::new(e).context(context),
            None => anyhow::anyhow!(context),
        });
    }
    Ok(budgets)
}

/// What `budget --json` prints (and the Python package's `budget` returns): each method's
/// terms and totals, arcmin.
pub fn budgets_json(budgets: &[Budget], name: &str) -> serde_json::Value {
    let methods: serde_json::Map<String, serde_json::Value> = budgets
        .iter()
        .map(|b| (b.method.name().to_owned(), to_json(b)))
        .collect();
    json!({ "scenario": name, "methods": methods })
}

/// Every method the scenario's platform allows: the lock-ins for a spinning platform, the
/// static method for an indexing one (the band-pass only where its ring-down leaves time).
pub fn methods_for(scenario: &northfinder_sim::Scenario) -> Vec<Method> {
    if scenario.platform.index.is_some() {
        vec![Method::Indexed]
    } else {
        Method::ALL
            .into_iter()
            .filter(|m| *m != Method::Indexed)
            .collect()
    }
}

fn to_json(b: &Budget) -> serde_json::Value {
    let terms: Vec<_> = b
        .terms
        .iter()
        .map(|t| {
            json!({
                "term": t.name,
                "kind": if t.bias { "bias" } else { "sigma" },
                "azimuth_arcmin": t.azimuth / ARCMIN,
            })
        })
        .collect();
    json!({
        "terms": terms,
        "azimuth_sigma_arcmin": b.sigma() / ARCMIN,
        "azimuth_bias_arcmin": b.bias() / ARCMIN,
        "azimuth_rms_arcmin": b.rms() / ARCMIN,
    })
}

/// One row of the budget table: a term (or a total) and its azimuth contribution for each
/// method, in arcmin (`None`: the method has no such term, i.e. zero).
pub struct Row {
    /// The term's name, or "total σ", "total bias", "total RMS".
    pub label: &'static str,
    /// "σ", "bias", or "" for a total.
    pub kind: &'static str,
    /// Each budget's value, arcmin, in the budgets' order.
    pub values: Vec<Option<f64>>,
    /// Whether this is one of the totals.
    pub total: bool,
}

/// The budgets of a scenario's methods as table rows: every term any method has (in the order
/// they first appear), then the totals. Shared by this command's table and the `report` page.
pub fn rows(budgets: &[Budget]) -> Vec<Row> {
    let mut names: Vec<(&'static str, bool)> = Vec::new();
    for b in budgets {
        for t in &b.terms {
            // A random term may have a bias beside its σ (its mean over the records): a row each.
            if !names.iter().any(|&(n, b)| n == t.name && b == t.bias) {
                names.push((t.name, t.bias));
            }
        }
    }
    let mut rows: Vec<Row> = names
        .iter()
        .map(|&(name, bias)| Row {
            label: name,
            kind: if bias { "bias" } else { "σ" },
            values: budgets
                .iter()
                .map(|b| {
                    b.terms
                        .iter()
                        .find(|t| t.name == name && t.bias == bias)
                        .map(|t| t.azimuth / ARCMIN)
                })
                .collect(),
            total: false,
        })
        .collect();
    for (label, f) in [
        ("total σ", Budget::sigma as fn(&Budget) -> f64),
        ("total bias", Budget::bias),
        ("total RMS", Budget::rms),
    ] {
        rows.push(Row {
            label,
            kind: "",
            values: budgets.iter().map(|b| Some(f(b) / ARCMIN)).collect(),
            total: true,
        });
    }
    rows
}

/// What the budget leaves out (the table's last line).
pub const NOT_PREDICTED: &str = "encoder noise, jitter, spin-up (see montecarlo)";

fn table(budgets: &[Budget], args: &Args) -> String {
    let mut out = format!(
        "northfinder budget: {} (azimuth, arcmin; σ terms add in quadrature, biases add)\n",
        args.input.scenario.display()
    );
    out += &format!("  {:<48} {:>5}", "term", "kind");
    for b in budgets {
        out += &format!(" {:>14}", b.method.name());
    }
    out += "\n";
    for row in rows(budgets) {
        out += &format!("  {:<48} {:>5}", row.label, row.kind);
        for v in &row.values {
            match v {
                Some(v) => out += &format!(" {:>14.4}", v),
                None => out += &format!(" {:>14}", "0"),
            }
        }
        out += "\n";
    }
    out += &format!("  not predicted: {NOT_PREDICTED}\n");
    out
}
