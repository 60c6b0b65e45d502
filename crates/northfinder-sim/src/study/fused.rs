//! Monte Carlo trials of white sensor noise, fused: each trial's noise is drawn and dotted with
//! the north finder's weights, and no record, nor any per-sample work of the finder, is repeated.
//!
//! When a scenario's only randomness is white noise on the readings
//! ([`Simulator::white_only`]), every trial shares one clock, one encoder record and one
//! noise-free record; trial sample k reads `x_k = s_k + σ·w_k`. The lock-in sums are linear in
//! the readings ([`northfinder_core::trace`]), so one traced run of the finder over the
//! noise-free record gives, for every revolution r and every value sum f (of the instruments
//! 1, ρ_c, ρ_s) of each channel, the weights `W_{r,f,k}` (sample k's instruments) with
//!
//! ```text
//! sum_{r,f} = Σ_k W_{r,f,k}·(x_k − x_o)       (x_o the run's first reading)
//! ```
//!
//! and the squared second differences of the white-noise estimate are summed directly. A trial
//! is then 2n Gaussian draws, one pass over them (a multiply-add per sample and channel for each
//! of the three sums, or for one where the square wave's cos and sin weights are ± the mean's,
//! the square wave inside a quadrant), the side fit's sixteen value sums of each channel over
//! the whole revolutions and over the taper's two ramps ([`northfinder_core::beside`],
//! [`northfinder_core::window`]: the σ and the window choice), the second differences, and one
//! solve
//! ([`Closed::solve_with`]): the same answer as simulating its record and feeding it through the
//! finder, to round-off (tested), and the noise drawn in the unfused order from the trial's own
//! stream, so any thread count gives the same bits. (A linear-drift fit would need the trend's
//! sums as well; no Monte Carlo method asks for one, and a plan refuses it.)

use northfinder_core::beside::{self, Terms};
use northfinder_core::finder::Closed;
use northfinder_core::trace::{self, Revolution, SideValues, Trace};
use northfinder_core::{Error, NorthFinder, Solution};
use rand::Rng;
use rand_distr::Distribution;
use rand_distr::StandardNormal;

use crate::simulate::{rng, Simulator};
use northfinder_solve::Method;

/// A (gyro, accelerometer) pair: the two channels side by side, as the draws come.
type Pair = [f64; 2];

/// The value sums a plan weighs: those of the instruments 1, ρ_c, ρ_s (no trend).
const FIELDS: usize = 3;

/// One revolution's weights of both channels' value sums over samples `start..`, as
///
/// `sum_f = Σ_k W_f,k·(x_k − x_o) = A_f + σ·(Σ_k W_f,k·w_k − w_o·Σ_k W_f,k)`
///
/// with `x_k = s_k + σ·w_k`, the noise-free part `A_f = Σ_k W_f,k·(s_k − s_o)` once for all.
#[derive(Clone, Debug)]
struct Turn {
    /// The geometry's sums (their value sums replaced trial by trial).
    sums: Revolution,
    /// The first sample whose reading it weighs.
    start: usize,
    weights: Layout,
    /// Per field: the noise-free part A_f and the weights' total Σ_k W_f,k.
    clean: [Pair; FIELDS],
    total: [Pair; FIELDS],
    /// The revolution's own taper ([`northfinder_core::spread::Ramps`]): each ramp sample's
    /// index and weights `(w − 1)·(1, cos, sin)`, one for both channels, with their noise-free
    /// sums and totals as for the fields.
    ramp: Vec<(usize, [f64; FIELDS])>,
    ramp_clean: [Pair; FIELDS],
    ramp_total: [Pair; FIELDS],
}

/// Each sample's weights, field by field: one number for both channels when their lock-ins are
/// the same (the usual mounting: half the memory a trial reads), in [`Block`]s; else a pair.
#[derive(Clone, Debug)]
enum Layout {
    Shared(Vec<Block>),
    Own(Vec<[Pair; FIELDS]>),
}

/// Consecutive samples' shared weights, from sample `start` of the revolution's.
#[derive(Clone, Debug)]
struct Block {
    start: usize,
    weights: Weights,
}

