//! Scenario files: the shipped paper scenario, defaults, and refusals that name the key.

use northfinder_core::sensor::MAGIC_SKEW;
use northfinder_core::units::DEG;
use northfinder_sim::scenario::ScenarioError;
use northfinder_sim::Scenario;

mod common;

use common::scenario_path;

const MINIMAL: &str =
    "[site]\nlatitude_deg = 45.0\n[vehicle]\nazimuth_deg = 10.0\npitch_deg = 0.0\n\
                       roll_deg = 0.0\n[platform]\nrate_deg_s = 5.0\n[sampling]\nrate_hz = 100.0\n\
                       duration_s = 72.0\n";

#[test]
fn paper_scenario_has_design_numbers() {
    let s = Scenario::read_path(&scenario_path("paper")).unwrap();
    // DESIGN.md §6, number for number.
    assert_eq!((s.site.latitude_deg, s.site.height_m), (30.0, 50.0));
    assert_eq!(
        (
            s.vehicle.azimuth_deg,
            s.vehicle.pitch_deg,
            s.vehicle.roll_deg
        ),
        (60.0, 1.5, -2.0)
    );
    assert_eq!((s.platform.rate_deg_s, s.platform.start_deg), (5.0, 0.0));
    assert_eq!((s.sampling.rate_hz, s.sampling.duration_s), (100.0, 72.0));
    assert_eq!(s.samples(), 7200);
    assert_eq!(s.whole_revolutions(), 1);
    assert_eq!(
        (s.gyro.skew_deg, s.accelerometer.skew_deg),
        (54.7356, 54.7356)
    );
    assert_eq!(
        (s.gyro.constant_drift_deg_h, s.gyro.white_noise_deg_h),
        (0.01, 0.05)
    );
    assert_eq!(
        (
            s.accelerometer.constant_bias_ug,
            s.accelerometer.white_noise_ug
        ),
        (100.0, 20.0)
    );
}

#[test]
fn defaults() {
    let s = Scenario::from_toml(MINIMAL, "minimal.toml").unwrap();
    assert_eq!(s.site.height_m, 0.0);
    assert!(s.encoder.wrapped);
    assert!((s.gyro.skew_deg * DEG - MAGIC_SKEW).abs() < 1e-15);
    assert_eq!(s.gyro.white_noise_deg_h, 0.0);
    assert_eq!(s.accelerometer.constant_bias_ug, 0.0);
    // A scenario survives its own TOML.
    assert_eq!(Scenario::from_toml(&s.to_toml(), "again").unwrap(), s);
}

#[test]
fn unknown_key_is_named() {
    let text = MINIMAL.replace("[platform]\n", "[platform]\nrate_dps = 3.0\n");
    let e = Scenario::from_toml(&text, "typo.toml").unwrap_err();
    let msg = e.to_string();
    assert!(matches!(e, ScenarioError::Parse { .. }));
    assert!(
        msg.contains("typo.toml") && msg.contains("rate_dps"),
        "{msg}"
    );
    let text = format!("{MINIMAL}[gyroscope]\nskew_deg = 50.0\n");
    let msg = Scenario::from_toml(&text, "t.toml")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("gyroscope"), "{msg}");
}

#[test]
fn missing_key_is_named() {
    let text = MINIMAL.replace("duration_s = 72.0\n", "");
    let msg = Scenario::from_toml(&text, "m.toml")
        .unwrap_err()
        .to_string();
    assert!(msg.contains("duration_s"), "{msg}");
}

#[test]
fn out_of_range_values_are_named() {
    for (from, to, key) in [
        (
            "latitude_deg = 45.0",
            "latitude_deg = 89.5",
            "site.latitude_deg",
        ),
        (
            "latitude_deg = 45.0",
            "latitude_deg = -95.0",
            "site.latitude_deg",
        ),
        (
            "azimuth_deg = 10.0",
            "azimuth_deg = 360.0",
            "vehicle.azimuth_deg",
        ),
        ("pitch_deg = 0.0", "pitch_deg = 45.0", "vehicle.pitch_deg"),
        ("roll_deg = 0.0", "roll_deg = nan", "vehicle.roll_deg"),
        (
            "rate_deg_s = 5.0",
            "rate_deg_s = 0.0",
            "platform.rate_deg_s",
        ),
        ("rate_hz = 100.0", "rate_hz = -1.0", "sampling.rate_hz"),
        ("rate_hz = 100.0", "rate_hz = 0.1", "sampling.rate_hz"),
        (
            "duration_s = 72.0",
            "duration_s = 0.0",
            "sampling.duration_s",
        ),
    ] {
        let text = MINIMAL.replace(from, to);
        let e = Scenario::from_toml(&text, "r.toml").unwrap_err();
        let msg = e.to_string();
        assert!(
            matches!(e, ScenarioError::OutOfRange { .. }) && msg.contains(key),
            "{to}: {msg}"
        );
    }
    for (table, line, key) in [
        ("[gyro]", "skew_deg = 0.0", "gyro.skew_deg"),
        (
            "[gyro]",
            "white_noise_deg_h = -1.0",
            "gyro.white_noise_deg_h",
        ),
        (
            "[accelerometer]",
            "skew_deg = 91.0",
            "accelerometer.skew_deg",
        ),
        (
            "[accelerometer]",
            "white_noise_ug = -0.1",
            "accelerometer.white_noise_ug",
        ),
    ] {
        let text = format!("{MINIMAL}{table}\n{line}\n");
        let msg = Scenario::from_toml(&text, "r.toml")
            .unwrap_err()
            .to_string();
        assert!(msg.contains(key), "{line}: {msg}");
    }
}

