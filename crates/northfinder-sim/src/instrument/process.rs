//! The random processes of an inertial-sensor data sheet, in SI, sampled on a uniform grid.
//!
//! A record is a sequence of rate samples `y_k`, `k = 0, 1, …`, taken every `dt` seconds. Each
//! process here is one error term of such a record, described by the coefficient a data sheet
//! quotes, converted to SI (rad/s for a gyro, m/s² for an accelerometer; "unit" below):
//!
//! | process | coefficient | Allan deviation σ(τ) |
//! |---|---|---|
//! | [`WhiteNoise`] (angle / velocity random walk) | N, unit·√s | N/√τ |
//! | [`BiasInstability`] (flicker floor) | floor, unit | ≈ floor over [τ_min, τ_max] |
//! | [`RandomWalk`] (rate random walk) | K, unit/√s | K·√(τ/3) |
//! | [`GaussMarkov`] (exponentially correlated) | σ, unit; τ_c, s | [`gauss_markov_allan`] |
//!
//! # Allan variance convention
//!
//! Throughout, the Allan variance is the one of IEEE Std 952-1997 (Annex C) and IEEE Std
//! 1554-2005, from rate ("frequency") data: with `ȳ_j(τ)` the mean rate over the j-th interval of
//! length τ, `σ²(τ) = ½·E[(ȳ_{j+1}(τ) − ȳ_j(τ))²]`. The closed forms `analytic_allan` are those
//! of the continuous-time process (the limit dt → 0); the `sampled_allan` forms are exact for the
//! discrete sequence this module generates, at τ = m·dt, as estimated by
//! [`crate::study::allan::overlapping`]. They coincide for white noise, and agree once dt is small
//! against τ and against the correlation times (the sampled random walk's Allan variance exceeds
//! K²τ/3 by the factor 1 + 1/(2m²)); [`BiasInstabilityState`] is fitted to its sampled form.
//!
//! # Configurations and states
//!
//! A configuration (`WhiteNoise`, `RandomWalk`, `GaussMarkov`, `BiasInstability`) is a `Copy`
//! struct holding the data-sheet coefficient in SI. White noise has no state and samples directly;
//! each other process has a state type (`RandomWalkState`, `GaussMarkovState`,
//! `BiasInstabilityState`) built for one step `dt`, whose `step` returns the value at the current
//! sample and then advances to the next one.
//!
//! # Random numbers
//!
//! Every draw is a standard normal `w ~ N(0, 1)` from [`rand_distr::StandardNormal`]. The number
//! of draws is fixed by the configuration, so a seed gives the same sequence on every machine:
//!
//! - [`WhiteNoise::sample`]: one draw;
//! - [`RandomWalkState::new`]: none; [`RandomWalkState::step`]: one;
//! - [`GaussMarkovState::new`]: one; [`GaussMarkovState::step`]: one (none when τ_c = ∞);
//! - [`BiasInstabilityState::new`] and [`BiasInstabilityState::step`]: one per component (see
//!   [`BiasInstability::component_count`]), in increasing order of correlation time.
//!
//! **A process whose coefficient is zero returns 0.0 and consumes no random numbers**, so that
//! switching an error term off costs nothing; the streams of the other terms then shift.

use std::f64::consts::LN_2;

use rand::Rng;
use rand_distr::{Distribution, StandardNormal};

fn normal<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    StandardNormal.sample(rng)
}

fn check_step(dt: f64) {
    assert!(
        dt > 0.0 && dt.is_finite(),
        "the step must be positive and finite, got {dt}"
    );
}

/// White rate noise: the angle random walk of a gyro (velocity random walk of an
/// accelerometer), Allan deviation `σ(τ) = N/√τ`.
///
/// `density` is N in unit·√s, e.g. rad/s·√s = rad/√s (a data sheet's °/√h is `(π/180)/60`
/// rad/√s). In the notation of IEEE Std 952-1997, Annex C, where the Allan variance is
/// `σ²(τ) = 4∫₀^∞ S(f)·sin⁴(πfτ)/(πfτ)² df`, the rate PSD is `S(f) = N²`.
///
/// A sample is the mean of the rate over its interval dt, so the samples are independent,
/// `y_k = (N/√dt)·w_k`, and the sampled Allan deviation is exactly `N/√(m·dt)` at every m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WhiteNoise {
    /// N, unit·√s.
    pub density: f64,
}

impl WhiteNoise {
    /// White noise of density N (unit·√s).
    pub fn new(density: f64) -> Self {
        Self { density }
    }

    /// The standard deviation of one sample over an interval dt: `σ = N/√dt`.
    pub fn sigma(&self, dt: f64) -> f64 {
        self.density / dt.sqrt()
    }

    /// One sample `(N/√dt)·w`; 0.0, drawing nothing, when N = 0.
    pub fn sample<R: Rng + ?Sized>(&self, dt: f64, rng: &mut R) -> f64 {
        if self.density == 0.0 {
            0.0
        } else {
            self.sigma(dt) * normal(rng)
        }
    }

    /// The Allan deviation `N/√τ`.
    pub fn analytic_allan(&self, tau: f64) -> f64 {
        self.density / tau.sqrt()
    }

    /// The Allan deviation of the sampled sequence at τ = m·dt: `N/√(m·dt)` (exact).
    pub fn sampled_allan(&self, dt: f64, m: usize) -> f64 {
        self.analytic_allan(m as f64 * dt)
    }
}

