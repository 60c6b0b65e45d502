//! Random vehicle motion (`[[base.sway]]`, `[[base.vibration]]`): each model's rms and spectrum
//! measured from the simulated motion against its keys, the keys' refusals, the records of the
//! shipped scenarios unchanged, and a swaying scenario solved end to end.
//!
//! The spectra are averaged periodograms: the motion sampled at `fs` over `T`, Hann-windowed, by
//! a direct DFT at a grid of frequencies, as a one-sided PSD
//! `S(f) = 2Δt·|Σ_k w_k θ_k e^(−2πi f t_k)|²/Σ_k w_k²`, whose integral over [0, fs/2] is the
//! windowed mean square of θ (Parseval).

use std::f64::consts::TAU;

use northfinder_core::units::ARCSEC;
use northfinder_core::Attitude;
use northfinder_sim::instrument::base::{Axis, Base, RandomSway, Vibration, K};
use northfinder_sim::instrument::phasor::Lattice;
use northfinder_sim::instrument::resonance::Resonances;
use northfinder_sim::scenario::{keys, ScenarioError};
use northfinder_sim::simulate::{rng, Simulator};
use northfinder_sim::Scenario;
use northfinder_solve::Method;

mod common;

const LEVEL: Attitude = Attitude {
    azimuth: 0.0,
    pitch: 0.0,
    roll: 0.0,
};

/// Trial `trial`'s pitch angle, rad, sampled at `fs` for `n` samples: the vibration's tones
/// evaluated at each instant, the sway's resonance stepped from one to the next.
fn pitch(sway: &[RandomSway], vibration: &[Vibration], trial: u64, fs: f64, n: usize) -> Vec<f64> {
    let base = Base::with_random(LEVEL, &[], vibration, &mut rng(11, trial));
    let mut resonances = Resonances::new(sway, Lattice::uniform(1.0 / fs), 0, rng(12, trial));
    (0..n)
        .map(|k| {
            let t = k as f64 / fs;
            let x = base.euler(t).0.pitch + resonances.euler(t).0.pitch;
            resonances.advance();
            x
        })
        .collect()
}

/// The one-sided PSD `S(f)` of `x` (sampled at `fs`, Hann-windowed) at each of `freqs`.
fn periodogram(x: &[f64], fs: f64, freqs: &[f64]) -> Vec<f64> {
    let n = x.len();
    let w: Vec<f64> = (0..n)
        .map(|k| 0.5 - 0.5 * (TAU * k as f64 / n as f64).cos())
        .collect();
    let wx: Vec<f64> = w.iter().zip(x).map(|(w, x)| w * x).collect();
    let norm = 2.0 / fs / w.iter().map(|w| w * w).sum::<f64>();
    freqs
        .iter()
        .map(|f| {
            // e^(−iωk/fs) by rotation, k = 0…n−1.
            let (s, c) = (-TAU * f / fs).sin_cos();
            let (mut re, mut im, mut pr, mut pi) = (0.0, 0.0, 1.0, 0.0);
            for v in &wx {
                re += v * pr;
                im += v * pi;
                (pr, pi) = (pr * c - pi * s, pr * s + pi * c);
            }
            norm * (re * re + im * im)
        })
        .collect()
}

/// The mean and its standard error.
fn mean_se(x: &[f64]) -> (f64, f64) {
    let n = x.len() as f64;
    let m = x.iter().sum::<f64>() / n;
    let var = x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// A resonance's centre and half-power width from `S` at `freqs`: a least-squares fit of
/// `1/S = α f² + β f + δ` (a Lorentzian, `∝ (f − c)² + γ²`): `c = −β/2α`, width `2γ`,
/// `γ² = δ/α − c²`.
fn lorentzian(freqs: &[f64], s: &[f64]) -> (f64, f64) {
    // Normal equations of the fit in x = f − f̄ (well conditioned).
    let mid = freqs.iter().sum::<f64>() / freqs.len() as f64;
    let mut a = [[0.0; 3]; 3];
    let mut b = [0.0; 3];
    for (f, s) in freqs.iter().zip(s) {
        let x = f - mid;
        let row = [x * x, x, 1.0];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] += row[i] * row[j];
            }
            b[i] += row[i] / s;
        }
    }
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let solve = |i: usize| {
        let mut m = a;
        for r in 0..3 {
            m[r][i] = b[r];
        }
        det(m) / d
    };
    let (alpha, beta, delta) = (solve(0), solve(1), solve(2));
    let c = -beta / (2.0 * alpha);
    (mid + c, 2.0 * (delta / alpha - c * c).sqrt())
}

