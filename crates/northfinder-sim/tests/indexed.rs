//! The static N-position baseline: exact on noise-free records, at its own bound on white
//! noise, and refusing what a static method cannot do (two positions, an RLG in lock-in).

use northfinder_core::angle::wrap_pi;
use northfinder_core::bound::azimuth_crlb;
use northfinder_core::units::{DEG, DEG_PER_HOUR};
use northfinder_core::Error;
use northfinder_sim::simulate::Simulator;
use northfinder_sim::study::montecarlo::run;
use northfinder_solve::Method;

mod common;
use northfinder_solve::GyroOutput;

use common::{noise_free_paper, paper};

/// Noise-free, 3, 4 and 6 positions, both move directions, all octants: the heading, pitch and
/// roll to 1e-6°, the drifts to 1e-9 relative (at rest the spin term is zero, so the drift is the
/// gyro mean less cos β·W_z exactly).
#[test]
fn noise_free_positions_solve_exactly() {
    for positions in [3, 4, 6] {
        for rate in ["5.0", "-5.0"] {
            for azimuth in [20.0, 110.0, 200.0, 290.0, 359.0] {
                let sc = noise_free_paper(&[
                    &format!("platform.index={{positions={positions},dwell_s=10.0,move_s=2.0}}"),
                    &format!("platform.rate_deg_s={rate}"),
                    &format!("vehicle.azimuth_deg={azimuth}"),
                ]);
                let sim = Simulator::new(&sc);
                let truth = *sim.truth();
                let s = common::solve(
                    Method::Indexed,
                    &truth,
                    sim.record(1).samples(0, 0),
                    GyroOutput::Rate,
                )
                .unwrap_or_else(|e| panic!("{positions} positions: {e}"));
                let err = wrap_pi(s.attitude.azimuth - truth.attitude.azimuth) / DEG;
                assert!(
                    err.abs() < 1e-6,
                    "{positions}, {rate}, A {azimuth}: {err:e}°"
                );
                assert!(((s.attitude.pitch - truth.attitude.pitch) / DEG).abs() < 1e-6);
                assert!(((s.attitude.roll - truth.attitude.roll) / DEG).abs() < 1e-6);
                assert!(((s.gyro_drift - truth.gyro_drift) / truth.gyro_drift).abs() < 1e-9);
                assert!(((s.accel_bias - truth.accel_bias) / truth.accel_bias).abs() < 1e-9);
            }
        }
    }
}

/// Two positions fix only I: refused. An RLG with a 0.05 °/s lock-in reads zero at rest: refused
/// (the spinning one, `models.rs`, recovers the Earth rate). With W = 0 the measured "Earth rate"
/// is what the tilt terms alone leave, tan φ·|tilt| ≈ 0.577·0.044 = 0.025 of the expected.
#[test]
fn what_a_static_method_cannot_do_is_refused() {
    let two = noise_free_paper(&["platform.index={positions=2,dwell_s=10.0,move_s=2.0}"]);
    let sim = Simulator::new(&two);
    let err = common::solve(
        Method::Indexed,
        sim.truth(),
        sim.record(1).samples(0, 0),
        GyroOutput::Rate,
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::TooFewPositions { positions: 2 }),
        "{err}"
    );
    let locked = noise_free_paper(&[
        "platform.index={positions=4,dwell_s=10.0,move_s=2.0}",
        "gyro.lock_in_deg_s=0.05",
    ]);
    let sim = Simulator::new(&locked);
    let err = common::solve(
        Method::Indexed,
        sim.truth(),
        sim.record(1).samples(0, 0),
        GyroOutput::Rate,
    )
    .unwrap_err();
    assert!(
        matches!(err, Error::NoEarthRate { ratio } if ratio < 0.05),
        "{err}"
    );
}

/// White gyro noise: N positions dwelling T_j each fit I and Q from Σ n_j = n samples, so the
/// σ is the Cramér–Rao form with T the time at rest actually used, `√(2/T)·N/(Ω cos φ sin β)`.
/// 400 trials, 4 positions: the σ within 4 SE (1/√798 = 3.5%: 14%) of it; the fraction within
/// twice each trial's σ within 4 binomial SE (1.04%) of 0.954.
#[test]
fn white_noise_meets_its_bound() {
    let sc = paper(&["platform.index={positions=4,dwell_s=15.0,move_s=3.0}"]);
    let out = run(&sc, Method::Indexed, 400, 4).unwrap();
    let used = out.trials[0].solution.demodulation.samples_used as f64 / 100.0;
    let truth = sc.truth();
    let n = 0.05 * DEG_PER_HOUR / 10.0;
    let bound = azimuth_crlb(n, used, &truth.site, truth.geometry.gyro.skew);
    let ratio = out.azimuth.std / bound;
    assert!(
        (ratio - 1.0).abs() < 0.14,
        "σ/bound {ratio} (T used {used} s)"
    );
    let f = out.azimuth_within_2sigma;
    assert!((0.912..=0.996).contains(&f), "within 2σ {f}");
}

/// A triad at rest: its three gyros 120° apart span the horizontal plane, so two positions
/// (0°/180°) suffice — noise-free, exact to 1e-6° in all octants — where one gyro is refused.
#[test]
fn triad_needs_only_two_positions() {
    use northfinder_sim::simulate::rng;
    for azimuth in [30.0, 120.0, 210.0, 300.0] {
        let sc = noise_free_paper(&[
            "platform.index={positions=2,dwell_s=10.0,move_s=2.0}",
            "triad.enabled=true",
            &format!("vehicle.azimuth_deg={azimuth}"),
        ]);
        let sim = Simulator::new(&sc);
        let truth = *sim.truth();
        let s = sim.solve(Method::Indexed, rng(1, 0)).unwrap();
        let err = wrap_pi(s.attitude.azimuth - truth.attitude.azimuth) / DEG;
        assert!(err.abs() < 1e-6, "A {azimuth}: {err:e}°");
    }
}

/// The platform rings after each move (30″, τ = 0.1 s, 5 Hz): the encoder shows the moves, the
/// solver leaves out `indexed::SETTLE` = 1 s after them, by when the ringing's rate has fallen by e⁻¹⁰;
/// noise-free, the heading stays within 0.01′ (kept, the ringing's 1 °/h would cost minutes).
#[test]
fn ringing_after_the_moves_is_left_out() {
    let sc = noise_free_paper(&[
        "platform.index={positions=4,dwell_s=15.0,move_s=3.0,ringing_arcsec=30.0}",
    ]);
    let sim = Simulator::new(&sc);
    let truth = *sim.truth();
    let s = common::solve(
        Method::Indexed,
        &truth,
        sim.record(1).samples(0, 0),
        GyroOutput::Rate,
    )
    .unwrap();
    let err = wrap_pi(s.attitude.azimuth - truth.attitude.azimuth) / DEG * 60.0;
    assert!(err.abs() < 0.01, "ringing: {err}′");
}
