//! The Monte Carlo: many simulated records of one scenario, each solved, errors summarised.
//!
//! Trial i draws its noise from [`crate::simulate::rng`]`(seed, i)` and solves its samples as they
//! are generated (no record is stored); when the scenario's only randomness is white noise, the
//! trials are fused ([`crate::study::fused`]): the noise is dotted with the finder's weights, traced once. Trials run in parallel on rayon's pool and are collected
//! in index order, and the statistics are summed in that order, so a run's results are
//! bit-identical for any number of threads.

use std::time::Instant;

use northfinder_core::angle::wrap_pi;
use northfinder_core::bound::azimuth_crlb;
use northfinder_core::Solution;

use rayon::prelude::*;

use crate::scenario::{Scenario, Truth};
use crate::simulate::{rng, Simulator};
use crate::study::fused::{Plan, Scratch};
use crate::study::stats::Stats;
use northfinder_core::window::Window;
use northfinder_solve::checks::physics::{self, beside_ratio, Sway};
use northfinder_solve::{Method, SolveError};

/// One trial: its solution and its errors (estimate − truth, SI; azimuth wrapped to (−π, π]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trial {
    /// The trial's index.
    pub index: u64,
    /// Its solution.
    pub solution: Solution,
    /// Azimuth error, rad, in (−π, π].
    pub azimuth_error: f64,
    /// Pitch error, rad.
    pub pitch_error: f64,
    /// Roll error, rad.
    pub roll_error: f64,
    /// Gyro drift error, rad/s.
    pub gyro_drift_error: f64,
    /// Accelerometer bias error, m/s².
    pub accel_bias_error: f64,
}

impl Trial {
    fn new(index: u64, solution: Solution, truth: &Truth) -> Self {
        let (a, t) = (&solution.attitude, &truth.attitude);
        Self {
            index,
            azimuth_error: wrap_pi(a.azimuth - t.azimuth),
            pitch_error: a.pitch - t.pitch,
            roll_error: a.roll - t.roll,
            gyro_drift_error: solution.gyro_drift - truth.gyro_drift,
            accel_bias_error: solution.accel_bias - truth.accel_bias,
            solution,
        }
    }
}

/// A trial that could not be solved.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("Monte Carlo trial {index}: {error}")]
pub struct TrialError {
    /// The trial's index.
    pub index: u64,
    /// Why it failed.
    pub error: SolveError,
}

/// The most trials one run holds: 2²⁰ (1 048 576). Every trial's solution is kept (the per-trial
/// output, the percentiles), about 250 bytes each, so a run at the limit holds about 260 MB; a
/// larger study is several runs with different seeds, pooled. At this many trials a σ is known to
/// 0.07 %.
pub const MAX_TRIALS: u64 = 1 << 20;

/// Why a run gave no outcome.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
pub enum Error {
    /// More trials asked for than a run holds ([`MAX_TRIALS`]).
    #[error(
        "{trials} trials are more than one run holds (at most {MAX_TRIALS}, every trial's \
         solution being kept); run several seeds and pool them"
    )]
    TooManyTrials {
        /// The trials asked for.
        trials: u64,
    },
    /// A trial could not be solved.
    #[error(transparent)]
    Trial(#[from] TrialError),
}

/// Refuses a trial count a run cannot hold ([`MAX_TRIALS`]).
pub fn check_trials(trials: u64) -> Result<(), Error> {
    if trials > MAX_TRIALS {
        return Err(Error::TooManyTrials { trials });
    }
    Ok(())
}

/// A whole run.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    /// The method used.
    pub method: Method,
    /// The seed.
    pub seed: u64,
    /// Every trial, in index order.
    pub trials: Vec<Trial>,
    /// Statistics of the azimuth errors, rad.
    pub azimuth: Stats,
    /// Statistics of the pitch errors, rad.
    pub pitch: Stats,
    /// Statistics of the roll errors, rad.
    pub roll: Stats,
    /// Statistics of the gyro drift errors, rad/s.
    pub gyro_drift: Stats,
    /// Statistics of the accelerometer bias errors, m/s².
    pub accel_bias: Stats,
    /// The azimuth's Cramér–Rao bound from the gyro's white noise, rad (0 without noise).
    pub azimuth_crlb: f64,
    /// The mean of the azimuth σ each trial reported for itself, rad.
    pub azimuth_reported_sigma: f64,
    /// The fraction of trials whose |azimuth error| is below twice their own reported σ (0.954
    /// for Gaussian errors and honest σ).
    pub azimuth_within_2sigma: f64,
    /// The fraction of trials that `solve` would warn of base motion: the gyro's σ beyond
    /// [`northfinder_solve::checks::physics::BESIDE_WARN`] times what its white noise would give
    /// (0 on the fused path, which does not measure it).
    pub base_motion_warned: f64,
    /// The fraction of trials that `solve` would warn of a base swaying at twice the rotation
    /// frequency ([`northfinder_solve::checks::physics::Sway`]; 0 on the fused path).
    pub sway_warned: f64,
    /// The fraction of trials solved in the tapered window ([`northfinder_core::window`]).
    pub tapered: f64,
    /// Wall-clock time of the trials, s.
    pub wall_s: f64,
}