fn sway(rms: f64, f0: f64, zeta: f64) -> RandomSway {
    RandomSway {
        axis: Axis::Pitch,
        rms,
        frequency: f0,
        damping: zeta,
    }
}

/// Each trial's mean square of the motion over a long record: the vibration's variance
/// `Σ A_j²/2` is rms² by construction, and what the record shows differs only by the beats of
/// tones closer than 1/T, whose mean over the random phases is zero; the sway starts in its
/// stationary law, so its mean square's expectation is rms² at every length. So the mean over M
/// trials must be rms² within 4 of its standard errors (measured from the trials' scatter); and
/// that standard error must be small enough (below 2% of rms²) for the check to tell a wrong
/// amplitude (the sway at ζ = 0.05: a trial's relative scatter `√(2/(T·2ζω0))` ≈ 0.056 over
/// 1000 s, 0.004 over 200 trials).
#[test]
fn random_motion_has_its_rms() {
    let rms = 3.0 * ARCSEC;
    let (fs, n, trials) = (20.0, 20_000, 200);
    let models: [(&str, Vec<RandomSway>, Vec<Vibration>); 3] = [
        ("sway ζ = 0.05", vec![sway(rms, 1.0, 0.05)], vec![]),
        ("sway ζ = 1", vec![sway(rms, 1.0, 1.0)], vec![]),
        (
            "vibration 2…6 Hz",
            vec![],
            vec![Vibration {
                axis: Axis::Pitch,
                rms,
                low: 2.0,
                high: 6.0,
            }],
        ),
    ];
    for (name, s, v) in models {
        let ms: Vec<f64> = (0..trials)
            .map(|trial| {
                let x = pitch(&s, &v, trial, fs, n);
                x.iter().map(|x| x * x).sum::<f64>() / n as f64 / (rms * rms)
            })
            .collect();
        let (m, se) = mean_se(&ms);
        println!("{name}: mean square {m:.4} rms², standard error {se:.4}");
        assert!(se < 0.02, "{name}: standard error {se}");
        assert!((m - 1.0).abs() < 4.0 * se, "{name}: {m} ± {se}");
    }
}

/// The sway's spectrum, averaged over 1600 trials (8 batches of 200) of 204.8 s at 5 Hz: the
/// Lorentzian fitted to its peak (|f − f0| ≤ 1.5·ζ f0) has the centre and the half-power width
/// of the same fit to the resonance's exact PSD, within 4 standard errors (from the batches'
/// scatter, 7 degrees of freedom); the Hann window's resolution (≈ 1/T = 0.005 Hz) widens the
/// peak by about (0.5/T)²/(ζ f0) ≈ 10⁻⁴ Hz, far below that. The exact fit is itself the keys'
/// f0 (within 0.5%) and ≈ 2ζ f0 (within 3%, the small-ζ approximation).
#[test]
fn random_sway_peaks_at_its_frequency_with_its_width() {
    let (f0, zeta) = (1.0, 0.05);
    let (fs, n) = (5.0, 1024);
    let model = [sway(ARCSEC, f0, zeta)];
    let half = 1.5 * zeta * f0;
    let freqs: Vec<f64> = (0..=120)
        .map(|i| f0 - half + 2.0 * half * i as f64 / 120.0)
        .collect();
    let (batches, per) = (8, 200);
    let mut centres = Vec::new();
    let mut widths = Vec::new();
    for batch in 0..batches {
        let mut mean = vec![0.0; freqs.len()];
        for trial in 0..per {
            let x = pitch(&model, &[], (batch * per + trial) as u64, fs, n);
            for (m, s) in mean.iter_mut().zip(periodogram(&x, fs, &freqs)) {
                *m += s / per as f64;
            }
        }
        let (c, w) = lorentzian(&freqs, &mean);
        centres.push(c);
        widths.push(w);
    }
    let exact: Vec<f64> = freqs.iter().map(|f| model[0].psd(*f)).collect();
    let (c_exact, w_exact) = lorentzian(&freqs, &exact);
    let (c, c_se) = mean_se(&centres);
    let (w, w_se) = mean_se(&widths);
    println!(
        "centre {c:.5} ± {c_se:.5} Hz (exact fit {c_exact:.5}), \
         width {w:.5} ± {w_se:.5} Hz (exact fit {w_exact:.5}, 2ζf0 = {:.5})",
        2.0 * zeta * f0
    );
    assert!((c_exact - f0).abs() < 0.005 * f0, "{c_exact}");
    assert!(
        (w_exact / (2.0 * zeta * f0) - 1.0).abs() < 0.03,
        "{w_exact}"
    );
    // The check tells a peak misplaced or widened by a tenth of its width.
    assert!(c_se < 0.002 && w_se < 0.003, "{c_se} {w_se}");
    assert!((c - c_exact).abs() < 4.0 * c_se, "centre {c} ± {c_se}");
    assert!((w - w_exact).abs() < 4.0 * w_se, "width {w} ± {w_se}");
}