#[derive(Clone, Debug)]
enum Weights {
    /// Samples whose cos and sin weights are their mean weight times fixed signs: the square
    /// wave's, away from its switches (the sample's arc inside one quadrant, where its
    /// instruments are (1, ±1, ±1)). Their sums are one dot product,
    /// `A = Σ_k W_mean,k·x_k`, then A, cos·A and sin·A: a third of the work and the memory.
    Signed { cos: f64, sin: f64, mean: Vec<f64> },
    /// Any others, all three fields.
    Any(Vec<[f64; FIELDS]>),
}

impl Block {
    /// The blocks of a revolution's shared weights: runs of samples with the same signs, and
    /// runs of the others.
    fn split(weights: &[[f64; FIELDS]]) -> Vec<Block> {
        // The signs (cos, sin) that turn a sample's mean weight into its other two, exactly.
        let signs = |[m, c, s]: [f64; FIELDS]| {
            let sign = |x: f64| {
                if x == m {
                    Some(1.0)
                } else if x == -m {
                    Some(-1.0)
                } else {
                    None
                }
            };
            (m != 0.0).then_some(())?;
            Some((sign(c)?, sign(s)?))
        };
        let mut blocks: Vec<Block> = Vec::new();
        for (k, &w) in weights.iter().enumerate() {
            let here = signs(w);
            match (blocks.last_mut(), here) {
                (
                    Some(Block {
                        weights: Weights::Signed { cos, sin, mean },
                        ..
                    }),
                    Some(signs),
                ) if (*cos, *sin) == signs => mean.push(w[0]),
                (
                    Some(Block {
                        weights: Weights::Any(any),
                        ..
                    }),
                    None,
                ) => any.push(w),
                (_, Some((cos, sin))) => blocks.push(Block {
                    start: k,
                    weights: Weights::Signed {
                        cos,
                        sin,
                        mean: vec![w[0]],
                    },
                }),
                (_, None) => blocks.push(Block {
                    start: k,
                    weights: Weights::Any(vec![w]),
                }),
            }
        }
        blocks
    }

    /// The block's `Σ_k W_f,k ⊙ x_k` for every field, `x` the revolution's draws.
    fn dot(&self, x: &[Pair]) -> [Pair; FIELDS] {
        let x = &x[self.start..];
        match &self.weights {
            Weights::Signed { cos, sin, mean } => {
                let a = dot(mean, x, |w, _| [*w; 2]);
                [a[0], mul([*cos; 2], a[0]), mul([*sin; 2], a[0])]
            }
            Weights::Any(w) => dot(w, x, |w, f| [w[f]; 2]),
        }
    }
}

impl Turn {
    fn new((sums, start, unit, ramp): &Traced, readings: &[Pair], origin: Pair) -> Self {
        let (sums, start) = (*sums, *start);
        let mut ramp_clean = [[0.0; 2]; FIELDS];
        let mut ramp_total = [[0.0; 2]; FIELDS];
        for &(k, w) in ramp {
            for f in 0..FIELDS {
                ramp_clean[f] = add(ramp_clean[f], mul([w[f]; 2], sub(readings[k], origin)));
                ramp_total[f] = add(ramp_total[f], [w[f]; 2]);
            }
        }
        let pairs: Vec<[Pair; FIELDS]> = unit
            .iter()
            .map(|(g, a)| core::array::from_fn(|f| [g[f], a[f]]))
            .collect();
        let readings = &readings[start..];
        let mut clean = [[0.0; 2]; FIELDS];
        let mut total = [[0.0; 2]; FIELDS];
        for (w, x) in pairs.iter().zip(readings) {
            for f in 0..FIELDS {
                clean[f] = add(clean[f], mul(w[f], sub(*x, origin)));
                total[f] = add(total[f], w[f]);
            }
        }
        let weights = if pairs.iter().all(|w| w.iter().all(|p| p[0] == p[1])) {
            let shared: Vec<[f64; FIELDS]> = pairs.iter().map(|w| w.map(|p| p[0])).collect();
            Layout::Shared(Block::split(&shared))
        } else {
            Layout::Own(pairs)
        };
        Self {
            sums,
            start,
            weights,
            clean,
            total,
            ramp: ramp.clone(),
            ramp_clean,
            ramp_total,
        }
    }

