//! Noise-free round trips: simulate → (CSV) → solve, across the whole space of inputs.
//!
//! The simulator computes the sensors' readings with the attitude matrix (`model::Inputs`); the
//! solver inverts the closed-form sinusoids of DESIGN.md §4. A sign error in either shows here
//! as a wrong heading in some octant, hemisphere or spin direction. The hand-derived checks that
//! do not go through the forward model live in the core's tests.

use northfinder_core::units::{DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::scenario::Scenario;
use northfinder_sim::simulate::Simulator;
use northfinder_solve::Method;
use northfinder_solve::Record;

mod common;
use northfinder_solve::GyroOutput;

/// Angles must come back within 1e-6°, drifts within 1e-9 relative, or the f64 floor where it is
/// larger. The gyro reads its drift on top of cos β·α̇ (≈ 10⁶ × a 0.01 °/h drift), and the drift
/// is the difference of two fitted means, the gyro's and the encoder rate's, each a sum over the
/// n samples: their round-off is some ε·√n of the spin term (a random walk of n roundings; four
/// times that is the bound, 8·10⁻⁸ of a 0.01 °/h drift at 5 °/s over 7200 samples). With an
/// *unwrapped* encoder far from zero the record itself sets a further floor: the encoder angles'
/// last bit is ulp(|α|) ≈ |α|·2.2e-16, ≈ 2·ulp(|α|_max)/Θ of the rate over a window of Θ rad
/// (1.5e-9 of a 0.01 °/h drift at 12 °/s and |α| = 20 rad), bounded at four times that.
const ANGLE_TOL_DEG: f64 = 1e-6;
const DRIFT_REL_TOL: f64 = 1e-9;

fn gyro_drift_floor(c: &Case, skew: f64) -> f64 {
    let rate = c.rate.abs() * DEG;
    let spin = skew.cos() * rate;
    let samples = c.revolutions * 360.0 / c.rate.abs() * 100.0;
    let sums = 4.0 * f64::EPSILON * samples.sqrt() * spin;
    if c.wrapped {
        return sums;
    }
    let max_angle = (c.start.abs() + 360.0 * c.revolutions) * DEG;
    let window = c.revolutions.floor() * std::f64::consts::TAU;
    sums + 4.0 * 2.0 * max_angle * f64::EPSILON / window * spin
}

#[derive(Clone, Copy, Debug)]
struct Case {
    azimuth: f64,
    pitch: f64,
    roll: f64,
    latitude: f64,
    rate: f64,
    start: f64,
    /// Revolutions in the record, possibly fractional (the tail must be ignored).
    revolutions: f64,
    wrapped: bool,
}

fn scenario(c: &Case) -> Scenario {
    let rate_hz = 100.0;
    let duration = c.revolutions * 360.0 / c.rate.abs();
    let text = format!(
        "[site]\nlatitude_deg = {}\nheight_m = 120.0\n\
         [vehicle]\nazimuth_deg = {}\npitch_deg = {}\nroll_deg = {}\n\
         [platform]\nrate_deg_s = {}\nstart_deg = {}\n\
         [sampling]\nrate_hz = {rate_hz}\nduration_s = {duration}\n\
         [encoder]\nwrapped = {}\n\
         [gyro]\nconstant_drift_deg_h = 0.01\n\
         [accelerometer]\nconstant_bias_ug = 100.0\n",
        c.latitude, c.azimuth, c.pitch, c.roll, c.rate, c.start, c.wrapped
    );
    Scenario::from_toml(&text, "roundtrip").unwrap()
}

fn check(c: &Case, method: Method, through_csv: bool) {
    let sc = scenario(c);
    let sim = Simulator::new(&sc);
    let mut record = sim.record(0);
    if through_csv {
        let mut bytes = Vec::new();
        record.write(&mut bytes).unwrap();
        record = Record::read(bytes.as_slice(), "roundtrip.csv").unwrap();
    }
    let truth = *sim.truth();
    let s = common::solve(method, &truth, record.samples(0, 0), GyroOutput::Rate)
        .unwrap_or_else(|e| panic!("{c:?}: {e}"));
    let a = &s.attitude;
    let az_err = northfinder_core::angle::wrap_pi(a.azimuth - truth.attitude.azimuth) / DEG;
    assert!(
        az_err.abs() < ANGLE_TOL_DEG,
        "{c:?} {method:?}: azimuth error {az_err:e}°"
    );
    assert!(
        (a.azimuth / DEG) < 360.0 && a.azimuth >= 0.0,
        "azimuth out of [0, 360)"
    );
    let pitch_err = (a.pitch - truth.attitude.pitch) / DEG;
    let roll_err = (a.roll - truth.attitude.roll) / DEG;
    assert!(
        pitch_err.abs() < ANGLE_TOL_DEG,
        "{c:?}: pitch error {pitch_err:e}°"
    );
    assert!(
        roll_err.abs() < ANGLE_TOL_DEG,
        "{c:?}: roll error {roll_err:e}°"
    );
    let gyro_rel = (s.gyro_drift - truth.gyro_drift) / truth.gyro_drift;
    let accel_rel = (s.accel_bias - truth.accel_bias) / truth.accel_bias;
    let gyro_tol =
        DRIFT_REL_TOL.max(gyro_drift_floor(c, truth.geometry.gyro.skew) / truth.gyro_drift);
    assert!(
        gyro_rel.abs() < gyro_tol,
        "{c:?}: gyro drift {} °/h, relative error {gyro_rel:e} (first sample {}, {} used)",
        s.gyro_drift / DEG_PER_HOUR,
        s.demodulation.first_sample,
        s.demodulation.samples_used
    );
    assert!(
        accel_rel.abs() < DRIFT_REL_TOL,
        "{c:?}: accel bias {} µg, relative error {accel_rel:e}",
        s.accel_bias / MICRO_G
    );
    assert_eq!(
        s.demodulation.revolutions,
        (c.revolutions + 1e-9).floor() as u32,
        "{c:?}: whole revolutions"
    );
}

/// Every 5° of azimuth and 359.99°, each with a different latitude, tilt, spin direction, start
/// angle, encoder mode and length, so the sweep covers every octant with every other variation.
#[test]
fn every_five_degrees_of_azimuth() {
    let latitudes = [
        -80.0, -60.0, -42.5, -15.0, 0.0, 10.0, 30.0, 45.0, 65.0, 80.0,
    ];
    let tilts = [
        (0.0, 0.0),
        (10.0, -10.0),
        (-10.0, 10.0),
        (3.7, -2.2),
        (-9.9, -9.9),
        (1.5, -2.0),
        (9.9, 9.9),
    ];
    let lengths = [1.0, 2.0, 3.0, 4.0, 5.0, 1.37, 2.81, 4.5];
    let mut azimuths: Vec<f64> = (0..72).map(|i| 5.0 * i as f64).collect();
    azimuths.push(359.99);
    for (i, &azimuth) in azimuths.iter().enumerate() {
        let (pitch, roll) = tilts[i % tilts.len()];
        let case = Case {
            azimuth,
            pitch,
            roll,
            latitude: latitudes[i % latitudes.len()],
            rate: if i % 2 == 0 { 5.0 } else { -7.5 },
            start: 37.3 * i as f64 - 400.0,
            revolutions: lengths[i % lengths.len()],
            wrapped: i % 3 != 0,
        };
        for method in Method::DYNAMIC {
            check(&case, method, i % 4 == 0);
        }
    }
}

/// The paper's scenario without noise, and through the record CSV.
#[test]
fn paper_scenario_noise_free() {
    let case = Case {
        azimuth: 60.0,
        pitch: 1.5,
        roll: -2.0,
        latitude: 30.0,
        rate: 5.0,
        start: 0.0,
        revolutions: 1.0,
        wrapped: true,
    };
    check(&case, Method::Paper, true);
}

/// 64 random cases anywhere in the supported space (fixed seed).
#[test]
fn random_cases() {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(77);
    for _ in 0..64 {
        let speed: f64 = rng.random_range(2.0..20.0);
        let case = Case {
            azimuth: rng.random_range(0.0..360.0),
            pitch: rng.random_range(-10.0..10.0),
            roll: rng.random_range(-10.0..10.0),
            latitude: rng.random_range(-80.0..80.0),
            rate: if rng.random::<bool>() { speed } else { -speed },
            start: rng.random_range(-720.0..720.0),
            revolutions: rng.random_range(1.0..5.0),
            wrapped: rng.random::<bool>(),
        };
        check(&case, Method::Paper, false);
    }
}