/// The vibration's spectrum, averaged over 500 trials of 51.2 s at 20 Hz on a 0.01 Hz grid to
/// the Nyquist frequency: its integral is rms² (within 2%, the mean square's scatter over
/// trials being below 0.5%), all but 10⁻³ of it within the band widened by the window's 0.1 Hz
/// (the Hann window's leakage beyond 5/T is below 10⁻⁴), and each of the band's 8 sub-bands
/// holds rms²/8 within 4σ, σ = √((1 − 1/8)/(32·500/8)) = 2.1%: the binomial scatter of the
/// number of the 32·500 tones that fall in it (the beats and the leakage across the inner
/// sub-bands' edges add less).
#[test]
fn random_vibration_is_flat_within_its_band() {
    let (low, high) = (2.0, 4.0);
    let rms = 2.0 * ARCSEC;
    let model = [Vibration {
        axis: Axis::Pitch,
        rms,
        low,
        high,
    }];
    let (fs, n, trials) = (20.0, 1024, 500);
    let df = 0.01;
    let freqs: Vec<f64> = (0..=1000).map(|i| i as f64 * df).collect();
    let mut mean = vec![0.0; freqs.len()];
    for trial in 0..trials {
        let x = pitch(&[], &model, trial, fs, n);
        for (m, s) in mean.iter_mut().zip(periodogram(&x, fs, &freqs)) {
            *m += s / trials as f64 / (rms * rms);
        }
    }
    let power = |a: f64, b: f64| -> f64 {
        freqs
            .iter()
            .zip(&mean)
            .filter(|(f, _)| **f >= a - 1e-9 && **f < b - 1e-9)
            .map(|(_, s)| s * df)
            .sum()
    };
    let total = power(0.0, fs / 2.0 + df);
    let inside = power(low - 0.1, high + 0.1);
    println!(
        "total {total:.4} rms², outside the band {:.2e}",
        1.0 - inside / total
    );
    assert!((total - 1.0).abs() < 0.02, "{total}");
    assert!(1.0 - inside / total < 1e-3, "{inside} of {total}");
    let sigma = ((1.0 - 1.0 / 8.0) / (K as f64 * trials as f64 / 8.0)).sqrt();
    for b in 0..8 {
        let a = low + (high - low) * b as f64 / 8.0;
        // The outer sub-bands out to the window's 0.1 Hz beyond the band's edges, which the
        // tones just inside leak into (≈ 2% of a sub-band's power).
        let widen = |edge: f64, by: f64| if edge == low || edge == high { by } else { 0.0 };
        let end = a + (high - low) / 8.0;
        let p = power(a - widen(a, 0.1), end + widen(end, 0.1)) * 8.0;
        println!("sub-band {a:.2} Hz: {p:.4} of rms²/8");
        assert!(
            (p - 1.0).abs() < 4.0 * sigma,
            "sub-band at {a} Hz: {p} (σ {sigma})"
        );
    }
}