/// Runs `trials` trials of `scenario` with `method`, seeded by `seed`; refuses more than
/// [`MAX_TRIALS`], and gives the first failed trial in index order.
pub fn run(scenario: &Scenario, method: Method, trials: u64, seed: u64) -> Result<Outcome, Error> {
    run_with(scenario, method, trials, seed, &|| {})
}

/// [`run`], calling `progress` once as each trial ends (from whichever thread ran it, in no
/// particular order): a progress bar's hook.
pub fn run_with(
    scenario: &Scenario,
    method: Method,
    trials: u64,
    seed: u64,
    progress: &(dyn Fn() + Sync),
) -> Result<Outcome, Error> {
    run_each(scenario, &[method], trials, seed, progress)
        .pop()
        .expect("one outcome a method")
}

/// A run of each of `methods` (in their order), as [`run_with`] gives it for each: the same
/// trials, bit for bit, since trial i of every method draws the same stream `(seed, i)`. Methods
/// the fused path takes ([`crate::study::fused`]) run fused, one after the other; the others
/// share their records: each trial's record is made once and solved by every one of them
/// ([`Simulator::solve_each_into`]), so a study of two methods pays for one simulation a trial.
/// `progress` is called once a (trial, method).
///
/// The wall-clock time of methods sharing their records is that of them all together: each
/// [`Outcome::wall_s`] carries the whole of it.
pub fn run_each(
    scenario: &Scenario,
    methods: &[Method],
    trials: u64,
    seed: u64,
    progress: &(dyn Fn() + Sync),
) -> Vec<Result<Outcome, Error>> {
    run_each_after(scenario, methods, trials, seed, progress, &[])
}

/// [`run_each`] where some of the first trials are run already: `first[m]` a run of method
/// `methods[m]` on this scenario and seed (from a study that ran them: a report's duration
/// sweep holds the scenario's own length), whose trials are taken; only the trials after them
/// are run, and `progress` is called for those alone. Trial i draws `(seed, i)` whatever the
/// count, so these are [`run_each`]'s outcomes bit for bit, wall times aside (each outcome's
/// is that of the trials run). `first` is ignored (every trial run) unless it holds one run
/// for each method, in order, of this seed.
pub fn run_each_after(
    scenario: &Scenario,
    methods: &[Method],
    trials: u64,
    seed: u64,
    progress: &(dyn Fn() + Sync),
    first: &[Outcome],
) -> Vec<Result<Outcome, Error>> {
    if let Err(e) = check_trials(trials) {
        return methods.iter().map(|_| Err(e)).collect();
    }
    let from = taken_trials(first, methods, trials, seed);
    let sim = Simulator::new(scenario);
    let truth = *sim.truth();
    let to_trial = |index: u64, solution: Result<Solution, SolveError>| {
        solution
            .map(|solution| Trial::new(index, solution, &truth))
            .map_err(|error| TrialError { index, error })
    };
    // The taken trials up to `from`, then those run.
    let joined = |m: usize, ran: Vec<Result<Trial, TrialError>>| {
        first
            .get(m)
            .map_or(&[][..], |o| &o.trials[..from as usize])
            .iter()
            .copied()
            .map(Ok)
            .chain(ran)
            .collect::<Vec<_>>()
    };
    let mut outcomes: Vec<Option<Result<Outcome, Error>>> = methods.iter().map(|_| None).collect();
    let mut shared = Vec::new();
    for (k, &method) in methods.iter().enumerate() {
        let Some(plan) = Plan::new(&sim, method) else {
            shared.push(k);
            continue;
        };
        let start = Instant::now();
        let results: Vec<_> = (from..trials)
            .into_par_iter()
            .map_init(Scratch::default, |scratch, index| {
                let solution = plan
                    .trial(&mut rng(seed, index), scratch)
                    .map_err(SolveError::Core);
                progress();
                to_trial(index, solution)
            })
            .collect();
        let wall_s = start.elapsed().as_secs_f64();
        let results = joined(k, results);
        outcomes[k] = Some(outcome(scenario, &sim, method, seed, results, wall_s));
    }
    if !shared.is_empty() {
        let start = Instant::now();
        let which: Vec<Method> = shared.iter().map(|&k| methods[k]).collect();
        // results[trial][method]: one record a trial, solved by each shared method (a single
        // method streams its samples into the solver, no record being stored).
        let results: Vec<Vec<Result<Trial, TrialError>>> = (from..trials)
            .into_par_iter()
            .map_init(Vec::new, |rows, index| {
                let solutions = match which[..] {
                    [method] => vec![sim.solve(method, rng(seed, index))],
                    _ => sim.solve_each_into(&which, rng(seed, index), rows),
                };
                solutions
                    .into_iter()
                    .map(|solution| {
                        progress();
                        to_trial(index, solution)
                    })
                    .collect()
            })
            .collect();
        let wall_s = start.elapsed().as_secs_f64();
        for (m, &k) in shared.iter().enumerate() {
            let column = joined(k, results.iter().map(|per| per[m]).collect());
            outcomes[k] = Some(outcome(scenario, &sim, methods[k], seed, column, wall_s));
        }
    }
    outcomes
        .into_iter()
        .map(|o| o.expect("every method run"))
        .collect()
}

