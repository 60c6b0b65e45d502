//! The calibration's estimator: the model of the module docs ([`super`]) fitted by weighted
//! least squares to a campaign's records, each solved by one method, at known attitudes.
//!
//! Four blocks, each linear in its parameters and fitted on its own:
//!
//! | block | rows (per position) | parameters |
//! |---|---|---|
//! | gyro phasor | I, Q, σ from the record | g (2), c₊ (2) if some position spins forward, c₋ (2) if some spins back |
//! | gyro mean | the core's drift `D − cos β₀·(ω + W_z)` | b, then ℓ, v, a as the campaign separates them |
//! | accel phasor | Iₐ, Qₐ | g_a (2) |
//! | accel mean | `Dₐ − g·cos β₀·cγ·cθ` | bₐ, then m, then a centripetal `ρ·ω²` |
//!
//! A parameter is estimated only when the campaign separates it from those before it: its
//! column, less its projection on theirs, keeps at least [`SEPARATION`] of its norm (columns
//! scaled by the rows' weights). Else it is refused, with what would separate it — and in the
//! gyro phasor block, where g and c together set the heading, a c that cannot be told from g
//! refuses both. Then:
//!
//! - a heading known only relative to the first refuses g's angle (the azimuth offset);
//! - one spin direction refuses ℓ, v and a (odd and even in ω cannot be split): the spin's
//!   scale and skew then stay in the drift;
//! - one rate with both directions gives ℓ with v folded in (exact at that rate only) and
//!   refuses v and a;
//! - the skew and the scale factor follow from |g| and ℓ (`(1 + k)·sin β = |g|·sin β₀`,
//!   `(1 + k)·cos β = cos β₀ + ℓ`) only when ℓ is free of v.
//!
//! Each covariance is the weighted fit's `(AᵀWA)⁻¹`, the weights the records' own σ pooled
//! over records alike (`pooled`) (for the
//! means, whose σ the records do not give, the white-noise σ `√(σ_I² + σ_Q²)/2`), scaled by
//! the fit's χ²/dof as `fitted` says: a campaign of many positions knows its own scatter
//! better than any one record's σ (the paper's square wave, whose σ a pulse counter's rounding
//! inflates, is the case in point).

use northfinder_core::model::Inputs;
use northfinder_core::solve::Problem;
use northfinder_core::{Attitude, Solution};

use super::{Calibration, Correction, Direction, Phasor, Spin};
use crate::method::Method;

/// The least part of a parameter's column that must be its own for it to be estimated.
pub const SEPARATION: f64 = 1e-6;

/// Spin rates closer than this (relative) are one rate.
const SAME_RATE: f64 = 1e-3;

/// The largest σ of the accelerometer mean's scale m at which it is applied: beyond it the
/// campaign's tilts differ too little to say anything of use.
pub const MAX_ACCEL_MEAN_SIGMA: f64 = 1e-3;

/// Why one rate leaves the spin terms apart unknown.
const ONE_RATE: &str = "one spin rate: the lock-in's Ω_L²/(2ω) cannot be told from the spin's \
                        scale, nor the scale's asymmetry from the drift; positions at a second \
                        rate separate them";

/// How the campaign's headings are known.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Headings {
    /// Each heading is true (north-referenced).
    Absolute,
    /// Each heading is known only relative to the first position's.
    Relative,
}

/// One position of a campaign: its known attitude and its record's solution by one method.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Position {
    /// The attitude the instrument was set to.
    pub attitude: Attitude,
    /// The record solved without calibration.
    pub solution: Solution,
}

/// An estimated parameter, SI (rad, or relative).
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// Its name, as in the calibration file (`gyro.azimuth_offset`).
    pub name: &'static str,
    /// The estimate.
    pub value: f64,
    /// Its 1σ.
    pub sigma: f64,
}

/// A parameter the campaign cannot determine, and why.
#[derive(Clone, Debug, PartialEq)]
pub struct Refused {
    /// Its name.
    pub name: &'static str,
    /// Why, and what would fix it.
    pub why: String,
}

