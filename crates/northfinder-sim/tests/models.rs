//! The error models against their definitions: each one switched on alone, on a noise-free
//! record, and compared with what a hand derivation says it must do to the readings or to the
//! solution. (The noise processes' Allan deviations are tested in `processes.rs`.)

use std::f64::consts::TAU;

use northfinder_core::angle::wrap_pi;
use northfinder_core::finder::Config;
use northfinder_core::frame::{Body, Vector};
use northfinder_core::model::Inputs;
use northfinder_core::steady::Steady;
use northfinder_core::units::{ARCMIN, ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_core::{Attitude, NorthFinder, Sample, Solution};
use northfinder_sim::instrument::base::{Axis, Base, Sway};
use northfinder_sim::instrument::rlg::{beat, Counter, Rlg};
use northfinder_sim::scenario::{Scenario, Truth};
use northfinder_sim::simulate::{installed, Simulator};
use northfinder_solve::Method;

mod common;

/// 45° N, level-ish, one revolution at 5 °/s, 100 Hz, no noise: the base every test perturbs.
const BASE: &str = "[site]\nlatitude_deg = 45.0\nheight_m = 0.0\n\
    [vehicle]\nazimuth_deg = 30.0\npitch_deg = 1.0\nroll_deg = -0.5\n\
    [platform]\nrate_deg_s = 5.0\n\
    [sampling]\nrate_hz = 100.0\nduration_s = 73.0\n\
    [gyro]\nconstant_drift_deg_h = 0.01\n\
    [accelerometer]\nconstant_bias_ug = 100.0\n";

fn scenario(set: &[&str]) -> Scenario {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    Scenario::from_toml_with(BASE, "models", &set).unwrap_or_else(|e| panic!("{e}"))
}

fn simulate(sc: &Scenario) -> (Simulator, Vec<Sample>) {
    let sim = Simulator::new(sc);
    let record = sim.record(7);
    let samples = record.samples(0, 0).collect();
    (sim, samples)
}

fn solve(sc: &Scenario) -> (Truth, Solution) {
    let (sim, samples) = simulate(sc);
    let truth = *sim.truth();
    let s = common::solve(Method::Sine, &truth, samples, sim.output())
        .unwrap_or_else(|e| panic!("{e}"));
    (truth, s)
}

fn azimuth_error(truth: &Truth, s: &Solution) -> f64 {
    wrap_pi(s.attitude.azimuth - truth.attitude.azimuth)
}

// --- lock-in -------------------------------------------------------------------------------

/// The beat law on hand values: inside the dead band nothing; outside, a 5-12-13 triangle.
#[test]
fn lock_in_dead_band_and_beat_law() {
    let l = 0.05;
    for w in [0.0, 0.01, -0.03, 0.049_999, -0.05] {
        assert_eq!(beat(w, l), 0.0, "ω = {w} inside the dead band");
    }
    assert!((beat(0.13, l) - 0.12).abs() < 1e-15);
    assert!((beat(-0.13, l) + 0.12).abs() < 1e-15);
    // Far outside, ω_out → ω − Ω_L²/(2ω).
    let w = 2.0;
    assert!((beat(w, l) - (w - l * l / (2.0 * w))).abs() < 1e-6);
    assert_eq!(beat(0.3, 0.0), 0.3);
}

/// A static RLG with a 0.05 °/s lock-in sees the Earth's ≈ 10 °/h (0.003 °/s) and reports 0;
/// on the spinning platform its input is ≈ cos β · 5 °/s ≈ 2.9 °/s, far out of the dead band,
/// and the heading comes back. The beat law's gain change near 2.9 °/s, 1 + Ω_L²/(2ω²)
/// ≈ 1 + 1.5e-4, is common to both lock-in phases; what is left is of order 1.5e-4 rad ≈ 0.5′, so
/// the bound is 2′.
#[test]
fn static_rlg_locks_spinning_rlg_recovers_earth_rate() {
    let sc = scenario(&["gyro.lock_in_deg_s=0.05"]);
    let truth = sc.truth();
    let inputs = Inputs::at(&truth.site, &truth.attitude);
    let rlg = Rlg {
        lock_in: 0.05 * DEG,
        ..Rlg::IDEAL
    };
    for k in 0..360 {
        let alpha = f64::from(k) * DEG;
        let earth = inputs.gyro(&truth.geometry.gyro, alpha, 0.0);
        assert!(earth.abs() > 0.0 || k % 90 == 0);
        assert_eq!(rlg.rate(earth, 0.0), 0.0, "static at α = {k}°");
    }
    let (truth, s) = solve(&sc);
    let err = azimuth_error(&truth, &s);
    assert!(err.abs() < 2.0 * ARCMIN, "heading error {}′", err / ARCMIN);
    assert!(
        (s.earth_rate_ratio - 1.0).abs() < 1e-3,
        "{}",
        s.earth_rate_ratio
    );
}

// --- pulses --------------------------------------------------------------------------------

/// The pulse counter on a hand case: increments of 0.7 pulse report 0, 1, 0, 1, 1, … and their
/// sum is the true angle less its fraction of a pulse.
#[test]
fn counter_carries_the_remainder() {
    let mut c = Counter::default();
    let got: Vec<f64> = (0..6).map(|_| c.count(0.7, 1.0)).collect();
    assert_eq!(got, [0.0, 1.0, 1.0, 0.0, 1.0, 1.0]);
    assert!((c.angle() - 4.2).abs() < 1e-12);
}

/// A counter that starts half a pulse past an edge: increments of ¾ pulse put the running
/// angle plus ½ at 1¼, 2, 2¾, 3½, 4¼, 5, so it reports 1, 1, 0, 1, 1, 1 (by hand).
#[test]
fn counter_starts_at_its_phase() {
    let mut c = Counter::starting_at(0.5);
    let got: Vec<f64> = (0..6).map(|_| c.count(0.75, 1.0)).collect();
    assert_eq!(got, [1.0, 1.0, 0.0, 1.0, 1.0, 1.0]);
}

/// Quantized increments are whole pulses, and their running sum never strays from the running
/// sum of the unquantized ones by a pulse or more (the counter loses no angle).
#[test]
fn pulses_are_whole_and_lose_no_angle() {
    let pulse = 1.6 * ARCSEC;
    let exact = simulate(&scenario(&["gyro.output=\"increments\""])).1;
    let counted = simulate(&scenario(&[
        "gyro.output=\"increments\"",
        "gyro.pulse_arcsec=1.6",
    ]))
    .1;
    let (mut sum_exact, mut sum_counted) = (0.0, 0.0);
    for (e, c) in exact.iter().zip(&counted) {
        let n = c.gyro / pulse;
        assert!((n - n.round()).abs() < 1e-6, "increment {n} pulses");
        sum_exact += e.gyro;
        sum_counted += c.gyro;
        let lag = sum_exact - sum_counted;
        // The counter starts at a random phase φ of a pulse: the lag is within (−φq, (1 − φ)q].
        assert!(lag.abs() < pulse * (1.0 + 1e-9), "lag {lag}");
    }
}

/// Increment output solves like rate output on the same physics (both noise-free): the heading
/// to 1e-6°, tilt to 1e-6°.
#[test]
fn increment_mode_solves_like_rate_mode() {
    for rate in ["5.0", "-7.0"] {
        let r = format!("platform.rate_deg_s={rate}");
        let (t1, s1) = solve(&scenario(&[&r]));
        let (t2, s2) = solve(&scenario(&[&r, "gyro.output=\"increments\""]));
        assert_eq!(t1.attitude, t2.attitude);
        let d = wrap_pi(s1.attitude.azimuth - s2.attitude.azimuth) / DEG;
        assert!(d.abs() < 1e-6, "ω {rate}: heading differs by {d}°");
        assert!(((s1.attitude.pitch - s2.attitude.pitch) / DEG).abs() < 1e-6);
        assert!(((s1.attitude.roll - s2.attitude.roll) / DEG).abs() < 1e-6);
        assert!(azimuth_error(&t1, &s1).abs() / DEG < 1e-6);
    }
}

// --- accelerometer -------------------------------------------------------------------------

/// A proof mass r off the axis reads the centripetal −ω²·r·sin β on top of gravity: a DC term,
/// so the bias estimate moves by exactly that and the tilt not at all.
#[test]
fn centripetal_term_enters_the_bias() {
    let (t0, s0) = solve(&scenario(&[]));
    let (_, s1) = solve(&scenario(&["accelerometer.radius_mm=50"]));
    let w = 5.0 * DEG;
    let expected = -w * w * 0.05 * t0.geometry.accel.skew.sin();
    let shift = s1.accel_bias - s0.accel_bias;
    assert!(
        ((shift - expected) / expected).abs() < 1e-6,
        "bias moved {} µg, expected {} µg",
        shift / MICRO_G,
        expected / MICRO_G
    );
    assert!(((s1.attitude.pitch - s0.attitude.pitch) / DEG).abs() < 1e-9);
    assert!(((s1.attitude.roll - s0.attitude.roll) / DEG).abs() < 1e-9);
}

// --- scale factor, delay -------------------------------------------------------------------

/// A gyro scale-factor error k multiplies everything, the ≈ 10 000 °/h spin term cos β·ω first:
/// the drift estimate moves by k·(cos β·ω + D_earth) with D_earth the Earth rate's mean part,
/// and the heading, a ratio of the lock-in outputs, does not move but for the tilt terms that the
/// solver subtracts unscaled: `cos ψ = (W_y − Ω sin φ·sin θ)/(Ω cos φ·cos θ)` gains
/// `≈ k·tan φ·sin θ`, and likewise for the roll, so the bound is 2·k·tan φ·(|θ| + |γ|).
#[test]
fn gyro_scale_factor_enters_the_drift() {
    let (truth, s0) = solve(&scenario(&[]));
    let (_, s1) = solve(&scenario(&["gyro.scale_factor_ppm=10"]));
    let k = 10e-6;
    let cb = truth.geometry.gyro.skew.cos();
    let w_z = Inputs::at(&truth.site, &truth.attitude).earth_rate.z;
    let expected = k * (cb * 5.0 * DEG + cb * w_z + truth.gyro_drift);
    let shift = s1.gyro_drift - s0.gyro_drift;
    assert!(
        ((shift - expected) / expected).abs() < 1e-4,
        "drift moved {} °/h, expected {} °/h",
        shift / DEG_PER_HOUR,
        expected / DEG_PER_HOUR
    );
    let d = wrap_pi(s1.attitude.azimuth - s0.attitude.azimuth);
    let tilt = truth.attitude.pitch.abs() + truth.attitude.roll.abs();
    let bound = 2.0 * k * truth.site.latitude.tan() * tilt;
    assert!(
        d.abs() < bound,
        "heading moved {}″ (bound {}″)",
        d / ARCSEC,
        bound / ARCSEC
    );
}

/// Asymmetry κ: a positive input sees 1 + κ/2, so for a counter-clockwise spin (the gyro's
/// input always positive) it acts as a scale factor κ/2.
#[test]
fn asymmetry_is_half_a_scale_factor_for_one_sense() {
    let (_, s0) = solve(&scenario(&["gyro.scale_factor_ppm=5"]));
    let (_, s1) = solve(&scenario(&["gyro.scale_factor_asymmetry_ppm=10"]));
    assert!(((s1.gyro_drift - s0.gyro_drift) / s0.gyro_drift).abs() < 1e-9);
}

/// A gyro delayed by d behind the encoder lags its signal by the platform angle ω·d: the heading
/// moves by ω·d, one for one, and the sign follows the spin (level: see the tilt test).
#[test]
fn gyro_delay_shifts_the_heading_by_the_angle_turned() {
    for rate in [5.0f64, -5.0] {
        let r = format!("platform.rate_deg_s={rate}");
        let level = ["vehicle.pitch_deg=0.0", "vehicle.roll_deg=0.0"];
        let (truth, s0) = solve(&scenario(&[&r, level[0], level[1]]));
        let (_, s1) = solve(&scenario(&[&r, level[0], level[1], "gyro.delay_s=0.004"]));
        let shift = wrap_pi(s1.attitude.azimuth - s0.attitude.azimuth);
        let expected = rate.abs() * DEG * 0.004;
        assert!(
            (shift.abs() - expected).abs() < 0.01 * expected,
            "ω {rate}: heading moved {}″, expected ±{}″",
            shift / ARCSEC,
            expected / ARCSEC
        );
        assert!(azimuth_error(&truth, &s0).abs() < 1e-6 * DEG);
    }
}

// --- installation errors -------------------------------------------------------------------

/// The installed axis against its definition: unit length, the tilted vector's components.
#[test]
fn installed_axis_matches_its_construction() {
    let nominal = northfinder_core::SensorAxis {
        skew: 54.7356 * DEG,
        azimuth_offset: 0.3,
    };
    let (db, t) = (20.0 * ARCSEC, 35.0 * ARCSEC);
    let axis = installed(nominal, db, t, 0.0);
    for alpha in [0.0, 1.0, 2.5, 4.0] {
        let phi = alpha + nominal.azimuth_offset;
        let b = nominal.skew + db;
        let u = Vector::<Body>::rfu(-phi.sin() * b.sin(), phi.cos() * b.sin(), b.cos());
        let side = Vector::<Body>::rfu(-phi.cos(), -phi.sin(), 0.0);
        let expected = u * t.cos() + side * t.sin();
        let got = axis.direction(alpha);
        assert!((got - expected).norm() < 1e-15, "α {alpha}");
    }
}

/// A gyro axis tilted by t out of its plane turns its phase by ε = atan2(sin t, cos t·sin β):
/// the solver, which believes the nominal phase, sees the vehicle turned counter-clockwise by ε
/// and reports the azimuth (clockwise) less ε. Exactly so for a level vehicle (for a tilted one
/// the turn is about the body's axis, not the vertical: a further ≈ ε·tan φ·tilt); the bound, 0.5%
/// of ε, leaves room for the skew's second-order change only.
#[test]
fn gyro_tilt_turns_the_heading_by_its_phase() {
    let (truth, s) = solve(&scenario(&[
        "gyro.tilt_error_arcsec=15",
        "vehicle.pitch_deg=0.0",
        "vehicle.roll_deg=0.0",
    ]));
    let t = 15.0 * ARCSEC;
    let eps = t.sin().atan2(t.cos() * truth.geometry.gyro.skew.sin());
    let err = azimuth_error(&truth, &s);
    assert!(
        (err + eps).abs() < 0.005 * eps,
        "heading error {}″, expected −{}″",
        err / ARCSEC,
        eps / ARCSEC
    );
}

// --- platform ------------------------------------------------------------------------------

/// The ripple at the rotation frequency, δα̇ = ω·a·sin(ω t + p), reaches the gyro as
/// cos β·ω·a·sin(α + p) (α = ω t from 0): over whole revolutions it adds cos β·ω·a·sin p to the
/// in-phase part and cos β·ω·a·cos p to the quadrature part, i.e. δW_y = cot β·ω·a·sin p,
/// δW_x = −cot β·ω·a·cos p; the heading ψ = atan2(W_x, W_y) of a level vehicle moves by
/// δψ = (cos ψ·δW_x − sin ψ·δW_y)/(Ω cos φ), and the azimuth A = −ψ by −δψ. Checked at two phases,
/// to 2% (the vehicle's 1° tilt bends the level formula by less).
#[test]
fn ripple_at_rotation_frequency_matches_closed_form() {
    let a = 1e-6;
    for phase in [0.0, 70.0] {
        let (truth, s) = solve(&scenario(&[
            "vehicle.pitch_deg=0.0",
            "vehicle.roll_deg=0.0",
            &format!("platform.ripple_1x={a}"),
            &format!("platform.ripple_1x_phase_deg={phase}"),
        ]));
        let w = 5.0 * DEG;
        let beta = truth.geometry.gyro.skew;
        let p = phase * DEG;
        let (dwy, dwx) = (w * a * p.sin() / beta.tan(), -w * a * p.cos() / beta.tan());
        let psi = -truth.attitude.azimuth;
        let horizontal = truth.site.horizontal_earth_rate();
        let expected = -(psi.cos() * dwx - psi.sin() * dwy) / horizontal;
        // The core's closed form (used by the error analysis) says the same.
        let library = northfinder_core::bound::ripple_azimuth_error(
            a,
            p,
            w,
            truth.attitude.azimuth,
            &truth.site,
            beta,
        );
        assert!((library - expected).abs() < 1e-12 * expected.abs());
        let err = azimuth_error(&truth, &s);
        assert!(
            (err - expected).abs() < 0.02 * expected.abs(),
            "phase {phase}°: heading error {}′, closed form {}′",
            err / ARCMIN,
            expected / ARCMIN
        );
    }
}

/// A spin-up from rest is found from the encoder: the solution starts after the ramp, within
/// the gate's two 2-s windows, and is as exact as a record taken at speed. Without the gate the
/// ramp ruins the heading.
#[test]
fn spin_up_is_detected_from_the_encoder() {
    for (ramp, rate) in [(1.0, 5.0), (8.0, 5.0), (3.0, -6.0)] {
        let sc = scenario(&[
            &format!("platform.spin_up_s={ramp}"),
            &format!("platform.rate_deg_s={rate}"),
            "sampling.duration_s=90.0",
        ]);
        let (truth, s) = solve(&sc);
        let start = s.demodulation.start_time;
        assert!(
            start >= ramp && start <= ramp + 2.0 * Steady::DEFAULT.window + 0.02,
            "ramp {ramp} s: solution starts at {start} s"
        );
        let err = azimuth_error(&truth, &s);
        assert!(
            err.abs() < 1e-6 * DEG,
            "ramp {ramp} s: error {}″",
            err / ARCSEC
        );
        // The same record with the gate switched off keeps the ramp: a large error.
        let (sim, samples) = simulate(&sc);
        let mut config = Config::new(
            sim.truth().site,
            sim.truth().geometry,
            Method::Sine.reference(),
        )
        .unwrap();
        config.steady = Steady::OFF;
        let bad = NorthFinder::run(config, samples).unwrap();
        assert!(
            azimuth_error(&truth, &bad).abs() > 10.0 * ARCMIN,
            "ramp {ramp} s kept: error only {}′",
            azimuth_error(&truth, &bad) / ARCMIN
        );
    }
}

/// A record that ends during its spin-up is refused as unsteady, not solved.
#[test]
fn unfinished_spin_up_is_refused() {
    let sc = scenario(&["platform.spin_up_s=60.0", "sampling.duration_s=61.0"]);
    let (sim, samples) = simulate(&sc);
    let config = Config::new(
        sim.truth().site,
        sim.truth().geometry,
        Method::Paper.reference(),
    )
    .unwrap();
    let err = NorthFinder::run(config, samples).unwrap_err();
    assert!(
        matches!(err, northfinder_core::Error::RateNotSteady { .. }),
        "{err}"
    );
}

// --- base motion ---------------------------------------------------------------------------

/// The body rate of the swaying base against the attitude matrix it comes from: for
/// `C = C_n^b(t)`, `Ċ = −[ω_nb^b ×]·C`, so `ω× ≈ −(C(t+h) − C(t−h))/(2h)·Cᵀ`.
#[test]
fn sway_rate_matches_the_attitude_matrix() {
    let nominal = Attitude {
        azimuth: 1.1,
        pitch: 0.2,
        roll: -0.3,
    };
    let terms = [
        Sway {
            axis: Axis::Yaw,
            amplitude: 0.01,
            frequency: 0.7,
        },
        Sway {
            axis: Axis::Pitch,
            amplitude: 0.02,
            frequency: 1.3,
        },
        Sway {
            axis: Axis::Roll,
            amplitude: 0.015,
            frequency: 0.4,
        },
    ];
    let mut rng = northfinder_sim::simulate::rng(3, 0);
    let base = Base::new(nominal, &terms, &mut rng);
    let h = 1e-5;
    for t in [0.1, 0.77, 2.3] {
        let c = base.state(t).nav_to_body.m;
        let (cp, cm) = (
            base.state(t + h).nav_to_body.m,
            base.state(t - h).nav_to_body.m,
        );
        // W = −Ċ·Cᵀ, skew-symmetric: W[2][1] = ω_x, W[0][2] = ω_y, W[1][0] = ω_z.
        let mut w = [[0.0; 3]; 3];
        for (i, row) in w.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = -(0..3)
                    .map(|k| (cp[i][k] - cm[i][k]) / (2.0 * h) * c[j][k])
                    .sum::<f64>();
            }
        }
        let rate = base.state(t).rate;
        let numeric = [w[2][1], w[0][2], w[1][0]];
        for (n, r) in numeric.iter().zip([rate.x, rate.y, rate.z]) {
            assert!((n - r).abs() < 1e-8, "t {t}: {numeric:?} vs {rate:?}");
        }
    }
}

