//! The streaming north finder: fed one sample at a time, fixed memory, no heap.
//!
//! It checks and unwraps the encoder, and feeds each sample, a point measurement at its own
//! encoder angle, to one lock-in per channel ([`crate::lockin`]): the gyro and the
//! accelerometer; and it fits the encoder angle itself ([`EncoderFit`]),
//! `α = α_o + ω·τ + a·cos(α+δ) + b·sin(α+δ) + …`, for the mean spin ω that the gyro's mean
//! contains and, for the optimal method, the
//! once-per-revolution part of the rate, `α̇ ≈ ω·(1 + b·cos − a·sin)`, to remove from the
//! gyro's. No rate is differentiated from the encoder: its noise enters the fit as the
//! displacement noise it is. Revolutions are counted
//! from the encoder, not from the clock: a sample stands for the arc of half a step to either
//! side, so 7200 samples at 5 °/s and 100 Hz are exactly one revolution, and sample k belongs to
//! revolution ⌊(α_k − α_o)/2π⌋ from the run's origin α_o (its first sample's angle less half a
//! step). After each whole revolution the finder can offer an estimate from the revolutions so
//! far ([`NorthFinder::estimate`]); [`NorthFinder::finish`] returns the answer over all whole
//! revolutions, ignoring a trailing part-revolution. A batch solve is the same machine run over a
//! whole record.
//!
//! A gap (rows missing), a row dropped or an encoder's noise costs only the information of the
//! samples concerned: the lock-in weighs samples as a least-squares fit does, never by the width
//! of the arc to their neighbours, and the mean spin is the encoder fit's slope.

use core::f64::consts::TAU;

use crate::beside::{self, Side, FREE};
use crate::earth::Site;
use crate::error::Error;
use crate::lockin::{
    Basis, Demodulated, Fitted, LeastSquares, Lockin, Normal, Reference, Solved, Values, TERMS,
};
use crate::sample::{Checks, Sample, DIRECTION_ROWS};
use crate::solve::{
    check_setup, solve, Demodulation, Geometry, Noise, Problem, Solution, DEFAULT_MAX_TILT,
};
use crate::spread::{self, Level, Ramps, Spread};
use crate::steady::{Gate, Steady, Verdict};
use crate::trace::{NoTrace, Revolution, SideValues, Trace, Traced};
use crate::units::DEG;
use crate::window::{self, Window};

/// The largest encoder step accepted between two samples: 45°. A coarser sampling cannot resolve
/// the once-per-revolution signal that the lock-in measures.
pub const MAX_STEP: f64 = 45.0 * DEG;

/// A sample this close before a revolution boundary belongs to the next revolution, and an arc
/// that ends this close before one completes it (rad; 2 × 10⁻⁴ arcsec), so that the round-off of
/// an exact record (7200 samples of 0.05°) does not lose its revolution.
const CLOSURE: f64 = 1e-9;

/// The record's last sample completes a revolution that the end of its arc (half a step past
/// it) misses by at most this fraction of a step. A record of exactly N revolutions then keeps
/// all N when its end wobbles by a little: the rate ripple's displacement, the encoder's noise
/// and resolution, or jitter (the navigation-grade instrument's end moves by ≈ 10⁻⁶ rad, 0.2% of
/// a step), where it would otherwise lose a whole revolution by chance. Nothing is extrapolated:
/// the revolution's samples are what they are.
const END_SLACK: f64 = 0.25;

/// What a north finder is set up with.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// Site, geometry and tilt limit.
    pub problem: Problem,
    /// The lock-in reference of both channels.
    pub reference: Reference,
    /// The test that finds where the platform's rate became steady.
    pub steady: Steady,
    /// Remove the spin's own rate from the gyro before demodulation: the gyro reads
    /// `cos β·α̇` on top of the Earth rate, and a ripple of α̇ at the rotation frequency enters the
    /// heading one for one (DESIGN.md §4). With this on, `cos β` times the I and Q of the
    /// encoder's rate (from the encoder fit, see the module docs) is subtracted from the gyro's
    /// (the optimal method; the paper's does not).
    pub spin_removal: bool,
    /// Estimate a linear drift of each channel jointly with its mean and once-per-revolution
    /// signal (the trend term of [`crate::lockin`]; sine reference only, else the estimate is
    /// refused with [`Error::DriftModelNeedsSine`]).
    pub linear_drift: bool,
    /// The lock-ins' window ([`crate::window`]): one of them, or None to weigh both on every
    /// estimate and keep the one with the smaller heading σ as the record shows it (the noise
    /// beside the rotation frequency, [`crate::beside`]): the rectangular window where the base
    /// is still (its white-noise bound kept), the tapered one where a sway or a vibration leaks
    /// through the rectangular window's side lobes.
    pub window: Option<Window>,
}

impl Config {
    /// A configuration with the default tilt limit ([`DEFAULT_MAX_TILT`]), checked: a latitude
    /// beyond ±89° or a skew outside (0°, 90°] is refused.
    pub fn new(site: Site, geometry: Geometry, reference: Reference) -> Result<Self, Error> {
        check_setup(&site, &geometry)?;
        Ok(Self {
            problem: Problem {
                site,
                geometry,
                max_tilt: DEFAULT_MAX_TILT,
            },
            reference,
            steady: Steady::DEFAULT,
            spin_removal: false,
            linear_drift: false,
            window: None,
        })
    }

    /// The lock-ins of the gyro and the accelerometer: the reference at each sensor's azimuth
    /// offset on the platform.
    pub fn lockins(&self) -> (Lockin, Lockin) {
        let lockin = |axis: &crate::sensor::SensorAxis| Lockin {
            reference: self.reference,
            phase: axis.azimuth_offset,
        };
        let g = &self.problem.geometry;
        (lockin(&g.gyro), lockin(&g.accel))
    }
}

#[derive(Clone, Copy, Debug, Default)]
struct Point {
    index: usize,
    time: f64,
    angle: f64,
    gyro: f64,
    accel: f64,
}

/// Sums over a set of samples (a revolution, or the run's whole revolutions): the lock-ins'
/// normal matrices, each channel's values, the second differences and the sample count.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    /// The gyro lock-in's normal matrices.
    gyro_normal: Normal,
    /// The accelerometer lock-in's (unused when both lock-ins are the same).
    accel_normal: Normal,
    gyro: Values,
    accel: Values,
    /// The encoder fit ([`EncoderFit`]).
    encoder: EncoderFit,
    /// Σ of the squared second differences `y_{k+1} − 2y_k + y_{k−1}` of the gyro and the
    /// accelerometer readings, and how many: white noise of variance σ² gives 6σ² each (on
    /// uniform samples), the once-per-revolution signal next to nothing.
    gyro_d2: f64,
    accel_d2: f64,
    d2_count: f64,
    /// The fit of both channels with the harmonics 2…7 ([`crate::beside`]), unweighted.
    side: Side,
    samples: usize,
}

impl Sums {
    fn add(&mut self, other: &Self) {
        self.gyro_normal.add(&other.gyro_normal);
        self.accel_normal.add(&other.accel_normal);
        self.gyro.add(&other.gyro);
        self.accel.add(&other.accel);
        self.encoder.merge(&other.encoder);
        self.gyro_d2 += other.gyro_d2;
        self.accel_d2 += other.accel_d2;
        self.d2_count += other.d2_count;
        self.side.merge(&other.side);
        self.samples += other.samples;
    }

