//! The angle-domain lock-in (DESIGN.md §4) on s(α) = D + a·cos(α+δ) + b·sin(α+δ).
//!
//! Expected values are the signal's own (a, b, D): each sample is a point measurement of the
//! signal at its own angle, and the lock-in's normal equations recover a sinusoid and a constant
//! exactly on any sampling, for either reference. The samples of the window of m whole
//! revolutions are chosen here, independently of the finder. Beside that, the classic formulas
//! on uniform whole revolutions (`I = (2/n)·Σ y·cos` for the sine; the paper's
//! `I = (π/2)(1/n)·Σ (y − ȳ)·ρ_c` for the square wave) and the white-noise variance
//! `σ_I² = 2σ²/n` of the sine's fit, in closed form.

mod common;

use std::f64::consts::TAU;

use common::*;
use northfinder_core::lockin::{Demodulated, Lockin, Normal, Values};
use northfinder_core::{Config, Geometry, NorthFinder, Reference, Sample, SensorAxis, Site};

/// The required relative accuracy of (a, b, D).
const TOL: f64 = 1e-9;

#[derive(Clone, Copy, Debug)]
struct Signal {
    d: f64,
    a: f64,
    b: f64,
    delta: f64,
}

impl Signal {
    fn value(&self, alpha: f64) -> f64 {
        let x = alpha + self.delta;
        self.d + self.a * x.cos() + self.b * x.sin()
    }
    fn amplitude(&self) -> f64 {
        self.a.hypot(self.b)
    }
}

#[derive(Clone, Copy, Debug)]
struct Case {
    name: &'static str,
    /// Nominal samples per revolution.
    per_rev: f64,
    /// Angle of the first sample, rad.
    start: f64,
    /// +1 counter-clockwise, −1 clockwise.
    dir: f64,
    /// Uniform jitter of each sample's position, fraction of the nominal step (0 = uniform).
    jitter: f64,
    /// Whole revolutions in the window.
    revs: u32,
}

/// Sample angles covering the window of `revs` revolutions plus a 0.37-revolution tail, which the
/// window clipping must ignore.
fn angles(case: &Case) -> Vec<f64> {
    let h = TAU / case.per_rev;
    let n = ((f64::from(case.revs) + 0.37) * case.per_rev).ceil() as usize + 2;
    let mut rng = Rng::new(0x5eed ^ case.per_rev.to_bits());
    (0..n)
        .map(|k| {
            let j = if case.jitter > 0.0 && k > 0 {
                rng.uniform(-case.jitter, case.jitter)
            } else {
                0.0
            };
            case.start + case.dir * (k as f64 + j) * h
        })
        .collect()
}

/// Fits the samples of the window of `revs` whole revolutions (counted from the first sample's
/// angle less half a step, as the finder counts them) with the lock-in, each sample a point
/// measurement of the signal at its own angle; `keep` leaves samples out (a gap).
fn demodulate_kept(
    reference: Reference,
    signal: &Signal,
    alphas: &[f64],
    revs: u32,
    keep: impl Fn(usize) -> bool,
) -> Demodulated {
    let lockin = Lockin {
        reference,
        phase: signal.delta,
    };
    let n = alphas.len();
    let dir = (alphas[1] - alphas[0]).signum();
    let origin = alphas[0] - 0.5 * (alphas[1] - alphas[0]);
    let end = TAU * f64::from(revs);
    let (mut normal, mut values) = (Normal::default(), Values::default());
    for k in (0..n).filter(|&k| keep(k)) {
        let p = dir * (alphas[k] - origin);
        if p >= end {
            continue;
        }
        let step = |j: usize| (alphas[j] - alphas[k]).abs();
        let half = 0.5
            * match (k.checked_sub(1), (k + 1 < n).then_some(k + 1)) {
                (Some(a), Some(b)) => step(a).min(step(b)),
                (Some(a), None) | (None, Some(a)) => step(a),
                (None, None) => unreachable!(),
            };
        let basis = lockin.basis(alphas[k], half, k as f64 * 0.01);
        normal.add_basis(&basis, false);
        values.add_reading(&basis, signal.value(alphas[k]));
    }
    lockin
        .demodulate(&normal, &values, false)
        .expect("determined")
        .demodulated
}

fn demodulate(reference: Reference, signal: &Signal, alphas: &[f64], revs: u32) -> Demodulated {
    demodulate_kept(reference, signal, alphas, revs, |_| true)
}