/// What the heading sees of a sway is its spectrum's flat tail far below the resonance, near
/// the rotation frequency f_r: there the sway must be the Gaussian process it models, not a
/// few tones. Over 400 trials of 144 s at 10 Hz of a 0.6-Hz sway (ζ = 0.1), each trial's
/// projections `c, s = (2/N)·Σ x_k·(cos, sin)(2π f_r t_k)`, f_r = 1/72 Hz (two whole cycles):
///
/// - their mean power `E[c² + s²] = 2·S(f_r)/T`, with the one-sided PSD
///   `S(f) = rms²·p(f)/∫₀^∞p = rms²·(4ζf0³/π)·p(f)` (`∫₀^∞ p df = π/(4ζf0³)`), within 4 of its
///   standard errors (from the trials' scatter);
/// - their kurtosis, pooled over the 800 values, 3 within 4·√(24/800) = 0.69 (a Gaussian's
///   kurtosis has standard error √(24/n)); the 32 importance-sampled tones that made the sway
///   before put the tail in rare heavy tones (kurtosis 134 and the mean power 35% low in a
///   NumPy emulation of them over 400 trials).
#[test]
fn the_sways_tail_is_gaussian_at_the_rotation_frequency() {
    let (f0, zeta, rms) = (0.6, 0.1, 3.0 * ARCSEC);
    let model = [sway(rms, f0, zeta)];
    let (fs, n, trials, fr) = (10.0, 1440, 400, 1.0 / 72.0);
    let t_len = n as f64 / fs;
    let mut values = Vec::new();
    let mut powers = Vec::new();
    for trial in 0..trials {
        let x = pitch(&model, &[], trial, fs, n);
        let (mut c, mut s) = (0.0, 0.0);
        for (k, x) in x.iter().enumerate() {
            let (sin, cos) = (TAU * fr * k as f64 / fs).sin_cos();
            c += 2.0 / n as f64 * x * cos;
            s += 2.0 / n as f64 * x * sin;
        }
        values.extend([c, s]);
        powers.push((c * c + s * s) / (rms * rms));
    }
    let psd = rms * rms * 4.0 * zeta * f0.powi(3) / std::f64::consts::PI * model[0].psd(fr);
    let expected = 2.0 * psd / t_len / (rms * rms);
    let (m, se) = mean_se(&powers);
    let v = values.len() as f64;
    let var = values.iter().map(|x| x * x).sum::<f64>() / v;
    let kurtosis = values.iter().map(|x| x.powi(4)).sum::<f64>() / v / (var * var);
    println!("power {m:.4e} ± {se:.1e} (expected {expected:.4e}), kurtosis {kurtosis:.2}");
    // The check tells a tail off by a fifth (a χ²₂ power over 400 trials: 5% standard error).
    assert!(se < 0.07 * expected, "{se}");
    assert!(
        (m - expected).abs() < 4.0 * se,
        "{m} ± {se} against {expected}"
    );
    assert!(
        (kurtosis - 3.0).abs() < 4.0 * (24.0 / v).sqrt(),
        "{kurtosis}"
    );
}

/// Each refusal of a random term's key names the key, entry by entry.
#[test]
fn random_motion_ranges_are_named() {
    let sway = |rms: &str, f: &str, z: &str| {
        format!("base.sway=[{{axis=\"roll\",rms_arcsec={rms},frequency_hz={f},damping={z}}}]")
    };
    let vib = |rms: &str, lo: &str, hi: &str| {
        format!("{{axis=\"yaw\",rms_arcsec={rms},low_hz={lo},high_hz={hi}}}")
    };
    let ok = vib("1.0", "10.0", "20.0");
    for (set, key) in [
        (sway("-1.0", "0.6", "0.1"), "base.sway.0.rms_arcsec"),
        (sway("40000.0", "0.6", "0.1"), "base.sway.0.rms_arcsec"),
        (sway("1.0", "0.0", "0.1"), "base.sway.0.frequency_hz"),
        (sway("1.0", "0.6", "0.0"), "base.sway.0.damping"),
        (sway("1.0", "0.6", "1.5"), "base.sway.0.damping"),
        // The paper samples at 100 Hz: its Nyquist frequency is 50 Hz.
        (sway("1.0", "60.0", "0.1"), "base.sway.0.frequency_hz"),
        (
            format!("base.vibration=[{}]", vib("-1.0", "10.0", "20.0")),
            "base.vibration.0.rms_arcsec",
        ),
        (
            format!("base.vibration=[{}]", vib("1.0", "0.0", "20.0")),
            "base.vibration.0.low_hz",
        ),
        (
            format!("base.vibration=[{}]", vib("1.0", "30.0", "10.0")),
            "base.vibration.0.high_hz",
        ),
        (
            format!("base.vibration=[{ok},{}]", vib("1.0", "30.0", "10.0")),
            "base.vibration.1.high_hz",
        ),
        (
            format!("base.vibration=[{}]", vib("1.0", "10.0", "60.0")),
            "base.vibration.0.high_hz",
        ),
    ] {
        let path = common::scenario_path("paper");
        let e = Scenario::read_path_with(&path, std::slice::from_ref(&set)).unwrap_err();
        let msg = e.to_string();
        assert!(
            matches!(e, ScenarioError::OutOfRange { .. }) && msg.contains(&format!("`{key}`")),
            "{set}: {msg}"
        );
    }
    // The edges of the ranges are in: ζ = 1, a resonance and a band edge at the Nyquist
    // frequency.
    let s = common::paper(&[
        &sway("1.0", "50.0", "1.0"),
        &format!("base.vibration=[{}]", vib("0.0", "49.0", "50.0")),
    ]);
    assert_eq!((s.base.sway.len(), s.base.vibration.len()), (1, 1));
}