/// Rate random walk: the rate itself is a random walk, Allan deviation `σ(τ) = K·√(τ/3)`.
///
/// `coefficient` is K in unit/√s, e.g. rad/s/√s (a data sheet's °/h/√h is `(π/180)/3600/60`
/// rad/s^1.5); in the notation of [`WhiteNoise`], the rate PSD is `S(f) = (K/2π)²/f²`
/// (IEEE Std 952-1997, Annex C).
///
/// Sampled at points: `x_0 = 0`, `x_{k+1} = x_k + K·√dt·w_k`. The Allan variance of that
/// sequence at τ = m·dt is exactly `K²·dt·(2m² + 1)/(6m)`, which tends to `K²τ/3` for m ≫ 1
/// (relative excess `1/(2m²)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomWalk {
    /// K, unit/√s.
    pub coefficient: f64,
}

impl RandomWalk {
    /// A rate random walk of coefficient K (unit/√s).
    pub fn new(coefficient: f64) -> Self {
        Self { coefficient }
    }

    /// The Allan deviation `K·√(τ/3)`.
    pub fn analytic_allan(&self, tau: f64) -> f64 {
        self.coefficient.abs() * (tau / 3.0).sqrt()
    }

    /// The Allan deviation of the sampled walk at τ = m·dt: `K·√(dt·(2m² + 1)/(6m))` (exact).
    pub fn sampled_allan(&self, dt: f64, m: usize) -> f64 {
        let m = m as f64;
        self.coefficient.abs() * (dt * (2.0 * m * m + 1.0) / (6.0 * m)).sqrt()
    }
}

/// The running state of a [`RandomWalk`] sampled every dt.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomWalkState {
    config: RandomWalk,
    increment: f64,
    value: f64,
}

impl RandomWalkState {
    /// The walk at `x_0 = 0`, stepping every `dt` s (draws nothing).
    ///
    /// # Panics
    /// If dt is not positive and finite.
    pub fn new(config: RandomWalk, dt: f64) -> Self {
        check_step(dt);
        Self {
            config,
            increment: config.coefficient * dt.sqrt(),
            value: 0.0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> RandomWalk {
        self.config
    }

    /// The value at the current sample, `x_k`.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Returns `x_k`, then advances: `x_{k+1} = x_k + K·√dt·w_k` (one draw; none when K = 0).
    pub fn step<R: Rng + ?Sized>(&mut self, rng: &mut R) -> f64 {
        let value = self.value;
        if self.increment != 0.0 {
            self.value += self.increment * normal(rng);
        }
        value
    }
}

/// A first-order Gauss–Markov process: stationary, variance σ², autocorrelation
/// `R(t) = σ²·exp(−|t|/τ_c)`.
///
/// Sampled at points: `x_{k+1} = φ·x_k + σ·√(1 − φ²)·w_k` with `φ = exp(−dt/τ_c)`, started from
/// its stationary distribution, `x_0 = σ·w`; then every sample has variance σ² and
/// `E[x_k x_{k+j}] = σ² φ^j = σ² exp(−j·dt/τ_c)` exactly, for every dt.
///
/// `tau` = ∞ is allowed: φ = 1, a random constant drawn once (a turn-on bias).
/// Its Allan deviation is [`gauss_markov_allan`]; that of the sampled sequence is
/// [`sampled_gauss_markov_allan`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussMarkov {
    /// σ, unit: the stationary standard deviation.
    pub sigma: f64,
    /// τ_c, s: the correlation time, positive, possibly infinite.
    pub tau: f64,
}

impl GaussMarkov {
    /// A process of standard deviation σ and correlation time τ_c.
    pub fn new(sigma: f64, tau: f64) -> Self {
        Self { sigma, tau }
    }

    /// The Allan deviation of the continuous process, [`gauss_markov_allan`].
    pub fn analytic_allan(&self, tau: f64) -> f64 {
        gauss_markov_allan(self.sigma, self.tau, tau)
    }

    /// The Allan deviation of the sampled sequence at τ = m·dt,
    /// [`sampled_gauss_markov_allan`].
    pub fn sampled_allan(&self, dt: f64, m: usize) -> f64 {
        sampled_gauss_markov_allan(self.sigma, self.tau, dt, m)
    }
}

/// The running state of a [`GaussMarkov`] process sampled every dt.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussMarkovState {
    config: GaussMarkov,
    phi: f64,
    drive: f64,
    value: f64,
}

impl GaussMarkovState {
    /// The process at a sample of its stationary distribution, `x_0 = σ·w` (one draw; none when
    /// σ = 0), stepping every `dt` s.
    ///
    /// # Panics
    /// If dt is not positive and finite, τ_c is not positive (∞ is fine) or σ is negative.
    pub fn new<R: Rng + ?Sized>(config: GaussMarkov, dt: f64, rng: &mut R) -> Self {
        check_step(dt);
        assert!(
            config.tau > 0.0,
            "the correlation time must be positive, got {}",
            config.tau
        );
        assert!(
            config.sigma >= 0.0,
            "σ must be non-negative, got {}",
            config.sigma
        );
        if config.sigma == 0.0 {
            return Self {
                config,
                phi: (-dt / config.tau).exp(),
                drive: 0.0,
                value: 0.0,
            };
        }
        Self {
            config,
            phi: (-dt / config.tau).exp(),
            // √(1 − φ²) = √(1 − exp(−2dt/τ_c)), without cancellation when dt ≪ τ_c.
            drive: config.sigma * (-(-2.0 * dt / config.tau).exp_m1()).sqrt(),
            value: config.sigma * normal(rng),
        }
    }

