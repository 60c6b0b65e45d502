//! The Monte Carlo: determinism across thread counts, and the paper scenario's statistics
//! against their closed-form expectations (DESIGN.md §5–6).

use northfinder_core::bound::{azimuth_crlb, SQUARE_WAVE_PENALTY};
use northfinder_core::units::{ARCSEC, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::simulate::Simulator;
use northfinder_sim::study::montecarlo::{run, run_each, Outcome};
use northfinder_solve::Method;

mod common;
use northfinder_solve::GyroOutput;

use common::paper;

fn on_threads(threads: usize, f: impl FnOnce() -> Outcome + Send) -> Outcome {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

/// Everything but the wall time must be bit-identical on 1 and 2 threads.
#[test]
fn identical_for_one_and_two_threads() {
    let sc = paper(&[]);
    let one = on_threads(1, || run(&sc, Method::Paper, 64, 9).unwrap());
    let two = on_threads(2, || run(&sc, Method::Paper, 64, 9).unwrap());
    assert_eq!(one.trials, two.trials);
    for (a, b) in [
        (one.azimuth, two.azimuth),
        (one.pitch, two.pitch),
        (one.roll, two.roll),
        (one.gyro_drift, two.gyro_drift),
        (one.accel_bias, two.accel_bias),
    ] {
        assert_eq!(a, b);
    }
    // A different seed gives different trials.
    let other = run(&sc, Method::Paper, 64, 10).unwrap();
    assert_ne!(one.trials[0].azimuth_error, other.trials[0].azimuth_error);
}

/// Methods run together share each trial's record (or run fused): every outcome is, but for its
/// wall time, the one the method's own run gives, bit for bit; the navigation-grade records are
/// shared (not fused), the paper scenario's fused.
#[test]
fn methods_run_together_give_each_method_own_run() {
    let methods = [Method::Paper, Method::Sine, Method::Optimal];
    for sc in [
        common::scenario("navigation-grade", &["sampling.duration_s=72"]),
        paper(&["sampling.duration_s=72"]),
    ] {
        let together = run_each(&sc, &methods, 6, 4, &|| {});
        assert_eq!(together.len(), methods.len());
        for (&method, together) in methods.iter().zip(together) {
            let (together, alone) = (together.unwrap(), run(&sc, method, 6, 4).unwrap());
            assert_eq!(together.method, method);
            assert_eq!(together.trials, alone.trials, "{method:?}");
            assert_eq!(together.azimuth, alone.azimuth);
            assert_eq!(
                together.azimuth_reported_sigma,
                alone.azimuth_reported_sigma
            );
            assert_eq!(together.tapered, alone.tapered);
        }
    }
}

/// `simulate --seed S` writes the record of trial 0 of seed S. The Monte Carlo fuses the paper
/// scenario's trials (`northfinder_sim::study::fused`), which sums the same readings in another order:
/// equal to round-off (1e-12 rad is 2e-7″; the azimuth's noise is 1e-4 rad).
#[test]
fn simulated_record_is_trial_zero() {
    let sc = paper(&[]);
    let sim = Simulator::new(&sc);
    let record = sim.record(5);
    let solution = common::solve(
        Method::Paper,
        sim.truth(),
        record.samples(0, 0),
        GyroOutput::Rate,
    )
    .unwrap();
    let outcome = run(&sc, Method::Paper, 3, 5).unwrap();
    let fused = outcome.trials[0].solution;
    assert!((fused.attitude.azimuth - solution.attitude.azimuth).abs() < 1e-12);
    assert!((fused.attitude.pitch - solution.attitude.pitch).abs() < 1e-12);
    assert!((fused.gyro_drift - solution.gyro_drift).abs() < 1e-18);
    assert_eq!(
        fused.demodulation.samples_used,
        solution.demodulation.samples_used
    );
}

/// 2000 trials of the paper scenario.
///
/// Bounds, from sampling statistics with n = 2000 (fixed seed; each bound would fail by chance
/// with probability below 1e-4 for a new seed):
/// - a sample σ has relative standard error 1/√(2(n−1)) = 1.58%; the azimuth σ must be within
///   4 of those (6.3%) of its expectation: π/(2√2) × the Cramér–Rao bound for the square wave,
///   the bound itself for the sine reference (the tilt's coupling adds < 0.1%, see below);
/// - the mean within 4 standard errors σ/√n of zero;
/// - the drift estimates' σ within 10% of σ_sample/√7200 (6 standard errors);
/// - pitch and roll σ below 1″ (expected ≈ 0.1″: 20 µg/√3600 ÷ (g sin β) × π/(2√2)).
#[test]
fn paper_scenario_statistics() {
    let sc = paper(&[]);
    let n = 2000;
    let samples = sc.samples() as f64;
    let gyro_sigma_mean = sc.gyro.white_noise_deg_h * DEG_PER_HOUR / samples.sqrt();
    let accel_sigma_mean = sc.accelerometer.white_noise_ug * MICRO_G / samples.sqrt();
    let rel_se = 1.0 / (2.0 * (n as f64 - 1.0)).sqrt();
    for (method, penalty) in [(Method::Paper, SQUARE_WAVE_PENALTY), (Method::Sine, 1.0)] {
        let o = run(&sc, method, n, 2026).unwrap();
        // The bound by hand from DESIGN.md §6: 0.269′.
        let truth = sc.truth();
        let arw = sc.gyro.white_noise_deg_h * DEG_PER_HOUR / sc.sampling.rate_hz.sqrt();
        let crlb = azimuth_crlb(arw, 72.0, &truth.site, truth.geometry.gyro.skew);
        assert!((crlb / northfinder_core::units::ARCMIN - 0.2694).abs() < 5e-4);
        assert_eq!(o.azimuth_crlb, crlb);
        let ratio = o.azimuth.std / (penalty * crlb);
        assert!(
            (ratio - 1.0).abs() < 4.0 * rel_se,
            "{method:?}: azimuth σ / expected = {ratio}"
        );
        let se = o.azimuth.std / (n as f64).sqrt();
        assert!(
            o.azimuth.mean.abs() < 4.0 * se,
            "{method:?}: mean {}",
            o.azimuth.mean
        );
        assert!(o.pitch.std < ARCSEC && o.roll.std < ARCSEC);
        for (sigma, expected, name) in [
            (o.gyro_drift.std, gyro_sigma_mean, "gyro drift"),
            (o.accel_bias.std, accel_sigma_mean, "accel bias"),
        ] {
            assert!(
                (sigma / expected - 1.0).abs() < 0.10,
                "{method:?}: {name} σ {sigma} against {expected}"
            );
        }
        // The paper's claim: ten groups with max |azimuth error| < 1′.
        let ten = run(&sc, method, 10, 2026).unwrap();
        assert!(ten.azimuth.max_abs < northfinder_core::units::ARCMIN);
    }
}