/// How many of the first trials [`run_each_after`] takes from `first` for a run of `trials`
/// trials of `methods` with `seed`: the fewest any method's run holds (the methods share their
/// records), at most `trials`; none unless `first` holds one run for each method, in order, of
/// this seed.
pub fn taken_trials(first: &[Outcome], methods: &[Method], trials: u64, seed: u64) -> u64 {
    let matches = first.len() == methods.len()
        && first
            .iter()
            .zip(methods)
            .all(|(o, &m)| o.method == m && o.seed == seed);
    if !matches {
        return 0;
    }
    first
        .iter()
        .map(|o| o.trials.len() as u64)
        .min()
        .unwrap_or(0)
        .min(trials)
}

/// [`run_each`] of each of `scenarios` (in their order: `runs[s][m]`), where they are one
/// scenario at several record lengths: each trial's longest record is made once and solved by
/// every method over each scenario's length ([`Simulator::solve_each_prefixes`]; a session's
/// state after n rows does not depend on what follows them), so a duration sweep pays for its
/// longest point alone. The same trials, bit for bit, as [`run_each`] of each scenario. Where
/// the scenarios are not one record at several lengths ([`Simulator::extends`]), a method runs
/// fused ([`crate::study::fused`]) or cannot stream, each scenario is run by [`run_each`].
/// `progress` is called once a (trial, method, scenario); every outcome of the shared pass
/// carries its whole wall time.
pub fn run_lengths(
    scenarios: &[Scenario],
    methods: &[Method],
    trials: u64,
    seed: u64,
    progress: &(dyn Fn() + Sync),
) -> Vec<Vec<Result<Outcome, Error>>> {
    let each = || {
        scenarios
            .iter()
            .map(|s| run_each(s, methods, trials, seed, progress))
            .collect()
    };
    if let Err(e) = check_trials(trials) {
        return scenarios
            .iter()
            .map(|_| methods.iter().map(|_| Err(e)).collect())
            .collect();
    }
    let sims: Vec<Simulator> = scenarios.iter().map(Simulator::new).collect();
    let Some(longest) = (0..sims.len()).max_by_key(|&k| sims[k].len()) else {
        return Vec::new();
    };
    let long = &sims[longest];
    let shared = scenarios.len() > 1
        && sims.iter().all(|s| long.extends(s))
        && methods
            .iter()
            .all(|&m| m.streams() && Plan::new(long, m).is_none());
    if !shared {
        return each();
    }
    // The lengths in ascending order, and where each scenario's answers are among them.
    let mut ends: Vec<usize> = sims.iter().map(Simulator::len).collect();
    ends.sort_unstable();
    ends.dedup();
    let at: Vec<usize> = sims
        .iter()
        .map(|s| ends.binary_search(&s.len()).expect("a length"))
        .collect();
    let truth = *long.truth();
    let start = Instant::now();
    // results[trial][end][method].
    let results: Vec<Vec<Vec<Result<Trial, TrialError>>>> = (0..trials)
        .into_par_iter()
        .map(|index| {
            long.solve_each_prefixes(methods, rng(seed, index), &ends)
                .into_iter()
                .map(|per_method| {
                    per_method
                        .into_iter()
                        .map(|solution| {
                            solution
                                .map(|solution| Trial::new(index, solution, &truth))
                                .map_err(|error| TrialError { index, error })
                        })
                        .collect()
                })
                .collect()
        })
        .inspect(|_| (0..methods.len() * scenarios.len()).for_each(|_| progress()))
        .collect();
    let wall_s = start.elapsed().as_secs_f64();
    scenarios
        .iter()
        .zip(&sims)
        .zip(at)
        .map(|((scenario, sim), j)| {
            methods
                .iter()
                .enumerate()
                .map(|(m, &method)| {
                    let column = results.iter().map(|per| per[j][m]).collect();
                    outcome(scenario, sim, method, seed, column, wall_s)
                })
                .collect()
        })
        .collect()
}

