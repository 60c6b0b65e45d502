//! The simulator's sensor noise, from scenario keys in data-sheet units to the record's columns,
//! against the definitions of the Allan deviation (IEEE Std 952).
//!
//! The platform must spin in a scenario, so the noise is isolated the honest way: the same
//! scenario and seed simulated with and without the noise keys give records whose deterministic
//! parts are bit-identical (the white noise and the other processes draw from separate streams,
//! see `simulate`), so the difference of their columns is the noise the sensor added — what a
//! static sensor would output less its constant input. (`processes.rs` tests the processes in SI;
//! this tests the units and the wiring.)
//!
//! Bounds are Z = 5 standard errors of the statistic, the Allan deviation's relative standard
//! error being ≈ 1/√(2ν) with ν the equivalent degrees of freedom of NIST SP 1065 (`allan::edf`).

use northfinder_core::units::{DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::scenario::Scenario;
use northfinder_sim::simulate::{rng, Simulator};
use northfinder_sim::study::allan::{self, edf, Noise};

const Z: f64 = 5.0;

/// 45° N, 5 °/s at `rate_hz` for `duration` s; `extra` adds keys (TOML lines) to tables.
fn scenario(rate_hz: f64, duration: f64, gyro: &str, accel: &str) -> Scenario {
    let text = format!(
        "[site]\nlatitude_deg = 45.0\n[vehicle]\nazimuth_deg = 10.0\npitch_deg = 0.5\nroll_deg = 0.3\n\
         [platform]\nrate_deg_s = 5.0\n[sampling]\nrate_hz = {rate_hz}\nduration_s = {duration}\n\
         [gyro]\n{gyro}\n[accelerometer]\n{accel}\n"
    );
    Scenario::from_toml(&text, "outputs").unwrap_or_else(|e| panic!("{e}"))
}

/// The noise the keys add to the gyro (rad/s) and accelerometer (m/s²) columns, sample by
/// sample.
fn noise(rate_hz: f64, duration: f64, gyro: &str, accel: &str) -> (Vec<f64>, Vec<f64>) {
    let noisy = Simulator::new(&scenario(rate_hz, duration, gyro, accel));
    let clean = Simulator::new(&scenario(rate_hz, duration, "", ""));
    noisy
        .samples(rng(11, 0))
        .zip(clean.samples(rng(11, 0)))
        .map(|(n, c)| {
            assert_eq!(n.encoder, c.encoder);
            (n.gyro - c.gyro, n.accel - c.accel)
        })
        .unzip()
}

fn rel(nu: f64) -> f64 {
    1.0 / (2.0 * nu).sqrt()
}

/// Angle random walk 0.002 °/√h: the gyro column's Allan deviation is N/√τ — N at τ = 1 s — and
/// its slope −1/2; velocity random walk 5 µg/√Hz likewise on the accelerometer's.
#[test]
fn random_walks_have_their_allan_value_and_slope() {
    let (fs, duration) = (10.0, 20_000.0);
    let (g, a) = noise(
        fs,
        duration,
        "angle_random_walk_deg_rt_h = 0.002",
        "velocity_random_walk_ug_rt_hz = 5.0",
    );
    let dt = 1.0 / fs;
    for (y, n, what) in [(&g, 0.002 * DEG / 60.0, "ARW"), (&a, 5.0 * MICRO_G, "VRW")] {
        let points = allan::at_factors(y, dt, &[1, 10, 100]);
        for p in &points {
            let expected = n / p.tau.sqrt();
            let bound = Z * rel(edf(Noise::WhiteRate, y.len(), p.factor));
            assert!(
                (p.deviation / expected - 1.0).abs() < bound,
                "{what} at τ = {} s: {} vs {} (bound {bound})",
                p.tau,
                p.deviation,
                expected
            );
        }
        // Slope between τ = 0.1 s and 10 s; each end's relative error enters the log ratio.
        let slope = allan::slope(&points[0], &points[2]);
        let bound = Z
            * (rel(edf(Noise::WhiteRate, y.len(), 1)) + rel(edf(Noise::WhiteRate, y.len(), 100)))
            / 100f64.ln();
        assert!(
            (slope + 0.5).abs() < bound,
            "{what} slope {slope} (bound {bound})"
        );
    }
}

/// Bias instability 0.003 °/h (gyro) and 7 µg (accelerometer): the Allan deviation stays within
/// 10% of the floor over τ = 3…300 s (the record, 10⁶ s at 1 Hz, leaves a relative standard
/// error of ≤ 1% there, so 10% is both the specified tolerance and ≫ Z standard errors).
#[test]
fn bias_instability_shows_its_floor() {
    let (g, a) = noise(
        1.0,
        1_000_000.0,
        "bias_instability_deg_h = 0.003",
        "bias_instability_ug = 7.0",
    );
    for (y, floor, what) in [
        (&g, 0.003 * DEG_PER_HOUR, "gyro"),
        (&a, 7.0 * MICRO_G, "accel"),
    ] {
        for p in allan::at_factors(y, 1.0, &[3, 10, 30, 100, 300]) {
            let bound = Z * rel(edf(Noise::FlickerRate, y.len(), p.factor));
            assert!(bound < 0.1);
            assert!(
                (p.deviation / floor - 1.0).abs() < 0.1,
                "{what} at τ = {} s: {} vs floor {floor}",
                p.tau,
                p.deviation
            );
        }
    }
}

/// Rate random walk 0.01 °/h/√h: Allan deviation K·√(τ/3), slope +1/2 at long τ.
#[test]
fn rate_random_walk_rises_as_root_tau() {
    let (g, _) = noise(1.0, 400_000.0, "rate_random_walk_deg_h_rt_h = 0.01", "");
    let k = 0.01 * DEG_PER_HOUR / 60.0;
    let points = allan::at_factors(&g, 1.0, &[100, 10_000]);
    for p in &points {
        let expected = k * (p.tau / 3.0).sqrt();
        let bound = Z * rel(edf(Noise::RandomWalkRate, g.len(), p.factor));
        assert!(
            (p.deviation / expected - 1.0).abs() < bound,
            "τ = {} s: {} vs {} (bound {bound})",
            p.tau,
            p.deviation,
            expected
        );
    }
    let slope = allan::slope(&points[0], &points[1]);
    let bound = Z
        * (rel(edf(Noise::RandomWalkRate, g.len(), 100))
            + rel(edf(Noise::RandomWalkRate, g.len(), 10_000)))
        / 100f64.ln();
    assert!((slope - 0.5).abs() < bound, "slope {slope} (bound {bound})");
}

/// Gauss–Markov drift σ = 0.02 °/h, τ = 50 s: variance σ², autocorrelation σ²/e at lag τ. Over
/// M = 10⁶ samples (dt = 1 s) of a process with correlation time τ_c, Bartlett's formula gives
/// the sample variance a standard error of σ²·√(2·Σρ²/M) with Σρ² = (1 + φ²)/(1 − φ²) ≈ τ_c, i.e.
/// √(2τ_c/M) = 1% of σ²; the lag-τ_c covariance's is larger by ≈ √(1 + e⁻²). Z× that is 5.3%.
#[test]
fn gauss_markov_correlates_at_its_time() {
    let (g, _) = noise(
        1.0,
        1_000_000.0,
        "markov_sigma_deg_h = 0.02\nmarkov_tau_s = 50.0",
        "",
    );
    let sigma = 0.02 * DEG_PER_HOUR;
    let m = g.len() as f64;
    let mean = g.iter().sum::<f64>() / m;
    let var = g.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / m;
    let lag = 50;
    let cov = g
        .windows(lag + 1)
        .map(|w| (w[0] - mean) * (w[lag] - mean))
        .sum::<f64>()
        / (m - lag as f64);
    let se = Z * (2.0 * 50.0 / m).sqrt() * (1.0 + (-2.0f64).exp()).sqrt();
    assert!(
        (var / (sigma * sigma) - 1.0).abs() < se,
        "variance {}",
        var / (sigma * sigma)
    );
    let expected = (-1.0f64).exp();
    assert!(
        (cov / (sigma * sigma) - expected).abs() < se,
        "autocorrelation {} vs {expected}",
        cov / (sigma * sigma)
    );
}
