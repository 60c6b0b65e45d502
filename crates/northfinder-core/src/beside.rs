//! The noise beside the rotation frequency, as the record shows it.
//!
//! Each channel is fitted, jointly with its lock-in's model, over the harmonics 2…7 of the
//! encoder angle:
//!
//! ```text
//! y = D + I·cos(α+δ) + Q·sin(α+δ) + E·τ + Σ_{k=2}^{7} (c_k·cos k(α+δ) + s_k·sin k(α+δ)) + noise
//! ```
//!
//! The twelve harmonic coefficients θ_h carry nothing of the Earth's signal (a platform's rate
//! ripple at 2…7 times per revolution is taken out with the encoder fit's own, see
//! [`Solved::white_equivalent`]), only the noise at 2…7 times the rotation frequency, whatever its
//! colour: a vehicle's sway leaking through the window, vibration, pulse quantization, bias
//! instability. Under white noise of variance σ² on each sample, and weights w_k (the lock-in's
//! window, [`crate::window`]), θ = A⁻¹·b has covariance σ²·C with
//!
//! ```text
//! A = Σ w·x·xᵀ,   B = Σ w²·x·xᵀ,   b = Σ w·x·y,   C = A⁻¹·B·A⁻¹,
//! ```
//!
//! so that
//!
//! ```text
//! σ_b² = θ_hᵀ·(C_hh)⁻¹·θ_h / 12
//! ```
//!
//! estimates the variance a white noise would need to put that much power beside the rotation
//! frequency (on white noise it is σ²·χ²₁₂/12 exactly for w = 1). The lock-in's own noise
//! formula carries it to I and Q: a σ that sees the noise where the heading does, not the
//! sample-to-sample scatter (which a vibration or a pulse counter makes tens of times larger
//! than the noise at the rotation frequency). Basis order (1, cos, sin, τ, cos 2, sin 2, …,
//! cos 7, sin 7), all of α + δ: the encoder fit's ([`crate::finder::EncoderFit`]).

use crate::lockin::invert;

/// The number of terms of the fit: D, I, Q, E and the twelve harmonic coefficients.
pub const TERMS: usize = 16;

/// The harmonic coefficients, the degrees of freedom of σ_b².
pub const FREE: usize = 12;

/// The highest harmonic fitted.
pub const TOP: usize = 7;

/// A sample's regressors, in the module's basis order.
pub type Terms = [f64; TERMS];

/// The regressors at `cos(α+δ)`, `sin(α+δ)` and time `tau`: the harmonics by the angle-addition
/// recurrence `e^{i(k+1)x} = e^{ikx}·e^{ix}`.
#[inline(always)]
pub fn basis(c1: f64, s1: f64, tau: f64) -> Terms {
    let mut x = [0.0; TERMS];
    x[0] = 1.0;
    x[1] = c1;
    x[2] = s1;
    x[3] = tau;
    let (mut c, mut s) = (c1, s1);
    for k in 0..TOP - 1 {
        (c, s) = (c * c1 - s * s1, s * c1 + c * s1);
        x[4 + 2 * k] = c;
        x[5 + 2 * k] = s;
    }
    x
}

/// The entries of a symmetric `TERMS`×`TERMS` matrix's upper triangle.
pub const PACKED: usize = TERMS * (TERMS + 1) / 2;

/// `Σ w·x·xᵀ` over a set of samples: its upper triangle packed row by row, (0,0), (0,1), …,
/// (0,15), (1,1), … (1088 bytes rather than 2048: the finder keeps eight of them).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gram(pub [f64; PACKED]);

impl Default for Gram {
    fn default() -> Self {
        Self([0.0; PACKED])
    }
}

impl Gram {
    /// Adds `w·x·xᵀ`.
    #[inline(always)]
    pub fn add(&mut self, x: &Terms, w: f64) {
        let mut k = 0;
        for i in 0..TERMS {
            let wx = w * x[i];
            for xj in &x[i..] {
                self.0[k] += wx * xj;
                k += 1;
            }
        }
    }

    /// Adds another set of sums.
    pub fn merge(&mut self, other: &Self) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            *a += b;
        }
    }

    /// The entry (i, j), i ≤ j.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        self.0[i * TERMS - i * (i + 1) / 2 + j]
    }

    /// The symmetric matrix.
    pub fn full(&self) -> [[f64; TERMS]; TERMS] {
        core::array::from_fn(|i| core::array::from_fn(|j| self.at(i.min(j), i.max(j))))
    }
}

