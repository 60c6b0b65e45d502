//! Sums of sinusoids on a grid, by phasor recurrence instead of a sine at every instant.
//!
//! A bank holds tones `θ_j(t) = ν_j·t + p_j` with two weights each, and gives at any instant
//! near a point `t_m` of its grid (a [`Lattice`]: uniform, `t_m = m·Δ`, or a few points a
//! period)
//!
//! `S(t_m + δ) = Σ_j s_j·sin θ_j(t_m + δ)`,   `C(t_m + δ) = Σ_j c_j·cos θ_j(t_m + δ)`.
//!
//! The phasors `z_j = e^{iθ_j(t_m)}` step from one grid point to the next by one complex product,
//! `z_j ← z_j·e^{iν_jΔ}` (Δ = t_{m+1} − t_m), and are re-anchored exactly, `z_j = e^{i(ν_j·t_m + p_j)}` from a sine and
//! cosine, every [`ANCHOR`] steps, so that the recurrence's rounding (of order 10⁻¹⁶ a step) never
//! grows past a few 10⁻¹⁴. The offset δ from the grid point (the sampling jitter, a delay) turns
//! each phasor by `x_j = ν_j·δ`, with sin x and cos x from their Taylor series
//!
//! `sin x = x − x³/6 + x⁵/120`,   `cos x = 1 − x²/2 + x⁴/24 − x⁶/720`,
//!
//! whose remainders, `x⁷/5040` and `x⁸/40320`, are below 2·10⁻¹⁸ for |x| ≤ [`SMALL`] = 10⁻²: the
//! sums are those of the direct sines to rounding. A bank refuses (returns `None` for) an offset
//! with `max_j |ν_j·δ|` above [`SMALL`]; the caller then evaluates the sines directly.
//!
//! The same series turns an angle by a small one ([`small`]): the platform's phase by its
//! ripple, the base's attitude by its sway.

use northfinder_core::angle::Turn;

/// Grid steps between exact re-anchorings of the phasors.
pub const ANCHOR: i64 = 256;

/// The largest turn |x| (rad) taken by the series.
pub const SMALL: f64 = 1e-2;

/// The turn of a small angle x, |x| ≤ [`SMALL`], from the series of the module's doc.
#[inline]
pub fn small(x: f64) -> Turn {
    // Products by the reciprocals, not quotients: a division costs as much as the rest.
    let x2 = x * x;
    Turn {
        sin: x * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0))),
        cos: 1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0))),
    }
}

/// The turn of `base + x`: by the series when |x| ≤ [`SMALL`] (`base_turn` the turn of `base`),
/// else directly.
#[inline]
pub fn turned(base: f64, base_turn: Turn, x: f64) -> Turn {
    if x.abs() <= SMALL {
        base_turn.plus(small(x))
    } else {
        Turn::of(base + x)
    }
}

/// One tone of a bank: `θ(t) = frequency·t + phase`, weighted `sin_weight` in S and
/// `cos_weight` in C.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tone {
    /// ν, rad/s (signed).
    pub frequency: f64,
    /// p, rad.
    pub phase: f64,
    /// Its weight in S.
    pub sin_weight: f64,
    /// Its weight in C.
    pub cos_weight: f64,
}

/// The most points a [`Lattice`] has in a period.
pub const POINTS: usize = 3;

/// The grid the phasors step along: the points `t_m = q·T + o_j` for `m = q·P + j`
/// (`0 ≤ j < P`), with P ≤ [`POINTS`] offsets `0 = o_0 < o_1 < … < T` in a period T: a uniform
/// grid (P = 1, the sample times of a rate record), or a sample interval's quadrature nodes
/// and its end (an increment record).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lattice {
    period: f64,
    offsets: [f64; POINTS],
    points: usize,
}

impl Lattice {
    /// The uniform grid `t_m = m·spacing`.
    pub fn uniform(spacing: f64) -> Self {
        Self {
            period: spacing,
            offsets: [0.0; POINTS],
            points: 1,
        }
    }

