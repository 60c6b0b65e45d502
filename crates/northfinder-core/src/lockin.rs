//! The digital lock-in amplifier, in the angle domain.
//!
//! For a signal s(α) over m whole revolutions the lock-in measures (DESIGN.md §4)
//!
//! ```text
//! I = (1/(mπ)) ∫ s·cos α dα      Q = (1/(mπ)) ∫ s·sin α dα      D = (1/(2πm)) ∫ s dα
//! ```
//!
//! so that `s = D + I·cos α + Q·sin α` is recovered exactly. The paper's square-wave references
//! sgn(cos α), sgn(sin α) switch whenever the encoder crosses a multiple of 90°; they pick up 4/π of
//! a sinusoid's amplitude per unit of reference, so their sums are scaled by π/4 instead of 1/π.
//!
//! # Quadrature
//!
//! Each sample k stands for its own arc of the circle (half-way to each neighbour). On that arc the
//! signal is taken as its Taylor polynomial `s(α) ≈ s_k + s'_k·(α − α_k) + ½·s''_k·(α − α_k)²`, with
//! `s'_k`, `s''_k` the three-point differences of the neighbouring samples, and each reference r is
//! integrated over the arc exactly:
//!
//! ```text
//! ∫_arc s·r dα ≈ s_k·M₀ + s'_k·M₁ + ½·s''_k·M₂,     Mⱼ = ∫_arc (α − α_k)ʲ · r dα
//! ```
//!
//! This handles the DESIGN.md §4 traps: a square wave's switch inside an arc is integrated exactly
//! (no straddling bias), unequal angle steps weigh each sample by its own arc, an arc cut by a
//! revolution boundary contributes only its inside part, and the mean is removed before the
//! reference is applied (so the gyro's large constant part cannot leak through an unbalanced
//! reference). The slope and curvature terms remove the second-order biases that a piecewise-
//! constant treatment leaves (a relative amplitude error of (dα/2)² from each square-wave switch,
//! (dα/2)²/6 from a sine reference averaged over the arcs), so a noise-free record is solved to
//! round-off; on noise they only reweigh neighbouring samples by O(dα²), which costs no variance.
//!
//! [`Lockin`] is the configuration (which reference, at which phase); [`LockinSums`] is the running
//! state it is applied to, as in quartiq idsp's `Lockin`.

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

/// A piece of one sample's arc: from angle `from` to angle `to` (either order), for the sample at
/// angle `centre`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// Start of the piece, rad (encoder angle, unwrapped).
    pub from: f64,
    /// End of the piece, rad.
    pub to: f64,
    /// The sample's own angle α_k, rad.
    pub centre: f64,
}

/// The moments `Mⱼ = ∫ (α − α_k)ʲ·r dα`, j = 0, 1, 2, of a reference over a piece (positive
/// measure).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Moments {
    zeroth: f64,
    first: f64,
    second: f64,
}

impl Moments {
    /// `∫ s·r dα` for the sample's Taylor polynomial.
    fn integrate(&self, s: &Local) -> f64 {
        s.value * self.zeroth + s.slope * self.first + 0.5 * s.curvature * self.second
    }

    /// The moments of ±1 over [u, v] about c: `±(wʲ⁺¹ − uʲ⁺¹)/(j+1)` with w, u taken from c.
    fn constant(sign: f64, u: f64, v: f64, c: f64) -> Self {
        let (a, b) = (u - c, v - c);
        let w = v - u;
        Self {
            zeroth: sign * w,
            first: sign * w * 0.5 * (a + b),
            second: sign * w * (a * a + a * b + b * b) * (1.0 / 3.0),
        }
    }

    fn add(&mut self, o: &Self) {
        self.zeroth += o.zeroth;
        self.first += o.first;
        self.second += o.second;
    }

    /// `sign` (±1) times these.
    fn scaled(&self, sign: f64) -> Self {
        Self {
            zeroth: sign * self.zeroth,
            first: sign * self.first,
            second: sign * self.second,
        }
    }

    /// Adds `sign` (±1) times another.
    fn add_signed(&mut self, sign: f64, o: &Self) {
        self.zeroth += sign * o.zeroth;
        self.first += sign * o.first;
        self.second += sign * o.second;
    }
}

/// A sample's value and its local derivatives in α: value, ds/dα, d²s/dα².
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Local {
    /// s_k.
    pub value: f64,
    /// ds/dα at the sample.
    pub slope: f64,
    /// d²s/dα² at the sample.
    pub curvature: f64,
}

