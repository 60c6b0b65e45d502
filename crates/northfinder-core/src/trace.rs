//! The north finder's sums are linear in the readings: what a trace of its geometry records.
//!
//! Over a fixed clock and encoder, each sum a lock-in keeps for a channel is a fixed linear
//! combination of that channel's readings s_k. A piece of sample k's arc adds, for each sum with
//! reference moments M₀, M₁, M₂ ([`crate::lockin`]),
//!
//! ```text
//! M₀·(s_k − s_o) + M₁·s'_k + ½·M₂·s''_k,     s'_k = Σⱼ cⱼ·(s_j − s_o),  s''_k = Σⱼ dⱼ·(s_j − s_o)
//! ```
//!
//! with s_o the run's first reading (subtracted for precision), j over the three samples of the
//! parabola that gives sample k its derivatives, and cⱼ, dⱼ the [`Stencil`]'s coefficients, which
//! depend on the angles alone. So many records that share a clock and an encoder and differ only
//! in their readings (a Monte Carlo of white sensor noise) need the geometry once: a [`Trace`]
//! watches one run of the finder and is told, piece by piece, the moments, the stencil and the
//! samples involved, and, revolution by revolution, the sums of the geometry
//! ([`Revolution`]); the readings' weights follow from [`crate::lockin::Lockin::accumulate_moments`]
//! applied to a unit reading. [`crate::finder::Closed::solve_with`] then solves the run again
//! with the value sums of other readings: the same answer as feeding those readings through the
//! finder, to round-off.

use crate::lockin::{LockinSums, PieceMoments};

/// The derivatives at a sample as weights of the three samples of its parabola (Newton's divided
/// differences through angles α₀, α₁, α₂, taken at x):
///
/// ```text
/// s[0,1] = (s₁ − s₀)/(α₁ − α₀)   s[1,2] = (s₂ − s₁)/(α₂ − α₁)   s[0,1,2] = (s[1,2] − s[0,1])/(α₂ − α₀)
/// s'(x) = s[0,1] + s[0,1,2]·(2x − α₀ − α₁)       s''(x) = 2·s[0,1,2]
/// ```
///
/// which holds for unequal steps and, at a record's ends, extrapolates to the end sample.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Stencil {
    /// 1/(α₁ − α₀), 1/(α₂ − α₁), 1/(α₂ − α₀).
    inverse: [f64; 3],
    /// 2x − α₀ − α₁.
    lever: f64,
}

impl Stencil {
    /// The stencil of the parabola through `angles`, for the derivatives at `x`.
    #[inline]
    pub fn new(angles: [f64; 3], x: f64) -> Self {
        let [a0, a1, a2] = angles;
        // One division, the rest multiplications.
        let (h01, h12, h02) = (a1 - a0, a2 - a1, a2 - a0);
        let inverse = 1.0 / (h01 * h12 * h02);
        Self {
            inverse: [
                h12 * h02 * inverse,
                h01 * h02 * inverse,
                h01 * h12 * inverse,
            ],
            lever: 2.0 * x - a0 - a1,
        }
    }

    /// `(s', s'')` of the readings `s`, by the divided differences (a constant added to every
    /// reading cancels in them exactly).
    #[inline]
    pub fn apply(&self, s: [f64; 3]) -> (f64, f64) {
        let [i01, i12, i02] = self.inverse;
        let d01 = (s[1] - s[0]) * i01;
        let d012 = ((s[2] - s[1]) * i12 - d01) * i02;
        (d01 + d012 * self.lever, 2.0 * d012)
    }

    /// cⱼ: s' = Σ cⱼ·s_j.
    pub fn slope(&self) -> [f64; 3] {
        let (d01, d012) = self.weights();
        core::array::from_fn(|j| d01[j] + d012[j] * self.lever)
    }

    /// dⱼ: s'' = Σ dⱼ·s_j.
    pub fn curvature(&self) -> [f64; 3] {
        self.weights().1.map(|d| 2.0 * d)
    }

    /// The weights of s[0,1] and s[0,1,2].
    fn weights(&self) -> ([f64; 3], [f64; 3]) {
        let [i01, i12, i02] = self.inverse;
        let d01 = [-i01, i01, 0.0];
        let d12 = [0.0, -i12, i12];
        (d01, core::array::from_fn(|j| (d12[j] - d01[j]) * i02))
    }
}

/// One piece of a sample's arc, as the finder summed it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Traced {
    /// The revolution (from 0, counted in the current run) the piece belongs to.
    pub revolution: u32,
    /// The sample's index in the record.
    pub sample: usize,
    /// The record indices of the three samples of its parabola.
    pub fit: [usize; 3],
    /// Their weights in the sample's derivatives.
    pub stencil: Stencil,
    /// The gyro lock-in's reference moments over the piece.
    pub gyro: PieceMoments,
    /// The accelerometer lock-in's.
    pub accel: PieceMoments,
    /// The sample's time from the run's first sample, s.
    pub tau: f64,
    /// Whether this piece counted the sample's second difference `s_{k+1} − 2s_k + s_{k−1}` in
    /// the white-noise estimate (once per interior sample).
    pub second_difference: bool,
}

/// A completed revolution's lock-in sums of the gyro, the accelerometer and the encoder's rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Revolution {
    /// The gyro's.
    pub gyro: LockinSums,
    /// The accelerometer's.
    pub accel: LockinSums,
    /// The encoder rate's (with the gyro's reference; zero unless the spin is removed).
    pub rate: LockinSums,
}

/// What watches a run of the finder ([`crate::finder::NorthFinder::push_traced`]). Every method
/// does nothing by default.
pub trait Trace {
    /// The steadiness gate started the run again at sample `index`: forget what came before.
    fn restart(&mut self, index: usize) {
        let _ = index;
    }
    /// A piece of a sample's arc was summed.
    fn piece(&mut self, piece: &Traced) {
        let _ = piece;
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