    /// The points at `offsets` (the first 0, increasing, below `period`) of every period.
    ///
    /// # Panics
    /// If there are none or more than [`POINTS`], or they are not so.
    pub fn periodic(period: f64, offsets: &[f64]) -> Self {
        assert!(
            !offsets.is_empty() && offsets.len() <= POINTS && offsets[0] == 0.0,
            "1 to {POINTS} offsets, the first 0"
        );
        assert!(
            offsets.windows(2).all(|w| w[0] < w[1]) && offsets[offsets.len() - 1] < period,
            "offsets increasing within the period"
        );
        let mut o = [0.0; POINTS];
        o[..offsets.len()].copy_from_slice(offsets);
        Self {
            period,
            offsets: o,
            points: offsets.len(),
        }
    }

    /// `t_m`, s.
    #[inline]
    pub fn time(&self, m: i64) -> f64 {
        let (q, j) = self.position(m);
        self.time_at(q, j)
    }

    /// Point m's period q and place j in it (`m = q·P + j`).
    pub fn position(&self, m: i64) -> (i64, usize) {
        let p = self.points as i64;
        (m.div_euclid(p), m.rem_euclid(p) as usize)
    }

    /// `t_m` of the point at place j of period q: `q·T + o_j`, s.
    #[inline]
    pub fn time_at(&self, q: i64, j: usize) -> f64 {
        q as f64 * self.period + self.offsets[j]
    }

    /// The position after (q, j).
    #[inline]
    pub fn next(&self, (q, j): (i64, usize)) -> (i64, usize) {
        match self.after(j) {
            0 => (q + 1, 0),
            j => (q, j),
        }
    }

    /// The place after place j (0 after the period's last).
    #[inline]
    fn after(&self, j: usize) -> usize {
        if j + 1 < self.points {
            j + 1
        } else {
            0
        }
    }

    /// The number of points in a period.
    #[inline]
    pub fn points(&self) -> usize {
        self.points
    }

    /// The step from point j of a period to the next, s.
    pub fn step(&self, j: usize) -> f64 {
        if j + 1 < self.points {
            self.offsets[j + 1] - self.offsets[j]
        } else {
            self.period - self.offsets[j]
        }
    }
}

/// A bank of groups of tones stepping along a [`Lattice`]: each group its own `(S, C)`.
/// The tones are held four to a block (`Block`), so that the per-tone work is straight-line
/// arithmetic on four lanes; where the processor has AVX the blocks are worked in its 256-bit
/// registers (without FMA, so every product and sum is rounded as without AVX: a seed gives the
/// same record on every machine).
///
/// A group of three tones or more has blocks of its own, tone i in lane i mod 4, its last block
/// padded with tones of weight 0. A group of one or two tones takes the free lanes of a block
/// where they fit (a larger group's last, or another small group's), else a block of its own:
/// its sum is then its one tone, or its two tones' single sum, whichever lanes they are in, as it
/// was in a block of its own (a group's lanes are summed `(l₀ + l₂) + (l₁ + l₃)`, the others'
/// lanes adding nothing to it). The navigation-grade vehicle's platform and base take 7 blocks
/// so instead of 9.
#[derive(Clone, Debug)]
pub struct Bank {
    blocks: Vec<Block>,
    /// How many groups.
    groups: usize,
    /// max_j |ν_j|.
    fastest: f64,
    lattice: Lattice,
    /// m.
    index: i64,
    /// m's place in its period.
    place: usize,
    /// Whether to work the blocks with AVX.
    avx: bool,
}

/// Four tones, lane by lane.
#[derive(Clone, Copy, Debug, Default)]
struct Block {
    /// The group of every tone of the block, or [`MIXED`] when the block holds tones of several
    /// (then `masks` says which lanes are whose).
    group: u8,
    /// Lane by lane, all ones where the lane's tone is of group g, else 0 (a mixed block's).
    masks: [[u64; 4]; GROUPS],
    frequency: [f64; 4],
    phase: [f64; 4],
    sin_weight: [f64; 4],
    cos_weight: [f64; 4],
    /// e^{iνΔ_j} for the lattice's steps Δ_j.
    step_cos: [[f64; 4]; POINTS],
    step_sin: [[f64; 4]; POINTS],
    /// e^{iθ(t_m)}.
    cos: [f64; 4],
    sin: [f64; 4],
}

