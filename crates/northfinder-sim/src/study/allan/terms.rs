//! The IEEE Std 952 noise terms read off an Allan-deviation curve, each with its confidence.
//!
//! The model (IEEE Std 952-1997, Annex C, Table C.2) is a sum of independent power laws in
//! the Allan variance:
//!
//! `σ²(τ) = 3Q²/τ² + N²/τ + F² + K²τ/3 + R²τ²/2`,
//!
//! Q the quantization (angle white noise, unit·s), N the random walk of the integral (angle
//! random walk of a gyro, velocity random walk of an accelerometer, unit·√s), F the
//! bias-instability floor (the Allan deviation's flat part, the data-sheet number, = 0.664 × the
//! IEEE coefficient B, as the scenario's `bias_instability_*` keys), K the rate random walk
//! (unit/√s) and R the rate ramp (unit/s).
//!
//! **How the terms are found.** [`fit`] fits the five coefficients Q², N², F², K², R² ≥ 0 to the
//! curve's variances by weighted least squares with every subset of non-negative ones tried
//! (an exact non-negative least squares for five unknowns), each point weighted by the
//! inverse of its variance `2σ⁴/ν` (ν its equivalent degrees of freedom for the noise that
//! dominates there, [`super::edf`]), iterated with the model's σ in the weights. The points of
//! an overlapping curve are correlated, so that fit's own covariance would be too narrow; a
//! term's value and confidence are therefore **read at one point**: the τ where the term is
//! seen best, its reading the most certain (its share of the fitted variance against the
//! point's degrees of freedom, `best`). There
//!
//! `c = (σ̂²(τ*) − others(τ*)) / f(τ*)`, and with `ν·σ̂²/σ² ~ χ²_ν` the 95% interval of σ²,
//! `[ν σ̂²/χ²_{ν, 0.975}, ν σ̂²/χ²_{ν, 0.025}]`, carried the same way,
//!
//! `others` the fitted variance of the other terms at τ*. A term is *seen* when it holds at
//! least half the variance at its τ* ([`SEEN`], τ* chosen among such points) and its interval
//! excludes 0; otherwise the log is too short or too
//! noisy to show it and it is `None`, never a number the curve does not support.

use northfinder_core::lockin::invert;
use statrs::distribution::{ChiSquared, ContinuousCDF, Normal};

use super::{edf, Noise, Point};

/// A term is seen where it holds at least this share of the fitted Allan variance.
pub const SEEN: f64 = 0.5;

/// How well the other terms' variance is known where a term is read, beyond their statistics:
/// the five shapes are ideal power laws, and real (and simulated) noises bend at their band's
/// edges — a Gauss–Markov sum's floor falls below its shortest correlation time, where the
/// fit can only put it into the white noise — so half the others' variance at τ* is carried
/// as a systematic standard uncertainty of the reading: at 95%, the others are known to within
/// a factor of two (their fitted part at τ* could be anything from 0 to twice itself).
pub const SHAPE: f64 = 0.5;

/// The two-sided confidence level of every interval here.
pub const LEVEL: f64 = 0.95;

/// The IEEE Std 952 power-law terms, in the order of their slopes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Term {
    /// Q: σ = √3·Q/τ (slope −1), unit·s.
    Quantization,
    /// N: σ = N/√τ (slope −1/2), unit·√s.
    RandomWalk,
    /// F: σ = F (slope 0), the floor, unit.
    BiasInstability,
    /// K: σ = K·√(τ/3) (slope +1/2), unit/√s.
    RateRandomWalk,
    /// R: σ = R·τ/√2 (slope +1), unit/s.
    RateRamp,
}

impl Term {
    /// All five, in order.
    pub const ALL: [Term; 5] = [
        Term::Quantization,
        Term::RandomWalk,
        Term::BiasInstability,
        Term::RateRandomWalk,
        Term::RateRamp,
    ];

