//! Parameter sweeps: one numeric scenario key stepped through a list of values, a Monte Carlo of
//! each method at each value, and the spread of its errors beside the azimuth σ predicted for it.
//!
//! ```no_run
//! use northfinder_solve::Method;
//! use northfinder_sim::study::sweep::{self, Source, Sweep};
//!
//! let source = Source::read_path("scenarios/paper.toml".as_ref(), Vec::new())?;
//! let sweep = Sweep {
//!     key: "sampling.duration_s".into(),
//!     values: sweep::linear(36.0, 144.0, 4)?,
//!     methods: vec![Method::Paper, Method::Optimal],
//!     trials: 200,
//!     seed: 1,
//! };
//! let outcome = sweep.run(&source)?;
//! for curve in outcome.curves() {
//!     println!("{}: σ {:?} rad, predicted {:?} rad", curve.method.name(), curve.sigma, curve.predicted);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! **Refusals.** A (value, method) whose Monte Carlo the solver refuses (the record that value
//! makes cannot support a solution) is kept as a [`Refusal`] with its reason, and the sweep goes
//! on; a sweep with nothing solved is an error, the first refusal's.
//!
//! **Common random numbers.** Every (value, method) runs with the same seed, so trial i draws its
//! noise from the same stream `(seed, i)` ([`crate::simulate::rng`]) at every value and for every
//! method. Two points of a sweep then differ by what the parameter does to the same noise, not by
//! a fresh draw of it: a curve is smooth, and the difference between two values or two methods
//! has far less variance than it would from independent runs (the comparison a sweep is for). The
//! price: the points of one sweep are correlated, so a level shared by the whole curve is one
//! draw's luck — its uncertainty is that of a single point (a sample σ of n trials is known to
//! about 1/√(2(n − 1)) relative), however smooth the curve looks. The methods of one value see
//! the same records, so each record is made once and solved by all of them
//! ([`montecarlo::run_each`]), and the value's budget is made once for all of them.
//!
//! The key is any numeric key of the scenario file (a row of [`keys::KEYS`], listed in
//! `scenarios/README.md`), dotted as `table.key` (`sampling.duration_s`, `platform.rate_deg_s`,
//! `site.latitude_deg`, `gyro.angle_random_walk_deg_rt_h`, `platform.ripple_1x`, …), a list
//! entry's key by the entry's index (`base.motion.0.frequency_hz`). Each value is set in the base
//! scenario (after its overrides: it wins over them), and every resulting scenario is checked
//! before the first trial runs, so a value out of range fails at once, naming the key.

use std::path::Path;
use std::time::Instant;

use crate::scenario::keys::{self, Key, Kind, Value};
use crate::scenario::{OverrideError, Scenario, ScenarioError};
use crate::study::budget::{budgets_each, Budget, BudgetError};
use crate::study::montecarlo::{self, Outcome};
use crate::study::stats::Stats;
use northfinder_solve::Method;

/// Where a sweep's scenario comes from: its TOML text, the name used for it in messages, and
/// the base overrides (`table.key=value`, as for [`Scenario::read_path_with`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Source {
    text: String,
    file: String,
    overrides: Vec<String>,
    calibration: Option<northfinder_solve::calibration::Calibration>,
    window: Option<northfinder_core::window::Window>,
}

impl Source {
    /// A source from TOML text; `file` names it in messages.
    pub fn new(text: impl Into<String>, file: impl Into<String>, overrides: Vec<String>) -> Self {
        Self {
            text: text.into(),
            file: file.into(),
            overrides,
            calibration: None,
            window: None,
        }
    }

    /// The same source, its scenarios solved in `window` ([`Scenario::window`]).
    pub fn with_window(mut self, window: Option<northfinder_core::window::Window>) -> Self {
        self.window = window;
        self
    }

    /// The same source, its scenarios solved with `calibration` ([`Scenario::calibration`]).
    pub fn with_calibration(
        mut self,
        calibration: Option<northfinder_solve::calibration::Calibration>,
    ) -> Self {
        self.calibration = calibration;
        self
    }

    /// A source from a scenario file.
    pub fn read_path(path: &Path, overrides: Vec<String>) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            file: file.clone(),
            source,
        })?;
        Ok(Self::new(text, file, overrides))
    }

    /// The name of the scenario in messages (its path).
    pub fn file(&self) -> &str {
        &self.file
    }

    /// The base overrides.
    pub fn overrides(&self) -> &[String] {
        &self.overrides
    }

    /// The scenario with its base overrides, checked.
    pub fn base(&self) -> Result<Scenario, ScenarioError> {
        let mut s = Scenario::from_toml_with(&self.text, &self.file, &self.overrides)?;
        s.calibration = self.calibration;
        s.window = self.window;
        Ok(s)
    }
}

/// What a sweep does: step `key` through `values`, and at each run `trials` trials of every
/// method in `methods`, all seeded by `seed` (common random numbers: see the module's notes).
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The scenario key, dotted (`sampling.duration_s`).
    pub key: String,
    /// Its values, in the key's own (data-sheet) unit, in the order they are run and reported.
    pub values: Vec<f64>,
    /// The methods, in the order they are run and reported.
    pub methods: Vec<Method>,
    /// Trials of each (value, method).
    pub trials: u64,
    /// The seed of every (value, method).
    pub seed: u64,
}