/// The most groups a bank holds.
pub const GROUPS: usize = 3;

/// A block's group when it holds tones of several.
const MIXED: u8 = u8::MAX;

/// A lane's group when it holds no tone (padding).
const FREE: u8 = u8::MAX;

impl Bank {
    /// A bank of `groups` (at most [`GROUPS`]) of tones on `lattice`, standing at its point
    /// `first`.
    pub fn new(groups: Vec<Vec<Tone>>, lattice: Lattice, first: i64) -> Self {
        assert!(groups.len() <= GROUPS, "at most {GROUPS} groups");
        let fastest = groups
            .iter()
            .flatten()
            .map(|t| t.frequency.abs())
            .fold(0.0, f64::max);
        // Each block's lanes' groups, then the blocks made from them.
        let mut layout: Vec<[(u8, Option<Tone>); 4]> = Vec::new();
        for (g, tones) in groups.iter().enumerate().filter(|(_, t)| t.len() > 2) {
            for four in tones.chunks(4) {
                let mut lanes = [(FREE, None); 4];
                for (l, t) in four.iter().enumerate() {
                    lanes[l] = (g as u8, Some(*t));
                }
                layout.push(lanes);
            }
        }
        for (g, tones) in groups
            .iter()
            .enumerate()
            .filter(|(_, t)| (1..=2).contains(&t.len()))
        {
            let fits = |lanes: &[(u8, Option<Tone>); 4]| {
                lanes.iter().filter(|(group, _)| *group == FREE).count() >= tones.len()
            };
            let k = match layout.iter().position(fits) {
                Some(k) => k,
                None => {
                    layout.push([(FREE, None); 4]);
                    layout.len() - 1
                }
            };
            let mut free = (0..4)
                .filter(|&l| layout[k][l].0 == FREE)
                .collect::<Vec<_>>();
            free.truncate(tones.len());
            for (&l, t) in free.iter().zip(tones) {
                layout[k][l] = (g as u8, Some(*t));
            }
        }
        let blocks = layout
            .iter()
            .map(|lanes| {
                // The padding: frequency 0 and weights 0, its phasor 1 (it adds exactly 0).
                let mut b = Block {
                    step_cos: [[1.0; 4]; POINTS],
                    ..Block::default()
                };
                for (l, (g, tone)) in lanes.iter().enumerate() {
                    let Some(t) = tone else { continue };
                    b.frequency[l] = t.frequency;
                    b.phase[l] = t.phase;
                    b.sin_weight[l] = t.sin_weight;
                    b.cos_weight[l] = t.cos_weight;
                    b.masks[usize::from(*g)][l] = u64::MAX;
                    for j in 0..lattice.points {
                        let step = Turn::of(t.frequency * lattice.step(j));
                        b.step_cos[j][l] = step.cos;
                        b.step_sin[j][l] = step.sin;
                    }
                }
                let mut used = lanes.iter().map(|(g, _)| *g).filter(|&g| g != FREE);
                let first = used.next().unwrap_or(0);
                b.group = if used.all(|g| g == first) {
                    first
                } else {
                    MIXED
                };
                b
            })
            .collect();
        #[cfg(target_arch = "x86_64")]
        let avx = std::is_x86_feature_detected!("avx");
        #[cfg(not(target_arch = "x86_64"))]
        let avx = false;
        let mut bank = Self {
            blocks,
            groups: groups.len(),
            fastest,
            lattice,
            index: first,
            place: lattice.position(first).1,
            avx,
        };
        bank.anchor();
        bank
    }