    /// This revolution's sums for a trial's white draws (the first sample's `w_o`).
    fn sums(&self, white: &[Pair], w_o: Pair, sigma: Pair) -> Revolution {
        let white = &white[self.start..];
        let dot = match &self.weights {
            Layout::Shared(blocks) => blocks.iter().fold([[0.0; 2]; FIELDS], |sum, b| {
                let d = b.dot(white);
                core::array::from_fn(|f| add(sum[f], d[f]))
            }),
            Layout::Own(w) => dot(w, white, |w, f| w[f]),
        };
        let mut r = self.sums;
        let value: [Pair; FIELDS] = core::array::from_fn(|f| {
            add(
                self.clean[f],
                mul(sigma, sub(dot[f], mul(w_o, self.total[f]))),
            )
        });
        for (c, sums) in [&mut r.gyro, &mut r.accel].into_iter().enumerate() {
            for (f, v) in value.iter().enumerate() {
                sums.ry[f] = v[c];
            }
        }
        let mut ramp = [[0.0; 2]; FIELDS];
        for &(k, w) in &self.ramp {
            for (f, r) in ramp.iter_mut().enumerate() {
                *r = add(*r, mul([w[f]; 2], white[k - self.start]));
            }
        }
        for (f, d) in ramp.iter().enumerate() {
            let v = add(
                self.ramp_clean[f],
                mul(sigma, sub(*d, mul(w_o, self.ramp_total[f]))),
            );
            r.ramps.values[0][f] = v[0];
            r.ramps.values[1][f] = v[1];
        }
        r
    }
}

/// `Σ_k W_f,k ⊙ x_k` for every field in one pass over the draws, in two interleaved partial
/// sums (`weight(w, f)` the pair of weights of field f).
#[inline(always)]
fn dot<W>(w: &[W], x: &[Pair], weight: impl Fn(&W, usize) -> Pair) -> [Pair; FIELDS] {
    let n = w.len().min(x.len());
    let (w, x) = (&w[..n], &x[..n]);
    let mut acc = [[[0.0; 2]; FIELDS]; 2];
    let (wc, xc) = (w.chunks_exact(2), x.chunks_exact(2));
    let tail = wc.remainder().iter().zip(xc.remainder());
    for (ws, xs) in wc.zip(xc) {
        for (acc, (w, x)) in acc.iter_mut().zip(ws.iter().zip(xs)) {
            for (f, a) in acc.iter_mut().enumerate() {
                *a = add(*a, mul(weight(w, f), *x));
            }
        }
    }
    let mut out: [Pair; FIELDS] = core::array::from_fn(|f| add(acc[0][f], acc[1][f]));
    for (w, x) in tail {
        for (f, o) in out.iter_mut().enumerate() {
            *o = add(*o, mul(weight(w, f), *x));
        }
    }
    out
}

fn add(a: Pair, b: Pair) -> Pair {
    [a[0] + b[0], a[1] + b[1]]
}

fn sub(a: Pair, b: Pair) -> Pair {
    [a[0] - b[0], a[1] - b[1]]
}

fn mul(a: Pair, b: Pair) -> Pair {
    [a[0] * b[0], a[1] * b[1]]
}

/// A revolution as traced: the geometry's sums, the first sample weighed, each sample's
/// instruments (gyro, accelerometer): its reading's weights in the value sums, and its own
/// taper's ramp samples ([`Turn::ramp`]).
type Traced = (
    Revolution,
    usize,
    Vec<([f64; FIELDS], [f64; FIELDS])>,
    Vec<(usize, [f64; FIELDS])>,
);

/// The longest record fused: 2²¹ samples (≈ 5.8 h at 100 Hz). A plan holds about 100 bytes a
/// sample (the noise-free readings, each revolution's weights, the second differences) and each
/// thread 16 bytes a sample of draws, ≈ 270 MB at the limit on two threads; longer records run
/// unfused, each trial streamed through the finder in bounded memory.
pub const MAX_SAMPLES: usize = 1 << 21;

/// The plan of a fused Monte Carlo: one scenario, one method.
#[derive(Clone, Debug)]
pub struct Plan {
    sigma: Pair,
    /// The run's first sample, its noise-free readings.
    first: usize,
    first_clean: Pair,
    closed: Closed,
    turns: Vec<Turn>,
    /// The runs of samples whose second differences the white-noise estimate sums, each with
    /// the noise-free readings' second differences.
    second: Vec<(usize, Vec<Pair>)>,
    /// The side fit's sums ([`SideValues`]).
    side: SidePlan,
    samples: usize,
}