/// A method's fit.
#[derive(Clone, Debug, PartialEq)]
pub struct Fit {
    /// What it removes from a record.
    pub correction: Correction,
    /// Every parameter estimated, in the order of the module docs.
    pub estimates: Vec<Estimate>,
    /// Every parameter refused.
    pub refused: Vec<Refused>,
    /// The gyro phasor block's χ² and its degrees of freedom: about dof when the model and the
    /// records' σ are right.
    pub chi2: (f64, usize),
    /// The campaign's distinct |ω|, rad/s.
    pub rates: Vec<f64>,
    /// Whether ℓ is free of v (two rates, both directions).
    pub spin_separated: bool,
}

impl Fit {
    /// The estimate of `name`, if it was made.
    pub fn get(&self, name: &str) -> Option<&Estimate> {
        self.estimates.iter().find(|e| e.name == name)
    }
}

/// Why a campaign cannot be fitted at all.
#[derive(Clone, Debug, PartialEq)]
pub enum FitError {
    /// No positions.
    Empty,
    /// The gyro's gain cannot be fitted (every position sees no horizontal Earth rate).
    NoSignal,
}

impl core::fmt::Display for FitError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            FitError::Empty => f.write_str("the campaign has no positions"),
            FitError::NoSignal => f.write_str(
                "no position sees the horizontal Earth rate: the gyro's gain cannot be fitted",
            ),
        }
    }
}

impl std::error::Error for FitError {}

/// Fits one method's calibration to a campaign's positions (see the module docs).
pub fn fit(problem: &Problem, headings: Headings, positions: &[Position]) -> Result<Fit, FitError> {
    if positions.is_empty() {
        return Err(FitError::Empty);
    }
    let mut out = Fit {
        correction: Correction::default(),
        estimates: Vec::new(),
        refused: Vec::new(),
        chi2: (0.0, 0),
        rates: distinct_rates(positions),
        spin_separated: false,
    };
    // The mean first: its lock-in term also sets the gyro's gain at each rate.
    gyro_mean(problem, positions, &mut out);
    gyro_phasor(problem, headings, positions, &mut out)?;
    for name in ["gyro.tilt", "accel.tilt"] {
        refuse(
            &mut out,
            name,
            "a tilt of the axis out of its plane with the spin axis turns its horizontal part \
             as an azimuth offset does (exactly: another offset and skew); no campaign of a \
             single-axis instrument tells them apart, and the azimuth offset holds both",
        );
    }
    gyro_derived(problem, &mut out);
    accel_phasor(problem, positions, &mut out);
    accel_mean(problem, positions, &mut out);
    Ok(out)
}

/// A whole calibration from each method's fit.
pub fn calibration(problem: &Problem, fits: &[(Method, Fit)]) -> Calibration {
    let g = &problem.geometry;
    let mut c = Calibration::empty([g.gyro.skew, g.accel.skew]);
    for (method, fit) in fits {
        c.set(*method, fit.correction);
        c.spin_separated = fit.spin_separated;
        for (slot, rate) in c.rates.iter_mut().zip(&fit.rates) {
            *slot = *rate;
        }
    }
    c
}

/// A position's rate as the campaign's structure sees it: its distinct |ω| ([`distinct_rates`])
/// with its sign. A platform's rate wanders by its ripple (10⁻⁵ of it): were the measured
/// rates judged, ω and 1/ω at one nominal rate would look apart by that much.
fn nominal_rate(rate: f64, rates: &[f64]) -> f64 {
    let r = rate.abs();
    let at = rates
        .iter()
        .copied()
        .min_by(|a, b| (a - r).abs().total_cmp(&(b - r).abs()))
        .unwrap_or(r);
    at.copysign(rate)
}

/// The distinct |ω| of the positions, ascending.
fn distinct_rates(positions: &[Position]) -> Vec<f64> {
    let mut rates: Vec<f64> = Vec::new();
    for p in positions {
        let r = p.solution.demodulation.mean_rate.abs();
        if !rates.iter().any(|&q| (q - r).abs() <= SAME_RATE * r.max(q)) {
            rates.push(r);
        }
    }
    rates.sort_by(f64::total_cmp);
    rates
}

/// A weighted linear least-squares problem built column by column.
struct Design {
    /// Rows' weights `1/σ`.
    weights: Vec<f64>,
    /// Observations.
    y: Vec<f64>,
    /// The columns kept.
    columns: Vec<Vec<f64>>,
    /// Their weighted, orthonormalised versions (for the separation test).
    basis: Vec<Vec<f64>>,
}