/// Moments of the constant, the cos-type and the sin-type references over a piece
/// ([`Lockin::moments`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PieceMoments {
    one: Moments,
    cos: Moments,
    sin: Moments,
}

/// The running sums of one channel's lock-in.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct LockinSums {
    /// Σ M₀ of the constant reference: the angle covered, rad.
    pub weight: f64,
    /// Σ (s·M₀ + s'·M₁) of the constant reference: ∫ s dα.
    pub mean: f64,
    /// ∫ s·r_c dα.
    pub cos: f64,
    /// ∫ s·r_s dα.
    pub sin: f64,
    /// ∫ r_c dα (zero over whole revolutions; kept to remove the mean exactly).
    pub cos_weight: f64,
    /// ∫ r_s dα.
    pub sin_weight: f64,
    /// Σ (∫_piece r_c dα)²: with white noise of variance σ² on each sample, the variance of
    /// `cos` is σ² times this.
    pub cos_energy: f64,
    /// Σ (∫_piece r_s dα)².
    pub sin_energy: f64,
    /// The trend's sums, each piece taken at its sample's time τ (from the run's first sample):
    /// Σ τ·∫s dα, Σ τ·∫dα, Σ τ²·∫dα, Σ τ·∫r_c dα, Σ τ·∫r_s dα ([`Lockin::demodulate_linear`]).
    pub trend: [f64; 5],
}

/// A demodulated channel: `s ≈ mean + in_phase·cos(α+δ) + quadrature·sin(α+δ)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Demodulated {
    /// In-phase part I (amplitude of cos).
    pub in_phase: f64,
    /// Quadrature part Q (amplitude of sin).
    pub quadrature: f64,
    /// Mean D over the covered angle.
    pub mean: f64,
}

impl Lockin {
    /// Adds a piece of a sample's arc, for the sample's value and local derivatives, to the sums;
    /// `tau` is the sample's time from the run's first sample, for the trend's sums (None: the
    /// trend is not summed).
    pub fn accumulate(&self, sums: &mut LockinSums, piece: &Piece, s: &Local, tau: Option<f64>) {
        self.accumulate_moments(sums, &self.moments(piece), s, tau);
    }

    /// [`Lockin::accumulate`] with the piece's reference moments already computed
    /// ([`Lockin::moments`]): channels that share a reference and a phase share them.
    #[inline]
    pub fn accumulate_moments(
        &self,
        sums: &mut LockinSums,
        m: &PieceMoments,
        s: &Local,
        tau: Option<f64>,
    ) {
        let mean = m.one.integrate(s);
        if let Some(tau) = tau {
            let t = &mut sums.trend;
            t[0] += tau * mean;
            t[1] += tau * m.one.zeroth;
            t[2] += tau * tau * m.one.zeroth;
            t[3] += tau * m.cos.zeroth;
            t[4] += tau * m.sin.zeroth;
        }
        sums.weight += m.one.zeroth;
        sums.mean += mean;
        sums.cos += m.cos.integrate(s);
        sums.sin += m.sin.integrate(s);
        sums.cos_weight += m.cos.zeroth;
        sums.sin_weight += m.sin.zeroth;
        sums.cos_energy += m.cos.zeroth * m.cos.zeroth;
        sums.sin_energy += m.sin.zeroth * m.sin.zeroth;
    }

    /// The standard deviations of the in-phase and quadrature parts when each sample carries
    /// independent noise of standard deviation `sigma`: `σ_I = gain·σ·√(Σ M₀,c²)` (and likewise
    /// for Q), exact for either reference (for the sine over n equal arcs it is σ·√(2/n); the
    /// square wave's is π/(2√2) times that).
    pub fn noise(&self, sums: &LockinSums, sigma: f64) -> (f64, f64) {
        let gain = self.gain(sums);
        (
            gain * sigma * libm::sqrt(sums.cos_energy),
            gain * sigma * libm::sqrt(sums.sin_energy),
        )
    }

    /// The normalisation of I and Q: π/2 ÷ weight for the square wave (whose per-revolution
    /// correlation with cos is 4), 2 ÷ weight for the sine (whose is π).
    fn gain(&self, sums: &LockinSums) -> f64 {
        let per_weight = match self.reference {
            Reference::Square => FRAC_PI_2,
            Reference::Sine => 2.0,
        };
        per_weight / sums.weight
    }

