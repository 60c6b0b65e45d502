//! The paper's method behind its band-pass pre-filter (its §4.3.1).
//!
//! The square-wave references also catch whatever the gyro and accelerometer carry at the odd
//! harmonics of the rotation frequency (vehicle sway and vibration, coloured noise); the paper
//! puts a narrow band-pass at the rotation frequency in front of the lock-in. Here:
//!
//! 1. the paper's method solves the record as it is: the steady part, the mean rotation rate
//!    f_r, and the means (the band-pass removes DC, so the drifts come from this pass);
//! 2. both channels pass [`northfinder_core::bandpass::Resonator`]s at f_r (quality factor
//!    [`Q`], started in the steady state of their first steady value), and the first
//!    [`SETTLE_TIME_CONSTANTS`] envelope time constants `τ = Q/(π f_r)` are dropped while the
//!    signal's own start rings down (τ = 23 s at 5 °/s: the filter needs records of several
//!    revolutions);
//! 3. the lock-in runs on what is left; its I and Q are turned back by the resonator's phase at
//!    f_r and divided by its gain (both 1 and 0 to round-off when centred on the measured f_r:
//!    the compensation only matters if the rate differs from the design frequency);
//! 4. the solution takes the attitude from the filtered channels and the drifts from the raw
//!    means. Its σ is the unfiltered pass's (white-noise) estimate: the filter colours the
//!    noise, which the second-difference estimator would then misread.

use core::f64::consts::{PI, TAU};

use northfinder_core::bandpass::Resonator;
use northfinder_core::finder::Config;
use northfinder_core::increments::Midpoints;
use northfinder_core::solve::solve as solve_lockins;
use northfinder_core::{NorthFinder, Sample, Solution};

use crate::record::GyroOutput;
use crate::SolveError;

/// The resonator's quality factor: a band of f_r/Q around f_r, and a ring-down of Q/(π f_r).
pub const Q: f64 = 1.0;

/// Envelope time constants dropped after the filter starts: e⁻⁹ ≈ 1.2·10⁻⁴ of the start's
/// transient is left.
pub const SETTLE_TIME_CONSTANTS: f64 = 9.0;

/// Solves a record by the paper method behind the band-pass (see the module docs), reading it
/// twice: `pass()` gives its samples from the start each time (a file read again, a record in
/// memory, a simulated record regenerated from its seed), so that a record of any length is
/// solved in bounded memory. Its gyro readings are of the kind `output`.
///
/// A record too short for the filter to ring down and leave a whole revolution is refused with
/// both times named ([`SolveError::RingDown`]).
pub fn solve<I: Iterator<Item = Sample>>(
    config: Config,
    mut pass: impl FnMut() -> I,
    output: GyroOutput,
) -> Result<Solution, SolveError> {
    // Pass 1: the paper method as it is, and the clock of the steady part.
    let mut clock = Clock::default();
    let raw = run(config, pass(), output, &mut clock)?;
    let d = &raw.demodulation;
    let frequency = d.mean_rate.abs() / TAU;
    let settle = SETTLE_TIME_CONSTANTS * Q / (PI * frequency);
    let (rows, last) = (clock.count.saturating_sub(d.first_sample), clock.last);
    let span = last - d.start_time;
    let revolution = 1.0 / frequency;
    if span < settle + revolution {
        return Err(SolveError::RingDown {
            settle,
            steady: span,
            revolution,
        });
    }
    let sample_rate = (rows as f64 - 1.0) / span;
    // Pass 2: the steady part through the resonators, the ring-down dropped.
    let filter = Filter {
        config,
        skip: d.first_sample,
        frequency,
        sample_rate,
        settle,
    };
    let (after, (gain, phase)) = match output {
        GyroOutput::Rate => filter.run(pass().map(Ok))?,
        GyroOutput::Increment => filter.run(Midpoints::convert(pass()))?,
    };
    let mut after = after.demodulation;
    let direction = d.mean_rate.signum();
    for channel in [&mut after.gyro, &mut after.accel] {
        // The filter turns the signal's phase by `phase` in time, i.e. by direction·phase in α.
        let (s, c) = (direction * phase).sin_cos();
        let (i, q) = (channel.in_phase, channel.quadrature);
        channel.in_phase = (c * i - s * q) / gain;
        channel.quadrature = (s * i + c * q) / gain;
    }
    after.gyro.mean = d.gyro.mean;
    after.accel.mean = d.accel.mean;
    after.mean_rate = d.mean_rate;
    // The noise as the raw record shows it, and its white part from the same pass (the
    // filtered pass's sample-to-sample scatter is the resonator's, not the sensor's: beside the
    // raw σ it read as base motion thousands of times the white noise on a still base).
    after.gyro_noise = d.gyro_noise;
    after.gyro_white = d.gyro_white;
    after.accel_noise = d.accel_noise;
    let mut solution = solve_lockins(&config.problem, &after)?;
    solution.sigma = raw.sigma;
    Ok(solution)
}

/// The rows a pass saw: how many, and the last one's time.
#[derive(Clone, Copy, Debug, Default)]
struct Clock {
    count: usize,
    last: f64,
}

impl Clock {
    fn see(&mut self, time: f64) {
        self.count += 1;
        self.last = time;
    }
}

/// The second pass: the steady part through the resonators at f_r, the ring-down dropped.
struct Filter {
    config: Config,
    /// The samples before the steady part.
    skip: usize,
    frequency: f64,
    sample_rate: f64,
    /// The ring-down, s.
    settle: f64,
}

impl Filter {
    /// The finder's solution of the filtered samples, and the resonator's gain and phase at
    /// f_r.
    fn run(
        &self,
        samples: impl Iterator<Item = Result<Sample, northfinder_core::Error>>,
    ) -> Result<(Solution, (f64, f64)), SolveError> {
        let mut steady = samples.skip(self.skip).peekable();
        let first = match steady.peek() {
            Some(Ok(s)) => *s,
            Some(Err(e)) => return Err((*e).into()),
            None => return Err(northfinder_core::Error::Undetermined.into()),
        };
        let (f, fs) = (self.frequency, self.sample_rate);
        let mut gyro = Resonator::new(f, fs, Q, first.gyro);
        let mut accel = Resonator::new(f, fs, Q, first.accel);
        let start = first.time + self.settle;
        let mut finder = NorthFinder::new(self.config);
        for s in steady {
            let s = s?;
            let (g, a) = (gyro.step(s.gyro), accel.step(s.accel));
            if s.time >= start {
                finder.push(Sample {
                    gyro: g,
                    accel: a,
                    ..s
                })?;
            }
        }
        Ok((finder.finish()?, gyro.response(f, fs)))
    }
}

/// The paper method over the samples (midpoints for increments), `clock` seeing each sample
/// the finder takes.
fn run(
    config: Config,
    samples: impl Iterator<Item = Sample>,
    output: GyroOutput,
    clock: &mut Clock,
) -> Result<Solution, northfinder_core::Error> {
    let mut finder = NorthFinder::new(config);
    let mut push = |s: Sample| {
        clock.see(s.time);
        finder.push(s).map(|_| ())
    };
    match output {
        GyroOutput::Rate => samples.map(Ok).try_for_each(|s| push(s?))?,
        GyroOutput::Increment => Midpoints::convert(samples).try_for_each(|s| push(s?))?,
    }
    finder.finish()
}