impl Outcome {
    /// The outcome a run of the first `trials` of these trials would give (`scenario` the one
    /// they ran on): trial i draws its stream `(seed, i)` whatever the count, so a shorter run's
    /// trials are the first of a longer one's, bit for bit, and so are its statistics. None if
    /// this run has fewer. Its wall time is 0: nothing is run.
    pub fn first(&self, scenario: &Scenario, trials: u64) -> Option<Outcome> {
        let n = usize::try_from(trials).ok()?;
        let results = self.trials.get(..n)?.iter().copied().map(Ok).collect();
        let sim = Simulator::new(scenario);
        outcome(scenario, &sim, self.method, self.seed, results, 0.0).ok()
    }
}

/// A method's outcome from its trials in index order: the first failed trial in that order
/// (the same error for any number of threads), or the statistics of them all.
fn outcome(
    scenario: &Scenario,
    sim: &Simulator,
    method: Method,
    seed: u64,
    results: Vec<Result<Trial, TrialError>>,
    wall_s: f64,
) -> Result<Outcome, Error> {
    let results: Vec<Trial> = results.into_iter().collect::<Result<_, _>>()?;
    let truth = sim.truth();
    let stats = |f: fn(&Trial) -> f64| Stats::of(results.iter().map(f)).unwrap_or_default();
    // A total over the trials as a mean per trial (0 without trials).
    let per_trial = |total: f64| total / results.len().max(1) as f64;
    let arw = sim.gyro_noise() / scenario.sampling.rate_hz.sqrt();
    let setup = sim.setup().ok();
    Ok(Outcome {
        method,
        seed,
        azimuth: stats(|t| t.azimuth_error),
        pitch: stats(|t| t.pitch_error),
        roll: stats(|t| t.roll_error),
        gyro_drift: stats(|t| t.gyro_drift_error),
        accel_bias: stats(|t| t.accel_bias_error),
        azimuth_reported_sigma: per_trial(results.iter().map(|t| t.solution.sigma.azimuth).sum()),
        azimuth_within_2sigma: per_trial(
            results
                .iter()
                .filter(|t| t.azimuth_error.abs() < 2.0 * t.solution.sigma.azimuth)
                .count() as f64,
        ),
        tapered: per_trial(
            results
                .iter()
                .filter(|t| t.solution.demodulation.window == Window::Tapered)
                .count() as f64,
        ),
        base_motion_warned: per_trial(
            results
                .iter()
                .filter(|t| beside_ratio(&t.solution).is_some_and(|r| r > physics::BESIDE_WARN))
                .count() as f64,
        ),
        sway_warned: per_trial(
            results
                .iter()
                .filter(|t| setup.is_some_and(|s| Sway::warned(&s, &t.solution).is_some()))
                .count() as f64,
        ),
        azimuth_crlb: azimuth_crlb(
            arw,
            if method == Method::Indexed {
                // At rest only the dwells' samples count.
                per_trial(
                    results
                        .iter()
                        .map(|t| t.solution.demodulation.samples_used as f64)
                        .sum(),
                ) / scenario.sampling.rate_hz
            } else {
                sim.whole_revolution_time()
            },
            &truth.site,
            truth.geometry.gyro.skew,
        ),
        trials: results,
        wall_s,
    })
}