/// The side fit's value sums as weights of the readings: for the samples of the whole
/// revolutions, of the start ramp and of the last whole revolution's end ramp, each sample's
/// index, the seeds of its regressors x ([`northfinder_core::trace::Traced::side`]) and its
/// weight (1, or the taper's w − 1); the noise-free sums and each set's `Σ weight·x`.
///
/// Each set's regressors are built once, sample by sample ([`SidePlan::bases`]), where they fit
/// in [`BASES_MAX`] samples: a trial then reads them rather than running the harmonics'
/// recurrence again (the same numbers, so the same sums to the bit).
#[derive(Clone, Debug, Default)]
struct SidePlan {
    sets: [Vec<(usize, [f64; 3], f64)>; 3],
    /// Each set's regressors `x`, in its order; empty where the set is longer than
    /// [`BASES_MAX`] (a trial then builds them as it goes).
    bases: [Vec<Terms>; 3],
    clean: SideValues,
    totals: [Terms; 3],
}

/// The most samples whose side-fit regressors a plan keeps (128 bytes each: 32 MiB).
const BASES_MAX: usize = 1 << 18;

impl SidePlan {
    fn new(seen: &[Seen], whole: usize, readings: &[Pair], origin: Pair) -> Self {
        let mut plan = Self::default();
        for p in seen.iter().filter(|p| (p.revolution as usize) < whole) {
            plan.sets[0].push((p.sample, p.side, 1.0));
            if let Some(w) = p.start_ramp {
                plan.sets[1].push((p.sample, p.side, w - 1.0));
            }
            if let (Some(w), true) = (p.end_ramp, p.revolution as usize + 1 == whole) {
                plan.sets[2].push((p.sample, p.side, w - 1.0));
            }
        }
        let clean = plan
            .sets
            .clone()
            .map(|set| side_dot(&set, |k| sub(readings[k], origin)));
        plan.clean = SideValues {
            whole: clean[0],
            start: clean[1],
            end: clean[2],
        };
        plan.totals = plan
            .sets
            .clone()
            .map(|set| side_dot(&set, |_| [1.0, 1.0])[0]);
        plan.bases = core::array::from_fn(|i| {
            let set = &plan.sets[i];
            if set.len() > BASES_MAX {
                return Vec::new();
            }
            set.iter()
                .map(|&(_, [c, s, tau], _)| beside::basis(c, s, tau))
                .collect()
        });
        plan
    }

    /// The side fit's value sums of a trial's draws: `clean + σ·(Σ weight·x·w_k − w_o·Σ weight·x)`.
    fn values(&self, white: &[Pair], w_o: Pair, sigma: Pair) -> SideValues {
        let sums: [[Terms; 2]; 3] = core::array::from_fn(|s| {
            let (set, bases) = (&self.sets[s], &self.bases[s]);
            let noise = if bases.len() == set.len() {
                side_dot_with(set, bases, |k| white[k])
            } else {
                side_dot(set, |k| white[k])
            };
            let clean = [self.clean.whole, self.clean.start, self.clean.end][s];
            core::array::from_fn(|c| {
                core::array::from_fn(|i| {
                    clean[c][i] + sigma[c] * (noise[c][i] - w_o[c] * self.totals[s][i])
                })
            })
        });
        SideValues {
            whole: sums[0],
            start: sums[1],
            end: sums[2],
        }
    }
}

/// `Σ weight·x_k·y_k` of both channels over a set of samples, `y(k)` sample k's pair, its
/// regressors built as it goes.
fn side_dot(set: &[(usize, [f64; 3], f64)], y: impl Fn(usize) -> Pair) -> [Terms; 2] {
    side_sums(
        set,
        |j| {
            let [c, s, tau] = set[j].1;
            beside::basis(c, s, tau)
        },
        y,
    )
}

/// `Σ weight·x·y` over a set, `x(j)` its j-th sample's regressors: the one loop of
/// [`side_dot`] and [`side_dot_with`].
#[inline(always)]
fn side_sums(
    set: &[(usize, [f64; 3], f64)],
    x: impl Fn(usize) -> Terms,
    y: impl Fn(usize) -> Pair,
) -> [Terms; 2] {
    let mut out = [[0.0; beside::TERMS]; 2];
    for (j, &(k, _, weight)) in set.iter().enumerate() {
        let x = x(j);
        let [g, a] = mul([weight; 2], y(k));
        for i in 0..beside::TERMS {
            out[0][i] += x[i] * g;
            out[1][i] += x[i] * a;
        }
    }
    out
}

