//! The lock-in's window against a vehicle's sway: a pure tone in the gyro, far from the rotation
//! frequency, leaks into the heading through the rectangular window by a closed form (a
//! geometric series), and the tapered window takes its worst case over the tone's phase 100
//! times lower.

mod common;

use std::f64::consts::TAU;

use common::*;
use northfinder_core::steady::Steady;
use northfinder_core::window::Window;
use northfinder_core::{Config, Geometry, NorthFinder, Reference, SensorAxis, Site, Solution};

/// The tone: amplitude (rad/s) and frequency (Hz): a gyro reading the roll rate of a vehicle
/// swaying at the navigation-grade scenario's 0.73 Hz, 52.56 times the rotation frequency at
/// 5 °/s, with an amplitude (1e-4 rad/s, 0.73 Hz × 4.5″ of sway) twice the Earth rate's signal.
const TONE: (f64, f64) = (1e-4, 0.73);

/// The tone's phases at t = 0 tried: eight, 45° apart.
fn phases() -> impl Iterator<Item = f64> {
    (0..8).map(|k| f64::from(k) * TAU / 8.0)
}

fn run() -> Run {
    Run {
        truth: Truth::deg(0.0, 0.0, 0.0),
        drift: 0.0,
        bias: 0.0,
        ..Run::paper()
    }
}

/// The sine method with the spin taken out (the optimal's lock-ins) over `run`'s geometry.
fn config(run: &Run, window: Option<Window>) -> Config {
    let axis = SensorAxis::skewed(run.skew);
    let site = Site {
        latitude: run.latitude,
        height: run.height,
    };
    let mut config = Config::new(
        site,
        Geometry {
            gyro: axis,
            accel: axis,
        },
        Reference::Sine,
    )
    .unwrap();
    config.spin_removal = true;
    config.window = window;
    config
}

fn solve(window: Option<Window>, phase: f64) -> Solution {
    let run = run();
    let (a, f) = TONE;
    let samples = run.generate().into_iter().map(|mut s| {
        s.gyro += a * (TAU * f * s.time + phase).cos();
        s
    });
    NorthFinder::run(config(&run, window), samples).unwrap()
}

/// The rectangular window's heading error from the tone, by hand. Facing north and level the
/// gyro reads `sin β·Ω cos φ·cos α` (DESIGN.md §3) and a heading ψ turns it to
/// `sin β·Ω cos φ·(cos ψ·cos α + sin ψ·sin α)`: ψ = atan2(Q, I). On n uniform samples of one
/// whole revolution, α_k = k·Δα, the mean, cos and sin are orthogonal, `I = (2/n)·Σ y_k·cos α_k`
/// and `Q = (2/n)·Σ y_k·sin α_k`; the tone `a·cos(ν·α_k + φ)` (ν = f/f_rot) adds
/// `δI = (a/n)·Σ [cos((ν+1)α_k + φ) + cos((ν−1)α_k + φ)]` and
/// `δQ = (a/n)·Σ [sin((1+ν)α_k + φ) + sin((1−ν)α_k − φ)]`, each a geometric series
/// `Σ_k e^{i(c·k + d)} = e^{id}·(1 − e^{icn})/(1 − e^{ic})`. Returns `atan2(δQ, I + δI)`.
fn rectangular_heading(n: usize, step: f64, nu: f64, signal: f64, phase: f64) -> f64 {
    let a = TONE.0;
    // Σ_k e^{i(c·k + d)}, as (re, im).
    let series = |c: f64, d: f64| {
        let (num_re, num_im) = (1.0 - (c * n as f64).cos(), -(c * n as f64).sin());
        let (den_re, den_im) = (1.0 - c.cos(), -c.sin());
        let den = den_re * den_re + den_im * den_im;
        let (q_re, q_im) = (
            (num_re * den_re + num_im * den_im) / den,
            (num_im * den_re - num_re * den_im) / den,
        );
        let (sd, cd) = d.sin_cos();
        (cd * q_re - sd * q_im, sd * q_re + cd * q_im)
    };
    let scale = a / n as f64;
    let di = scale * (series((nu + 1.0) * step, phase).0 + series((nu - 1.0) * step, phase).0);
    let dq = scale * (series((1.0 + nu) * step, phase).1 + series((1.0 - nu) * step, -phase).1);
    dq.atan2(signal + di)
}