impl Design {
    fn new(y: Vec<f64>, sigma: Vec<f64>) -> Self {
        let largest = sigma.iter().cloned().fold(0.0, f64::max);
        // A noise-free record's σ is 0: weigh its rows alike.
        let weights = sigma
            .iter()
            .map(|&s| {
                if largest > 0.0 {
                    1.0 / s.max(1e-6 * largest)
                } else {
                    1.0
                }
            })
            .collect();
        Self {
            weights,
            y,
            columns: Vec::new(),
            basis: Vec::new(),
        }
    }

    /// Adds the columns if together they are separated from those kept; false (and nothing
    /// added) if not.
    fn try_add(&mut self, columns: &[Vec<f64>]) -> bool {
        self.try_add_judged(columns, columns)
    }

    /// Adds `columns` if `judged`, their structure without small known terms that would
    /// separate them only by those terms, are separated from those kept.
    fn try_add_judged(&mut self, columns: &[Vec<f64>], judged: &[Vec<f64>]) -> bool {
        let mut basis = self.basis.clone();
        for column in judged {
            let mut v: Vec<f64> = column
                .iter()
                .zip(&self.weights)
                .map(|(x, w)| x * w)
                .collect();
            let norm = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if norm == 0.0 || !norm.is_finite() {
                return false;
            }
            v.iter_mut().for_each(|x| *x /= norm);
            for _ in 0..2 {
                for b in &basis {
                    let dot: f64 = v.iter().zip(b).map(|(x, y)| x * y).sum();
                    v.iter_mut().zip(b).for_each(|(x, y)| *x -= dot * y);
                }
            }
            let left = v.iter().map(|x| x * x).sum::<f64>().sqrt();
            if left < SEPARATION {
                return false;
            }
            v.iter_mut().for_each(|x| *x /= left);
            basis.push(v);
        }
        self.basis = basis;
        self.columns.extend(columns.iter().cloned());
        true
    }

    /// The estimates, their covariance and χ².
    fn solve(&self) -> Option<(Vec<f64>, Vec<Vec<f64>>, f64)> {
        let n = self.columns.len();
        let rows = self.y.len();
        let w2: Vec<f64> = self.weights.iter().map(|w| w * w).collect();
        let dot = |x: &[f64], y: &[f64]| -> f64 {
            x.iter().zip(y).zip(&w2).map(|((x, y), w)| x * y * w).sum()
        };
        let a: Vec<Vec<f64>> = self
            .columns
            .iter()
            .map(|ci| self.columns.iter().map(|cj| dot(ci, cj)).collect())
            .collect();
        let b: Vec<f64> = self.columns.iter().map(|c| dot(c, &self.y)).collect();
        let inverse = invert(a)?;
        let theta: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| inverse[i][j] * b[j]).sum())
            .collect();
        let chi2 = (0..rows)
            .map(|r| {
                let fit: f64 = (0..n).map(|i| self.columns[i][r] * theta[i]).sum();
                let e = (self.y[r] - fit) * self.weights[r];
                e * e
            })
            .sum();
        Some((theta, inverse, chi2))
    }
}

/// The inverse of a symmetric positive-definite matrix (Gauss–Jordan with partial pivoting on
/// its diagonal-scaled form); None if singular.
fn invert(a: Vec<Vec<f64>>) -> Option<Vec<Vec<f64>>> {
    let n = a.len();
    let scale: Vec<f64> = (0..n).map(|i| a[i][i].sqrt()).collect();
    if scale.iter().any(|&s| !(s > 0.0 && s.is_finite())) {
        return None;
    }
    let mut m: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            let mut row: Vec<f64> = (0..n).map(|j| a[i][j] / (scale[i] * scale[j])).collect();
            row.extend((0..n).map(|j| if i == j { 1.0 } else { 0.0 }));
            row
        })
        .collect();
    for col in 0..n {
        let pivot = (col..n).max_by(|&i, &j| m[i][col].abs().total_cmp(&m[j][col].abs()))?;
        if m[pivot][col].abs() < 1e-14 {
            return None;
        }
        m.swap(col, pivot);
        let p = m[col][col];
        m[col].iter_mut().for_each(|x| *x /= p);
        for row in 0..n {
            if row != col {
                let f = m[row][col];
                if f != 0.0 {
                    let pivot_row = m[col].clone();
                    m[row]
                        .iter_mut()
                        .zip(&pivot_row)
                        .for_each(|(x, y)| *x -= f * y);
                }
            }
        }
    }
    Some(
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| m[i][n + j] / (scale[i] * scale[j]))
                    .collect()
            })
            .collect(),
    )
}

