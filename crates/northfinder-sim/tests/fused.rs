//! The fused Monte Carlo against the unfused one: a trial's noise dotted with the traced weights
//! must give the solution that simulating its record and feeding it through the north finder
//! gives, to floating-point round-off, whatever the record's shape.

use northfinder_core::Solution;
use northfinder_sim::simulate::{rng, Simulator};
use northfinder_sim::study::fused::{Plan, Scratch};
use northfinder_sim::Scenario;
use northfinder_solve::Method;

mod common;

use common::paper;

/// |a − b| ≤ tol·(|a| + |b|) + floor, field by field. Round-off in sums of ~10⁴ terms of
/// relative precision 1e-16 stays below 1e-11 relative; the floors are ~1e-9 of each quantity's
/// noise (azimuth σ ≈ 1e-4 rad, bias σ ≈ 2e-6 m/s²), but for the gyro's mean, the mean rate and
/// the drift, the difference of the first two: they carry the spin term cos β·α̇ ≈ 0.05 rad/s,
/// whose last bits (a few ulps, 1e-17 rad/s) the fused and unfused sums round differently, so
/// their floor is 1e-16 rad/s (2·10⁻¹⁵ of the spin term, 3·10⁻⁸ of the drift's σ).
fn assert_close(a: &Solution, b: &Solution, what: &str) {
    let close = |x: f64, y: f64, floor: f64, name: &str| {
        assert!(
            (x - y).abs() <= 1e-10 * (x.abs() + y.abs()) + floor,
            "{what}: {name} fused {x:e} vs unfused {y:e}"
        );
    };
    let (x, y) = (&a.attitude, &b.attitude);
    close(x.azimuth, y.azimuth, 1e-13, "azimuth");
    close(x.pitch, y.pitch, 1e-13, "pitch");
    close(x.roll, y.roll, 1e-13, "roll");
    close(a.gyro_drift, b.gyro_drift, 1e-16, "gyro drift");
    close(a.accel_bias, b.accel_bias, 1e-15, "accel bias");
    close(a.sigma.azimuth, b.sigma.azimuth, 1e-13, "azimuth σ");
    close(a.sigma.pitch, b.sigma.pitch, 1e-13, "pitch σ");
    let (d, e) = (&a.demodulation, &b.demodulation);
    assert_eq!(d.revolutions, e.revolutions, "{what}: revolutions");
    assert_eq!(d.samples_used, e.samples_used, "{what}: samples used");
    assert_eq!(d.first_sample, e.first_sample, "{what}: first sample");
    close(d.gyro.mean, e.gyro.mean, 1e-16, "gyro mean");
    close(d.accel.mean, e.accel.mean, 1e-15, "accel mean");
    close(d.mean_rate, e.mean_rate, 1e-16, "mean rate");
}

/// A record longer than the fused limit is not fused (its plan would hold ~100 bytes a sample):
/// its trials run unfused, streamed in bounded memory.
#[test]
fn records_beyond_the_limit_are_not_fused() {
    use northfinder_sim::study::fused::MAX_SAMPLES;
    let mut scenario = paper(&[]);
    let rate = scenario.sampling.rate_hz;
    scenario.sampling.duration_s = (MAX_SAMPLES + 1) as f64 / rate;
    let sim = Simulator::new(&scenario);
    assert_eq!(sim.len(), MAX_SAMPLES + 1);
    assert!(Plan::new(&sim, Method::Sine).is_none());
}

fn check(scenario: &Scenario, what: &str) {
    let sim = Simulator::new(scenario);
    for method in Method::DYNAMIC {
        let plan = Plan::new(&sim, method).expect("a white-noise scenario is fused");
        let mut scratch = Scratch::default();
        for trial in 0..4 {
            let fused = plan.trial(&mut rng(7, trial), &mut scratch).unwrap();
            let unfused = common::solve(
                method,
                sim.truth(),
                sim.samples(rng(7, trial)),
                sim.output(),
            )
            .unwrap();
            assert_close(
                &fused,
                &unfused,
                &format!("{what}, {}, trial {trial}", method.name()),
            );
        }
    }
}