/// Adds `w·x·y` to a channel's value sums.
#[inline(always)]
pub fn add_values(values: &mut Terms, x: &Terms, wy: f64) {
    for (v, xi) in values.iter_mut().zip(x) {
        *v += xi * wy;
    }
}

/// Adds another set of value sums.
pub fn merge_values(values: &mut Terms, other: &Terms) {
    for (v, o) in values.iter_mut().zip(other) {
        *v += o;
    }
}

/// The fit's sums over a set of samples: `Σ w·x·xᵀ` and both channels' `Σ w·x·y`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Side {
    /// Σ w·x·xᵀ.
    pub gram: Gram,
    /// The gyro's Σ w·x·y.
    pub gyro: Terms,
    /// The accelerometer's.
    pub accel: Terms,
}

impl Side {
    /// Adds a sample of regressors `x` and readings `gyro`, `accel` with weight `w`.
    #[inline(always)]
    pub fn add(&mut self, x: &Terms, w: f64, gyro: f64, accel: f64) {
        self.gram.add(x, w);
        add_values(&mut self.gyro, x, w * gyro);
        add_values(&mut self.accel, x, w * accel);
    }

    /// Adds another set of sums.
    pub fn merge(&mut self, other: &Self) {
        self.gram.merge(&other.gram);
        merge_values(&mut self.gyro, &other.gyro);
        merge_values(&mut self.accel, &other.accel);
    }
}

/// The side fit solved for a window: `A⁻¹`, the covariance factor `C = A⁻¹·B·A⁻¹` (θ's
/// covariance over the white noise's variance) and `(C_hh)⁻¹`, shared by both channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solved {
    /// A⁻¹.
    pub inverse: [[f64; TERMS]; TERMS],
    /// C = A⁻¹·B·A⁻¹.
    pub covariance: [[f64; TERMS]; TERMS],
    /// (C_hh)⁻¹, of the harmonic coefficients.
    harmonic: [[f64; FREE]; FREE],
}

impl Solved {
    /// The fit of sums whose full matrices are `a` (Σ w·x·xᵀ) and `b` (Σ w²·x·xᵀ); None if the
    /// samples do not determine it.
    pub fn new(a: &[[f64; TERMS]; TERMS], b: &[[f64; TERMS]; TERMS]) -> Option<Self> {
        let inverse = invert(a, TERMS)?;
        let mut ib = [[0.0; TERMS]; TERMS];
        for (i, row) in ib.iter_mut().enumerate() {
            for (k, v) in row.iter_mut().enumerate() {
                *v = (0..TERMS).map(|j| inverse[i][j] * b[j][k]).sum::<f64>();
            }
        }
        let mut covariance = [[0.0; TERMS]; TERMS];
        for (i, row) in covariance.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                *v = (0..TERMS).map(|k| ib[i][k] * inverse[j][k]).sum::<f64>();
            }
        }
        let h = TERMS - FREE;
        let block: [[f64; FREE]; FREE] =
            core::array::from_fn(|i| core::array::from_fn(|j| covariance[h + i][h + j]));
        let harmonic = invert(&block, FREE)?;
        Some(Self {
            inverse,
            covariance,
            harmonic,
        })
    }

    /// The fit without the trend term τ (the model a lock-in without a linear drift fits): A and
    /// B with τ's row and column replaced by the identity's, so that its θ is 0 and the other
    /// terms are fitted without it.
    pub fn without_trend(a: &[[f64; TERMS]; TERMS], b: &[[f64; TERMS]; TERMS]) -> Option<Self> {
        let cut = |m: &[[f64; TERMS]; TERMS]| {
            let mut m = *m;
            for row in m.iter_mut() {
                row[3] = 0.0;
            }
            m[3] = [0.0; TERMS];
            m[3][3] = 1.0;
            m
        };
        Self::new(&cut(a), &cut(b))
    }

    /// θ = A⁻¹·b of a channel's `Σ w·x·y`.
    pub fn theta(&self, values: &Terms) -> Terms {
        core::array::from_fn(|i| {
            (0..TERMS)
                .map(|j| self.inverse[i][j] * values[j])
                .sum::<f64>()
        })
    }

    /// The white-equivalent σ_b of a channel whose fit is `theta` (module docs), `known` what
    /// its harmonic coefficients are known to hold that is not noise (the gyro's reading of the
    /// platform's own rate ripple at 2…7 times per revolution, from the encoder fit; zeros for
    /// the accelerometer), taken out before the test. None if it is not finite (readings not
    /// known).
    pub fn white_equivalent(&self, theta: &Terms, known: &[f64; FREE]) -> Option<f64> {
        let h = TERMS - FREE;
        let free: [f64; FREE] = core::array::from_fn(|i| theta[h + i] - known[i]);
        let mut q = 0.0;
        for i in 0..FREE {
            for j in 0..FREE {
                q += free[i] * self.harmonic[i][j] * free[j];
            }
        }
        let variance = q / FREE as f64;
        (variance.is_finite() && variance >= 0.0).then(|| libm::sqrt(variance))
    }
}