    /// The configuration.
    pub fn config(&self) -> GaussMarkov {
        self.config
    }

    /// φ = exp(−dt/τ_c).
    pub fn phi(&self) -> f64 {
        self.phi
    }

    /// The value at the current sample, `x_k`.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// Returns `x_k`, then advances: `x_{k+1} = φ·x_k + σ·√(1 − φ²)·w_k` (one draw; none when
    /// σ = 0 or τ_c = ∞).
    pub fn step<R: Rng + ?Sized>(&mut self, rng: &mut R) -> f64 {
        let value = self.value;
        if self.drive != 0.0 {
            self.value = self.phi * self.value + self.drive * normal(rng);
        }
        value
    }
}

/// The Allan variance of a unit-variance continuous Gauss–Markov process, u = τ/τ_c:
/// `(2/u)·[1 − (3 − 4e^{−u} + e^{−2u})/(2u)]`.
///
/// For u < 0.5 its Taylor series `Σ_{n≥3} (−1)^{n+1}(2ⁿ − 4)uⁿ⁻²/n!` (= 2u/3 − u²/2 + …), free of
/// the cancellation of the closed form; above, the closed form with `1 − e^{−u}` from `expm1`.
fn gm_avar_unit(tau_c: f64, tau: f64) -> f64 {
    let u = tau / tau_c;
    if u.is_nan() || u <= 0.0 {
        return 0.0;
    }
    if u < 0.5 {
        let (mut sum, mut power, mut factorial, mut two_n) = (0.0, u, 6.0, 8.0);
        for n in 3..40 {
            let sign = if n % 2 == 0 { -1.0 } else { 1.0 };
            let term = sign * (two_n - 4.0) * power / factorial;
            sum += term;
            if term.abs() <= 1e-17 * sum.abs() {
                break;
            }
            power *= u;
            factorial *= (n + 1) as f64;
            two_n *= 2.0;
        }
        sum
    } else {
        // 3 − 4e^{−u} + e^{−2u} = 2a + a² with a = 1 − e^{−u}.
        let a = -(-u).exp_m1();
        2.0 / u * (1.0 - (2.0 * a + a * a) / (2.0 * u))
    }
}

/// The Allan variance of a unit-variance Gauss–Markov sequence sampled at points every dt, at
/// τ = m·dt (see [`sampled_gauss_markov_allan`]).
fn sampled_gm_avar_unit(tau_c: f64, dt: f64, m: usize) -> f64 {
    let h = dt / tau_c;
    if m == 0 || h.is_nan() || h <= 0.0 {
        return 0.0;
    }
    let m = m as f64;
    let phi = (-h).exp();
    let e = -(-h).exp_m1(); // 1 − φ
    let a = -(-m * h).exp_m1(); // 1 − φ^m
    let b = m * (1.0 + phi) / e - phi * a * (2.0 + a) / (e * e);
    (b / (m * m)).max(0.0)
}

/// The Allan deviation of a continuous first-order Gauss–Markov process of standard deviation
/// σ and correlation time τ_c, at averaging time τ:
///
/// `σ_A²(τ) = (2σ²τ_c/τ)·[1 − (τ_c/(2τ))·(3 − 4e^{−τ/τ_c} + e^{−2τ/τ_c})]`
///
/// (IEEE Std 952-1997, Annex C, exponentially correlated noise, there written with
/// `q_c² = 2σ²/τ_c`: `σ²(τ) = (q_c τ_c)²/τ·[…]`; also El-Sheimy, Hou & Niu, IEEE Trans.
/// Instrum. Meas. 57(1), 2008). Derivation: the integral of x over a window of length T has
/// variance `V(T) = ∫∫_{[0,T]²} R(t − s) ds dt = 2σ²τ_c[T − τ_c(1 − e^{−T/τ_c})]`; two adjacent
/// windows of length τ differ by a quantity of variance `4V(τ) − V(2τ)`, so
/// `σ_A²(τ) = (4V(τ) − V(2τ))/(2τ²)`, which expands to the form above.
///
/// Limits: `≈ 2σ²τ/(3τ_c)` (a rate random walk, K² = 2σ²/τ_c) for τ ≪ τ_c;
/// `≈ 2σ²τ_c/τ` (white, N² = 2σ²τ_c) for τ ≫ τ_c; the maximum, 0.6174·σ, at τ ≈ 1.893·τ_c.
/// σ = 0, τ_c = ∞ or τ ≤ 0 give 0.
pub fn gauss_markov_allan(sigma: f64, tau_c: f64, tau: f64) -> f64 {
    sigma.abs() * gm_avar_unit(tau_c, tau).sqrt()
}

/// The Allan deviation, at τ = m·dt, of the point samples `x_k` of a [`GaussMarkov`] process
/// (as [`GaussMarkovState`] generates them), exactly:
///
/// `σ_A²(m) = (σ²/m²)·[m(1 + φ)/(1 − φ) − φ(1 − φᵐ)(3 − φᵐ)/(1 − φ)²]`, φ = exp(−dt/τ_c).
///
/// Derivation: with `S_j = Σ_{i=j}^{j+m−1} x_i`, `σ_A² = E[(S_m − S_0)²]/(2m²)`,
/// `Var S = σ²[m(1+φ)/(1−φ) − 2φ(1−φᵐ)/(1−φ)²]` and `Cov(S_0, S_m) = σ²φ(1−φᵐ)²/(1−φ)²`.
/// It tends to [`gauss_markov_allan`] as dt → 0 at fixed τ. (For τ ≪ τ_c the bracket loses
/// about `2·log10(τ_c/τ)` digits to cancellation, an absolute error near `2ε·σ²·τ_c/τ`, far
/// below anything measurable.)
pub fn sampled_gauss_markov_allan(sigma: f64, tau_c: f64, dt: f64, m: usize) -> f64 {
    sigma.abs() * sampled_gm_avar_unit(tau_c, dt, m).sqrt()
}

