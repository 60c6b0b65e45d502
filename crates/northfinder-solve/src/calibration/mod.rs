//! A calibration applied: the instrument's fixed errors, measured once by a campaign
//! ([`fit`]), removed from every record's lock-in outputs before its attitude is solved.
//!
//! The model of one record's lock-in outputs, against the nominal axes the solver is told
//! (skew β₀, and the phase α + δ₀ the lock-in demodulates against), with the platform's mean
//! rate ω, its direction s (forward for ω > 0) and the body-frame Earth rate W of the record's
//! attitude (DESIGN.md §3):
//!
//! ```text
//! gyro phasor    P = I + iQ = g·(1 − v/(cos β₀·ω²))·sin β₀·(W_y − i·W_x) + ω·c_s
//! gyro mean      b₀ = D − cos β₀·(ω + W_z) = ℓ·(ω + W_z) + a·|ω| + v/(ω + W_z) + b
//! accel phasor   P_a = g_a·g·sin β₀·(sin θ + i·sin γ·cos θ)
//! accel mean     b₀ₐ = Dₐ − g·cos β₀·cos γ·cos θ = m·g·cos β₀·cos γ·cos θ + bₐ
//! ```
//!
//! - `g·(1 − v/(cos β₀·ω²))`, the lock-in's slope on the Earth's signal included
//!   ([`Spin::lock_in_gain`]), with `g = (1 + k)·(sin β/sin β₀)·e^{−iΔ}`; g is the gyro's gain against its nominal axis: its scale
//!   factor k, its true skew β, and Δ = δ − δ₀, how much further round the platform its axis
//!   sits than the solver is told. A tilt t of the axis out of its plane with the spin axis is
//!   exactly an axis of another skew and offset (`ε = atan2(sin t, cos t·sin β)`), so Δ is the
//!   offset and the tilt together, which is what the heading needs and all a single-axis
//!   instrument can see.
//! - `c_s` is the instrument's own once-per-revolution term per unit spin rate, fixed in the
//!   platform, as the method sees it: the rate ripple at 1× (and at the square wave's harmonics),
//!   the encoder's eccentricity through the spin's removal. It is proportional to the spin rate
//!   and its phase depends on the direction of spin, so each direction has its own.
//! - `ℓ = (1 + k)·cos β − cos β₀` (the spin's scale and skew), `a = (κ/2)·cos β` (the scale
//!   factor's asymmetry κ), `v = −Ω_L²/(2 cos β)` (the RLG's lock-in Ω_L); b is the constant
//!   drift, different at every turn-on, so a calibration does not carry it.
//! - `g_a` and m are the accelerometer's gain and its mean's scale against its nominal axis.
//!
//! A correction inverts the model: `P' = (P − ω·c_s)/g`, `P'ₐ = Pₐ/g_a`, then the attitude is
//! solved as without it, and the drifts are corrected by their terms. What the campaign could
//! not measure is left at its nominal value (gain 1, terms 0). The heading's σ gains the
//! calibration's own, by linearising: `δA = ±Im(δP'/P')` with
//! `δP'/P' = −δg/g − ω·δc_s/(P − ω·c_s)`, so `σ²_A += J·C·Jᵀ` over (g, c_s).

pub mod fit;

use core::ops::{Add, Div, Mul, Sub};

use northfinder_core::solve::{solve as solve_lockins, Problem};
use northfinder_core::{Error, Solution};

use crate::method::Method;

/// A complex number: a lock-in's phasor `I + iQ`, or a gain.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Phasor {
    /// The real (in-phase) part.
    pub re: f64,
    /// The imaginary (quadrature) part.
    pub im: f64,
}

impl Phasor {
    /// 1: no gain, no turn.
    pub const ONE: Self = Self { re: 1.0, im: 0.0 };
    /// 0.
    pub const ZERO: Self = Self { re: 0.0, im: 0.0 };

    /// `re + i·im`.
    pub const fn new(re: f64, im: f64) -> Self {
        Self { re, im }
    }

    /// `|z|²`.
    pub fn norm_sqr(self) -> f64 {
        self.re * self.re + self.im * self.im
    }

    /// `|z|`.
    pub fn norm(self) -> f64 {
        self.re.hypot(self.im)
    }

    /// `arg z`, rad.
    pub fn arg(self) -> f64 {
        self.im.atan2(self.re)
    }

    /// `z·x` for a real x.
    pub fn scale(self, x: f64) -> Self {
        Self::new(self.re * x, self.im * x)
    }
}

impl Add for Phasor {
    type Output = Self;
    fn add(self, o: Self) -> Self {
        Self::new(self.re + o.re, self.im + o.im)
    }
}

impl Sub for Phasor {
    type Output = Self;
    fn sub(self, o: Self) -> Self {
        Self::new(self.re - o.re, self.im - o.im)
    }
}