/// Relative errors (of a and b against the amplitude, of D against |D|, or against the amplitude
/// when D = 0).
fn errors(signal: &Signal, got: &Demodulated) -> [f64; 3] {
    let amp = signal.amplitude();
    [
        (got.in_phase - signal.a).abs() / amp,
        (got.quadrature - signal.b).abs() / amp,
        (got.mean - signal.d).abs() / signal.d.abs().max(amp),
    ]
}

const SIGNALS: [Signal; 3] = [
    Signal {
        d: 0.0,
        a: 1.0,
        b: 0.0,
        delta: 0.0,
    },
    Signal {
        d: 0.37,
        a: -0.6,
        b: 0.8,
        delta: 0.0,
    },
    // The gyro's situation: a constant 1000× the amplitude, a sensor azimuth offset δ.
    Signal {
        d: 1000.0,
        a: 0.3,
        b: -0.954,
        delta: 0.61,
    },
];

/// Runs every signal of `SIGNALS` through every case with each reference; returns a report of
/// the cases beyond `TOL` (empty when all pass).
fn run(cases: &[Case], references: &[Reference]) -> Vec<String> {
    let mut failures = Vec::new();
    for case in cases {
        let alphas = angles(case);
        for &reference in references {
            for signal in &SIGNALS {
                let got = demodulate(reference, signal, &alphas, case.revs);
                let e = errors(signal, &got);
                if e.iter().any(|&x| !within(x, TOL)) {
                    failures.push(format!(
                        "{} {reference:?} D={} a={} b={} δ={}: relative errors a {:.2e}, b \
                         {:.2e}, D {:.2e}",
                        case.name, signal.d, signal.a, signal.b, signal.delta, e[0], e[1], e[2]
                    ));
                }
            }
        }
    }
    failures
}