    /// The demodulated channel from its sums: the mean D, then I and Q of the mean-removed signal,
    /// normalised so that a unit sinusoid gives a unit amplitude (π/2 ÷ weight for the square wave,
    /// whose per-revolution correlation with cos is 4; 2 ÷ weight for the sine, whose is π).
    pub fn demodulate(&self, sums: &LockinSums) -> Demodulated {
        let mean = sums.mean / sums.weight;
        let gain = self.gain(sums);
        Demodulated {
            in_phase: gain * (sums.cos - mean * sums.cos_weight),
            quadrature: gain * (sums.sin - mean * sums.sin_weight),
            mean,
        }
    }

    /// The least-squares fit of `s = D + E·τ + I·r_c + Q·r_s` over the sums (sine reference:
    /// over whole revolutions ∫r_c² = ∫r_s² = W/2 and ∫r_c·r_s = 0 exactly), the mean and a linear
    /// drift estimated jointly with the once-per-revolution signal, so that a drifting sensor's
    /// trend, which the sine window picks up, does not enter I and Q. Returns the demodulated
    /// channel (its `mean` the fitted line's angle-weighted mean, D + E·∫τ dα/W, comparable with
    /// the plain lock-in's) and the factors by which I's and Q's variances exceed the plain
    /// lock-in's on white noise, `(G⁻¹)_II·W/2` and `(G⁻¹)_QQ·W/2` (the price of the trend: 2.5
    /// in Q's variance over one revolution, 1.2 over two). For the square wave, whose references
    /// are not an orthonormal basis, this would not be a least-squares fit: None.
    pub fn demodulate_linear(&self, sums: &LockinSums) -> Option<(Demodulated, (f64, f64))> {
        if self.reference != Reference::Sine {
            return None;
        }
        let w = sums.weight;
        let [ts, t1, t2, tc, tsn] = sums.trend;
        let g = [
            [w, t1, sums.cos_weight, sums.sin_weight],
            [t1, t2, tc, tsn],
            [sums.cos_weight, tc, 0.5 * w, 0.0],
            [sums.sin_weight, tsn, 0.0, 0.5 * w],
        ];
        let rhs = [sums.mean, ts, sums.cos, sums.sin];
        let inverse = invert4(&g)?;
        let p: [f64; 4] =
            core::array::from_fn(|i| (0..4).map(|j| inverse[i][j] * rhs[j]).sum::<f64>());
        Some((
            Demodulated {
                mean: p[0] + p[1] * t1 / w,
                in_phase: p[2],
                quadrature: p[3],
            },
            (inverse[2][2] * 0.5 * w, inverse[3][3] * 0.5 * w),
        ))
    }

    /// The moments of this lock-in's references (and of the constant) over a piece (inlined: the
    /// sine's, a call away, cost a sixth of the streaming core's time, measured).
    #[inline(always)]
    pub fn moments(&self, piece: &Piece) -> PieceMoments {
        let (lo, hi) = sorted(piece);
        match self.reference {
            Reference::Square => square_moments(lo, hi, piece.centre, self.phase),
            Reference::Sine => {
                let (cos, sin) = sine_moments(lo, hi, piece.centre, self.phase);
                PieceMoments {
                    one: Moments::constant(1.0, lo, hi, piece.centre),
                    cos,
                    sin,
                }
            }
        }
    }
}

/// Where the square wave's references are constant: the quadrant `k·π/2 ≤ α + δ < (k+1)·π/2`
/// that [`Lockin::quadrant`] found for an angle, and its signs. A finder keeps the latest one, as
/// the state that [`Lockin::moments_within`] saves a piece's quadrant search with.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Quadrant {
    /// k, and k + 1.
    index: f64,
    next: f64,
    /// sgn cos(α + δ) and sgn sin(α + δ) in it.
    cos: f64,
    sin: f64,
}

impl Lockin {
    /// The square wave's quadrant that holds encoder angle `angle` (None for the sine).
    pub fn quadrant(&self, angle: f64) -> Option<Quadrant> {
        if self.reference != Reference::Square {
            return None;
        }
        let index = crate::angle::floor((angle + self.phase) * core::f64::consts::FRAC_2_PI);
        let q = (index as i64 & 3) as usize;
        Some(Quadrant {
            index,
            next: index + 1.0,
            cos: SQUARE_COS[q],
            sin: SQUARE_SIN[q],
        })
    }

    /// The reference moments of a piece that lies in quadrant `q`, as the constant's and the
    /// quadrant's signs (None if it does not lie in it): [`Lockin::moments`] to the bit, found
    /// with three comparisons instead of a search.
    #[inline]
    pub fn moments_within(&self, q: &Quadrant, piece: &Piece) -> Option<Within> {
        let (lo, hi) = sorted(piece);
        // The tests of `square_moments`, for its one-part case: ⌊(lo+δ)·2/π⌋ = k, and the
        // quadrant's end (k+1)·π/2 not below hi + δ.
        let x = (lo + self.phase) * core::f64::consts::FRAC_2_PI;
        let inside = (x >= q.index) & (x < q.next) & (q.next * FRAC_PI_2 >= hi + self.phase);
        inside.then(|| Within {
            one: Moments::constant(1.0, lo, hi, piece.centre),
            cos: q.cos,
            sin: q.sin,
        })
    }