    /// The sine lock-in's sums from the side fit's, whose basis (1, cos, sin, τ, …) leads with
    /// the lock-in's own x = r ([`crate::lockin`]): `A = B = Σ x·xᵀ` over the leading 3×3 (4×4
    /// with the `trend`) of the side fit's unweighted `Σ x·xᵀ`, the count its (0, 0), and each
    /// channel's `Σ x·y` the leading four of its side values (the accelerometer's where its
    /// lock-in is the gyro's, `shared`). Every product and every sum is the one the lock-in's
    /// own accumulation makes (`x_i·x_j`, `x_i·y`, in the samples' order, from zero), so the
    /// sums are the same to the bit.
    fn lockin_from_side(&mut self, trend: bool, shared: bool) {
        let n = if trend { TERMS } else { TERMS - 1 };
        let gram = &self.side.gram;
        let normal = &mut self.gyro_normal;
        for i in 0..n {
            for j in 0..n {
                let v = gram.at(i.min(j), i.max(j));
                normal.a[i][j] = v;
                normal.b[i][j] = v;
            }
        }
        normal.count = gram.at(0, 0);
        self.gyro.ry.copy_from_slice(&self.side.gyro[..TERMS]);
        if shared {
            self.accel.ry.copy_from_slice(&self.side.accel[..TERMS]);
        }
    }

    /// The revolution's value sums, for a trace.
    fn revolution(&self, shared: bool) -> Revolution {
        Revolution {
            gyro: self.gyro,
            accel: self.accel,
            encoder: self.encoder,
            gram: self.side.gram,
            gyro_normal: self.gyro_normal,
            accel_normal: if shared {
                self.gyro_normal
            } else {
                self.accel_normal
            },
            ramps: Ramps::default(),
        }
    }
}

/// What the taper's weights w change in the side fit's unweighted sums ([`crate::window`]):
/// `Σ (w − 1)·x·xᵀ` and `Σ (w − 1)·x·y`, and `Σ (w² − 1)·x·xᵀ`, over the samples of one ramp.
#[derive(Clone, Copy, Debug, Default)]
struct Taper {
    side: Side,
    /// Σ (w² − 1)·x·xᵀ.
    squared: beside::Gram,
}

impl Taper {
    /// A revolution's own taper's sums ([`Ramps`]): `start`, over its start ramp, and this
    /// end ramp's leading terms (1, cos, sin).
    fn ramps(&self, start: &Ramps) -> Ramps {
        let at = |g: &beside::Gram, i: usize, j: usize| g.at(i.min(j), i.max(j));
        Ramps {
            gram: core::array::from_fn(|i| {
                core::array::from_fn(|j| start.gram[i][j] + at(&self.side.gram, i, j))
            }),
            squared: core::array::from_fn(|i| {
                core::array::from_fn(|j| start.squared[i][j] + at(&self.squared, i, j))
            }),
            values: [
                core::array::from_fn(|i| start.values[0][i] + self.side.gyro[i]),
                core::array::from_fn(|i| start.values[1][i] + self.side.accel[i]),
            ],
        }
    }

    /// Adds a sample of regressors `x`, readings `y` (less the run's first) and weight `w`.
    #[inline(always)]
    fn add(&mut self, x: &beside::Terms, y: (f64, f64), w: f64) {
        self.side.add(x, w - 1.0, y.0, y.1);
        self.squared.add(x, w * w - 1.0);
    }
}

/// The streaming north finder for one gyro and one accelerometer.
///
/// It validates and unwraps each sample, lets the steadiness gate ([`crate::steady`]) decide
/// where the platform's rate became steady, and runs the lock-ins over the steady part only.
/// After it has returned an error its state is unspecified: start a new one.
#[derive(Clone, Debug)]
pub struct NorthFinder {
    config: Config,
    gate: Gate,
    pushed: usize,
    /// The row checks.
    checks: Checks,
    /// +1 or −1 once the first step is known, 0 before.
    direction: f64,
    /// The last sample's encoder reading, and the whole turns added to it to unwrap it (its
    /// unwrapped angle `encoder + 2π·turns`).
    encoder: f64,
    turns: f64,
    /// The first samples, held until the spin's direction is known ([`Checks::direction`]).
    early: [Point; DIRECTION_ROWS],
    early_count: usize,
    /// The lock-ins over the samples since the steady part (or the candidate for it) began.
    run: Run,
}

impl NorthFinder {
    /// A north finder with no samples yet.
    pub fn new(config: Config) -> Self {
        Self {
            gate: Gate::new(config.steady),
            run: Run::new(&config),
            config,
            pushed: 0,
            checks: Checks::new(),
            direction: 0.0,
            encoder: 0.0,
            turns: 0.0,
            early: [Point::default(); DIRECTION_ROWS],
            early_count: 0,
        }
    }

    /// Solves a whole record: pushes every sample, then finishes.
    pub fn run(
        config: Config,
        samples: impl IntoIterator<Item = Sample>,
    ) -> Result<Solution, Error> {
        let mut finder = Self::new(config);
        for sample in samples {
            finder.push(sample)?;
        }
        finder.finish()
    }

    /// The configuration.
    pub fn config(&self) -> &Config {
        &self.config
    }

    /// Whole revolutions completed so far in the steady part.
    pub fn revolutions(&self) -> u32 {
        self.run.revolutions
    }

    /// Feeds one sample. Returns `Some(n)` when it let revolution n complete.
    ///
    /// A sample's arc needs its successor and its derivatives the samples around it, so sample k
    /// is processed when sample k + 1 arrives (the first two when the third does).
    pub fn push(&mut self, sample: Sample) -> Result<Option<u32>, Error> {
        self.push_traced(sample, &mut NoTrace)
    }

    /// [`NorthFinder::push`], telling `trace` what the sample's arc added ([`crate::trace`]).
    ///
    /// Where the processor has AVX, the sample's sums are worked in its 256-bit registers (the
    /// same code compiled for them, without FMA: every product and every sum is rounded as
    /// without AVX, so a record gives the same bits on every x86-64).
    pub fn push_traced(
        &mut self,
        sample: Sample,
        trace: &mut impl Trace,
    ) -> Result<Option<u32>, Error> {
        #[cfg(target_arch = "x86_64")]
        if crate::avx::get() {
            // SAFETY: the processor has AVX (checked just now).
            return unsafe { self.push_avx(sample, trace) };
        }
        self.push_portable(sample, trace)
    }

