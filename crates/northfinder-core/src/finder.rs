//! The streaming north finder: fed one sample at a time, fixed memory, no heap.
//!
//! It unwraps the encoder, gives each sample its own arc (half-way to each neighbour), cuts the
//! arcs at whole-revolution boundaries counted from the encoder (not from the clock), and feeds
//! the pieces to one lock-in per channel ([`crate::lockin`]). After each whole revolution it can
//! offer an estimate from the revolutions so far ([`NorthFinder::estimate`]); [`NorthFinder::finish`]
//! closes the last sample's arc and returns the answer over all whole revolutions, ignoring a
//! trailing part-revolution. A batch solve is the same machine run over a whole record.
//!

use core::f64::consts::TAU;

use crate::earth::Site;
use crate::error::Error;
use crate::lockin::{Local, Lockin, LockinSums, Piece, PieceMoments, Quadrant, Reference, Within};
use crate::sample::{Checks, Sample};
use crate::solve::{
    check_setup, solve, Demodulation, Geometry, Noise, Problem, Solution, DEFAULT_MAX_TILT,
};
use crate::steady::{Gate, Steady, Verdict};
use crate::trace::{NoTrace, Revolution, Stencil, Trace, Traced};
use crate::units::DEG;

/// The largest encoder step accepted between two samples: 45°. A coarser sampling cannot resolve
/// the once-per-revolution signal that the lock-in measures.
pub const MAX_STEP: f64 = 45.0 * DEG;

/// An arc that ends this close to a revolution boundary completes it (rad; 2 × 10⁻⁴ arcsec), so
/// that the round-off of an exact record (7200 samples of 0.05°) does not lose its revolution.
const CLOSURE: f64 = 1e-9;

/// The record's last arc (already an extrapolation: its predecessor's step mirrored) completes a
/// revolution that it misses by at most this fraction of its own width, the arc being stretched
/// to the boundary. A record of exactly N revolutions then keeps all N when its end wobbles by a
/// little: the rate ripple's displacement, the encoder's noise and resolution, or jitter (the
/// navigation-grade instrument's end moves by ≈ 10⁻⁶ rad, 0.2% of a step), where it would
/// otherwise lose a whole revolution by chance. The stretched part carries the last sample's local
/// model, as the mirrored half-step does: the lock-in still integrates its references over whole
/// revolutions exactly, so the stretch costs nothing but that extrapolation.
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
    /// heading one for one (DESIGN.md §4). With this on, the encoder's rate over each sample's arc
    /// is demodulated like a third channel and `cos β` times its I and Q is subtracted from the
    /// gyro's (the optimal method; the paper's does not).
    pub spin_removal: bool,
    /// Estimate a linear drift of each channel jointly with its mean and once-per-revolution
    /// signal ([`Lockin::demodulate_linear`]; sine reference only, else the estimate is refused
    /// with [`Error::DriftModelNeedsSine`]).
    pub linear_drift: bool,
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

/// Sums over a stretch of angle: both channels' lock-ins, the rate and the sample count.
#[derive(Clone, Copy, Debug, Default)]
struct Sums {
    gyro: LockinSums,
    accel: LockinSums,
    /// The encoder's rate over each arc, demodulated with the gyro's reference.
    rate: LockinSums,
    /// Σ of the squared second differences `s_{k+1} − 2s_k + s_{k−1}` of the gyro and the
    /// accelerometer readings, and how many: white noise of variance σ² gives 6σ² each, the
    /// once-per-revolution signal next to nothing.
    gyro_d2: f64,
    accel_d2: f64,
    d2_count: f64,
    /// ∫ dα.
    weight: f64,
    /// ∫ (α̇ − α̇₀)² dt, with α̇₀ the first arc's rate: the spread of the rate about a reference.
    rate_spread: f64,
    samples: usize,
}

/// A sample's local models: the gyro's, the accelerometer's, and the encoder rate's when the
/// spin is removed.
#[derive(Clone, Copy, Debug)]
struct Locals {
    gyro: Local,
    accel: Local,
    rate: Option<Local>,
}