/// The body-frame Earth rate at a position's known attitude.
fn earth_rate(
    problem: &Problem,
    attitude: &Attitude,
) -> northfinder_core::frame::Vector<northfinder_core::frame::Body> {
    Inputs::at(&problem.site, attitude).earth_rate
}

fn refuse(out: &mut Fit, name: &'static str, why: impl Into<String>) {
    out.refused.push(Refused {
        name,
        why: why.into(),
    });
}

fn estimate(out: &mut Fit, name: &'static str, value: f64, sigma: f64) {
    out.estimates.push(Estimate { name, value, sigma });
}

/// The gyro phasor block: g, and c for each direction the campaign spins.
fn gyro_phasor(
    problem: &Problem,
    headings: Headings,
    positions: &[Position],
    out: &mut Fit,
) -> Result<(), FitError> {
    let sin_skew = (problem.geometry.gyro.skew).sin();
    let (mut y, mut sigma) = (Vec::new(), Vec::new());
    let mut v = Vec::new();
    let spin = out.correction.spin;
    for p in positions {
        let d = &p.solution.demodulation;
        y.extend([d.gyro.in_phase, d.gyro.quadrature]);
        sigma.extend([d.gyro_noise.in_phase, d.gyro_noise.quadrature]);
        let w = earth_rate(problem, &p.attitude);
        let lock_in = spin.lock_in_gain(d.mean_rate, problem.geometry.gyro.skew);
        v.push((
            Phasor::new(w.y, -w.x).scale(sin_skew * lock_in),
            d.mean_rate,
        ));
    }
    let mut design = Design::new(y, pooled(&sigma, positions, &out.rates, 2));
    let interleave = |f: &dyn Fn(Phasor, f64) -> Phasor| -> Vec<f64> {
        v.iter()
            .flat_map(|&(s, rate)| {
                let z = f(s, rate);
                [z.re, z.im]
            })
            .collect()
    };
    let gain = [
        interleave(&|s, _| s),
        interleave(&|s, _| s * Phasor::new(0.0, 1.0)),
    ];
    if !design.try_add(&gain) {
        return Err(FitError::NoSignal);
    }
    let mut directions = Vec::new();
    for dir in [Direction::Forward, Direction::Reverse] {
        let on = |rate: f64| Direction::of(rate) == dir;
        if !v.iter().any(|&(_, rate)| on(rate)) {
            continue;
        }
        let columns = [
            interleave(&|_, rate| Phasor::new(if on(rate) { rate } else { 0.0 }, 0.0)),
            interleave(&|_, rate| Phasor::new(0.0, if on(rate) { rate } else { 0.0 })),
        ];
        if !design.try_add(&columns) {
            let why = format!(
                "the gyro's azimuth offset and its once-per-revolution term ({} spin) cannot be \
                 told apart: the {} positions see the Earth's signal at one heading and tilt; \
                 positions at other headings (two 180° apart is best) separate them",
                dir.name(),
                dir.name()
            );
            refuse(out, "gyro.azimuth_offset", why.clone());
            refuse(out, "gyro.once", why);
            return Ok(());
        }
        directions.push(dir);
    }
    let Some((theta, cov, chi2, dof)) = fitted(&design) else {
        refuse(
            out,
            "gyro.azimuth_offset",
            "the gyro phasor fit is singular",
        );
        return Ok(());
    };
    out.chi2 = (chi2, dof);
    let g = Phasor::new(theta[0], theta[1]);
    let (offset_sigma, gain_sigma) = polar_sigma(g, &cov);
    let c = &mut out.correction;
    // Parameters' places in the 6-vector (g, c₊, c₋).
    let mut place = vec![0, 1];
    for dir in &directions {
        let at = 2 + 2 * dir.index();
        place.extend([at, at + 1]);
    }
    for (i, &pi) in place.iter().enumerate() {
        for (j, &pj) in place.iter().enumerate() {
            c.covariance[pi][pj] = cov[i][j];
        }
    }
    for (k, dir) in directions.iter().enumerate() {
        c.once[dir.index()] = Phasor::new(theta[2 + 2 * k], theta[3 + 2 * k]);
    }
    match headings {
        Headings::Absolute => {
            c.gyro_gain = g;
        }
        Headings::Relative => {
            // The angle is the unknown common heading as much as the offset: keep the gain,
            // leave the offset (and its σ, which says nothing of it) out.
            c.gyro_gain = Phasor::new(g.norm(), 0.0);
            for a in 0..2 {
                for b in 0..6 {
                    c.covariance[a][b] = 0.0;
                    c.covariance[b][a] = 0.0;
                }
            }
        }
    }
    if headings == Headings::Absolute {
        estimate(out, "gyro.azimuth_offset", -g.arg(), offset_sigma);
    } else {
        refuse(
            out,
            "gyro.azimuth_offset",
            "the headings are known only relative to the first position's: the gyro's azimuth \
             offset is one with that heading; one position at a known true heading fixes it",
        );
    }
    estimate(out, "gyro.gain", g.norm() - 1.0, gain_sigma);
    for (k, dir) in directions.iter().enumerate() {
        let (re, im) = (2 + 2 * k, 3 + 2 * k);
        let (n_re, n_im) = match dir {
            Direction::Forward => ("gyro.once.forward.in_phase", "gyro.once.forward.quadrature"),
            Direction::Reverse => ("gyro.once.reverse.in_phase", "gyro.once.reverse.quadrature"),
        };
        estimate(out, n_re, theta[re], cov[re][re].sqrt());
        estimate(out, n_im, theta[im], cov[im][im].sqrt());
    }
    Ok(())
}