/// `--set` reaches a random term's key by its index, and errors off empties the random lists.
#[test]
fn random_motion_keys_are_set_by_index() {
    let s = common::paper(&[
        "base.sway=[{axis=\"roll\",rms_arcsec=2.0,frequency_hz=0.3,damping=0.1}]",
        "base.vibration=[{axis=\"yaw\",rms_arcsec=1.0,low_hz=10.0,high_hz=20.0}]",
        "base.sway.0.frequency_hz=0.6",
        "base.sway.0.axis=\"pitch\"",
        "base.vibration.0.high_hz=25.0",
    ]);
    assert_eq!(s.base.sway[0].frequency_hz, 0.6);
    assert_eq!(s.base.sway[0].axis, Axis::Pitch);
    assert_eq!(s.base.vibration[0].high_hz, 25.0);
    let (key, entry) = keys::find("base.sway.0.rms_arcsec").unwrap();
    assert_eq!(
        (key.path, entry, key.number(&s, 0)),
        ("base.sway.N.rms_arcsec", 0, Some(2.0))
    );
    let mut off = s.clone();
    keys::errors_off(&mut off);
    assert!(off.base.sway.is_empty() && off.base.vibration.is_empty());
    // The scenario round-trips through TOML with its random terms.
    assert_eq!(Scenario::from_toml(&s.to_toml(), "s.toml").unwrap(), s);
}

/// FNV-1a over every bit of trial 0's rows of `seed` (each f64's bits, in order), every instant
/// evaluated by its sines ([`Simulator::direct_readings`]; the phasors' readings are the same
/// to rounding, checked in `simulate`'s unit tests).
fn digest(s: &Scenario, seed: u64) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for row in Simulator::new(s).direct_readings(rng(seed, 0)) {
        let values = [row.time, row.encoder]
            .into_iter()
            .chain(row.gyro)
            .chain(row.accel);
        for x in values {
            for b in x.to_bits().to_le_bytes() {
                h = (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3);
            }
        }
    }
    h
}

/// The shipped scenarios' records are bit for bit what they were before the random terms
/// existed (the digests were taken from the simulator of the commit before them): a scenario
/// without random terms draws nothing new.
#[test]
fn records_without_random_motion_are_unchanged() {
    let paper = common::paper(&[]);
    let nav = common::scenario("navigation-grade", &["sampling.duration_s=24.0"]);
    assert_eq!(digest(&paper, 7), 0x7c50_a25e_5397_197f);
    assert_eq!(digest(&nav, 7), 0xf234_9076_8828_4d4a);
}

/// A scenario with random sway and vibration is not fused, moves the readings and is solved
/// end to end.
#[test]
fn a_swaying_scenario_is_solved() {
    let still = common::paper(&[]);
    let moving = common::paper(&[
        "base.sway=[{axis=\"roll\",rms_arcsec=2.0,frequency_hz=0.6,damping=0.1}]",
        "base.vibration=[{axis=\"pitch\",rms_arcsec=0.5,low_hz=10.0,high_hz=30.0}]",
    ]);
    assert!(Simulator::new(&still).white_only());
    let sim = Simulator::new(&moving);
    assert!(!sim.white_only());
    assert_ne!(digest(&moving, 7), digest(&still, 7));
    let solution = sim.solve(Method::Optimal, rng(5, 0)).unwrap();
    let heading = solution.attitude.azimuth;
    assert!(heading.is_finite(), "{heading}");
    println!(
        "heading {:.4}° (truth {}°)",
        heading.to_degrees(),
        moving.vehicle.azimuth_deg
    );
}
