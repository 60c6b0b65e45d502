//! The noise at the rotation frequency itself, from how the revolutions' own outputs spread.
//!
//! The side fit ([`crate::beside`]) measures the noise at 2…7 times the rotation frequency and
//! carries it to the heading as if it were flat. Where it is not, the σ is wrong: a vehicle's
//! sway reaches the gyro as its tilt's rate, whose spectrum rises as f² below the resonance, so
//! harmonic k holds about `2k² + 2` against the heading's 4 (and the trend spreads its slow part
//! over all of them): on the navigation-grade instrument's narrowband sway the level the σ is
//! built on holds 17 times the sway the tapered heading takes (`bench/side_level.py`), and the σ
//! is twice the error.
//!
//! From two revolutions on, the record shows the noise at the rotation frequency itself: each
//! revolution m fits its own `D_m + I_m·cos(α+δ) + Q_m·sin(α+δ)` in the estimate's window,
//! rectangular, or tapered at both ends of the revolution ([`crate::window::taper`] of the
//! angle to the revolution's nearer end). Under white noise of variance σ² a sample,
//! `x_m = (I_m, Q_m)` has covariance `σ²·C_m`, `C_m = (A⁻¹·B·A⁻¹)_IQ` of the revolution's own
//! sums (so a gap costs its revolution only the samples it removes), and with `W_m = C_m⁻¹`
//!
//! ```text
//! x̄ = (Σ W_m)⁻¹·Σ W_m·x_m,    s² = Σ (x_m − x̄)ᵀ·W_m·(x_m − x̄) / (2(M − 1))
//! ```
//!
//! is σ²·χ²_ν/ν, ν = 2(M − 1): the white-equivalent variance of what varies from revolution to
//! revolution at the rotation frequency, whatever its colour. What is the same in every
//! revolution (the signal, a platform's fixed ripple, a fixed harmonic's leak through the
//! taper) cancels. Its spectral window is each revolution's, centred on the rotation frequency:
//! on the narrowband sway it holds 0.83 of white-equivalent sway in the taper against the
//! heading's 0.56–0.65 (two to eight revolutions; `python3 bench/side_level.py` prints both), where the
//! harmonics hold 14.7. A line at the rotation frequency that stays in phase over the record (a
//! motion at twice the rotation frequency, which puts halves at ω and 3ω) is the same in every
//! revolution and cancels here too: the side fit's third-harmonic test keeps that case
//! ([`crate::beside::Solved::heading_level`]), and this module does not lower it.
//!
//! [`combine`] weighs the two levels: pooled where they agree (the white noise of a still base:
//! 12 + ν degrees of freedom), the spread's alone where they differ beyond chance.
//! The accelerometer is treated alike, in its own lock-in's phase.
//!
//! Measured (`bash bench/moving.sh 200 optimal`, 200 trials a cell, before → after; the mean
//! reported σ over the Monte Carlo σ, the fraction within ±2σ and the Monte Carlo σ): the
//! narrowband sway (case c) at four revolutions 1.80 → 1.53, 100% → 99%, 5.51′ → 4.77′; at
//! eight 1.90 → 1.28, 100% → 95.5%, 3.70′ → 3.19′ (the σ also chooses the window, which now
//! keeps the taper where the sway leaks through the rectangular one). The still base, the
//! sway's tones, vibration: within their standard errors of before. One case pays: a base
//! rocking near twice the rotation frequency (case e), whose records without a visible
//! third-harmonic line now take the spread's σ, which sees the rocking's whole band around the
//! rotation frequency where the record's own heading error, the line's twin, is weak: at eight
//! revolutions 94% → 99.5% within ±2σ (conservative; before, those records' σ was 1.6 times
//! short of their error). Below four revolutions the spread only raises a σ it stands far above
//! ([`ALONE_DOF`], [`RAISE_Z`]): the two-revolution rows move within their standard errors.

use crate::beside::{COVERAGE, FREE};
use crate::lockin::invert;
use crate::window::Window;

/// A revolution's fit: D, I, Q.
const TERMS: usize = 3;

