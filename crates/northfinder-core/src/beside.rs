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
//! than the noise at the rotation frequency). Where harmonic 3 stands out of the others beyond
//! chance its own power sets the level instead, if larger ([`Solved::heading_level`]): a base
//! moving near twice the rotation frequency puts as much at the signal's frequency as there.
//! Basis order (1, cos, sin, τ, cos 2, sin 2, …, cos 7, sin 7), all of α + δ: the encoder fit's
//! ([`crate::finder::EncoderFit`]).

use crate::lockin::invert;

/// The number of terms of the fit: D, I, Q, E and the twelve harmonic coefficients.
pub const TERMS: usize = 16;

/// The harmonic coefficients, the degrees of freedom of σ_b².
pub const FREE: usize = 12;

/// The highest harmonic fitted.
pub const TOP: usize = 7;

/// The lock-ins' own terms at the head of the basis: D, I, Q and τ.
pub const MODEL: usize = TERMS - FREE;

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

/// The side of a [`Gram`]'s block: four entries of a row, an AVX register's worth.
pub const LANES: usize = 4;

/// The 4×4 blocks of a [`Gram`]'s upper triangle: the blocks (r, c) with r ≤ c.
const BLOCKS: usize = (TERMS / LANES) * (TERMS / LANES + 1) / 2;

/// `Σ w·x·xᵀ` over a set of samples: its upper triangle in the 4×4 blocks on and above the
/// diagonal, row by row: (0, 0), (0, 1), …, (0, 3), (1, 1), … (ten blocks, 1280 bytes rather
/// than a full matrix's 2048: the finder keeps eight of them). The entries below the diagonal within the diagonal blocks are summed too, for the
/// block's sake, and never read: entry (i, j) is read only for i ≤ j, always the sum of
/// `(w·x_i)·x_j` in the samples' order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gram([[[f64; LANES]; LANES]; BLOCKS]);

impl Default for Gram {
    fn default() -> Self {
        Self([[[0.0; LANES]; LANES]; BLOCKS])
    }
}

impl Gram {
    /// Adds `w·x·xᵀ`: to each block (r, c), `(w·x_i)·x_j` for its rows i and columns j, a row's
    /// four columns at a time (in AVX's registers where the processor has them: the same
    /// products and sums, each rounded as without).
    #[inline(always)]
    pub fn add(&mut self, x: &Terms, w: f64) {
        #[cfg(target_arch = "x86_64")]
        if crate::avx::get() {
            // SAFETY: the processor has AVX (checked just now).
            return unsafe { self.add_avx(x, w) };
        }
        self.add_portable(x, w);
    }

    /// [`Gram::add`] on any processor.
    #[inline(always)]
    fn add_portable(&mut self, x: &Terms, w: f64) {
        self.add_rows::<0>(x, w);
        self.add_rows::<1>(x, w);
        self.add_rows::<2>(x, w);
        self.add_rows::<3>(x, w);
    }

    /// [`Gram::add`] for the blocks of block row `R` (rows `4R … 4R + 3`), each row's `w·x_i`
    /// taken once for all its blocks.
    #[inline(always)]
    fn add_rows<const R: usize>(&mut self, x: &Terms, w: f64) {
        let wx: [f64; LANES] = core::array::from_fn(|i| w * x[LANES * R + i]);
        let first = Self::block(R, R);
        for c in R..TERMS / LANES {
            let columns: [f64; LANES] = core::array::from_fn(|l| x[LANES * c + l]);
            let block = &mut self.0[first + c - R];
            for (sums, wx) in block.iter_mut().zip(wx) {
                for (s, xj) in sums.iter_mut().zip(columns) {
                    *s += wx * xj;
                }
            }
        }
    }

    /// [`Gram::add`] in AVX's registers: each row's `w·x_i` broadcast to four lanes, times the
    /// four columns of each of its blocks, added to their sums.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    #[inline]
    fn add_avx(&mut self, x: &Terms, w: f64) {
        self.add_rows_avx::<0>(x, w);
        self.add_rows_avx::<1>(x, w);
        self.add_rows_avx::<2>(x, w);
        self.add_rows_avx::<3>(x, w);
    }