    /// [`NorthFinder::push_traced`] compiled for AVX.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn push_avx(&mut self, sample: Sample, trace: &mut impl Trace) -> Result<Option<u32>, Error> {
        self.push_portable(sample, trace)
    }

    /// [`NorthFinder::push_traced`] for any processor: all of a sample's work is inlined here,
    /// so that [`NorthFinder::push_avx`] compiles it for AVX.
    #[inline(always)]
    fn push_portable(
        &mut self,
        sample: Sample,
        trace: &mut impl Trace,
    ) -> Result<Option<u32>, Error> {
        let index = self.pushed;
        let new = self.check(sample, index)?;
        self.pushed += 1;
        let before = self.run.revolutions;
        if self.direction == 0.0 {
            // Held until the spin's direction is known (a noisy encoder's first steps may go
            // either way).
            if self.early_count == DIRECTION_ROWS {
                return Err(Error::EncoderStalled { index });
            }
            self.early[self.early_count] = new;
            self.early_count += 1;
            return Ok(None);
        }
        for k in 0..self.early_count {
            self.feed(self.early[k], trace);
        }
        self.early_count = 0;
        self.feed(new, trace);
        Ok((self.run.revolutions > before).then_some(self.run.revolutions))
    }

    /// A checked sample, to the steadiness gate and the run.
    #[inline(always)]
    fn feed(&mut self, point: Point, trace: &mut impl Trace) {
        if self.gate.judge(point.time, point.angle) == Verdict::Restart {
            self.run = Run::new(&self.config);
            trace.restart(point.index);
        }
        self.run.push(point, self.direction, trace);
    }

    /// The estimate over the whole steady revolutions completed so far.
    pub fn estimate(&self) -> Result<Solution, Error> {
        self.run.estimate(&self.config, self.direction, &self.gate)
    }

    /// Closes the last sample's arc and returns the estimate over all whole steady revolutions.
    pub fn finish(self) -> Result<Solution, Error> {
        self.close(&mut NoTrace).solve()
    }

    /// Closes the last sample's arc, telling `trace` what it added, and keeps the run to be
    /// solved ([`Closed`]).
    pub fn close(mut self, trace: &mut impl Trace) -> Closed {
        self.run.finish(trace);
        Closed { finder: self }
    }

    /// Validates a sample against its predecessor ([`Checks`]) and unwraps its encoder angle:
    /// the reading plus whole turns, chosen so that the unwrapped step is the short way round.
    /// Adding 2π·turns to each reading, rather than summing steps, keeps the unwrapped angle as
    /// precise as the reading itself.
    #[inline(always)]
    fn check(&mut self, s: Sample, index: usize) -> Result<Point, Error> {
        let step = self.checks.check(&s, index)?;
        if let Some(d) = step {
            // A step that is the raw difference did not cross the encoder's wrap: the same turns.
            if d != s.encoder - self.encoder {
                let last = self.encoder + TAU * self.turns;
                self.turns = crate::angle::floor((last + d - s.encoder) * (1.0 / TAU) + 0.5);
            }
        }
        self.encoder = s.encoder;
        let angle = s.encoder + TAU * self.turns;
        self.direction = self.checks.direction();
        Ok(Point {
            index,
            time: s.time,
            angle,
            gyro: s.gyro,
            accel: s.accel,
        })
    }
}

/// A north finder whose record has ended: its run can be solved as recorded, or with the value
/// sums of other readings over the same clock and encoder ([`crate::trace`]).
#[derive(Clone, Debug)]
pub struct Closed {
    finder: NorthFinder,
}

impl Closed {
    /// The estimate over all whole steady revolutions.
    pub fn solve(&self) -> Result<Solution, Error> {
        self.finder.estimate()
    }

    /// The estimate the run would give had its readings been others: `revolutions` the sums of
    /// each whole revolution in order (their normal matrices the run's own, as a trace was told
    /// them, their value sums the other readings' `r·(y − y_o)`), `first` the run's first gyro
    /// and accelerometer readings y_o, and `second_differences` the sums of the squared second
    /// differences of the gyro's and the accelerometer's readings over the samples that
    /// [`Traced::second_difference`] marks in whole revolutions. Revolutions beyond the run's own
    /// are ignored; the encoder fit's sums are the run's own; `side` the side fit's value sums
    /// of the other readings ([`SideValues`]).
    pub fn solve_with(
        &self,
        revolutions: &[Revolution],
        first: (f64, f64),
        second_differences: (f64, f64),
        side: &SideValues,
    ) -> Result<Solution, Error> {
        let f = &self.finder;
        let mut run = f.run.clone();
        run.offset.0 = first.0;
        run.offset.1 = first.1;
        run.scatter = [Scatter::default(); 2];
        run.spread = Default::default();
        let done = &mut run.done;
        (done.gyro, done.accel) = Default::default();
        (done.gyro_d2, done.accel_d2) = second_differences;
        [done.side.gyro, done.side.accel] = side.whole;
        [run.start.side.gyro, run.start.side.accel] = side.start;
        [run.ended.side.gyro, run.ended.side.accel] = side.end;
        for r in revolutions.iter().take(run.revolutions as usize) {
            run.scatter_revolution(r);
            run.done.gyro.add(&r.gyro);
            run.done.accel.add(&r.accel);
        }
        run.estimate(&f.config, f.direction, &f.gate)
    }
}

/// The lock-ins over a run of samples: the steady part, or the candidate for it.
#[derive(Clone, Debug)]
struct Run {
    gyro: Lockin,
    accel: Lockin,
    /// Whether both lock-ins are the same (same reference, same phase): they share a basis.
    shared: bool,
    /// Whether the gyro's lock-in is the sine's: its sums are then the side fit's leading ones,
    /// taken from them when a revolution closes ([`Sums::lockin_from_side`]) rather than summed
    /// again sample by sample.
    sine: bool,
    /// Whether the trend's terms are summed ([`Config::linear_drift`]).
    trend: bool,
    /// The three latest samples, k − 2, k − 1, k, of the `count` so far in the run (the first
    /// `3 − count` unset).
    window: [Point; 3],
    count: usize,
    /// The index of the run's first sample in the record, and its time.
    first_index: usize,
    first_time: f64,
    /// The unwrapped angle revolutions are counted from: the first sample's, less its half-step.
    origin: f64,
    /// The angle covered so far from the origin (to the end of the last sample's arc), rad.
    covered: f64,
    /// The encoder fit's basis at the run's first and latest samples, as its seeds
    /// `[cos(α+δ), sin(α+δ), τ]` ([`beside::basis`]).
    ends: ([f64; 3], [f64; 3]),
    revolutions: u32,
    /// The first sample's gyro and accelerometer values, subtracted from every sample before it
    /// is summed (and added back to the means), so that the gyro's large constant part costs no
    /// precision; and its rate |α̇| (from the parabola through the first samples), the encoder
    /// fit's ω_o.
    offset: (f64, f64, f64),
    /// +1 or −1: the spin direction.
    direction: f64,
    partial: Sums,
    done: Sums,
    /// The scatter of the revolutions' own lock-in outputs (gyro, accelerometer).
    scatter: [Scatter; 2],
    /// The spread of the revolutions' own fits ([`crate::spread`]), in the rectangular window
    /// and in the tapered one, of the gyro and the accelerometer.
    spread: [[Spread; 2]; 2],
    /// `cos β` of the gyro when the spin's rate is removed ([`Config::spin_removal`]).
    spin_cos: Option<f64>,
    /// `cos β` of the gyro: how much of the platform's rate it reads.
    cos_skew: f64,
    /// The taper's start (the run's first [`window::RAMP`] of a revolution), its end in the
    /// revolution in progress, and its end in the last revolution completed.
    start: Taper,
    ending: Taper,
    ended: Taper,
    /// The start ramp of the revolution in progress, its leading terms: with `ending`'s, its
    /// own taper ([`crate::spread`]).
    beginning: Ramps,
}

