//! The lock-in's window over the record: rectangular, or tapered at both ends.
//!
//! A lock-in over whole revolutions with every sample weighted alike (the rectangular window)
//! is the least-squares fit, at the Cramér–Rao bound on white noise. But a vehicle's sway (a
//! tone of a few tenths of a hertz, 20–50 times the rotation frequency) leaks through the
//! rectangular window's side lobes, which fall off only as 1/distance: a tone of
//! amplitude a at ν times the rotation frequency puts up to ≈ a/(π·(ν − 1)) into the
//! once-per-revolution bin of one revolution, enough to double a navigation-grade instrument's
//! error on one revolution.
//!
//! The taper weighs the first and the last [`RAMP`] of a revolution of the record by a ramp in
//! the encoder angle d from the record's nearer end, `u = d/(2π·RAMP)`:
//!
//! ```text
//! w(u) = u − sin(2πu)/(2π)   for u < 1,   else 1,
//! ```
//!
//! whose first and second derivatives vanish at both of its ends, so that the window's side
//! lobes fall off as 1/distance⁴ (a raised cosine's, smooth only to the first derivative, as
//! 1/distance³, measured 4–20 times the leak at the navigation-grade sway's 52 bins). It takes a
//! sway's leak 300 times down (`tests/window.rs`), at a white-noise cost in σ of
//! `√(n·Σw²)/Σw` = 1.042 on one revolution, 1.005 on eight ([`white_cost`]). The finder weighs
//! both windows on every estimate and keeps the taper only where the record shows it to be the
//! better by 20% ([`PREFERENCE`]), so that a still base keeps the bound.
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
/// the paper instrument's records, measured) and lose efficiency for nothing. With 1.2 the taper
/// is kept in 2.2–3.9% of white-noise records (the paper scenario, `montecarlo --trials 2000`
/// seeds 1–3: 1.011–1.034 × the Cramér–Rao bound, 1.022 on average; 1.2–2.4% and 1.020 while
/// the tapered fit held the harmonics 2…7, whose cost in σ hid the taper more often), and
/// wherever a vehicle's motion leaks into the rectangular window enough to matter.
pub const PREFERENCE: f64 = 1.2;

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
/// on the ramp, 1 beyond it (module docs).
#[inline]
pub fn taper(d: f64) -> f64 {
    let u = d.max(0.0) / (RAMP * TAU);
    if u >= 1.0 {
        1.0
    } else {
        u - libm::sin(TAU * u) / TAU
    }
}

/// The white-noise cost in σ of the taper over `revolutions` whole revolutions of uniform
/// samples, `√(n·Σw²)/Σw`: with the ramp's integrals `∫₀¹w = 1/2` and
/// `∫₀¹w² = 1/3 + 5/(8π²)` (by parts: `∫u·sin 2πu = −1/(2π)`, `∫sin² 2πu = 1/2`), per ramp
/// `RAMP/2` and `RAMP·(1/3 + 5/(8π²))` revolutions, so
/// `√(m·(m − 2·RAMP·(2/3 − 5/(8π²))))/(m − RAMP)`.
pub fn white_cost(revolutions: f64) -> f64 {
    let m = revolutions;
    let squares = 2.0 / 3.0 - 5.0 / (8.0 * PI * PI);
    libm::sqrt(m * (m - 2.0 * RAMP * squares)) / (m - RAMP)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_taper_rises_from_zero_to_one() {
        assert_eq!(taper(0.0), 0.0);
        assert!((taper(RAMP * PI) - 0.5).abs() < 1e-15);
        // Its slope and curvature vanish at both ends (by differences: w ∝ u³ near 0).
        let h = 1e-3 * RAMP * TAU;
        assert!(taper(h) < 1e-4 * 1e-3 && (1.0 - taper(RAMP * TAU - h)) < 1e-4 * 1e-3);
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