/// [`side_dot`] with each sample's regressors given (`bases`, in the set's order): the same
/// operations in the same order, so the same sums to the bit. Where the processor has AVX, its
/// sixteen 256-bit registers hold all 32 sums (SSE2's sixteen 128-bit ones spill them); AVX
/// alone, without FMA, rounds every product and sum as SSE2 does.
fn side_dot_with(
    set: &[(usize, [f64; 3], f64)],
    bases: &[Terms],
    y: impl Fn(usize) -> Pair,
) -> [Terms; 2] {
    #[cfg(target_arch = "x86_64")]
    if std::is_x86_feature_detected!("avx") {
        // SAFETY: the processor has AVX, just checked.
        return unsafe { side_dot_avx(set, bases, y) };
    }
    side_dot_kept(set, bases, y)
}

/// [`side_dot_kept`] compiled for AVX.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn side_dot_avx(
    set: &[(usize, [f64; 3], f64)],
    bases: &[Terms],
    y: impl Fn(usize) -> Pair,
) -> [Terms; 2] {
    side_dot_kept(set, bases, y)
}

#[inline(always)]
fn side_dot_kept(
    set: &[(usize, [f64; 3], f64)],
    bases: &[Terms],
    y: impl Fn(usize) -> Pair,
) -> [Terms; 2] {
    side_sums(&set[..bases.len()], |j| bases[j], y)
}

/// A traced sample's side-fit seeds ([`northfinder_core::trace::Traced`]).
#[derive(Clone, Copy, Debug)]
struct Seen {
    sample: usize,
    revolution: u32,
    side: [f64; 3],
    start_ramp: Option<f64>,
    end_ramp: Option<f64>,
}

/// What the trace of the noise-free run collects.
struct Recorder {
    first: Option<usize>,
    turns: Vec<Traced>,
    second: Vec<(u32, usize)>,
    seen: Vec<Seen>,
}

impl Trace for Recorder {
    fn restart(&mut self, _index: usize) {
        self.first = None;
        self.turns.clear();
        self.second.clear();
        self.seen.clear();
    }

    fn sample(&mut self, p: &trace::Traced) {
        self.first.get_or_insert(p.sample);
        let r = p.revolution as usize;
        if self.turns.len() <= r {
            self.turns
                .push((Revolution::default(), p.sample, Vec::new(), Vec::new()));
        }
        let (_, start, unit, ramp) = &mut self.turns[r];
        if let Some(w) = p.begin_ramp.or(p.end_ramp) {
            let [c, s, _] = p.side;
            ramp.push((p.sample, [w - 1.0, (w - 1.0) * c, (w - 1.0) * s]));
        }
        let i = p.sample - *start;
        if unit.len() <= i {
            unit.resize(i + 1, Default::default());
        }
        let first3 = |r: [f64; 4]| [r[0], r[1], r[2]];
        unit[i] = (first3(p.gyro), first3(p.accel));
        if p.second_difference {
            self.second.push((p.revolution, p.sample));
        }
        self.seen.push(Seen {
            sample: p.sample,
            revolution: p.revolution,
            side: p.side,
            start_ramp: p.start_ramp,
            end_ramp: p.end_ramp,
        });
    }

    fn revolution(&mut self, index: u32, sums: &Revolution) {
        self.turns[index as usize].0 = *sums;
    }
}

/// Per-thread room for a trial's draws.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    white: Vec<Pair>,
    turns: Vec<Revolution>,
}