/// Sway at a frequency well away from the rotation's averages out of a whole-revolution
/// lock-in: 2″ of pitch sway at 0.5 Hz, 1″ of yaw at 0.3 Hz move the heading by far less than
/// the ≈ 9 °/h sway rate would if it were at the rotation frequency (≈ 1 rad): the lock-in's
/// rejection at 0.5 Hz over 73 s is ≈ 1/(2π·0.5·73) ≈ 4e-3, so the bound is 0.01 × 9/8.7 rad ≈ 35′
/// — loose, but it fails if the sway's rate were mis-signed into a DC term.
#[test]
fn base_sway_is_rejected_by_the_lock_in() {
    let mut sc = scenario(&[]);
    sc.base.motion = vec![
        northfinder_sim::scenario::MotionSpec {
            axis: Axis::Pitch,
            amplitude_arcsec: 2.0,
            frequency_hz: 0.5,
        },
        northfinder_sim::scenario::MotionSpec {
            axis: Axis::Yaw,
            amplitude_arcsec: 1.0,
            frequency_hz: 0.3,
        },
    ];
    let (truth, s) = solve(&sc);
    let err = azimuth_error(&truth, &s);
    assert!(err.abs() < 35.0 * ARCMIN, "heading error {}′", err / ARCMIN);
    assert!(err.abs() > 0.0);
}