#[test]
fn missing_file_is_named() {
    let msg = Scenario::read_path("no/such/scenario.toml".as_ref())
        .unwrap_err()
        .to_string();
    assert!(msg.contains("no/such/scenario.toml"), "{msg}");
}

/// The error models' keys: each out-of-range value is refused, naming its key.
#[test]
fn error_model_ranges_are_named() {
    for (set, key) in [
        ("platform.spin_up_s=72.0", "platform.spin_up_s"),
        ("platform.ripple_1x=-1e-6", "platform.ripple_1x"),
        ("platform.ripple_random=0.5", "platform.ripple_random"),
        (
            "platform.ripple_bandwidth_hz=0.0",
            "platform.ripple_bandwidth_hz",
        ),
        ("sampling.jitter_s=0.01", "sampling.jitter_s"),
        ("encoder.bits=4", "encoder.bits"),
        // 4096 counts a revolution, 7200 samples: coarser than a sample's turn.
        (
            "encoder.bits=12",
            "finer than the platform's turn between two samples",
        ),
        (
            "encoder.eccentricity_arcsec=-1.0",
            "encoder.eccentricity_arcsec",
        ),
        (
            "gyro.angle_random_walk_deg_rt_h=-0.1",
            "gyro.angle_random_walk_deg_rt_h",
        ),
        ("gyro.markov_tau_s=0.0", "gyro.markov_tau_s"),
        ("gyro.scale_factor_ppm=2e5", "gyro.scale_factor_ppm"),
        ("gyro.tilt_error_arcsec=40000.0", "gyro.tilt_error_arcsec"),
        ("gyro.lock_in_deg_s=20.0", "gyro.lock_in_deg_s"),
        ("gyro.pulse_arcsec=1.0", "gyro.pulse_arcsec"),
        ("gyro.delay_s=0.02", "gyro.delay_s"),
        ("accelerometer.lsb_ug=-1.0", "accelerometer.lsb_ug"),
        ("accelerometer.radius_mm=2000.0", "accelerometer.radius_mm"),
        (
            "base.motion=[{axis=\"pitch\",amplitude_arcsec=1.0,frequency_hz=0.0}]",
            "base.motion.0.frequency_hz",
        ),
    ] {
        let e = Scenario::from_toml_with(MINIMAL, "r.toml", &[set.to_owned()]).unwrap_err();
        let msg = e.to_string();
        assert!(
            matches!(e, ScenarioError::OutOfRange { .. }) && msg.contains(key),
            "{set}: {msg}"
        );
    }
    // A pulse weight is fine once the gyro reports increments.
    let ok = Scenario::from_toml_with(
        MINIMAL,
        "r.toml",
        &[
            "gyro.output=\"increments\"".into(),
            "gyro.pulse_arcsec=1.0".into(),
        ],
    )
    .unwrap();
    assert_eq!(ok.gyro.pulse_arcsec, 1.0);
    // 0.5 °/s · cos 54.7356° at 100 Hz is 10.392″ a sample: 8 pulses of 1.29″ fit, 7.9 of 1.31″
    // do not; beyond 2″ is out of the key's range.
    for (pulse, refused) in [
        ("1.29", None),
        ("1.31", Some("at least 8 pulses")),
        ("2.01", Some("within 0…2″")),
    ] {
        let got = Scenario::from_toml_with(
            MINIMAL,
            "r.toml",
            &[
                "gyro.output=\"increments\"".into(),
                "platform.rate_deg_s=0.5".into(),
                "sampling.duration_s=720".into(),
                format!("gyro.pulse_arcsec={pulse}"),
            ],
        );
        match refused {
            None => assert!(got.is_ok(), "{pulse}: {got:?}"),
            Some(why) => {
                let msg = got.unwrap_err().to_string();
                assert!(
                    msg.contains(why) && msg.contains("gyro.pulse_arcsec"),
                    "{msg}"
                );
            }
        }
    }
}