    /// [`Gram::add_rows`] in AVX's registers.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    #[inline]
    fn add_rows_avx<const R: usize>(&mut self, x: &Terms, w: f64) {
        use core::arch::x86_64::*;
        let w = _mm256_set1_pd(w);
        let wx: [__m256d; LANES] =
            core::array::from_fn(|i| _mm256_mul_pd(w, _mm256_broadcast_sd(&x[LANES * R + i])));
        let first = Self::block(R, R);
        for c in R..TERMS / LANES {
            // SAFETY: every pointer is to four f64 (`x`'s at 4c … 4c + 3, c < 4, and a block's
            // row): unaligned loads and stores.
            unsafe {
                let columns = _mm256_loadu_pd(x.as_ptr().add(LANES * c));
                for (sums, wx) in self.0[first + c - R].iter_mut().zip(wx) {
                    let p = sums.as_mut_ptr();
                    _mm256_storeu_pd(
                        p,
                        _mm256_add_pd(_mm256_loadu_pd(p), _mm256_mul_pd(wx, columns)),
                    );
                }
            }
        }
    }

    /// The index of block (r, c), r ≤ c: the blocks before row r's, `Σ_{q<r} (4 − q)`, then
    /// r's from its diagonal one.
    const fn block(r: usize, c: usize) -> usize {
        (TERMS / LANES) * r - r * r.saturating_sub(1) / 2 + c - r
    }

    /// Adds another set of sums.
    pub fn merge(&mut self, other: &Self) {
        for (a, b) in self.0.iter_mut().zip(&other.0) {
            for (a, b) in a.iter_mut().zip(b) {
                for (a, b) in a.iter_mut().zip(b) {
                    *a += b;
                }
            }
        }
    }

