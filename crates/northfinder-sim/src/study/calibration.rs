//! How good a campaign's calibration is: many campaigns of one scenario, each with fresh noise,
//! each fitted ([`crate::campaign::simulate_fit`]), every parameter against its truth
//! ([`crate::calibration::truth`]), and the heading each leaves.
//!
//! A parameter's σ is honest when its normalised error `z = (estimate − truth)/σ` has a spread
//! of 1 and |z| ≤ 2 in 95.4% of the campaigns. The heading a calibration leaves is that of one
//! noise-free record of the scenario with every fixed error the calibration covers on, solved
//! with it ([`crate::study::budget::calibrated_errors`]), against the truth: its mean over the
//! campaigns is the bias that calibrating leaves, its spread what one campaign leaves, to be set
//! beside the calibration's own σ.

use rayon::prelude::*;

use northfinder_core::angle::wrap_pi;
use northfinder_solve::calibration::fit::{self, Fit, Headings};
use northfinder_solve::Method;

use crate::calibration::truth;
use crate::campaign::simulate_fit;
use crate::scenario::Scenario;
use crate::simulate::{rng, Simulator};
use crate::study::budget::calibrated_errors;
use crate::study::stats::Stats;

/// One parameter over the campaigns.
#[derive(Clone, Debug, PartialEq)]
pub struct Covered {
    /// Its name.
    pub name: &'static str,
    /// Its truth, SI.
    pub truth: f64,
    /// The estimates' mean, SI.
    pub mean: f64,
    /// The mean of the σ each campaign gave, SI.
    pub sigma: f64,
    /// The spread of `(estimate − truth)/σ`.
    pub z_spread: f64,
    /// The fraction of campaigns with `|estimate − truth| ≤ 2σ`.
    pub within_2sigma: f64,
    /// The fraction with `|estimate − truth| ≤ 3σ`.
    pub within_3sigma: f64,
    /// Campaigns that estimated it.
    pub campaigns: usize,
}

/// What the campaigns left of the heading, for one method.
#[derive(Clone, Debug, PartialEq)]
pub struct Left {
    /// The method.
    pub method: Method,
    /// The noise-free record's azimuth error without calibration, rad.
    pub before: f64,
    /// Its error with each campaign's calibration: their statistics, rad.
    pub after: Stats,
    /// The mean of the calibration's own σ at that record, rad.
    pub sigma: f64,
}

/// The coverage of `campaigns` campaigns of `sc` (campaign c with seed `seed + c`).
#[derive(Clone, Debug, PartialEq)]
pub struct Coverage {
    /// Each parameter with a truth, for the first method.
    pub parameters: Vec<Covered>,
    /// What was left of the heading, for each method.
    pub left: Vec<Left>,
}

/// Runs the campaigns (in parallel) and gathers their coverage; the message of the first that
/// fails.
pub fn coverage(
    sc: &Scenario,
    campaigns: u64,
    seed: u64,
    methods: &[Method],
    progress: &(dyn Fn() + Sync),
) -> Result<Coverage, String> {
    let fits: Vec<Vec<(Method, Fit)>> = (0..campaigns)
        .into_par_iter()
        .map(|c| {
            let f = simulate_fit(sc, seed.wrapping_add(c), methods, Headings::Absolute);
            progress();
            f
        })
        .collect::<Result<_, _>>()?;
    let first = &fits[0][0].1;
    let one_rate = (!first.spin_separated && first.rates.len() == 1).then(|| first.rates[0]);
    let mut at = sc.clone();
    at.campaign = Default::default();
    at.calibration = None;
    let parameters = truth(&at, one_rate, None)
        .into_iter()
        .filter_map(|(name, truth)| {
            let seen: Vec<(f64, f64)> = fits
                .iter()
                .filter_map(|f| f[0].1.get(name).map(|e| (e.value, e.sigma)))
                .collect();
            (!seen.is_empty()).then(|| covered(name, truth, &seen))
        })
        .collect();
    let left = methods
        .iter()
        .enumerate()
        .map(|(m, &method)| left(&at, method, fits.iter().map(|f| &f[m].1)))
        .collect::<Result<_, _>>()?;
    Ok(Coverage { parameters, left })
}

fn covered(name: &'static str, truth: f64, seen: &[(f64, f64)]) -> Covered {
    let n = seen.len() as f64;
    let z: Vec<f64> = seen
        .iter()
        .map(|&(v, s)| {
            if s > 0.0 {
                (v - truth) / s
            } else {
                f64::INFINITY
            }
        })
        .collect();
    let within = |k: f64| z.iter().filter(|z| z.abs() <= k).count() as f64 / n;
    Covered {
        name,
        truth,
        mean: seen.iter().map(|s| s.0).sum::<f64>() / n,
        sigma: seen.iter().map(|s| s.1).sum::<f64>() / n,
        z_spread: Stats::of(z.iter().copied()).map_or(f64::NAN, |s| s.std),
        within_2sigma: within(2.0),
        within_3sigma: within(3.0),
        campaigns: seen.len(),
    }
}

/// The noise-free record of `sc` with every fixed error the calibration covers on, solved with
/// each campaign's calibration.
fn left<'a>(
    sc: &Scenario,
    method: Method,
    fits: impl Iterator<Item = &'a Fit>,
) -> Result<Left, String> {
    let sim = Simulator::new(&calibrated_errors(sc));
    let truth = sim.truth().attitude.azimuth;
    let setup = sim.setup().map_err(|e| e.to_string())?;
    let problem = setup.config(method).map_err(|e| e.to_string())?.problem;
    let before = sim.solve(method, rng(0, 0)).map_err(|e| e.to_string())?;
    let mut errors = Vec::new();
    let mut sigmas = Vec::new();
    for f in fits {
        let calibration = fit::calibration(&problem, &[(method, f.clone())]);
        let after = sim
            .clone()
            .with_calibration(Some(calibration))
            .solve(method, rng(0, 0))
            .map_err(|e| e.to_string())?;
        errors.push(wrap_pi(after.attitude.azimuth - truth));
        sigmas.push(f.correction.azimuth_sigma(&problem, &before));
    }
    Ok(Left {
        method,
        before: wrap_pi(before.attitude.azimuth - truth),
        after: Stats::of(errors.iter().copied()).unwrap_or_default(),
        sigma: sigmas.iter().sum::<f64>() / sigmas.len().max(1) as f64,
    })
}