/// Why a sweep could not be made or run.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// The list or the range of values is malformed (the message says how).
    #[error("sweep values: {0}")]
    Values(String),
    /// The sweep itself is empty: no values, no methods or no trials.
    #[error("sweep: {0}")]
    Empty(&'static str),
    /// The base scenario (file and base overrides) is refused.
    #[error(transparent)]
    Base(#[from] ScenarioError),
    /// The key cannot be swept: unknown, or not numeric.
    #[error("sweep parameter `{key}`: {message}")]
    Key {
        /// The key.
        key: String,
        /// Why.
        message: String,
    },
    /// The scenario at one of the values is refused (a value out of the key's range, …).
    #[error("sweep parameter `{key}` = {value}: {source}")]
    Scenario {
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// The scenario's refusal, which names the key and its rule.
        source: ScenarioError,
    },
    /// More trials a point than a run holds.
    #[error(transparent)]
    Trials(#[from] montecarlo::Error),
    /// A trial at one of the values could not be solved.
    #[error("sweep parameter `{key}` = {value}, {method} method: {source}")]
    Trial {
        /// The key.
        key: String,
        /// The value.
        value: f64,
        /// The method's name.
        method: &'static str,
        /// The failed trial.
        source: montecarlo::Error,
    },
}

/// `steps` values from `start` to `stop`, both included, equally spaced:
/// `vᵢ = start + (stop − start)·i/(steps − 1)`. One step is allowed only when `start == stop`.
pub fn linear(start: f64, stop: f64, steps: usize) -> Result<Vec<f64>, SweepError> {
    check_range(start, stop, steps)?;
    if steps == 1 {
        return Ok(vec![start]);
    }
    let last = (steps - 1) as f64;
    Ok((0..steps)
        .map(|i| match i {
            0 => start,
            i if i == steps - 1 => stop,
            i => start + (stop - start) * (i as f64 / last),
        })
        .collect())
}

/// `steps` values from `start` to `stop`, both included, in geometric progression (equally
/// spaced on a log scale): `vᵢ = start·(stop/start)^(i/(steps − 1))`. Both ends must be positive.
pub fn geometric(start: f64, stop: f64, steps: usize) -> Result<Vec<f64>, SweepError> {
    check_range(start, stop, steps)?;
    if start <= 0.0 || stop <= 0.0 {
        return Err(SweepError::Values(format!(
            "a logarithmic range needs positive ends, not {start} and {stop}"
        )));
    }
    Ok(linear(start.ln(), stop.ln(), steps)?
        .into_iter()
        .enumerate()
        .map(|(i, x)| match i {
            0 => start,
            i if i == steps - 1 => stop,
            _ => x.exp(),
        })
        .collect())
}

fn check_range(start: f64, stop: f64, steps: usize) -> Result<(), SweepError> {
    if !start.is_finite() || !stop.is_finite() {
        return Err(SweepError::Values(format!(
            "the ends of a range must be finite numbers, not {start} and {stop}"
        )));
    }
    match steps {
        0 => Err(SweepError::Values("a range needs at least one step".into())),
        1 if start != stop => Err(SweepError::Values(format!(
            "one step cannot go from {start} to {stop}: STEPS counts the points, both ends \
             included (at least 2)"
        ))),
        _ => Ok(()),
    }
}

/// Values from a comma-separated list, `a,b,c` (spaces allowed; finite numbers only).
pub fn parse_values(text: &str) -> Result<Vec<f64>, SweepError> {
    let values = text
        .split(',')
        .map(|v| {
            let v = v.trim();
            match v.parse::<f64>() {
                Ok(x) if x.is_finite() => Ok(x),
                _ => Err(SweepError::Values(format!(
                    "`{v}` in `{text}` is not a finite number (expected a,b,c)"
                ))),
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(values)
}

/// Values from a range `START:STOP:STEPS` (STEPS points, both ends included), equally spaced
/// ([`linear`]) or, with `log`, in geometric progression ([`geometric`]).
pub fn parse_range(text: &str, log: bool) -> Result<Vec<f64>, SweepError> {
    let bad = |why: String| SweepError::Values(format!("range `{text}`: {why}"));
    let parts: Vec<&str> = text.split(':').map(str::trim).collect();
    let [start, stop, steps] = parts[..] else {
        return Err(bad("expected START:STOP:STEPS".into()));
    };
    let number = |s: &str| {
        s.parse::<f64>()
            .map_err(|_| bad(format!("`{s}` is not a number")))
    };
    let (start, stop) = (number(start)?, number(stop)?);
    let steps: usize = steps
        .parse()
        .map_err(|_| bad(format!("STEPS `{steps}` is not a whole number")))?;
    let values = if log {
        geometric(start, stop, steps)
    } else {
        linear(start, stop, steps)
    };
    values.map_err(|e| match e {
        SweepError::Values(why) => bad(why),
        e => e,
    })
}

/// Where a predicted azimuth σ comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PredictionSource {
    /// The error budget's random terms ([`crate::study::budget::Budget::sigma`]).
    Budget,
    /// The Cramér–Rao bound from the gyro's white noise
    /// ([`northfinder_core::bound::azimuth_crlb`]), where the budget cannot treat the scenario.
    Crlb,
}

impl PredictionSource {
    /// Its name in reports: `budget` or `crlb`.
    pub fn name(self) -> &'static str {
        match self {
            PredictionSource::Budget => "budget",
            PredictionSource::Crlb => "crlb",
        }
    }
}

/// A predicted azimuth σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Prediction {
    /// The σ, rad.
    pub sigma: f64,
    /// Where it comes from.
    pub source: PredictionSource,
    /// The budget's deterministic terms added (a bias, not a σ), rad; `None` where the
    /// prediction is the bound.
    pub bias: Option<f64>,
}

/// One (value, method) of a sweep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// The key's value.
    pub value: f64,
    /// The method.
    pub method: Method,
    /// Statistics of the azimuth errors (wrapped to (−π, π]), rad: σ, RMS, bias, p95, max.
    pub azimuth: Stats,
    /// Statistics of the pitch errors, rad.
    pub pitch: Stats,
    /// Statistics of the roll errors, rad.
    pub roll: Stats,
    /// The predicted azimuth σ: the budget's where it can be made for this method, else the
    /// Cramér–Rao bound.
    pub predicted: Prediction,
    /// The Cramér–Rao bound on the azimuth σ, rad (0 without white gyro noise).
    pub crlb: f64,
    /// The mean of the azimuth σ each trial reported for itself, rad.
    pub reported_sigma: f64,
    /// The fraction of trials with |azimuth error| below twice their own reported σ.
    pub within_2sigma: f64,
    /// Wall-clock time of its trials, s: of all the methods of its value together (their
    /// records are shared), of all the values of one pass where a duration sweep solves its
    /// lengths together ([`montecarlo::run_lengths`]), and 0 for a point taken from a known run
    /// ([`Sweep::run_known`]).
    pub wall_s: f64,
}

/// One method's curve across the values, for a plot: the key's values and, at each, the
/// Monte Carlo azimuth σ and the predicted one (rad).
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// The method.
    pub method: Method,
    /// The key's values, in sweep order.
    pub values: Vec<f64>,
    /// The Monte Carlo azimuth σ at each value, rad.
    pub sigma: Vec<f64>,
    /// The predicted azimuth σ at each value, rad.
    pub predicted: Vec<f64>,
    /// Where each prediction comes from.
    pub sources: Vec<PredictionSource>,
}