    /// `f(τ)`, the term's Allan variance per unit coefficient (the coefficient is the term's
    /// value squared).
    pub fn shape(self, tau: f64) -> f64 {
        match self {
            Term::Quantization => 3.0 / (tau * tau),
            Term::RandomWalk => 1.0 / tau,
            Term::BiasInstability => 1.0,
            Term::RateRandomWalk => tau / 3.0,
            Term::RateRamp => tau * tau / 2.0,
        }
    }

    /// The noise whose degrees of freedom apply where this term dominates (a ramp is
    /// deterministic; its points' scatter is the random walk's).
    pub fn noise(self) -> Noise {
        match self {
            Term::Quantization => Noise::WhitePhase,
            Term::RandomWalk => Noise::WhiteRate,
            Term::BiasInstability => Noise::FlickerRate,
            Term::RateRandomWalk | Term::RateRamp => Noise::RandomWalkRate,
        }
    }

    /// The log-log slope of its Allan deviation, as a data sheet writes it.
    pub fn slope_text(self) -> &'static str {
        match self {
            Term::Quantization => "−1",
            Term::RandomWalk => "−1/2",
            Term::BiasInstability => "0",
            Term::RateRandomWalk => "+1/2",
            Term::RateRamp => "+1",
        }
    }

    /// The log-log slope of its Allan deviation.
    pub fn slope(self) -> f64 {
        match self {
            Term::Quantization => -1.0,
            Term::RandomWalk => -0.5,
            Term::BiasInstability => 0.0,
            Term::RateRandomWalk => 0.5,
            Term::RateRamp => 1.0,
        }
    }
}

/// A point of the curve with its confidence.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Band {
    /// The point.
    pub point: Point,
    /// ν, from the noise the fit finds dominant there.
    pub edf: f64,
    /// That noise.
    pub noise: Noise,
    /// The lower end of the deviation's [`LEVEL`] interval.
    pub lo: f64,
    /// Its upper end.
    pub hi: f64,
}

/// A term read off the curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reading {
    /// Its value (Q, N, F, K or R), in the unit of the rates times the term's power of s.
    pub value: f64,
    /// The lower end of its [`LEVEL`] interval.
    pub lo: f64,
    /// Its upper end.
    pub hi: f64,
    /// Where it was read, s.
    pub tau: f64,
    /// Its share of the fitted Allan variance there.
    pub share: f64,
}

/// The curve's terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// The fitted coefficients (value²), in [`Term::ALL`]'s order.
    pub coefficients: [f64; 5],
    /// Each term as read, `None` where the curve does not show it.
    pub terms: [Option<Reading>; 5],
    /// The curve with its confidence bands.
    pub bands: Vec<Band>,
}

impl Fit {
    /// The term's reading.
    pub fn term(&self, term: Term) -> Option<Reading> {
        self.terms[term as usize]
    }

    /// The fitted model's Allan variance at τ.
    pub fn variance(&self, tau: f64) -> f64 {
        model(&self.coefficients, tau)
    }
}

fn model(c: &[f64; 5], tau: f64) -> f64 {
    Term::ALL.iter().zip(c).map(|(t, c)| c * t.shape(tau)).sum()
}

/// The term that holds most of the model's variance at τ (white rate where the model is zero).
fn dominant(c: &[f64; 5], tau: f64) -> Term {
    Term::ALL
        .into_iter()
        .zip(c)
        .map(|(t, &c)| (t, c * t.shape(tau)))
        .filter(|&(_, v)| v > 0.0)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(Term::RandomWalk, |(t, _)| t)
}

/// The [`LEVEL`] interval of σ² given the estimate and ν: `(ν σ̂²/χ²_hi, ν σ̂²/χ²_lo)`.
pub fn variance_interval(variance: f64, nu: f64) -> (f64, f64) {
    let tail = (1.0 - LEVEL) / 2.0;
    (
        nu * variance / chi_square_quantile(nu, 1.0 - tail),
        nu * variance / chi_square_quantile(nu, tail),
    )
}