/// A revolution's sums over the samples of its own taper's two ramps, in the side fit's basis
/// (1, cos, sin of the gyro's α + δ; [`crate::beside::basis`]): `Σ (w − 1)·x·xᵀ`,
/// `Σ (w² − 1)·x·xᵀ` and each channel's `Σ (w − 1)·x·(y − y_o)`, w the taper's weight at the
/// angle to the revolution's nearer end. Added to the revolution's unweighted sums they are its
/// tapered fit's.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Ramps {
    /// Σ (w − 1)·x·xᵀ.
    pub gram: [[f64; TERMS]; TERMS],
    /// Σ (w² − 1)·x·xᵀ.
    pub squared: [[f64; TERMS]; TERMS],
    /// The gyro's and the accelerometer's Σ (w − 1)·x·(y − y_o).
    pub values: [[f64; TERMS]; 2],
}

impl Ramps {
    /// Adds a sample of regressors `x` (1, cos, sin), readings `y` (gyro, accelerometer, less
    /// the run's first) and taper weight `w`: `(w − 1)·x·xᵀ`, `(w² − 1)·x·xᵀ` and each
    /// channel's `x·((w − 1)·y)`, as the side fit's taper sums weigh a sample.
    #[inline(always)]
    pub fn add(&mut self, x: &[f64; TERMS], y: (f64, f64), w: f64) {
        let (w1, w2) = (w - 1.0, w * w - 1.0);
        let (g, a) = (w1 * y.0, w1 * y.1);
        for (i, xi) in x.iter().enumerate() {
            let (wx, sx) = (w1 * xi, w2 * xi);
            for (j, xj) in x.iter().enumerate() {
                self.gram[i][j] += wx * xj;
                self.squared[i][j] += sx * xj;
            }
            self.values[0][i] += xi * g;
            self.values[1][i] += xi * a;
        }
    }
}

/// One revolution's own (I, Q) and their white-noise weight `W = C⁻¹` (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn {
    /// (I, Q).
    pub x: [f64; 2],
    /// W, the inverse of their covariance over the white noise's variance a sample.
    pub weight: [[f64; 2]; 2],
}

/// A revolution's fit in `window`: `gram` its unweighted `Σ x·xᵀ`, `values` a channel's
/// unweighted `Σ x·(y − y_o)`, `ramps` the taper's corrections and the channel (0 the gyro, 1
/// the accelerometer). None where its samples do not determine it.
pub fn turn(
    gram: &[[f64; TERMS]; TERMS],
    values: &[f64; TERMS],
    ramps: &Ramps,
    channel: usize,
    window: Window,
) -> Option<Turn> {
    let (a, b, y) = match window {
        Window::Tapered => {
            let sum = |m: &[[f64; TERMS]; TERMS]| {
                core::array::from_fn(|i| core::array::from_fn(|j| gram[i][j] + m[i][j]))
            };
            let y = core::array::from_fn(|i| values[i] + ramps.values[channel][i]);
            (sum(&ramps.gram), sum(&ramps.squared), y)
        }
        _ => (*gram, *gram, *values),
    };
    let inverse = invert(&a, TERMS)?;
    let theta: [f64; TERMS] =
        core::array::from_fn(|i| (0..TERMS).map(|j| inverse[i][j] * y[j]).sum::<f64>());
    // C = A⁻¹·B·A⁻¹ on I and Q.
    let c = |i: usize, j: usize| {
        let mut v = 0.0;
        for (k, row) in b.iter().enumerate() {
            for (l, b) in row.iter().enumerate() {
                v += inverse[i][k] * b * inverse[l][j];
            }
        }
        v
    };
    let (cii, ciq, cqq) = (c(1, 1), c(1, 2), c(2, 2));
    let det = cii * cqq - ciq * ciq;
    let ok = det > 0.0 && det.is_finite() && theta.iter().all(|t| t.is_finite());
    ok.then(|| Turn {
        x: [theta[1], theta[2]],
        weight: [[cqq / det, -ciq / det], [-ciq / det, cii / det]],
    })
}

/// The running sums of the revolutions' turns, for the fit `x_m = a + b·t_m` (t_m the turn's
/// count from 0): `Σ dᵀ·W·d`, `Σ W·tᵏ` (k = 0, 1, 2), `Σ tᵏ·W·d` (k = 0, 1) and their count,
/// d = x − x_o taken from the first revolution's x (so that the spread does not cancel
/// against a large signal).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Spread {
    origin: Option<[f64; 2]>,
    quadratic: f64,
    weight: [[[f64; 2]; 2]; 3],
    linear: [[f64; 2]; 2],
    count: u32,
}

/// A white-equivalent noise variance a sample and its degrees of freedom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Level {
    /// The variance.
    pub variance: f64,
    /// Its degrees of freedom.
    pub dof: f64,
}