    /// The entry (i, j), i ≤ j.
    pub fn at(&self, i: usize, j: usize) -> f64 {
        debug_assert!(i <= j);
        self.0[Self::block(i / LANES, j / LANES)][i % LANES][j % LANES]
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

/// [`add_values`] in AVX's registers: `w·y` broadcast to four lanes, times `x` four terms at a
/// time.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline]
fn add_values_avx(values: &mut Terms, x: &Terms, wy: f64) {
    use core::arch::x86_64::*;
    let wy = _mm256_set1_pd(wy);
    for c in 0..TERMS / LANES {
        // SAFETY: both pointers are to four f64 of a 16-term array (4c … 4c + 3, c < 4):
        // unaligned loads and stores.
        unsafe {
            let v = values.as_mut_ptr().add(LANES * c);
            let x = _mm256_loadu_pd(x.as_ptr().add(LANES * c));
            _mm256_storeu_pd(v, _mm256_add_pd(_mm256_loadu_pd(v), _mm256_mul_pd(x, wy)));
        }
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
    /// Adds a sample of regressors `x` and readings `gyro`, `accel` with weight `w` (in AVX's
    /// registers where the processor has them: the same products and sums, each rounded as
    /// without).
    #[inline(always)]
    pub fn add(&mut self, x: &Terms, w: f64, gyro: f64, accel: f64) {
        #[cfg(target_arch = "x86_64")]
        if crate::avx::get() {
            // SAFETY: the processor has AVX (checked just now).
            return unsafe { self.add_avx(x, w, gyro, accel) };
        }
        self.add_portable(x, w, gyro, accel);
    }

    /// [`Side::add`] on any processor.
    #[inline(always)]
    fn add_portable(&mut self, x: &Terms, w: f64, gyro: f64, accel: f64) {
        self.gram.add_portable(x, w);
        add_values(&mut self.gyro, x, w * gyro);
        add_values(&mut self.accel, x, w * accel);
    }

    /// Adds a sample at `cos(α+δ)`, `sin(α+δ)` and time `tau` ([`basis`]) with weight 1:
    /// its readings `gyro`, `accel`, and `encoder`'s value `u` (the encoder fit's
    /// `Σ x·y`, which shares this Gram). Returns the sample's regressors.
    #[inline(always)]
    pub fn add_sample(
        &mut self,
        encoder: &mut Terms,
        [c1, s1, tau]: [f64; 3],
        gyro: f64,
        accel: f64,
        u: f64,
    ) -> Terms {
        #[cfg(target_arch = "x86_64")]
        if crate::avx::get() {
            // SAFETY: the processor has AVX (checked just now).
            return unsafe { self.add_sample_avx(encoder, [c1, s1, tau], gyro, accel, u) };
        }
        self.add_sample_portable(encoder, [c1, s1, tau], gyro, accel, u)
    }

    /// [`Side::add_sample`] on any processor.
    #[inline(always)]
    fn add_sample_portable(
        &mut self,
        encoder: &mut Terms,
        [c1, s1, tau]: [f64; 3],
        gyro: f64,
        accel: f64,
        u: f64,
    ) -> Terms {
        // `1·y` is y exactly: the sums are those of weight 1.
        let x = basis(c1, s1, tau);
        self.add_portable(&x, 1.0, gyro, accel);
        add_values(encoder, &x, u);
        x
    }

    /// [`Side::add_sample`] in AVX's registers (the basis itself by scalar steps).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn add_sample_avx(
        &mut self,
        encoder: &mut Terms,
        [c1, s1, tau]: [f64; 3],
        gyro: f64,
        accel: f64,
        u: f64,
    ) -> Terms {
        // Not through `add_avx`: one call, not two, with weight 1 folded away (the same sums).
        let x = basis(c1, s1, tau);
        self.gram.add_avx(&x, 1.0);
        add_values_avx(&mut self.gyro, &x, gyro);
        add_values_avx(&mut self.accel, &x, accel);
        add_values_avx(encoder, &x, u);
        x
    }

    /// [`Side::add`] in AVX's registers.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    #[inline]
    fn add_avx(&mut self, x: &Terms, w: f64, gyro: f64, accel: f64) {
        self.gram.add_avx(x, w);
        add_values_avx(&mut self.gyro, x, w * gyro);
        add_values_avx(&mut self.accel, x, w * accel);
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
        let free = free(theta, known);
        let variance = self.power(&free) / FREE as f64;
        (variance.is_finite() && variance >= 0.0).then(|| libm::sqrt(variance))
    }

    /// `θ_hᵀ·(C_hh)⁻¹·θ_h`: the harmonic coefficients' power over the white noise's variance.
    fn power(&self, free: &[f64; FREE]) -> f64 {
        let mut q = 0.0;
        for i in 0..FREE {
            for j in 0..FREE {
                q += free[i] * self.harmonic[i][j] * free[j];
            }
        }
        q
    }

    /// The white-equivalent σ the heading sees, per sample: [`Solved::white_equivalent`], or,
    /// where harmonic 3 stands out of the others beyond chance (its white-equivalent variance
    /// `q₃/2` more than [`NEAR_F`] times theirs, `σ_o²` of [`Solved::line`]), `√(q₃/2)` if that
    /// is the larger:
    ///
    /// ```text
    /// σ_h = σ_b                       if (q₃/2)/σ_o² ≤ F
    /// σ_h = max(σ_b, √(q₃/2))         otherwise
    /// ```
    ///
    /// A base moving at about twice the rotation frequency, a tone or a band, puts one motion at
    /// 3ω and at ω in equal parts (a tilt `A·sin(2ωt)` of a sensor turning at ω is halves of A at
    /// both): what harmonic 3 holds is then what the signal's frequency holds, and the average
    /// over twelve coefficients would dilute it six times (a band of pitch sway from 0.02 to
    /// 0.04 Hz on the navigation-grade instrument, 144 s: 79% of 200 headings within 2σ).
    /// Harmonics 2, 4…7 share no motion with the signal's frequency. On white noise
    /// `(q₃/2)/σ_o²` is F(2, 10), above [`NEAR_F`] on 2.5% of records, which raises the mean σ
    /// by 2.3%. The gate is a trade (the rocking band, 144 s, 200 trials): at 1% it put 89.5%
    /// of its headings within 2σ, at 2.5% 95%, at 5% 96%; the navigation-grade scenario's own
    /// mean σ rose 0.2–0.7%, 1.5–2.2% and 2.3–3.2%. None as for [`Solved::white_equivalent`].
    pub fn heading_level(&self, theta: &Terms, known: &[f64; FREE]) -> Option<f64> {
        let all = self.white_equivalent(theta, known)?;
        let Some(split) = self.split(theta, known, 3) else {
            return Some(all);
        };
        let own = split.own_power / 2.0;
        if own > NEAR_F * split.others && own.is_finite() {
            Some(all.max(libm::sqrt(own)))
        } else {
            Some(all)
        }
    }

    /// The line at `k` times the rotation frequency (2 ≤ k ≤ [`TOP`]) in a channel whose fit is
    /// `theta` (`known` taken out, as in [`Solved::white_equivalent`]), against the noise the
    /// other harmonics show: its amplitude `√(c_k² + s_k²)`, and the σ of each of its
    /// coefficients, `σ_o·√((C_cc + C_ss)/2)` with
    ///
    /// ```text
    /// σ_o² = θ_oᵀ·(C_oo)⁻¹·θ_o/(FREE − 2)
    /// ```
    ///
    /// the white-equivalent variance of the other ten coefficients θ_o, of their own covariance
    /// block C_oo: the fit holds harmonic k as a term, so a line there leaves the others'
    /// estimates as they are (conditioning them on θ_k instead, as `θ_hᵀ·(C_hh)⁻¹·θ_h − q_k`
    /// does, would carry the line into them through the trend, which every harmonic's sine
    /// leans on over a few revolutions). A line there, which no noise of a smooth spectrum
    /// makes, is a motion's: a sway at 2 times the rotation frequency puts one as strong at 3
    /// times and at 1 (the signal's). None if not determined or `k` is out of range.
    pub fn line(&self, theta: &Terms, known: &[f64; FREE], k: usize) -> Option<Line> {
        let split = self.split(theta, known, k)?;
        let sigma = libm::sqrt(split.others * split.own_variance);
        (split.amplitude.is_finite() && sigma.is_finite()).then_some(Line {
            amplitude: split.amplitude,
            sigma,
        })
    }

    /// The power of harmonics 2…[`HELD`] against that of the higher ones, each per
    /// coefficient over the white noise's variance, `known` taken out as in
    /// [`Solved::white_equivalent`]:
    ///
    /// ```text
    /// F = (θ_lᵀ·(C_ll)⁻¹·θ_l / 4) / (θ_uᵀ·(C_uu)⁻¹·θ_u / 8)
    /// ```
    ///
    /// (l the four coefficients of harmonics 2 and 3, u the eight of 4…7, each of its own
    /// covariance block), `F(4, 8)`-distributed on white noise where the blocks are
    /// uncorrelated (whole revolutions of equal weights; nearly so under the taper, whose
    /// weights differ from 1 on a fifth of a revolution): above [`LOW_F`] the low
    /// harmonics hold lines — a motion near the rotation frequency — that a tapered fit must
    /// hold ([`model_fit`]). None if not determined.
    pub fn low_lines(&self, theta: &Terms, known: &[f64; FREE]) -> Option<f64> {
        let free = free(theta, known);
        const LOW: usize = 2 * (HELD - 1);
        let lower: [usize; LOW] = core::array::from_fn(|i| i);
        let upper: [usize; FREE - LOW] = core::array::from_fn(|i| LOW + i);
        let lower = self.power_of(&free, &lower)? / LOW as f64;
        let upper = self.power_of(&free, &upper)? / (FREE - LOW) as f64;
        // Lines over no noise at all are lines (+∞); nothing over nothing is not determined.
        let f = lower / upper;
        (!f.is_nan()).then_some(f)
    }

    /// `θ_iᵀ·(C_ii)⁻¹·θ_i` over the harmonic coefficients `i` (indices into 0…[`FREE`], in
    /// order), `C_ii` their own covariance block; None if it is singular.
    fn power_of(&self, free: &[f64; FREE], i: &[usize]) -> Option<f64> {
        let n = i.len();
        let h = TERMS - FREE;
        let block: [[f64; FREE]; FREE] = core::array::from_fn(|r| {
            core::array::from_fn(|c| {
                if r < n && c < n {
                    self.covariance[h + i[r]][h + i[c]]
                } else {
                    0.0
                }
            })
        });
        let inverse = invert(&block, n)?;
        let mut q = 0.0;
        for r in 0..n {
            for c in 0..n {
                q += free[i[r]] * inverse[r][c] * free[i[c]];
            }
        }
        Some(q)
    }

    /// Harmonic k against the others ([`Solved::line`]); None if not determined or `k` is out
    /// of 2…[`TOP`].
    fn split(&self, theta: &Terms, known: &[f64; FREE], k: usize) -> Option<Split> {
        if !(2..=TOP).contains(&k) {
            return None;
        }
        let free = free(theta, known);
        let (c, s) = (2 * (k - 2), 2 * (k - 2) + 1);
        let h = TERMS - FREE;
        // The other coefficients, in order, and their covariance block.
        let mut others = [0usize; FREE - 2];
        for (slot, i) in others
            .iter_mut()
            .zip((0..FREE).filter(|&i| i != c && i != s))
        {
            *slot = i;
        }
        let q = self.power_of(&free, &others)?;
        // Its own pair's power, `θ_kᵀ·(C_kk)⁻¹·θ_k`, by the 2×2 block's inverse.
        let (cc, cs, ss) = (
            self.covariance[h + c][h + c],
            self.covariance[h + c][h + s],
            self.covariance[h + s][h + s],
        );
        let det = cc * ss - cs * cs;
        let (x, y) = (free[c], free[s]);
        let own_power = (ss * x * x - 2.0 * cs * x * y + cc * y * y) / det;
        Some(Split {
            amplitude: libm::hypot(x, y),
            own_variance: (cc + ss) / 2.0,
            own_power: if det > 0.0 { own_power } else { f64::NAN },
            others: q.max(0.0) / (FREE - 2) as f64,
        })
    }
}

/// Harmonic k of a channel's side fit against the others ([`Solved::split`]).
struct Split {
    /// `√(c_k² + s_k²)`.
    amplitude: f64,
    /// `(C_cc + C_ss)/2`: each coefficient's variance over the white noise's.
    own_variance: f64,
    /// `θ_kᵀ·(C_kk)⁻¹·θ_k`: the pair's power over the white noise's variance (2 degrees of
    /// freedom); NaN if its block is singular.
    own_power: f64,
    /// `σ_o²`: the other ten coefficients' white-equivalent variance.
    others: f64,
}

/// The F ratio beyond which harmonic 3 sets the heading's noise level
/// ([`Solved::heading_level`]): the upper 2.5% point of F(2, 10), whose tail is
/// `(1 + 2f/10)^(−5)` exactly, so `f = 5·(40^(1/5) − 1) = 5.4564`.
pub const NEAR_F: f64 = 5.456_396;

/// The harmonic coefficients of a fit, `known` taken out.
fn free(theta: &Terms, known: &[f64; FREE]) -> [f64; FREE] {
    let h = TERMS - FREE;
    core::array::from_fn(|i| theta[h + i] - known[i])
}

/// The highest harmonic a tapered fit may hold beside the model's terms ([`model_fit`]).
pub const HELD: usize = 3;

/// The most terms [`model_fit`] fits: the model's and the held harmonics' coefficients.
const FITTED: usize = MODEL + 2 * (HELD - 1);

/// How far harmonics 2…[`HELD`] must stand above the higher ones for a tapered fit to hold
/// them ([`Solved::low_lines`]): `F(4, 8)`'s 97.5% point (5.0526; 5.043 from 2·10⁶ draws), so
/// that on white noise 2.5% of records hold them.
pub const LOW_F: f64 = 5.0526;

/// The model's own terms (D, I, Q, and τ where `trend`) and the harmonics 2…`held` (none for
/// `held` < 2, at most [`HELD`]), fitted from a window's sums with what the higher harmonics
/// are known to hold, `known`, taken out rather than fitted: `a`, `b` the window's
/// `Σ w·x·xᵀ` and `Σ w²·x·xᵀ`, `values` a channel's `Σ w·x·y`, s the terms fitted and h the
/// harmonics above `held`,
///
/// ```text
/// θ_s = A_ss⁻¹·(b_s − A_sh·known_h),   C_ss = A_ss⁻¹·B_ss·A_ss⁻¹
/// ```
///
/// (θ's covariance over the white noise's variance). Returns θ in the module's basis order (the
/// entries not fitted 0) and `C` of the model's terms; None if the samples do not determine it.
///
/// Why the harmonics are held only where the record shows lines there (the taper's reason,
/// `finder`'s `Run::tapered`): a motion near once or twice the rotation frequency puts lines at
/// harmonics 1…3, which a taper's weights lean on the signal unless they are fitted, while each
/// harmonic fitted bends the estimate's kernel towards a sway's tilt rate, which rises as f²
/// towards the higher ones. Measured on 100 noise-free records of one revolution (a plain
/// weighted fit of the gyro, the motion's part of its I and Q in heading, arcmin), holding
/// none, 3, 2…3 or 2…7: the narrowband sway of `bench/sway_window.sh` 4.74, 5.21, 5.94, 9.80;
/// a rocking band of 2″ at 0.02–0.04 Hz (`bench/moving.sh`'s case e) 43.1, 37.2, 35.1, 36.6.
pub fn model_fit(
    a: &[[f64; TERMS]; TERMS],
    b: &[[f64; TERMS]; TERMS],
    values: &Terms,
    known: &[f64; FREE],
    trend: bool,
    held: usize,
) -> Option<(Terms, [[f64; MODEL]; MODEL])> {
    let h = TERMS - FREE;
    let top = MODEL + 2 * held.clamp(1, HELD).saturating_sub(1);
    let mut index = [0usize; FITTED];
    let mut n = 0;
    for i in (0..top).filter(|&i| trend || i != 3) {
        index[n] = i;
        n += 1;
    }
    let block = |m: &[[f64; TERMS]; TERMS]| -> [[f64; FITTED]; FITTED] {
        core::array::from_fn(|r| {
            core::array::from_fn(|c| {
                if r < n && c < n {
                    m[index[r]][index[c]]
                } else {
                    0.0
                }
            })
        })
    };
    let inverse = invert(&block(a), n)?;
    let bs = block(b);
    let rhs: [f64; FITTED] = core::array::from_fn(|r| {
        if r < n {
            let i = index[r];
            values[i] - (top - h..FREE).map(|k| a[i][h + k] * known[k]).sum::<f64>()
        } else {
            0.0
        }
    });
    let mut theta = [0.0; TERMS];
    for r in 0..n {
        theta[index[r]] = (0..n).map(|c| inverse[r][c] * rhs[c]).sum::<f64>();
    }
    let ib: [[f64; FITTED]; FITTED] = core::array::from_fn(|r| {
        core::array::from_fn(|c| (0..n).map(|k| inverse[r][k] * bs[k][c]).sum::<f64>())
    });
    let mut covariance = [[0.0; MODEL]; MODEL];
    for r in (0..n).filter(|&r| index[r] < MODEL) {
        for c in (0..n).filter(|&c| index[c] < MODEL) {
            covariance[index[r]][index[c]] = (0..n).map(|k| ib[r][k] * inverse[c][k]).sum::<f64>();
        }
    }
    theta
        .iter()
        .all(|t| t.is_finite())
        .then_some((theta, covariance))
}

/// A line at a harmonic of the rotation frequency ([`Solved::line`]), in the channel's unit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Line {
    /// Its amplitude `√(c² + s²)`.
    pub amplitude: f64,
    /// The σ of each of its two coefficients, from the other harmonics' noise.
    pub sigma: f64,
}

/// The gyro's and the accelerometer's lines at three times the rotation frequency.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Third {
    /// The gyro's.
    pub gyro: Line,
    /// The accelerometer's.
    pub accel: Line,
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