    /// The phasors at the current grid point from sines and cosines: `e^{i(ν_j·t_m + p_j)}`.
    fn anchor(&mut self) {
        let t = self.lattice.time(self.index);
        for b in &mut self.blocks {
            for l in 0..4 {
                let z = Turn::of(b.frequency[l] * t + b.phase[l]);
                b.sin[l] = z.sin;
                b.cos[l] = z.cos;
            }
        }
    }

    /// Steps to the next grid point.
    #[inline]
    pub fn advance(&mut self) {
        // The step from the point left.
        let j = self.place;
        self.place = self.lattice.after(j);
        self.index += 1;
        if self.index % ANCHOR == 0 {
            self.anchor();
            return;
        }
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: the processor has AVX, checked when the bank was made.
            unsafe { advance_avx(&mut self.blocks, j) };
            return;
        }
        advance_blocks(&mut self.blocks, j);
    }

    /// Each group's `(S, C)` at `t_m + delta`, into `out` (one per group), or `false` when
    /// some tone would turn by more than [`SMALL`].
    #[inline]
    pub fn sums(&self, delta: f64, out: &mut [(f64, f64)]) -> bool {
        if self.fastest * delta.abs() > SMALL {
            return false;
        }
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: the processor has AVX, checked when the bank was made.
            unsafe { sums_avx(&self.blocks, self.groups, delta, out) };
            return true;
        }
        sums_blocks(&self.blocks, self.groups, delta, out);
        true
    }
}

/// `z ← z·e^{iνΔ}`, block by block.
#[inline(always)]
fn advance_blocks(blocks: &mut [Block], j: usize) {
    for b in blocks {
        let (c0, s0) = (b.cos, b.sin);
        let (wc, ws) = (b.step_cos[j], b.step_sin[j]);
        b.cos = lanes(|l| c0[l] * wc[l] - s0[l] * ws[l]);
        b.sin = lanes(|l| s0[l] * wc[l] + c0[l] * ws[l]);
    }
}

/// [`advance_blocks`] in AVX's 256-bit registers: the same products and differences, each
/// rounded as there.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn advance_avx(blocks: &mut [Block], j: usize) {
    use core::arch::x86_64::*;
    for b in blocks {
        // SAFETY: every pointer is to a [f64; 4] of the block (unaligned loads and stores).
        unsafe {
            let c0 = _mm256_loadu_pd(b.cos.as_ptr());
            let s0 = _mm256_loadu_pd(b.sin.as_ptr());
            let wc = _mm256_loadu_pd(b.step_cos[j].as_ptr());
            let ws = _mm256_loadu_pd(b.step_sin[j].as_ptr());
            let c = _mm256_sub_pd(_mm256_mul_pd(c0, wc), _mm256_mul_pd(s0, ws));
            let s = _mm256_add_pd(_mm256_mul_pd(s0, wc), _mm256_mul_pd(c0, ws));
            _mm256_storeu_pd(b.cos.as_mut_ptr(), c);
            _mm256_storeu_pd(b.sin.as_mut_ptr(), s);
        }
    }
}

/// A group's lanes summed: `(l₀ + l₂) + (l₁ + l₃)`, the order [`sums_avx`] adds them in.
#[inline(always)]
fn total(l: [f64; 4]) -> f64 {
    (l[0] + l[2]) + (l[1] + l[3])
}

