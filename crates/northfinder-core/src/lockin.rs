//! The digital lock-in amplifier, as a fit of point measurements.
//!
//! Over the samples k of m whole revolutions a channel reads
//!
//! ```text
//! y_k = D + I·cos(α_k + δ) + Q·sin(α_k + δ) (+ E·τ_k) + noise_k
//! ```
//!
//! (α_k the sample's own encoder angle, δ the sensor's azimuth offset on the platform, τ_k the
//! sample's time from the first; the trend E only when a linear drift is fitted). Each sample is
//! a *point* measurement: it carries its own noise, and a gap in the record, a dropped row or a
//! noisy encoder costs only the information those samples would have carried. The lock-in
//! estimates (D, I, Q, E) from the normal equations
//!
//! ```text
//! Σ_k r_k·(y_k − x_kᵀ·θ) = 0,      θ = (D, I, Q, E),   x_k = (1, cos(α_k+δ), sin(α_k+δ), τ_k)
//! ```
//!
//! with instruments r_k (DESIGN.md §4):
//!
//! - [`Reference::Sine`]: r_k = x_k, the least-squares fit, at the Cramér–Rao bound on white
//!   noise. On whole revolutions of uniform samples it is the classic lock-in
//!   `I = (2/n)·Σ (y_k − D)·cos(α_k + δ)`.
//! - [`Reference::Square`], the paper's: r_k = (1, ρ_c,k, ρ_s,k, τ_k) with ρ the square waves
//!   sgn cos, sgn sin *averaged over the sample's own arc* [α_k − h_k, α_k + h_k] (h_k half the
//!   smaller of its two steps: the sampling step, never a gap), which removes the bias of the
//!   sample that straddles each switching angle. On whole revolutions of uniform samples it is the
//!   paper's `I = (π/2)·(1/n)·Σ (y_k − D)·ρ_c,k`; with any other sampling it still recovers a
//!   sinusoid exactly (the instruments meet the model through the matrix Σ r·xᵀ), and it keeps
//!   the square wave's character: its odd harmonics catch what the signal carries there, and its
//!   variance on white noise is π²/8 times the fit's (σ × π/(2√2)).
//!
//! D, fitted jointly, absorbs the gyro's large constant part, so that no imbalance of the
//! references over the kept samples can leak it into I and Q. With white noise of variance σ²
//! on each sample, `Cov(θ) = σ²·A⁻¹·B·A⁻ᵀ` with `A = Σ r·xᵀ`, `B = Σ r·rᵀ` ([`Lockin::noise`]).
//!
//! [`Lockin`] is the configuration (which reference, at which phase); [`Normal`] and
//! [`Values`] are the running sums it is applied to, as in quartiq idsp's `Lockin`: the normal
//! matrices depend on the encoder and the clock only, the values on the readings (linearly).

use core::f64::consts::FRAC_PI_2;

/// The lock-in's reference waveform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Reference {
    /// The paper's square waves sgn(cos α), sgn(sin α).
    Square,
    /// Sine and cosine references.
    Sine,
}

/// A lock-in configuration: the reference waveform and the channel's phase (the sensor's azimuth
/// offset δ on the platform, so that the reference runs on α + δ).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lockin {
    /// Reference waveform.
    pub reference: Reference,
    /// Phase δ added to the encoder angle, rad.
    pub phase: f64,
}

/// The number of terms of the model: D, I, Q and the trend E.
pub const TERMS: usize = 4;

/// One sample's regressors and instruments for one lock-in (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Basis {
    /// x = (1, cos(α+δ), sin(α+δ), τ).
    pub x: [f64; TERMS],
    /// r: x itself for the sine; (1, ρ_c, ρ_s, τ) for the square wave.
    pub r: [f64; TERMS],
}

/// The normal matrices of one lock-in over a set of samples: `A = Σ r·xᵀ` and `B = Σ r·rᵀ`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Normal {
    /// Σ r_i·x_j.
    pub a: [[f64; TERMS]; TERMS],
    /// Σ r_i·r_j.
    pub b: [[f64; TERMS]; TERMS],
    /// The number of samples.
    pub count: f64,
}

/// One channel's value sums over a set of samples: `Σ r_i·y`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Values {
    /// Σ r_i·y_k.
    pub ry: [f64; TERMS],
}

/// A demodulated channel: `y ≈ mean + in_phase·cos(α+δ) + quadrature·sin(α+δ)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Demodulated {
    /// In-phase part I (amplitude of cos).
    pub in_phase: f64,
    /// Quadrature part Q (amplitude of sin).
    pub quadrature: f64,
    /// The mean D over the samples (with a trend: the fitted line's mean over them).
    pub mean: f64,
}