fn assert_all(failures: Vec<String>) {
    assert!(
        failures.is_empty(),
        "{} case(s) beyond {TOL:e} relative:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

/// The paper's sampling: 7200 samples a revolution from α = 0, so the 90° switching angles fall
/// exactly on samples.
#[test]
fn square_switches_on_samples() {
    let cases = [
        Case {
            name: "7200/rev from 0, 1 rev",
            per_rev: 7200.0,
            start: 0.0,
            dir: 1.0,
            jitter: 0.0,
            revs: 1,
        },
        Case {
            name: "7200/rev from 0, clockwise, 3 revs",
            per_rev: 7200.0,
            start: 0.0,
            dir: -1.0,
            jitter: 0.0,
            revs: 3,
        },
    ];
    assert_all(run(&cases, &[Reference::Square]));
}

/// The switching angles fall inside samples' arcs (a start off the grid, and a count of samples a
/// revolution that is not a multiple of 4).
#[test]
fn square_switches_inside_arcs() {
    let cases = [
        Case {
            name: "7200/rev from 0.3 step",
            per_rev: 7200.0,
            start: 0.3 * TAU / 7200.0,
            dir: 1.0,
            jitter: 0.0,
            revs: 1,
        },
        Case {
            name: "6000.7/rev from 200°, clockwise, 3 revs",
            per_rev: 6000.7,
            start: 200.0 * DEG,
            dir: -1.0,
            jitter: 0.0,
            revs: 3,
        },
        Case {
            name: "7659.57/rev from 1.234, 2 revs",
            per_rev: 7659.57,
            start: 1.234,
            dir: 1.0,
            jitter: 0.0,
            revs: 2,
        },
    ];
    assert_all(run(&cases, &[Reference::Square]));
}

/// Sine and cosine references on uniform sampling, both spin directions.
#[test]
fn sine_uniform() {
    let cases = [
        Case {
            name: "7200/rev from 0",
            per_rev: 7200.0,
            start: 0.0,
            dir: 1.0,
            jitter: 0.0,
            revs: 1,
        },
        Case {
            name: "6000.7/rev from 200°, clockwise, 3 revs",
            per_rev: 6000.7,
            start: 200.0 * DEG,
            dir: -1.0,
            jitter: 0.0,
            revs: 3,
        },
    ];
    assert_all(run(&cases, &[Reference::Sine]));
}

/// Arbitrary (jittered, ±30% of a step) sample positions, both references, both directions.
#[test]
fn arbitrary_sample_points() {
    let cases = [
        Case {
            name: "7200/rev jittered ±0.3, 1 rev",
            per_rev: 7200.0,
            start: 0.1,
            dir: 1.0,
            jitter: 0.3,
            revs: 1,
        },
        Case {
            name: "5000.3/rev jittered ±0.3, clockwise, 2 revs",
            per_rev: 5000.3,
            start: 4.0,
            dir: -1.0,
            jitter: 0.3,
            revs: 2,
        },
    ];
    assert_all(run(&cases, &[Reference::Square, Reference::Sine]));
}

/// The mean alone, with a constant 1000× the amplitude, must come back exactly: the mean is
/// fitted jointly, so no imbalance of the references over the samples can leak it.
#[test]
fn large_constant_mean_is_exact() {
    let case = Case {
        name: "jittered",
        per_rev: 7200.0,
        start: 0.7,
        dir: -1.0,
        jitter: 0.3,
        revs: 2,
    };
    let alphas = angles(&case);
    let signal = SIGNALS[2];
    for reference in [Reference::Square, Reference::Sine] {
        let got = demodulate(reference, &signal, &alphas, case.revs);
        let e = errors(&signal, &got);
        assert!(e[2] <= TOL, "{reference:?}: D relative error {:.2e}", e[2]);
    }
}

/// The same demodulation through the north finder's gyro channel: a gyro axis with azimuth offset
/// δ, the test signal on the gyro, a plausible small-tilt signal on the accelerometer (so that the
/// solver accepts the record); `Solution::demodulation.gyro` must hold (a, b, D).
#[test]
fn through_the_north_finder() {
    let beta = magic_skew();
    let mut failures = Vec::new();
    for (dir, start, per_rev, revs) in [(1.0, 0.0, 7200.0, 1u32), (-1.0, 3.3, 6000.7, 2)] {
        for reference in [Reference::Square, Reference::Sine] {
            let signal = Signal {
                d: 1000.0,
                a: 0.8,
                b: -0.6,
                delta: 0.4,
            };
            let site = Site {
                latitude: 30.0 * DEG,
                height: 0.0,
            };
            let g = gravity(site.latitude, 0.0);
            let geometry = Geometry {
                gyro: SensorAxis {
                    skew: beta,
                    azimuth_offset: signal.delta,
                },
                accel: SensorAxis::skewed(beta),
            };
            let config = Config::new(site, geometry, reference).unwrap();
            let case = Case {
                name: "",
                per_rev,
                start,
                dir,
                jitter: 0.0,
                revs,
            };
            let alphas = angles(&case);
            let samples = alphas.iter().enumerate().map(|(k, &alpha)| Sample {
                time: k as f64 * 0.01,
                encoder: alpha.rem_euclid(TAU),
                gyro: signal.value(alpha),
                accel: g * beta.sin() * 0.02 * alpha.cos() + g * beta.cos(),
            });
            let sol = NorthFinder::run(config, samples).unwrap();
            assert_eq!(sol.demodulation.revolutions, revs);
            let e = errors(&signal, &sol.demodulation.gyro);
            if e.iter().any(|&x| !within(x, TOL)) {
                failures.push(format!(
                    "{per_rev}/rev dir {dir} {reference:?}: relative errors a {:.2e}, b {:.2e}, \
                     D {:.2e}",
                    e[0], e[1], e[2]
                ));
            }
        }
    }
    assert_all(failures);
}

/// The band-pass resonator: unit gain and zero phase at its centre (the constant-peak
/// design), zero output for a constant input from its steady start, and a sinusoid at the
/// centre passed unchanged once the start has rung down (9 time constants: e⁻⁹ of it left).
#[test]
fn bandpass_resonator_at_its_centre() {
    use northfinder_core::bandpass::Resonator;
    let (f0, fs, q) = (5.0 / 360.0, 100.0, 1.0);
    let mut r = Resonator::new(f0, fs, q, 3.7);
    let (gain, phase) = r.response(f0, fs);
    // To round-off, amplified by the near-cancelling denominator (≈ 1/ω₀² ≈ 1.3e6 × ε).
    assert!(
        (gain - 1.0).abs() < 1e-9 && phase.abs() < 1e-9,
        "{gain} {phase}"
    );
    let (g3, _) = r.response(3.0 * f0, fs);
    // |H(3f₀)| = 1/√(1 + Q²(3 − 1/3)²) = 0.351 (the analog prototype; the digital one agrees to
    // (ω₀)² ≈ 1e-6 here).
    assert!(
        (g3 - 1.0 / (1.0 + (3.0f64 - 1.0 / 3.0).powi(2)).sqrt()).abs() < 1e-4,
        "{g3}"
    );
    for _ in 0..1000 {
        assert!(r.step(3.7).abs() < 1e-15);
    }
    let tau = q / (std::f64::consts::PI * f0);
    let settle = (9.0 * tau * fs) as usize;
    let mut r = Resonator::new(f0, fs, q, 0.0);
    let x = |k: usize| (std::f64::consts::TAU * f0 * k as f64 / fs + 0.4).cos();
    let mut worst: f64 = 0.0;
    for k in 0..settle + 20_000 {
        let y = r.step(x(k));
        if k > settle {
            worst = worst.max((y - x(k)).abs());
        }
    }
    assert!(worst < 2e-4, "residual {worst}");
}

/// Rows missing (a gap of a tenth of a revolution, and every 7th sample of another stretch):
/// still exact, for both references, both directions.
#[test]
fn gaps_cost_nothing_on_a_noise_free_signal() {
    let mut failures = Vec::new();
    for (dir, start) in [(1.0, 0.0), (-1.0, 2.1)] {
        let case = Case {
            name: "gaps",
            per_rev: 7200.0,
            start,
            dir,
            jitter: 0.0,
            revs: 2,
        };
        let alphas = angles(&case);
        let keep = |k: usize| {
            !(3000..3720).contains(&k) && (!(9000..11000).contains(&k) || k.is_multiple_of(7))
        };
        for reference in [Reference::Square, Reference::Sine] {
            for signal in &SIGNALS {
                let e = errors(
                    signal,
                    &demodulate_kept(reference, signal, &alphas, 2, keep),
                );
                if e.iter().any(|&x| !within(x, TOL)) {
                    failures.push(format!("{reference:?} dir {dir} D={}: {e:?}", signal.d));
                }
            }
        }
    }
    assert_all(failures);
}

/// On uniform whole revolutions the fit is the classic lock-in: `I = (2/n)·Σ y·cos α` for the
/// sine (to round-off), and the paper's `I = (π/2)·(1/n)·Σ (y − ȳ)·ρ_c` for the square wave, to
/// the O(h²) of its discretisation (Σ ρ_c·cos α = 2n/π only in the limit: 2·10⁻⁷ at 7200 a
/// revolution), on a signal with noise-like content at other frequencies too.
#[test]
fn uniform_whole_revolutions_are_the_classic_lock_in() {
    let n = 7200usize;
    let alphas: Vec<f64> = (0..n).map(|k| 0.3 + TAU * k as f64 / n as f64).collect();
    let mut rng = Rng::new(17);
    let y: Vec<f64> = alphas
        .iter()
        .map(|a| 4.0 + 0.7 * a.cos() - 0.2 * a.sin() + rng.normal())
        .collect();
    for reference in [Reference::Sine, Reference::Square] {
        let lockin = Lockin {
            reference,
            phase: 0.0,
        };
        let (mut normal, mut values) = (Normal::default(), Values::default());
        let mut classic = 0.0;
        let mean = y.iter().sum::<f64>() / n as f64;
        let h = 0.5 * TAU / n as f64;
        for (a, v) in alphas.iter().zip(&y) {
            let b = lockin.basis(*a, h, 0.0);
            normal.add_basis(&b, false);
            values.add_reading(&b, *v);
            classic += (v - mean) * b.r[1];
        }
        let classic = match reference {
            Reference::Sine => 2.0 * classic / n as f64,
            _ => std::f64::consts::FRAC_PI_2 * classic / n as f64,
        };
        let fit = lockin.demodulate(&normal, &values, false).unwrap();
        let tol = match reference {
            Reference::Sine => 1e-12,
            _ => 1e-6,
        };
        let got = fit.demodulated.in_phase;
        assert!(
            (got - classic).abs() < tol * classic.abs(),
            "{reference:?}: fit {got} classic {classic}"
        );
        // White noise of unit variance: σ_I = √(2/n) for the sine, π/(2√2) times it for the
        // square wave, whose four samples a revolution that straddle a switch carry |ρ| < 1:
        // Σρ² falls short of n by at most 4, the σ by at most 2/n relative (2.8·10⁻⁴).
        let (si, sq) = lockin.noise(&normal, &fit, 1.0);
        let (want, tol) = match reference {
            Reference::Sine => ((2.0 / n as f64).sqrt(), 1e-9),
            _ => (
                (2.0 / n as f64).sqrt() * std::f64::consts::PI / (2.0 * 2f64.sqrt()),
                2.0 / n as f64,
            ),
        };
        for s in [si, sq] {
            assert!(
                (s / want - 1.0).abs() < tol,
                "{reference:?}: σ {s} against {want}"
            );
        }
    }
}