/// The fit of the encoder angle turned, `u = dir·(α − α_o)`, less ω_o·τ (ω_o the first sample's
/// rate |α̇|, so that what is fitted is small):
///
/// ```text
/// u − ω_o·τ = u_o + a·cos(α+δ) + b·sin(α+δ) + (ω − ω_o)·τ + Σ_{k=2}^{7} (a_k·cos k(α+δ) + b_k·sin k(α+δ))
/// ```
///
/// Its slope is the mean spin ω. The harmonics are there so that a displacement at two to seven
/// times per revolution (a motor's cogging, a bearing's ripple, and the second order of a large
/// ripple, whose A·cos 2α in time is A·cos 2α + A²·sin 4α in angle) cannot lean on the slope: a
/// sinusoid's correlation with τ over whole cycles is ∝ 1/(kΩ), which biases the slope by
/// ≈ 12·A/(kΩ·T²) unless it is fitted (0.3 °/h of drift from a 0.5% 2× ripple over two
/// revolutions); and so that the platform's rate at those harmonics, which the gyro reads too,
/// is known and taken out of the noise beside the rotation frequency ([`crate::beside`]). Basis
/// order that of [`crate::beside::basis`]: (1, cos, sin, τ, cos 2, sin 2, …, cos 7, sin 7), all
/// of α + δ.
///
/// Its `Σ x·xᵀ` is the side fit's, unweighted ([`crate::beside::Gram`]), summed once for both:
/// the fit keeps only its own values.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EncoderFit {
    /// Σ x·y.
    pub b: beside::Terms,
    /// Σ y².
    pub squares: f64,
    /// The number of samples.
    pub count: f64,
}

impl EncoderFit {
    /// Counts a sample of value `y`, whose `Σ x·y` is added with the side fit's sums
    /// ([`beside::Side::add_sample`]).
    #[inline(always)]
    fn count(&mut self, y: f64) {
        self.squares += y * y;
        self.count += 1.0;
    }

    /// Adds another set of sums.
    fn merge(&mut self, other: &Self) {
        beside::merge_values(&mut self.b, &other.b);
        self.squares += other.squares;
        self.count += other.count;
    }

    /// The fit, with `gram` the same samples' `Σ x·xᵀ`; None if they do not determine it.
    pub fn solve(&self, gram: &beside::Gram) -> Option<Solved<{ beside::TERMS }>> {
        LeastSquares {
            a: gram.full(),
            b: self.b,
            squares: self.squares,
            count: self.count,
        }
        .solve()
    }
}

/// The encoder fit's spin: the rate's mean |ω| and once-per-revolution part (I, Q), and the
/// σ of I and Q.
#[derive(Clone, Copy, Debug)]
struct Spin {
    rate: Demodulated,
    noise: Noise,
    /// The encoder fit's residual σ, rad ([`Demodulation::turn_residual`]).
    residual: f64,
}

/// A window's lock-in outputs and their noise, before the spin's removal and the offsets.
struct Outputs {
    gyro: Demodulated,
    accel: Demodulated,
    gyro_noise: Noise,
    accel_noise: Noise,
    /// The gyro's σ on I and Q (their RMS) from its white noise alone.
    white: f64,
}

/// The noise levels a window's σ is made of, per sample, (gyro, accelerometer): the side fit's
/// white-equivalent variance beside the rotation frequency, weighed with the revolutions'
/// spread at it ([`spread::combine`]; None where the side fit is not determined) and the white
/// noise's σ from the second differences.
struct Levels {
    side: (Option<Level>, Option<Level>),
    white: (f64, f64),
    /// Whether the lock-ins are the paper's square waves.
    square: bool,
}

impl Levels {
    /// The σ per sample that channel 0 (gyro) or 1 (accelerometer) is carried to I and Q with:
    /// the noise at and beside the rotation frequency times its coverage factor
    /// ([`spread::coverage`], [`beside::COVERAGE`] for the side fit's own twelve degrees of
    /// freedom), else the white noise's. The square wave's instruments see the noise at every odd harmonic (a sway at 43
    /// times the rotation frequency through its 43rd), which the side fit does not measure: for
    /// the paper's method the larger of the two, never below the sample-to-sample scatter's
    /// (which sees the whole band; measured on the navigation-grade vehicle, the side fit alone
    /// would put 42% of the paper method's headings within 2σ).
    fn sigma(&self, channel: usize) -> f64 {
        let (side, white) = if channel == 0 {
            (self.side.0, self.white.0)
        } else {
            (self.side.1, self.white.1)
        };
        match (side, self.square) {
            (Some(level), false) => level.sigma(),
            (Some(level), true) => level.sigma().max(white),
            (None, _) => white,
        }
    }
}

/// Running first and second moments of per-revolution I and Q, taken from the first
/// revolution's values (so that the variance does not cancel against a large mean): their scatter
/// measures the noise at the rotation frequency itself, whatever its colour.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
struct Scatter {
    origin: Option<(f64, f64)>,
    in_phase: (f64, f64),
    quadrature: (f64, f64),
}

impl Scatter {
    fn add(&mut self, d: &Demodulated) {
        let (i0, q0) = *self.origin.get_or_insert((d.in_phase, d.quadrature));
        let (di, dq) = (d.in_phase - i0, d.quadrature - q0);
        self.in_phase.0 += di;
        self.in_phase.1 += di * di;
        self.quadrature.0 += dq;
        self.quadrature.1 += dq * dq;
    }

    /// The σ of the m revolutions' mean I and Q, from their scatter: `√(s²/m)` with s² the
    /// unbiased variance of the per-revolution values.
    fn noise(&self, m: f64) -> Noise {
        let sd = |(sum, squares): (f64, f64)| {
            let var = (squares - sum * sum / m) / (m - 1.0);
            libm::sqrt(var.max(0.0) / m)
        };
        Noise {
            in_phase: sd(self.in_phase),
            quadrature: sd(self.quadrature),
        }
    }
}

/// Where the side fit ([`crate::beside`]) does not determine the noise beside the rotation
/// frequency (samples too few or too bunched for its sixteen terms), the reported noise is, from
/// this many whole revolutions on, the revolutions' scatter (2(m − 1) degrees of freedom, ≥ 6),
/// below it the white-noise estimate.
pub const SCATTER_REVOLUTIONS: u32 = 4;

impl Run {
    fn new(config: &Config) -> Self {
        let (gyro, accel) = config.lockins();
        Self {
            gyro,
            accel,
            shared: gyro == accel,
            sine: gyro.reference == Reference::Sine,
            trend: config.linear_drift,
            window: [Point::default(); 3],
            count: 0,
            first_index: 0,
            first_time: 0.0,
            origin: 0.0,
            covered: 0.0,
            ends: ([0.0; 3], [0.0; 3]),
            revolutions: 0,
            offset: (0.0, 0.0, 0.0),
            direction: 0.0,
            partial: Sums::default(),
            done: Sums::default(),
            scatter: [Scatter::default(); 2],
            spread: Default::default(),
            spin_cos: config
                .spin_removal
                .then(|| libm::cos(config.problem.geometry.gyro.skew)),
            cos_skew: libm::cos(config.problem.geometry.gyro.skew),
            start: Taper::default(),
            ending: Taper::default(),
            ended: Taper::default(),
            beginning: Ramps::default(),
        }
    }

