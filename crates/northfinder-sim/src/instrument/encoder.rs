//! The platform's angle encoder: eccentricity, random error, resolution, wrapping.
//!
//! A reading of the true angle α is
//!
//! `α_read = q · round((α + e·sin(α + p) + n + g) / q) − g`,
//!
//! with `e` the once-per-revolution eccentricity error (the code disc's centre off the axis),
//! `p` its phase, `n` a white random error (1σ per reading), `q = 2π / 2^bits` one count
//! (no quantization when `bits` is 0) and `g` where the platform's start falls between two counts,
//! uniform in [0, q) and drawn once a record ([`Encoder::grid`]): a platform stops anywhere, so
//! the pattern the rounding leaves moves from run to run and is an error of each run, not a
//! bias shared by all. Then wrapped to [0, 2π) if the encoder reports wrapped angles. Rounding
//! to the nearest count keeps the quantization unbiased.

use std::f64::consts::TAU;

use northfinder_core::angle::wrap_two_pi;
use rand::Rng;
use rand_distr::StandardNormal;

/// An encoder as configured (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Encoder {
    /// Report angles wrapped to [0, 2π) (else unwrapped).
    pub wrapped: bool,
    /// Resolution in bits per revolution; 0 for an ideal encoder.
    pub bits: u32,
    /// Once-per-revolution eccentricity error amplitude, rad.
    pub eccentricity: f64,
    /// Its phase, rad.
    pub eccentricity_phase: f64,
    /// White random error, rad, 1σ per reading.
    pub noise: f64,
}

impl Encoder {
    /// An ideal encoder.
    pub const IDEAL: Self = Self {
        wrapped: true,
        bits: 0,
        eccentricity: 0.0,
        eccentricity_phase: 0.0,
        noise: 0.0,
    };

    /// One count, rad (0 for an ideal encoder).
    pub fn count(&self) -> f64 {
        if self.bits == 0 {
            0.0
        } else {
            TAU / 2f64.powi(self.bits as i32)
        }
    }

    /// Where a record's start falls between two counts, `g` uniform in [0, q) (rad), drawn from
    /// `rng` only when the encoder quantizes (0 otherwise, with nothing drawn).
    pub fn grid<R: Rng>(&self, rng: &mut R) -> f64 {
        let q = self.count();
        if q > 0.0 {
            q * rng.random::<f64>()
        } else {
            0.0
        }
    }

    /// The reading of true angle `alpha` (rad, unwrapped) on a record whose counts are shifted
    /// by `grid` ([`Encoder::grid`]); draws one normal from `rng` only if the random error is on.
    pub fn read<R: Rng>(&self, alpha: f64, grid: f64, rng: &mut R) -> f64 {
        let eccentric = if self.eccentricity != 0.0 {
            (alpha + self.eccentricity_phase).sin()
        } else {
            0.0
        };
        self.read_by(alpha, eccentric, grid, rng)
    }

    /// [`Encoder::read`] given `eccentric = sin(α + p)` (unused when there is no eccentricity).
    pub fn read_by<R: Rng>(&self, alpha: f64, eccentric: f64, grid: f64, rng: &mut R) -> f64 {
        let mut a = alpha;
        if self.eccentricity != 0.0 {
            a += self.eccentricity * eccentric;
        }
        if self.noise > 0.0 {
            let n: f64 = rng.sample(StandardNormal);
            a += self.noise * n;
        }
        let q = self.count();
        if q > 0.0 {
            a = q * ((a + grid) / q).round() - grid;
        }
        if self.wrapped {
            wrap_two_pi(a)
        } else {
            a
        }
    }
}
