//! The Allan deviation of a rate record: the estimator behind the Allan analysis of sensor logs.
//!
//! Input is a record of M rate samples `y_k` (a gyro's rad/s, an accelerometer's m/s², any unit:
//! the deviation comes out in the same unit), uniformly spaced by `dt` seconds, each the rate
//! over its interval (or at its instant — for white rate noise, the mean over the interval is
//! what gives `σ(τ) = N/√τ` at τ = dt; see [`crate::instrument::process`]). A record of angle increments
//! `Δθ_k` becomes rates as `Δθ_k/dt`.
//!
//! The statistic is the **overlapping Allan deviation** from frequency data (IEEE Std 1554-2005,
//! IEEE Std 952-1997 Annex C; W. J. Riley, *Handbook of Frequency Stability Analysis*, NIST
//! SP 1065 (2008), overlapping Allan variance of frequency data): at τ = m·dt,
//!
//! `σ²(τ) = 1/(2m²(M − 2m + 1)) · Σ_{j=0}^{M−2m} (Σ_{i=j}^{j+m−1} (y_{i+m} − y_i))²`,
//!
//! the mean square difference of adjacent τ-averages, over every start j (stride 1). It is
//! computed from the "phase" `x_0 = 0`, `x_{k+1} = x_k + (y_k − ȳ)`, for which the inner sum is the
//! second difference `x_{j+2m} − 2x_{j+m} + x_j`: O(M) per τ, whatever m. Subtracting the mean ȳ
//! first changes nothing mathematically (a constant rate has zero Allan variance) and keeps the
//! phase small, so a large constant rate (Earth rate, a spinning platform) costs no precision.
//!
//! [`deviation`] and [`octave`] give a whole curve, [`slope`] the log-log slope between two
//! points (−1/2 white rate noise, 0 bias instability, +1/2 rate random walk, +1 rate ramp), and
//! [`edf`] the equivalent number of χ² degrees of freedom of an estimate, for confidence
//! intervals: with ν degrees of freedom, `ν·σ̂²/σ² ~ χ²_ν`, so the relative standard error of
//! the deviation is ≈ `1/√(2ν)`.
//!
//! For a log of one channel sampled at `rate_hz`: `deviation(&rates, 1.0 / rate_hz, 10)` gives
//! ten points per decade from τ = dt to a third of the record, each with its factor m and number
//! of terms; read N at τ = 1 s on the −1/2 part, the bias-instability floor at the minimum, K at
//! τ = 3 s on the +1/2 part. The computation holds one f64 per sample besides the input.

use serde::Serialize;

pub mod log;
pub mod stream;
pub mod terms;

/// One point of an Allan-deviation curve.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Point {
    /// Averaging time τ = m·dt, s.
    pub tau: f64,
    /// Overlapping Allan deviation at τ, in the unit of the rates.
    pub deviation: f64,
    /// Averaging factor m.
    pub factor: usize,
    /// Number of squared differences averaged, M − 2m + 1.
    pub terms: usize,
}

/// The phase of rate samples with their mean removed: `x_0 = 0`, `x_{k+1} = x_k + (y_k − ȳ)`
/// (M + 1 values; empty for no samples).
fn phase(rates: &[f64]) -> Vec<f64> {
    if rates.is_empty() {
        return Vec::new();
    }
    let mean = rates.iter().sum::<f64>() / rates.len() as f64;
    let mut x = Vec::with_capacity(rates.len() + 1);
    let mut sum = 0.0;
    x.push(sum);
    for &y in rates {
        sum += y - mean;
        x.push(sum);
    }
    x
}

/// The overlapping Allan deviation at factor m from the phase `x` (M + 1 values), or `None`
/// when m = 0 or M < 2m + 1.
fn from_phase(x: &[f64], m: usize) -> Option<f64> {
    let len = x.len().checked_sub(1)?;
    if m == 0 || len < 2 * m + 1 {
        return None;
    }
    let terms = len - 2 * m + 1;
    let sum: f64 = (0..terms)
        .map(|j| {
            let d = x[j + 2 * m] - 2.0 * x[j + m] + x[j];
            d * d
        })
        .sum();
    let m = m as f64;
    Some((sum / (2.0 * m * m * terms as f64)).sqrt())
}

