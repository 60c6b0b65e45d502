//! The error budget: the azimuth σ a scenario predicts, term by term, for each method — without
//! a Monte Carlo.
//!
//! Two kinds of terms:
//!
//! - **Random** ones, from their power spectral density through the lock-in's exact window
//!   ([`crate::study::spectrum`]): white gyro noise (the per-sample white drift and the angle random walk),
//!   bias instability, Gauss–Markov drift, rate random walk, the random rate ripple (which the
//!   optimal method removes), and the accelerometer's white noise through the tilt coupling
//!   `δA = tan φ·(sin ψ·δθ + cos ψ·δγ)`.
//! - **Deterministic** ones (installation errors, harmonic ripple, encoder eccentricity, scale
//!   factors, lock-in, delay, pulse quantization, the proof mass's radius): each is the error of
//!   one noise-free simulation with only that error switched on, solved by the method — exact
//!   for that error alone, and independent of any random draw. They are biases, not σ. The
//!   quantizations (the encoder's counts, the gyro's pulses) start at a phase drawn anew for
//!   each record, and the vehicle's sway and vibration at random phases, so their error is
//!   random: the standard deviation over [`PHASE_TRIALS`] noise-free records, a σ (the sway's
//!   leakage through the method's window is linear in it, so it adds to the noise's in
//!   quadrature), and their mean a bias.
//!
//! Not predicted (the Monte Carlo measures them): the encoder's random error and the sampling
//! jitter (small), spin-up. Terms are taken as
//! independent: the random ones add in quadrature, the biases add.
//!
//! The tilt coupling and the windows are the level-vehicle, steady-spin linearisations; for the
//! random terms the platform is taken to start at α = 0 and spin counter-clockwise (the spectral
//! window's phase), which for white noise does not matter.

use northfinder_core::units::{DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_core::Solution;

use crate::instrument::process::{BiasInstability, GaussMarkov};
use crate::scenario::keys::{self, BudgetGroup};
use crate::scenario::Scenario;
use crate::simulate::{rng, Simulator};
use crate::study::spectrum;
use northfinder_solve::{Method, SolveError};
use rayon::prelude::*;

/// One term of a budget.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Term {
    /// What it is.
    pub name: &'static str,
    /// Its azimuth σ (random terms) or azimuth error (deterministic ones), rad.
    pub azimuth: f64,
    /// Whether it is a bias (deterministic) rather than a σ.
    pub bias: bool,
}

/// A method's budget.
#[derive(Clone, Debug, PartialEq)]
pub struct Budget {
    /// The method.
    pub method: Method,
    /// Its terms (only those the scenario switches on).
    pub terms: Vec<Term>,
}

impl Budget {
    /// The random terms in quadrature, rad.
    pub fn sigma(&self) -> f64 {
        sigma(&self.terms)
    }

    /// The biases added, rad.
    pub fn bias(&self) -> f64 {
        bias(&self.terms)
    }

    /// `√(σ² + bias²)`, rad.
    pub fn rms(&self) -> f64 {
        self.sigma().hypot(self.bias())
    }
}

/// The random terms of `terms` in quadrature, rad: a budget's σ.
pub fn sigma(terms: &[Term]) -> f64 {
    terms
        .iter()
        .filter(|t| !t.bias)
        .map(|t| t.azimuth * t.azimuth)
        .sum::<f64>()
        .sqrt()
}

/// The biases of `terms` added, rad: a budget's bias.
pub fn bias(terms: &[Term]) -> f64 {
    terms.iter().filter(|t| t.bias).map(|t| t.azimuth).sum()
}

/// Why a budget could not be made.
#[derive(Clone, Debug, thiserror::Error)]
#[error("budget: the noise-free record with only `{term}` on cannot be solved: {error}")]
pub struct BudgetError {
    /// The term.
    pub term: &'static str,
    /// The solver's refusal.
    #[source]
    pub error: SolveError,
}

/// The budget of `scenario` for `method`. The random terms of the lock-in methods come from
/// their spectral windows (the band-pass's: the sine's, over what its ring-down leaves); those of
/// the static method are its white-noise terms only; the deterministic terms are every method's
/// own noise-free solution.
pub fn budget(scenario: &Scenario, method: Method) -> Result<Budget, BudgetError> {
    budgets(scenario, &[method])
        .pop()
        .expect("one budget per method")
}