impl Plan {
    /// The plan for `method` on `sim`, or None when the trials cannot be fused: the scenario has
    /// randomness other than white noise ([`Simulator::white_only`]), or the method is not one
    /// of the north finder's lock-ins (the band-pass and the static methods run unfused), or the
    /// record is longer than [`MAX_SAMPLES`], or the noise-free record cannot be solved (the
    /// unfused trials then report why).
    pub fn new(sim: &Simulator, method: Method) -> Option<Self> {
        // A calibrated solve is not fused: its correction is applied to each answer.
        let calibrated = sim.calibration().is_some();
        if calibrated
            || !sim.white_only()
            || !Method::DYNAMIC.contains(&method)
            || sim.len() > MAX_SAMPLES
        {
            return None;
        }
        let config = sim.setup().ok()?.config(method).ok()?;
        if config.linear_drift {
            // The trend's sums would be needed too; no Monte Carlo method fits a drift.
            return None;
        }
        let clean = sim.noise_free();
        let mut recorder = Recorder {
            first: None,
            turns: Vec::new(),
            second: Vec::new(),
            seen: Vec::new(),
        };
        let mut finder = NorthFinder::new(config);
        let mut readings = Vec::with_capacity(sim.len());
        for sample in clean.samples(rng(0, 0)) {
            readings.push([sample.gyro, sample.accel]);
            finder.push_traced(sample, &mut recorder).ok()?;
        }
        let closed = finder.close(&mut recorder);
        closed.solve().ok()?;
        let first = recorder.first?;
        let whole = closed_revolutions(&recorder);
        let turns = recorder
            .turns
            .iter()
            .take(whole)
            .map(|traced| Turn::new(traced, &readings, readings[first]))
            .collect();
        let second = runs(
            recorder
                .second
                .iter()
                .filter(|&&(r, _)| (r as usize) < whole)
                .map(|&(_, k)| k),
        )
        .into_iter()
        .map(|r| {
            let x = &readings[r.start - 1..r.end + 1];
            (r.start, x.windows(3).map(second_difference).collect())
        })
        .collect();
        let side = SidePlan::new(&recorder.seen, whole, &readings, readings[first]);
        Some(Self {
            side,
            sigma: [sim.gyro_noise(), sim.accel_noise()],
            first,
            first_clean: readings[first],
            closed,
            turns,
            second,
            samples: readings.len(),
        })
    }

    /// One trial, drawing its noise from `rng` as the unfused simulator does.
    pub fn trial<R: Rng>(&self, rng: &mut R, scratch: &mut Scratch) -> Result<Solution, Error> {
        let Scratch { white, turns } = scratch;
        // The draws in a loop of their own (the generator's state stays in registers), in the
        // unfused order: gyro, accelerometer, sample by sample.
        white.resize(self.samples, [0.0; 2]);
        for w in white.iter_mut() {
            *w = [StandardNormal.sample(rng), StandardNormal.sample(rng)];
        }
        let sigma = self.sigma;
        let w_o = white[self.first];
        let first = add(self.first_clean, mul(sigma, w_o));
        // Σ (Δ²s_k + σ·Δ²w_k)², both channels at once.
        let mut second = [0.0; 2];
        for (start, clean) in &self.second {
            second = add(second, squares(clean, &white[start - 1..], sigma));
        }
        turns.clear();
        turns.extend(self.turns.iter().map(|t| t.sums(white, w_o, sigma)));
        let side = self.side.values(white, w_o, sigma);
        self.closed
            .solve_with(turns, (first[0], first[1]), (second[0], second[1]), &side)
    }
}

/// `Σ_k (Δ²s_k + σ·Δ²w_k)²` over a run of consecutive samples, both channels at once: `clean`
/// the run's noise-free second differences, `white` its draws from the sample before it. The
/// draws slide through registers, and two interleaved partial sums halve the additions' chain.
#[inline(always)]
fn squares(clean: &[Pair], white: &[Pair], sigma: Pair) -> Pair {
    let term = |d: &Pair, [a, b, c]: [Pair; 3]| {
        let e = add(*d, mul(sigma, second_difference(&[a, b, c])));
        mul(e, e)
    };
    let white = &white[..clean.len() + 2];
    let (mut a, mut b) = (white[0], white[1]);
    let mut sums = [[0.0; 2]; 2];
    let pairs = clean.chunks_exact(2);
    let last = pairs.remainder().first();
    for (ds, cs) in pairs.zip(white[2..].chunks_exact(2)) {
        sums[0] = add(sums[0], term(&ds[0], [a, b, cs[0]]));
        sums[1] = add(sums[1], term(&ds[1], [b, cs[0], cs[1]]));
        (a, b) = (cs[0], cs[1]);
    }
    let mut sum = add(sums[0], sums[1]);
    if let Some(d) = last {
        sum = add(sum, term(d, [a, b, white[clean.len() + 1]]));
    }
    sum
}