    /// Adds a sample (already checked and unwrapped); `direction` is the spin's sign.
    #[inline(always)]
    fn push(&mut self, new: Point, direction: f64, trace: &mut impl Trace) {
        if self.count == 0 {
            self.first_index = new.index;
            self.first_time = new.time;
        }
        self.direction = direction;
        let w = &mut self.window;
        (w[0], w[1], w[2]) = (w[1], w[2], new);
        self.count += 1;
        if self.count >= 3 {
            let fit = self.window;
            if self.count == 3 {
                self.process(None, &fit[0], Some(&fit[1]), &fit, trace);
            }
            self.process(Some(&fit[0]), &fit[1], Some(&fit[2]), &fit, trace);
        }
    }

    /// Takes the last sample, then counts the last revolution if the last sample's arc
    /// completes it (within [`END_SLACK`] of a step).
    fn finish(&mut self, trace: &mut impl Trace) {
        if self.count < 3 {
            return;
        }
        let fit = self.window;
        let half = self.process(Some(&fit[1]), &fit[2], None, &fit, trace);
        self.count = 0;
        // The angle the run covers, n samples of one mean step each, from the encoder fit
        // rather than from the end readings themselves: an encoder's noise would move those (by
        // 1.6 of its σ at each end, with the half-steps), the fit hardly.
        let (mut all, mut gram) = (self.done.encoder, self.done.side.gram);
        all.merge(&self.partial.encoder);
        gram.merge(&self.partial.side.gram);
        let n = all.count;
        let mut uncertain = 0.0;
        if let (Some(fitted), true) = (all.solve(&gram), n > 1.0) {
            let at = |x: &beside::Terms| {
                (0..beside::TERMS)
                    .map(|i| fitted.theta[i] * x[i])
                    .sum::<f64>()
                    + self.offset.2 * x[3]
            };
            let basis = |[c, s, tau]: [f64; 3]| beside::basis(c, s, tau);
            let ends = (basis(self.ends.0), basis(self.ends.1));
            self.covered = (at(&ends.1) - at(&ends.0)) * n / (n - 1.0);
            // Its σ: σ_u²·dxᵀ·A⁻¹·dx, dx the basis' change between the ends.
            let dx: beside::Terms = core::array::from_fn(|i| ends.1[i] - ends.0[i]);
            let mut v = 0.0;
            for (i, row) in fitted.inverse.iter().enumerate() {
                for (j, a) in row.iter().enumerate() {
                    v += dx[i] * a * dx[j];
                }
            }
            uncertain = libm::sqrt((fitted.variance * v).max(0.0));
        }
        // The slack: a quarter of the mean step, or five σ of the covered angle (a noisy
        // encoder's), whichever is larger.
        let step = if n > 1.0 {
            self.covered / n
        } else {
            2.0 * half
        };
        let slack = CLOSURE.max(END_SLACK * step).max(5.0 * uncertain);
        let boundary = f64::from(self.revolutions + 1) * TAU;
        if self.covered >= boundary - slack {
            self.close_revolution(trace);
        }
    }

    fn estimate(&self, config: &Config, direction: f64, gate: &Gate) -> Result<Solution, Error> {
        if self.revolutions == 0 {
            if let Some((time, change)) = gate.unsteady() {
                return Err(Error::RateNotSteady { time, change });
            }
            return Err(Error::TooFewRevolutions {
                revolutions: self.covered / TAU,
                steady_from: (self.first_index > 0).then_some(self.first_time),
            });
        }
        if config.linear_drift
            && (self.gyro.reference != Reference::Sine || self.accel.reference != Reference::Sine)
        {
            return Err(Error::DriftModelNeedsSine);
        }
        let encoder = self
            .done
            .encoder
            .solve(&self.done.side.gram)
            .ok_or(Error::Undetermined)?;
        let spin = self.spin_of(&encoder);
        let ripple = self.ripple(&encoder, spin.rate.mean);
        let solve_in = |window: Window| {
            let demodulation = self.demodulation(config, direction, window, &spin, &ripple)?;
            solve(&config.problem, &demodulation)
        };
        let sine =
            self.gyro.reference == Reference::Sine && self.accel.reference == Reference::Sine;
        match config.window {
            // The taper is a weighted least-squares fit: the square wave's instruments stay the
            // paper's.
            Some(window) if sine => solve_in(window),
            Some(_) => solve_in(Window::Rectangular),
            None => {
                // Each window's σ is the record's own (the noise beside the rotation frequency
                // through that window): keep the one that shows the smaller heading σ.
                let rectangular = solve_in(Window::Rectangular)?;
                if !sine {
                    return Ok(rectangular);
                }
                match solve_in(Window::Tapered) {
                    Ok(tapered)
                        if window::PREFERENCE * tapered.sigma.azimuth
                            < rectangular.sigma.azimuth =>
                    {
                        Ok(tapered)
                    }
                    _ => Ok(rectangular),
                }
            }
        }
    }

