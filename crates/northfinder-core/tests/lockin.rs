//! The angle-domain lock-in (DESIGN.md §4) on s(α) = D + a·cos(α+δ) + b·sin(α+δ).
//!
//! Expected values are the signal's own (a, b, D): over whole revolutions
//! I = (1/(mπ))∫s cos, Q = (1/(mπ))∫s sin, D = (1/(2πm))∫s are exactly a, b and D for the sine
//! reference, and (π/4m)∫s·sgn(cos), (π/4m)∫s·sgn(sin) are exactly a, b for the square reference
//! (∫cos·sgn(cos) = 4 per revolution, ∫sin·sgn(cos) = 0). The pieces fed to the lock-in are built
//! here, independently of the finder: each sample's arc runs half-way to its neighbours and is
//! clipped to the window of m whole revolutions starting at the first arc's start.

mod common;

use std::f64::consts::TAU;

use common::*;
use northfinder_core::lockin::{Demodulated, Local, Lockin, LockinSums, Piece};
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
    fn slope(&self, alpha: f64) -> f64 {
        let x = alpha + self.delta;
        -self.a * x.sin() + self.b * x.cos()
    }
    fn curvature(&self, alpha: f64) -> f64 {
        self.d - self.value(alpha)
    }
    fn amplitude(&self) -> f64 {
        self.a.hypot(self.b)
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Slope {
    /// The signal's analytic first and second derivatives.
    Exact,
    /// The derivatives of the parabola through the sample and its two neighbours (Lagrange
    /// three-point formulas on non-uniform points; the nearest inner triple at the ends).
    Central,
}

/// First and second derivative at x₁ of the parabola through (x₀, f₀), (x₁, f₁), (x₂, f₂):
/// with h₁ = x₁ − x₀, h₂ = x₂ − x₁,
/// `f' = −h₂/(h₁(h₁+h₂))·f₀ + (h₂−h₁)/(h₁h₂)·f₁ + h₁/(h₂(h₁+h₂))·f₂` and
/// `f'' = 2·[f₀/(h₁(h₁+h₂)) − f₁/(h₁h₂) + f₂/(h₂(h₁+h₂))]`, evaluated at x (x₀, x₁ or x₂) by
/// moving along the parabola: f'(x) = f'(x₁) + f''·(x − x₁).
fn parabola(x: [f64; 3], f: [f64; 3], at: f64) -> (f64, f64) {
    let (h1, h2) = (x[1] - x[0], x[2] - x[1]);
    let d1 =
        -h2 / (h1 * (h1 + h2)) * f[0] + (h2 - h1) / (h1 * h2) * f[1] + h1 / (h2 * (h1 + h2)) * f[2];
    let d2 = 2.0 * (f[0] / (h1 * (h1 + h2)) - f[1] / (h1 * h2) + f[2] / (h2 * (h1 + h2)));
    (d1 + d2 * (at - x[1]), d2)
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

/// Feeds the lock-in one piece per sample (clipped to the window) and demodulates.
fn demodulate(
    reference: Reference,
    signal: &Signal,
    alphas: &[f64],
    revs: u32,
    slope: Slope,
) -> Demodulated {
    let lockin = Lockin {
        reference,
        phase: signal.delta,
    };
    let n = alphas.len();
    let dir = (alphas[1] - alphas[0]).signum();
    // Progress coordinate p = dir·(α − origin), window p ∈ [0, 2π·revs].
    let origin = alphas[0] - 0.5 * (alphas[1] - alphas[0]);
    let end = TAU * f64::from(revs);
    let mut sums = LockinSums::default();
    for k in 0..n {
        let lo = if k == 0 {
            origin
        } else {
            0.5 * (alphas[k - 1] + alphas[k])
        };
        let hi = if k + 1 == n {
            alphas[k] + 0.5 * (alphas[k] - alphas[k - 1])
        } else {
            0.5 * (alphas[k] + alphas[k + 1])
        };
        let (p_lo, p_hi) = (dir * (lo - origin), dir * (hi - origin));
        let (u, v) = (p_lo.max(0.0), p_hi.min(end));
        if v <= u {
            continue;
        }
        let value = signal.value(alphas[k]);
        let local = match slope {
            Slope::Exact => Local {
                value,
                slope: signal.slope(alphas[k]),
                curvature: signal.curvature(alphas[k]),
            },
            Slope::Central => {
                let i = k.clamp(1, n - 2);
                let x = [alphas[i - 1], alphas[i], alphas[i + 1]];
                let (d1, d2) = parabola(x, x.map(|a| signal.value(a)), alphas[k]);
                Local {
                    value,
                    slope: d1,
                    curvature: d2,
                }
            }
        };
        let piece = Piece {
            from: origin + dir * u,
            to: origin + dir * v,
            centre: alphas[k],
        };
        lockin.accumulate(&mut sums, &piece, &local, None);
    }
    lockin.demodulate(&sums)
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

/// Runs every signal of `SIGNALS` through every case with both references and both slopes;
/// returns a report of the cases beyond `TOL` (empty when all pass).
fn run(cases: &[Case], references: &[Reference]) -> Vec<String> {
    let mut failures = Vec::new();
    for case in cases {
        let alphas = angles(case);
        for &reference in references {
            for signal in &SIGNALS {
                for slope in [Slope::Central, Slope::Exact] {
                    let got = demodulate(reference, signal, &alphas, case.revs, slope);
                    let e = errors(signal, &got);
                    if e.iter().any(|&x| !within(x, TOL)) {
                        failures.push(format!(
                            "{} {reference:?} {slope:?} D={} a={} b={} δ={}: relative errors \
                             a {:.2e}, b {:.2e}, D {:.2e}",
                            case.name, signal.d, signal.a, signal.b, signal.delta, e[0], e[1], e[2]
                        ));
                    }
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

/// The mean alone, with a constant 1000× the amplitude, must come back exactly: the trapezoid-like
/// quadrature of a constant is exact on any sampling, and the window is whole revolutions.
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
        let got = demodulate(reference, &signal, &alphas, case.revs, Slope::Central);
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

/// The square wave's quadrant shortcut ([`Lockin::moments_within`], [`Lockin::accumulate_within`])
/// against the general search ([`Lockin::moments`], [`Lockin::accumulate_moments`]): for pieces
/// anywhere on the circle (negative, unwrapped far out, either order, ending on a switch), a
/// piece inside the quadrant gives the same moments and the same sums to the bit, and a piece
/// that leaves it is refused.
#[test]
fn quadrant_shortcut_is_the_search_to_the_bit() {
    use std::f64::consts::FRAC_PI_2;
    // xorshift64*: a fixed, dependency-free stream of test angles.
    let mut state = 0x9E37_79B9_7F4A_7C15_u64;
    let mut uniform = move || {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        (state.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut inside, mut outside) = (0, 0);
    for phase in [0.0, 0.3, -1.2, FRAC_PI_2, 2.5] {
        let lockin = Lockin {
            reference: Reference::Square,
            phase,
        };
        for _ in 0..4000 {
            let centre = (uniform() - 0.5) * 2000.0;
            let width = 1e-4 + uniform() * 0.3;
            let (lo, hi) = (centre - width * uniform(), centre + width * uniform());
            // One in four ends exactly on a switch.
            let hi = if uniform() < 0.25 {
                let k = ((hi + phase) / FRAC_PI_2).floor();
                k * FRAC_PI_2 - phase
            } else {
                hi
            };
            if hi <= lo {
                continue;
            }
            let piece = if uniform() < 0.5 {
                Piece {
                    from: lo,
                    to: hi,
                    centre,
                }
            } else {
                Piece {
                    from: hi,
                    to: lo,
                    centre,
                }
            };
            let quadrant = lockin
                .quadrant(if uniform() < 0.5 { lo } else { hi })
                .unwrap();
            let general = lockin.moments(&piece);
            let s = Local {
                value: uniform() - 0.5,
                slope: uniform() - 0.5,
                curvature: uniform() - 0.5,
            };
            match lockin.moments_within(&quadrant, &piece) {
                Some(w) => {
                    inside += 1;
                    assert_eq!(w.moments(), general, "{piece:?} at phase {phase}");
                    for tau in [None, Some(3.5)] {
                        let (mut a, mut b) = (LockinSums::default(), LockinSums::default());
                        a.mean = 0.25;
                        b.mean = 0.25;
                        lockin.accumulate_within(&mut a, &w, &s, tau);
                        lockin.accumulate_moments(&mut b, &general, &s, tau);
                        assert_eq!(a, b, "{piece:?} at phase {phase}");
                    }
                }
                None => {
                    outside += 1;
                    // Refused: the piece leaves the quadrant (its ends are in different
                    // quadrants, or its low end is not in this one).
                    let q = |x: f64| ((x + phase) * std::f64::consts::FRAC_2_PI).floor();
                    let k = q(lo.min(hi));
                    let same = lockin.quadrant(lo).unwrap() == quadrant;
                    let ends_in_k = (k + 1.0) * FRAC_PI_2 >= hi + phase;
                    assert!(!(same && ends_in_k), "{piece:?} refused at phase {phase}");
                }
            }
        }
    }
    // Both branches are exercised.
    assert!(
        inside > 1000 && outside > 1000,
        "{inside} inside, {outside} outside"
    );
}