impl Mul for Phasor {
    type Output = Self;
    fn mul(self, o: Self) -> Self {
        Self::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
}

impl Div for Phasor {
    type Output = Self;
    fn div(self, o: Self) -> Self {
        let n = o.norm_sqr();
        Self::new(
            (self.re * o.re + self.im * o.im) / n,
            (self.im * o.re - self.re * o.im) / n,
        )
    }
}

/// The direction of spin: forward (ω > 0, counter-clockwise seen from above) or reverse.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// ω > 0.
    Forward,
    /// ω < 0.
    Reverse,
}

impl Direction {
    /// The direction of a rate (0 counts as forward).
    pub fn of(rate: f64) -> Self {
        if rate >= 0.0 {
            Direction::Forward
        } else {
            Direction::Reverse
        }
    }

    /// 0 forward, 1 reverse: the index of [`Correction::once`].
    pub fn index(self) -> usize {
        self as usize
    }

    /// "forward" or "reverse".
    pub fn name(self) -> &'static str {
        match self {
            Direction::Forward => "forward",
            Direction::Reverse => "reverse",
        }
    }
}

/// The spin-dependent terms of the gyro's mean beyond the nominal `cos β₀·(ω + W_z)`:
/// `ℓ·(ω + W_z) + a·|ω| + v/(ω + W_z)` (see the module docs), rad/s; where the campaign had one
/// rate, `ℓ·ω` alone (v/ω folded into ℓ, the even parts left in the drift).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spin {
    /// ℓ, the spin's scale and skew beyond cos β₀.
    pub linear: f64,
    /// a, the scale factor's asymmetry times cos β/2.
    pub absolute: f64,
    /// v, −Ω_L²/(2 cos β), rad²/s².
    pub inverse: f64,
    /// Whether ℓ and v were fitted apart (two rates, both directions), so that ℓ multiplies
    /// ω + W_z; else ω alone.
    pub separated: bool,
}

impl Spin {
    /// The lock-in's gain on the Earth's signal at mean rate ω: the beat law
    /// `√(x² − Ω_L²)` has slope `1 + Ω_L²/(2x²)` at the spin's `x = cos β·ω`, which is
    /// `1 − v/(cos β·ω²)`.
    pub fn lock_in_gain(&self, rate: f64, skew: f64) -> f64 {
        if rate == 0.0 {
            1.0
        } else {
            1.0 - self.inverse / (skew.cos() * rate * rate)
        }
    }

    /// The terms at mean rate ω with `spin = ω + W_z`, rad/s.
    pub fn at(&self, rate: f64, spin: f64) -> f64 {
        let inverse = if rate == 0.0 {
            0.0
        } else {
            self.inverse / rate
        };
        self.linear * spin + self.absolute * rate.abs() + inverse
    }
}

/// What one method's calibration removes from a record (see the module docs). The default
/// removes nothing.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Correction {
    /// g, the gyro's gain against its nominal axis.
    pub gyro_gain: Phasor,
    /// c_s by [`Direction::index`]: the once-per-revolution term per unit spin rate.
    pub once: [Phasor; 2],
    /// The covariance of (g.re, g.im, c₊.re, c₊.im, c₋.re, c₋.im).
    pub covariance: [[f64; 6]; 6],
    /// The gyro mean's spin-dependent terms.
    pub spin: Spin,
    /// g_a, the accelerometer's gain against its nominal axis.
    pub accel_gain: Phasor,
    /// m, the accelerometer mean's scale beyond its nominal `g·cos β₀`.
    pub accel_mean: f64,
}

impl Default for Correction {
    fn default() -> Self {
        Self {
            gyro_gain: Phasor::ONE,
            once: [Phasor::ZERO; 2],
            covariance: [[0.0; 6]; 6],
            spin: Spin::default(),
            accel_gain: Phasor::ONE,
            accel_mean: 0.0,
        }
    }
}

impl Correction {
    /// The same correction for a solver told the nominal skews `told` (gyro, accelerometer)
    /// rather than the `made` it was made against: the gains and the means' terms are against
    /// the nominal axis, so `g' = g·sin β₀/sin β₁`, `ℓ' = ℓ + cos β₀ − cos β₁`,
    /// `g'_a = g_a·sin β₀/sin β₁`, `1 + m' = (1 + m)·cos β₀/cos β₁`, exactly.
    pub fn referenced(&self, made: [f64; 2], told: [f64; 2]) -> Self {
        let mut c = *self;
        let ratio = made[0].sin() / told[0].sin();
        c.gyro_gain = self.gyro_gain.scale(ratio);
        c.spin.linear = self.spin.linear + made[0].cos() - told[0].cos();
        c.accel_gain = self.accel_gain.scale(made[1].sin() / told[1].sin());
        c.accel_mean = (1.0 + self.accel_mean) * made[1].cos() / told[1].cos() - 1.0;
        for i in 0..2 {
            for j in 0..6 {
                c.covariance[i][j] *= ratio;
                c.covariance[j][i] *= ratio;
            }
        }
        c
    }