/// Each row's σ pooled over the records alike (the same samples used and the same nominal
/// rate): the RMS of their σ. A record's own σ is estimated from its residuals (to 20% or so);
/// weighing each row by it would lean on the records whose σ came out small, and leave the
/// fit's covariance optimistic. Records alike have the same true σ, and the fit's scatter
/// ([`fitted`]) scales what is left. `rows` is the rows a position has (2: I and Q; 1: a mean).
fn pooled(sigma: &[f64], positions: &[Position], rates: &[f64], rows: usize) -> Vec<f64> {
    let key = |p: &Position| {
        let d = &p.solution.demodulation;
        (
            d.samples_used,
            nominal_rate(d.mean_rate, rates).abs().to_bits(),
        )
    };
    let keys: Vec<_> = positions.iter().map(key).collect();
    (0..sigma.len())
        .map(|r| {
            let (k, part) = (keys[r / rows], r % rows);
            let alike: Vec<f64> = (0..sigma.len())
                .filter(|&q| keys[q / rows] == k && q % rows == part)
                .map(|q| sigma[q] * sigma[q])
                .collect();
            (alike.iter().sum::<f64>() / alike.len() as f64).sqrt()
        })
        .collect()
}

/// The σ of a gain's angle (rad) and of its modulus, from the covariance of (re, im) in
/// `cov`'s first two rows: `σ²_arg = (im²·C_rr − 2·re·im·C_ri + re²·C_ii)/|g|⁴`,
/// `σ²_|g| = (re²·C_rr + 2·re·im·C_ri + im²·C_ii)/|g|²`.
fn polar_sigma(g: Phasor, cov: &[Vec<f64>]) -> (f64, f64) {
    let (crr, cri, cii) = (cov[0][0], cov[0][1], cov[1][1]);
    let n2 = g.norm_sqr();
    let arg = (g.im * g.im * crr - 2.0 * g.re * g.im * cri + g.re * g.re * cii) / (n2 * n2);
    let modulus = (g.re * g.re * crr + 2.0 * g.re * g.im * cri + g.im * g.im * cii) / n2;
    (arg.sqrt(), modulus.sqrt())
}

/// The σ of a channel's mean from its I and Q σ, were its noise white: `√(σ_I² + σ_Q²)/2`.
fn mean_sigma(n: &northfinder_core::solve::Noise) -> f64 {
    n.in_phase.hypot(n.quadrature) / 2.0
}

