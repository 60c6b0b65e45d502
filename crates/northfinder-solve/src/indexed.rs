//! Static N-position north finding: the baseline a dynamic north finder is measured against.
//!
//! The platform stops at N ≥ 3 angles α_j (`[platform.index]` in a scenario), the sensors are
//! averaged at rest, and the dwell means are fitted with the same model the lock-in measures,
//!
//! `s̄_j = D + I·cos(α_j + δ) + Q·sin(α_j + δ)`   (weighted least squares, weights n_j),
//!
//! whose I, Q and D then go through the same solver as the dynamic methods
//! ([`northfinder_core::solve::solve`]): pitch and roll from the accelerometer, the heading from
//! the gyro, the drifts from the means (at rest the spin term is zero).
//!
//! The moves are found from the encoder alone: a row is *moving* when the encoder turned faster
//! than [`STILL_RATE`] since the previous row; a dwell is a run of rows at rest, and the first
//! [`SETTLE`] seconds after a move are left out (the platform and the sensors settling). Two
//! positions (0°/180°) give only I (the cosine's coefficient): with one gyro the heading is then
//! ambiguous (±ψ), so fewer than three distinct positions are refused (a triad's three gyros
//! need only two). So is a record in which
//! the gyro, at rest, saw no Earth rate: an RLG inside its lock-in band reads zero (the
//! measured horizontal Earth rate below half the latitude's), which no static method survives.
//!
//! The σ: the readings' scatter within the dwells (pooled), carried through the fit:
//! `Cov(D, I, Q) = σ²·(Σ_j n_j·x_j·x_jᵀ)⁻¹`, x_j = (1, cos, sin). A triad's channels are fitted
//! together ([`solve_channels`]): then two positions suffice.

use northfinder_core::angle::wrap_pi;
use northfinder_core::error::Quantity;
use northfinder_core::finder::Config;
use northfinder_core::lockin::Demodulated;
use northfinder_core::solve::{solve as solve_lockins, Demodulation, Noise, Problem};
use northfinder_core::{Error, Geometry, Sample, Solution};

use crate::record::{GyroOutput, Row};

/// The encoder rate below which a row counts as at rest, rad/s (0.06 °/s: far above the jitter
/// of an encoder at rest, far below any move).
pub const STILL_RATE: f64 = 1e-3;

/// Time left out after each move once the encoder has stopped, s: ten time constants of the
/// simulator's default 0.1-s ringing (`[platform.index] ringing_*`), which a gyro would otherwise
/// read as cos β times its rate — the encoder, whose noise is far above the rates that matter
/// (0.1″ a sample is 14″/s against the 10⁻³ °/h that 0.1′ of heading tolerates), cannot see the
/// ringing's end.
pub const SETTLE: f64 = 1.0;

/// One dwell's sums, channel by channel (up to three).
#[derive(Clone, Copy, Debug, Default)]
struct Dwell {
    n: f64,
    angle: f64,
    gyro: [f64; 3],
    accel: [f64; 3],
    gyro2: [f64; 3],
    accel2: [f64; 3],
}

/// Solves a record of an index-and-dwell platform with `config`'s site and geometry (its
/// reference and spin options do not apply).
pub fn solve(
    config: &Config,
    samples: impl IntoIterator<Item = Sample>,
    output: GyroOutput,
) -> Result<Solution, Error> {
    let rows = samples.into_iter().map(Row::from);
    solve_channels(config, &[config.problem.geometry], rows, output)
}

/// Solves the channels of a triad together: each gyro k contributes its dwell means to one fit
/// with a mean D_k of its own and the common I and Q,
///
/// `s̄_kj = D_k + I·cos(α_j + δ_k) + Q·sin(α_j + δ_k)`,
///
/// so that the three gyros 120° apart span the horizontal plane at any single position: a
/// triad needs only two positions (0°/180°, which also cancel each D_k against the signal), one
/// gyro three. `config` gives the site and the tilt limit, `channels` each channel's geometry.
pub fn solve_channels(
    config: &Config,
    channels: &[Geometry],
    rows: impl IntoIterator<Item = Row>,
    output: GyroOutput,
) -> Result<Solution, Error> {
    let dwells = match output {
        GyroOutput::Rate => dwells(rows)?,
        GyroOutput::Increment => {
            // At rest an increment's timing does not matter: its mean rate over its interval
            // (the first row's interval is unknown: skipped).
            let mut previous: Option<f64> = None;
            dwells(rows.into_iter().filter_map(|r| {
                let dt = previous.map(|p| r.time - p);
                previous = Some(r.time);
                dt.map(|dt| Row {
                    gyro: r.gyro.map(|x| x / dt),
                    ..r
                })
            }))?
        }
    };
    let fit_channel = |phase: fn(&Geometry) -> f64, part: fn(&Dwell, usize) -> (f64, f64)| {
        fit(&dwells, channels, phase, part)
    };
    let (gyro, gyro_noise) = fit_channel(|g| g.gyro.azimuth_offset, |d, k| (d.gyro[k], d.gyro2[k]))
        .ok_or(Error::TooFewPositions {
            positions: positions(&dwells),
        })?;
    let (accel, accel_noise) =
        fit_channel(|g| g.accel.azimuth_offset, |d, k| (d.accel[k], d.accel2[k])).ok_or(
            Error::TooFewPositions {
                positions: positions(&dwells),
            },
        )?;
    let used: f64 = dwells.iter().map(|d| d.n).sum();
    let demodulation = Demodulation {
        gyro,
        accel,
        mean_rate: 0.0,
        revolutions: 0,
        samples_used: used as usize,
        first_sample: 0,
        start_time: 0.0,
        gyro_noise,
        accel_noise,
        // No rotation frequency to be beside.
        gyro_white: None,
        third: None,
        window: northfinder_core::window::Window::Rectangular,
        // The dwells' encoder is not fitted as a turn.
        turn_residual: None,
        at_rotation: None,
    };
    let problem = Problem {
        geometry: channels[0],
        ..config.problem
    };
    let solution = solve_lockins(&problem, &demodulation)?;
    if solution.earth_rate_ratio < 0.5 {
        return Err(Error::NoEarthRate {
            ratio: solution.earth_rate_ratio,
        });
    }
    Ok(solution)
}