/// The budgets of `scenario` for each of `methods`, in their order: [`budget`] of each, each
/// noise-free record made once for all of them, the records in parallel. The error-free record
/// is solved first: a method it refuses (the band-pass, where its ring-down leaves no steady
/// revolution) has that refusal for its budget, and the records with errors are solved by the
/// others alone, for what they would cost without it.
///
/// With a calibration ([`Scenario::calibration`]), the biases of the groups it covers
/// ([`CALIBRATED`]) give way to what is left of them: the bias of one noise-free record with all
/// of them on, solved with the calibration ("fixed terms after calibration"), and the
/// calibration's own σ at the scenario's heading ("calibration's own σ",
/// [`northfinder_solve::calibration::Correction::azimuth_variance`]).
pub fn budgets(scenario: &Scenario, methods: &[Method]) -> Vec<Result<Budget, BudgetError>> {
    budgets_each(std::slice::from_ref(scenario), methods)
        .pop()
        .expect("one scenario")
}

/// [`budgets`] of each of `scenarios` (`budgets[s][m]`): where they are one scenario at several
/// record lengths (a duration sweep), each noise-free record is made at the longest alone and
/// solved at every length in one pass (the same budgets, bit for bit: [`Simulator::extends`]).
pub fn budgets_each(
    scenarios: &[Scenario],
    methods: &[Method],
) -> Vec<Vec<Result<Budget, BudgetError>>> {
    let plains: Vec<Scenario> = scenarios
        .iter()
        .map(|s| {
            let mut plain = s.clone();
            plain.calibration = None;
            plain
        })
        .collect();
    let deterministic = deterministic_terms_each(&plains, methods);
    scenarios
        .iter()
        .zip(&plains)
        .zip(deterministic)
        .map(|((scenario, plain), deterministic)| {
            let mut after: Vec<Option<Result<Vec<Term>, BudgetError>>> = match &scenario.calibration
            {
                Some(c) => calibrated_terms(plain, c, methods)
                    .into_iter()
                    .map(Some)
                    .collect(),
                None => methods.iter().map(|_| None).collect(),
            };
            methods
                .iter()
                .zip(deterministic)
                .zip(after.iter_mut())
                .map(|((&method, fixed), after)| {
                    let mut terms = random(plain, method);
                    match after.take() {
                        None => terms.extend(fixed?),
                        Some(after) => {
                            let covered = |t: &Term| CALIBRATED.iter().any(|g| g.name() == t.name);
                            terms.extend(fixed?.into_iter().filter(|t| !(t.bias && covered(t))));
                            terms.extend(after?);
                        }
                    }
                    Ok(Budget { method, terms })
                })
                .collect()
        })
        .collect()
}

/// The groups whose biases a calibration removes: the instrument's fixed errors its model holds
/// ([`northfinder_solve::calibration`]).
pub const CALIBRATED: [BudgetGroup; 6] = [
    BudgetGroup::GyroInstallation,
    BudgetGroup::AccelInstallation,
    BudgetGroup::HarmonicRipple,
    BudgetGroup::Encoder,
    BudgetGroup::GyroScaleLockIn,
    BudgetGroup::AccelScaleLsbRadius,
];

/// The noise-free scenario with every fixed error a calibration covers on ([`CALIBRATED`]), the
/// encoder's and the accelerometer's counts off (their rounding falls anew each record: random
/// terms).
pub fn calibrated_errors(sc: &Scenario) -> Scenario {
    let mut s = noise_free(sc);
    for group in CALIBRATED {
        group.copy(&mut s, sc);
    }
    (
        s.encoder.bits,
        s.encoder.noise_arcsec,
        s.accelerometer.lsb_ug,
    ) = (0, 0.0, 0.0);
    s.calibration = None;
    s
}