    /// The lock-ins' outputs and their noise over the whole revolutions, in `window`.
    ///
    /// In the rectangular window the outputs are the lock-ins' ([`crate::lockin`],
    /// [`Run::rectangular`]); in the tapered one the side fit's ([`Run::tapered`]). Either
    /// window's σ is the side fit's noise beside the rotation frequency in that window, carried
    /// to I and Q by the window's own formula ([`Levels`]).
    fn demodulation(
        &self,
        config: &Config,
        direction: f64,
        window: Window,
        spin: &Spin,
        ripple: &[f64; FREE],
    ) -> Result<Demodulation, Error> {
        let d = &self.done;
        let (mut side, mut squared) = (d.side, d.side.gram);
        if window == Window::Tapered {
            for t in [&self.start, &self.ended] {
                side.merge(&t.side);
                squared.merge(&t.squared);
            }
        }
        let solved = beside::Solved::new(&side.gram.full(), &squared.full());
        let fits = solved.map(|s| (s, s.theta(&side.gyro), s.theta(&side.accel)));
        let white = |d2: f64| {
            if d.d2_count > 0.0 {
                libm::sqrt(d2 / (6.0 * d.d2_count))
            } else {
                0.0
            }
        };
        // The spread at the rotation frequency, the sine's instruments only (the square wave's
        // see every odd harmonic, which it does not).
        let spreads = &self.spread[usize::from(window == Window::Tapered)];
        let spread = |c: usize| spreads[c].level().filter(|_| self.sine);
        // Each channel's level, and how far above the side fit's the spread's stood where it
        // set the level alone.
        let level = |s: &beside::Solved, theta: &beside::Terms, known: &[f64; FREE], c: usize| {
            let all = s.white_equivalent(theta, known)?;
            let heading = s.heading_level(theta, known)?;
            // A line at three times the rotation frequency has its twin at it, in phase over
            // the record: the spread cannot see it, and does not lower it.
            if heading > all {
                let line = Level {
                    variance: heading * heading,
                    dof: FREE as f64,
                };
                return Some((line, None));
            }
            let near = spread(c);
            let level = spread::combine(all, near);
            let above = near
                .filter(|n| *n == level && n.variance > all * all)
                .map(|n| libm::sqrt(n.variance) / all);
            Some((level, above))
        };
        let gyro = fits.and_then(|(s, g, _)| level(&s, &g, ripple, 0));
        let at_rotation = gyro.and_then(|(_, above)| above);
        let levels = Levels {
            side: (
                gyro.map(|(l, _)| l),
                fits.and_then(|(s, _, a)| level(&s, &a, &[0.0; FREE], 1))
                    .map(|(l, _)| l),
            ),
            white: (white(d.gyro_d2), white(d.accel_d2)),
            square: self.gyro.reference == Reference::Square,
        };
        let trend = config.linear_drift;
        let scattered =
            levels.side.0.is_none() && self.revolutions >= SCATTER_REVOLUTIONS && !trend;
        let mut out = match window {
            Window::Tapered => self.tapered(&side, &squared, trend, &levels, ripple)?,
            _ => self.rectangular(trend, &levels)?,
        };
        out.gyro = self.without_spin(&out.gyro, &spin.rate);
        out.gyro.mean += self.offset.0;
        out.accel.mean += self.offset.1;
        if let (Some(c), false) = (self.spin_cos, scattered) {
            // The encoder fit's noise, carried into the gyro's I and Q by the spin's removal
            // (the scatter of the revolutions has it already).
            let n = &mut out.gyro_noise;
            n.in_phase = libm::hypot(n.in_phase, c * spin.noise.in_phase);
            n.quadrature = libm::hypot(n.quadrature, c * spin.noise.quadrature);
        }
        Ok(Demodulation {
            gyro: out.gyro,
            accel: out.accel,
            mean_rate: direction * spin.rate.mean,
            revolutions: self.revolutions,
            samples_used: d.samples,
            first_sample: self.first_index,
            start_time: self.first_time,
            gyro_noise: out.gyro_noise,
            accel_noise: out.accel_noise,
            gyro_white: levels.side.0.map(|_| out.white),
            third: fits.and_then(|(s, g, a)| {
                Some(beside::Third {
                    gyro: s.line(&g, ripple, 3)?,
                    accel: s.line(&a, &[0.0; FREE], 3)?,
                })
            }),
            window,
            turn_residual: Some(spin.residual),
            at_rotation,
        })
    }

    /// The rectangular window's outputs: the lock-ins' ([`crate::lockin`]), their σ from
    /// `levels` (the revolutions' scatter where the side fit is not determined, from
    /// [`SCATTER_REVOLUTIONS`] on).
    fn rectangular(&self, trend: bool, levels: &Levels) -> Result<Outputs, Error> {
        let d = &self.done;
        let accel_normal = if self.shared {
            &d.gyro_normal
        } else {
            &d.accel_normal
        };
        let fit = |lockin: &Lockin, normal: &Normal, values: &Values| {
            lockin
                .demodulate(normal, values, trend)
                .ok_or(Error::Undetermined)
        };
        let g = fit(&self.gyro, &d.gyro_normal, &d.gyro)?;
        let a = fit(&self.accel, accel_normal, &d.accel)?;
        let m = self.revolutions;
        let noise = |lockin: &Lockin, normal: &Normal, fitted: &Fitted, channel: usize| {
            let side = [levels.side.0, levels.side.1][channel];
            if side.is_none() && m >= SCATTER_REVOLUTIONS && !trend {
                return self.scatter[channel].noise(f64::from(m));
            }
            let (in_phase, quadrature) = lockin.noise(normal, fitted, levels.sigma(channel));
            Noise {
                in_phase,
                quadrature,
            }
        };
        let (i, q) = self.gyro.noise(&d.gyro_normal, &g, levels.white.0);
        Ok(Outputs {
            gyro: g.demodulated,
            accel: a.demodulated,
            gyro_noise: noise(&self.gyro, &d.gyro_normal, &g, 0),
            accel_noise: noise(&self.accel, accel_normal, &a, 1),
            white: libm::sqrt(0.5 * (i * i + q * q)),
        })
    }

    /// The tapered window's outputs, weighted least-squares fits of the lock-ins' model (with
    /// the trend only where a linear drift is fitted: over one revolution τ leans on sin α,
    /// fitted it would cost the quadrature 1.6 × its σ); `side` and `squared` the side fit's
    /// sums in the window.
    ///
    /// A taper's weights are not orthogonal to the harmonics 2…7, as whole revolutions of equal
    /// weights are, so what the record holds there leans on the once-per-revolution terms. In
    /// the gyro that is the platform's own rate ripple, which the encoder fit knows
    /// (`ripple`, [`Run::ripple`]): it is taken out, `b_s − A_sh·r`, and only the model's terms
    /// s are fitted (with harmonics 2 and 3 where the record shows lines there, a motion near
    /// the rotation frequency: [`beside::model_fit`], [`beside::Solved::low_lines`]),
    ///
    /// ```text
    /// θ_s = A_ss⁻¹·(b_s − A_sh·r),   C_ss = A_ss⁻¹·B_ss·A_ss⁻¹.
    /// ```
    ///
    /// Fitting the harmonics instead would bend the estimate's kernel `w·cos α` by harmonics
    /// 2…7 over the whole record, which catch a sway's tilt rate near 2…7 times the rotation
    /// frequency, where it rises as f² (its angle's spectrum is flat below the resonance): on
    /// the navigation-grade instrument's narrowband sway (2″ rms pitch at 0.47 Hz and roll at
    /// 0.73 Hz, ζ = 0.1, one revolution) the sway's part of the heading was 11.7′ against the
    /// 5.5′ the taper alone leaves (`bench/sway_window.sh`, 100 records; the rectangular window
    /// 18.8′). The ripple's subtraction is tested in `tests/window.rs`. The
    /// accelerometer, whose harmonics hold no such rise (it reads the tilt, not its rate) and
    /// whose own (a wobble, a nonlinearity) nothing knows, keeps the side fit's, harmonics
    /// held.
    fn tapered(
        &self,
        side: &Side,
        squared: &beside::Gram,
        trend: bool,
        levels: &Levels,
        ripple: &[f64; FREE],
    ) -> Result<Outputs, Error> {
        let (a_side, b_side) = (side.gram.full(), squared.full());
        let solved = if trend {
            beside::Solved::new(&a_side, &b_side)
        } else {
            beside::Solved::without_trend(&a_side, &b_side)
        }
        .ok_or(Error::Undetermined)?;
        let a = solved.theta(&side.accel);
        let c = &solved.covariance;
        // Harmonics 2…3 held where the record shows lines there, else none.
        let lines = solved
            .low_lines(&solved.theta(&side.gyro), ripple)
            .is_some_and(|f| f > beside::LOW_F);
        let held = if lines { beside::HELD } else { 0 };
        let (g, cg) = beside::model_fit(&a_side, &b_side, &side.gyro, ripple, trend, held)
            .ok_or(Error::Undetermined)?;
        // The fitted line's mean over the samples where a trend is fitted.
        let mean_tau = if trend {
            side.gram.at(0, 3) / side.gram.at(0, 0)
        } else {
            0.0
        };
        // The accelerometer's I and Q are of α + δ_a: the gyro's basis turned by Δ = δ_g − δ_a.
        let (sn, cs) = libm::sincos(self.gyro.phase - self.accel.phase);
        let var_i = cs * cs * c[1][1] + sn * sn * c[2][2] + 2.0 * sn * cs * c[1][2];
        let var_q = sn * sn * c[1][1] + cs * cs * c[2][2] - 2.0 * sn * cs * c[1][2];
        let demodulated = |t: &beside::Terms, (sn, cs): (f64, f64)| Demodulated {
            in_phase: t[1] * cs + t[2] * sn,
            quadrature: -t[1] * sn + t[2] * cs,
            mean: t[0] + t[3] * mean_tau,
        };
        let noise = |sigma: f64, (vi, vq): (f64, f64)| Noise {
            in_phase: sigma * libm::sqrt(vi.max(0.0)),
            quadrature: sigma * libm::sqrt(vq.max(0.0)),
        };
        Ok(Outputs {
            gyro: demodulated(&g, (0.0, 1.0)),
            accel: demodulated(&a, (sn, cs)),
            gyro_noise: noise(levels.sigma(0), (cg[1][1], cg[2][2])),
            accel_noise: noise(levels.sigma(1), (var_i, var_q)),
            white: levels.white.0 * libm::sqrt(0.5 * (cg[1][1] + cg[2][2])),
        })
    }

