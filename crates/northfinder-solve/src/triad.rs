//! The paper's full configuration: three gyros and three accelerometers 120° apart round the
//! spin axis (its §2.2), solved channel by channel and combined.
//!
//! Channel k's lock-in runs on its own sensor's azimuth offset, so every gyro measures the same
//! body-frame Earth rate `(I, Q)` and every accelerometer the same tilt: the channels are
//! independent estimates of one answer. They are averaged (equal sensors: equal weights, see
//! [`combine`]; `σ = √(Σ σ_k²)/3`), and the combined lock-in outputs go through the same solver;
//! the drift and the bias are the channels' average. With equal sensors the σ falls by √3. A
//! single accelerometer–gyro pairing (any of the nine, the paper's six with i ≠ j among them) is
//! [`crate::Pairing::Pair`].

use northfinder_core::solve::{solve as solve_lockins, Demodulation, Noise, Problem};
use northfinder_core::{lockin::Demodulated, Error, Geometry, SensorAxis, Solution};

/// The three channels' geometry for sensors at `axis` (channel 1), turned by 120° each.
pub fn channels(axis: Geometry) -> Vec<Geometry> {
    let turned = |sensor: SensorAxis, k: usize| SensorAxis {
        azimuth_offset: sensor.azimuth_offset + core::f64::consts::TAU / 3.0 * k as f64,
        ..sensor
    };
    (0..3)
        .map(|k| Geometry {
            gyro: turned(axis.gyro, k),
            accel: turned(axis.accel, k),
        })
        .collect()
}

/// The channels' solutions combined (see the module docs) and solved again with `problem`
/// (channel 1's geometry).
pub fn combine(solutions: &[Solution], problem: &Problem) -> Result<Solution, Error> {
    let first = &solutions[0].demodulation;
    // Equal weights: the channels are equal sensors (one data sheet), for which the plain mean
    // is the optimal combination. Weights from each record's own σ estimates would be noisy
    // (six degrees of freedom over four revolutions) and correlated with the very errors they
    // weigh: measured on the navigation-grade instrument at 288 s, twice the σ of equal weights.
    let c = solutions.len() as f64;
    let combine = |part: fn(&Demodulation) -> (&Demodulated, &Noise)| {
        let mut d = Demodulated::default();
        let (mut vi, mut vq) = (0.0, 0.0);
        for s in solutions {
            let (x, n) = part(&s.demodulation);
            d.in_phase += x.in_phase / c;
            d.quadrature += x.quadrature / c;
            d.mean += x.mean / c;
            vi += n.in_phase * n.in_phase;
            vq += n.quadrature * n.quadrature;
        }
        // The mean of independent channels: σ = √(Σ σ_k²)/C.
        let noise = Noise {
            in_phase: vi.sqrt() / c,
            quadrature: vq.sqrt() / c,
        };
        (d, noise)
    };
    let (gyro, gyro_noise) = combine(|d| (&d.gyro, &d.gyro_noise));
    let (accel, accel_noise) = combine(|d| (&d.accel, &d.accel_noise));
    // What the white noise would give, combined as the noise is: √(Σ σ_k²)/C.
    let gyro_white = solutions
        .iter()
        .map(|s| s.demodulation.gyro_white.map(|b| b * b))
        .sum::<Option<f64>>()
        .map(|v| v.sqrt() / c);
    // The encoder is one for all the channels: the largest of their fits' residuals.
    let turn_residual = solutions
        .iter()
        .filter_map(|s| s.demodulation.turn_residual)
        .reduce(f64::max);
    let demodulation = Demodulation {
        gyro,
        accel,
        gyro_noise,
        accel_noise,
        gyro_white,
        turn_residual,
        // Each gyro's own; the triad's σ is their combination.
        at_rotation: solutions
            .iter()
            .filter_map(|s| s.demodulation.at_rotation)
            .reduce(f64::max),
        // The rows used: every channel reads every row.
        ..*first
    };
    solve_lockins(problem, &demodulation)
}