/// A (value, method) whose Monte Carlo the solver refused: the record the value makes cannot
/// support a solution (too few revolutions, a spin that never settles, an encoder too coarse to
/// move between samples, …). The sweep goes on without it.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    /// The key's value.
    pub value: f64,
    /// The method.
    pub method: Method,
    /// Why, as the solver says it (naming the trial).
    pub reason: String,
}

/// A whole sweep's results.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepOutcome {
    /// The scenario's name (its path).
    pub file: String,
    /// The base overrides.
    pub overrides: Vec<String>,
    /// The key swept.
    pub key: String,
    /// Its values, in sweep order.
    pub values: Vec<f64>,
    /// The methods, in sweep order.
    pub methods: Vec<Method>,
    /// Trials of each point.
    pub trials: u64,
    /// The seed of every point.
    pub seed: u64,
    /// Every (value, method) solved, value-major: for each value, each method in order.
    pub points: Vec<Point>,
    /// The (value, method) pairs the solver refused, in the same order.
    pub refused: Vec<Refusal>,
    /// Wall-clock time of the whole sweep, s.
    pub wall_s: f64,
}

impl SweepOutcome {
    /// The points of `method`, in value order.
    pub fn series(&self, method: Method) -> impl Iterator<Item = &Point> + '_ {
        self.points.iter().filter(move |p| p.method == method)
    }

    /// The point at value number `index` (in sweep order) for `method`.
    pub fn point(&self, index: usize, method: Method) -> Option<&Point> {
        let value = *self.values.get(index)?;
        self.series(method).find(|p| p.value == value)
    }

    /// The refusal of the value at `index` for `method`, if the solver refused it.
    pub fn refusal(&self, index: usize, method: Method) -> Option<&Refusal> {
        let value = *self.values.get(index)?;
        self.refused
            .iter()
            .find(|r| r.method == method && r.value == value)
    }

    /// `method`'s curve, or `None` if it was not swept.
    pub fn curve(&self, method: Method) -> Option<Curve> {
        if !self.methods.contains(&method) {
            return None;
        }
        let points: Vec<&Point> = self.series(method).collect();
        Some(Curve {
            method,
            values: points.iter().map(|p| p.value).collect(),
            sigma: points.iter().map(|p| p.azimuth.std).collect(),
            predicted: points.iter().map(|p| p.predicted.sigma).collect(),
            sources: points.iter().map(|p| p.predicted.source).collect(),
        })
    }

    /// Every method's curve, in sweep order.
    pub fn curves(&self) -> Vec<Curve> {
        self.methods.iter().filter_map(|&m| self.curve(m)).collect()
    }
}

/// Runs already made that a sweep's point may be ([`Sweep::run_known`]): the Monte Carlo of
/// some methods on one scenario and seed, and their budgets, in the same methods' order.
#[derive(Clone, Copy, Debug)]
pub struct Known<'a> {
    /// The scenario they ran on.
    pub scenario: &'a Scenario,
    /// Each method's Monte Carlo.
    pub outcomes: &'a [Outcome],
    /// Each method's budget, in the outcomes' order.
    pub budgets: &'a [Result<Budget, BudgetError>],
}

/// What a sweep ran at one of its points ([`Sweep::run_keeping`]): each method's Monte Carlo
/// there and its budget, in the sweep's methods' order.
#[derive(Clone, Debug)]
pub struct Kept {
    /// Each method's Monte Carlo.
    pub outcomes: Vec<Outcome>,
    /// Each method's budget.
    pub budgets: Vec<Result<Budget, BudgetError>>,
}