    /// The gyro's reading of the platform's own rate ripple at 2…7 times per revolution, in the
    /// side fit's order of harmonics ([`crate::beside`]): a displacement `a_k·cos kx + b_k·sin
    /// kx` of the encoder fit (x = α + δ) is a rate `k·ω·(b_k·cos kx − a_k·sin kx)`, of which
    /// the gyro reads `cos β` (`rate` the mean spin |ω|).
    fn ripple(&self, encoder: &Solved<{ beside::TERMS }>, rate: f64) -> [f64; FREE] {
        let mut known = [0.0; FREE];
        for k in 2..=beside::TOP {
            let (a, b) = (encoder.theta[2 * k], encoder.theta[2 * k + 1]);
            let scale = self.cos_skew * k as f64 * rate;
            known[2 * (k - 2)] = scale * b;
            known[2 * (k - 2) + 1] = -scale * a;
        }
        known
    }

    /// The encoder fit over the sums ([`EncoderFit`]). The rate's once-per-revolution part is
    /// `α̇ ≈ ω + ω·(b·cos − a·sin)` in the direction of the spin: I = ω·b, Q = −ω·a, their σ
    /// the fit's (`σ_u² = RSS/(n − 10)`, `Cov = σ_u²·A⁻¹`). None if the samples do not
    /// determine it.
    fn spin(&self, fit: &EncoderFit, gram: &beside::Gram) -> Option<Spin> {
        Some(self.spin_of(&fit.solve(gram)?))
    }

    /// [`Run::spin`] from the encoder fit solved.
    fn spin_of(&self, solved: &Solved<{ beside::TERMS }>) -> Spin {
        let theta = &solved.theta;
        let rate = self.offset.2 + theta[3];
        let sd = |i: usize| {
            libm::fabs(rate) * libm::sqrt(solved.variance * solved.inverse[i][i].max(0.0))
        };
        Spin {
            rate: Demodulated {
                in_phase: rate * theta[2],
                quadrature: -rate * theta[1],
                mean: rate,
            },
            noise: Noise {
                in_phase: sd(2),
                quadrature: sd(1),
            },
            residual: libm::sqrt(solved.variance.max(0.0)),
        }
    }

    /// The gyro channel's lock-in output with `cos β` times the encoder rate's I and Q removed
    /// when the configuration asks for it (the mean is left as demodulated).
    fn without_spin(&self, gyro: &Demodulated, rate: &Demodulated) -> Demodulated {
        let mut gyro = *gyro;
        if let Some(c) = self.spin_cos {
            gyro.in_phase -= c * rate.in_phase;
            gyro.quadrature -= c * rate.quadrature;
        }
        gyro
    }

    /// Adds a completed revolution's own lock-in outputs to the scatter (a revolution the
    /// samples do not determine, which a long gap could leave, is not counted).
    fn scatter_revolution(&mut self, r: &Revolution) {
        let fit = |lockin: &Lockin, normal: &Normal, values: &Values| {
            lockin
                .demodulate(normal, values, false)
                .map(|f| f.demodulated)
        };
        let (Some(g), Some(a), Some(spin)) = (
            fit(&self.gyro, &r.gyro_normal, &r.gyro),
            fit(&self.accel, &r.accel_normal, &r.accel),
            self.spin(&r.encoder, &r.gram),
        ) else {
            return;
        };
        self.scatter[0].add(&self.without_spin(&g, &spin.rate));
        self.scatter[1].add(&a);
        if self.sine {
            self.spread_revolution(r);
        }
    }

    /// Adds a completed revolution's own fits, in both windows, to the spread
    /// ([`crate::spread`]), each channel in the side fit's basis (the gyro's α + δ; the
    /// accelerometer's lock-in sums turned into it where its phase differs).
    fn spread_revolution(&mut self, r: &Revolution) {
        let gram: [[f64; 3]; 3] =
            core::array::from_fn(|i| core::array::from_fn(|j| r.gram.at(i.min(j), i.max(j))));
        let gyro = [r.gyro.ry[0], r.gyro.ry[1], r.gyro.ry[2]];
        let accel = if self.shared {
            [r.accel.ry[0], r.accel.ry[1], r.accel.ry[2]]
        } else {
            // x_a = (1, c·cos Δ + s·sin Δ, s·cos Δ − c·sin Δ), Δ = δ_g − δ_a.
            let (sn, cs) = libm::sincos(self.gyro.phase - self.accel.phase);
            let (a1, a2) = (r.accel.ry[1], r.accel.ry[2]);
            [r.accel.ry[0], cs * a1 - sn * a2, sn * a1 + cs * a2]
        };
        for (w, window) in [Window::Rectangular, Window::Tapered]
            .into_iter()
            .enumerate()
        {
            for (c, values) in [gyro, accel].iter().enumerate() {
                if let Some(t) = spread::turn(&gram, values, &r.ramps, c, window) {
                    self.spread[w][c].add(&t);
                }
            }
        }
    }

    /// Closes the current revolution: its outputs to the scatter, its sums to the done ones.
    fn close_revolution(&mut self, trace: &mut impl Trace) {
        if self.sine {
            self.partial.lockin_from_side(self.trend, self.shared);
        }
        let mut revolution = self.partial.revolution(self.shared);
        revolution.ramps = self.ending.ramps(&core::mem::take(&mut self.beginning));
        self.scatter_revolution(&revolution);
        trace.revolution(self.revolutions, &revolution);
        self.done.add(&self.partial);
        self.partial = Sums::default();
        self.ended = core::mem::take(&mut self.ending);
        self.revolutions += 1;
    }