/// What a calibration leaves of the fixed errors it covers, for each method: the noise-free
/// record with every one of them on (the encoder's and the accelerometer's counts off: they are
/// random terms), solved with the calibration, against the truth; and the calibration's σ.
fn calibrated_terms(
    plain: &Scenario,
    calibration: &northfinder_solve::calibration::Calibration,
    methods: &[Method],
) -> Vec<Result<Vec<Term>, BudgetError>> {
    let uncalibrated = Simulator::new(&calibrated_errors(plain));
    let truth = uncalibrated.truth().attitude.azimuth;
    let calibrated = uncalibrated.clone().with_calibration(Some(*calibration));
    let plain_solutions = uncalibrated.solve_each(methods, rng(0, 0));
    let solutions = calibrated.solve_each(methods, rng(0, 0));
    let name = "fixed terms after calibration";
    let wrong = move |error| BudgetError { term: name, error };
    methods
        .iter()
        .zip(solutions.into_iter().zip(plain_solutions))
        .map(|(&method, (solved, plain_solved))| {
            let solution = solved.map_err(wrong)?;
            let before = plain_solved.map_err(wrong)?;
            let mut terms = vec![Term {
                name,
                azimuth: northfinder_core::angle::wrap_pi(solution.attitude.azimuth - truth),
                bias: true,
            }];
            if let Some(c) = calibration.correction(method) {
                let problem = calibrated
                    .setup()
                    .map_err(|e| wrong(e.into()))?
                    .config(method);
                let problem = problem.map_err(|e| wrong(e.into()))?.problem;
                terms.push(Term {
                    name: "calibration's own σ",
                    azimuth: c.azimuth_sigma(&problem, &before),
                    bias: false,
                });
            }
            Ok(terms)
        })
        .collect()
}

/// The random terms of `method`'s budget (σ's from the noises' spectra, a triad's in its
/// channels' combination): cheap at any record length, unlike the deterministic ones.
pub fn random(scenario: &Scenario, method: Method) -> Vec<Term> {
    let mut terms = random_terms(scenario, method);
    if method != Method::Indexed {
        // A triad's channels carry independent noise: their combination has √3 less.
        let scale = 1.0 / (scenario.channels() as f64).sqrt();
        for t in &mut terms {
            t.azimuth *= scale;
        }
    }
    terms
}

/// The deterministic terms of each of `methods`' budgets (in their order): each error alone in
/// noise-free records, the quantizations' and the base motion's from [`PHASE_TRIALS`] of them.
pub fn deterministic(
    scenario: &Scenario,
    methods: &[Method],
) -> Vec<Result<Vec<Term>, BudgetError>> {
    deterministic_terms(scenario, methods)
}