/// `x_{k+1} − 2x_k + x_{k−1}` of three consecutive pairs.
fn second_difference(x: &[Pair]) -> Pair {
    add(sub(x[2], add(x[1], x[1])), x[0])
}

/// Increasing indices as runs of consecutive ones.
fn runs(indices: impl Iterator<Item = usize>) -> Vec<core::ops::Range<usize>> {
    let mut out: Vec<core::ops::Range<usize>> = Vec::new();
    for k in indices {
        match out.last_mut() {
            Some(r) if r.end == k => r.end = k + 1,
            _ => out.push(k..k + 1),
        }
    }
    out
}

/// The revolutions the closed run completed (every traced revolution but a trailing partial).
fn closed_revolutions(recorder: &Recorder) -> usize {
    // A revolution's sums arrive when it completes; a partial one keeps its default.
    recorder
        .turns
        .iter()
        .take_while(|(sums, ..)| sums.gyro_normal.count > 0.0)
        .count()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The weights a block list stands for, sample by sample.
    fn weights_of(blocks: &[Block]) -> Vec<[f64; FIELDS]> {
        let mut out = Vec::new();
        for b in blocks {
            assert_eq!(b.start, out.len(), "blocks are consecutive");
            match &b.weights {
                Weights::Signed { cos, sin, mean } => {
                    out.extend(mean.iter().map(|&m| [m, cos * m, sin * m]))
                }
                Weights::Any(w) => out.extend(w),
            }
        }
        out
    }

    /// Quadrant runs, switches between them, zero weights and negative zeros: the blocks give
    /// back every weight to the bit, the signed runs are whole quadrants, and the dot products
    /// agree with the three-field one to round-off.
    #[test]
    fn blocks_are_the_weights() {
        let mut weights = Vec::new();
        for (q, (c, s)) in [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)]
            .into_iter()
            .enumerate()
        {
            for k in 0..50 {
                let m = 1e-3 * (1.0 + (k as f64 * 0.37 + q as f64).sin());
                weights.push([m, c * m, s * m]);
            }
            // A switch: the sample whose arc it cuts, and a zero-weight one.
            weights.push([2e-3, 0.5e-3, -1e-3]);
            weights.push([0.0, 0.0, -0.0]);
        }
        let blocks = Block::split(&weights);
        assert_eq!(weights_of(&blocks), weights);
        let signed = blocks
            .iter()
            .filter(|b| matches!(b.weights, Weights::Signed { .. }))
            .count();
        assert_eq!((signed, blocks.len()), (4, 8));
        let x: Vec<Pair> = (0..weights.len())
            .map(|k| [(k as f64).cos(), (k as f64 * 0.5).sin()])
            .collect();
        let whole = dot(&weights, &x, |w, f| [w[f]; 2]);
        let parts = blocks.iter().fold([[0.0; 2]; FIELDS], |sum, b| {
            let d = b.dot(&x);
            core::array::from_fn(|f| add(sum[f], d[f]))
        });
        for f in 0..FIELDS {
            for c in 0..2 {
                assert!(
                    (whole[f][c] - parts[f][c]).abs() < 1e-15,
                    "{whole:?} {parts:?}"
                );
            }
        }
    }

    /// The side fit's sums from the kept regressors are the ones built as they go, to the bit
    /// (what keeps a fused Monte Carlo's answers unchanged by the cache).
    #[test]
    fn kept_regressors_give_the_same_sums() {
        let set: Vec<(usize, [f64; 3], f64)> = (0..500)
            .map(|k| {
                let a = 0.013 * k as f64;
                (
                    k * 2 + 1,
                    [a.cos(), a.sin(), k as f64 / 500.0 - 0.5],
                    1.0 - 1e-3 * k as f64,
                )
            })
            .collect();
        let bases: Vec<Terms> = set
            .iter()
            .map(|&(_, [c, s, tau], _)| beside::basis(c, s, tau))
            .collect();
        let y = |k: usize| [(k as f64 * 0.7).sin(), (k as f64 * 1.3).cos() * 1e-3];
        assert_eq!(side_dot_with(&set, &bases, y), side_dot(&set, y));
    }
}