/// The factor that makes ±2σ hold 95.45% (the normal law's 2σ) when σ's square has [`FREE`]
/// degrees of freedom: `t₁₂(Φ(2))/2 = 2.23135/2`, Student's t quantile with 12 degrees of
/// freedom at 0.97725 (by bisection of its distribution function, numerically integrated:
/// `P(|t₁₂| < 2) = 0.9313`). Without it an honest σ̂ of 12 degrees of freedom would put only
/// 93.1% inside ±2σ̂; with it the mean σ̂ is `1.1157·E[√(χ²₁₂/12)] = 1.093` times the true σ.
pub const COVERAGE: f64 = 1.115_674;

#[cfg(test)]
mod tests {
    use super::*;

    /// The recurrence's harmonics against libm's, across a revolution.
    #[test]
    fn the_basis_is_the_harmonics() {
        for step in 0..37 {
            let x = 0.17 * f64::from(step) - 3.0;
            let t = basis(libm::cos(x), libm::sin(x), 2.5);
            for k in 2..=TOP {
                let kx = k as f64 * x;
                assert!((t[2 * k] - libm::cos(kx)).abs() < 1e-13, "cos {k}x at {x}");
                assert!(
                    (t[2 * k + 1] - libm::sin(kx)).abs() < 1e-13,
                    "sin {k}x at {x}"
                );
            }
            assert_eq!(t[3], 2.5);
        }
    }

    /// A record holding only the model and a known tone at harmonic 3: σ_b² is the tone's power
    /// over its white-noise variance factor, by hand. On n uniform samples of whole revolutions
    /// the harmonics are orthogonal with `Σ cos² = n/2`, so c₃ = amplitude and
    /// `(C_hh)⁻¹ = (n/2)·1`: σ_b² = (n/2)·c₃²/12.
    /// The packed triangle against the sums of the full matrix.
    #[test]
    fn the_gram_is_the_outer_products() {
        let (mut gram, mut full) = (Gram::default(), [[0.0; TERMS]; TERMS]);
        for k in 0..5 {
            let x = basis(
                libm::cos(0.3 * k as f64),
                libm::sin(0.3 * k as f64),
                k as f64,
            );
            gram.add(&x, 0.5 + k as f64);
            for i in 0..TERMS {
                for j in 0..TERMS {
                    full[i][j] += (0.5 + k as f64) * x[i] * x[j];
                }
            }
        }
        let packed = gram.full();
        for i in 0..TERMS {
            for j in 0..TERMS {
                let (a, b) = (packed[i][j], full[i][j]);
                assert!(
                    (a - b).abs() <= 1e-12 * b.abs().max(1.0),
                    "({i}, {j}): {a} vs {b}"
                );
            }
        }
    }

    #[test]
    fn a_tone_at_a_harmonic_is_its_power() {
        let n = 3600;
        let (mut gram, mut values) = (Gram::default(), [0.0; TERMS]);
        for k in 0..n {
            let x = core::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            let t = basis(libm::cos(x), libm::sin(x), 0.0);
            // No trend term: τ = 0 leaves A singular, so give τ its own column of ones.
            let mut t = t;
            t[3] = x;
            let y = 4.0 + 0.3 * libm::cos(x) + 0.02 * libm::cos(3.0 * x);
            gram.add(&t, 1.0);
            add_values(&mut values, &t, y);
        }
        let a = gram.full();
        let solved = Solved::new(&a, &a).unwrap();
        let theta = solved.theta(&values);
        assert!((theta[1] - 0.3).abs() < 1e-12 && (theta[0] - 4.0).abs() < 1e-12);
        let sigma = solved.white_equivalent(&theta, &[0.0; FREE]).unwrap();
        let expected = libm::sqrt(0.5 * n as f64 * 0.02 * 0.02 / 12.0);
        assert!(
            (sigma / expected - 1.0).abs() < 1e-9,
            "{sigma} vs {expected}"
        );
        // What is known to be there is not noise.
        let mut known = [0.0; FREE];
        known[2] = 0.02;
        let none = solved.white_equivalent(&theta, &known).unwrap();
        assert!(none < 1e-9 * expected, "{none}");
    }
}
