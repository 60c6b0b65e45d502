//! The streaming north finder on records synthesised with the test's own closed-form sensor model
//! (tests/common: DESIGN.md §3 written out, own WGS84 gravity), and its typed errors.
//!
//! Expected values are the scenario's truth: the attitude, drift and bias the record was made with.

mod common;

use std::f64::consts::TAU;

use common::*;
use northfinder_core::error::{Quantity, Tilt};
use northfinder_core::steady::Steady;
use northfinder_core::units::DEG_PER_HOUR;
use northfinder_core::{
    Config, Error, Geometry, NorthFinder, Reference, Sample, SensorAxis, Site, Solution,
};

const REFERENCES: [Reference; 2] = [Reference::Square, Reference::Sine];

fn config(run: &Run, reference: Reference) -> Config {
    let site = Site {
        latitude: run.latitude,
        height: run.height,
    };
    let axis = SensorAxis::skewed(run.skew);
    Config::new(
        site,
        Geometry {
            gyro: axis,
            accel: axis,
        },
        reference,
    )
    .map(|mut c| {
        // A deliberate ripple of 0.5 % (tests of the angle weighting) is rightly refused as
        // unsteady by the default gate: switch it off for those runs.
        if run.ripple.is_some() {
            c.steady = Steady::OFF;
        }
        c
    })
    .expect("valid configuration")
}

fn solve(run: &Run, reference: Reference) -> Solution {
    NorthFinder::run(config(run, reference), run.generate())
        .unwrap_or_else(|e| panic!("{run:?} {reference:?}: {e}"))
}