#[test]
fn a_tone_leaks_through_the_rectangular_window_by_its_closed_form() {
    let run = run();
    let n = run.samples;
    let step = TAU / n as f64;
    let f_rot = run.rate / TAU;
    let nu = TONE.1 / f_rot;
    let signal = run.skew.sin() * OMEGA * run.latitude.cos();
    let (mut worst, mut worst_tapered) = (0.0f64, 0.0f64);
    for phase in phases() {
        let expected = rectangular_heading(n, step, nu, signal, phase);
        let rectangular = solve(Some(Window::Rectangular), phase);
        let error = deg_diff(rectangular.attitude.azimuth / DEG, 0.0) * DEG;
        // The fit is exact to round-off on a noise-free record: 1e-6 of the error.
        assert!(
            (error / expected - 1.0).abs() < 1e-6,
            "φ {phase}: {error} vs {expected}"
        );
        let tapered = solve(Some(Window::Tapered), phase);
        let tapered_error = deg_diff(tapered.attitude.azimuth / DEG, 0.0) * DEG;
        println!(
            "φ {phase}: rectangular {:.4}′ (closed form {:.4}′), tapered {:.6}′",
            error / ARCMIN,
            expected / ARCMIN,
            tapered_error / ARCMIN
        );
        worst = worst.max(error.abs());
        worst_tapered = worst_tapered.max(tapered_error.abs());
        // Left to choose, the finder sees the leak beside the rotation frequency in the
        // rectangular window and keeps the taper.
        let chosen = solve(None, phase);
        assert_eq!(chosen.demodulation.window, Window::Tapered, "φ {phase}");
        assert_eq!(chosen.attitude.azimuth, tapered.attitude.azimuth);
    }
    assert!(worst > ARCMIN, "a real leak: {worst}");
    assert!(
        worst_tapered * 100.0 < worst,
        "tapered {worst_tapered} vs rectangular {worst}"
    );
}

/// In a stream, each revolution's estimate ends its taper at that revolution: the estimate the
/// finder offers when revolution k completes is, to the bit, the batch answer of the record cut
/// where revolution k ends — in either window and left to choose — on a swaying, noisy record
/// of three and a half revolutions spun clockwise.
#[test]
fn each_streamed_estimate_is_the_batch_answer_of_its_revolutions() {
    let run = Run {
        rate: -5.0 * DEG,
        start: 1.3,
        samples: (3.5 * 7200.0) as usize,
        ..run()
    };
    let mut rng = Rng::new(7);
    let (a, f) = TONE;
    let samples: Vec<_> = run
        .generate()
        .into_iter()
        .map(|mut s| {
            s.gyro += a * (TAU * f * s.time + 0.3).cos() + 2e-6 * rng.normal();
            s.accel += 1e-5 * rng.normal();
            s
        })
        .collect();
    for window in [None, Some(Window::Rectangular), Some(Window::Tapered)] {
        let config = config(&run, window);
        let mut finder = NorthFinder::new(config);
        let mut checked = 0;
        for (k, s) in samples.iter().enumerate() {
            if let Some(n) = finder.push(*s).unwrap() {
                // Sample k let revolution n complete: the sample before it is its last (a
                // sample is summed when its successor arrives).
                let streamed = finder.estimate().unwrap();
                let batch = NorthFinder::run(config, samples[..k].iter().copied()).unwrap();
                assert_eq!(batch.demodulation.revolutions, n, "{window:?}");
                assert_eq!(
                    streamed.attitude, batch.attitude,
                    "{window:?}, revolution {n}"
                );
                assert_eq!(streamed.sigma, batch.sigma, "{window:?}, revolution {n}");
                assert_eq!(streamed.demodulation.window, batch.demodulation.window);
                checked += 1;
            }
        }
        assert_eq!(checked, 3, "{window:?}");
    }
}