impl Sums {
    /// Adds a piece with the gyro's and the accelerometer's reference moments `(mg, ma)` to
    /// every channel's lock-in (the rate's with the gyro's reference).
    #[inline(always)]
    fn moments(
        &mut self,
        (gyro, accel): (&Lockin, &Lockin),
        (mg, ma): (&PieceMoments, &PieceMoments),
        locals: &Locals,
        trend: Option<f64>,
    ) {
        gyro.accumulate_moments(&mut self.gyro, mg, &locals.gyro, trend);
        accel.accumulate_moments(&mut self.accel, ma, &locals.accel, trend);
        if let Some(rate) = &locals.rate {
            gyro.accumulate_moments(&mut self.rate, mg, rate, trend);
        }
    }

    /// Counts a sample's second differences (gyro, accelerometer).
    fn second_difference(&mut self, (gyro, accel): (f64, f64)) {
        self.gyro_d2 += gyro * gyro;
        self.accel_d2 += accel * accel;
        self.d2_count += 1.0;
    }

    /// Counts a piece of `angle` (rad) of an arc whose rate differs by `excess` from the first
    /// arc's and whose inverse rate is `per_rate`; `first` if it is the arc's first piece.
    fn arc(&mut self, angle: f64, excess: f64, per_rate: f64, first: bool) {
        self.weight += angle;
        self.rate_spread += excess * excess * angle * per_rate;
        self.samples += usize::from(first);
    }