/// `floor / B = √(2 ln 2 / π) ≈ 0.6643`: the flat Allan deviation of flicker rate noise of IEEE
/// coefficient B (IEEE Std 952-1997, Annex C: in the notation of [`WhiteNoise`], rate PSD
/// `S(f) = (B²/2π)/f` up to a cut-off, Allan variance plateau `2B² ln 2/π`, from
/// `∫₀^∞ sin⁴x/x³ dx = ln 2`).
pub const FLOOR_PER_COEFFICIENT: f64 = 0.664_282_470_267_960_1;

/// Bias instability: flicker rate noise, whose Allan deviation is flat, equal to `floor`, over
/// the averaging times [`tau_min`, `tau_max`] (s).
///
/// `floor` is the number a data sheet quotes as "bias instability" — the minimum of the
/// Allan-deviation curve, unit (e.g. rad/s; a data sheet's °/h is `(π/180)/3600` rad/s). We take
/// that number as the floor itself, not as the IEEE coefficient B of the PSD `(B²/2π)/f`, whose
/// plateau is `floor = B·√(2 ln 2/π) ≈ 0.664·B` ([`FLOOR_PER_COEFFICIENT`],
/// [`BiasInstability::from_coefficient`]).
///
/// # Model
///
/// True flicker noise has no finite-state generator; we synthesise it, over the band, as a sum of
/// independent first-order Gauss–Markov processes (the classic sum of Lorentzians):
///
/// - correlation times `τ_i` log-spaced at [`Self::PER_DECADE`] = 2 per decade (half a decade
///   apart) from `tau_min/10` to `tau_max·√10`, one decade below the band and half a decade above
///   (a GM's Allan deviation peaks at τ ≈ 1.89 τ_i, and the components beyond the band carry its
///   edges); 10 components for the default band 1…1000 s;
/// - variances `σ_i² = w_i·floor²`, the weights fitted by non-negative least squares of the
///   relative error of the Allan variance, `Σ_j (Σ_i w_i a_i(τ_j) − 1)²`, over 20 log-spaced τ_j
///   per decade spanning the band, where `a_i(τ)` is the closed-form Allan variance of a
///   unit-variance GM of correlation time τ_i; solved by a fixed number (3000) of multiplicative
///   updates `w ← w ⊙ Aᵀ1 / (AᵀA w)` (Lee & Seung), which keep the weights positive, from equal
///   weights (with which the sum would already be flat in the interior to a ripple of ±2%, but
///   not at the edges).
///
/// [`Self::components`] fits the continuous-time curve ([`Self::analytic_allan`]; flat to within
/// 0.1% over bands of 0 to 5 decades). [`BiasInstabilityState`] fits instead the exact Allan
/// variance of the sampled sequence it generates ([`Self::sampled_components`],
/// [`sampled_gauss_markov_allan`] at τ = m·dt for the integer m in the band), so that a simulated
/// record is flat to within 0.1% at every τ = m·dt in the band when dt ≤ τ_min/10, and within
/// 1.2% however coarse dt (if dt > τ_min the band starts at m = 1). Both fits are deterministic
/// and cost well under a millisecond; the unit tests hold them to ±5%.
///
/// Outside the band the curve falls off: as `≈ 1/√τ` below (white) and `≈ √τ`, then `1/√τ`
/// above.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BiasInstability {
    /// The flat Allan deviation, unit.
    pub floor: f64,
    /// The shortest averaging time of the flat band, s.
    pub tau_min: f64,
    /// The longest averaging time of the flat band, s.
    pub tau_max: f64,
}

impl BiasInstability {
    /// The default band's shortest averaging time, s.
    pub const DEFAULT_TAU_MIN: f64 = 1.0;
    /// The default band's longest averaging time, s.
    pub const DEFAULT_TAU_MAX: f64 = 1000.0;
    /// Gauss–Markov components per decade of correlation time.
    pub const PER_DECADE: usize = 2;
    /// Decades of components below `tau_min`.
    const BELOW: f64 = 1.0;
    /// Decades of components above `tau_max`.
    const ABOVE: f64 = 0.5;
    /// Fit points per decade of averaging time.
    const GRID_PER_DECADE: f64 = 20.0;
    /// Multiplicative-update iterations of the fit.
    const ITERATIONS: usize = 3000;

    /// A floor flat over the default band, 1…1000 s.
    pub fn new(floor: f64) -> Self {
        Self {
            floor,
            tau_min: Self::DEFAULT_TAU_MIN,
            tau_max: Self::DEFAULT_TAU_MAX,
        }
    }

    /// A floor from the IEEE coefficient B: `floor = B·√(2 ln 2/π)`.
    pub fn from_coefficient(b: f64, tau_min: f64, tau_max: f64) -> Self {
        Self {
            floor: b * FLOOR_PER_COEFFICIENT,
            tau_min,
            tau_max,
        }
    }