impl Level {
    /// The σ a sample that makes ±2σ of the heading hold 95.45% where this variance is estimated
    /// ([`coverage`]).
    pub fn sigma(&self) -> f64 {
        coverage(self.dof) * libm::sqrt(self.variance.max(0.0))
    }
}

/// The F(2, ν) ratio beyond which the turns' trend is taken to be real ([`Spread::level`]):
/// its upper 1% point, `(ν/2)·(0.01^(−2/ν) − 1)` exactly (F(2, ν)'s tail is `(1 + 2f/ν)^(−ν/2)`).
fn trend_f(dof: f64) -> f64 {
    0.5 * dof * (libm::pow(0.01, -2.0 / dof) - 1.0)
}

impl Spread {
    /// Adds a revolution's turn.
    pub fn add(&mut self, turn: &Turn) {
        let o = *self.origin.get_or_insert(turn.x);
        let d = [turn.x[0] - o[0], turn.x[1] - o[1]];
        let w = &turn.weight;
        let wd = [
            w[0][0] * d[0] + w[0][1] * d[1],
            w[1][0] * d[0] + w[1][1] * d[1],
        ];
        let t = f64::from(self.count);
        self.quadratic += d[0] * wd[0] + d[1] * wd[1];
        for (i, (row, wd)) in w.iter().zip(wd).enumerate() {
            self.linear[0][i] += wd;
            self.linear[1][i] += t * wd;
            for (j, w) in row.iter().enumerate() {
                // Σ tᵏ·W, k = 0, 1, 2.
                for (k, power) in [1.0, t, t * t].into_iter().enumerate() {
                    self.weight[k][i][j] += power * w;
                }
            }
        }
        self.count += 1;
    }

    /// The residual `Σ dᵀ·W·d − θᵀ·h` of the weighted fit of a constant (`terms` 2) or a line
    /// (`terms` 4) to the turns, h the fit's right side; None if it is not determined.
    fn residual(&self, terms: usize) -> Option<f64> {
        let mut a = [[0.0; 4]; 4];
        let mut h = [0.0; 4];
        for p in 0..terms / 2 {
            for q in 0..terms / 2 {
                for i in 0..2 {
                    for j in 0..2 {
                        a[2 * p + i][2 * q + j] = self.weight[p + q][i][j];
                    }
                }
            }
            h[2 * p] = self.linear[p][0];
            h[2 * p + 1] = self.linear[p][1];
        }
        let inverse = invert(&a, terms)?;
        let mut explained = 0.0;
        for i in 0..terms {
            for j in 0..terms {
                explained += h[i] * inverse[i][j] * h[j];
            }
        }
        let r = (self.quadratic - explained).max(0.0);
        r.is_finite().then_some(r)
    }

    /// `s²` and ν (module docs); None below two revolutions. From three revolutions on, where the
    /// turns' (I, Q) drift along a line beyond chance (the line's two terms against the rest,
    /// F(2, ν − 2) beyond its 1% point): s² about the line, of ν − 2 degrees of freedom. A
    /// vehicle turning steadily, an encoder's scale off (its phase slipping) or a tilt settling
    /// moves the signal along the record, which is no noise of its mean (the weighted mean of a
    /// line is its value at the record's middle), and which the solver's checks name.
    pub fn level(&self) -> Option<Level> {
        if self.count < 2 {
            return None;
        }
        let plain = self.residual(2)?;
        let dof = 2.0 * f64::from(self.count - 1);
        let level = Level {
            variance: plain / dof,
            dof,
        };
        if self.count < 3 {
            return Some(level);
        }
        let Some(about) = self.residual(4) else {
            return Some(level);
        };
        let rest = dof - 2.0;
        let f = 0.5 * (plain - about) / (about / rest);
        Some(if f > trend_f(rest) {
            Level {
                variance: about / rest,
                dof: rest,
            }
        } else {
            level
        })
    }
}

/// The fewest degrees of freedom with which the spread's level counts as the harmonics' peer
/// (four revolutions). With two or four degrees of freedom a σ is too loose to lower one, or to
/// raise it at the 5% gate: on the navigation-grade vehicle's two revolutions (its sway's
/// tones) the spread gated so, χ² of two degrees of freedom, raised some records' σ tenfold and
/// moved the window's choice to worse records (200 trials: 93.5% within 2σ, the largest error
/// 22.5′ against 95.5% and 16.7′ without it). Below it the spread only raises the σ, where it
/// stands above the harmonics' beyond [`RAISE_Z`].
pub const ALONE_DOF: f64 = 6.0;