/// Each tone's weighted `sin θ(t_m + δ)` and `cos θ(t_m + δ)` added lane by lane over its
/// group's blocks (which are consecutive), each group's lanes then summed into `out`.
#[inline(always)]
fn sums_blocks(blocks: &[Block], groups: usize, delta: f64, out: &mut [(f64, f64)]) {
    let mut acc = [([0.0; 4], [0.0; 4]); GROUPS];
    for b in blocks {
        // [`small`] lane by lane, each step its own loop over the four lanes (which the
        // compiler turns into one vector operation each).
        let x = lanes(|l| b.frequency[l] * delta);
        let x2 = lanes(|l| x[l] * x[l]);
        let ts = lanes(|l| x[l] * (1.0 - x2[l] * (1.0 / 6.0) * (1.0 - x2[l] * (1.0 / 20.0))));
        let tc = lanes(|l| {
            1.0 - x2[l] * 0.5 * (1.0 - x2[l] * (1.0 / 12.0) * (1.0 - x2[l] * (1.0 / 30.0)))
        });
        let s = lanes(|l| b.sin_weight[l] * (b.sin[l] * tc[l] + b.cos[l] * ts[l]));
        let c = lanes(|l| b.cos_weight[l] * (b.cos[l] * tc[l] - b.sin[l] * ts[l]));
        let mut add = |g: usize, mask: [u64; 4]| {
            let (sums, cosums) = &mut acc[g];
            for l in 0..4 {
                // A lane of another group adds +0 (a sum from +0 is never −0: unchanged).
                sums[l] += f64::from_bits(s[l].to_bits() & mask[l]);
                cosums[l] += f64::from_bits(c[l].to_bits() & mask[l]);
            }
        };
        if b.group == MIXED {
            for (g, &mask) in b.masks.iter().enumerate().take(groups) {
                add(g, mask);
            }
        } else {
            add(usize::from(b.group), [u64::MAX; 4]);
        }
    }
    for (o, (sums, cosums)) in out.iter_mut().zip(acc).take(groups) {
        *o = (total(sums), total(cosums));
    }
}

/// Four lanes of `f`.
#[inline(always)]
fn lanes(f: impl Fn(usize) -> f64) -> [f64; 4] {
    [f(0), f(1), f(2), f(3)]
}