/// A block's estimates, their covariance, χ² and degrees of freedom.
type Fitted = (Vec<f64>, Vec<Vec<f64>>, f64, usize);

/// The degrees of freedom from which the scatter about the fit, rather than the records' own
/// σ, scales the covariance either way (`fitted`): χ²/dof is then known to √(2/dof), 32%.
pub const SCATTER_DOF: usize = 20;

/// Fits `design`. The covariance is scaled by the Birge ratio χ²/dof, which says how far the
/// records' σ are from their scatter about the fit, times ν/(ν − 2) for ν = dof: an error over
/// a σ that is itself estimated from ν degrees of freedom is Student-t, whose variance that is.
/// Either way from [`SCATTER_DOF`] degrees of freedom, only up from 3 (too few to trust a σ made
/// smaller); as it is below.
fn fitted(design: &Design) -> Option<Fitted> {
    let (theta, mut cov, chi2) = design.solve()?;
    let dof = design.y.len().saturating_sub(theta.len());
    let ratio = chi2 / dof.max(1) as f64 * dof as f64 / (dof as f64 - 2.0).max(1.0);
    let scale = if dof >= SCATTER_DOF {
        ratio
    } else if dof >= 3 {
        ratio.max(1.0)
    } else {
        1.0
    };
    cov.iter_mut().flatten().for_each(|x| *x *= scale);
    Some((theta, cov, chi2, dof))
}

/// The gyro mean block: the turn-on drift b, then ℓ, v and a as the campaign separates them.
fn gyro_mean(problem: &Problem, positions: &[Position], out: &mut Fit) {
    let cos_skew = (problem.geometry.gyro.skew).cos();
    // The core's drift took cos β₀·W_z off at the solved attitude: put it at the known one.
    let rows: Vec<(f64, f64, f64)> = positions
        .iter()
        .map(|p| {
            let d = &p.solution.demodulation;
            let w_z = earth_rate(problem, &p.attitude).z;
            let solved = earth_rate(problem, &p.solution.attitude).z;
            let drift = p.solution.gyro_drift + cos_skew * (solved - w_z);
            (d.mean_rate, d.mean_rate + w_z, drift)
        })
        .collect();
    let y: Vec<f64> = rows.iter().map(|r| r.2).collect();
    let sigma: Vec<f64> = positions
        .iter()
        .map(|p| mean_sigma(&p.solution.demodulation.gyro_noise))
        .collect();
    let sigma = pooled(&sigma, positions, &out.rates, 1);
    let both = [Direction::Forward, Direction::Reverse]
        .iter()
        .all(|&d| rows.iter().any(|r| Direction::of(r.0) == d));
    // What the campaign separates, judged at the nominal rates: the rates wander by the ripple
    // and W_z is 10⁻³ of ω, either of which would make ω and 1/ω look apart at one rate.
    let nominal: Vec<f64> = rows.iter().map(|r| nominal_rate(r.0, &out.rates)).collect();
    let mut probe = Design::new(y.iter().map(|_| 0.0).collect(), sigma.clone());
    probe.try_add(&[rows.iter().map(|_| 1.0).collect()]);
    let linear = both && probe.try_add(std::slice::from_ref(&nominal));
    let inverse = linear && probe.try_add(&[nominal.iter().map(|r| 1.0 / r).collect()]);
    let absolute = linear && probe.try_add(&[nominal.iter().map(|r| r.abs()).collect()]);
    // The model's columns: ℓ·(ω + W_z) and v/(ω + W_z) where both are fitted; where v is not,
    // ℓ·ω alone takes the odd part (v/ω folded in), and the even parts (ℓ·W_z and v's
    // −v·W_z/ω², of opposite signs) stay in the drift, as they are at that rate.
    let mut design = Design::new(y, sigma);
    design.try_add(&[rows.iter().map(|_| 1.0).collect()]);
    if linear {
        let column = rows
            .iter()
            .map(|r| if inverse { r.1 } else { r.0 })
            .collect();
        design.columns.push(column);
    }
    if inverse {
        design
            .columns
            .push(rows.iter().map(|r| 1.0 / r.1).collect());
    }
    if absolute {
        design
            .columns
            .push(rows.iter().map(|r| r.0.abs()).collect());
    }
    let one_way = "every position spins the same way: the spin's scale and skew, the lock-in and \
                   the scale's asymmetry cannot be told from the drift; positions spinning the \
                   other way separate them";
    let one_rate = ONE_RATE;
    if !linear {
        for name in [
            "gyro.spin.linear",
            "gyro.spin.inverse",
            "gyro.spin.absolute",
        ] {
            refuse(out, name, if both { one_rate } else { one_way });
        }
    } else {
        if !inverse {
            refuse(out, "gyro.spin.inverse", one_rate);
        }
        if !absolute {
            refuse(out, "gyro.spin.absolute", one_rate);
        }
    }
    let Some((theta, cov, _, _)) = fitted(&design) else {
        return;
    };
    estimate(out, "gyro.drift", theta[0], cov[0][0].sqrt());
    if !linear {
        return;
    }
    let mut spin = Spin {
        linear: theta[1],
        separated: inverse,
        ..Spin::default()
    };
    estimate(out, "gyro.spin.linear", theta[1], cov[1][1].sqrt());
    let mut next = 2;
    if inverse {
        spin.inverse = theta[next];
        estimate(
            out,
            "gyro.spin.inverse",
            theta[next],
            cov[next][next].sqrt(),
        );
        next += 1;
    }
    if absolute {
        spin.absolute = theta[next];
        estimate(
            out,
            "gyro.spin.absolute",
            theta[next],
            cov[next][next].sqrt(),
        );
    }
    out.correction.spin = spin;
    out.spin_separated = inverse;
}