    /// [`Lockin::accumulate_moments`] for a piece inside one quadrant of the square wave: the
    /// same sums to the bit (a sign flip is exact), the signs applied to the piece's integral
    /// `∫ s dα` instead of to each moment, so that one integral serves all three references.
    #[inline]
    pub fn accumulate_within(
        &self,
        sums: &mut LockinSums,
        w: &Within,
        s: &Local,
        tau: Option<f64>,
    ) {
        let one = &w.one;
        let mean = one.integrate(s);
        if let Some(tau) = tau {
            let t = &mut sums.trend;
            t[0] += tau * mean;
            t[1] += tau * one.zeroth;
            t[2] += tau * tau * one.zeroth;
            t[3] += tau * (w.cos * one.zeroth);
            t[4] += tau * (w.sin * one.zeroth);
        }
        let energy = one.zeroth * one.zeroth;
        sums.weight += one.zeroth;
        sums.mean += mean;
        sums.cos += w.cos * mean;
        sums.sin += w.sin * mean;
        sums.cos_weight += w.cos * one.zeroth;
        sums.sin_weight += w.sin * one.zeroth;
        sums.cos_energy += energy;
        sums.sin_energy += energy;
    }
}

/// A piece's reference moments inside one quadrant of the square wave
/// ([`Lockin::moments_within`]): the constant's, and the signs of the cos-type and sin-type
/// references there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Within {
    one: Moments,
    cos: f64,
    sin: f64,
}

impl Within {
    /// The same moments in the general form.
    pub fn moments(&self) -> PieceMoments {
        PieceMoments {
            one: self.one,
            cos: self.one.scaled(self.cos),
            sin: self.one.scaled(self.sin),
        }
    }
}

/// The ends of a piece in increasing order.
fn sorted(piece: &Piece) -> (f64, f64) {
    if piece.from <= piece.to {
        (piece.from, piece.to)
    } else {
        (piece.to, piece.from)
    }
}

/// sgn cos and sgn sin of α + δ in quadrant q (mod 4) of α + δ.
const SQUARE_COS: [f64; 4] = [1.0, -1.0, -1.0, 1.0];
const SQUARE_SIN: [f64; 4] = [1.0, 1.0, -1.0, -1.0];

impl LockinSums {
    /// Adds another set of sums (e.g. a finished revolution) to these.
    pub fn add(&mut self, other: &Self) {
        self.weight += other.weight;
        self.mean += other.mean;
        self.cos += other.cos;
        self.sin += other.sin;
        self.cos_weight += other.cos_weight;
        self.sin_weight += other.sin_weight;
        self.cos_energy += other.cos_energy;
        self.sin_energy += other.sin_energy;
        for (a, b) in self.trend.iter_mut().zip(other.trend) {
            *a += b;
        }
    }
}

/// Moments of the constant, sgn(cos(α+δ)) and sgn(sin(α+δ)) over [lo, hi] about c: the interval
/// is cut at every multiple of 90° of α+δ, and on each part both signs are constant
/// ([`Moments::constant`]): in quadrant q (mod 4) of α+δ, sgn cos = +, −, −, + and
/// sgn sin = +, +, −, −. The constant's moments are the parts' unsigned ones summed.
fn square_moments(lo: f64, hi: f64, c: f64, phase: f64) -> PieceMoments {
    let mut m = PieceMoments::default();
    let x_hi = hi + phase;
    let first = crate::angle::floor((lo + phase) * core::f64::consts::FRAC_2_PI);
    // The quadrant's index mod 4 (two's complement keeps it right for negative quadrants).
    let mut q = (first as i64 & 3) as usize;
    let mut k = first + 1.0;
    let mut u = lo;
    loop {
        let v = if k * FRAC_PI_2 < x_hi {
            k * FRAC_PI_2 - phase
        } else {
            hi
        };
        let part = Moments::constant(1.0, u, v, c);
        m.one.add(&part);
        m.cos.add_signed(SQUARE_COS[q], &part);
        m.sin.add_signed(SQUARE_SIN[q], &part);
        if v >= hi {
            break;
        }
        u = v;
        k += 1.0;
        q = (q + 1) & 3;
    }
    m
}

