//! The north finder's sums are linear in the readings: what a trace of its geometry records.
//!
//! Over a fixed clock and encoder, each value sum a lock-in keeps for a channel is a fixed
//! linear combination of that channel's readings: sample k adds `r_k·(y_k − y_o)`
//! ([`crate::lockin::Values`]), with r_k its instruments (which depend on the encoder angle,
//! the sample's arc and its time alone) and y_o the run's first reading (subtracted for
//! precision). So many records that share a clock and an encoder and differ only in their
//! readings (a Monte Carlo of white sensor noise) need the geometry once: a [`Trace`] watches one
//! run of the finder and is told, sample by sample, the instruments ([`Traced`]), and,
//! revolution by revolution, the sums ([`Revolution`]). [`crate::finder::Closed::solve_with`]
//! then solves the run again with the value sums of other readings: the same answer as feeding
//! those readings through the finder, to round-off.

use crate::beside::Terms;
use crate::lockin::{Normal, Values, TERMS};

/// One sample, as the finder summed it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Traced {
    /// The revolution (from 0, counted in the current run) the sample belongs to.
    pub revolution: u32,
    /// The sample's index in the record.
    pub sample: usize,
    /// The gyro lock-in's instruments r for the sample.
    pub gyro: [f64; TERMS],
    /// The accelerometer lock-in's.
    pub accel: [f64; TERMS],
    /// Whether the sample's second difference `y_{k+1} − 2y_k + y_{k−1}` was counted in the
    /// white-noise estimate (interior samples).
    pub second_difference: bool,
    /// The side fit's regressors' seeds: cos and sin of α + δ (the gyro's) and τ; the sample's
    /// regressors are [`crate::beside::basis`] of them.
    pub side: [f64; 3],
    /// The taper's weight w on the sample where it lies on the run's start ramp
    /// ([`crate::window`]).
    pub start_ramp: Option<f64>,
    /// The taper's weight where the sample lies on the start ramp of its own revolution
    /// ([`crate::spread`]; on the first revolution the run's start ramp).
    pub begin_ramp: Option<f64>,
    /// The taper's weight where the sample lies on the end ramp of its own revolution.
    pub end_ramp: Option<f64>,
}

/// The side fit's value sums of other readings ([`crate::finder::Closed::solve_with`]), gyro and
/// accelerometer: `Σ x·(y − y_o)` over the whole revolutions, and the taper's
/// `Σ (w − 1)·x·(y − y_o)` over the run's start ramp and over the last whole revolution's end
/// ramp, `x` [`crate::beside::basis`] of [`Traced::side`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SideValues {
    /// Over the whole revolutions.
    pub whole: [Terms; 2],
    /// Over the start ramp.
    pub start: [Terms; 2],
    /// Over the last whole revolution's end ramp.
    pub end: [Terms; 2],
}

/// A completed revolution's sums: the gyro's and the accelerometer's, and the encoder fit's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Revolution {
    /// The gyro's.
    pub gyro: Values,
    /// The accelerometer's.
    pub accel: Values,
    /// The encoder fit's sums.
    pub encoder: crate::finder::EncoderFit,
    /// The side fit's (and the encoder fit's) `Σ x·xᵀ` over the revolution.
    pub gram: crate::beside::Gram,
    /// The gyro lock-in's normal matrices over the revolution.
    pub gyro_normal: Normal,
    /// The accelerometer lock-in's.
    pub accel_normal: Normal,
    /// The revolution's own taper's sums ([`crate::spread::Ramps`]); their value sums, like the
    /// others, are the readings' and replaced for other readings.
    pub ramps: crate::spread::Ramps,
}

/// What watches a run of the finder ([`crate::finder::NorthFinder::push_traced`]). Every method
/// does nothing by default.
pub trait Trace {
    /// The steadiness gate started the run again at sample `index`: forget what came before.
    fn restart(&mut self, index: usize) {
        let _ = index;
    }
    /// A sample was summed.
    fn sample(&mut self, sample: &Traced) {
        let _ = sample;
    }
    /// Revolution `index` completed with these sums.
    fn revolution(&mut self, index: u32, sums: &Revolution) {
        let _ = (index, sums);
    }
}

/// The trace that watches nothing: the finder's plain [`crate::finder::NorthFinder::push`].
#[derive(Clone, Copy, Debug, Default)]
pub struct NoTrace;

impl Trace for NoTrace {}