    fn add(&mut self, other: &Self) {
        self.gyro.add(&other.gyro);
        self.accel.add(&other.accel);
        self.rate.add(&other.rate);
        self.gyro_d2 += other.gyro_d2;
        self.accel_d2 += other.accel_d2;
        self.d2_count += other.d2_count;
        self.weight += other.weight;
        self.rate_spread += other.rate_spread;
        self.samples += other.samples;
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
    pub fn push_traced(
        &mut self,
        sample: Sample,
        trace: &mut impl Trace,
    ) -> Result<Option<u32>, Error> {
        let index = self.pushed;
        let new = self.check(sample, index)?;
        self.pushed += 1;
        if self.gate.judge(new.time, new.angle) == Verdict::Restart {
            self.run = Run::new(&self.config);
            trace.restart(index);
        }
        let before = self.run.revolutions;
        self.run.push(new, self.direction, trace);
        Ok((self.run.revolutions > before).then_some(self.run.revolutions))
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
    #[inline]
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

    /// The estimate the run would give had its readings been others: `revolutions` the lock-in
    /// sums of each whole revolution in order (their geometry the run's own, their value sums the
    /// other readings'), `first` the run's first gyro and accelerometer readings, and
    /// `second_differences` the sums of the squared second differences of the gyro's and the
    /// accelerometer's readings over the samples that [`Traced::second_difference`] marks in
    /// whole revolutions. Revolutions beyond the run's own are ignored.
    pub fn solve_with(
        &self,
        revolutions: &[Revolution],
        first: (f64, f64),
        second_differences: (f64, f64),
    ) -> Result<Solution, Error> {
        let f = &self.finder;
        let mut run = f.run.clone();
        run.offset = first;
        run.scatter = [Scatter::default(); 2];
        let done = &mut run.done;
        (done.gyro, done.accel, done.rate) = Default::default();
        (done.gyro_d2, done.accel_d2) = second_differences;
        for r in revolutions.iter().take(run.revolutions as usize) {
            run.scatter_revolution(r);
            run.done.gyro.add(&r.gyro);
            run.done.accel.add(&r.accel);
            run.done.rate.add(&r.rate);
        }
        run.estimate(&f.config, f.direction, &f.gate)
    }
}

/// The lock-ins over a run of samples: the steady part, or the candidate for it.
#[derive(Clone, Debug)]
struct Run {
    gyro: Lockin,
    accel: Lockin,
    /// The three latest samples, k − 2, k − 1, k, of the `count` so far in the run (the first
    /// `3 − count` unset).
    window: [Point; 3],
    count: usize,
    /// The index of the run's first sample in the record, and its time.
    first_index: usize,
    first_time: f64,
    /// The start of the first sample's arc: where revolutions are counted from.
    origin: f64,
    /// The time at `origin` and at the last revolution boundary crossed, s (interpolated within
    /// the arcs): the mean rate is the whole revolutions' angle over the time between them.
    origin_time: f64,
    boundary_time: f64,
    /// The first arc's rate |dα/dt|, rad/s: the reference of `Sums::rate_spread`.
    first_rate: f64,
    revolutions: u32,
    /// The first sample's readings, subtracted from every sample before it is summed (and added
    /// back to the means), so that the gyro's large constant part costs no precision.
    offset: (f64, f64),
    /// +1 or −1: the spin direction.
    direction: f64,
    partial: Sums,
    done: Sums,
    /// The scatter of the revolutions' own lock-in outputs (gyro, accelerometer).
    scatter: [Scatter; 2],
    /// `cos β` of the gyro when the spin's rate is removed ([`Config::spin_removal`]).
    spin_cos: Option<f64>,
    /// Whether both lock-ins are the same (same reference, same phase): they share moments.
    shared: bool,
    /// The square wave's quadrant of each lock-in's latest piece (None for the sine): the next
    /// piece is usually in it.
    quadrants: [Option<Quadrant>; 2],
    /// Whether the trend's sums are kept ([`Config::linear_drift`]).
    trend: bool,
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
    fn add(&mut self, d: &crate::lockin::Demodulated) {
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

/// From this many whole revolutions on, the reported noise is the revolutions' scatter (2(m − 1)
/// degrees of freedom, ≥ 6) rather than the white-noise estimate.
pub const SCATTER_REVOLUTIONS: u32 = 4;

impl Run {
    fn new(config: &Config) -> Self {
        let (gyro, accel) = config.lockins();
        Self {
            gyro,
            accel,
            shared: gyro == accel,
            quadrants: [gyro.quadrant(0.0), accel.quadrant(0.0)],
            trend: config.linear_drift,
            window: [Point::default(); 3],
            count: 0,
            first_index: 0,
            first_time: 0.0,
            origin: 0.0,
            origin_time: 0.0,
            boundary_time: 0.0,
            first_rate: 0.0,
            revolutions: 0,
            offset: (0.0, 0.0),
            direction: 0.0,
            partial: Sums::default(),
            done: Sums::default(),
            scatter: [Scatter::default(); 2],
            spin_cos: config
                .spin_removal
                .then(|| libm::cos(config.problem.geometry.gyro.skew)),
        }
    }

    /// Adds a sample (already checked and unwrapped); `direction` is the spin's sign.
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

    /// Closes the last sample's arc.
    fn finish(&mut self, trace: &mut impl Trace) {
        if self.count >= 3 {
            let fit = self.window;
            self.process(Some(&fit[1]), &fit[2], None, &fit, trace);
            self.count = 0;
        }
    }

    fn estimate(&self, config: &Config, direction: f64, gate: &Gate) -> Result<Solution, Error> {
        if self.revolutions == 0 {
            if let Some((time, change)) = gate.unsteady() {
                return Err(Error::RateNotSteady { time, change });
            }
            return Err(Error::TooFewRevolutions {
                revolutions: self.partial.weight / TAU,
            });
        }
        let d = &self.done;
        let (mut gyro, mut accel, inflation) = if config.linear_drift {
            let fit = |lockin: &Lockin, sums: &LockinSums| {
                lockin
                    .demodulate_linear(sums)
                    .ok_or(Error::DriftModelNeedsSine)
            };
            let (mut g, gi) = fit(&self.gyro, &d.gyro)?;
            let (a, ai) = fit(&self.accel, &d.accel)?;
            if let Some(c) = self.spin_cos {
                let (rate, _) = fit(&self.gyro, &d.rate)?;
                g.in_phase -= c * rate.in_phase;
                g.quadrature -= c * rate.quadrature;
            }
            (g, a, [gi, ai])
        } else {
            (
                self.gyro_output(&d.gyro, &d.rate),
                self.accel.demodulate(&d.accel),
                [(1.0, 1.0); 2],
            )
        };
        gyro.mean += self.offset.0;
        accel.mean += self.offset.1;
        let white = |d2: f64| {
            if d.d2_count > 0.0 {
                libm::sqrt(d2 / (6.0 * d.d2_count))
            } else {
                0.0
            }
        };
        let m = self.revolutions;
        let noise = |lockin: &Lockin,
                     sums: &LockinSums,
                     d2: f64,
                     scatter: &Scatter,
                     (fi, fq): (f64, f64)| {
            if m >= SCATTER_REVOLUTIONS && !config.linear_drift {
                return scatter.noise(f64::from(m));
            }
            let (in_phase, quadrature) = lockin.noise(sums, white(d2));
            Noise {
                in_phase: in_phase * libm::sqrt(fi),
                quadrature: quadrature * libm::sqrt(fq),
            }
        };
        let demodulation = Demodulation {
            gyro,
            accel,
            mean_rate: direction * self.mean_rate(),
            revolutions: self.revolutions,
            samples_used: d.samples,
            first_sample: self.first_index,
            start_time: self.first_time,
            gyro_noise: noise(
                &self.gyro,
                &d.gyro,
                d.gyro_d2,
                &self.scatter[0],
                inflation[0],
            ),
            accel_noise: noise(
                &self.accel,
                &d.accel,
                d.accel_d2,
                &self.scatter[1],
                inflation[1],
            ),
        };
        solve(&config.problem, &demodulation)
    }

    /// Moves the square wave's quadrants to those of encoder angle `angle` (the end of an arc
    /// whose moments were searched).
    fn follow_quadrants(&mut self, angle: f64) {
        if self.quadrants[0].is_some() {
            self.quadrants = [self.gyro.quadrant(angle), self.accel.quadrant(angle)];
        }
    }

    /// Both lock-ins' moments over a piece that lies in the quadrants of the arc before (the
    /// square wave's usual case); None if it does not, or for the sine.
    #[inline]
    fn within(&self, piece: &Piece) -> Option<(Within, Within)> {
        let wg = self
            .gyro
            .moments_within(self.quadrants[0].as_ref()?, piece)?;
        if self.shared {
            return Some((wg, wg));
        }
        let wa = self
            .accel
            .moments_within(self.quadrants[1].as_ref()?, piece)?;
        Some((wg, wa))
    }

    /// Adds a completed revolution's own lock-in outputs to the scatter.
    fn scatter_revolution(&mut self, r: &Revolution) {
        self.scatter[0].add(&self.gyro_output(&r.gyro, &r.rate));
        self.scatter[1].add(&self.accel.demodulate(&r.accel));
    }

    /// The gyro channel's lock-in output over its sums, with `cos β` times the encoder rate's I
    /// and Q removed when the configuration asks for it (the mean is left as demodulated).
    fn gyro_output(&self, gyro: &LockinSums, rate: &LockinSums) -> crate::lockin::Demodulated {
        let mut gyro = self.gyro.demodulate(gyro);
        if let Some(c) = self.spin_cos {
            let rate = self.gyro.demodulate(rate);
            gyro.in_phase -= c * rate.in_phase;
            gyro.quadrature -= c * rate.quadrature;
        }
        gyro
    }

    /// The angle-weighted mean rate |α̇| of the whole revolutions, rad/s: the spin rate that the
    /// angle-weighted gyro mean D_g contains. With Θ their angle, T their time and m = Θ/T,
    ///
    /// `∫α̇ dα / Θ = ∫α̇² dt / Θ = m + ∫(α̇ − m)² dt / Θ`,  `∫(α̇ − m)² dt = ∫(α̇ − α̇₀)² dt − T·(m − α̇₀)²`,
    ///
    /// so the constant-rate part comes from the revolutions' end times alone (round-off of two
    /// numbers) and only the spread, zero for a steady platform, is summed sample by sample.
    fn mean_rate(&self) -> f64 {
        let angle = f64::from(self.revolutions) * TAU;
        let time = self.boundary_time - self.origin_time;
        let m = angle / time;
        let spread = self.done.rate_spread - time * (m - self.first_rate) * (m - self.first_rate);
        m + spread / angle
    }

    /// Processes sample `cur`, between its neighbours `prev` and `next` (None at the ends of the
    /// record), with its derivatives from the parabola through `fit`.
    // Inlined into its three callers: in the usual sample's, both neighbours are known to exist
    // and the ends' cases fold away (a fifth of the streaming core's time, measured).
    #[inline(always)]
    fn process(
        &mut self,
        prev: Option<&Point>,
        cur: &Point,
        next: Option<&Point>,
        fit: &[Point; 3],
        trace: &mut impl Trace,
    ) {
        let before = prev.unwrap_or(cur);
        let after = next.unwrap_or(cur);
        // Arc edges half-way to each neighbour; at the ends, the neighbouring step mirrored. The
        // arc's time extent follows the same rule.
        let edges = |(b, c, a): (f64, f64, f64)| match (prev, next) {
            (None, _) => (c - 0.5 * (a - c), 0.5 * (c + a)),
            (_, None) => (0.5 * (b + c), c + 0.5 * (c - b)),
            _ => (0.5 * (b + c), 0.5 * (c + a)),
        };
        let (lo, hi) = edges((before.angle, cur.angle, after.angle));
        let (t_lo, t_hi) = edges((before.time, cur.time, after.time));
        // The arc's rate |dα/dt| and its inverse (which turns each piece's angle into its time),
        // from one division.
        let (width, span) = ((hi - lo).abs(), t_hi - t_lo);
        let inverse = 1.0 / (width * span);
        let (rate, per_rate) = (width * width * inverse, span * span * inverse);
        if prev.is_none() {
            self.origin = lo;
            self.origin_time = t_lo;
            self.first_rate = rate;
            self.offset = (cur.gyro, cur.accel);
        }
        let stencil = Stencil::new(fit.map(|p| p.angle), cur.angle);
        let gyro_local = local(&stencil, fit, cur.gyro, self.offset.0, |p| p.gyro);
        let accel_local = local(&stencil, fit, cur.accel, self.offset.1, |p| p.accel);
        let dir = self.direction;
        // The encoder's rate as a signal of its own (its I and Q are what cos β·α̇ puts into the
        // gyro's): from the parabola α(t) through the three fit points (Newton's form),
        // `α̇ = α[0,1] + α[0,1,2]·(2t − t₀ − t₁)`, and its slope in α, `dα̇/dα = 2·α[0,1,2]/α̇`.
        // Only the optimal method uses it: the others skip its work.
        let rate_local = self.spin_cos.map(|_| {
            let [p0, p1, p2] = fit;
            // The three steps' inverses from one division.
            let (h01, h12, h02) = (p1.time - p0.time, p2.time - p1.time, p2.time - p0.time);
            let inverse = 1.0 / (h01 * h12 * h02);
            let d01 = (p1.angle - p0.angle) * (h12 * h02 * inverse);
            let d12 = (p2.angle - p1.angle) * (h01 * h02 * inverse);
            let d012 = (d12 - d01) * (h01 * h12 * inverse);
            let value = d01 + d012 * (2.0 * cur.time - p0.time - p1.time);
            Local {
                value,
                slope: 2.0 * d012 / value,
                curvature: 0.0,
            }
        });
        // Second differences of interior samples, for the white-noise estimate.
        let d2 = match (prev, next) {
            (Some(p), Some(n)) => Some((
                n.gyro - 2.0 * cur.gyro + p.gyro,
                n.accel - 2.0 * cur.accel + p.accel,
            )),
            _ => None,
        };
        let (start, b) = (dir * (lo - self.origin), dir * (hi - self.origin));
        let tau = cur.time - self.first_time;
        let locals = Locals {
            gyro: gyro_local,
            accel: accel_local,
            rate: rate_local,
        };
        // What a trace is told of a piece.
        let traced = |revolution, gyro, accel, second_difference| Traced {
            revolution,
            sample: cur.index,
            fit: fit.map(|p| p.index),
            stencil,
            gyro,
            accel,
            tau,
            second_difference,
        };
        // The usual sample: inside the record, its arc inside one revolution and (the square
        // wave) inside the quadrants of the arc before, so one piece whose references' moments
        // are ± the constant's: the loop below would sum the same to the bit, at twice the work.
        if next.is_some() && b < f64::from(self.revolutions + 1) * TAU - CLOSURE {
            let piece = Piece {
                from: self.origin + dir * start,
                to: self.origin + dir * b,
                centre: cur.angle,
            };
            let (gyro, accel) = (self.gyro, self.accel);
            let trend = self.trend.then_some(tau);
            let (mg, ma) = if let Some((wg, wa)) = self.within(&piece) {
                let p = &mut self.partial;
                gyro.accumulate_within(&mut p.gyro, &wg, &locals.gyro, trend);
                accel.accumulate_within(&mut p.accel, &wa, &locals.accel, trend);
                if let Some(rate) = &locals.rate {
                    gyro.accumulate_within(&mut p.rate, &wg, rate, trend);
                }
                (wg.moments(), wa.moments())
            } else {
                // The sine, or a square wave's switch inside the arc.
                let mg = gyro.moments(&piece);
                let ma = if self.shared {
                    mg
                } else {
                    accel.moments(&piece)
                };
                self.partial
                    .moments((&gyro, &accel), (&mg, &ma), &locals, trend);
                self.follow_quadrants(hi);
                (mg, ma)
            };
            let p = &mut self.partial;
            if let Some(d2) = d2 {
                p.second_difference(d2);
            }
            p.arc(b - start, rate - self.first_rate, per_rate, true);
            trace.piece(&traced(self.revolutions, mg, ma, d2.is_some()));
            return;
        }
        // Any other: its arc cut at revolution boundaries, each piece's moments searched; the
        // quadrants then follow the arc's end.
        self.follow_quadrants(hi);
        let mut a = start;
        let mut first = true;
        loop {
            let boundary = f64::from(self.revolutions + 1) * TAU;
            let slack = if next.is_none() {
                CLOSURE.max(END_SLACK * (b - start))
            } else {
                CLOSURE
            };
            let closes = b >= boundary - slack;
            let end = match (closes, next) {
                // The record's end, stretched to the boundary.
                (true, None) => boundary,
                (true, Some(_)) => b.min(boundary),
                (false, _) => b,
            };
            let piece = Piece {
                from: self.origin + dir * a,
                to: self.origin + dir * end,
                centre: cur.angle,
            };
            let (gyro, accel) = (self.gyro, self.accel);
            // The reference moments once per piece: the rate channel shares the gyro's, the
            // accelerometer too when it sits at the same phase (the usual mounting).
            let mg = searched(&gyro, &piece);
            let own;
            let ma = if self.shared {
                &mg
            } else {
                own = searched(&accel, &piece);
                &own
            };
            // The trend's sums only where a linear drift is fitted.
            let trend = self.trend.then_some(tau);
            let p = &mut self.partial;
            p.moments((&gyro, &accel), (&mg, ma), &locals, trend);
            let second_difference = first && d2.is_some();
            if let (true, Some(d2)) = (first, d2) {
                p.second_difference(d2);
            }
            trace.piece(&traced(self.revolutions, mg, *ma, second_difference));
            p.arc(end - a, rate - self.first_rate, per_rate, first);
            first = false;
            if !closes {
                break;
            }
            let p = &self.partial;
            let revolution = Revolution {
                gyro: p.gyro,
                accel: p.accel,
                rate: p.rate,
            };
            self.scatter_revolution(&revolution);
            trace.revolution(self.revolutions, &revolution);
            self.done.add(&self.partial);
            self.partial = Sums::default();
            self.revolutions += 1;
            self.boundary_time = t_lo + (t_hi - t_lo) * (end - start) / (b - start);
            if b <= boundary {
                break;
            }
            a = boundary;
        }
    }
}

/// [`Lockin::moments`] kept out of line, for the pieces of arcs that a revolution boundary cuts
/// (two a revolution): the usual sample's path stays small.
#[inline(never)]
fn searched(lockin: &Lockin, piece: &Piece) -> PieceMoments {
    lockin.moments(piece)
}

/// A sample's value, taken from `offset` (the run's first reading, so that a large constant part
/// costs no precision), with its derivatives in α by the parabola's [`Stencil`] (whose
/// differences cancel the constant part by themselves).
fn local(
    stencil: &Stencil,
    fit: &[Point; 3],
    value: f64,
    offset: f64,
    reading: impl Fn(&Point) -> f64,
) -> Local {
    let (slope, curvature) = stencil.apply(fit.map(|p| reading(&p)));
    Local {
        value: value - offset,
        slope,
        curvature,
    }
}