#[test]
fn paper_scenario() {
    check(&paper(&[]), "paper");
}

/// Five revolutions: the per-revolution scatter gives the σ, and samples straddle boundaries.
#[test]
fn several_revolutions_and_a_partial_one() {
    check(
        &paper(&["sampling.duration_s=390.0", "vehicle.azimuth_deg=301.0"]),
        "5.4 revolutions",
    );
}

/// Clockwise spin from an odd start, in the southern hemisphere, sensors at other phases (a
/// quantized encoder is not fused: where its counts fall moves from trial to trial).
#[test]
fn reversed_spin_south_offset_sensors() {
    check(
        &paper(&[
            "platform.rate_deg_s=-7.0",
            "platform.start_deg=123.4",
            "site.latitude_deg=-41.0",
            "gyro.azimuth_offset_deg=20.0",
            "accelerometer.azimuth_offset_deg=-35.0",
            "sampling.duration_s=110.0",
        ]),
        "reversed",
    );
}

/// A spin-up the steadiness gate cuts off (the run restarts), a wrapped, eccentric encoder,
/// deterministic rate ripple, installation errors, the RLG's scale factor and lock-in, a proof
/// mass off the axis: still white-only, still equal.
#[test]
fn spin_up_wrapped_encoder_ripple() {
    check(
        &paper(&[
            "platform.spin_up_s=6.0",
            "sampling.duration_s=90.0",
            "encoder.wrapped=true",
            "platform.ripple_1x=1e-4",
            "gyro.skew_error_arcsec=5.0",
            "gyro.scale_factor_ppm=5.0",
            "gyro.lock_in_deg_s=0.07",
            "encoder.eccentricity_arcsec=1.0",
            "accelerometer.radius_mm=30.0",
        ]),
        "spin-up",
    );
}

/// A window forced on the scenario (`--window`) is the window of every trial, fused or not:
/// the fused trial gives the unfused one's answer, solved with the simulator's own setup, and
/// both were solved in that window.
#[test]
fn a_forced_window_is_every_trials() {
    use northfinder_core::window::Window;
    for window in [Window::Rectangular, Window::Tapered] {
        let mut scenario = paper(&["sampling.duration_s=144.0"]);
        scenario.window = Some(window);
        let sim = Simulator::new(&scenario);
        let setup = sim.setup().unwrap();
        for method in [Method::Sine, Method::Optimal] {
            let plan = Plan::new(&sim, method).expect("a white-noise scenario is fused");
            let mut scratch = Scratch::default();
            for trial in 0..3 {
                let fused = plan.trial(&mut rng(9, trial), &mut scratch).unwrap();
                let rows = sim.samples(rng(9, trial)).map(northfinder_solve::Row::from);
                let unfused = northfinder_solve::solve_rows(
                    &setup,
                    method,
                    northfinder_solve::Layout::pair(sim.output()),
                    northfinder_solve::Pairing::All,
                    rows,
                )
                .unwrap()
                .solution;
                let what = format!("{window:?}, {}, trial {trial}", method.name());
                assert_eq!(fused.demodulation.window, window, "{what}");
                assert_eq!(unfused.demodulation.window, window, "{what}");
                assert_close(&fused, &unfused, &what);
            }
        }
    }
}

/// What is not white-only is not fused.
#[test]
fn other_randomness_is_not_fused() {
    for o in [
        "platform.ripple_random=1e-5",
        "encoder.noise_arcsec=0.1",
        "sampling.jitter_s=1e-6",
        "gyro.bias_instability_deg_h=0.003",
        "accelerometer.lsb_ug=1.0",
        "gyro.output=\"increments\"",
    ] {
        let sim = Simulator::new(&paper(&[o]));
        assert!(Plan::new(&sim, Method::Paper).is_none(), "{o}");
    }
    let sim = Simulator::new(&paper(&[]));
    assert!(Plan::new(&sim, Method::PaperBandPass).is_none());
}
