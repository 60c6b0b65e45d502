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

use northfinder_core::bandpass::Resonator;
use northfinder_core::finder::Config;
use northfinder_core::increments::Midpoints;
use northfinder_core::solve::solve as solve_lockins;
use northfinder_core::{Error, NorthFinder, Sample, Solution};

use crate::record::GyroOutput;

/// The resonator's quality factor: a band of f_r/Q around f_r, and a ring-down of Q/(π f_r).
pub const Q: f64 = 1.0;

/// Envelope time constants dropped after the filter starts: e⁻⁹ ≈ 1.2·10⁻⁴ of the start's
/// transient is left.
pub const SETTLE_TIME_CONSTANTS: f64 = 9.0;

/// Solves `samples` by the paper method behind the band-pass (see the module docs).
pub fn solve(
    config: Config,
    samples: impl IntoIterator<Item = Sample>,
    output: GyroOutput,
) -> Result<Solution, Error> {
    let rows: Vec<Sample> = match output {
        GyroOutput::Rate => samples.into_iter().collect(),
        GyroOutput::Increment => {
            let mut midpoints = Midpoints::new();
            let mut out = Vec::new();
            for row in samples {
                out.extend(midpoints.push(row)?);
            }
            out
        }
    };
    let raw = NorthFinder::run(config, rows.iter().copied())?;
    let d = &raw.demodulation;
    let steady = &rows[d.first_sample..];
    let span = steady.last().map_or(0.0, |s| s.time) - steady[0].time;
    let sample_rate = (steady.len() as f64 - 1.0) / span;
    let frequency = d.mean_rate.abs() / core::f64::consts::TAU;
    let settle = SETTLE_TIME_CONSTANTS * Q / (core::f64::consts::PI * frequency);
    let mut gyro = Resonator::new(frequency, sample_rate, Q, steady[0].gyro);
    let mut accel = Resonator::new(frequency, sample_rate, Q, steady[0].accel);
    let start = steady[0].time + settle;
    let filtered = steady.iter().filter_map(|s| {
        let (g, a) = (gyro.step(s.gyro), accel.step(s.accel));
        (s.time >= start).then_some(Sample {
            gyro: g,
            accel: a,
            ..*s
        })
    });
    let mut after = NorthFinder::run(config, filtered)?.demodulation;
    let (gain, phase) = gyro.response(frequency, sample_rate);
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
    after.gyro_noise = d.gyro_noise;
    after.accel_noise = d.accel_noise;
    let mut solution = solve_lockins(&config.problem, &after)?;
    solution.sigma = raw.sigma;
    Ok(solution)
}