/// The one-sided normal quantile (1%) beyond which a spread of fewer than [`ALONE_DOF`]
/// degrees of freedom raises the σ ([`combine`]): Paulson's z of `s_n²/s_h²` as F(ν, 12), whose
/// exact 1% points (6.93 for ν = 2, 5.41 for 4) it puts at 2.325 and 2.320. On white noise 1% of
/// two- and three-revolution records take the spread's loose σ; at 0.1% a yawing base (below)
/// had 57% of its headings within 2σ at two revolutions, at 1% 71%.
pub const RAISE_Z: f64 = 2.326_348;

/// The two-sided normal quantile beyond which the harmonics' level and the spread's are taken to
/// disagree ([`combine`]): 5%.
pub const GATE_Z: f64 = 1.959_964;

/// The level a channel's σ is carried with: the harmonics' white-equivalent σ (of [`FREE`]
/// degrees of freedom, [`crate::beside::Solved::white_equivalent`]) and the spread's level, if
/// any:
///
/// - where the ratio of their variances `F = s_h²/s_n²` is within chance of 1 (Paulson's normal
///   approximation of F(12, ν), `|z| ≤` [`GATE_Z`]), both measure one noise: their pooled
///   variance, `(12·s_h² + ν·s_n²)/(12 + ν)` of 12 + ν degrees of freedom;
/// - where they differ beyond chance, the noise is not flat around the rotation frequency and the
///   spread is where the heading is: `s_n²` of ν degrees of freedom;
///
/// each from [`ALONE_DOF`] on. Below it the harmonics' own, unless the spread stands above them
/// beyond chance at 1% ([`RAISE_Z`], the same z of `s_n²/s_h²` as F(ν, 12)): then the spread's,
/// of its few degrees of freedom. Noise at the rotation frequency that its neighbours do not
/// show is what no other check of the record sees: a base yawing near the rotation frequency
/// (2″ rms from 0.01 to 0.02 Hz on the navigation-grade instrument, whose gyro reads the yaw's
/// rate there as the Earth's; 200 trials) had 35% of its headings within 2σ at four
/// revolutions (error σ 20.7′ against a mean σ of 5.0′), 90.5% with the spread; 37% at two,
/// 71% with the raise.
///
/// Paulson's z, with `a = 2/(9·12)` and `b = 2/(9ν)`:
///
/// ```text
/// z = ((1 − b)·F^{1/3} − (1 − a)) / √(a + b·F^{2/3})
/// ```
pub fn combine(harmonics: f64, spread: Option<Level>) -> Level {
    let own = Level {
        variance: harmonics * harmonics,
        dof: FREE as f64,
    };
    let Some(near) = spread.filter(|l| l.variance > 0.0) else {
        return own;
    };
    if near.dof < ALONE_DOF {
        let raised = paulson(near.variance / own.variance, near.dof, own.dof) > RAISE_Z;
        return if raised { near } else { own };
    }
    let z = paulson(own.variance / near.variance, own.dof, near.dof);
    if z.abs() <= GATE_Z {
        let dof = own.dof + near.dof;
        Level {
            variance: (own.dof * own.variance + near.dof * near.variance) / dof,
            dof,
        }
    } else {
        near
    }
}

/// Paulson's normal approximation of a ratio `f` of variances distributed as F(d1, d2)
/// ([`combine`]).
fn paulson(f: f64, d1: f64, d2: f64) -> f64 {
    let (a, b) = (2.0 / (9.0 * d1), 2.0 / (9.0 * d2));
    let cube = libm::cbrt(f);
    ((1.0 - b) * cube - (1.0 - a)) / libm::sqrt(a + b * cube * cube)
}