impl Known<'_> {
    /// Each of `methods`' run of `trials` trials of `scenario` with `seed`, where these runs
    /// are of that scenario and seed and hold that many trials of every one of the methods.
    fn runs(
        &self,
        scenario: &Scenario,
        methods: &[Method],
        trials: u64,
        seed: u64,
    ) -> Option<Vec<Result<Outcome, montecarlo::Error>>> {
        if self.scenario != scenario {
            return None;
        }
        methods
            .iter()
            .map(|&m| {
                let run = self
                    .outcomes
                    .iter()
                    .find(|o| o.method == m && o.seed == seed)?;
                run.first(scenario, trials).map(Ok)
            })
            .collect()
    }

    /// Each of `methods`' budget of `scenario`, where these are of it and every one was made.
    fn budgets(
        &self,
        scenario: &Scenario,
        methods: &[Method],
    ) -> Option<Vec<Result<Budget, BudgetError>>> {
        if self.scenario != scenario {
            return None;
        }
        methods
            .iter()
            .map(|&m| {
                let k = self.outcomes.iter().position(|o| o.method == m)?;
                self.budgets.get(k)?.as_ref().ok().cloned().map(Ok)
            })
            .collect()
    }
}

impl Sweep {
    /// The number of trials the whole sweep runs: values × methods × trials (a progress bar's
    /// length), saturating at `u64::MAX`.
    pub fn total_trials(&self) -> u64 {
        (self.values.len() as u64)
            .saturating_mul(self.methods.len() as u64)
            .saturating_mul(self.trials)
    }

    /// The scenario at each value, in order, each checked (without running anything).
    pub fn scenarios(&self, source: &Source) -> Result<Vec<Scenario>, SweepError> {
        if self.values.is_empty() {
            return Err(SweepError::Empty("no values to sweep"));
        }
        let base = source.base()?;
        let (key, entry) = target(&base, &self.key)?;
        self.values
            .iter()
            .map(|&value| self.at(&base, source.file(), key, entry, value))
            .collect()
    }

    /// Runs the sweep.
    pub fn run(&self, source: &Source) -> Result<SweepOutcome, SweepError> {
        self.run_with(source, &|| {})
    }

    /// [`Sweep::run`], calling `progress` once as each trial ends ([`montecarlo::run_with`]):
    /// [`Sweep::total_trials`] calls in all.
    pub fn run_with(
        &self,
        source: &Source,
        progress: &(dyn Fn() + Sync),
    ) -> Result<SweepOutcome, SweepError> {
        self.run_known(source, progress, None)
    }

    /// [`Sweep::run_with`], a point whose scenario is `known`'s taken from it rather than run
    /// again (the same trials, bit for bit: [`Outcome::first`]; the same budgets), its trials
    /// counted to `progress` at once. A report's rate sweep is passed its Monte Carlo: the
    /// scenario's own rate is one of its points (its duration sweep, run first, gives the Monte
    /// Carlo its first trials instead: [`Sweep::run_keeping`]).
    pub fn run_known(
        &self,
        source: &Source,
        progress: &(dyn Fn() + Sync),
        known: Option<&Known>,
    ) -> Result<SweepOutcome, SweepError> {
        self.run_keeping(source, progress, known, None)
            .map(|(outcome, _)| outcome)
    }