/// The gyro's skew and scale factor from |g| and ℓ (when ℓ is the scale's alone), its lock-in
/// from v and its asymmetry from a.
fn gyro_derived(problem: &Problem, out: &mut Fit) {
    let one_rate = ONE_RATE;
    let cos_skew = problem.geometry.gyro.skew.cos();
    let (Some(gain), Some(linear)) = (
        out.get("gyro.gain").cloned(),
        out.get("gyro.spin.linear").cloned(),
    ) else {
        return;
    };
    let inverse = out.get("gyro.spin.inverse").cloned();
    let absolute = out.get("gyro.spin.absolute").cloned();
    let Some(inverse) = inverse else {
        for name in ["gyro.skew_error", "gyro.scale_factor"] {
            refuse(out, name, one_rate);
        }
        return;
    };
    let sin_skew = (problem.geometry.gyro.skew).sin();
    let (h, v) = ((1.0 + gain.value) * sin_skew, cos_skew + linear.value);
    let (sh, sv) = (gain.sigma * sin_skew, linear.sigma);
    let r2 = h * h + v * v;
    let r = r2.sqrt();
    let skew = h.atan2(v);
    let skew_sigma = ((v * sh).powi(2) + (h * sv).powi(2)).sqrt() / r2;
    let scale_sigma = ((h * sh).powi(2) + (v * sv).powi(2)).sqrt() / r;
    estimate(
        out,
        "gyro.skew_error",
        skew - problem.geometry.gyro.skew,
        skew_sigma,
    );
    estimate(out, "gyro.scale_factor", r - 1.0, scale_sigma);
    let cb = (skew).cos();
    estimate(
        out,
        "gyro.lock_in_squared",
        -2.0 * cb * inverse.value,
        2.0 * cb * inverse.sigma,
    );
    if let Some(a) = absolute {
        estimate(
            out,
            "gyro.asymmetry",
            2.0 * a.value / cb,
            2.0 * a.sigma / cb,
        );
    }
}

/// The accelerometer's tilt phasor at a known attitude, times `g·sin β₀`.
fn tilt_phasor(problem: &Problem, attitude: &Attitude) -> Phasor {
    let amplitude = problem.site.gravity() * (problem.geometry.accel.skew).sin();
    let (st, ct) = (attitude.pitch).sin_cos();
    let sg = (attitude.roll).sin();
    Phasor::new(st, sg * ct).scale(amplitude)
}

