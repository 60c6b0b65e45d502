//! The calibration's estimator on noise-free campaigns whose every error the model holds
//! exactly: each observable parameter recovered against the simulator's own truth (the
//! installed axes, the scale factor, the drift), and each unobservable one refused by name.

use std::path::Path;

use northfinder_core::units::{ARCMIN, ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::campaign::simulate_fit;
use northfinder_sim::scenario::PositionSpec;
use northfinder_sim::simulate::Simulator;
use northfinder_sim::Scenario;
use northfinder_solve::calibration::fit::{Fit, Headings};
use northfinder_solve::calibration::Calibration;
use northfinder_solve::Method;

/// The navigation-grade instrument with only the errors the model holds exactly: installation
/// (skew, tilt out of the plane, azimuth offset), scale factors, constant drift and bias; rate
/// output, no noise, no quantization, an exact encoder, a still base.
fn exact() -> Scenario {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/navigation-grade.toml");
    let sets = [
        "gyro.output=\"rate\"",
        "gyro.pulse_arcsec=0.0",
        "gyro.angle_random_walk_deg_rt_h=0.0",
        "gyro.bias_instability_deg_h=0.0",
        "gyro.lock_in_deg_s=0.0",
        "gyro.scale_factor_asymmetry_ppm=0.0",
        "gyro.azimuth_offset_error_arcsec=15.0",
        "accelerometer.velocity_random_walk_ug_rt_hz=0.0",
        "accelerometer.bias_instability_ug=0.0",
        "accelerometer.lsb_ug=0.0",
        "accelerometer.radius_mm=0.0",
        "accelerometer.azimuth_offset_error_arcsec=20.0",
        "platform.ripple_random=0.0",
        "platform.ripple_1x=0.0",
        "platform.ripple_2x=0.0",
        "encoder.bits=0",
        "encoder.noise_arcsec=0.0",
        "encoder.eccentricity_arcsec=0.0",
        "sampling.jitter_s=0.0",
        "sampling.duration_s=72.0",
        "base.motion=[]",
    ];
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    Scenario::read_path_with(&path, &sets).unwrap()
}

/// 8 headings 45° apart × both directions × `rates`, the tilt alternating between two.
fn campaign(sc: &mut Scenario, rates: &[f64], directions: &[f64], headings: usize) {
    let mut positions = Vec::new();
    for &rate in rates {
        for &sign in directions {
            for k in 0..headings {
                let tilted = k % 2 == 1;
                positions.push(PositionSpec {
                    heading_deg: Some(17.0 + 360.0 / headings as f64 * k as f64),
                    pitch_deg: Some(if tilted { -6.0 } else { 0.8 }),
                    roll_deg: Some(if tilted { 4.5 } else { -1.2 }),
                    rate_deg_s: Some(sign * rate),
                    duration_s: Some(360.0 / rate),
                });
            }
        }
    }
    sc.campaign.position = positions;
}

fn fitted(sc: &Scenario, headings: Headings) -> Fit {
    let mut fits = simulate_fit(sc, 1, &[Method::Optimal], headings).unwrap();
    fits.remove(0).1
}

/// |estimate − truth| ≤ 1e-9 of the quantity's own size `scale` (a gain's is 1, for it is
/// estimated as `1 + gain`; an angle's its own); "" or the failure.
fn close(fit: &Fit, name: &str, truth: f64, scale: f64) -> String {
    let Some(e) = fit.get(name) else {
        return format!("{name} not estimated: {:?}\n", fit.refused);
    };
    let tol = 1e-9 * truth.abs().max(scale);
    if (e.value - truth).abs() <= tol {
        return String::new();
    }
    format!(
        "{name}: {} against the truth {truth} (tolerance {tol})\n",
        e.value
    )
}

#[test]
fn a_full_campaign_recovers_every_parameter_exactly() {
    let mut sc = exact();
    campaign(&mut sc, &[5.0, 10.0], &[1.0, -1.0], 8);
    let fit = fitted(&sc, Headings::Absolute);
    let sim = Simulator::new(&sc);
    let (truth, nominal) = (sim.true_axes(), sim.truth().geometry);
    let k = sc.gyro.scale_factor_ppm * 1e-6;
    let (b, b0) = (truth.gyro.skew, nominal.gyro.skew);
    let mut failed = String::new();
    // The drift is the gyro's mean less the spin's cos β·ω, at 1e-9 of which it is read; the
    // bias likewise the accelerometer's mean less g·cos β.
    let spin = b0.cos() * 5.0 * DEG;
    failed += &close(
        &fit,
        "gyro.azimuth_offset",
        truth.gyro.azimuth_offset - nominal.gyro.azimuth_offset,
        ARCSEC,
    );
    failed += &close(&fit, "gyro.gain", (1.0 + k) * b.sin() / b0.sin() - 1.0, 1.0);
    failed += &close(
        &fit,
        "gyro.spin.linear",
        (1.0 + k) * b.cos() - b0.cos(),
        1.0,
    );
    failed += &close(&fit, "gyro.skew_error", b - b0, b0);
    failed += &close(&fit, "gyro.scale_factor", k, 1.0);
    failed += &close(
        &fit,
        "gyro.drift",
        sc.gyro.constant_drift_deg_h * DEG_PER_HOUR,
        spin,
    );
    let ka = sc.accelerometer.scale_factor_ppm * 1e-6;
    let (ba, ba0) = (truth.accel.skew, nominal.accel.skew);
    failed += &close(
        &fit,
        "accel.azimuth_offset",
        truth.accel.azimuth_offset - nominal.accel.azimuth_offset,
        ARCSEC,
    );
    failed += &close(
        &fit,
        "accel.gain",
        (1.0 + ka) * ba.sin() / ba0.sin() - 1.0,
        1.0,
    );
    failed += &close(
        &fit,
        "accel.mean_scale",
        (1.0 + ka) * ba.cos() / ba0.cos() - 1.0,
        1.0,
    );
    failed += &close(&fit, "accel.skew_error", ba - ba0, ba0);
    failed += &close(
        &fit,
        "accel.bias",
        sc.accelerometer.constant_bias_ug * MICRO_G,
        9.8 * ba0.cos(),
    );
    assert!(failed.is_empty(), "{failed}");
}

/// Whether `name` was refused, and the reason names what would fix it.
fn refused(fit: &Fit, name: &str, fix: &str) -> bool {
    fit.refused
        .iter()
        .any(|r| r.name == name && r.why.contains(fix))
        && fit.get(name).is_none()
}

#[test]
fn one_heading_cannot_split_the_offset_from_the_platforms_term() {
    let mut sc = exact();
    campaign(&mut sc, &[5.0], &[1.0, -1.0], 1);
    let fit = fitted(&sc, Headings::Absolute);
    assert!(
        refused(&fit, "gyro.azimuth_offset", "other headings"),
        "{:?}",
        fit.refused
    );
    assert!(refused(&fit, "gyro.once", "other headings"));
}

#[test]
fn one_direction_cannot_split_the_spin_from_the_drift() {
    let mut sc = exact();
    campaign(&mut sc, &[5.0, 10.0], &[1.0], 8);
    let fit = fitted(&sc, Headings::Absolute);
    for name in [
        "gyro.spin.linear",
        "gyro.spin.inverse",
        "gyro.spin.absolute",
    ] {
        assert!(
            refused(&fit, name, "the other way"),
            "{name}: {:?}",
            fit.refused
        );
    }
    assert!(fit.get("gyro.skew_error").is_none() && fit.get("gyro.scale_factor").is_none());
    // The heading's parameters stand.
    assert!(fit.get("gyro.azimuth_offset").is_some());
}

#[test]
fn one_rate_cannot_split_the_lock_in_from_the_scale() {
    let mut sc = exact();
    campaign(&mut sc, &[5.0], &[1.0, -1.0], 8);
    let fit = fitted(&sc, Headings::Absolute);
    for name in [
        "gyro.spin.inverse",
        "gyro.spin.absolute",
        "gyro.skew_error",
        "gyro.scale_factor",
    ] {
        assert!(
            refused(&fit, name, "second rate"),
            "{name}: {:?}",
            fit.refused
        );
    }
    assert!(!fit.spin_separated);
    // ℓ stands, with v folded in: exact here, where there is no lock-in.
    let sim = Simulator::new(&sc);
    let (b, b0) = (sim.true_axes().gyro.skew, sim.truth().geometry.gyro.skew);
    let k = sc.gyro.scale_factor_ppm * 1e-6;
    assert_eq!(
        close(
            &fit,
            "gyro.spin.linear",
            (1.0 + k) * b.cos() - b0.cos(),
            1.0
        ),
        ""
    );
}

#[test]
fn relative_headings_cannot_fix_the_azimuth_offset() {
    let mut sc = exact();
    campaign(&mut sc, &[5.0], &[1.0, -1.0], 8);
    let fit = fitted(&sc, Headings::Relative);
    assert!(
        refused(&fit, "gyro.azimuth_offset", "known true heading"),
        "{:?}",
        fit.refused
    );
    assert!(fit.get("gyro.gain").is_some() && fit.get("gyro.once.forward.in_phase").is_some());
    assert_eq!(fit.correction.gyro_gain.im, 0.0);
}

#[test]
fn level_positions_cannot_fix_the_accelerometer() {
    let mut sc = exact();
    campaign(&mut sc, &[5.0], &[1.0, -1.0], 4);
    for p in &mut sc.campaign.position {
        (p.pitch_deg, p.roll_deg) = (Some(0.0), Some(0.0));
    }
    let fit = fitted(&sc, Headings::Absolute);
    assert!(
        refused(&fit, "accel.azimuth_offset", "tilted position"),
        "{:?}",
        fit.refused
    );
    assert!(refused(&fit, "accel.gain", "tilted position"));
    assert!(refused(&fit, "accel.mean_scale", "tilt"));
    assert_eq!(fit.correction.accel_gain.re, 1.0);
}

#[test]
fn the_lock_in_is_read_from_two_rates() {
    let mut sc = exact();
    sc.gyro.lock_in_deg_s = 0.07;
    campaign(&mut sc, &[5.0, 10.0], &[1.0, -1.0], 8);
    let fit = fitted(&sc, Headings::Absolute);
    let e = fit.get("gyro.lock_in_squared").expect("estimated");
    let truth = (0.07 * DEG).powi(2);
    // The beat law's next term, −Ω_L⁴/(8x³), is odd in ω like the two fitted: it reaches Ω_L²
    // as (Ω_L/(2x))² of it at the lower rate's x = cos β·ω, 1.5e-4 here; 4× that is allowed.
    let x = sc.gyro.skew_deg.to_radians().cos() * 5.0 * DEG;
    let tol = 4.0 * (0.07 * DEG / (2.0 * x)).powi(2) * truth;
    assert!(
        (e.value - truth).abs() <= tol,
        "{} against {truth}",
        e.value
    );
}

/// The azimuth error of a noise-free record of `sc` solved by `method`, arcmin.
fn azimuth_error(sc: &Scenario, method: Method, calibration: Option<Calibration>) -> f64 {
    let sim = Simulator::new(sc).with_calibration(calibration);
    let solution = sim
        .solve(method, northfinder_sim::simulate::rng(9, 0))
        .unwrap();
    let e = solution.attitude.azimuth - sim.truth().attitude.azimuth;
    let e = (e + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI;
    e / ARCMIN
}

/// The design note's opposite headings: Z(ψ) + Z(ψ + π) = 2C leaves the platform's own
/// once-per-revolution term (the 1× ripple, the encoder's eccentricity through the spin's
/// removal), which then comes off a record at any other heading. Noise-free, the bias each
/// method carries (minutes of arc) falls to what the model leaves out: the ripple's angle
/// beating with the Earth's signal, 10⁻⁶ of it (here below 0.001′).
#[test]
fn two_opposite_headings_take_the_platforms_term_off_every_heading() {
    let mut sc = exact();
    sc.platform.ripple_1x = 1e-6;
    sc.platform.ripple_2x = 1e-6;
    sc.encoder.eccentricity_arcsec = 1.0;
    sc.sampling.duration_s = 144.0;
    sc.campaign.position = [40.0, 220.0]
        .iter()
        .map(|&h| PositionSpec {
            heading_deg: Some(h),
            ..Default::default()
        })
        .collect();
    let methods = [Method::Paper, Method::Sine, Method::Optimal];
    let fits = simulate_fit(&sc, 1, &methods, Headings::Absolute).unwrap();
    let sim = Simulator::new(&sc);
    let setup = sim.setup().unwrap();
    let problem = setup.config(Method::Optimal).unwrap().problem;
    let calibration = northfinder_solve::calibration::fit::calibration(&problem, &fits);
    for heading in [0.0, 135.0, 301.0] {
        let mut at = sc.clone();
        at.campaign = Default::default();
        at.vehicle.azimuth_deg = heading;
        for method in methods {
            let before = azimuth_error(&at, method, None);
            let after = azimuth_error(&at, method, Some(calibration));
            println!("{heading}° {}: {before:.4}′ → {after:.6}′", method.name());
            assert!(
                after.abs() < 1e-3,
                "{heading}° {}: {before}′ → {after}′",
                method.name()
            );
        }
    }
}