/// Overlapping Allan deviation of rate samples `y_k` (uniform step dt, s) at averaging time
/// τ = m·dt (IEEE Std 1554 / Riley, NIST SP 1065, overlapping ADEV from frequency data):
///
/// `σ²(τ) = 1/(2m²(M − 2m + 1)) Σ_{j=0}^{M−2m} (Σ_{i=j}^{j+m−1} (y_{i+m} − y_i))²`,
///
/// computed with the cumulative-sum (phase) form in O(M). `None` if m = 0 or M < 2m + 1 (at
/// least two overlapping differences are required). `dt` only labels τ: the value does not
/// depend on it. The samples must be finite.
pub fn overlapping(rates: &[f64], dt: f64, m: usize) -> Option<f64> {
    let _ = dt;
    from_phase(&phase(rates), m)
}

/// The curve at the given averaging factors, in their order, skipping those [`overlapping`]
/// rejects; the phase is computed once.
pub fn at_factors(rates: &[f64], dt: f64, factors: &[usize]) -> Vec<Point> {
    let x = phase(rates);
    factors
        .iter()
        .filter_map(|&m| {
            from_phase(&x, m).map(|deviation| Point {
                tau: m as f64 * dt,
                deviation,
                factor: m,
                terms: rates.len() + 1 - 2 * m,
            })
        })
        .collect()
}

/// Octave-spaced factors 1, 2, 4, … up to M/3.
pub fn octave_factors(len: usize) -> Vec<usize> {
    std::iter::successors(Some(1usize), |&m| m.checked_mul(2))
        .take_while(|&m| m <= len / 3)
        .collect()
}

/// Log-spaced factors, `round(10^(j/per_decade))` for j = 0, 1, … without repeats, up to M/3
/// (`per_decade` = 0 is taken as 1).
pub fn log_factors(len: usize, per_decade: usize) -> Vec<usize> {
    let per_decade = per_decade.max(1) as f64;
    let top = len / 3;
    let mut factors: Vec<usize> = Vec::new();
    for j in 0.. {
        let m = 10f64.powf(j as f64 / per_decade).round() as usize;
        if m > top {
            break;
        }
        if factors.last() != Some(&m) {
            factors.push(m);
        }
    }
    factors
}

/// The Allan-deviation curve at `per_decade` log-spaced averaging times per decade, from dt up
/// to (M/3)·dt ([`log_factors`]): one [`Point`] each, increasing in τ.
pub fn deviation(rates: &[f64], dt: f64, per_decade: usize) -> Vec<Point> {
    at_factors(rates, dt, &log_factors(rates.len(), per_decade))
}

/// The curve at octave-spaced averaging times dt, 2dt, 4dt, … up to (M/3)·dt.
pub fn octave(rates: &[f64], dt: f64) -> Vec<Point> {
    at_factors(rates, dt, &octave_factors(rates.len()))
}

/// The log-log slope between two points, `ln(σ_b/σ_a)/ln(τ_b/τ_a)`.
pub fn slope(a: &Point, b: &Point) -> f64 {
    (b.deviation / a.deviation).ln() / (b.tau / a.tau).ln()
}

/// The power-law noise types of the rate, for [`edf`] (α is the exponent of the rate PSD,
/// `S_y(f) ∝ f^α`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Noise {
    /// α = +2: white noise of the angle (quantization).
    WhitePhase,
    /// α = +1: flicker noise of the angle.
    FlickerPhase,
    /// α = 0: white rate noise (angle random walk).
    WhiteRate,
    /// α = −1: flicker rate noise (bias instability).
    FlickerRate,
    /// α = −2: rate random walk.
    RandomWalkRate,
}