impl Lockin {
    /// The basis of a sample at encoder angle `angle` whose arc reaches `half` to either side
    /// (rad, the square wave's averaging), at time `tau` from the run's first sample.
    #[inline(always)]
    pub fn basis(&self, angle: f64, half: f64, tau: f64) -> Basis {
        let (s, c) = libm::sincos(angle + self.phase);
        let x = [1.0, c, s, tau];
        let r = match self.reference {
            Reference::Sine => x,
            Reference::Square => {
                let (rc, rs) = square_average(angle - half, angle + half, self.phase);
                [1.0, rc, rs, tau]
            }
        };
        Basis { x, r }
    }

    /// (D, I, Q) from the sums, and the trend E when `trend` (a linear drift fitted: sine only,
    /// else the square wave's instruments would not make it a fit); None if the samples do not
    /// determine them.
    pub fn demodulate(&self, normal: &Normal, values: &Values, trend: bool) -> Option<Fitted> {
        let n = if trend { TERMS } else { TERMS - 1 };
        let inverse = invert(&normal.a, n)?;
        let theta: [f64; TERMS] =
            core::array::from_fn(|i| (0..n).map(|j| inverse[i][j] * values.ry[j]).sum::<f64>());
        // The fitted line's mean over the samples: D + E·τ̄.
        let mean_tau = normal.a[0][3] / normal.a[0][0];
        let mean = if trend {
            theta[0] + theta[3] * mean_tau
        } else {
            theta[0]
        };
        Some(Fitted {
            demodulated: Demodulated {
                in_phase: theta[1],
                quadrature: theta[2],
                mean,
            },
            inverse,
            terms: n,
        })
    }

    /// The standard deviations of I and Q when each sample carries independent noise of standard
    /// deviation `sigma`: `σ·√(A⁻¹·B·A⁻ᵀ)` on the diagonal.
    pub fn noise(&self, normal: &Normal, fitted: &Fitted, sigma: f64) -> (f64, f64) {
        let (inv, n) = (&fitted.inverse, fitted.terms);
        let variance = |i: usize| {
            let mut v = 0.0;
            for j in 0..n {
                for k in 0..n {
                    v += inv[i][j] * normal.b[j][k] * inv[i][k];
                }
            }
            v.max(0.0)
        };
        (
            sigma * libm::sqrt(variance(1)),
            sigma * libm::sqrt(variance(2)),
        )
    }
}

/// A channel's fit: the demodulated values and the inverse normal matrix they came from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fitted {
    /// D, I and Q.
    pub demodulated: Demodulated,
    /// A⁻¹ (its leading `terms`×`terms` block).
    pub inverse: [[f64; TERMS]; TERMS],
    /// 3, or 4 with the trend.
    pub terms: usize,
}

impl Normal {
    /// Adds a sample's basis.
    #[inline]
    pub fn add_basis(&mut self, basis: &Basis, trend: bool) {
        if trend {
            self.add_terms::<TERMS>(basis);
        } else {
            self.add_terms::<{ TERMS - 1 }>(basis);
        }
        self.count += 1.0;
    }

    /// [`Normal::add_basis`] over the first `N` terms (a fixed count, so that the compiler
    /// unrolls the products).
    #[inline(always)]
    fn add_terms<const N: usize>(&mut self, basis: &Basis) {
        for i in 0..N {
            for j in 0..N {
                self.a[i][j] += basis.r[i] * basis.x[j];
                self.b[i][j] += basis.r[i] * basis.r[j];
            }
        }
    }

    /// Adds another set of sums (e.g. a finished revolution) to these.
    pub fn add(&mut self, other: &Self) {
        for i in 0..TERMS {
            for j in 0..TERMS {
                self.a[i][j] += other.a[i][j];
                self.b[i][j] += other.b[i][j];
            }
        }
        self.count += other.count;
    }
}

impl Values {
    /// Adds a sample's reading `y` with its instruments.
    #[inline]
    pub fn add_reading(&mut self, basis: &Basis, y: f64) {
        for (s, r) in self.ry.iter_mut().zip(basis.r) {
            *s += r * y;
        }
    }

    /// Adds another set of sums to these.
    pub fn add(&mut self, other: &Self) {
        for (s, o) in self.ry.iter_mut().zip(other.ry) {
            *s += o;
        }
    }
}

/// sgn cos and sgn sin of α + δ in quadrant q (mod 4) of α + δ.
const SQUARE_COS: [f64; 4] = [1.0, -1.0, -1.0, 1.0];
const SQUARE_SIN: [f64; 4] = [1.0, 1.0, -1.0, -1.0];