/// The platform's angle is the integral of its rate (spin-up and ripple, closed forms).
#[test]
fn platform_angle_integrates_its_rate() {
    let sc = scenario(&[
        "platform.spin_up_s=3.0",
        "platform.ripple_1x=1e-3",
        "platform.ripple_2x=2e-3",
        "platform.ripple_random=1e-3",
    ]);
    let sim_platform = northfinder_sim::instrument::platform::Platform {
        start: 0.2,
        rate: 5.0 * DEG,
        spin_up: sc.platform.spin_up_s,
        ripple_1x: northfinder_sim::instrument::platform::Tone {
            relative: 1e-3,
            frequency: 5.0 * DEG,
            phase: 0.3,
        },
        ripple_2x: northfinder_sim::instrument::platform::Tone {
            relative: 2e-3,
            frequency: 10.0 * DEG,
            phase: 1.0,
        },
        random_sigma: 1e-3,
        random_bandwidth: 2.0,
        index: None,
    };
    let spin = sim_platform.spin(&mut northfinder_sim::simulate::rng(1, 0));
    assert!((spin.angle(0.0) - 0.2).abs() < 1e-15);
    assert_eq!(spin.rate(0.0) * 0.0, 0.0);
    // Simpson over [0, 10] s in 10 000 steps against the closed-form angle.
    let n = 10_000;
    let h = 10.0 / n as f64;
    let mut integral = 0.0;
    for i in 0..n {
        let t = i as f64 * h;
        integral += h / 6.0 * (spin.rate(t) + 4.0 * spin.rate(t + h / 2.0) + spin.rate(t + h));
    }
    let closed = spin.angle(10.0) - spin.angle(0.0);
    assert!((integral - closed).abs() < 1e-9, "{integral} vs {closed}");
    // `state` is `angle` and `rate` at once.
    for t in [-1.0, 0.0, 1.5, 3.0, 7.25] {
        let (a, r) = spin.state(t);
        assert!(
            (a - spin.angle(t)).abs() < 1e-14 && (r - spin.rate(t)).abs() < 1e-15,
            "t {t}"
        );
    }
    assert!(closed > 0.0 && closed < TAU);
}