/// The p-quantile of χ²_ν: the exact inverse (statrs) up to ν = 10⁴, beyond it Wilson and
/// Hilferty's cube, `ν·(1 − 2/(9ν) + z_p·√(2/(9ν)))³` (relative error below 10⁻⁶ there; the
/// exact inverse loses its way at ν of a few hundred thousand).
fn chi_square_quantile(nu: f64, p: f64) -> f64 {
    if nu <= 1e4 {
        return ChiSquared::new(nu)
            .expect("ν is positive and finite")
            .inverse_cdf(p);
    }
    let z = Normal::standard().inverse_cdf(p);
    let a = 2.0 / (9.0 * nu);
    nu * (1.0 - a + z * a.sqrt()).powi(3)
}

/// Non-negative weighted least squares of the variances on the five shapes: `rows` are
/// (shapes, target, weight); every subset of free coefficients is solved, the others held at
/// 0, and the feasible one of least weighted residual kept.
fn nnls(rows: &[([f64; 5], f64, f64)], allowed: [bool; 5]) -> [f64; 5] {
    // Columns scaled to unit maximum for conditioning.
    let mut scale = [0.0f64; 5];
    for (f, _, w) in rows {
        for k in 0..5 {
            scale[k] = scale[k].max(f[k].abs() * w.sqrt());
        }
    }
    let mut best = ([0.0; 5], f64::INFINITY);
    for mask in 1u32..32 {
        let free: Vec<usize> = (0..5)
            .filter(|&k| mask & (1 << k) != 0 && scale[k] > 0.0 && allowed[k])
            .collect();
        if free.len() != mask.count_ones() as usize {
            continue;
        }
        let n = free.len();
        let mut a = [[0.0; 5]; 5];
        let mut b = [0.0; 5];
        for (f, y, w) in rows {
            for (i, &p) in free.iter().enumerate() {
                let fp = f[p] / scale[p];
                for (j, &q) in free.iter().enumerate() {
                    a[i][j] += w * fp * f[q] / scale[q];
                }
                b[i] += w * fp * y;
            }
        }
        let Some(inverse) = invert(&a, n) else {
            continue;
        };
        let x: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| inverse[i][j] * b[j]).sum())
            .collect();
        if x.iter().any(|&v| v < 0.0 || !v.is_finite()) {
            continue;
        }
        let mut c = [0.0; 5];
        for (i, &p) in free.iter().enumerate() {
            c[p] = x[i] / scale[p];
        }
        let residual: f64 = rows
            .iter()
            .map(|(f, y, w)| {
                let m: f64 = (0..5).map(|k| c[k] * f[k]).sum();
                w * (y - m) * (y - m)
            })
            .sum();
        if residual < best.1 {
            best = (c, residual);
        }
    }
    best.0
}

/// Term k's share of the model's variance at τ.
fn part(c: &[f64; 5], k: usize, tau: f64) -> f64 {
    c[k] * Term::ALL[k].shape(tau) / model(c, tau)
}

/// The weighted non-negative fit of the `allowed` terms, its weights iterated from the
/// points' own variances to the model's (six rounds).
/// Known coefficients (`known`, 0 where unknown) are held, their variance taken from the
/// points' before the others are fitted.
fn weighted(usable: &[&Point], len: usize, allowed: [bool; 5], known: &[f64; 5]) -> [f64; 5] {
    let mut c = *known;
    let allowed: [bool; 5] = std::array::from_fn(|k| allowed[k] && known[k] == 0.0);
    let nu = |c: &[f64; 5], p: &Point| edf(dominant(c, p.tau).noise(), len, p.factor).max(1.0);
    for round in 0..6 {
        let rows: Vec<([f64; 5], f64, f64)> = usable
            .iter()
            .map(|p| {
                let s2 = p.deviation * p.deviation;
                let m = if round == 0 {
                    s2
                } else {
                    model(&c, p.tau).max(1e-300)
                };
                let shapes = Term::ALL.map(|t| t.shape(p.tau));
                let free = s2 - model(known, p.tau);
                (shapes, free, nu(&c, p) / (2.0 * m * m))
            })
            .collect();
        if rows.is_empty() {
            break;
        }
        let fitted = nnls(&rows, allowed);
        c = std::array::from_fn(|k| fitted[k] + known[k]);
    }
    c
}