    /// The IEEE coefficient B = floor/√(2 ln 2/π).
    pub fn coefficient(&self) -> f64 {
        self.floor / (2.0 * LN_2 / std::f64::consts::PI).sqrt()
    }

    fn check(&self) {
        assert!(
            self.floor >= 0.0 && self.floor.is_finite(),
            "the bias-instability floor must be non-negative and finite, got {}",
            self.floor
        );
        assert!(
            self.tau_min > 0.0 && self.tau_min <= self.tau_max && self.tau_max.is_finite(),
            "the bias-instability band must satisfy 0 < tau_min ≤ tau_max < ∞, got {}…{}",
            self.tau_min,
            self.tau_max
        );
    }

    /// The number of Gauss–Markov components: `⌈2·(log10(τ_max/τ_min) + 1.5)⌉ + 1` (10 for
    /// 1…1000 s); 0 when the floor is 0.
    pub fn component_count(&self) -> usize {
        if self.floor == 0.0 {
            0
        } else {
            self.correlation_times().len()
        }
    }

    /// The components' correlation times, increasing.
    fn correlation_times(&self) -> Vec<f64> {
        self.check();
        let lo = self.tau_min * 10f64.powf(-Self::BELOW);
        let hi = self.tau_max * 10f64.powf(Self::ABOVE);
        let decades = (hi / lo).log10();
        let intervals = (Self::PER_DECADE as f64 * decades - 1e-9).ceil().max(1.0) as usize;
        (0..=intervals)
            .map(|i| lo * (hi / lo).powf(i as f64 / intervals as f64))
            .collect()
    }

    /// Non-negative least-squares weights: `rows` fit points, `a(j, τ_i)` the unit-variance
    /// Allan variance of component i at point j, target 1 everywhere.
    fn fit(times: &[f64], rows: usize, a: impl Fn(usize, f64) -> f64) -> Vec<f64> {
        let k = times.len();
        let matrix: Vec<Vec<f64>> = (0..rows)
            .map(|j| times.iter().map(|&t| a(j, t)).collect())
            .collect();
        let mut atb = vec![0.0; k];
        let mut ata = vec![vec![0.0; k]; k];
        for row in &matrix {
            for ((b, normal), &ri) in atb.iter_mut().zip(&mut ata).zip(row) {
                *b += ri;
                for (n, &rl) in normal.iter_mut().zip(row) {
                    *n += ri * rl;
                }
            }
        }
        // Equal weights, scaled to a mean Allan variance of 1 over the fit points.
        let mean: f64 = matrix.iter().map(|r| r.iter().sum::<f64>()).sum::<f64>() / rows as f64;
        let mut w = vec![if mean > 0.0 { 1.0 / mean } else { 1.0 }; k];
        for _ in 0..Self::ITERATIONS {
            let next: Vec<f64> = ata
                .iter()
                .zip(&atb)
                .zip(&w)
                .map(|((normal, &b), &wi)| {
                    let model: f64 = normal.iter().zip(&w).map(|(n, wl)| n * wl).sum();
                    if model > 0.0 {
                        wi * b / model
                    } else {
                        0.0
                    }
                })
                .collect();
            w = next;
        }
        w
    }

    fn scaled(&self, times: &[f64], weights: &[f64]) -> Vec<GaussMarkov> {
        times
            .iter()
            .zip(weights)
            .map(|(&tau, &w)| GaussMarkov::new(self.floor * w.sqrt(), tau))
            .collect()
    }

    /// The Gauss–Markov components fitted to the continuous-time curve (empty when the floor is
    /// 0), increasing in correlation time.
    ///
    /// # Panics
    /// If the floor is negative or not finite, or not `0 < tau_min ≤ tau_max < ∞`.
    pub fn components(&self) -> Vec<GaussMarkov> {
        if self.floor == 0.0 {
            self.check();
            return Vec::new();
        }
        let times = self.correlation_times();
        let ratio = self.tau_max / self.tau_min;
        let points = (Self::GRID_PER_DECADE * ratio.log10()).ceil().max(0.0) as usize;
        let grid: Vec<f64> = (0..=points)
            .map(|j| {
                let f = if points == 0 {
                    0.0
                } else {
                    j as f64 / points as f64
                };
                self.tau_min * ratio.powf(f)
            })
            .collect();
        let weights = Self::fit(&times, grid.len(), |j, t| gm_avar_unit(t, grid[j]));
        self.scaled(&times, &weights)
    }

    /// The averaging factors m (τ = m·dt) the sampled fit uses: about 20 per decade, the
    /// integers spanning `[max(1, τ_min/dt), max(1, τ_max/dt)]`; the single integer nearest to
    /// the band's geometric centre when none lies in it.
    fn factors(&self, dt: f64) -> Vec<usize> {
        // Tolerate τ/dt a rounding error away from an integer.
        let lo = (self.tau_min / dt * (1.0 - 1e-9)).ceil().max(1.0);
        let hi = (self.tau_max / dt * (1.0 + 1e-9)).floor().max(1.0);
        if hi < lo {
            let centre = ((self.tau_min * self.tau_max).sqrt() / dt).round().max(1.0);
            return vec![centre as usize];
        }
        let points = (Self::GRID_PER_DECADE * (hi / lo).log10()).ceil().max(0.0) as usize;
        let mut factors: Vec<usize> = (0..=points)
            .map(|j| {
                let f = if points == 0 {
                    0.0
                } else {
                    j as f64 / points as f64
                };
                (lo * (hi / lo).powf(f)).round() as usize
            })
            .collect();
        factors.dedup();
        factors
    }