    /// [`Sweep::run_known`], also giving back what it ran at the first point whose scenario is
    /// `keep` (where every method solved all its trials there): its Monte Carlo and budgets,
    /// for a caller that needs them at more trials ([`montecarlo::run_each_after`]). A report's
    /// duration sweep holds the scenario's own length, solved in the same pass as the longest
    /// one for the cost of finishing its sessions.
    pub fn run_keeping(
        &self,
        source: &Source,
        progress: &(dyn Fn() + Sync),
        known: Option<&Known>,
        keep: Option<&Scenario>,
    ) -> Result<(SweepOutcome, Option<Kept>), SweepError> {
        if self.methods.is_empty() {
            return Err(SweepError::Empty("no methods to run"));
        }
        if self.trials == 0 {
            return Err(SweepError::Empty("no trials to run (at least 1)"));
        }
        montecarlo::check_trials(self.trials)?;
        let start = Instant::now();
        let scenarios = self.scenarios(source)?;
        let mut points = Vec::with_capacity(scenarios.len() * self.methods.len());
        let (mut refused, mut first_refusal) = (Vec::new(), None);
        // Each value's records are made once for all the methods, and a record long enough for
        // several values once for all of them (a duration sweep:
        // [`montecarlo::run_lengths`]); a value that is a known run is taken from it.
        let mut runs: Vec<Option<Vec<Result<Outcome, montecarlo::Error>>>> = scenarios
            .iter()
            .map(|scenario| {
                known.and_then(|k| k.runs(scenario, &self.methods, self.trials, self.seed))
            })
            .collect();
        let taken = runs.iter().filter(|r| r.is_some()).count() as u64;
        (0..taken * self.trials * self.methods.len() as u64).for_each(|_| progress());
        let left: Vec<usize> = (0..scenarios.len())
            .filter(|&k| runs[k].is_none())
            .collect();
        let ran = montecarlo::run_lengths(
            &left
                .iter()
                .map(|&k| scenarios[k].clone())
                .collect::<Vec<_>>(),
            &self.methods,
            self.trials,
            self.seed,
            progress,
        );
        for (k, run) in left.into_iter().zip(ran) {
            runs[k] = Some(run);
        }
        // Each value's budgets: a known run's taken, the others made for the values some method
        // solved, at several lengths in one pass ([`budgets_each`]).
        let mut budgets: Vec<Option<Vec<Result<Budget, BudgetError>>>> = scenarios
            .iter()
            .map(|scenario| known.and_then(|k| k.budgets(scenario, &self.methods)))
            .collect();
        let need: Vec<usize> = (0..scenarios.len())
            .filter(|&k| {
                budgets[k].is_none()
                    && runs[k]
                        .as_ref()
                        .is_some_and(|r| r.iter().any(Result::is_ok))
            })
            .collect();
        let made = budgets_each(
            &need
                .iter()
                .map(|&k| scenarios[k].clone())
                .collect::<Vec<_>>(),
            &self.methods,
        );
        for (k, made) in need.into_iter().zip(made) {
            budgets[k] = Some(made);
        }
        let kept = keep.and_then(|keep| {
            let k = scenarios.iter().position(|s| s == keep)?;
            let outcomes = runs[k]
                .as_ref()?
                .iter()
                .map(|r| r.as_ref().ok().cloned())
                .collect::<Option<Vec<_>>>()?;
            Some(Kept {
                outcomes,
                budgets: budgets[k].clone()?,
            })
        });
        for ((&value, runs), budgets) in self.values.iter().zip(runs).zip(budgets) {
            let runs = runs.expect("every value run or taken");
            for (&method, run) in self.methods.iter().zip(runs) {
                let o = match run {
                    Ok(o) => o,
                    Err(source) => {
                        let error = SweepError::Trial {
                            key: self.key.clone(),
                            value,
                            method: method.name(),
                            source,
                        };
                        refused.push(Refusal {
                            value,
                            method,
                            reason: source.to_string(),
                        });
                        first_refusal.get_or_insert(error);
                        continue;
                    }
                };
                let budget = &budgets.as_ref().expect("a value some method solved")[self
                    .methods
                    .iter()
                    .position(|&m| m == method)
                    .expect("a sweep's method")];
                let predicted = match budget {
                    Ok(b) => Prediction {
                        sigma: b.sigma(),
                        source: PredictionSource::Budget,
                        bias: Some(b.bias()),
                    },
                    Err(_) => Prediction {
                        sigma: o.azimuth_crlb,
                        source: PredictionSource::Crlb,
                        bias: None,
                    },
                };
                points.push(Point {
                    value,
                    method,
                    azimuth: o.azimuth,
                    pitch: o.pitch,
                    roll: o.roll,
                    predicted,
                    crlb: o.azimuth_crlb,
                    reported_sigma: o.azimuth_reported_sigma,
                    within_2sigma: o.azimuth_within_2sigma,
                    wall_s: o.wall_s,
                });
            }
        }
        // A sweep with nothing solved is an error: the first refusal's.
        if points.is_empty() {
            if let Some(error) = first_refusal {
                return Err(error);
            }
        }
        let outcome = SweepOutcome {
            file: source.file.clone(),
            overrides: source.overrides.clone(),
            key: self.key.clone(),
            values: self.values.clone(),
            methods: self.methods.clone(),
            trials: self.trials,
            seed: self.seed,
            points,
            refused,
            wall_s: start.elapsed().as_secs_f64(),
        };
        Ok((outcome, kept))
    }

    /// The base scenario with the key (`key` at `entry`) set to `value`, checked.
    fn at(
        &self,
        base: &Scenario,
        file: &str,
        key: &Key,
        entry: usize,
        value: f64,
    ) -> Result<Scenario, SweepError> {
        if !value.is_finite() {
            return Err(SweepError::Values(format!(
                "`{}` cannot be set to {value}",
                self.key
            )));
        }
        let refused = |source| SweepError::Scenario {
            key: self.key.clone(),
            value,
            source,
        };
        let value_of_kind = match key.kind() {
            Kind::Whole if value.fract() != 0.0 => {
                return Err(SweepError::Key {
                    key: self.key.clone(),
                    message: format!("takes whole numbers, not {value}"),
                })
            }
            Kind::Whole if (0.0..=f64::from(u32::MAX)).contains(&value) => {
                Value::Whole(value as u32)
            }
            Kind::Whole => {
                return Err(refused(ScenarioError::OutOfRange {
                    file: file.to_owned(),
                    key: key.spelled(entry),
                    value,
                    rule: key.range.map_or("must be a whole number", |r| r.rule),
                }))
            }
            _ => Value::Number(value),
        };
        let mut scenario = base.clone();
        let set = key.set(&mut scenario, entry, value_of_kind);
        debug_assert!(set, "the target was found in the base scenario");
        scenario.check(file).map_err(refused)?;
        Ok(scenario)
    }
}

/// The numeric key `path` names ([`keys::find`]) and its list entry, present in the base
/// scenario; else why it cannot be swept.
fn target(base: &Scenario, path: &str) -> Result<(&'static Key, usize), SweepError> {
    let fail = |message: String| SweepError::Key {
        key: path.to_owned(),
        message,
    };
    let parts: Vec<&str> = path.split('.').collect();
    if path.contains('=') || parts.iter().any(|p| p.trim().is_empty() || *p != p.trim()) {
        return Err(fail(
            "expected a dotted scenario key such as `sampling.duration_s`".into(),
        ));
    }
    let Some((key, entry)) = keys::find(path) else {
        return Err(fail(unknown(&parts)));
    };
    if !key.kind().is_numeric() {
        let value = key
            .get(base, entry)
            .map_or(String::new(), |v| format!(" ({})", v.toml()));
        return Err(fail(format!(
            "holds a {}{value}, not a number: only numeric keys can be swept",
            key.kind().toml_type()
        )));
    }
    if key.get(base, entry).is_some() {
        return Ok((key, entry));
    }
    Err(fail(match key.list() {
        Some(list) if list.is_empty(base) => format!(
            "the scenario has no `[[{}]]` entries; write them in the file (or with --set) to \
             sweep their keys",
            list.path
        ),
        Some(list) if entry >= list.len(base) => OverrideError::NoEntry {
            list: list.path.to_owned(),
            index: entry,
            len: list.len(base),
        }
        .to_string(),
        Some(list) => format!("`[[{}]]` entry {entry} has no `{}`", list.path, key.name()),
        None => format!(
            "the scenario has no `[{}]` table; write it in the file (or with --set) to sweep \
             its keys",
            key.table()
        ),
    }))
}