/// The factor that makes ±2σ hold 95.45% (the normal law's 2σ) when σ's square has `dof`
/// degrees of freedom: `t_ν(Φ(2))/2`, Student's t quantile at 0.97725, by its Cornish–Fisher
/// expansion in 1/ν about the normal quantile z = 2 (Abramowitz & Stegun 26.7.5):
///
/// ```text
/// t = z + g₁/ν + g₂/ν² + g₃/ν³ + g₄/ν⁴,   g₁ = (z³ + z)/4,   g₂ = (5z⁵ + 16z³ + 3z)/96,
/// g₃ = (3z⁷ + 19z⁵ + 17z³ − 15z)/384,   g₄ = (79z⁹ + 776z⁷ + 1482z⁵ − 1920z³ − 945z)/92160
/// ```
///
/// (within 10⁻⁴ of the quantile from ν = 6 on; 3% low at ν = 2). For the side fit's own 12 degrees of freedom it is
/// [`COVERAGE`], the quantile by bisection, exactly.
pub fn coverage(dof: f64) -> f64 {
    if dof == FREE as f64 {
        return COVERAGE;
    }
    student(2.0, dof) / 2.0
}

/// Student's t quantile with `dof` degrees of freedom at the normal quantile z, by the
/// Cornish–Fisher series of [`coverage`].
fn student(z: f64, dof: f64) -> f64 {
    let p = |k: i32| libm::pow(z, f64::from(k));
    let g1 = (p(3) + z) / 4.0;
    let g2 = (5.0 * p(5) + 16.0 * p(3) + 3.0 * z) / 96.0;
    let g3 = (3.0 * p(7) + 19.0 * p(5) + 17.0 * p(3) - 15.0 * z) / 384.0;
    let g4 = (79.0 * p(9) + 776.0 * p(7) + 1482.0 * p(5) - 1920.0 * p(3) - 945.0 * z) / 92160.0;
    let v = dof;
    z + g1 / v + g2 / (v * v) + g3 / (v * v * v) + g4 / (v * v * v * v)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The series against published quantiles of Student's t at 0.975 (z = 1.959964; A&S
    /// table 26.10: 2.446912 at ν = 6, 2.228139 at 10, 2.042272 at 30), and at 0.97725 against
    /// [`COVERAGE`]'s bisection at 12 degrees of freedom (2.23135).
    #[test]
    fn the_coverage_is_students() {
        let z = 1.959_964;
        for (dof, t) in [(6.0, 2.446_912), (10.0, 2.228_139), (30.0, 2.042_272)] {
            let s = student(z, dof);
            assert!((s - t).abs() < 1e-4 * t, "{dof}: {s} against {t}");
        }
        assert!((student(2.0, 12.0) - 2.231_35).abs() < 2e-5);
        assert_eq!(coverage(12.0), COVERAGE);
        // Large ν: the normal's 2σ; and it falls with ν.
        assert!((coverage(1e9) - 1.0).abs() < 1e-8);
        let mut last = f64::INFINITY;
        for dof in [2.0, 4.0, 6.0, 10.0, 14.0, 30.0, 100.0] {
            let c = coverage(dof);
            assert!(c < last && c > 1.0, "{dof}: {c}");
            last = c;
        }
    }

    /// Two revolutions of known (I, Q) and unit weights: s² is half the squared difference over
    /// ν = 2, and a third identical revolution leaves the sum of squares and adds two degrees
    /// of freedom.
    #[test]
    fn the_spread_of_hand_made_turns() {
        let unit = [[1.0, 0.0], [0.0, 1.0]];
        let mut s = Spread::default();
        assert!(s.level().is_none());
        s.add(&Turn {
            x: [1.0, 2.0],
            weight: unit,
        });
        s.add(&Turn {
            x: [3.0, 2.0],
            weight: unit,
        });
        // Mean (2, 2); Σ|x − x̄|² = 1 + 1 = 2; ν = 2.
        let l = s.level().unwrap();
        assert!((l.variance - 1.0).abs() < 1e-15 && l.dof == 2.0, "{l:?}");
        s.add(&Turn {
            x: [2.0, 2.0],
            weight: unit,
        });
        let l = s.level().unwrap();
        assert!((l.variance - 0.5).abs() < 1e-15 && l.dof == 4.0, "{l:?}");
        // Weights scale each revolution's share: a revolution of twice the weight (half the
        // variance) pulls the mean to it; Σ w·d² about the weighted mean.
        let mut s = Spread::default();
        s.add(&Turn {
            x: [0.0, 0.0],
            weight: [[2.0, 0.0], [0.0, 2.0]],
        });
        s.add(&Turn {
            x: [3.0, 0.0],
            weight: unit,
        });
        // x̄ = 1: 2·1 + 1·4 = 6, over ν = 2.
        assert!((s.level().unwrap().variance - 3.0).abs() < 1e-12);
    }

    /// Turns along a line: their spread about it, with two degrees of freedom fewer, where the
    /// line stands out; a turn's scatter about a constant where it does not.
    #[test]
    fn a_trend_of_the_turns_is_not_noise() {
        let unit = [[1.0, 0.0], [0.0, 1.0]];
        let wobble = [0.1, -0.1, 0.1, -0.1, 0.1, -0.1];
        let mut line = Spread::default();
        let mut flat = Spread::default();
        for (m, e) in wobble.iter().enumerate() {
            let x = [m as f64 + e, 2.0 * m as f64 - e];
            line.add(&Turn { x, weight: unit });
            flat.add(&Turn {
                x: [*e, -*e],
                weight: unit,
            });
        }
        let (l, f) = (line.level().unwrap(), flat.level().unwrap());
        assert_eq!((l.dof, f.dof), (8.0, 10.0));
        // By hand: about a constant, Σ 2e² = 0.12 over ν = 10. About the best line, each
        // coordinate keeps the wobble less its linear part: Σ(m − 2.5)·e = −0.3 and
        // Σ(m − 2.5)² = 17.5, so 0.06 − 0.09/17.5 each, over ν = 8 (the line stands out).
        assert!((f.variance - 0.012).abs() < 1e-15, "{f:?}");
        let about = 2.0 * (0.06 - 0.09 / 17.5) / 8.0;
        assert!((l.variance - about).abs() < 1e-12, "{l:?} against {about}");
        // The 1% point of F(2, ν) against its tail's closed form.
        for dof in [2.0, 4.0, 12.0] {
            let t = trend_f(dof);
            let tail = libm::pow(1.0 + 2.0 * t / dof, -dof / 2.0);
            assert!((tail - 0.01).abs() < 1e-12, "{dof}: {tail}");
        }
    }

    /// The gate: equal levels pool, levels far apart give way to the spread's, from
    /// [`ALONE_DOF`] on.
    #[test]
    fn the_levels_combine() {
        let near = |variance, dof| Some(Level { variance, dof });
        let l = combine(1.0, near(1.0, 14.0));
        assert_eq!((l.variance, l.dof), (1.0, 26.0));
        let l = combine(3.0, near(1.0, 14.0));
        assert_eq!((l.variance, l.dof), (1.0, 14.0));
        // A spread far above the harmonics is kept.
        let l = combine(1.0, near(100.0, 6.0));
        assert_eq!((l.variance, l.dof), (100.0, 6.0));
        // Below six degrees of freedom the spread only raises the σ, beyond F(4, 12)'s 1%
        // point (5.41): 5 times the harmonics' does not, 6 times does.
        for v in [0.01, 1.0, 5.0 * 9.0] {
            let l = combine(3.0, near(v, 4.0));
            assert_eq!((l.variance, l.dof), (9.0, 12.0));
        }
        let l = combine(3.0, near(6.0 * 9.0, 4.0));
        assert_eq!((l.variance, l.dof), (54.0, 4.0));
        // No spread: the harmonics' own.
        let l = combine(2.0, None);
        assert_eq!((l.variance, l.dof), (4.0, 12.0));
    }

    /// Paulson's gate against F(12, 14)'s 97.5% point (3.0502; Biometrika Tables for
    /// Statisticians, table 18): just inside it the levels pool, just outside they do not.
    #[test]
    fn the_gate_is_f_at_five_percent() {
        let near = Some(Level {
            variance: 1.0,
            dof: 14.0,
        });
        let pooled = |f: f64| combine(libm::sqrt(f), near).dof == 26.0;
        assert!(pooled(2.95) && !pooled(3.15));
    }

    /// The spread of white noise is its variance, in both windows: 400 records of eight
    /// revolutions of 360 samples, a sinusoid plus unit white noise (Box–Muller on a fixed
    /// xorshift), each revolution's sums (the taper's ramps at both of its ends) to [`turn`].
    /// s² is χ²_ν/ν a record, ν = 14 (12 where its trend stands out, 1% of records: at most
    /// 3.5% of 400, 5 binomial SE above), of SE √(2/14) = 0.378, so the mean of 400 has SE
    /// 0.0189: within 4 SE of 1 (measured 0.990 rectangular, 1.015 tapered). What it cannot
    /// tell: the taper's sandwich `A⁻¹·B·A⁻¹` from `A⁻¹` alone, which gives 0.983 (the taper
    /// costs a revolution little); `a_turn_fits_a_sinusoid` checks the weights themselves.
    #[test]
    fn white_noise_spreads_by_its_variance() {
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            ((state >> 11) as f64 + 0.5) / (1u64 << 53) as f64
        };
        let mut gauss = move || {
            let (u, v) = (uniform(), uniform());
            libm::sqrt(-2.0 * libm::log(u)) * libm::cos(core::f64::consts::TAU * v)
        };
        let n = 360;
        for window in [Window::Rectangular, Window::Tapered] {
            let (mut total, mut detrended) = (0.0, 0);
            let records = 400;
            for _ in 0..records {
                let mut spread = Spread::default();
                for _ in 0..8 {
                    let (mut gram, mut values) = ([[0.0; 3]; 3], [0.0; 3]);
                    let mut ramps = Ramps::default();
                    for k in 0..n {
                        let a = core::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
                        let x = [1.0, libm::cos(a), libm::sin(a)];
                        let y = 0.7 + 3.0 * x[1] + 1.0 * x[2] + gauss();
                        let d = a.min(core::f64::consts::TAU - a);
                        let w = crate::window::taper(d);
                        if w < 1.0 {
                            ramps.add(&x, (y, 0.0), w);
                        }
                        for i in 0..3 {
                            values[i] += x[i] * y;
                            for j in 0..3 {
                                gram[i][j] += x[i] * x[j];
                            }
                        }
                    }
                    spread.add(&turn(&gram, &values, &ramps, 0, window).unwrap());
                }
                let level = spread.level().unwrap();
                assert!(level.dof == 14.0 || level.dof == 12.0, "{level:?}");
                detrended += usize::from(level.dof == 12.0);
                total += level.variance;
            }
            let mean = total / records as f64;
            assert!((mean - 1.0).abs() < 4.0 * 0.0189, "{window:?}: {mean}");
            assert!(
                detrended <= 14,
                "{window:?}: {detrended} of {records} detrended"
            );
        }
    }

    /// A revolution's fit on a noise-free sinusoid gives its I and Q, in both windows; the
    /// rectangular window's covariance is A⁻¹'s block.
    #[test]
    fn a_turn_fits_a_sinusoid() {
        let n = 720;
        let (mut gram, mut values) = ([[0.0; 3]; 3], [0.0; 3]);
        let mut ramps = Ramps::default();
        for k in 0..n {
            let a = core::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            let x = [1.0, libm::cos(a), libm::sin(a)];
            let y = 0.3 + 2.0 * x[1] - 0.5 * x[2];
            let d = a.min(core::f64::consts::TAU - a);
            let w = crate::window::taper(d);
            for i in 0..3 {
                values[i] += x[i] * y;
                ramps.values[0][i] += (w - 1.0) * x[i] * y;
                for j in 0..3 {
                    gram[i][j] += x[i] * x[j];
                    ramps.gram[i][j] += (w - 1.0) * x[i] * x[j];
                    ramps.squared[i][j] += (w * w - 1.0) * x[i] * x[j];
                }
            }
        }
        for window in [Window::Rectangular, Window::Tapered] {
            let t = turn(&gram, &values, &ramps, 0, window).unwrap();
            assert!((t.x[0] - 2.0).abs() < 1e-12 && (t.x[1] + 0.5).abs() < 1e-12);
        }
        // Rectangular, uniform samples: C = diag(2/n) on I and Q, W = n/2.
        let t = turn(&gram, &values, &ramps, 0, Window::Rectangular).unwrap();
        assert!((t.weight[0][0] - n as f64 / 2.0).abs() < 1e-9 && t.weight[0][1].abs() < 1e-9);
        // The taper's C = A⁻¹·B·A⁻¹ against NumPy's weighted least squares of the same 720
        // samples (`H = (XᵀWX)⁻¹XᵀW`, `C = H·Hᵀ`): I's variance 1.195405 and Q's 1.004581
        // times the rectangular window's (the taper at both ends of a revolution leans on
        // cos α, which peaks there), uncorrelated.
        let tapered = turn(&gram, &values, &ramps, 0, Window::Tapered).unwrap();
        let (i, q) = (
            t.weight[0][0] / tapered.weight[0][0],
            t.weight[1][1] / tapered.weight[1][1],
        );
        assert!(
            (i - 1.195_405).abs() < 1e-6 && (q - 1.004_581).abs() < 1e-6,
            "{i} {q}"
        );
        assert!(tapered.weight[0][1].abs() < 1e-9 * tapered.weight[0][0]);
    }
}