/// The distinct positions of the dwells, to a hundredth of a degree.
fn positions(dwells: &[Dwell]) -> usize {
    let mut seen: Vec<f64> = Vec::new();
    for d in dwells {
        let a = d.angle / d.n;
        if !seen.iter().any(|p| wrap_pi(p - a).abs() < 1.7e-4) {
            seen.push(a);
        }
    }
    seen.len()
}

/// The dwells of a record: runs of rows at rest, less [`SETTLE`] after each move.
fn dwells(rows: impl IntoIterator<Item = Row>) -> Result<Vec<Dwell>, Error> {
    let mut out = Vec::new();
    let mut current = Dwell::default();
    let mut last: Option<(f64, f64, f64)> = None; // previous time, encoder, unwrapped angle
    let mut moved_at: Option<f64> = None; // end of the last move
    for (index, row) in rows.into_iter().enumerate() {
        let Row {
            time,
            encoder,
            gyro,
            accel,
        } = row;
        let quantities = [(time, Quantity::Time), (encoder, Quantity::Encoder)]
            .into_iter()
            .chain(gyro.map(|g| (g, Quantity::Gyro)))
            .chain(accel.map(|a| (a, Quantity::Accel)));
        for (v, quantity) in quantities {
            if !v.is_finite() {
                return Err(Error::NonFinite { index, quantity });
            }
        }
        let (angle, moving) = match last {
            None => (encoder, false),
            Some((t, e, a)) => {
                if time <= t {
                    return Err(Error::TimeNotIncreasing { index });
                }
                let step = wrap_pi(encoder - e);
                (a + step, step.abs() / (time - t) > STILL_RATE)
            }
        };
        last = Some((time, encoder, angle));
        if moving {
            if current.n > 0.0 {
                out.push(current);
                current = Dwell::default();
            }
            moved_at = Some(time);
            continue;
        }
        if moved_at.is_some_and(|t| time - t < SETTLE) {
            continue;
        }
        current.n += 1.0;
        current.angle += angle;
        for k in 0..3 {
            current.gyro[k] += gyro[k];
            current.accel[k] += accel[k];
            current.gyro2[k] += gyro[k] * gyro[k];
            current.accel2[k] += accel[k] * accel[k];
        }
    }
    if current.n > 0.0 {
        out.push(current);
    }
    Ok(out)
}

/// The weighted least-squares fit of every channel's dwell means with a mean per channel and
/// the common I and Q (unknowns D_1…D_C, I, Q), with its noise; None if the dwells do not
/// determine them (too few positions).
fn fit(
    dwells: &[Dwell],
    channels: &[Geometry],
    phase: fn(&Geometry) -> f64,
    part: fn(&Dwell, usize) -> (f64, f64),
) -> Option<(Demodulated, Noise)> {
    let c = channels.len();
    let u = c + 2;
    let mut normal = [[0.0f64; 5]; 5];
    let mut rhs = [0.0f64; 5];
    let (mut scatter, mut dof) = (0.0, 0.0);
    for d in dwells {
        for (k, geometry) in channels.iter().enumerate() {
            let (sum, squares) = part(d, k);
            let mean = sum / d.n;
            let a = d.angle / d.n + phase(geometry);
            let mut x = [0.0f64; 5];
            x[k] = 1.0;
            x[c] = a.cos();
            x[c + 1] = a.sin();
            for i in 0..u {
                rhs[i] += d.n * x[i] * mean;
                for j in 0..u {
                    normal[i][j] += d.n * x[i] * x[j];
                }
            }
            scatter += (squares - sum * mean).max(0.0);
            dof += d.n - 1.0;
        }
    }
    // Singular relative to its largest entry: too few distinct positions.
    let inverse = northfinder_core::lockin::invert_within(&normal, u, 1e-9)?;
    let p = |i: usize| (0..u).map(|j| inverse[i][j] * rhs[j]).sum::<f64>();
    let variance = if dof > 0.0 { scatter / dof } else { 0.0 };
    let mean = (0..c).map(p).sum::<f64>() / c as f64;
    Some((
        Demodulated {
            mean,
            in_phase: p(c),
            quadrature: p(c + 1),
        },
        Noise {
            in_phase: (variance * inverse[c][c]).sqrt(),
            quadrature: (variance * inverse[c + 1][c + 1]).sqrt(),
        },
    ))
}