/// Fits the terms to a curve of `len` samples (the record's length, for the degrees of
/// freedom). Points of zero deviation carry no information on the terms and are left out of
/// the fit (a constant record has no terms).
pub fn fit(points: &[Point], len: usize) -> Fit {
    fit_with(points, len, 0.0, [0.0; 5])
}

/// [`fit`] with the points below `from_tau` (s) shown in the bands but left out of the fit and
/// the readings (where a known rounding, not the sensor's noise, shapes the curve), and the
/// coefficients `known` (value², 0 where unknown; a pulse counter's rounding `Q² = q²/12`)
/// held: they count among the others where a term is read (with the [`SHAPE`] allowance)
/// and are not read themselves.
pub fn fit_with(points: &[Point], len: usize, from_tau: f64, known: [f64; 5]) -> Fit {
    let usable: Vec<&Point> = points
        .iter()
        .filter(|p| p.deviation > 0.0 && p.tau >= from_tau)
        .collect();
    let mut allowed = [true; 5];
    let mut c = weighted(&usable, len, allowed, &known);
    // A term fitted but nowhere seen only bends the others to the curve's band edges: drop it
    // and fit again (at most once per term).
    for _ in 0..5 {
        let unseen: Vec<usize> = (0..5)
            .filter(|&k| {
                c[k] > 0.0 && known[k] == 0.0 && !usable.iter().any(|p| part(&c, k, p.tau) >= SEEN)
            })
            .collect();
        if unseen.is_empty() {
            break;
        }
        for k in unseen {
            allowed[k] = false;
        }
        c = weighted(&usable, len, allowed, &known);
    }
    let bands = points
        .iter()
        .map(|p| {
            let noise = dominant(&c, p.tau).noise();
            let edf = edf(noise, len, p.factor).max(1.0);
            let (lo, hi) = variance_interval(p.deviation * p.deviation, edf);
            Band {
                point: *p,
                edf,
                noise,
                lo: lo.sqrt(),
                hi: hi.sqrt(),
            }
        })
        .collect::<Vec<_>>();
    let used: Vec<Band> = bands
        .iter()
        .filter(|b| b.point.tau >= from_tau)
        .copied()
        .collect();
    let terms = Term::ALL.map(|t| {
        if known[t as usize] > 0.0 {
            None
        } else {
            read(t, &c, &used, &known)
        }
    });
    Fit {
        coefficients: c,
        terms,
        bands,
    }
}

/// The term's share of the fitted variance at a point ([`part`]).
fn share(term: Term, c: &[f64; 5], b: &Band) -> f64 {
    part(c, term as usize, b.point.tau)
}

/// Where a term is seen best: the point where its reading is the most certain, of least
/// `(2/ν + (SHAPE·(1 − share))²)/share²` — its relative variance from the point's own
/// statistics and from the [`SHAPE`] allowance on the others — among the points where it holds
/// at least `least` of the variance.
fn best<'a>(term: Term, c: &[f64; 5], bands: &'a [Band], least: f64) -> Option<&'a Band> {
    let cost = |b: &Band| {
        let s = share(term, c, b);
        (2.0 / b.edf + (SHAPE * (1.0 - s)).powi(2)) / (s * s)
    };
    bands
        .iter()
        .filter(|b| b.point.deviation > 0.0 && share(term, c, b) >= least)
        .min_by(|a, b| cost(a).total_cmp(&cost(b)))
}

/// The relative variance of a fitted coefficient, as read at its best point: `2/(ν·share²)`
/// (0 for a term fitted to 0).
fn relative_variance(term: Term, c: &[f64; 5], bands: &[Band]) -> f64 {
    if c[term as usize] <= 0.0 {
        return 0.0;
    }
    best(term, c, bands, 0.0).map_or(f64::INFINITY, |b| 2.0 / (b.edf * share(term, c, b).powi(2)))
}