fn random_terms(sc: &Scenario, method: Method) -> Vec<Term> {
    if method == Method::Indexed {
        return static_terms(sc);
    }
    let truth = sc.truth();
    let (site, skew) = (truth.site, truth.geometry.gyro.skew);
    let fs = sc.sampling.rate_hz;
    let rotation_hz = sc.platform.rate_deg_s.abs() / 360.0;
    let mut steady = sc.sampling.duration_s - sc.platform.spin_up_s;
    if method == Method::PaperBandPass {
        // What the band-pass's ring-down leaves; behind the filter the square wave's harmonics
        // see nothing, so its windows are the sine's.
        steady -= northfinder_solve::bandpass::SETTLE_TIME_CONSTANTS
            * northfinder_solve::bandpass::Q
            / (std::f64::consts::PI * rotation_hz);
    }
    let revolutions = ((steady * rotation_hz + 1e-9).floor() as u32).max(1);
    let reference = match method {
        Method::PaperBandPass => northfinder_core::Reference::Sine,
        m => m.reference(),
    };
    let azimuth = truth.attitude.azimuth;
    // White noise in closed form (Parseval over all the reference's harmonics): the bound over
    // the whole revolutions' time, times the method's factor.
    let white = |arw: f64, skew: f64| {
        let time = f64::from(revolutions) / rotation_hz;
        northfinder_core::bound::azimuth_crlb(arw, time, &site, skew) * method.white_noise_factor()
    };
    let sigma = |psd: &dyn Fn(f64) -> f64| {
        spectrum::azimuth_sigma(
            psd,
            reference,
            rotation_hz,
            revolutions,
            azimuth,
            &site,
            skew,
        )
    };
    let (g, p) = (&sc.gyro, &sc.platform);
    let mut terms = Vec::new();
    let mut add = |name, azimuth: f64| {
        if azimuth > 0.0 {
            terms.push(Term {
                name,
                azimuth,
                bias: false,
            });
        }
    };
    let (arw, vrw) = white_densities(sc);
    if arw > 0.0 {
        add("gyro white noise (ARW)", white(arw, skew));
    }
    if g.bias_instability_deg_h > 0.0 {
        let bi = BiasInstability::new(g.bias_instability_deg_h * DEG_PER_HOUR);
        add(
            "gyro bias instability",
            sigma(&spectrum::bias_instability(bi, 1.0 / fs)),
        );
    }
    if g.markov_sigma_deg_h > 0.0 {
        let gm = GaussMarkov::new(g.markov_sigma_deg_h * DEG_PER_HOUR, g.markov_tau_s);
        add(
            "gyro Gauss–Markov drift",
            sigma(&spectrum::gauss_markov(gm)),
        );
    }
    if g.rate_random_walk_deg_h_rt_h > 0.0 {
        // Two-sided density of a random walk of coefficient K: K²/(2πf)².
        let k = g.rate_random_walk_deg_h_rt_h * DEG_PER_HOUR / 60.0;
        let psd = move |f: f64| k * k / (std::f64::consts::TAU * f).powi(2);
        add("gyro rate random walk", sigma(&psd));
    }
    if p.ripple_random > 0.0 && method != Method::Optimal {
        // The gyro reads cos β·ω·δ(t), δ flat to the bandwidth B: S = (cos β·ω·σ)²/(2B).
        let (w, b) = (p.rate_deg_s * DEG, p.ripple_bandwidth_hz);
        let level = (skew.cos() * w * p.ripple_random).powi(2) / (2.0 * b);
        let psd = move |f: f64| if f.abs() <= b { level } else { 0.0 };
        add("random rate ripple", sigma(&psd));
    }
    // The accelerometer's white noise, through the tilt: σ_θ = σ_γ = σ_I/(g sin β) with σ_I the
    // lock-in's white-noise σ of the accelerometer channel (the gyro's formula with g sin β for
    // Ω cos φ sin β), then δA = tan φ·(sin ψ·δθ + cos ψ·δγ) → σ_A = tan φ·σ_θ.
    if vrw > 0.0 {
        let accel_skew = truth.geometry.accel.skew;
        let lockin = white(vrw, accel_skew) * site.horizontal_earth_rate() * accel_skew.sin();
        let tilt = lockin / (site.gravity() * accel_skew.sin());
        add(
            "accelerometer noise via tilt",
            site.latitude.tan().abs() * tilt,
        );
    }
    terms
}

/// The white-noise densities of the gyro (rad/√s, its ARW) and the accelerometer (m/s²/√Hz):
/// each sensor's per-sample white noise σ at f_s (a density of σ/√f_s) and its random walk, in
/// quadrature.
fn white_densities(sc: &Scenario) -> (f64, f64) {
    let fs = sc.sampling.rate_hz;
    let (g, a) = (&sc.gyro, &sc.accelerometer);
    let arw = ((g.white_noise_deg_h * DEG_PER_HOUR).powi(2) / fs
        + (g.angle_random_walk_deg_rt_h * DEG / 60.0).powi(2))
    .sqrt();
    let vrw = ((a.white_noise_ug * MICRO_G).powi(2) / fs
        + (a.velocity_random_walk_ug_rt_hz * MICRO_G).powi(2))
    .sqrt();
    (arw, vrw)
}

/// The static method's white-noise terms: N positions' dwell means fit I and Q from the samples
/// at rest, so the gyro's white noise gives the Cramér–Rao form with T the time at rest used,
/// `√(2/T)·N/(Ω cos φ sin β)`, and the accelerometer's likewise through the tilt. (Its coloured
/// terms are not predicted.)
fn static_terms(sc: &Scenario) -> Vec<Term> {
    let truth = sc.truth();
    let (site, skew) = (truth.site, truth.geometry.gyro.skew);
    let Some(index) = &sc.platform.index else {
        return Vec::new();
    };
    let period = index.dwell_s + index.move_s;
    let cycles = (sc.sampling.duration_s / period).floor().max(1.0);
    let used = cycles * (index.dwell_s - northfinder_solve::indexed::SETTLE).max(0.0)
        + northfinder_solve::indexed::SETTLE;
    let (arw, vrw) = white_densities(sc);
    let channels = sc.channels() as f64;
    let bound =
        |density: f64| northfinder_core::bound::azimuth_crlb(density, used * channels, &site, skew);
    let mut terms = Vec::new();
    if arw > 0.0 {
        terms.push(Term {
            name: "gyro white noise (ARW)",
            azimuth: bound(arw),
            bias: false,
        });
    }
    if vrw > 0.0 {
        let lockin = bound(vrw) * site.horizontal_earth_rate() * skew.sin();
        let tilt = lockin / (site.gravity() * truth.geometry.accel.skew.sin());
        terms.push(Term {
            name: "accelerometer noise via tilt",
            azimuth: site.latitude.tan().abs() * tilt,
            bias: false,
        });
    }
    terms
}