/// The taper's weights are not orthogonal to the harmonics 2…7 (whole revolutions of equal
/// weights are), so a platform's rate ripple there would lean on the once-per-revolution terms;
/// the encoder fit knows the ripple, and the tapered fit takes it out of the gyro rather than
/// fitting the harmonics (which would bend the estimate's kernel towards a sway's rising tilt
/// rate, `northfinder_core::finder`'s `Run::tapered`). A ripple of 1e-4 at 2 and at 3 times
/// per revolution (its cos β·α̇ in the gyro a tenth of the Earth's signal), noise-free, over
/// one and two revolutions spun either way: the tapered heading is the truth to 1e-4°, as the
/// rectangular one is (`tests/finder.rs`, `rate_ripple_twice_per_revolution`). Taken out of
/// neither, the ripple leaks through the taper by 0.19–0.50° (measured with its subtraction
/// removed). (A ripple of 0.5 % leaves 0.001–0.02°: its second order, ε² of the spin, is
/// not a harmonic of the encoder fit's first-order rate.)
#[test]
fn the_tapered_window_takes_the_platforms_known_ripple_out() {
    let mut failures = Vec::new();
    for (harmonic, rate, revolutions) in [
        (2.0, 5.0f64, 1),
        (3.0, -4.0, 2),
        (2.0, -5.0, 2),
        (3.0, 4.0, 1),
    ] {
        let rot_hz = rate.abs() / 360.0;
        let mut run = Run {
            truth: Truth::deg(60.0, 1.5, -2.0),
            rate: rate * DEG,
            start: 0.4,
            ripple: Some(Ripple {
                relative: 1e-4,
                frequency_hz: harmonic * rot_hz,
                phase: 0.7,
            }),
            ..Run::paper()
        };
        run.samples = samples_for(&run, revolutions, 0.3);
        // A ripple of 0.5 % is rightly refused as unsteady by the default gate: off here.
        let config = Config {
            steady: Steady::OFF,
            ..config(&run, Some(Window::Tapered))
        };
        let sol = NorthFinder::run(config, run.generate()).unwrap();
        assert_eq!(sol.demodulation.window, Window::Tapered);
        let e = attitude_errors(&sol, &run.truth);
        if e.iter().any(|&x| !within(x, 1e-4)) || sol.demodulation.revolutions != revolutions {
            failures.push(format!(
                "{harmonic}× at {rate} °/s, {revolutions} rev: errors {e:?}°"
            ));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A line at three times the rotation frequency that the encoder does not know (a motion near
/// twice it: a tilt `a·sin 2ωt` of a sensor turning at ω is halves at ω and 3ω) leans on the
/// taper's weights unless the fit holds it; the record shows it standing out of the higher
/// harmonics (`beside::Solved::low_lines`), so the tapered fit holds harmonics 2 and 3. The
/// gyro with a tone at 3ω of a fifth of the Earth's signal and a white noise of 1e-8 rad/s a
/// sample, one and two revolutions either way, eight phases of the tone: the tapered heading
/// is the truth to 1e-3° (the noise's own σ is some 1e-4°); unheld, the tone moves it by
/// 0.04–1.06° (measured with the hold removed).
#[test]
fn the_tapered_window_holds_lines_at_the_low_harmonics() {
    let mut failures = Vec::new();
    for (rate, revolutions) in [(5.0f64, 1), (-4.0, 2)] {
        let mut run = Run {
            rate: rate * DEG,
            start: 0.4,
            ..run()
        };
        run.samples = samples_for(&run, revolutions, 0.3);
        let signal = run.skew.sin() * OMEGA * run.latitude.cos();
        for phase in phases() {
            let mut rng = Rng::new(11);
            let (omega, start) = (run.rate, run.start);
            let samples = run.generate().into_iter().map(|mut s| {
                let angle = start + omega * s.time;
                s.gyro += 0.2 * signal * (3.0 * angle + phase).cos() + 1e-8 * rng.normal();
                s
            });
            let sol = NorthFinder::run(config(&run, Some(Window::Tapered)), samples).unwrap();
            let error = deg_diff(sol.attitude.azimuth / DEG, run.truth.azimuth / DEG);
            if !within(error, 1e-3) {
                failures.push(format!(
                    "{rate} °/s, {revolutions} rev, φ {phase:.2}: {error:e}°"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