/// [`sums_blocks`] in AVX's 256-bit registers: the same operations in the same order, each
/// rounded as there (no FMA), so the same sums to the bit; a group's lanes are kept in
/// registers over its blocks.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn sums_avx(blocks: &[Block], groups: usize, delta: f64, out: &mut [(f64, f64)]) {
    use core::arch::x86_64::*;
    let k = |v: f64| _mm256_set1_pd(v);
    let one = k(1.0);
    let d = k(delta);
    // (l₀ + l₂) + (l₁ + l₃) of a register.
    let reduce = |v: __m256d| {
        let pair = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd::<1>(v));
        _mm_cvtsd_f64(_mm_add_sd(pair, _mm_unpackhi_pd(pair, pair)))
    };
    let mut acc = [(_mm256_setzero_pd(), _mm256_setzero_pd()); GROUPS];
    for b in blocks {
        // SAFETY: every pointer is to a [f64; 4] or a [u64; 4] (unaligned loads).
        unsafe {
            let x = _mm256_mul_pd(_mm256_loadu_pd(b.frequency.as_ptr()), d);
            let x2 = _mm256_mul_pd(x, x);
            // x·(1 − x²/6·(1 − x²/20))
            let inner = _mm256_sub_pd(one, _mm256_mul_pd(x2, k(1.0 / 20.0)));
            let ts = _mm256_mul_pd(
                x,
                _mm256_sub_pd(one, _mm256_mul_pd(_mm256_mul_pd(x2, k(1.0 / 6.0)), inner)),
            );
            // 1 − x²/2·(1 − x²/12·(1 − x²/30))
            let inner = _mm256_sub_pd(one, _mm256_mul_pd(x2, k(1.0 / 30.0)));
            let middle = _mm256_sub_pd(one, _mm256_mul_pd(_mm256_mul_pd(x2, k(1.0 / 12.0)), inner));
            let tc = _mm256_sub_pd(one, _mm256_mul_pd(_mm256_mul_pd(x2, k(0.5)), middle));
            let s0 = _mm256_loadu_pd(b.sin.as_ptr());
            let c0 = _mm256_loadu_pd(b.cos.as_ptr());
            let s = _mm256_mul_pd(
                _mm256_loadu_pd(b.sin_weight.as_ptr()),
                _mm256_add_pd(_mm256_mul_pd(s0, tc), _mm256_mul_pd(c0, ts)),
            );
            let c = _mm256_mul_pd(
                _mm256_loadu_pd(b.cos_weight.as_ptr()),
                _mm256_sub_pd(_mm256_mul_pd(c0, tc), _mm256_mul_pd(s0, ts)),
            );
            if b.group == MIXED {
                for (g, mask) in b.masks.iter().enumerate().take(groups) {
                    // A lane of another group adds +0 (a sum from +0 is never −0: unchanged).
                    let m = _mm256_castsi256_pd(_mm256_loadu_si256(mask.as_ptr().cast()));
                    let (sums, cosums) = &mut acc[g];
                    *sums = _mm256_add_pd(*sums, _mm256_and_pd(s, m));
                    *cosums = _mm256_add_pd(*cosums, _mm256_and_pd(c, m));
                }
            } else {
                let (sums, cosums) = &mut acc[usize::from(b.group)];
                *sums = _mm256_add_pd(*sums, s);
                *cosums = _mm256_add_pd(*cosums, c);
            }
        }
    }
    for (o, (sums, cosums)) in out.iter_mut().zip(acc).take(groups) {
        *o = (reduce(sums), reduce(cosums));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Direct sums at `t`, the reference.
    fn direct(tones: &[Tone], t: f64) -> (f64, f64) {
        tones.iter().fold((0.0, 0.0), |(s, c), k| {
            let (sin, cos) = (k.frequency * t + k.phase).sin_cos();
            (s + k.sin_weight * sin, c + k.cos_weight * cos)
        })
    }

    fn tones() -> Vec<Tone> {
        [
            (0.087, 0.3),
            (-2.1, 1.0),
            (63.0, 4.0),
            (199.2, 0.2),
            (1.0e-3, 2.0),
        ]
        .iter()
        .enumerate()
        .map(|(i, &(frequency, phase))| Tone {
            frequency,
            phase,
            sin_weight: 1.0 + i as f64,
            cos_weight: 0.5 - i as f64,
        })
        .collect()
    }

    #[test]
    fn the_series_is_the_sine_to_rounding() {
        for x in [0.0, 1e-9, -3e-5, 1e-3, -7e-3, SMALL, -SMALL] {
            let (s, c) = x.sin_cos();
            let t = small(x);
            assert!((t.sin - s).abs() <= 2e-18 + 1e-16 * s.abs(), "sin {x}");
            assert!((t.cos - c).abs() <= 2.3e-16, "cos {x}");
        }
    }

    /// Along 10⁵ grid points (past hundreds of re-anchorings) and at offsets within the limit,
    /// the bank's sums equal the direct sines to the rounding of the phases themselves: at
    /// t ≤ 25 s the phase `ν·t + p` of the fastest tone (ν = 199.2 rad/s) is rounded by up to
    /// ε·|ν|·t ≈ 1.1·10⁻¹⁶ × 5000 = 5.5·10⁻¹³ rad, in the reference and in the bank alike, so
    /// the sums may differ by 2 × 5.5·10⁻¹³ × Σ|w| (≈ 2.6·10⁻¹¹ here; 7.3·10⁻¹² seen).
    #[test]
    fn the_bank_follows_the_direct_sums() {
        let tones = tones();
        let spacing = 2.5e-4;
        // Two groups, to check that each sums its own.
        let groups = vec![tones[..2].to_vec(), tones[2..].to_vec()];
        let mut bank = Bank::new(groups, Lattice::uniform(spacing), -4);
        let weights: f64 = tones
            .iter()
            .map(|t| t.sin_weight.abs() + t.cos_weight.abs())
            .sum();
        let mut worst: f64 = 0.0;
        for m in -4..100_000i64 {
            for delta in [0.0, 3e-6, -5e-5] {
                let t = m as f64 * spacing + delta;
                let mut out = [(0.0, 0.0); 2];
                assert!(bank.sums(delta, &mut out));
                for (group, (s, c)) in [&tones[..2], &tones[2..]].iter().zip(out) {
                    let (rs, rc) = direct(group, t);
                    worst = worst.max((s - rs).abs()).max((c - rc).abs());
                }
            }
            bank.advance();
        }
        let bound = 2.0 * (f64::EPSILON / 2.0) * 199.2 * 25.0 * weights;
        assert!(worst < bound, "worst {worst:e}, bound {bound:e}");
    }

    /// The AVX path and the portable one give the same bits, stepping and summing.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_and_portable_paths_agree_to_the_bit() {
        if !std::is_x86_feature_detected!("avx") {
            return;
        }
        let groups = vec![tones()[..3].to_vec(), tones()[3..].to_vec()];
        let mut bank = Bank::new(groups, Lattice::periodic(1e-3, &[0.0, 2.7e-4, 7.2e-4]), 0);
        let mut portable = bank.blocks.clone();
        for m in 0..1000 {
            let delta = 1e-6 * (m as f64 * 0.37).sin();
            let (mut a, mut b) = ([(0.0, 0.0); GROUPS], [(0.0, 0.0); GROUPS]);
            // SAFETY: the processor has AVX, just checked.
            unsafe { sums_avx(&bank.blocks, bank.groups, delta, &mut a) };
            sums_blocks(&bank.blocks, bank.groups, delta, &mut b);
            assert_eq!(a, b, "sums at {m}");
            // SAFETY: as above.
            let j = (m % 3) as usize;
            unsafe { advance_avx(&mut bank.blocks, j) };
            advance_blocks(&mut portable, j);
            for (x, y) in bank.blocks.iter().zip(&portable) {
                assert_eq!((x.sin, x.cos), (y.sin, y.cos), "phasors at {m}");
            }
        }
    }

    /// Small groups packed into other groups' free lanes sum as they do alone, to the bit: a
    /// group of five tones, one of one and one of two, in one bank of two blocks, against each
    /// group in a bank of its own, over 1000 steps of a three-point lattice at offsets within
    /// the limit; AVX and portable alike.
    #[test]
    fn packed_groups_sum_as_alone() {
        let all = tones();
        let extra: Vec<Tone> = all
            .iter()
            .map(|t| Tone {
                frequency: 0.7 * t.frequency,
                phase: t.phase + 1.0,
                ..*t
            })
            .collect();
        let groups = vec![all.clone(), vec![extra[1]], vec![extra[2], extra[3]]];
        let lattice = Lattice::periodic(1e-3, &[0.0, 2.7e-4, 7.2e-4]);
        let mut bank = Bank::new(groups.clone(), lattice, -3);
        assert_eq!(bank.blocks.len(), 2, "five tones and three in two blocks");
        let mut alone: Vec<Bank> = groups
            .iter()
            .map(|g| Bank::new(vec![g.clone()], lattice, -3))
            .collect();
        for m in 0..1000 {
            let delta = 2e-6 * (m as f64 * 0.37).sin();
            let mut out = [(0.0, 0.0); 3];
            assert!(bank.sums(delta, &mut out));
            let mut portable = [(0.0, 0.0); 3];
            sums_blocks(&bank.blocks, bank.groups, delta, &mut portable);
            assert_eq!(out, portable, "AVX against portable at {m}");
            for (g, b) in alone.iter_mut().enumerate() {
                let mut one = [(0.0, 0.0)];
                assert!(b.sums(delta, &mut one));
                assert_eq!(out[g], one[0], "group {g} at {m}");
                b.advance();
            }
            bank.advance();
        }
    }

    #[test]
    fn a_large_offset_is_refused() {
        let bank = Bank::new(vec![tones()], Lattice::uniform(1e-3), 0);
        let mut out = [(0.0, 0.0)];
        // 199.2 rad/s × 60 µs = 0.012 > SMALL.
        assert!(!bank.sums(6e-5, &mut out));
        assert!(!bank.sums(-6e-5, &mut out));
        assert!(bank.sums(4e-5, &mut out));
    }

    #[test]
    fn an_empty_bank_sums_to_zero() {
        let bank = Bank::new(vec![vec![], vec![]], Lattice::uniform(1e-3), 7);
        let mut out = [(1.0, 1.0); 2];
        assert!(bank.sums(1.0, &mut out));
        assert_eq!(out, [(0.0, 0.0); 2]);
    }
}