/// Each deterministic error alone, in a noise-free simulation, for each method. An error that
/// falls differently on each record (the quantizations, whose counts start at a random phase:
/// trial 1 differs from trial 0) is a random term: its σ is the standard deviation of
/// [`PHASE_TRIALS`] records' errors (±12.5% for 32: the relative standard error of a σ of n
/// draws, 1/√(2n)), and their mean, where it is beyond three of its standard errors, a bias
/// beside it: the part the phases do not move (the encoder's eccentricity beside its counts'
/// rounding, in one group: counted as σ, it made the navigation-grade budget 18% high over eight
/// revolutions, where it is half the σ).
///
/// Each record is made once and solved by every method; the records are made in parallel.
fn deterministic_terms(sc: &Scenario, methods: &[Method]) -> Vec<Result<Vec<Term>, BudgetError>> {
    deterministic_terms_each(std::slice::from_ref(sc), methods)
        .pop()
        .expect("one scenario")
}

/// Solutions by scenario, trial and method.
type Solutions = Vec<Vec<Vec<Result<Solution, SolveError>>>>;

/// [`deterministic_terms`] of each of `scs` (`terms[s][m]`). Where they are one scenario at
/// several record lengths ([`Simulator::extends`]) and every method streams, each noise-free
/// record is made at the longest length alone and solved at every length in one pass
/// ([`Simulator::solve_each_prefixes`]): the same solutions, bit for bit, as each length's own
/// records (`tests/prefixes.rs`), for the cost of the longest.
fn deterministic_terms_each(
    scs: &[Scenario],
    methods: &[Method],
) -> Vec<Vec<Result<Vec<Term>, BudgetError>>> {
    // Each value's groups: each group's keys are copied from its scenario into the error-free
    // one; a group whose copy changes nothing is off. Index 0 is the error-free instrument
    // itself, the reference.
    let lists: Vec<Vec<(&'static str, Scenario)>> = scs
        .iter()
        .map(|sc| {
            let clean = noise_free(sc);
            let mut list = vec![("nothing (the error-free instrument)", clean.clone())];
            for group in BudgetGroup::ALL {
                let mut s = clean.clone();
                group.copy(&mut s, sc);
                if s != clean {
                    list.push((group.name(), s));
                }
            }
            list
        })
        .collect();
    let sims: Vec<Vec<Simulator>> = lists
        .iter()
        .map(|list| list.iter().map(|(_, s)| Simulator::new(s)).collect())
        .collect();
    let names = |v: usize| lists[v].iter().map(|(n, _)| *n).collect::<Vec<_>>();
    // The value whose records are the longest, if every value's are their first samples.
    let longest = (0..sims.len()).max_by_key(|&v| sims[v].first().map_or(0, Simulator::len));
    let long = longest.filter(|&l| {
        scs.len() > 1
            && methods.iter().all(|m| m.streams())
            && (0..sims.len()).all(|v| {
                names(v) == names(l) && sims[l].iter().zip(&sims[v]).all(|(a, b)| a.extends(b))
            })
    });
    // solutions[v][i][t][m] for the groups `which` of each value (the others left empty), the
    // trials `trials`, by the methods `alive[v]` (indices into `methods`); a method not alive
    // at a value holds its reference's refusal there, which is what its budget then returns.
    let solve_trials = |which: &[Vec<usize>],
                        trials: std::ops::Range<u64>,
                        alive: &[Vec<Result<(), SolveError>>]|
     -> Vec<Solutions> {
        let mut out: Vec<Solutions> = lists.iter().map(|l| vec![Vec::new(); l.len()]).collect();
        // The methods solved for value v (or, in one pass for all values, for any of them), and
        // each method's answer spread back to its place among `methods`.
        let solved_by = |keep: &dyn Fn(usize) -> bool| -> Vec<Method> {
            (0..methods.len())
                .filter(|&m| keep(m))
                .map(|m| methods[m])
                .collect()
        };
        let spread = |v: usize, answers: Vec<Result<Solution, SolveError>>, kept: &[usize]| {
            let mut answers = answers.into_iter();
            let mut next = kept.iter().peekable();
            (0..methods.len())
                .map(|m| match next.peek() {
                    Some(&&k) if k == m => {
                        next.next();
                        answers.next().expect("an answer a method solved")
                    }
                    _ => Err(alive[v][m].expect_err("a method left out was refused")),
                })
                .collect::<Vec<_>>()
        };
        if let Some(l) = long {
            let mut groups: Vec<usize> = which.iter().flatten().copied().collect();
            groups.sort_unstable();
            groups.dedup();
            let mut ends: Vec<usize> = sims.iter().map(|s| s[0].len()).collect();
            ends.sort_unstable();
            ends.dedup();
            let kept: Vec<usize> = (0..methods.len())
                .filter(|&m| alive.iter().any(|a| a[m].is_ok()))
                .collect();
            let ms = solved_by(&|m| kept.contains(&m));
            let jobs: Vec<(usize, u64)> = groups
                .iter()
                .flat_map(|&i| trials.clone().map(move |t| (i, t)))
                .collect();
            let solved: Vec<_> = jobs
                .par_iter()
                .map(|&(i, t)| sims[l][i].solve_each_prefixes(&ms, rng(0, t), &ends))
                .collect();
            for (&(i, _), at_ends) in jobs.iter().zip(solved) {
                for (v, solutions) in out.iter_mut().enumerate() {
                    if which[v].contains(&i) {
                        let j = ends.binary_search(&sims[v][0].len()).expect("a length");
                        solutions[i].push(spread(v, at_ends[j].clone(), &kept));
                    }
                }
            }
        } else {
            let kept: Vec<Vec<usize>> = alive
                .iter()
                .map(|a| (0..methods.len()).filter(|&m| a[m].is_ok()).collect())
                .collect();
            let ms: Vec<Vec<Method>> = kept
                .iter()
                .map(|k| solved_by(&|m| k.contains(&m)))
                .collect();
            let jobs: Vec<(usize, usize, u64)> = which
                .iter()
                .enumerate()
                .flat_map(|(v, w)| {
                    let trials = trials.clone();
                    w.iter()
                        .flat_map(move |&i| trials.clone().map(move |t| (v, i, t)))
                })
                .collect();
            let solved: Vec<_> = jobs
                .par_iter()
                .map(|&(v, i, t)| sims[v][i].solve_each(&ms[v], rng(0, t)))
                .collect();
            for (&(v, i, _), solutions) in jobs.iter().zip(solved) {
                out[v][i].push(spread(v, solutions, &kept[v]));
            }
        }
        out
    };
    // The references first, by every method: a method that cannot solve a value's error-free
    // record (the band-pass where its ring-down leaves no steady revolution) has that refusal
    // for its budget there, and its records with errors are not solved at all.
    let everyone: Vec<Vec<Result<(), SolveError>>> =
        lists.iter().map(|_| vec![Ok(()); methods.len()]).collect();
    let references: Vec<Vec<usize>> = lists.iter().map(|_| vec![0]).collect();
    let mut solutions = solve_trials(&references, 0..2, &everyone);
    let alive: Vec<Vec<Result<(), SolveError>>> = solutions
        .iter()
        .map(|s| {
            (0..methods.len())
                .map(|m| {
                    s[0][0][m]
                        .as_ref()
                        .and(s[0][1][m].as_ref())
                        .map(|_| ())
                        .map_err(|e| *e)
                })
                .collect()
        })
        .collect();
    let groups: Vec<Vec<usize>> = lists.iter().map(|l| (1..l.len()).collect()).collect();
    let first = solve_trials(&groups, 0..2, &alive);
    for (solutions, first) in solutions.iter_mut().zip(first) {
        for (i, chunk) in first.into_iter().enumerate().skip(1) {
            solutions[i] = chunk;
        }
    }
    let error = |solutions: &Solutions, v: usize, i: usize, t: usize, m: usize| {
        let wrong = |term: &'static str| move |error| BudgetError { term, error };
        let reference = solutions[0][t][m].map_err(wrong(lists[v][0].0))?;
        let solution = solutions[i][t][m].map_err(wrong(lists[v][i].0))?;
        Ok::<_, BudgetError>(northfinder_core::angle::wrap_pi(
            solution.attitude.azimuth - reference.attitude.azimuth,
        ))
    };
    // A group is random where the first two records' errors differ for some method: then it
    // (and the reference, unless its records are one record: nothing in it falls at a random
    // phase) is solved for all the trials.
    let which: Vec<Vec<usize>> = (0..lists.len())
        .map(|v| {
            let s = &solutions[v];
            let random: Vec<usize> = (1..lists[v].len())
                .filter(|&i| {
                    (0..methods.len()).any(|m| {
                        matches!((error(s, v, i, 0, m), error(s, v, i, 1, m)), (Ok(a), Ok(b)) if a != b)
                    })
                })
                .collect();
            if random.is_empty() {
                return random;
            }
            let fixed_reference = s[0][0] == s[0][1];
            std::iter::once(0)
                .filter(|_| !fixed_reference)
                .chain(random)
                .collect()
        })
        .collect();
    let more = solve_trials(&which, 2..PHASE_TRIALS, &alive);
    for (v, (solutions, more)) in solutions.iter_mut().zip(more).enumerate() {
        for (i, chunk) in more.into_iter().enumerate() {
            if which[v].contains(&i) {
                solutions[i].extend(chunk);
            }
        }
        let random = which[v].iter().any(|&i| i > 0);
        if random && !which[v].contains(&0) {
            let first = solutions[0][0].clone();
            solutions[0].resize(PHASE_TRIALS as usize, first);
        }
    }
    (0..lists.len())
        .map(|v| {
            let s = &solutions[v];
            (0..methods.len())
                .map(|m| {
                    // The reference must solve for this method before any group is looked at.
                    error(s, v, 0, 0, m)?;
                    error(s, v, 0, 1, m)?;
                    let mut terms = Vec::new();
                    for i in 1..lists[v].len() {
                        let name = lists[v][i].0;
                        let first = [error(s, v, i, 0, m)?, error(s, v, i, 1, m)?];
                        if first[0] == first[1] {
                            terms.push(Term {
                                name,
                                azimuth: first[0],
                                bias: true,
                            });
                            continue;
                        }
                        let errors = (0..s[i].len())
                            .map(|t| error(s, v, i, t, m))
                            .collect::<Result<Vec<f64>, _>>()?;
                        terms.extend(phase_terms(name, &errors));
                    }
                    Ok(terms)
                })
                .collect()
        })
        .collect()
}

/// A random term's σ over its records' `errors`, and their mean as a bias where the records
/// show one: beyond three of its standard errors (a zero-mean term's mean of 32 would otherwise
/// put a sixth of its σ into the bias).
fn phase_terms(name: &'static str, errors: &[f64]) -> Vec<Term> {
    let n = errors.len() as f64;
    let mean = errors.iter().sum::<f64>() / n;
    let variance = errors.iter().map(|e| (e - mean).powi(2)).sum::<f64>() / (n - 1.0);
    let mut terms = vec![Term {
        name,
        azimuth: variance.sqrt(),
        bias: false,
    }];
    if mean.abs() > 3.0 * (variance / n).sqrt() {
        terms.push(Term {
            name,
            azimuth: mean,
            bias: true,
        });
    }
    terms
}

/// Records whose errors' RMS is a random deterministic term's σ.
pub const PHASE_TRIALS: u64 = 32;

/// The scenario with every error off ([`keys::errors_off`]: each error term of the key table at
/// its default): same site, attitude, spin, sampling and axes, the constant drift and bias kept
/// (they do not move the heading).
pub fn noise_free(sc: &Scenario) -> Scenario {
    let mut s = sc.clone();
    keys::errors_off(&mut s);
    s
}