    /// The solution of `solution`'s lock-in outputs with this correction applied (see the
    /// module docs): the attitude solved again from the corrected phasors, the drifts
    /// corrected, the heading's σ with the calibration's own added.
    pub fn apply(&self, problem: &Problem, solution: &Solution) -> Result<Solution, Error> {
        let mut d = solution.demodulation;
        let rate = d.mean_rate;
        let once = self.once[Direction::of(rate).index()].scale(rate);
        let gyro = Phasor::new(d.gyro.in_phase, d.gyro.quadrature);
        let residual = gyro - once;
        let skew = problem.geometry.gyro.skew;
        let gyro_gain = self.gyro_gain.scale(self.spin.lock_in_gain(rate, skew));
        let corrected = residual / gyro_gain;
        let gain = gyro_gain.norm();
        (d.gyro.in_phase, d.gyro.quadrature) = (corrected.re, corrected.im);
        d.gyro_noise.in_phase /= gain;
        d.gyro_noise.quadrature /= gain;
        d.gyro_white = d.gyro_white.map(|w| w / gain);
        let accel = Phasor::new(d.accel.in_phase, d.accel.quadrature) / self.accel_gain;
        let accel_gain = self.accel_gain.norm();
        (d.accel.in_phase, d.accel.quadrature) = (accel.re, accel.im);
        d.accel_noise.in_phase /= accel_gain;
        d.accel_noise.quadrature /= accel_gain;
        let mut out = solve_lockins(problem, &d)?;
        // The core's drift is D − cos β₀·(ω + W_z): what it took off is cos β₀·(ω + W_z).
        let cos_skew = (problem.geometry.gyro.skew).cos();
        let spin = (d.gyro.mean - out.gyro_drift) / cos_skew;
        out.gyro_drift -= self.spin.at(rate, spin);
        out.accel_bias -= self.accel_mean * (d.accel.mean - out.accel_bias);
        let extra = self.azimuth_variance(gyro_gain, residual, rate);
        out.sigma.azimuth = (out.sigma.azimuth * out.sigma.azimuth + extra).sqrt();
        Ok(out)
    }

    /// The heading's σ from the calibration's own uncertainty, rad, for `solution` (solved
    /// without the calibration).
    pub fn azimuth_sigma(&self, problem: &Problem, solution: &Solution) -> f64 {
        let d = &solution.demodulation;
        let rate = d.mean_rate;
        let once = self.once[Direction::of(rate).index()].scale(rate);
        let residual = Phasor::new(d.gyro.in_phase, d.gyro.quadrature) - once;
        let skew = problem.geometry.gyro.skew;
        let gain = self.gyro_gain.scale(self.spin.lock_in_gain(rate, skew));
        self.azimuth_variance(gain, residual, rate).sqrt()
    }

    /// The heading's variance from the calibration's own uncertainty, rad², for a record whose
    /// gyro phasor less its once-per-revolution term is `residual` at mean rate `rate`, the
    /// gyro's gain there `g`.
    pub fn azimuth_variance(&self, g: Phasor, residual: Phasor, rate: f64) -> f64 {
        let (ng, ny) = (g.norm_sqr(), residual.norm_sqr());
        if ng == 0.0 || ny == 0.0 {
            return 0.0;
        }
        // Im(−δg/g) and Im(−ω·δc/Y) as linear forms in the parameters.
        let mut j = [0.0; 6];
        j[0] = g.im / ng;
        j[1] = -g.re / ng;
        let at = 2 + 2 * Direction::of(rate).index();
        j[at] = rate * residual.im / ny;
        j[at + 1] = -rate * residual.re / ny;
        let c = &self.covariance;
        (0..6)
            .map(|a| (0..6).map(|b| j[a] * c[a][b] * j[b]).sum::<f64>())
            .sum::<f64>()
            .max(0.0)
    }
}

/// A calibration as the solver applies it: each method's [`Correction`], with what it was
/// made against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Calibration {
    /// The corrections, by the method's place in [`Method::ALL`]; None for a method the
    /// campaign was not solved with.
    pub by_method: [Option<Correction>; Method::ALL.len()],
    /// The nominal gyro and accelerometer skews the calibration was made against, rad: a
    /// solve told another is refused.
    pub skews: [f64; 2],
    /// The spin rates the campaign had, rad/s (|ω|, up to four; NaN for none): a record at
    /// another is warned of when the spin terms could not be separated.
    pub rates: [f64; 4],
    /// Whether the gyro mean's terms hold at every rate (two or more rates in the campaign,
    /// both directions) or only at the campaign's one.
    pub spin_separated: bool,
}

impl Calibration {
    /// The correction of `method`, if the calibration has one.
    pub fn correction(&self, method: Method) -> Option<&Correction> {
        let at = Method::ALL.iter().position(|&m| m == method)?;
        self.by_method[at].as_ref()
    }

    /// Sets the correction of `method`.
    pub fn set(&mut self, method: Method, correction: Correction) {
        if let Some(at) = Method::ALL.iter().position(|&m| m == method) {
            self.by_method[at] = Some(correction);
        }
    }

    /// A calibration with no corrections yet, made against `skews`.
    pub fn empty(skews: [f64; 2]) -> Self {
        Self {
            by_method: [None; Method::ALL.len()],
            skews,
            rates: [f64::NAN; 4],
            spin_separated: false,
        }
    }
}
