//! The lock-in's window over the record: rectangular, or tapered at both ends.
//!
//! A lock-in over whole revolutions with every sample weighted alike (the rectangular window)
//! is the least-squares fit, at the Cramér–Rao bound on white noise. But a vehicle's sway (a
//! tone of a few tenths of a hertz, 20–50 times the rotation frequency) leaks through the
//! rectangular window's side lobes, which fall off only as 1/distance: a tone of
//! amplitude a at ν times the rotation frequency puts up to ≈ a/(π·(ν − 1)) into the
//! once-per-revolution bin of one revolution ([`rectangular_leakage`]), enough to double a navigation-grade instrument's error
//! on one revolution.
//!
//! The taper weighs the first and the last [`RAMP`] of a revolution of the record by a raised
//! cosine of the angle from the record's end (a Tukey window in angle):
//!
//! ```text
//! w(d) = ½·(1 − cos(π·d/(2π·RAMP)))   for d < 2π·RAMP,   else 1,
//! ```
//!
//! d the encoder angle from the nearer end. Its side lobes fall off as 1/distance³, which
//! takes the sway's leakage below the noise, at a white-noise cost in σ of
//! `√(n·Σw²)/Σw` = 1.039 on one revolution, 1.005 on eight ([`white_cost`]). The finder
//! weighs both windows on every estimate and keeps the one whose heading the record shows to be
//! the better ([`crate::finder`]), so that a still base keeps the bound.
//!
//! In a stream the taper's start is known from the first sample on; its end is kept for the
//! revolution in progress and for the last one completed: each estimate ends its taper at the
//! end of its own last revolution. Weights are functions of the encoder angle, so a gap costs
//! the samples it removes and no more.

use core::f64::consts::{PI, TAU};

/// The length of each of the taper's two ramps, in revolutions.
pub const RAMP: f64 = 0.1;

/// How much smaller the tapered window's heading σ must be than the rectangular one's for the
/// finder to keep it ([`crate::finder::Config::window`]): both σ are estimates from the same
/// record (12 degrees of freedom each, correlated), and on white noise the taper's is the larger
/// by its cost, so a plain "the smaller" would keep the taper on white noise by chance (16% of
/// the paper instrument's records, measured) and lose efficiency for nothing. With 1.1 the taper
/// is kept where it is worth at least 10% of σ.
pub const PREFERENCE: f64 = 1.1;

/// The lock-in's window.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
#[non_exhaustive]
pub enum Window {
    /// Every sample weighted alike.
    #[default]
    Rectangular,
    /// Both ends of the record tapered over [`RAMP`] of a revolution.
    Tapered,
}

/// The taper's weight at encoder angle `d` (rad, ≥ 0) from the nearer end of the record: below 1
/// on the ramp, 1 beyond it.
#[inline]
pub fn taper(d: f64) -> f64 {
    let ramp = RAMP * TAU;
    if d >= ramp {
        1.0
    } else {
        0.5 * (1.0 - libm::cos(PI * d.max(0.0) / ramp))
    }
}

/// The white-noise cost in σ of the taper over `revolutions` whole revolutions of uniform
/// samples, `√(n·Σw²)/Σw`: with the ramps' integrals `∫w = RAMP/2` and `∫w² = 3·RAMP/8` per ramp,
/// `√(m·(m − 5·RAMP/4))/(m − RAMP)`.
pub fn white_cost(revolutions: f64) -> f64 {
    let m = revolutions;
    libm::sqrt(m * (m - 1.25 * RAMP)) / (m - RAMP)
}

/// The rectangular window's leakage into the once-per-revolution bin of a pure tone of unit
/// amplitude, `cos(ν·α + φ)` in the encoder angle α (ν the tone's frequency over the rotation's,
/// not an integer), over `m` whole revolutions of uniform samples, as the least-squares I and Q
/// (their RMS over the tone's phase φ): with `x = 2π·m`, the projections
/// `∫cos(να+φ)·cos α dα` and `∫cos(να+φ)·sin α dα` over [0, x] in closed form, over `x/2`.
/// (The mean and the trend are left out: they take a part of order 1/ν² of it.)
pub fn rectangular_leakage(nu: f64, m: f64) -> f64 {
    let x = TAU * m;
    // ∫₀ˣ e^{iνα}·cos α dα and ·sin α: ½∫ (e^{i(ν+1)α} ± e^{i(ν−1)α}), e^{ikα} ↦ (e^{ikx} − 1)/(ik).
    let integral = |k: f64| {
        // (sin kx / k, (1 − cos kx)/k): real and imaginary parts of (e^{ikx} − 1)/(ik).
        (libm::sin(k * x) / k, (1.0 - libm::cos(k * x)) / k)
    };
    let (p, m_) = (integral(nu + 1.0), integral(nu - 1.0));
    // cos part: ½(p + m_); sin part: (p − m_)/(2i).
    let cos_part = (0.5 * (p.0 + m_.0), 0.5 * (p.1 + m_.1));
    let sin_part = (0.5 * (p.1 - m_.1), -0.5 * (p.0 - m_.0));
    // For the tone cos(να + φ) = Re(e^{iφ}·e^{iνα}), the projection is Re(e^{iφ}·z); its mean
    // square over φ is |z|²/2.
    let norm = |z: (f64, f64)| z.0 * z.0 + z.1 * z.1;
    let scale = 2.0 / x;
    libm::sqrt(0.25 * (norm(cos_part) + norm(sin_part))) * scale
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_taper_rises_from_zero_to_one() {
        assert_eq!(taper(0.0), 0.0);
        assert!((taper(RAMP * PI) - 0.5).abs() < 1e-15);
        assert_eq!(taper(RAMP * TAU), 1.0);
        assert_eq!(taper(3.0), 1.0);
    }

    /// The cost's closed form against the sums of a sampled window.
    #[test]
    fn the_white_cost_is_the_sampled_windows() {
        for m in [1usize, 2, 8] {
            let n = 7200 * m;
            let (mut s1, mut s2) = (0.0, 0.0);
            for k in 0..n {
                let u = TAU * (k as f64 + 0.5) / 7200.0;
                let w = taper(u.min(TAU * m as f64 - u));
                s1 += w;
                s2 += w * w;
            }
            let sampled = libm::sqrt(n as f64 * s2) / s1;
            let cost = white_cost(m as f64);
            assert!(
                (sampled / cost - 1.0).abs() < 1e-6,
                "{m}: {sampled} vs {cost}"
            );
        }
    }
}