/// The equivalent number of χ² degrees of freedom of the overlapping Allan variance of M = `len`
/// rate samples at factor m, for a given dominant noise (the approximations of NIST SP 1065,
/// Table 5, after Howe, Allan & Barnes 1981, with N = M + 1 phase points):
///
/// - white phase: `(N + 1)(N − 2m)/(2(N − m))`;
/// - flicker phase: `exp(√(ln((N − 1)/(2m))·ln((2m + 1)(N − 1)/4)))`;
/// - white rate: `(3(N − 1)/(2m) − 2(N − 2)/N)·4m²/(4m² + 5)`;
/// - flicker rate: `2(N − 2)²/(2.3N − 4.9)` for m = 1 (some transcriptions drop the square),
///   `5N²/(4m(N + 3m))` for m ≥ 2;
/// - rate random walk: `((N − 2)/m)·((N − 1)² − 3m(N − 1) + 4m²)/(N − 3)²`.
///
/// For large ν, the relative standard error of the deviation is ≈ `1/√(2ν)`.
pub fn edf(noise: Noise, len: usize, m: usize) -> f64 {
    let n = (len + 1) as f64;
    let m = m as f64;
    match noise {
        Noise::WhitePhase => (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)),
        Noise::FlickerPhase => {
            let a = ((n - 1.0) / (2.0 * m)).ln();
            let b = ((2.0 * m + 1.0) * (n - 1.0) / 4.0).ln();
            (a * b).sqrt().exp()
        }
        Noise::WhiteRate => {
            (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m / (4.0 * m * m + 5.0)
        }
        Noise::FlickerRate => {
            if m <= 1.0 {
                2.0 * (n - 2.0) * (n - 2.0) / (2.3 * n - 4.9)
            } else {
                5.0 * n * n / (4.0 * m * (n + 3.0 * m))
            }
        }
        Noise::RandomWalkRate => {
            (n - 2.0) / m * ((n - 1.0).powi(2) - 3.0 * m * (n - 1.0) + 4.0 * m * m)
                / (n - 3.0).powi(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factors() {
        assert_eq!(octave_factors(2), Vec::<usize>::new());
        assert_eq!(octave_factors(3), vec![1]);
        assert_eq!(octave_factors(100), vec![1, 2, 4, 8, 16, 32]);
        assert_eq!(log_factors(100, 1), vec![1, 10]);
        assert_eq!(log_factors(1000, 3), vec![1, 2, 5, 10, 22, 46, 100, 215]);
        assert_eq!(log_factors(31, 10), vec![1, 2, 3, 4, 5, 6, 8, 10]);
        assert_eq!(log_factors(30, 0), vec![1, 10]);
    }

    #[test]
    fn edge_cases() {
        assert_eq!(overlapping(&[], 1.0, 1), None);
        assert_eq!(overlapping(&[1.0, 2.0], 1.0, 1), None);
        assert_eq!(overlapping(&[1.0, 2.0, 3.0], 1.0, 0), None);
        assert!(overlapping(&[1.0, 2.0, 3.0], 1.0, 1).is_some());
        assert!(deviation(&[1.0, 2.0], 1.0, 10).is_empty());
        // A constant rate, however large, has zero deviation.
        let c = vec![7.292e-5 + 0.0873; 1000];
        assert!(overlapping(&c, 0.01, 3).unwrap() < 1e-18);
    }

    #[test]
    fn points_carry_factor_and_terms() {
        let y: Vec<f64> = (0..50).map(|k| ((k * 7919) % 13) as f64).collect();
        let p = deviation(&y, 0.5, 10);
        assert_eq!(p.last().unwrap().factor, 16);
        for q in &p {
            assert_eq!(q.tau, q.factor as f64 * 0.5);
            assert_eq!(q.terms, 50 - 2 * q.factor + 1);
            assert_eq!(Some(q.deviation), overlapping(&y, 0.5, q.factor));
        }
    }

    #[test]
    fn edf_values() {
        // White rate noise, M = 10⁶ − 1 samples (N = 10⁶), m = 100: ≈ 3N/(2m).
        let nu = edf(Noise::WhiteRate, 999_999, 100);
        assert!((nu - 14_996.1).abs() < 0.1, "{nu}");
        // Flicker rate: m ≥ 2 form ≈ 5N/(4m); m = 1 form ≈ 0.87 N.
        assert!((edf(Noise::FlickerRate, 999_999, 100) - 12_496.3).abs() < 1.0);
        assert!((edf(Noise::FlickerRate, 999_999, 1) / 1e6 - 2.0 / 2.3).abs() < 1e-3);
        // Random walk: ≈ N/m for m ≪ N.
        assert!((edf(Noise::RandomWalkRate, 999_999, 100) - 9_997.0).abs() < 2.0);
        assert!(edf(Noise::WhitePhase, 999, 10) > 490.0);
        assert!(edf(Noise::FlickerPhase, 999, 10) > 0.0);
    }
}
