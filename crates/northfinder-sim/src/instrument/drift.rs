//! A sensor's slowly varying drift: the sum of the processes a data sheet lists beyond white
//! noise, stepped once a sample.
//!
//! `b(t_k) = x_GM(t_k) + Σ_i x_i(t_k) + x_RRW(t_k)`: a first-order Gauss–Markov drift, the
//! bias instability realised as a sum of Gauss–Markov processes fitted to a flat Allan floor
//! ([`BiasInstability`]), and a rate random walk starting at 0. The constant part is the truth's
//! (`Truth::gyro_drift`, `Truth::accel_bias`), added by the simulator. The bias-instability fit is
//! done once per simulator, not per trial.

use rand::Rng;

use crate::instrument::process::{
    BiasInstability, GaussMarkov, GaussMarkovState, RandomWalk, RandomWalkState,
};
use crate::scenario::{AccelSpec, GyroSpec};
use northfinder_core::units::{DEG_PER_HOUR, MICRO_G};

/// The drift processes of one sensor (SI), fitted for one sample step.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Drift {
    /// Gauss–Markov components: the Markov drift, then the bias instability's.
    markov: Vec<GaussMarkov>,
    /// Rate random walk coefficient (0 for none).
    walk: f64,
    /// The sample step, s.
    dt: f64,
}

/// One trial's drift.
#[derive(Clone, Debug, PartialEq)]
pub struct DriftState {
    markov: Vec<GaussMarkovState>,
    walk: Option<RandomWalkState>,
}

impl Drift {
    /// The drift of processes `markov` (Gauss–Markov drift, σ and τ; σ 0 for none), bias
    /// instability floor `floor` (0 for none) and rate random walk `walk`, sampled every `dt`.
    pub fn new(markov: GaussMarkov, floor: f64, walk: f64, dt: f64) -> Self {
        let mut components = Vec::new();
        if markov.sigma > 0.0 {
            components.push(markov);
        }
        if floor > 0.0 {
            components.extend(BiasInstability::new(floor).sampled_components(dt));
        }
        Self {
            markov: components,
            walk,
            dt,
        }
    }

    /// The gyro's drift processes, rad/s, for a record sampled at `rate_hz`.
    pub fn gyro(g: &GyroSpec, rate_hz: f64) -> Self {
        // 1 °/h/√h = (π/180)/3600 rad/s per √(3600 s).
        let rrw = g.rate_random_walk_deg_h_rt_h * DEG_PER_HOUR / 60.0;
        Self::new(
            GaussMarkov::new(g.markov_sigma_deg_h * DEG_PER_HOUR, g.markov_tau_s),
            g.bias_instability_deg_h * DEG_PER_HOUR,
            rrw,
            1.0 / rate_hz,
        )
    }

    /// The accelerometer's drift processes, m/s².
    pub fn accel(a: &AccelSpec, rate_hz: f64) -> Self {
        Self::new(
            GaussMarkov::new(0.0, 1.0),
            a.bias_instability_ug * MICRO_G,
            0.0,
            1.0 / rate_hz,
        )
    }

    /// Whether there is no drift process at all.
    pub fn is_none(&self) -> bool {
        self.markov.is_empty() && self.walk == 0.0
    }

    /// A trial's drift, its initial state drawn from `rng` (nothing drawn without processes).
    pub fn start<R: Rng>(&self, rng: &mut R) -> DriftState {
        DriftState {
            markov: self
                .markov
                .iter()
                .map(|c| GaussMarkovState::new(*c, self.dt, rng))
                .collect(),
            walk: (self.walk > 0.0)
                .then(|| RandomWalkState::new(RandomWalk::new(self.walk), self.dt)),
        }
    }
}

impl DriftState {
    /// The drift at the current sample; then advances. The generator is worked on as a local
    /// copy (its state then stays in registers across the components' draws, rather than being
    /// stored back after each), the same draws in the same order.
    pub fn step<R: Rng + Clone>(&mut self, rng: &mut R) -> f64 {
        let mut local = rng.clone();
        let markov: f64 = self.markov.iter_mut().map(|c| c.step(&mut local)).sum();
        let walk = self.walk.as_mut().map_or(0.0, |w| w.step(&mut local));
        *rng = local;
        markov + walk
    }
}