/// An azimuth-offset error δ₀ (the axis sits δ₀ further round than the solver is told) turns
/// the heading one for one, as DESIGN.md §5 says: −δ₀ for a level vehicle.
#[test]
fn azimuth_offset_error_turns_the_heading_one_for_one() {
    let (truth, s) = solve(&scenario(&[
        "gyro.azimuth_offset_error_arcsec=20",
        "vehicle.pitch_deg=0.0",
        "vehicle.roll_deg=0.0",
    ]));
    let err = azimuth_error(&truth, &s);
    assert!(
        (err + 20.0 * ARCSEC).abs() < 1e-3 * ARCSEC,
        "heading error {}″",
        err / ARCSEC
    );
}

// --- the lock-in's response to coloured noise ----------------------------------------------

/// White noise through `spectrum::azimuth_sigma` is Parseval's theorem: the Cramér–Rao bound
/// for the sine reference and π/(2√2) times it for the square wave (the kept harmonics, to the
/// 63rd, hold all but ≈ 0.6% of the square wave's power: Σ_{n>63, odd} 1/n² ≈ 1/126 of π²/8, so
/// the square-wave bound is 0.5%).
#[test]
fn coloured_noise_response_is_parseval_for_white_noise() {
    use northfinder_core::bound::{azimuth_crlb, SQUARE_WAVE_PENALTY};
    use northfinder_core::Reference;
    use northfinder_sim::study::spectrum::{azimuth_sigma, white};
    let sc = scenario(&[]);
    let truth = sc.truth();
    let n = 0.002 * DEG / 60.0;
    let fr = 5.0 / 360.0;
    for revs in [1, 2, 5] {
        let crlb = azimuth_crlb(
            n,
            f64::from(revs) / fr,
            &truth.site,
            truth.geometry.gyro.skew,
        );
        let sine = azimuth_sigma(
            white(n),
            Reference::Sine,
            fr,
            revs,
            truth.attitude.azimuth,
            &truth.site,
            truth.geometry.gyro.skew,
        );
        let square = azimuth_sigma(
            white(n),
            Reference::Square,
            fr,
            revs,
            truth.attitude.azimuth,
            &truth.site,
            truth.geometry.gyro.skew,
        );
        assert!(
            (sine / crlb - 1.0).abs() < 2e-3,
            "{revs} revs: sine {}",
            sine / crlb
        );
        assert!(
            (square / (SQUARE_WAVE_PENALTY * crlb) - 1.0).abs() < 5e-3,
            "{revs} revs: square {}",
            square / crlb
        );
    }
}