/// A term read at its best point, or `None` where it holds less than [`SEEN`] of every point,
/// or where its interval reaches 0 (the point's variance is then within its confidence of what
/// the other terms explain).
///
/// The interval carries the uncertainty of the other terms subtracted (Satterthwaite): the
/// point's variance σ̂² has variance `2σ̂⁴/ν`, each other term's part `v_j` at τ* a variance
/// `v_j²·r_j` (r_j its [`relative_variance`]), and the χ² interval is taken with
/// `ν_eff = 2σ̂⁴/(2σ̂⁴/ν + Σ v_j² r_j + (SHAPE·Σ v_j)²)` ([`SHAPE`]).
fn read(term: Term, c: &[f64; 5], bands: &[Band], known: &[f64; 5]) -> Option<Reading> {
    let k = term as usize;
    if c[k] <= 0.0 {
        return None;
    }
    let point = best(term, c, bands, SEEN)?;
    let tau = point.point.tau;
    let f = term.shape(tau);
    let others = model(c, tau) - c[k] * f;
    let variance = point.point.deviation * point.point.deviation;
    let spread: f64 = Term::ALL
        .into_iter()
        .filter(|&t| t != term)
        .filter(|&t| known[t as usize] == 0.0)
        .map(|t| (c[t as usize] * t.shape(tau)).powi(2) * relative_variance(t, c, bands))
        .sum();
    let spread = spread + (SHAPE * others).powi(2);
    let own = 2.0 * variance * variance / point.edf;
    let nu = 2.0 * variance * variance / (own + spread);
    if !(nu.is_finite() && nu > 0.0) {
        return None;
    }
    let (lo, hi) = variance_interval(variance, nu);
    let value = |v: f64| ((v - others) / f).max(0.0).sqrt();
    let lo = value(lo);
    if lo <= 0.0 {
        return None;
    }
    Some(Reading {
        value: value(variance),
        lo,
        hi: value(hi),
        tau,
        share: share(term, c, point),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A curve that is exactly the model: the fit gives back its coefficients.
    #[test]
    fn an_exact_curve_gives_back_its_terms() {
        let truth = [1e-2f64, 0.02, 0.003, 0.0, 0.0].map(|v| v * v);
        let points: Vec<Point> = (0..50)
            .map(|j| {
                let tau = 0.01 * 10f64.powf(j as f64 / 10.0);
                Point {
                    tau,
                    deviation: model(&truth, tau).sqrt(),
                    factor: (tau / 0.01).round() as usize,
                    terms: 1,
                }
            })
            .collect();
        let f = fit(&points, 3_000_000);
        for (k, (&a, &b)) in f.coefficients.iter().zip(&truth).enumerate() {
            assert!((a - b).abs() <= 1e-6 * b.max(1e-12), "{k}: {a} against {b}");
        }
        let n = f.term(Term::RandomWalk).unwrap();
        assert!((n.value / 0.02 - 1.0).abs() < 1e-6);
        assert!(n.lo < n.value && n.value < n.hi);
        assert!(f.term(Term::RateRandomWalk).is_none());
        assert!(f.term(Term::RateRamp).is_none());
    }

    #[test]
    fn chi_square_quantiles_join_at_ten_thousand() {
        for p in [0.025, 0.975] {
            let exact = ChiSquared::new(1e4).unwrap().inverse_cdf(p);
            let cube = chi_square_quantile(1e4 + 1e-9, p);
            assert!(
                (cube / exact - 1.0).abs() < 1e-6,
                "{p}: {cube} against {exact}"
            );
        }
        let (lo, hi) = variance_interval(1.0, 360_000.5);
        assert!(lo.is_finite() && hi.is_finite() && lo < 1.0 && 1.0 < hi);
    }

    #[test]
    fn chi_square_intervals() {
        // ν = 10: χ²_{0.025} = 3.247, χ²_{0.975} = 20.483 (published tables).
        let (lo, hi) = variance_interval(1.0, 10.0);
        assert!((lo - 10.0 / 20.483).abs() < 1e-3, "{lo}");
        assert!((hi - 10.0 / 3.247).abs() < 1e-3, "{hi}");
    }
}