    /// Processes sample `cur`, between its neighbours `prev` and `next` (None at the ends of the
    /// record), the encoder's rate from the parabola through `fit`; returns the half-width of
    /// its arc.
    #[inline(always)]
    fn process(
        &mut self,
        prev: Option<&Point>,
        cur: &Point,
        next: Option<&Point>,
        fit: &[Point; 3],
        trace: &mut impl Trace,
    ) -> f64 {
        // The sample's arc: half its step to either side, the smaller step where it has two (the
        // sampling step: a gap on one side is not the sample's).
        let step = |p: Option<&Point>| p.map(|p| libm::fabs(cur.angle - p.angle));
        let half = 0.5
            * match (step(prev), step(next)) {
                (Some(a), Some(b)) => a.min(b),
                (Some(a), None) | (None, Some(a)) => a,
                (None, None) => 0.0,
            };
        let dir = self.direction;
        // The encoder's rate at the sample, from the parabola α(t) through the three fit points
        // (Newton's form): `α̇ = α[0,1] + α[0,1,2]·(2t − t₀ − t₁)`.
        let rate = {
            let [p0, p1, p2] = fit;
            let (h01, h12, h02) = (p1.time - p0.time, p2.time - p1.time, p2.time - p0.time);
            let inverse = 1.0 / (h01 * h12 * h02);
            let d01 = (p1.angle - p0.angle) * (h12 * h02 * inverse);
            let d12 = (p2.angle - p1.angle) * (h01 * h02 * inverse);
            let d012 = (d12 - d01) * (h01 * h12 * inverse);
            d01 + d012 * (2.0 * cur.time - p0.time - p1.time)
        };
        if prev.is_none() {
            self.origin = cur.angle - dir * half;
            self.offset = (cur.gyro, cur.accel, libm::fabs(rate));
        }
        let u = dir * (cur.angle - self.origin);
        while u >= f64::from(self.revolutions + 1) * TAU - CLOSURE {
            self.close_revolution(trace);
        }
        self.covered = u + half;
        let tau = cur.time - self.first_time;
        let (gyro, accel) = (self.gyro, self.accel);
        let bg: Basis = gyro.basis(cur.angle, half, tau);
        let ba = if self.shared {
            bg
        } else {
            accel.basis(cur.angle, half, tau)
        };
        let p = &mut self.partial;
        if !self.sine {
            p.gyro_normal.add_basis(&bg, self.trend);
            p.gyro.add_reading(&bg, cur.gyro - self.offset.0);
        }
        if !self.shared {
            p.accel_normal.add_basis(&ba, self.trend);
        }
        if !(self.sine && self.shared) {
            p.accel.add_reading(&ba, cur.accel - self.offset.1);
        }
        // The gyro's basis holds cos and sin of α + δ already.
        let seeds = [bg.x[1], bg.x[2], tau];
        let y = (cur.gyro - self.offset.0, cur.accel - self.offset.1);
        let encoder = u - self.offset.2 * tau;
        let side = p
            .side
            .add_sample(&mut p.encoder.b, seeds, y.0, y.1, encoder);
        p.encoder.count(encoder);
        // The taper's ramps: from the run's start, and to the end of the revolution in progress.
        let ramp = window::RAMP * TAU;
        let to_end = f64::from(self.revolutions + 1) * TAU - u;
        let from_start = u - f64::from(self.revolutions) * TAU;
        let start_ramp = (self.revolutions == 0 && u < ramp).then(|| window::taper(u));
        let begin_ramp = (from_start < ramp).then(|| window::taper(from_start));
        let end_ramp = (to_end < ramp).then(|| window::taper(to_end));
        if let Some(w) = start_ramp {
            self.start.add(&side, y, w);
        }
        if let Some(w) = begin_ramp {
            self.beginning.add(&[side[0], side[1], side[2]], y, w);
        }
        if let Some(w) = end_ramp {
            self.ending.add(&side, y, w);
        }
        let p = &mut self.partial;
        if prev.is_none() {
            self.ends.0 = seeds;
        }
        self.ends.1 = seeds;
        p.samples += 1;
        // Second differences of interior samples, for the white-noise estimate.
        let second_difference = if let (Some(pr), Some(n)) = (prev, next) {
            let (g, a) = (
                n.gyro - 2.0 * cur.gyro + pr.gyro,
                n.accel - 2.0 * cur.accel + pr.accel,
            );
            p.gyro_d2 += g * g;
            p.accel_d2 += a * a;
            p.d2_count += 1.0;
            true
        } else {
            false
        };
        trace.sample(&Traced {
            revolution: self.revolutions,
            sample: cur.index,
            gyro: bg.r,
            accel: ba.r,
            second_difference,
            side: [bg.x[1], bg.x[2], tau],
            start_ramp,
            begin_ramp,
            end_ramp,
        });
        half
    }
}

#[cfg(test)]
mod tests {
    extern crate std;
    use std::format;

    use super::*;
    use crate::earth::Site;
    use crate::solve::Geometry;

    /// A noisy, jittered record with a gap: two and a half revolutions at 5 °/s and 100 Hz,
    /// readings of the paper's size (a 16-bit LCG's noise, so that nothing is round).
    fn record() -> impl Iterator<Item = Sample> {
        let mut state = 0x2545_f491_4f6c_dd1d_u64;
        let mut noise = move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            ((state >> 33) as f64 / (1u64 << 31) as f64) - 0.5
        };
        (0..18_000)
            .filter(|k| !(9_000..9_030).contains(k))
            .map(move |k| {
                let time = (k as f64 + 0.1 * noise()) / 100.0;
                let alpha = 5.0 * DEG * time;
                Sample {
                    time,
                    encoder: alpha.rem_euclid(TAU),
                    gyro: 5.0 * DEG * 0.577 + 4e-5 * libm::sin(alpha + 1.0) + 1e-6 * noise(),
                    accel: 0.2 + 0.05 * libm::cos(alpha - 0.3) + 1e-4 * noise(),
                }
            })
    }

    /// The AVX build of a sample's work gives the portable build's bits: the finder's whole
    /// state after every sample, and its answer, for both references, with and without the
    /// trend (where the processor has no AVX there is nothing to compare).
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx_and_portable_pushes_agree_to_the_bit() {
        if !crate::avx::get() {
            return;
        }
        let site = Site {
            latitude: 30.0 * DEG,
            height: 0.0,
        };
        for reference in [Reference::Sine, Reference::Square] {
            for trend in [false, true] {
                let mut config = Config::new(site, Geometry::PAPER, reference).unwrap();
                config.linear_drift = trend && reference == Reference::Sine;
                config.spin_removal = true;
                let (mut portable, mut fast) = (NorthFinder::new(config), NorthFinder::new(config));
                for (k, s) in record().enumerate() {
                    let a = portable.push_portable(s, &mut NoTrace).unwrap();
                    // SAFETY: the processor has AVX (checked above).
                    let b = unsafe { fast.push_avx(s, &mut NoTrace) }.unwrap();
                    assert_eq!(a, b, "sample {k}");
                    if k % 997 == 0 {
                        assert_eq!(format!("{portable:?}"), format!("{fast:?}"), "sample {k}");
                    }
                }
                assert_eq!(format!("{portable:?}"), format!("{fast:?}"));
                let (a, b) = (portable.finish().unwrap(), fast.finish().unwrap());
                assert_eq!(
                    format!("{a:?}"),
                    format!("{b:?}"),
                    "{reference:?}, trend {trend}"
                );
                assert_eq!(a.demodulation.revolutions, 2);
            }
        }
    }
}