    /// The AVX sums against the portable ones, to the bit: the Gram and value sums of a few
    /// revolutions' samples, with weights of every size, and a sample's whole side sums
    /// ([`Side::add_sample`]: its basis, and the encoder fit's values too) at weight 1.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_and_portable_sums_agree_to_the_bit() {
        if !crate::avx::get() {
            return;
        }
        let (mut fast, mut slow) = (Side::default(), Side::default());
        let (mut fast_unit, mut slow_unit) = (Side::default(), Side::default());
        let (mut fast_encoder, mut slow_encoder) = ([0.0; TERMS], [0.0; TERMS]);
        for k in 0..2000 {
            let angle = 0.0123 * f64::from(k) - 7.0;
            let (c, s) = (libm::cos(angle), libm::sin(angle));
            let tau = 0.01 * f64::from(k);
            let x = basis(c, s, tau);
            let w = [1.0, 0.3, -0.97, 1.0e-9, 4.0e7][k as usize % 5];
            let (gyro, accel) = (libm::sin(3.1 * angle) * 1e-5, 9.8 + libm::cos(angle));
            // SAFETY: the processor has AVX (checked above).
            unsafe { fast.add_avx(&x, w, gyro, accel) };
            slow.add_portable(&x, w, gyro, accel);
            // A sample of weight 1 with the encoder fit's values, basis and all.
            let u = 0.7 * angle + 1e-3 * libm::sin(5.0 * angle);
            let seeds = [c, s, tau];
            // SAFETY: as above.
            let y = unsafe { fast_unit.add_sample_avx(&mut fast_encoder, seeds, gyro, accel, u) };
            let z = slow_unit.add_sample_portable(&mut slow_encoder, seeds, gyro, accel, u);
            assert_eq!(y.map(f64::to_bits), z.map(f64::to_bits));
            assert_eq!(y.map(f64::to_bits), x.map(f64::to_bits));
        }
        assert_eq!(
            fast_encoder.map(f64::to_bits),
            slow_encoder.map(f64::to_bits)
        );
        let bits = |side: &Side| {
            let mut all = [0u64; 3 * TERMS * TERMS];
            for i in 0..TERMS {
                for j in 0..TERMS {
                    all[i * TERMS + j] = side.gram.at(i.min(j), i.max(j)).to_bits();
                }
                all[TERMS * TERMS + i] = side.gyro[i].to_bits();
                all[2 * TERMS * TERMS + i] = side.accel[i].to_bits();
            }
            all
        };
        assert!(bits(&fast) == bits(&slow));
        assert!(bits(&fast_unit) == bits(&slow_unit));
    }

    /// The chunked triangle against the sums of the full matrix, taken entry by entry in the
    /// samples' order: the same sums to the bit, on both sides of the diagonal.
    #[test]
    fn the_gram_is_the_outer_products() {
        let (mut gram, mut full) = (Gram::default(), [[0.0; TERMS]; TERMS]);
        for k in 0..5 {
            let x = basis(
                libm::cos(0.3 * k as f64),
                libm::sin(0.3 * k as f64),
                k as f64,
            );
            let w = 0.5 + 0.37 * k as f64;
            gram.add(&x, w);
            for i in 0..TERMS {
                for j in 0..TERMS {
                    full[i][j] += (w * x[i.min(j)]) * x[i.max(j)];
                }
            }
        }
        let mut merged = Gram::default();
        merged.merge(&gram);
        for (i, row) in full.iter().enumerate() {
            for (j, sum) in row.iter().enumerate().skip(i) {
                assert_eq!(gram.at(i, j).to_bits(), sum.to_bits(), "({i}, {j})");
                assert_eq!(merged.at(i, j).to_bits(), sum.to_bits(), "({i}, {j})");
            }
        }
        assert_eq!(gram.full(), full);
    }

    /// The line at harmonic 3 against the others, by hand: tones at harmonic 3 (0.02, phase
    /// 0.6) and at each of 2, 4, 5, 6, 7 (ε = 10⁻³). On whole revolutions `C = (2/n)·1`, so
    /// `q_3 = (n/2)·0.02²`, the others' `σ_o² = (n/2)·5ε²/10`, and the coefficients' σ
    /// `σ_o·√(2/n) = ε/√2`; the line's amplitude is 0.02. A known part is taken out first; a
    /// harmonic out of 2…7 has no line. (The fit without its trend term, as a lock-in without a
    /// linear drift fits.)
    #[test]
    fn a_line_stands_against_the_other_harmonics() {
        let n = 7200;
        let eps = 1e-3;
        let (solved, theta) = tones(n, 0.02, eps);
        let line = solved.line(&theta, &[0.0; FREE], 3).unwrap();
        assert!((line.amplitude - 0.02).abs() < 1e-12, "{line:?}");
        let expected = eps / core::f64::consts::SQRT_2;
        assert!((line.sigma / expected - 1.0).abs() < 1e-9, "{line:?}");
        // The line known (the encoder fit's ripple, say): none left.
        let mut known = [0.0; FREE];
        (known[2], known[3]) = (0.02 * libm::cos(0.6), 0.02 * libm::sin(0.6));
        let gone = solved.line(&theta, &known, 3).unwrap();
        assert!(gone.amplitude < 1e-12, "{gone:?}");
        // At harmonic 5 the tone is ε, against the others' (3 among them).
        let fifth = solved.line(&theta, &[0.0; FREE], 5).unwrap();
        assert!((fifth.amplitude - eps).abs() < 1e-12, "{fifth:?}");
        let others = libm::sqrt((0.02 * 0.02 + 4.0 * eps * eps) / 10.0);
        assert!((fifth.sigma / others - 1.0).abs() < 1e-9, "{fifth:?}");
        assert!(solved.line(&theta, &[0.0; FREE], 1).is_none());
        assert!(solved.line(&theta, &[0.0; FREE], 8).is_none());
    }

    /// The fit of n uniform samples over one revolution of `4 + 0.3·cos x + third·cos(3x − 0.6)`
    /// and tones of amplitude `eps` at harmonics 2, 4, 5, 6, 7, without the trend (which the
    /// harmonics' sines lean on: whole revolutions make the harmonics orthogonal to everything
    /// else); and its θ.
    fn tones(n: usize, third: f64, eps: f64) -> (Solved, Terms) {
        let (mut gram, mut values) = (Gram::default(), [0.0; TERMS]);
        for k in 0..n {
            let x = core::f64::consts::TAU * (k as f64 + 0.5) / n as f64;
            let mut t = basis(libm::cos(x), libm::sin(x), 0.0);
            t[3] = x;
            let others: f64 = [2.0, 4.0, 5.0, 6.0, 7.0]
                .iter()
                .map(|&h| eps * libm::cos(h * x + 0.3 * h))
                .sum();
            let y = 4.0 + 0.3 * libm::cos(x) + third * libm::cos(3.0 * x - 0.6) + others;
            gram.add(&t, 1.0);
            add_values(&mut values, &t, y);
        }
        let a = gram.full();
        let solved = Solved::without_trend(&a, &a).unwrap();
        let theta = solved.theta(&values);
        (solved, theta)
    }

    /// Harmonic 3 sets the heading's level where it stands out, by hand (as in
    /// [`a_line_stands_against_the_other_harmonics`]: `C = (2/n)·1` on whole revolutions, so a
    /// tone of amplitude a at a harmonic has `q = (n/2)·a²`): a tone 0.02 against ε = 10⁻³ at
    /// the others has `(q₃/2)/σ_o² = 0.02²/ε² = 400`, beyond [`NEAR_F`]: the level is
    /// `√(q₃/2) = √(n/4)·0.02`, above the twelve's average `√((n/2)·(0.02² + 5ε²)/12)`. At 2ε
    /// the ratio is 4, within chance: the twelve's average, unchanged.
    #[test]
    fn harmonic_three_sets_the_level_where_it_stands_out() {
        let n = 7200;
        let eps = 1e-3;
        let level = |third: f64| {
            let (solved, theta) = tones(n, third, eps);
            let all = solved.white_equivalent(&theta, &[0.0; FREE]).unwrap();
            (solved.heading_level(&theta, &[0.0; FREE]).unwrap(), all)
        };
        let half = 0.5 * n as f64;
        let (strong, all) = level(0.02);
        let expected = libm::sqrt(half / 2.0) * 0.02;
        assert!(
            (strong / expected - 1.0).abs() < 1e-9,
            "{strong} vs {expected}"
        );
        let average = libm::sqrt(half * (0.02 * 0.02 + 5.0 * eps * eps) / 12.0);
        assert!((all / average - 1.0).abs() < 1e-9, "{all} vs {average}");
        let (weak, all) = level(2.0 * eps);
        assert_eq!(weak, all);
        let average = libm::sqrt(half * (4.0 * eps * eps + 5.0 * eps * eps) / 12.0);
        assert!((weak / average - 1.0).abs() < 1e-9, "{weak} vs {average}");
    }

    /// A record holding only the model and a known tone at harmonic 3: σ_b² is the tone's power
    /// over its white-noise variance factor, by hand. On n uniform samples of whole revolutions
    /// the harmonics are orthogonal with `Σ cos² = n/2`, so c₃ = amplitude and
    /// `(C_hh)⁻¹ = (n/2)·1`: σ_b² = (n/2)·c₃²/12.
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