/// Why `parts` (a dotted path that is no key) cannot be swept: a table, a list, a key taken for
/// a table, or no such key (with what the deepest table it names holds).
fn unknown(parts: &[&str]) -> String {
    // The path as the table spells it: a list entry's index as `N`.
    let spelled: Vec<&str> = parts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let after_list = keys::LISTS.iter().any(|l| parts[..i].join(".") == l.path);
            if after_list && p.bytes().all(|b| b.is_ascii_digit()) {
                "N"
            } else {
                p
            }
        })
        .collect();
    let is_table = |t: &str| {
        keys::KEYS
            .iter()
            .any(|k| k.table() == t || k.table().starts_with(&format!("{t}.")))
    };
    let path = spelled.join(".");
    if let Some(list) = keys::LISTS.iter().find(|l| l.path == path) {
        let example = list
            .keys()
            .find(|k| k.kind().is_numeric())
            .map_or("", |k| k.name());
        return format!(
            "is a list of tables, not a number: only numeric keys can be swept (a key of one \
             entry can, as in `{}.0.{example}`)",
            list.path
        );
    }
    if is_table(&path) {
        return "is a table, not a number: only numeric keys can be swept".into();
    }
    for i in 1..spelled.len() {
        let prefix = spelled[..i].join(".");
        if let Some((key, _)) = keys::find(&parts[..i].join(".")) {
            return format!(
                "`{}` is a {}, not a table",
                parts[..i].join("."),
                key.kind().toml_type()
            );
        }
        if keys::LISTS.iter().any(|l| l.path == prefix) && spelled[i] != "N" {
            return OverrideError::NoIndex {
                list: prefix,
                key: parts[i..].join("."),
            }
            .to_string();
        }
    }
    // The deepest table the path names, and what it holds.
    let table = (1..spelled.len())
        .rev()
        .map(|i| spelled[..i].join("."))
        .find(|t| is_table(t));
    let holds = |t: &str| -> Vec<String> {
        let mut names: Vec<String> = Vec::new();
        for k in keys::KEYS {
            let member = match k.path.strip_prefix(t) {
                _ if t.is_empty() => Some(format!("{}.…", k.group().name())),
                Some(rest) => rest
                    .strip_prefix('.')
                    .map(|rest| match rest.split_once('.') {
                        None => rest.to_owned(),
                        Some((sub, _))
                            if keys::LISTS.iter().any(|l| l.path == format!("{t}.{sub}")) =>
                        {
                            format!("{sub}.N.…")
                        }
                        Some((sub, _)) => format!("{sub}.…"),
                    }),
                None => None,
            };
            if let Some(m) = member.filter(|m| !names.contains(m)) {
                names.push(m);
            }
        }
        names
    };
    let within = match &table {
        None => format!("a scenario has the tables {}", holds("").join(", ")),
        Some(t) => match t.strip_suffix(".N") {
            Some(list) => format!("`[[{list}]]` entries have {}", holds(t).join(", ")),
            None => format!("`[{t}]` has {}", holds(t).join(", ")),
        },
    };
    format!("no such scenario key ({within}; see scenarios/README.md)")
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicU64, Ordering};

    const PAPER: &str = include_str!("../../../../scenarios/paper.toml");

    fn paper() -> Source {
        Source::new(PAPER, "paper.toml", Vec::new())
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * y.abs())
    }

    #[test]
    fn linear_spacing_includes_both_ends() {
        assert_eq!(linear(36.0, 144.0, 4).unwrap(), [36.0, 72.0, 108.0, 144.0]);
        assert_eq!(linear(1.0, 0.0, 3).unwrap(), [1.0, 0.5, 0.0]);
        assert_eq!(linear(5.0, 5.0, 1).unwrap(), [5.0]);
        // 0.1 steps that do not add up exactly still end exactly on STOP.
        let v = linear(0.0, 0.3, 4).unwrap();
        assert_eq!((v[0], v[3]), (0.0, 0.3));
        assert!(close(&v[1..3], &[0.1, 0.2]), "{v:?}");
        assert!(linear(0.0, 1.0, 1).is_err());
        assert!(linear(0.0, 1.0, 0).is_err());
        assert!(linear(0.0, f64::INFINITY, 3).is_err());
    }

    #[test]
    fn geometric_spacing_has_a_constant_ratio() {
        let v = geometric(1.0, 1000.0, 4).unwrap();
        assert!(close(&v, &[1.0, 10.0, 100.0, 1000.0]), "{v:?}");
        assert_eq!((v[0], v[3]), (1.0, 1000.0));
        let v = geometric(0.004, 0.064, 5).unwrap();
        for w in v.windows(2) {
            assert!((w[1] / w[0] - 2.0).abs() < 1e-12, "{v:?}");
        }
        for (a, b) in [(0.0, 1.0), (-1.0, 1.0), (1.0, -2.0)] {
            let e = geometric(a, b, 3).unwrap_err().to_string();
            assert!(e.contains("positive"), "{e}");
        }
    }

    #[test]
    fn parsing_values_and_ranges() {
        assert_eq!(parse_values("1, 2.5,3e1").unwrap(), [1.0, 2.5, 30.0]);
        assert!(parse_values("1,,2").is_err());
        assert!(parse_values("1,nan").is_err());
        assert_eq!(
            parse_range("36:144:4", false).unwrap(),
            [36.0, 72.0, 108.0, 144.0]
        );
        assert!(close(
            &parse_range("1:100:3", true).unwrap(),
            &[1.0, 10.0, 100.0]
        ));
        for bad in ["1:2", "1:2:3:4", "a:2:3", "1:2:x", "1:2:-3", "1:2:1.5"] {
            let e = parse_range(bad, false).unwrap_err().to_string();
            assert!(e.contains(bad), "{bad}: {e}");
        }
        let e = parse_range("0:10:3", true).unwrap_err().to_string();
        assert!(e.contains("positive") && e.contains("0:10:3"), "{e}");
    }

    /// The azimuth σ of the paper method falls with the record's length as the budget predicts
    /// (∝ 1/√T), and the budget is the prediction used.
    ///
    /// Tolerance: a sample σ of n = 200 Gaussian trials has relative standard error
    /// 1/√(2(n − 1)) = 5.0%; each σ must be within 4 of those (±20%) of the budget's, which a new
    /// seed would break by chance with probability ≈ 6e-5 per point. The seed is fixed. The σ must
    /// fall strictly from 1 to 2 to 4 revolutions: the budget's falls by √2 (29%) per step, 4
    /// standard errors of the difference of two correlated σ at most.
    #[test]
    fn sigma_falls_with_duration_as_the_budget_predicts() {
        let n = 200;
        let sweep = Sweep {
            key: "sampling.duration_s".into(),
            values: vec![72.0, 144.0, 288.0],
            methods: vec![Method::Paper],
            trials: n,
            seed: 2024,
        };
        let calls = AtomicU64::new(0);
        let o = sweep
            .run_with(&paper(), &|| {
                calls.fetch_add(1, Ordering::Relaxed);
            })
            .unwrap();
        assert_eq!(calls.into_inner(), sweep.total_trials());
        assert_eq!(o.points.len(), 3);
        let tolerance = 4.0 / (2.0 * (n as f64 - 1.0)).sqrt();
        for p in &o.points {
            assert_eq!(p.predicted.source, PredictionSource::Budget);
            let ratio = p.azimuth.std / p.predicted.sigma;
            assert!(
                (ratio - 1.0).abs() < tolerance,
                "T = {} s: σ {:.4}′ vs budget {:.4}′",
                p.value,
                p.azimuth.std / northfinder_core::units::ARCMIN,
                p.predicted.sigma / northfinder_core::units::ARCMIN
            );
            // The bias is within 4 standard errors of the mean (σ/√n) of zero.
            assert!(p.azimuth.mean.abs() < 4.0 * p.predicted.sigma / (n as f64).sqrt());
            assert!(p.azimuth.p95_abs > p.azimuth.std && p.azimuth.p95_abs <= p.azimuth.max_abs);
            assert!(p.pitch.std > 0.0 && p.roll.std > 0.0);
        }
        let curve = o.curve(Method::Paper).unwrap();
        assert_eq!(curve.values, [72.0, 144.0, 288.0]);
        for (w, p) in curve.sigma.windows(2).zip(curve.predicted.windows(2)) {
            assert!(w[1] < w[0], "σ does not fall: {:?}", curve.sigma);
            // White noise: the prediction scales as 1/√T exactly.
            assert!(
                (p[0] / p[1] - 2f64.sqrt()).abs() < 1e-3,
                "{:?}",
                curve.predicted
            );
        }
        assert!(o.curve(Method::Optimal).is_none());
        assert_eq!(o.point(2, Method::Paper), o.points.last());
    }

    /// A point that is a known run's scenario is taken from it, and is what running it gives,
    /// bit for bit (the wall times aside): from a longer run, on the fused path (the paper
    /// scenario) and on shared records (with a 16-bit encoder, which the fused path does not
    /// take); every trial still counted once.
    #[test]
    fn a_known_run_gives_the_point_its_own_run_gives() {
        for overrides in [vec![], vec!["encoder.bits=16".to_string()]] {
            let source = Source::new(PAPER, "paper.toml", overrides.clone());
            let base = source.base().unwrap();
            let methods = vec![Method::Paper, Method::Optimal];
            let sweep = Sweep {
                key: "sampling.duration_s".into(),
                values: vec![144.0, 72.0],
                methods: methods.clone(),
                trials: 8,
                seed: 5,
            };
            let outcomes: Vec<Outcome> = montecarlo::run_each(&base, &methods, 12, 5, &|| {})
                .into_iter()
                .map(Result::unwrap)
                .collect();
            let budgets = crate::study::budget::budgets(&base, &methods);
            let known = Known {
                scenario: &base,
                outcomes: &outcomes,
                budgets: &budgets,
            };
            let calls = AtomicU64::new(0);
            let count = || {
                calls.fetch_add(1, Ordering::Relaxed);
            };
            let mut taken = sweep.run_known(&source, &count, Some(&known)).unwrap();
            assert_eq!(calls.into_inner(), sweep.total_trials(), "{overrides:?}");
            let mut run = sweep.run(&source).unwrap();
            // The base's point was taken (nothing run: no wall time), the other run.
            assert!(taken
                .points
                .iter()
                .all(|p| (p.wall_s == 0.0) == (p.value == 72.0)));
            for p in taken.points.iter_mut().chain(run.points.iter_mut()) {
                p.wall_s = 0.0;
            }
            assert_eq!(taken.points, run.points, "{overrides:?}");
        }
    }

    /// Every value runs on the same random streams: the first of two equal values and a
    /// stand-alone Monte Carlo give the same errors.
    #[test]
    fn common_random_numbers() {
        let sweep = Sweep {
            key: "gyro.constant_drift_deg_h".into(),
            values: vec![0.01, 0.01],
            methods: vec![Method::Paper, Method::Optimal],
            trials: 8,
            seed: 3,
        };
        let o = sweep.run(&paper()).unwrap();
        let (a, b) = (o.point(0, Method::Optimal), o.point(1, Method::Optimal));
        assert_eq!(a.unwrap().azimuth, b.unwrap().azimuth);
        let base = paper().base().unwrap();
        let mc = montecarlo::run(&base, Method::Paper, 8, 3).unwrap();
        assert_eq!(
            o.point(1, Method::Paper).unwrap().azimuth.std,
            mc.azimuth.std
        );
    }

    #[test]
    fn an_unknown_key_is_a_clear_error() {
        let sweep = |key: &str, values: Vec<f64>| Sweep {
            key: key.into(),
            values,
            methods: vec![Method::Paper],
            trials: 1,
            seed: 1,
        };
        let e = sweep("sampling.durations", vec![72.0])
            .run(&paper())
            .unwrap_err();
        assert!(matches!(e, SweepError::Key { .. }), "{e:?}");
        let text = e.to_string();
        assert!(
            text.contains("`sampling.durations`")
                && text.contains("no such scenario key")
                && text.contains("duration_s"),
            "{text}"
        );
        let e = sweep("sensor.noise", vec![1.0]).run(&paper()).unwrap_err();
        assert!(e.to_string().contains("`sensor.noise`"), "{e}");
        // Not numeric.
        let e = sweep("encoder.wrapped", vec![1.0])
            .run(&paper())
            .unwrap_err();
        assert!(e.to_string().contains("not a number"), "{e}");
        let e = sweep("gyro", vec![1.0]).run(&paper()).unwrap_err();
        assert!(e.to_string().contains("not a number"), "{e}");
        // Out of range, at the second value: refused before any trial, naming key and value.
        let e = sweep("site.latitude_deg", vec![30.0, 95.0])
            .run(&paper())
            .unwrap_err();
        assert!(matches!(e, SweepError::Scenario { .. }), "{e:?}");
        assert!(e.to_string().contains("`site.latitude_deg` = 95"), "{e}");
        // A key of a table the scenario leaves out; a table.
        let e = sweep("platform.index.positions", vec![4.0])
            .run(&paper())
            .unwrap_err();
        assert!(e.to_string().contains("no `[platform.index]` table"), "{e}");
        let e = sweep("platform.index", vec![4.0])
            .run(&paper())
            .unwrap_err();
        assert!(e.to_string().contains("is a table"), "{e}");
        // A whole-number key refuses fractions, and negative numbers as out of range.
        let e = sweep("encoder.bits", vec![12.5]).run(&paper()).unwrap_err();
        assert!(e.to_string().contains("whole numbers"), "{e}");
        let e = sweep("encoder.bits", vec![-8.0]).run(&paper()).unwrap_err();
        assert!(e.to_string().contains("out of range"), "{e}");
        // A list of tables, a list entry the scenario does not have, a list named without an
        // entry's index.
        for (key, needle) in [
            ("base.motion", "list of tables"),
            ("base.motion.0.frequency_hz", "no `[[base.motion]]` entries"),
            ("base.motion.frequency_hz", "name an entry by its index"),
            ("base.motion.0.nope", "`[[base.motion]]` entries have"),
        ] {
            let e = sweep(key, vec![1.0]).run(&paper()).unwrap_err();
            assert!(matches!(e, SweepError::Key { .. }), "{key}: {e:?}");
            assert!(e.to_string().contains(needle), "{key}: {e}");
        }
    }

    /// A `[[base.motion]]` term's key is swept by its index, each value set in that term only.
    #[test]
    fn a_list_entry_key_is_swept() {
        const NAV: &str = include_str!("../../../../scenarios/navigation-grade.toml");
        let nav = Source::new(NAV, "navigation-grade.toml", Vec::new());
        let sweep = Sweep {
            key: "base.motion.1.frequency_hz".into(),
            values: vec![0.3, 0.6],
            methods: vec![Method::Paper],
            trials: 1,
            seed: 1,
        };
        let base = nav.base().unwrap();
        let scenarios = sweep.scenarios(&nav).unwrap();
        for (s, v) in scenarios.iter().zip(&sweep.values) {
            let mut expected = base.clone();
            expected.base.motion[1].frequency_hz = *v;
            assert_eq!(*s, expected);
        }
        let past = Sweep {
            key: "base.motion.5.frequency_hz".into(),
            ..sweep.clone()
        };
        let e = past.scenarios(&nav).unwrap_err().to_string();
        assert!(
            e.contains("5 entries (0…4)") && e.contains("no entry 5"),
            "{e}"
        );
        let refused = Sweep {
            values: vec![0.3, 0.0],
            ..sweep
        };
        let e = refused.scenarios(&nav).unwrap_err().to_string();
        assert!(
            e.contains("`base.motion.1.frequency_hz` = 0 is out of range"),
            "{e}"
        );
    }
}