/// Overrides set a key (adding it if the file leaves it out), and a bad one is named.
#[test]
fn overrides_set_keys_and_name_their_faults() {
    let s = Scenario::from_toml_with(
        MINIMAL,
        "m.toml",
        &[
            "gyro.angle_random_walk_deg_rt_h=0.004".into(),
            "site.latitude_deg = 30".into(),
            "base.motion=[{axis=\"yaw\",amplitude_arcsec=1.0,frequency_hz=0.3}]".into(),
        ],
    )
    .unwrap();
    assert_eq!(s.gyro.angle_random_walk_deg_rt_h, 0.004);
    assert_eq!(s.site.latitude_deg, 30.0);
    assert_eq!(s.base.motion.len(), 1);
    for (set, needle) in [
        ("gyro.no_such_key=1", "no_such_key"),
        ("gyro.output=rate", "not a TOML value"),
        ("latitude", "table.key=value"),
        ("site.latitude_deg=\"north\"", "latitude_deg"),
    ] {
        let msg = Scenario::from_toml_with(MINIMAL, "m.toml", &[set.to_owned()])
            .unwrap_err()
            .to_string();
        assert!(
            msg.contains(needle) && msg.contains("m.toml"),
            "{set}: {msg}"
        );
    }
}

/// An override names a `[[base.motion]]` term's key by the term's index; an index past the end,
/// or none, is refused naming the list.
#[test]
fn overrides_reach_into_list_entries() {
    let nav = scenario_path("navigation-grade");
    let set = |o: &[&str]| {
        Scenario::read_path_with(&nav, &o.iter().map(|o| o.to_string()).collect::<Vec<_>>())
    };
    let s = set(&[
        "base.motion.0.frequency_hz=0.7",
        "base.motion.4.axis=\"yaw\"",
    ])
    .unwrap();
    assert_eq!(s.base.motion[0].frequency_hz, 0.7);
    assert_eq!(
        s.base.motion[4].axis,
        northfinder_sim::instrument::base::Axis::Yaw
    );
    let whole =
        set(&["base.motion.1={axis=\"yaw\",amplitude_arcsec=1.0,frequency_hz=0.1}"]).unwrap();
    assert_eq!(whole.base.motion[1].frequency_hz, 0.1);
    assert_eq!(whole.base.motion.len(), 5);
    for (o, needles) in [
        (
            "base.motion.5.frequency_hz=0.7",
            &["5 entries (0…4)", "`[[base.motion]]`", "no entry 5"][..],
        ),
        (
            "base.motion.frequency_hz=0.7",
            &["`base.motion` is a list", "`base.motion.0.frequency_hz`"][..],
        ),
    ] {
        let e = set(&[o]).unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, ScenarioError::Override { .. }), "{o}: {e:?}");
        assert!(needles.iter().all(|n| msg.contains(n)), "{o}: {msg}");
    }
    // A file without terms has no entry 0.
    let msg = Scenario::from_toml_with(
        MINIMAL,
        "m.toml",
        &["base.motion.0.frequency_hz=1.0".into()],
    )
    .unwrap_err()
    .to_string();
    assert!(
        msg.contains("no entries") && msg.contains("m.toml"),
        "{msg}"
    );
    // A value out of range names the entry.
    let msg = set(&["base.motion.3.amplitude_arcsec=-1.0"])
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("`base.motion.3.amplitude_arcsec` = -1"),
        "{msg}"
    );
}

/// The shipped navigation-grade scenario is valid and has the specified instrument: 5 °/s,
/// 100 Hz, 144 s, 45° N, and every error class switched on.
#[test]
fn navigation_grade_scenario() {
    let s = Scenario::read_path(&scenario_path("navigation-grade")).unwrap();
    assert_eq!(
        (
            s.platform.rate_deg_s,
            s.sampling.rate_hz,
            s.sampling.duration_s,
            s.site.latitude_deg
        ),
        (5.0, 100.0, 144.0, 45.0)
    );
    assert_eq!(s.samples(), 14_400);
    let g = &s.gyro;
    assert!(g.angle_random_walk_deg_rt_h > 0.0 && g.bias_instability_deg_h > 0.0);
    assert!(g.lock_in_deg_s > 0.0 && g.pulse_arcsec > 0.0 && g.scale_factor_ppm != 0.0);
    let a = &s.accelerometer;
    assert!(a.velocity_random_walk_ug_rt_hz > 0.0 && a.bias_instability_ug > 0.0);
    assert!(a.lsb_ug > 0.0 && a.radius_mm > 0.0);
    assert!(s.encoder.bits > 0 && s.encoder.eccentricity_arcsec > 0.0);
    assert!(s.platform.ripple_random > 0.0 && s.platform.ripple_1x > 0.0);
    assert!(!s.base.motion.is_empty());
}

/// The shipped wind scenario is the navigation-grade instrument, the same in every table but the
/// base's: its sway random resonances and its vibration a band, no pure tones.
#[test]
fn navigation_grade_wind_scenario() {
    let wind = Scenario::read_path(&scenario_path("navigation-grade-wind")).unwrap();
    let mut nav = Scenario::read_path(&scenario_path("navigation-grade")).unwrap();
    assert!(wind.base.motion.is_empty());
    assert_eq!((wind.base.sway.len(), wind.base.vibration.len()), (3, 2));
    nav.base = wind.base.clone();
    assert_eq!(nav, wind);
}