    /// The Gauss–Markov components fitted to the exact Allan variance of the sequence sampled
    /// at points every `dt` (what [`BiasInstabilityState::new`] uses); empty when the floor is 0.
    ///
    /// # Panics
    /// As [`Self::components`], and if dt is not positive and finite.
    pub fn sampled_components(&self, dt: f64) -> Vec<GaussMarkov> {
        check_step(dt);
        if self.floor == 0.0 {
            self.check();
            return Vec::new();
        }
        let times = self.correlation_times();
        let factors = self.factors(dt);
        let weights = Self::fit(&times, factors.len(), |j, t| {
            sampled_gm_avar_unit(t, dt, factors[j])
        });
        self.scaled(&times, &weights)
    }

    /// The Allan deviation of the continuous-time model (the sum of [`Self::components`]) at
    /// averaging time τ: `√(Σ_i σ_i²·a_i(τ))` with the closed form of [`gauss_markov_allan`].
    /// Within 0.1% of `floor` over the band.
    ///
    /// Fits the components on every call (a fraction of a millisecond); for a whole curve, call
    /// [`Self::components`] once and [`sum_allan`].
    pub fn analytic_allan(&self, tau: f64) -> f64 {
        sum_allan(&self.components(), tau)
    }

    /// The Allan deviation at τ = m·dt of the sequence [`BiasInstabilityState`] generates with
    /// step dt (exact; refits on every call, as [`Self::analytic_allan`]).
    pub fn sampled_allan(&self, dt: f64, m: usize) -> f64 {
        sum_sampled_allan(&self.sampled_components(dt), dt, m)
    }
}

/// The Allan deviation at τ of a sum of independent continuous Gauss–Markov processes:
/// `√(Σ_i σ_i²(τ))`.
pub fn sum_allan(components: &[GaussMarkov], tau: f64) -> f64 {
    components
        .iter()
        .map(|c| c.sigma * c.sigma * gm_avar_unit(c.tau, tau))
        .sum::<f64>()
        .sqrt()
}

/// The Allan deviation at τ = m·dt of a sum of independent Gauss–Markov sequences sampled at
/// points every dt.
pub fn sum_sampled_allan(components: &[GaussMarkov], dt: f64, m: usize) -> f64 {
    components
        .iter()
        .map(|c| c.sigma * c.sigma * sampled_gm_avar_unit(c.tau, dt, m))
        .sum::<f64>()
        .sqrt()
}

/// The running state of a [`BiasInstability`] process sampled every dt: its Gauss–Markov
/// components, fitted for that dt ([`BiasInstability::sampled_components`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BiasInstabilityState {
    config: BiasInstability,
    dt: f64,
    components: Vec<GaussMarkovState>,
}

impl BiasInstabilityState {
    /// Fits the components for step `dt` and draws each one's stationary initial value (one
    /// draw per component, in increasing correlation time; none when the floor is 0).
    ///
    /// # Panics
    /// As [`BiasInstability::sampled_components`].
    pub fn new<R: Rng + ?Sized>(config: BiasInstability, dt: f64, rng: &mut R) -> Self {
        let components = config
            .sampled_components(dt)
            .into_iter()
            .map(|c| GaussMarkovState::new(c, dt, rng))
            .collect();
        Self {
            config,
            dt,
            components,
        }
    }

    /// The configuration.
    pub fn config(&self) -> BiasInstability {
        self.config
    }

    /// The step, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// The components' states.
    pub fn components(&self) -> &[GaussMarkovState] {
        &self.components
    }

    /// The value at the current sample: the sum of the components' values.
    pub fn value(&self) -> f64 {
        self.components.iter().map(GaussMarkovState::value).sum()
    }

    /// Returns the current value (the sum of the components'), then advances every component
    /// (one draw each; none when the floor is 0).
    pub fn step<R: Rng + ?Sized>(&mut self, rng: &mut R) -> f64 {
        self.components.iter_mut().map(|c| c.step(rng)).sum()
    }

