//! The triad: three gyros and three accelerometers 120° apart, each channel solving the same
//! heading, combined by inverse variance.

use northfinder_core::angle::wrap_pi;
use northfinder_core::units::DEG;
use northfinder_sim::simulate::{rng, Simulator};
use northfinder_sim::study::montecarlo::run;
use northfinder_sim::Scenario;
use northfinder_solve::{solve_rows, Channels, Method, Pairing};

mod common;

/// The paper scenario with the triad on and the overrides `set`.
fn triad_paper(set: &[&str]) -> Scenario {
    let mut all = vec!["triad.enabled=true"];
    all.extend_from_slice(set);
    common::paper(&all)
}

/// Noise-free: every channel, every one of the nine gyro–accelerometer pairings and the combined
/// triad give the truth to 1e-6°, in all octants, both spin directions, for the dynamic methods;
/// channel 1 reads exactly what a single-sensor scenario reads.
#[test]
fn noise_free_channels_and_pairings_agree() {
    for azimuth in [15.0, 100.0, 190.0, 275.0] {
        for rate in ["5.0", "-5.0"] {
            let sc = triad_paper(&[
                "gyro.white_noise_deg_h=0.0",
                "accelerometer.white_noise_ug=0.0",
                &format!("vehicle.azimuth_deg={azimuth}"),
                &format!("platform.rate_deg_s={rate}"),
            ]);
            let sim = Simulator::new(&sc);
            let truth = *sim.truth();
            let readings: Vec<_> = sim.readings(rng(1, 0)).collect();
            let single: Vec<_> = sim.samples(rng(1, 0)).collect();
            for (r, s) in readings.iter().zip(&single) {
                assert_eq!((r.gyro[0], r.accel[0]), (s.gyro, s.accel));
            }
            let (setup, layout) = (sim.setup().unwrap(), sim.layout());
            assert_eq!(layout.channels, Channels::Triad);
            let solve = |method, pairing| {
                solve_rows(&setup, method, layout, pairing, readings.iter().copied())
                    .unwrap()
                    .solution
            };
            for method in Method::DYNAMIC {
                let combined = solve(method, Pairing::All);
                let err = wrap_pi(combined.attitude.azimuth - truth.attitude.azimuth) / DEG;
                assert!(
                    err.abs() < 1e-6,
                    "{method:?} A {azimuth} ω {rate}: {err:e}°"
                );
                for g in 0..3 {
                    for a in 0..3 {
                        let s = solve(method, Pairing::Pair { gyro: g, accel: a });
                        let e = wrap_pi(s.attitude.azimuth - truth.attitude.azimuth) / DEG;
                        assert!(e.abs() < 1e-6, "{method:?} pair ({g}, {a}): {e:e}°");
                    }
                }
            }
        }
    }
}

/// White noise, equal sensors: three channels give √3 less σ. 1000 trials each (same seed for
/// the first channel), the ratio σ_triad/σ_single within 4 SE of 1/√3: each σ has a relative SE of
/// 1/√1998 = 2.2%, their ratio (independent enough) ≈ 3.2%, so ±13%; and each trial's combined σ
/// honest: the within-2σ fraction within 4 binomial SE (2.6%) of 0.954.
#[test]
fn three_channels_give_root_three_less_sigma() {
    let single = common::paper(&[]);
    let one = run(&single, Method::Optimal, 1000, 8).unwrap();
    let three = run(&triad_paper(&[]), Method::Optimal, 1000, 8).unwrap();
    let ratio = three.azimuth.std / one.azimuth.std * 3f64.sqrt();
    assert!((ratio - 1.0).abs() < 0.13, "σ ratio × √3 = {ratio}");
    let f = three.azimuth_within_2sigma;
    assert!((0.928..=0.98).contains(&f), "within 2σ {f}");
}

/// A triad record survives its CSV: written, read, the same readings bit for bit.
#[test]
fn triad_record_round_trip() {
    let sc = triad_paper(&[]);
    let sim = Simulator::new(&sc);
    let record = sim.record(3);
    assert_eq!(record.layout.channels, Channels::Triad);
    let mut bytes = Vec::new();
    record.write(&mut bytes).unwrap();
    let back = northfinder_solve::Record::read(bytes.as_slice(), "triad.csv").unwrap();
    assert_eq!(back.layout, record.layout);
    assert_eq!(back.rows, record.rows);
    let readings: Vec<_> = sim.readings(rng(3, 0)).collect();
    assert_eq!(back.rows, readings);
}
