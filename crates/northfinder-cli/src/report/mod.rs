//! `northfinder report`: one self-contained HTML page about a scenario — its parameters in
//! data-sheet units, the error budget, the Monte Carlo, sweeps of duration and spin rate, and
//! the histogram of the azimuth errors.
//!
//! The page holds inline SVG and a small inline stylesheet only: no scripts, no links, no
//! external fonts, nothing fetched. It carries no date and (unless `--timings`) no wall time, so
//! the same inputs give the same bytes.
//!
//! This file runs the command (its studies, then the page); `page.rs` is the page's skeleton
//! (head, stylesheet, header, navigation) and its HTML helpers, and each section has its own
//! file: `scenario.rs`, `budget.rs`, `montecarlo.rs`, `sweeps.rs` (which also chooses the
//! sweeps' points), `histogram.rs`.

mod budget;
mod histogram;
mod montecarlo;
mod page;
mod scenario;
mod sweeps;

use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, Context, Result};
use northfinder_sim::study;
use northfinder_sim::study::budget::{Budget, BudgetError};
use northfinder_sim::study::sweep::Known;
use northfinder_sim::Scenario;
use northfinder_solve::Method;

use crate::{emit, sweep, text, MethodArg};
use page::Page;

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

pub fn run(args: Args) -> Result<()> {
    if args.trials == 0 {
        return Err(anyhow!("--trials must be at least 1"));
    }
    if args.sweep_trials == 0 {
        return Err(anyhow!("--sweep-trials must be at least 1"));
    }
    check_output(&args.out)?;
    study::montecarlo::check_trials(args.trials)?;
    study::montecarlo::check_trials(args.sweep_trials)?;
    let scenario = args.input.read()?;
    let methods = methods(&args, &scenario);
    let source = args.input.source()?;
    let sweeps = sweeps::sweeps(&scenario, &methods, &args);
    // Every point of every sweep is checked before the first trial runs.
    for s in &sweeps {
        s.sweep.scenarios(&source)?;
    }
    let total = sweeps
        .iter()
        .map(|s| s.sweep.total_trials())
        .fold(args.trials * methods.len() as u64, u64::saturating_add);
    let bar = text::Progress::new(total, false);
    let result = (|| -> Result<_> {
        let (mut mc_s, mut sweep_s) = (0.0, 0.0);
        // The duration sweep first: it holds the scenario's own length, solved in the pass of
        // its longest record for the cost of finishing the sessions there, so its trials there
        // are the Monte Carlo's first ones and its budgets there the scenario's (bit for bit:
        // trial i draws `(seed, i)` whatever the count or the length).
        let mut swept = Vec::new();
        let mut kept = None;
        let start = Instant::now();
        if let Some(first) = sweeps.first() {
            let (outcome, k) =
                first
                    .sweep
                    .run_keeping(&source, &|| bar.inc(), None, Some(&scenario))?;
            swept.push(outcome);
            kept = k;
        }
        sweep_s += start.elapsed().as_secs_f64();
        let start = Instant::now();
        // One record a trial for all the methods (common random numbers make them the same).
        let taken = kept.as_ref().map_or(&[][..], |k| &k.outcomes[..]);
        let taken_trials = study::montecarlo::taken_trials(taken, &methods, args.trials, args.seed);
        (0..taken_trials * methods.len() as u64).for_each(|_| bar.inc());
        let runs = study::montecarlo::run_each_after(
            &scenario,
            &methods,
            args.trials,
            args.seed,
            &|| bar.inc(),
            taken,
        );
        let outcomes = methods
            .iter()
            .zip(runs)
            .map(|(m, o)| {
                o.with_context(|| {
                    format!(
                        "scenario `{}`, {} method",
                        args.input.scenario.display(),
                        m.name()
                    )
                })
            })
            .collect::<Result<Vec<_>>>()?;
        mc_s += start.elapsed().as_secs_f64();
        let start = Instant::now();
        let budgets = match kept {
            Some(k) => k.budgets,
            None => study::budget::budgets(&scenario, &methods),
        };
        // A point of a later sweep that is the scenario itself (the rate sweep's own rate) is
        // the Monte Carlo's first trials: taken, not run again.
        let known = Known {
            scenario: &scenario,
            outcomes: &outcomes,
            budgets: &budgets,
        };
        for s in sweeps.iter().skip(1) {
            swept.push(s.sweep.run_known(&source, &|| bar.inc(), Some(&known))?);
        }
        sweep_s += start.elapsed().as_secs_f64();
        Ok((outcomes, mc_s, budgets, swept, sweep_s))
    })();
    bar.finish();
    let (outcomes, mc_s, budgets, swept, sweep_s) = result?;
    let budgets: Vec<(Method, Result<Budget, BudgetError>)> =
        methods.iter().copied().zip(budgets).collect();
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
    // Whole or not at all: a temporary file beside it, renamed over it.
    northfinder_solve::output::write_atomic(&args.out, |w| {
        std::io::Write::write_all(w, page.as_bytes())
    })
    .with_context(|| format!("cannot write report `{}`", args.out.display()))?;
    emit(&format!(
        "northfinder report: {} → {} (Monte Carlo {:.2} s, budgets and sweeps {:.2} s on {} threads)\n",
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
    let mut methods = sweep::methods(&args.method);
    if methods.is_empty() {
        methods = if scenario.platform.index.is_some() {
            vec![Method::Indexed]
        } else {
            vec![Method::Paper, Method::Optimal]
        };
    }
    methods
}