    /// The exact Allan deviation of the generated sequence at τ = m·dt.
    pub fn sampled_allan(&self, m: usize) -> f64 {
        let configs: Vec<GaussMarkov> = self.components.iter().map(|c| c.config()).collect();
        sum_sampled_allan(&configs, self.dt, m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The Allan variance of a unit-variance point-sampled GM by the direct double sum
    /// `(1/2m²) Σ_k a_k φ^|k|`, a_k the autocorrelation of the (−1…−1, +1…+1) kernel.
    fn direct_sampled(tau_c: f64, dt: f64, m: usize) -> f64 {
        let phi = (-dt / tau_c).exp();
        let mf = m as f64;
        let mut sum = 2.0 * mf;
        for k in 1..2 * m {
            let kf = k as f64;
            let a = if k <= m {
                2.0 * mf - 3.0 * kf
            } else {
                -(2.0 * mf - kf)
            };
            sum += 2.0 * a * phi.powi(k as i32);
        }
        sum / (2.0 * mf * mf)
    }

    /// The continuous GM Allan variance by `(4V(τ) − V(2τ))/(2τ²)`,
    /// `V(T) = 2σ²τ_c[T − τ_c(1 − e^{−T/τ_c})]`.
    fn via_integral(tau_c: f64, tau: f64) -> f64 {
        let v = |t: f64| 2.0 * tau_c * (t - tau_c * (1.0 - (-t / tau_c).exp()));
        (4.0 * v(tau) - v(2.0 * tau)) / (2.0 * tau * tau)
    }

    #[test]
    fn floor_per_coefficient() {
        let exact = (2.0 * LN_2 / std::f64::consts::PI).sqrt();
        assert!((FLOOR_PER_COEFFICIENT - exact).abs() < 1e-16);
        let b = BiasInstability::from_coefficient(2.0, 1.0, 10.0);
        assert!((b.coefficient() - 2.0).abs() < 1e-15);
    }

    #[test]
    fn gauss_markov_closed_form() {
        // Series and closed form agree across the switch at u = 0.5, and both agree with the
        // independent integral form where it is well conditioned.
        for u in [0.05, 0.2, 0.4999, 0.5, 0.5001, 1.0, 1.893, 5.0, 50.0] {
            let f = gm_avar_unit(1.0, u);
            let g = via_integral(1.0, u);
            assert!((f - g).abs() < 1e-9 * g, "u={u}: {f} vs {g}");
        }
        // Small u: 2u/3 − u²/2 + 7u³/30 − u⁴/12, the next term 31u⁵/1260 (< 4e-10 relative).
        for u in [1e-8, 1e-4, 1e-2] {
            let f = gm_avar_unit(1.0, u);
            let s = 2.0 * u / 3.0 - u * u / 2.0 + 7.0 * u.powi(3) / 30.0 - u.powi(4) / 12.0;
            assert!((f - s).abs() < 1e-9 * s, "u={u}: {f} vs {s}");
        }
        // Large u: 2/u − 3/u².
        let u = 1e6;
        assert!((gm_avar_unit(1.0, u) - (2.0 / u - 3.0 / (u * u))).abs() < 1e-15);
        // The peak: 0.6174σ at τ ≈ 1.893 τ_c.
        let (mut best, mut at) = (0.0, 0.0);
        let mut u = 0.5;
        while u < 5.0 {
            let d = gauss_markov_allan(1.0, 1.0, u);
            if d > best {
                best = d;
                at = u;
            }
            u *= 1.0001;
        }
        assert!((best - 0.6174).abs() < 1e-4 && (at - 1.893).abs() < 1e-3);
        // Degenerate inputs.
        assert_eq!(gauss_markov_allan(1.0, f64::INFINITY, 1.0), 0.0);
        assert_eq!(gauss_markov_allan(0.0, 1.0, 1.0), 0.0);
    }

    #[test]
    fn sampled_gauss_markov_form() {
        for (tau_c, dt, m) in [
            (1.0, 1.0, 1),
            (0.1, 1.0, 30),
            (10.0, 0.1, 400),
            (100.0, 0.01, 7),
            (3.0, 1.0, 2),
        ] {
            let f = sampled_gm_avar_unit(tau_c, dt, m);
            let g = direct_sampled(tau_c, dt, m);
            assert!((f - g).abs() < 1e-9 * g, "{tau_c} {dt} {m}: {f} vs {g}");
        }
        // m = 1: σ²(1 − φ).
        let f = sampled_gm_avar_unit(2.0, 1.0, 1);
        assert!((f - (1.0 - (-0.5f64).exp())).abs() < 1e-15);
        // dt → 0 at fixed τ: the continuous form.
        let (tau_c, tau) = (5.0, 3.0);
        let m = 30_000;
        let f = sampled_gm_avar_unit(tau_c, tau / m as f64, m);
        let g = gm_avar_unit(tau_c, tau);
        assert!((f - g).abs() < 1e-6 * g, "{f} vs {g}");
        // τ_c ≪ dt: white with variance σ², σ_A² = σ²/m.
        assert!((sampled_gm_avar_unit(1e-3, 1.0, 10) - 0.1).abs() < 1e-12);
        // τ_c ≫ τ: the random walk's K²·dt·(2m² + 1)/(6m) with K² = 2σ²/τ_c.
        let (tau_c, dt, m) = (1e5, 1.0, 10);
        let rw = 2.0 / tau_c * dt * (2.0 * 100.0 + 1.0) / 60.0;
        assert!((sampled_gm_avar_unit(tau_c, dt, m) - rw).abs() < 1e-3 * rw);
    }

    #[test]
    fn random_walk_sampled_form() {
        // The exact form against the direct sum of its triangle weights: σ² = (K²dt/2m²)Σc_l².
        let k = 3.0;
        for m in [1usize, 2, 5, 17] {
            let sum: f64 = (0..2 * m - 1)
                .map(|l| (l + 1).min(2 * m - 1 - l) as f64)
                .map(|c| c * c)
                .sum();
            let direct = (k * k * 0.5 * sum / (2.0 * (m * m) as f64)).sqrt();
            let closed = RandomWalk::new(k).sampled_allan(0.5, m);
            assert!((direct - closed).abs() < 1e-12 * closed);
        }
    }

    fn worst_continuous(b: &BiasInstability) -> f64 {
        let comps = b.components();
        let ratio = b.tau_max / b.tau_min;
        (0..=1000)
            .map(|j| b.tau_min * ratio.powf(j as f64 / 1000.0))
            .map(|tau| (sum_allan(&comps, tau) / b.floor - 1.0).abs())
            .fold(0.0, f64::max)
    }

    fn worst_sampled(b: &BiasInstability, dt: f64) -> f64 {
        let comps = b.sampled_components(dt);
        let lo = ((b.tau_min / dt).round() as usize).max(1);
        let hi = ((b.tau_max / dt).round() as usize).max(lo);
        let mut worst = 0.0f64;
        let mut m = lo;
        while m <= hi {
            worst = worst.max((sum_sampled_allan(&comps, dt, m) / b.floor - 1.0).abs());
            m = (m + 1).max((m as f64 * 1.01) as usize);
        }
        worst
    }

    /// The analytic sum of the fitted components is flat over the band (required ±5%; the fit
    /// achieves about ±0.1% continuous, ±1% sampled at the coarsest dt).
    #[test]
    fn bias_instability_is_flat() {
        let b = BiasInstability::new(2.0);
        assert_eq!(b.component_count(), 10);
        assert!(worst_continuous(&b) < 0.002, "{}", worst_continuous(&b));
        for dt in [0.001, 0.01, 0.1, 0.5, 1.0] {
            let w = worst_sampled(&b, dt);
            assert!(w < 0.012, "dt={dt}: {w}");
        }
        for (lo, hi) in [
            (1.0, 10.0),
            (0.1, 100.0),
            (10.0, 1e5),
            (2.0, 2.0),
            (1.0, 3.0),
        ] {
            let b = BiasInstability {
                floor: 1e-8,
                tau_min: lo,
                tau_max: hi,
            };
            let w = worst_continuous(&b);
            assert!(w < 0.01, "{lo}…{hi}: {w}");
            for dt in [lo / 100.0, lo / 3.0, lo, 3.0 * lo] {
                let w = worst_sampled(&b, dt);
                assert!(w < 0.05, "{lo}…{hi}, dt={dt}: {w}");
            }
        }
        // The closed forms the fit relies on are exact: a direct check of the sum.
        let comps = b.components();
        let direct: f64 = comps
            .iter()
            .map(|c| c.sigma * c.sigma * via_integral(c.tau, 30.0))
            .sum::<f64>()
            .sqrt();
        assert!((b.analytic_allan(30.0) - direct).abs() < 1e-9 * direct);
        // Outside the band the curve falls off (it is not flicker everywhere).
        assert!(b.analytic_allan(0.01) < 0.5 * b.floor);
        assert!(b.analytic_allan(1e6) < 0.5 * b.floor);
    }

    /// A zero coefficient returns 0 and draws nothing: the generator is untouched.
    #[test]
    fn zero_coefficients_draw_nothing() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(1);
        let reference = rng.clone();
        let dt = 0.01;
        assert_eq!(WhiteNoise::new(0.0).sample(dt, &mut rng), 0.0);
        let mut rw = RandomWalkState::new(RandomWalk::new(0.0), dt);
        let mut gm = GaussMarkovState::new(GaussMarkov::new(0.0, 10.0), dt, &mut rng);
        let mut bi = BiasInstabilityState::new(BiasInstability::new(0.0), dt, &mut rng);
        for _ in 0..10 {
            assert_eq!(rw.step(&mut rng), 0.0);
            assert_eq!(gm.step(&mut rng), 0.0);
            assert_eq!(bi.step(&mut rng), 0.0);
        }
        assert_eq!(rng, reference);
        assert!(bi.components().is_empty());
    }

    /// Draw counts are as documented.
    #[test]
    fn draw_counts() {
        let dt = 1.0;
        let count = |f: &dyn Fn(&mut Xoshiro256PlusPlus)| {
            let mut a = Xoshiro256PlusPlus::seed_from_u64(2);
            f(&mut a);
            let mut b = Xoshiro256PlusPlus::seed_from_u64(2);
            (0..100)
                .position(|_| {
                    if a == b {
                        return true;
                    }
                    let _: f64 = normal(&mut b);
                    false
                })
                .unwrap()
        };
        assert_eq!(
            count(&|r| {
                let _ = WhiteNoise::new(1.0).sample(dt, r);
            }),
            1
        );
        assert_eq!(
            count(&|r| {
                let mut s = RandomWalkState::new(RandomWalk::new(1.0), dt);
                s.step(r);
                s.step(r);
            }),
            2
        );
        assert_eq!(
            count(&|r| {
                let mut s = GaussMarkovState::new(GaussMarkov::new(1.0, 5.0), dt, r);
                s.step(r);
            }),
            2
        );
        assert_eq!(
            count(&|r| {
                let mut s = GaussMarkovState::new(GaussMarkov::new(1.0, f64::INFINITY), dt, r);
                let v = s.step(r);
                assert_eq!(s.step(r), v);
            }),
            1
        );
        let b = BiasInstability::new(1.0);
        assert_eq!(
            count(&|r| {
                let mut s = BiasInstabilityState::new(b, dt, r);
                s.step(r);
            }),
            2 * b.component_count()
        );
    }

    #[test]
    fn step_returns_current_then_advances() {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(3);
        let mut rw = RandomWalkState::new(RandomWalk::new(1.0), 1.0);
        assert_eq!(rw.step(&mut rng), 0.0);
        let x1 = rw.value();
        assert_ne!(x1, 0.0);
        assert_eq!(rw.step(&mut rng), x1);
        let mut gm = GaussMarkovState::new(GaussMarkov::new(1.0, 3.0), 1.0, &mut rng);
        let x0 = gm.value();
        assert_eq!(gm.step(&mut rng), x0);
        let mut bi = BiasInstabilityState::new(BiasInstability::new(1.0), 1.0, &mut rng);
        let v = bi.value();
        assert_eq!(bi.step(&mut rng), v);
    }
}
