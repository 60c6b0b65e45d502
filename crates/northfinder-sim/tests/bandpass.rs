//! The paper's band-pass pre-filter: transparent on a clean record once it has rung down, and
//! what it is for — the square wave's odd harmonics no longer catch the vehicle's sway.

use northfinder_core::angle::wrap_pi;
use northfinder_core::units::{ARCMIN, DEG};
use northfinder_sim::simulate::Simulator;
use northfinder_sim::study::montecarlo::run;
use northfinder_solve::Method;

mod common;
use northfinder_solve::GyroOutput;

use common::{noise_free_paper, paper};

/// Noise-free, eight revolutions: after the 206-s ring-down, the filtered lock-in finds the
/// heading. What the ring-down leaves (e⁻⁹ of the start's transient, spread over the remaining
/// ≈ 370 s by the lock-in: ≈ τ·e⁻⁹/T ≈ 1e-5 of the signal) bounds the error at 0.1′; the tilt
/// likewise; the drifts come from the raw pass's means.
#[test]
fn clean_record_passes_through() {
    for rate in ["5.0", "-5.0"] {
        let sc = noise_free_paper(&[
            "sampling.duration_s=576.0",
            &format!("platform.rate_deg_s={rate}"),
        ]);
        let sim = Simulator::new(&sc);
        let truth = *sim.truth();
        let s = common::solve(
            Method::PaperBandPass,
            &truth,
            sim.record(1).samples(0, 0),
            GyroOutput::Rate,
        )
        .unwrap();
        let err = wrap_pi(s.attitude.azimuth - truth.attitude.azimuth);
        assert!(err.abs() < 0.1 * ARCMIN, "ω {rate}: {}′", err / ARCMIN);
        assert!(((s.attitude.pitch - truth.attitude.pitch) / DEG).abs() < 0.1 / 60.0);
        // The drift is the raw mean less cos β·W_z of the *filtered* attitude: a tilt error δ
        // moves W_z by ≤ Ω·δ, 7.3e-5·3e-5 rad/s for δ = 0.1′, 4% of the 0.01 °/h drift.
        let rel = (s.gyro_drift - truth.gyro_drift) / truth.gyro_drift;
        assert!(rel.abs() < 0.04, "drift relative error {rel}");
    }
}

/// A short record cannot wait for the filter: refused, not solved, with the ring-down
/// 9·Q/(π f_r) = 9·72/π = 206.3 s and the steady part's 72 s named.
#[test]
fn short_record_is_refused() {
    let sc = paper(&[]);
    let sim = Simulator::new(&sc);
    let err = sim
        .solve(Method::PaperBandPass, northfinder_sim::simulate::rng(1, 0))
        .unwrap_err();
    match err {
        northfinder_solve::SolveError::RingDown {
            settle,
            steady,
            revolution,
        } => {
            assert!(
                (settle - 9.0 * 72.0 / std::f64::consts::PI).abs() < 1e-6,
                "{settle}"
            );
            assert!((steady - 72.0).abs() < 0.02 && (revolution - 72.0).abs() < 1e-6);
        }
        e => panic!("{e}"),
    }
    assert!(err.to_string().contains("rings down for 206.3 s"), "{err}");
}

/// Sway at 0.5 Hz = 36 f_r (the worst case: the square wave's 35th and 37th harmonics catch it):
/// the paper method's σ over 100 trials is many arcminutes, the band-pass (|H| ≈ 1/(Q·36) ≈ 0.03
/// there) brings it down by more than 5×; the sine reference, for comparison, has no such
/// harmonics at all. (The bound 5× is far inside the ≈ 30× the filter's gain predicts; the
/// noise floor of the paper scenario, 0.3′/√8, sets what is left.)
#[test]
fn bandpass_rejects_sway_the_square_wave_catches() {
    let sc = paper(&[
        "sampling.duration_s=576.0",
        "base.motion=[{axis=\"pitch\",amplitude_arcsec=2.0,frequency_hz=0.5}]",
    ]);
    let paper = run(&sc, Method::Paper, 100, 7).unwrap().azimuth.rms;
    let filtered = run(&sc, Method::PaperBandPass, 100, 7).unwrap().azimuth.rms;
    assert!(
        filtered * 5.0 < paper,
        "paper {}′, with band-pass {}′",
        paper / ARCMIN,
        filtered / ARCMIN
    );
}

/// The paper scenario's record of `seed` with `sets`, solved by the band-pass as `northfinder
/// solve` solves a file (through its CSV text), with the `rows` given left out (0-based).
fn solved_csv(
    sets: &[&str],
    seed: u64,
    cut: core::ops::Range<usize>,
) -> Result<northfinder_solve::Solved, String> {
    let sc = paper(sets);
    let mut bytes = Vec::new();
    Simulator::new(&sc).record(seed).write(&mut bytes).unwrap();
    let text: String = String::from_utf8(bytes)
        .unwrap()
        .lines()
        .enumerate()
        .filter(|&(k, _)| k == 0 || !cut.contains(&(k - 1)))
        .map(|(_, l)| format!("{l}\n"))
        .collect();
    let record = northfinder_solve::Record::read(text.as_bytes(), "bp.csv").unwrap();
    let setup = northfinder_solve::Setup::new(sc.site(), sc.geometry()).unwrap();
    northfinder_solve::solve(
        &record,
        "bp.csv",
        &setup,
        Method::PaperBandPass,
        northfinder_solve::Pairing::All,
    )
    .map_err(|e| e.to_string())
}

/// The band-pass's answer is checked as a lock-in's is: its rows go through the session's
/// front once more after the solve.
/// - A still base raises no warning. (Its white σ was the filtered pass's, whose
///   sample-to-sample scatter is the resonator's: beside the raw σ it read as base motion
///   4358 × the white noise on seed 3.)
/// - A 76-s gap at 5 °/s, 380°, which the encoder read the short way shows as 20°, is refused
///   as rows missing (it was refused as a spin 1.27 × the gyro's).
/// - The vehicle yawing 1° at 0.001 Hz puts the heading 3.4° off at a σ of 8.7′ (seed 3): the
///   vehicle's turn is named (it raised only the Earth-rate warning).
#[test]
fn the_bandpass_answer_is_checked_as_the_lock_ins_are() {
    let long = "sampling.duration_s=576.0";
    let still = solved_csv(&[long], 3, 0..0).unwrap();
    assert!(still.warnings.is_empty(), "{:?}", still.warnings);

    // 100 Hz: rows 20 000 to 27 600 are 76 s.
    let gap = solved_csv(&[long], 3, 20_000..27_600).unwrap_err();
    assert!(
        gap.contains("rows missing: the platform turned 380"),
        "{gap}"
    );

    let yaw = "base.motion=[{axis=\"yaw\",amplitude_arcsec=3600.0,frequency_hz=0.001}]";
    let turned = solved_csv(&[long, yaw], 3, 0..0).unwrap();
    let text: Vec<String> = turned.warnings.iter().map(|w| w.to_string()).collect();
    assert!(
        text.iter()
            .any(|w| w.starts_with("heading: the gyro's once-per-revolution signal turned")),
        "{text:?}"
    );
}