/// Moments of cos(α+δ) and sin(α+δ) over [lo, hi] about c, in closed form about the midpoint
/// m = (lo+hi)/2 with half-width e, x = m + δ and d = m − c. With `∫₋ₑᵉ t·sin t dt = 2q(e)`,
/// `∫₋ₑᵉ t²·cos t dt = 2p(e)`, `q(e) = sin e − e·cos e`, `p(e) = e²·sin e − 2q(e)`:
///
/// ```text
/// ∫ cos:            M₀ = 2·cos x·sin e,   M₁ = d·M₀ − 2·sin x·q,   M₂ = d²·M₀ − 4d·sin x·q + 2·cos x·p
/// ∫ sin:            M₀ = 2·sin x·sin e,   M₁ = d·M₀ + 2·cos x·q,   M₂ = d²·M₀ + 4d·cos x·q + 2·sin x·p
/// ```
#[inline(always)]
fn sine_moments(lo: f64, hi: f64, c: f64, phase: f64) -> (Moments, Moments) {
    let m = 0.5 * (lo + hi);
    let e = 0.5 * (hi - lo);
    let d = m - c;
    let (sx, cx) = libm::sincos(m + phase);
    let (se, q, p) = half_width_moments(e);
    let cos0 = 2.0 * cx * se;
    let sin0 = 2.0 * sx * se;
    (
        Moments {
            zeroth: cos0,
            first: d * cos0 - 2.0 * sx * q,
            second: d * d * cos0 - 4.0 * d * sx * q + 2.0 * cx * p,
        },
        Moments {
            zeroth: sin0,
            first: d * sin0 + 2.0 * cx * q,
            second: d * d * sin0 + 4.0 * d * cx * q + 2.0 * sx * p,
        },
    )
}

/// `sin e`, `q(e) = sin e − e·cos e = ∫₀ᵉ t·sin t dt` and `p(e) = ∫₀ᵉ t²·cos t dt =
/// e²·sin e − 2q(e)` of a half-width e, by their Taylor series for the small half-widths of a
/// sample's arc (where the closed forms of q and p would cancel; to |e| < 0.05 each series'
/// first omitted term is below 10⁻¹⁶ of its sum):
/// `sin e = e − e³/6 + e⁵/120 − e⁷/5040 + e⁹/362880`,
/// `q = e³/3 − e⁵/30 + e⁷/840 − e⁹/45360`, `p = e³/3 − e⁵/10 + e⁷/168 − e⁹/6480`.
#[inline(always)]
fn half_width_moments(e: f64) -> (f64, f64, f64) {
    if e.abs() < 0.05 {
        let e2 = e * e;
        let e3 = e * e2;
        (
            e * (1.0
                - e2 * (1.0 / 6.0
                    - e2 * (1.0 / 120.0 - e2 * (1.0 / 5040.0 - e2 * (1.0 / 362880.0))))),
            e3 * (1.0 / 3.0 - e2 * (1.0 / 30.0 - e2 * (1.0 / 840.0 - e2 * (1.0 / 45360.0)))),
            e3 * (1.0 / 3.0 - e2 * (1.0 / 10.0 - e2 * (1.0 / 168.0 - e2 * (1.0 / 6480.0)))),
        )
    } else {
        let (sin, cos) = libm::sincos(e);
        let q = sin - e * cos;
        (sin, q, e * e * sin - 2.0 * q)
    }
}

/// The inverse of a 4×4 matrix by Gauss–Jordan elimination with partial pivoting; None if
/// singular.
fn invert4(m: &[[f64; 4]; 4]) -> Option<[[f64; 4]; 4]> {
    let mut a = *m;
    let mut inv = [[0.0; 4]; 4];
    for (i, row) in inv.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for col in 0..4 {
        let pivot = (col..4).max_by(|&x, &y| {
            libm::fabs(a[x][col])
                .partial_cmp(&libm::fabs(a[y][col]))
                .unwrap_or(core::cmp::Ordering::Equal)
        })?;
        if a[pivot][col] == 0.0 || !a[pivot][col].is_finite() {
            return None;
        }
        a.swap(col, pivot);
        inv.swap(col, pivot);
        let d = a[col][col];
        for j in 0..4 {
            a[col][j] /= d;
            inv[col][j] /= d;
        }
        for r in 0..4 {
            if r != col {
                let f = a[r][col];
                for j in 0..4 {
                    a[r][j] -= f * a[col][j];
                    inv[r][j] -= f * inv[col][j];
                }
            }
        }
    }
    Some(inv)
}