/// The accelerometer phasor block: g_a.
fn accel_phasor(problem: &Problem, positions: &[Position], out: &mut Fit) {
    let (mut y, mut sigma) = (Vec::new(), Vec::new());
    let mut t = Vec::new();
    for p in positions {
        let d = &p.solution.demodulation;
        y.extend([d.accel.in_phase, d.accel.quadrature]);
        sigma.extend([d.accel_noise.in_phase, d.accel_noise.quadrature]);
        t.push(tilt_phasor(problem, &p.attitude));
    }
    let mut design = Design::new(y, pooled(&sigma, positions, &out.rates, 2));
    let column = |turn: Phasor| -> Vec<f64> {
        t.iter()
            .flat_map(|&z| {
                let z = z * turn;
                [z.re, z.im]
            })
            .collect()
    };
    let level = t.iter().all(|z| z.norm() == 0.0)
        || !design.try_add(&[column(Phasor::ONE), column(Phasor::new(0.0, 1.0))]);
    if level {
        let why = "every position is level: the accelerometer's azimuth offset and gain need a \
                   tilted position (a degree or more of pitch or roll)";
        refuse(out, "accel.azimuth_offset", why);
        refuse(out, "accel.gain", why);
        return;
    }
    let Some((theta, cov, _, _)) = fitted(&design) else {
        return;
    };
    let g = Phasor::new(theta[0], theta[1]);
    let (offset_sigma, gain_sigma) = polar_sigma(g, &cov);
    estimate(out, "accel.azimuth_offset", -g.arg(), offset_sigma);
    estimate(out, "accel.gain", g.norm() - 1.0, gain_sigma);
    out.correction.accel_gain = g;
}

/// The accelerometer mean block: bₐ, then m, then the centripetal ρ·ω².
fn accel_mean(problem: &Problem, positions: &[Position], out: &mut Fit) {
    let nominal = problem.site.gravity() * (problem.geometry.accel.skew).cos();
    let level = |a: &Attitude| nominal * a.roll.cos() * a.pitch.cos();
    // The core's bias took g·cos β₀·cγ·cθ off at the solved tilt: put it at the known one.
    let y = positions
        .iter()
        .map(|p| p.solution.accel_bias + level(&p.solution.attitude) - level(&p.attitude))
        .collect();
    let sigma: Vec<f64> = positions
        .iter()
        .map(|p| mean_sigma(&p.solution.demodulation.accel_noise))
        .collect();
    let mut design = Design::new(y, pooled(&sigma, positions, &out.rates, 1));
    design.try_add(&[positions.iter().map(|_| 1.0).collect()]);
    let level: Vec<f64> = positions.iter().map(|p| level(&p.attitude)).collect();
    let scale = design.try_add(&[level]);
    let rates = distinct_rates(positions);
    let centripetal = design.try_add_judged(
        &[positions
            .iter()
            .map(|p| p.solution.demodulation.mean_rate.powi(2))
            .collect()],
        &[positions
            .iter()
            .map(|p| nominal_rate(p.solution.demodulation.mean_rate, &rates).powi(2))
            .collect()],
    );
    let Some((theta, cov, _, _)) = fitted(&design) else {
        return;
    };
    estimate(out, "accel.bias", theta[0], cov[0][0].sqrt());
    let tilts = "the positions' tilts differ too little: the accelerometer's skew (its mean's \
                 scale) needs positions several degrees apart in tilt";
    if !scale || cov[1][1].sqrt() > MAX_ACCEL_MEAN_SIGMA {
        refuse(out, "accel.mean_scale", tilts);
        refuse(out, "accel.skew_error", tilts);
    } else {
        estimate(out, "accel.mean_scale", theta[1], cov[1][1].sqrt());
        out.correction.accel_mean = theta[1];
        if let Some(gain) = out.get("accel.gain").cloned() {
            let skew = problem.geometry.accel.skew;
            let (h, v) = (
                (1.0 + gain.value) * (skew).sin(),
                (1.0 + theta[1]) * (skew).cos(),
            );
            let (sh, sv) = (gain.sigma * (skew).sin(), cov[1][1].sqrt() * (skew).cos());
            let r2 = h * h + v * v;
            estimate(
                out,
                "accel.skew_error",
                h.atan2(v) - skew,
                ((v * sh).powi(2) + (h * sv).powi(2)).sqrt() / r2,
            );
        }
    }
    if centripetal {
        let at = if scale { 2 } else { 1 };
        estimate(out, "accel.centripetal", theta[at], cov[at][at].sqrt());
    }
}