/// The averages of sgn(cos(α+δ)) and sgn(sin(α+δ)) over [lo, hi] (lo < hi): the interval is cut
/// at every multiple of 90° of α+δ, on each part both signs are constant (in quadrant q mod 4,
/// sgn cos = +, −, −, + and sgn sin = +, +, −, −), and the parts' signed lengths are summed. A
/// piece inside one quadrant gives the quadrant's signs exactly.
fn square_average(lo: f64, hi: f64, phase: f64) -> (f64, f64) {
    let x_hi = hi + phase;
    let first = crate::angle::floor((lo + phase) * core::f64::consts::FRAC_2_PI);
    // The quadrant's index mod 4 (two's complement keeps it right for negative quadrants).
    let mut q = (first as i64 & 3) as usize;
    let mut k = first + 1.0;
    if k * FRAC_PI_2 >= x_hi {
        return (SQUARE_COS[q], SQUARE_SIN[q]);
    }
    let (mut c, mut s) = (0.0, 0.0);
    let mut u = lo;
    loop {
        let v = if k * FRAC_PI_2 < x_hi {
            k * FRAC_PI_2 - phase
        } else {
            hi
        };
        c += SQUARE_COS[q] * (v - u);
        s += SQUARE_SIN[q] * (v - u);
        if v >= hi {
            break;
        }
        u = v;
        k += 1.0;
        q = (q + 1) & 3;
    }
    let width = hi - lo;
    (c / width, s / width)
}

/// The inverse of the leading `n`×`n` block of `m` by Gauss–Jordan elimination with partial
/// pivoting; None if it is singular or not finite.
pub fn invert<const N: usize>(m: &[[f64; N]; N], n: usize) -> Option<[[f64; N]; N]> {
    invert_within(m, n, 0.0)
}

/// [`invert`], None also when a pivot is at most `tolerance` times the block's largest entry
/// (for matrices whose entries share one scale, where that means singular to round-off).
pub fn invert_within<const N: usize>(
    m: &[[f64; N]; N],
    n: usize,
    tolerance: f64,
) -> Option<[[f64; N]; N]> {
    let scale = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .map(|(i, j)| libm::fabs(m[i][j]))
        .fold(0.0, f64::max);
    let mut a = *m;
    let mut inv = [[0.0; N]; N];
    for (i, row) in inv.iter_mut().enumerate().take(n) {
        row[i] = 1.0;
    }
    for col in 0..n {
        let mut pivot = col;
        for row in col + 1..n {
            if libm::fabs(a[row][col]) > libm::fabs(a[pivot][col]) {
                pivot = row;
            }
        }
        if libm::fabs(a[pivot][col]) <= tolerance * scale || !a[pivot][col].is_finite() {
            return None;
        }
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for j in 0..n {
            a[col][j] /= d;
            inv[col][j] /= d;
        }
        for r in 0..n {
            if r != col {
                let f = a[r][col];
                for j in 0..n {
                    a[r][j] -= f * a[col][j];
                    inv[r][j] -= f * inv[col][j];
                }
            }
        }
    }
    Some(inv)
}

/// A least-squares fit of `y ≈ θᵀ·x` with N basis functions, summed sample by sample:
/// `A = Σ x·xᵀ`, `b = Σ x·y`, `Σ y²` and the count.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeastSquares<const N: usize> {
    /// Σ x_i·x_j.
    pub a: [[f64; N]; N],
    /// Σ x_i·y.
    pub b: [f64; N],
    /// Σ y².
    pub squares: f64,
    /// The number of samples.
    pub count: f64,
}

impl<const N: usize> Default for LeastSquares<N> {
    fn default() -> Self {
        Self {
            a: [[0.0; N]; N],
            b: [0.0; N],
            squares: 0.0,
            count: 0.0,
        }
    }
}

/// A solved [`LeastSquares`]: θ, `A⁻¹`, and the residuals' variance `RSS/(n − N)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solved<const N: usize> {
    /// θ.
    pub theta: [f64; N],
    /// A⁻¹: θ's covariance over the residual variance.
    pub inverse: [[f64; N]; N],
    /// `RSS/(n − N)` (0 when n ≤ N).
    pub variance: f64,
}

impl<const N: usize> LeastSquares<N> {
    /// Adds a sample.
    #[inline]
    pub fn add(&mut self, x: &[f64; N], y: f64) {
        for i in 0..N {
            for j in i..N {
                self.a[i][j] += x[i] * x[j];
            }
            self.b[i] += x[i] * y;
        }
        self.squares += y * y;
        self.count += 1.0;
    }

    /// Adds another set of sums to these.
    pub fn merge(&mut self, other: &Self) {
        for i in 0..N {
            for j in i..N {
                self.a[i][j] += other.a[i][j];
            }
            self.b[i] += other.b[i];
        }
        self.squares += other.squares;
        self.count += other.count;
    }

    /// The fit; None if the samples do not determine it.
    pub fn solve(&self) -> Option<Solved<N>> {
        let mut a = self.a;
        for i in 1..N {
            let (upper, lower) = a.split_at_mut(i);
            for (j, row) in upper.iter().enumerate() {
                lower[0][j] = row[i];
            }
        }
        let inverse = invert(&a, N)?;
        let theta: [f64; N] =
            core::array::from_fn(|i| (0..N).map(|j| inverse[i][j] * self.b[j]).sum::<f64>());
        let rss = self.squares - (0..N).map(|i| theta[i] * self.b[i]).sum::<f64>();
        let dof = self.count - N as f64;
        Some(Solved {
            theta,
            inverse,
            variance: if dof > 0.0 { rss.max(0.0) / dof } else { 0.0 },
        })
    }
}