/// The heading for azimuths every 15° over [0°, 360°) and 359.99°, latitudes −80…80°, random
/// pitch/roll in ±10°, spin up to ±5 °/s either way, arbitrary start, wrapped or unwrapped
/// encoder, 1–5 whole revolutions and a trailing part-revolution that must be ignored.
/// Expected: the truth to 1e-6° (azimuth, pitch, roll), `revolutions` = the whole ones.
#[test]
fn heading_all_azimuths_latitudes_and_spins() {
    let mut azimuths: Vec<f64> = (0..24).map(|k| 15.0 * f64::from(k)).collect();
    azimuths.push(359.99);
    let latitudes = [-80.0, -55.0, -30.0, -5.0, 0.0, 20.0, 45.0, 70.0, 80.0];
    let mut rng = Rng::new(20_240_611);
    let mut worst = [0.0f64; 3];
    let mut failures = Vec::new();
    for &az in &azimuths {
        for &lat in &latitudes {
            let speed = if rng.uniform(0.0, 1.0) < 0.4 {
                5.0
            } else {
                rng.uniform(2.0, 5.0)
            };
            let sign = if rng.uniform(0.0, 1.0) < 0.5 {
                -1.0
            } else {
                1.0
            };
            let wrapped = rng.uniform(0.0, 1.0) < 0.5;
            let revs = 1 + (rng.next_u64() % 5) as u32;
            let frac = rng.uniform(0.0, 0.9);
            let mut run = Run {
                latitude: lat * DEG,
                height: rng.uniform(-50.0, 3000.0),
                truth: Truth::deg(az, rng.uniform(-10.0, 10.0), rng.uniform(-10.0, 10.0)),
                rate: sign * speed * DEG,
                start: if wrapped {
                    rng.uniform(0.0, TAU)
                } else {
                    rng.uniform(-100.0, 100.0)
                },
                wrapped,
                ..Run::paper()
            };
            run.samples = samples_for(&run, revs, frac);
            for reference in REFERENCES {
                let sol = solve(&run, reference);
                let e = attitude_errors(&sol, &run.truth);
                let azimuth = sol.attitude.azimuth / DEG;
                for i in 0..3 {
                    worst[i] = worst[i].max(e[i].abs());
                }
                if e.iter().any(|&x| !within(x, 1e-6))
                    || sol.demodulation.revolutions != revs
                    || !(0.0..360.0).contains(&azimuth)
                {
                    failures.push(format!(
                        "A {az} φ {lat} θ {:.3} γ {:.3} ω {:.3}°/s start {:.3} wrapped {wrapped} \
                         revs {revs}+{frac:.2} {reference:?}: azimuth {azimuth} errors {e:?}°, \
                         revolutions {}",
                        run.truth.pitch / DEG,
                        run.truth.roll / DEG,
                        run.rate / DEG,
                        run.start,
                        sol.demodulation.revolutions
                    ));
                }
            }
        }
    }
    println!("worst |error| azimuth/pitch/roll {worst:?}°");
    assert!(
        failures.is_empty(),
        "{} failures (worst |error| azimuth/pitch/roll {worst:?}°):\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The count of samples used: the record's whole revolutions hold per_rev samples each (±1 for the
/// sample whose arc straddles the start or end), whatever the trailing part.
#[test]
fn trailing_part_revolution_is_ignored() {
    for (revs, frac) in [(1, 0.0), (1, 0.5), (2, 0.89), (3, 0.25), (5, 0.7)] {
        let mut run = Run {
            rate: -4.7 * DEG,
            start: 2.2,
            ..Run::paper()
        };
        run.samples = samples_for(&run, revs, frac);
        for reference in REFERENCES {
            let sol = solve(&run, reference);
            let d = &sol.demodulation;
            assert_eq!(d.revolutions, revs, "{revs}+{frac} {reference:?}");
            let expected = f64::from(revs) * run.samples_per_rev();
            assert!(
                (d.samples_used as f64 - expected).abs() <= 1.5,
                "{revs}+{frac} {reference:?}: {} samples used, {expected:.1} expected",
                d.samples_used
            );
            let e = attitude_errors(&sol, &run.truth);
            assert!(
                e.iter().all(|x| x.abs() <= 1e-6),
                "{revs}+{frac} {reference:?}: errors {e:?}°"
            );
        }
    }
}

/// Streaming: `push` reports each completed revolution, `estimate` then uses exactly those, and
/// each intermediate estimate is already at the truth (noise-free); `finish` agrees with the last.
#[test]
fn streaming_estimates_after_each_revolution() {
    let mut run = Run {
        latitude: -42.5 * DEG,
        truth: Truth::deg(300.0, -4.0, 3.0),
        rate: -6.0 * DEG,
        start: 200.0 * DEG,
        ..Run::paper()
    };
    run.samples = samples_for(&run, 3, 0.4);
    for reference in REFERENCES {
        let mut finder = NorthFinder::new(config(&run, reference));
        let mut seen = Vec::new();
        for s in run.generate() {
            if let Some(n) = finder.push(s).unwrap() {
                let sol = finder.estimate().unwrap();
                assert_eq!(sol.demodulation.revolutions, n);
                let e = attitude_errors(&sol, &run.truth);
                assert!(e.iter().all(|x| x.abs() <= 1e-6), "rev {n}: {e:?}");
                seen.push(n);
            }
        }
        assert_eq!(finder.revolutions(), 3);
        let last = finder.estimate().unwrap();
        let sol = finder.finish().unwrap();
        assert_eq!(seen, vec![1, 2, 3], "{reference:?}");
        assert_eq!(sol.demodulation.revolutions, 3);
        let d = deg_diff(sol.attitude.azimuth / DEG, last.attitude.azimuth / DEG);
        assert!(d.abs() < 1e-9, "finish vs last estimate: {d}°");
    }
}

/// Gyro constant drift and accelerometer bias (DESIGN.md §4: b_g = D_g − cos β (W_z + α̇),
/// b_a = D_a − g cos β cγ cθ) on uniform sampling. Expected: the values the record was made with,
/// to 1e-9 of their own size.
#[test]
fn drift_and_bias_uniform_sampling() {
    let cases = [
        Run::paper(),
        Run {
            latitude: -42.5 * DEG,
            height: 0.0,
            truth: Truth::deg(300.0, -4.0, 3.0),
            rate: -6.0 * DEG,
            start: 200.0 * DEG,
            samples: 18_000,
            ..Run::paper()
        },
        Run {
            latitude: 65.0 * DEG,
            truth: Truth::deg(137.0, 9.0, -8.0),
            rate: 3.3 * DEG,
            start: 1.0,
            samples: 30_000,
            wrapped: false,
            drift: -0.5 * DEG_H,
            bias: -2500.0 * UG,
            ..Run::paper()
        },
    ];
    let mut failures = Vec::new();
    for run in &cases {
        for reference in REFERENCES {
            let sol = solve(run, reference);
            let eg = (sol.gyro_drift - run.drift) / run.drift;
            let ea = (sol.accel_bias - run.bias) / run.bias;
            if !(within(eg, 1e-9) && within(ea, 1e-9)) {
                failures.push(format!(
                    "φ {:.1} {reference:?}: drift {:.12} °/h (relative error {eg:.2e}), bias \
                     {:.9} µg (relative error {ea:.2e})",
                    run.latitude / DEG,
                    sol.gyro_drift / DEG_H,
                    sol.accel_bias / UG
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Non-uniform angle steps from a platform-rate ripple α̇(t) = ω(1 + 0.005·sin(2·ω t + φ₀)),
/// twice per revolution, the gyro including cos β·α̇(t). The ripple term cos β·α̇ is then a
/// function of α with even harmonics only (the phase wobble is periodic in 2α), so it is
/// orthogonal to the once-per-revolution sine and square references and should not move the
/// answer. Expected: the truth to 1e-4° (the brief's bound); noise-free, far better is achieved.
#[test]
fn rate_ripple_twice_per_revolution() {
    let mut failures = Vec::new();
    for (lat, az, rate, phase) in [(30.0, 60.0, 5.0f64, 0.3), (-42.5, 300.0, -4.0, 2.0)] {
        let rot_hz = rate.abs() / 360.0;
        let mut run = Run {
            latitude: lat * DEG,
            truth: Truth::deg(az, 3.0, -6.0),
            rate: rate * DEG,
            start: 0.4,
            ripple: Some(Ripple {
                relative: 0.005,
                frequency_hz: 2.0 * rot_hz,
                phase,
            }),
            ..Run::paper()
        };
        run.samples = samples_for(&run, 2, 0.3);
        for reference in REFERENCES {
            let sol = solve(&run, reference);
            let e = attitude_errors(&sol, &run.truth);
            if e.iter().any(|&x| !within(x, 1e-4)) || sol.demodulation.revolutions != 2 {
                failures.push(format!("φ {lat} A {az} {reference:?}: errors {e:?}°"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Non-uniform angle steps from jittered sample times (±30% of the interval) at a constant rate.
/// Expected: the truth to 1e-6°, the bias to 1e-9 relative, and the drift to 1e-8 °/h: the drift
/// is the small difference of the gyro's mean and the spin's cos β·α̇ (10⁴ °/h), each fitted over
/// 14 400 point samples, so its round-off is some 10⁻¹⁴ of the spin term (10⁻¹⁰ °/h measured), a
/// million times below any gyro's noise.
#[test]
fn jittered_sample_times() {
    let mut failures = Vec::new();
    for (seed, rate) in [(1u64, 5.0), (2, -3.7)] {
        let mut run = Run {
            rate: rate * DEG,
            start: 5.5,
            jitter: Some((0.3, seed)),
            ..Run::paper()
        };
        run.samples = samples_for(&run, 2, 0.5);
        for reference in REFERENCES {
            let sol = solve(&run, reference);
            let e = attitude_errors(&sol, &run.truth);
            let eg = (sol.gyro_drift - run.drift) / DEG_PER_HOUR;
            let ea = (sol.accel_bias - run.bias) / run.bias;
            if e.iter().any(|&x| !within(x, 1e-6)) || !(within(eg, 1e-8) && within(ea, 1e-9)) {
                failures.push(format!(
                    "seed {seed} {reference:?}: errors {e:?}°, drift off by {eg:.2e} °/h, bias \
                     relative {ea:.2e}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The gyro drift under the same twice-per-revolution rate ripple. The lock-in's mean D_g is an
/// angle average, so its spin part is cos β·⟨α̇⟩_α with ⟨α̇⟩_α = ∫α̇ dα / ∫dα = ∫α̇² dt / ∫α̇ dt
/// = ω(1 + ε²/2); subtracting cos β times the time-mean rate ω instead leaves cos β·ω·ε²/2
/// (0.13 °/h at 5 °/s, ε = 0.005). Expected: the drift the record was made with, to 1e-4 °/h.
#[test]
fn drift_under_rate_ripple() {
    let mut failures = Vec::new();
    for rate in [5.0f64, -4.0] {
        let mut run = Run {
            rate: rate * DEG,
            start: 0.4,
            ripple: Some(Ripple {
                relative: 0.005,
                frequency_hz: 2.0 * rate.abs() / 360.0,
                phase: 0.3,
            }),
            ..Run::paper()
        };
        run.samples = samples_for(&run, 2, 0.3);
        for reference in REFERENCES {
            let sol = solve(&run, reference);
            let err = (sol.gyro_drift - run.drift) / DEG_H;
            if !within(err, 1e-4) {
                failures.push(format!(
                    "ω {rate}°/s {reference:?}: drift {:.6} °/h, truth {:.6} °/h (error {err:.3e} \
                     °/h; cos β·ω·ε²/2 = {:.3e} °/h)",
                    sol.gyro_drift / DEG_H,
                    run.drift / DEG_H,
                    magic_skew().cos() * (rate * DEG).abs() * 0.005f64.powi(2) / 2.0 / DEG_H
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

// ---------------------------------------------------------------------------------------------
// 6. Errors
// ---------------------------------------------------------------------------------------------

fn paper_config() -> Config {
    config(&Run::paper(), Reference::Square)
}

/// A few good samples of the paper scenario, then `bad` as sample 5.
fn push_bad(bad: impl FnOnce(&Sample) -> Sample) -> Error {
    let run = Run::paper();
    let samples = run.generate();
    let mut finder = NorthFinder::new(paper_config());
    for s in &samples[..5] {
        finder.push(*s).expect("good sample");
    }
    finder
        .push(bad(&samples[4]))
        .expect_err("the bad sample is refused")
}

fn assert_names(e: &Error, words: &[&str]) {
    let text = e.to_string().to_lowercase();
    for w in words {
        assert!(text.contains(w), "'{text}' should mention '{w}'");
    }
}

/// DESIGN.md §5: the horizontal Earth rate vanishes at the poles; 89.5° is beyond the limit.
#[test]
fn latitude_near_pole_refused() {
    for lat in [89.5, -89.5, 95.0, f64::NAN] {
        let site = Site {
            latitude: lat * DEG,
            height: 0.0,
        };
        let e = Config::new(site, Geometry::PAPER, Reference::Square).unwrap_err();
        assert!(
            matches!(e, Error::LatitudeOutOfRange { .. }),
            "{lat}: {e:?}"
        );
        assert_names(&e, &["latitude"]);
    }
}

/// 0.8 of a revolution cannot be demodulated.
#[test]
fn too_few_revolutions() {
    let mut run = Run::paper();
    run.samples = 5760;
    let e = NorthFinder::run(paper_config(), run.generate()).unwrap_err();
    match e {
        Error::TooFewRevolutions { revolutions, .. } => {
            assert!((revolutions - 0.8).abs() < 0.01, "{revolutions}")
        }
        _ => panic!("{e:?}"),
    }
    assert_names(&e, &["revolution"]);
    // The streaming estimate before the first revolution, too.
    let mut finder = NorthFinder::new(paper_config());
    for s in run.generate().into_iter().take(100) {
        finder.push(s).unwrap();
    }
    assert!(matches!(
        finder.estimate(),
        Err(Error::TooFewRevolutions { .. })
    ));
}

#[test]
fn non_finite_values() {
    type Spoil = fn(&mut Sample);
    // Each quantity NaN and infinite: a later time or a forward step alone must not let one
    // through the row checks' one-branch path.
    let cases: [(Spoil, Quantity, &str); 8] = [
        (|s| s.time = f64::NAN, Quantity::Time, "time"),
        (|s| s.time = f64::INFINITY, Quantity::Time, "time"),
        (|s| s.encoder = f64::INFINITY, Quantity::Encoder, "encoder"),
        (|s| s.encoder = f64::NAN, Quantity::Encoder, "encoder"),
        (|s| s.gyro = f64::NAN, Quantity::Gyro, "gyro"),
        (|s| s.gyro = f64::INFINITY, Quantity::Gyro, "gyro"),
        (|s| s.accel = f64::NEG_INFINITY, Quantity::Accel, "accel"),
        (|s| s.accel = f64::NAN, Quantity::Accel, "accel"),
    ];
    for (spoil, quantity, word) in cases {
        let e = push_bad(|last| {
            let mut s = Run::paper().sample(last.time + 0.01);
            spoil(&mut s);
            s
        });
        assert_eq!(e, Error::NonFinite { index: 5, quantity });
        assert_names(&e, &[word, "finite"]);
    }
}

#[test]
fn time_not_increasing() {
    for dt in [0.0, -0.01] {
        let e = push_bad(|last| Sample {
            time: last.time + dt,
            ..Run::paper().sample(last.time + 0.01)
        });
        assert_eq!(e, Error::TimeNotIncreasing { index: 5 });
        assert_names(&e, &["time"]);
    }
}

/// A noisy encoder steps back now and then: a step back that stays within 2° of the furthest the
/// encoder has turned is its noise, and the sample is taken; a turn back by more is a platform
/// that reverses, refused at the sample that shows it.
#[test]
fn encoder_reversed() {
    let samples = Run::paper().generate();
    let mut finder = NorthFinder::new(paper_config());
    for s in &samples[..40] {
        finder.push(*s).expect("good sample");
    }
    let last = samples[39];
    let back = |by: f64, k: f64| Sample {
        time: last.time + 0.01 * k,
        encoder: last.encoder - by,
        ..last
    };
    finder
        .push(back(0.05 * DEG, 1.0))
        .expect("a noise-sized step back");
    finder
        .push(back(1.9 * DEG, 2.0))
        .expect("within 2° of the furthest");
    let e = finder.push(back(2.1 * DEG, 3.0)).unwrap_err();
    assert_eq!(e, Error::EncoderReversed { index: 42 });
    assert_names(&e, &["turned back", "2°"]);
}

/// A coarse encoder repeats its reading for as many samples as a count takes: that is its
/// resolution, and the samples are taken; one that has not moved for more than 1000 samples is
/// a stopped platform or a stale encoder, refused.
#[test]
fn encoder_stalled() {
    let samples = Run::paper().generate();
    let mut finder = NorthFinder::new(paper_config());
    for s in &samples[..40] {
        finder.push(*s).expect("good sample");
    }
    let last = samples[39];
    for k in 1..=1000 {
        let same = Sample {
            time: last.time + 0.01 * f64::from(k),
            ..last
        };
        finder.push(same).expect("a repeated reading");
    }
    let e = finder
        .push(Sample {
            time: last.time + 10.01,
            ..last
        })
        .unwrap_err();
    assert_eq!(e, Error::EncoderStalled { index: 1040 });
    assert_names(&e, &["has not moved", "1001 samples"]);
}

/// A step of more than 45° between samples, and skews outside (0°, 90°], are refused.
#[test]
fn step_too_large_and_skew_out_of_range() {
    let e = push_bad(|last| Sample {
        time: last.time + 0.01,
        encoder: last.encoder + 50.0 * DEG,
        ..*last
    });
    assert!(
        matches!(e, Error::EncoderStepTooLarge { index: 5, .. }),
        "{e:?}"
    );
    assert_names(&e, &["encoder", "50.000°"]);
    let site = Site {
        latitude: 30.0 * DEG,
        height: 0.0,
    };
    for skew in [0.0, -0.1, 91.0 * DEG, f64::NAN] {
        let axis = SensorAxis::skewed(skew);
        let geometry = Geometry {
            gyro: SensorAxis::PAPER,
            accel: axis,
        };
        let e = Config::new(site, geometry, Reference::Sine).unwrap_err();
        assert!(matches!(e, Error::SkewOutOfRange { .. }), "{skew}: {e:?}");
        assert_names(&e, &["skew"]);
    }
}

/// A record made with a 35° pitch (or roll), beyond the default 30° limit, is refused.
#[test]
fn tilt_beyond_default_limit() {
    for (truth, which, word) in [
        (Truth::deg(60.0, 35.0, 0.0), Tilt::Pitch, "pitch"),
        (Truth::deg(60.0, 2.0, -35.0), Tilt::Roll, "roll"),
    ] {
        let run = Run {
            truth,
            ..Run::paper()
        };
        let e = NorthFinder::run(paper_config(), run.generate()).unwrap_err();
        match e {
            Error::TiltOutOfRange { tilt, sine, .. } => {
                assert_eq!(tilt, which);
                assert!((sine.abs() - (35.0 * DEG).sin()).abs() < 1e-6, "{sine}");
            }
            _ => panic!("{e:?}"),
        }
        assert_names(&e, &[word, "35.000°"]);
    }
}

/// A record of exactly one revolution whose end falls short by a small part of a step (a rate
/// 10⁻⁵ slow: 7200 samples turn 0.072 of a step less than 360°) still holds its revolution — the
/// last arc is stretched to the boundary — and solves exactly: the lock-in integrates over the
/// whole revolution, the stretch only extrapolates the last sample. Short by half a step (the
/// rate 7·10⁻⁵ slow), it does not: the record is refused, not padded.
#[test]
fn record_end_within_a_quarter_step_keeps_its_revolution() {
    for reference in REFERENCES {
        let run = Run {
            rate: 5.0 * DEG * (1.0 - 1e-5),
            ..Run::paper()
        };
        let sol = solve(&run, reference);
        assert_eq!(sol.demodulation.revolutions, 1);
        let [az, pitch, roll] = attitude_errors(&sol, &run.truth);
        assert!(
            az.abs() < 1e-6 && pitch.abs() < 1e-6 && roll.abs() < 1e-6,
            "{reference:?}: errors {az:e}°, {pitch:e}°, {roll:e}°"
        );
        let short = Run {
            rate: 5.0 * DEG * (1.0 - 7e-5),
            ..Run::paper()
        };
        let err = NorthFinder::run(config(&short, reference), short.generate()).unwrap_err();
        assert!(matches!(err, Error::TooFewRevolutions { .. }), "{err}");
    }
}

/// Sums the lock-in's own way, `Normal::add_basis` and `Values::add_reading` sample by sample,
/// from what the finder tells a trace of each sample (its instruments, its regressors' seeds)
/// and the record's readings.
struct Resum<'a> {
    samples: &'a [Sample],
    trend: bool,
    /// The run's first readings, subtracted as the finder does.
    first: Option<(f64, f64)>,
    normal: northfinder_core::lockin::Normal,
    gyro: northfinder_core::lockin::Values,
    accel: northfinder_core::lockin::Values,
    revolutions: usize,
}

impl northfinder_core::trace::Trace for Resum<'_> {
    fn restart(&mut self, _index: usize) {
        self.first = None;
        (self.normal, self.gyro, self.accel) = Default::default();
    }

    fn sample(&mut self, t: &northfinder_core::trace::Traced) {
        let s = self.samples[t.sample];
        let (g0, a0) = *self.first.get_or_insert((s.gyro, s.accel));
        let [c, sn, tau] = t.side;
        let basis = |r| northfinder_core::lockin::Basis {
            x: [1.0, c, sn, tau],
            r,
        };
        self.normal.add_basis(&basis(t.gyro), self.trend);
        self.gyro.add_reading(&basis(t.gyro), s.gyro - g0);
        self.accel.add_reading(&basis(t.accel), s.accel - a0);
    }

    fn revolution(&mut self, index: u32, sums: &northfinder_core::trace::Revolution) {
        let what = format!("revolution {index}, trend {}", self.trend);
        assert_eq!(sums.gyro_normal, self.normal, "{what}: normal matrices");
        assert_eq!(sums.gyro, self.gyro, "{what}: gyro's values");
        assert_eq!(sums.accel, self.accel, "{what}: accelerometer's values");
        (self.normal, self.gyro, self.accel) = Default::default();
        self.revolutions += 1;
    }
}

/// The sine lock-in's sums are taken from the side fit's when a revolution closes, rather than
/// summed a second time: on a noisy, jittered record with a gap, with and without the trend,
/// they are the lock-in's own accumulation to the bit (and the square wave's, summed as before).
#[test]
fn lockin_sums_are_the_lockins_own_to_the_bit() {
    let run = Run {
        samples: 7200 * 3,
        jitter: Some((0.1, 5)),
        ..Run::paper()
    };
    let mut rng = Rng::new(11);
    let samples: Vec<Sample> = run
        .generate()
        .into_iter()
        .enumerate()
        .filter(|(k, _)| !(9000..9040).contains(k))
        .map(|(_, mut s)| {
            s.gyro += 1e-6 * rng.normal();
            s.accel += 1e-4 * rng.normal();
            s
        })
        .collect();
    for reference in REFERENCES {
        for trend in [false, true] {
            let mut config = config(&run, reference);
            config.linear_drift = trend;
            let mut resum = Resum {
                samples: &samples,
                trend,
                first: None,
                normal: Default::default(),
                gyro: Default::default(),
                accel: Default::default(),
                revolutions: 0,
            };
            let mut finder = NorthFinder::new(config);
            for s in &samples {
                finder.push_traced(*s, &mut resum).expect("a good record");
            }
            let closed = finder.close(&mut resum);
            assert_eq!(resum.revolutions, 3, "{reference:?}");
            match (reference, trend, closed.solve()) {
                (Reference::Square, true, Err(Error::DriftModelNeedsSine)) | (_, _, Ok(_)) => {}
                (_, _, other) => panic!("{reference:?}, trend {trend}: {other:?}"),
            }
        }
    }
}
