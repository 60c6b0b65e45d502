//! Hand-derived checks of `Midpoints`: RLG angle increments turned into samples at the middle of
//! their intervals.
//!
//! Notation: row k is taken at t_k and carries the encoder angle α_k, the accelerometer reading
//! a_k and Δθ_k = ∫_{t_{k−1}}^{t_k} ω(t) dt, the angle over the interval that ends at t_k. The
//! converter gives, for every row k (row −1 being row 1 mirrored about row 0:
//! t_{−1} = t_0 − (t_1 − t_0), α_{−1} = α_0 − d_1, a_{−1} = 2a_0 − a_1),
//!
//! `t̄_k = (t_{k−1} + t_k)/2,  ᾱ_k = α_{k−1} + d_k/2,  ω̄_k = Δθ_k/(t_k − t_{k−1}),
//!  ā_k = (a_{k−1} + a_k)/2`,
//!
//! d_k = α_k − α_{k−1} the short way round. Every expected value below is derived from these by
//! hand, not by calling the crate.

use std::f64::consts::TAU;

use northfinder_core::error::Quantity;
use northfinder_core::finder::MAX_STEP;
use northfinder_core::increments::Midpoints;
use northfinder_core::{Config, Error, Geometry, NorthFinder, Reference, Sample, SensorAxis, Site};

/// A row at `time` with increment `dtheta`; the encoder advances with time (1 rad/s from 10 rad)
/// and the accelerometer reads −time, so that a midpoint's tags show where it was interpolated.
fn row(time: f64, dtheta: f64) -> Sample {
    Sample {
        time,
        encoder: 10.0 + time,
        gyro: dtheta,
        accel: -time,
    }
}

/// Non-uniform row times: steps cycling through 7, 13, 9, 11, 5 ms (no two neighbours equal).
fn uneven_times(n: usize) -> Vec<f64> {
    let steps = [7e-3, 13e-3, 9e-3, 11e-3, 5e-3];
    let mut t = 0.25;
    (0..n)
        .map(|k| {
            let now = t;
            t += steps[k % steps.len()];
            now
        })
        .collect()
}

/// The start of row k's interval: t_{k−1}, and for row 0 the mirrored t_0 − (t_1 − t_0).
fn interval_start(times: &[f64], k: usize) -> f64 {
    if k == 0 {
        times[0] - (times[1] - times[0])
    } else {
        times[k - 1]
    }
}

/// Rows whose increments are `angle(t_{k−1}, t_k)`, row 0's over the mirrored interval.
fn increments(times: &[f64], angle: impl Fn(f64, f64) -> f64) -> Vec<Sample> {
    (0..times.len())
        .map(|k| row(times[k], angle(interval_start(times, k), times[k])))
        .collect()
}

fn convert(rows: &[Sample]) -> Vec<Sample> {
    Midpoints::convert(rows.iter().copied())
        .collect::<Result<_, _>>()
        .unwrap()
}

/// Constant rate c: Δθ_k = c·(t_k − t_{k−1}), so ω̄_k = c for every row, row 0 included, whatever
/// the steps. With dyadic times and rate every step of that is exact in f64, so the rate comes
/// back bit for bit, and so do the midpoint times (t_{k−1} + t_k)/2.
#[test]
fn constant_rate_comes_back_exactly() {
    let c = 3.25;
    let times: Vec<f64> = [0.0, 0.125, 0.1875, 0.5, 0.515625, 0.75, 1.0, 1.0625]
        .into_iter()
        .map(|t| t + 4.0)
        .collect();
    let samples = increments(&times, |a, b| c * (b - a));
    let out = convert(&samples);
    assert_eq!(out.len(), times.len());
    for (k, m) in out.iter().enumerate() {
        assert_eq!(m.gyro, c, "midpoint {k}");
        let t_before = interval_start(&times, k);
        assert_eq!(m.time, (t_before + times[k]) / 2.0, "midpoint {k}");
    }

    // With arbitrary steps the quotient rounds: a few ulps of c.
    let times = uneven_times(500);
    let c = 0.087_266_462_599_716_48;
    let samples = increments(&times, |a, b| c * (b - a));
    let out = convert(&samples);
    assert_eq!(out.len(), times.len());
    for m in out {
        assert!(
            (m.gyro - c).abs() <= 8.0 * f64::EPSILON * c,
            "t̄ = {}: rate {} vs {c}",
            m.time,
            m.gyro
        );
    }
}

/// ω(t) = a·cos(νt) with uniform step h. Its increments are
///
/// `Δθ_k = (a/ν)·(sin νt_k − sin νt_{k−1}) = (2a/ν)·cos(ν t̄_k)·sin(νh/2)`
///
/// (the product form is what the test computes, free of the difference's cancellation), so
///
/// `ω̄_k = Δθ_k/h = a · (sin(νh/2)/(νh/2)) · cos(ν t̄_k)`:
///
/// centred on the midpoint t̄_k (no phase error), scaled by sinc(νh/2) = 1 − (νh)²/24 + …, for
/// row 0 too (its increment covers the mirrored interval (t_0 − h, t_0]). The accelerometer reads
/// b·cos(νt_k), and cos x + cos y = 2 cos((x + y)/2)·cos((x − y)/2) gives
///
/// `ā_k = b · cos(νh/2) · cos(ν t̄_k)`  (k ≥ 1),
///
/// while row 0's mirrored a_{−1} = 2a_0 − a_1 exceeds b·cos(ν(t_0 − h)) by
/// 2a_0 − a_1 − b cos(ν(t_0 − h)) = 2b·cos(νt_0)·(1 − cos νh), so
/// `ā_0 = b·cos(νh/2)·cos(ν t̄_0) + b·cos(νt_0)·(1 − cos νh)`.
///
/// Checked with νh large enough (0.3 rad) that the factors, 0.996 and 0.989, are plainly not 1,
/// with the paper's 5 °/s at 100 Hz, and with a slow coarse case.
#[test]
fn cosine_rate_comes_back_at_the_midpoint_with_a_sinc_factor() {
    for (a, nu, h, t0) in [
        (2.0, 30.0, 0.01, 0.37),
        (0.05, 5.0_f64.to_radians(), 0.01, 0.0),
        (1e-4, 1.3, 0.125, -3.0),
    ] {
        let b = 9.8 * a;
        let times: Vec<f64> = (0..400).map(|k| t0 + k as f64 * h).collect();
        let samples: Vec<Sample> = increments(&times, |t_a, t_b| {
            2.0 * a / nu * (nu * (t_a + t_b) / 2.0).cos() * (nu * (t_b - t_a) / 2.0).sin()
        })
        .into_iter()
        .map(|s| Sample {
            accel: b * (nu * s.time).cos(),
            ..s
        })
        .collect();
        let out = convert(&samples);
        assert_eq!(out.len(), times.len());
        let (sinc, cos_half) = ((nu * h / 2.0).sin() / (nu * h / 2.0), (nu * h / 2.0).cos());
        for (k, m) in out.iter().enumerate() {
            let t_before = interval_start(&times, k);
            assert!((m.time - (t_before + times[k]) / 2.0).abs() < 1e-14);
            // The times are t0 + k·h rounded; use the actual interval.
            let half = (times[k] - t_before) / 2.0;
            let want = a * (nu * half).sin() / (nu * half) * (nu * m.time).cos();
            assert!(
                (m.gyro - want).abs() < 1e-13 * a,
                "a = {a}, ν = {nu}, h = {h}, k = {k}: {} vs {want}",
                m.gyro
            );
            // And the nominal formula at the nominal midpoint, to the times' own round-off.
            let mid = t0 + (k as f64 - 0.5) * h;
            let nominal = a * sinc * (nu * mid).cos();
            assert!(
                (m.gyro - nominal).abs() < 1e-11 * a,
                "k = {k}: {} vs {nominal}",
                m.gyro
            );
            let accel = if k == 0 {
                b * cos_half * (nu * mid).cos() + b * (nu * t0).cos() * (1.0 - (nu * h).cos())
            } else {
                b * cos_half * (nu * mid).cos()
            };
            assert!(
                (m.accel - accel).abs() < 1e-11 * b,
                "k = {k}: accel {} vs {accel}",
                m.accel
            );
        }
    }
}

/// Linear signals come back exactly at the midpoint whatever the steps: the mean of b + c·t over
/// (t_{k−1}, t_k] is b + c·t̄_k, the average of a linear accelerometer reading at the two ends is
/// its value at t̄_k, and for row 0 the mirrored row −1 lies on the same line (t_{−1} and a_{−1}
/// are both extrapolated by the first step), so midpoint 0 is exact too. The encoder, linear in
/// time here, reads α(t̄_k) = (α_{k−1} + α_k)/2.
#[test]
fn uneven_steps_give_the_values_at_mid_interval() {
    let times = uneven_times(300);
    let (b, c) = (0.2, -1.5);
    // ∫_{t_a}^{t_b} (b + c t) dt = (t_b − t_a)·(b + c·(t_a + t_b)/2).
    let samples = increments(&times, |t_a, t_b| (t_b - t_a) * (b + c * (t_a + t_b) / 2.0));
    let out = convert(&samples);
    assert_eq!(out.len(), times.len());
    for (k, m) in out.iter().enumerate() {
        let t_before = interval_start(&times, k);
        let mid = (t_before + times[k]) / 2.0;
        assert!((m.time - mid).abs() < 1e-15, "k = {k}");
        assert!(
            (m.gyro - (b + c * mid)).abs() < 1e-14,
            "k = {k}: {} vs {}",
            m.gyro,
            b + c * mid
        );
        assert!((m.accel + mid).abs() < 1e-15, "k = {k}: accel {}", m.accel);
        assert!(
            (m.encoder - (10.0 + mid)).abs() < 4e-15,
            "k = {k}: encoder {}",
            m.encoder
        );
        // The row's own instant is half a step later: 3.5, 6.5, 4.5, 5.5, 2.5 ms.
        if k > 0 {
            assert!((times[k] - m.time - (times[k] - times[k - 1]) / 2.0).abs() < 1e-15);
        }
    }
}

/// Row 0 has no predecessor: row −1 is row 1 mirrored about it. On hand values (all dyadic, so
/// exact): rows at t = 2, 2.25, 2.375 with α = 1, 1.5, 1.75, Δθ = 0.5, 0.75, 0.25 and
/// a = 3, 4, 7 give
///
/// - midpoint 0: t̄ = 2 − 0.25/2 = 1.875, ᾱ = 1 − 0.5/2 = 0.75, ω̄ = 0.5/0.25 = 2,
///   ā = (a_{−1} + a_0)/2 = (2 + 3)/2 = 2.5;
/// - midpoint 1: 2.125, 1.25, 0.75/0.25 = 3, 3.5;
/// - midpoint 2: 2.3125, 1.625, 0.25/0.125 = 2, 5.5.
///
/// Row 0's increment enters midpoint 0 only. Clockwise (α = 1, 0.5, 0.25) the encoder mirrors
/// the same way: ᾱ_0 = 1 + 0.25 = 1.25.
#[test]
fn first_sample_is_mirrored() {
    let rows = [
        (2.0, 1.0, 0.5, 3.0),
        (2.25, 1.5, 0.75, 4.0),
        (2.375, 1.75, 0.25, 7.0),
    ]
    .map(|(time, encoder, gyro, accel)| Sample {
        time,
        encoder,
        gyro,
        accel,
    });
    let want = [
        (1.875, 0.75, 2.0, 2.5),
        (2.125, 1.25, 3.0, 3.5),
        (2.3125, 1.625, 2.0, 5.5),
    ]
    .map(|(time, encoder, gyro, accel)| Sample {
        time,
        encoder,
        gyro,
        accel,
    });
    assert_eq!(convert(&rows), want);

    let mut changed = rows;
    changed[0].gyro = 123.0;
    let out = convert(&changed);
    assert_eq!(out[0].gyro, 123.0 / 0.25);
    assert_eq!(out[1..], want[1..]);

    let mut clockwise = rows;
    for (r, a) in clockwise.iter_mut().zip([1.0, 0.5, 0.25]) {
        r.encoder = a;
    }
    let encoders: Vec<f64> = convert(&clockwise).iter().map(|m| m.encoder).collect();
    assert_eq!(encoders, [1.25, 0.75, 0.375]);
}

/// n rows in, n midpoints out; none for a single row (its interval and encoder step are unknown
/// without a second). Streaming: row 0 is held, row 1 lets out midpoints 0 and 1, every later row
/// its own midpoint, which is computed from it and its predecessor only.
#[test]
fn n_rows_give_n_midpoints() {
    for n in 0usize..7 {
        let times: Vec<f64> = (0..n).map(|k| k as f64 * 0.5).collect();
        let rows: Vec<Sample> = times.iter().map(|&t| row(t, 0.5)).collect();
        let want = if n >= 2 { n } else { 0 };
        assert_eq!(convert(&rows).len(), want, "n = {n}");
    }

    let times = uneven_times(50);
    let rows: Vec<Sample> = times
        .iter()
        .enumerate()
        .map(|(k, &t)| row(t, (k as f64 + 1.0) * 1e-3))
        .collect();
    let mut converter = Midpoints::new();
    let mut out = Vec::new();
    for (k, &r) in rows.iter().enumerate() {
        let emitted = converter.push(r).unwrap();
        let want = match k {
            0 => 0,
            1 => 2,
            _ => 1,
        };
        assert_eq!(emitted.len(), want, "push of row {k}");
        out.extend(emitted);
        assert_eq!(out.len(), k + 1 - usize::from(k == 0), "after row {k}");
        assert_eq!(converter.rows(), k + 1);
    }
    for (k, m) in out.iter().enumerate().skip(1) {
        let dt = times[k] - times[k - 1];
        assert_eq!(m.time, times[k - 1] + dt / 2.0);
        assert_eq!(m.gyro, rows[k].gyro / dt);
        assert_eq!(m.accel, (rows[k - 1].accel + rows[k].accel) / 2.0);
    }
    assert_eq!(out, convert(&rows));
}

/// A wrapped encoder (readings in [0, 2π)) gives the same midpoints as the unwrapped one, modulo
/// 2π: d_k is the step the short way round, so the midpoint across the 2π → 0 jump is half-way
/// along the step (just above 2π or just below 0, on the previous reading's branch), not half-way
/// round the circle. Both spin directions, and a row landing on 2π itself.
#[test]
fn wrapped_encoder_steps_the_short_way_across_two_pi() {
    for (start, step) in [(TAU - 0.0125, 0.005), (0.0125, -0.005), (TAU - 0.01, 0.005)] {
        let n = 9;
        let times: Vec<f64> = (0..n).map(|k| k as f64 * 0.01).collect();
        let unwrapped: Vec<Sample> = (0..n)
            .map(|k| Sample {
                time: times[k],
                encoder: start + k as f64 * step,
                gyro: 1e-4,
                accel: 9.8,
            })
            .collect();
        let wrapped: Vec<Sample> = unwrapped
            .iter()
            .map(|s| Sample {
                encoder: s.encoder.rem_euclid(TAU),
                ..*s
            })
            .collect();
        assert!(wrapped
            .windows(2)
            .any(|w| (w[1].encoder - w[0].encoder).abs() > 6.0));
        let (u, w) = (convert(&unwrapped), convert(&wrapped));
        assert_eq!(w.len(), n);
        for k in 0..n {
            // Half-way along the short step from the previous reading (mirrored for k = 0).
            let (before, d) = if k == 0 {
                (wrapped[0].encoder, -step)
            } else {
                (wrapped[k - 1].encoder, step)
            };
            let want = before + d / 2.0;
            assert!(
                (w[k].encoder - want).abs() < 1e-14,
                "start {start}, step {step}, k = {k}: {} vs {want}",
                w[k].encoder
            );
            let diff = (w[k].encoder - u[k].encoder).rem_euclid(TAU);
            assert!(diff.min(TAU - diff) < 1e-14, "k = {k}: {diff}");
            assert_eq!(
                (w[k].time, w[k].gyro, w[k].accel),
                (u[k].time, u[k].gyro, u[k].accel)
            );
        }
    }
}

/// The arcs the north finder gives the midpoints (half-way to each neighbour, the neighbouring
/// step mirrored at the ends: finder.rs), worked out by hand from ᾱ_k = (α_{k−1} + α_k)/2:
///
/// - first edge ᾱ_0 − (ᾱ_1 − ᾱ_0)/2 = α_0 − d_1 = α_{−1} (since ᾱ_1 − ᾱ_0 = (d_0 + d_1)/2 = d_1),
/// - interior edges (ᾱ_k + ᾱ_{k+1})/2 = α_k + (d_{k+1} − d_k)/4,
/// - last edge ᾱ_{n−1} + (ᾱ_{n−1} − ᾱ_{n−2})/2 = α_{n−1} + (d_{n−2} − d_{n−1})/4.
///
/// For uniform steps: midpoint k's arc is [α_{k−1}, α_k], and the arcs tile [α_{−1}, α_{n−1}],
/// n·dα, as a rate record of the same rows covers [α_0 − dα/2, α_{n−1} + dα/2].
#[test]
fn midpoint_arcs_tile_the_rows_intervals() {
    let arcs = |m: &[Sample]| -> Vec<(f64, f64)> {
        let n = m.len();
        let a: Vec<f64> = m.iter().map(|s| s.encoder).collect();
        (0..n)
            .map(|k| {
                let lo = if k == 0 {
                    a[0] - (a[1] - a[0]) / 2.0
                } else {
                    (a[k - 1] + a[k]) / 2.0
                };
                let hi = if k == n - 1 {
                    a[k] + (a[k] - a[k - 1]) / 2.0
                } else {
                    (a[k] + a[k + 1]) / 2.0
                };
                (lo, hi)
            })
            .collect()
    };

    // Uniform dyadic steps: exact.
    let dalpha = 1.0 / 64.0;
    let rows: Vec<Sample> = (0..40)
        .map(|k| Sample {
            time: k as f64 / 128.0,
            encoder: 0.5 + k as f64 * dalpha,
            gyro: 1e-5,
            accel: 9.8,
        })
        .collect();
    let out = convert(&rows);
    let arcs_uniform = arcs(&out);
    for (k, &(lo, hi)) in arcs_uniform.iter().enumerate() {
        let before = if k == 0 {
            rows[0].encoder - dalpha
        } else {
            rows[k - 1].encoder
        };
        assert_eq!((lo, hi), (before, rows[k].encoder), "arc {k}");
    }
    let covered: f64 = arcs_uniform.iter().map(|(lo, hi)| hi - lo).sum();
    assert_eq!(covered, rows.len() as f64 * dalpha);

    // Uneven steps: the edges move by a quarter of the change of step, the first not at all.
    let times = uneven_times(60);
    let rows: Vec<Sample> = times.iter().map(|&t| row(t, 1e-5)).collect();
    let out = convert(&rows);
    let a: Vec<f64> = rows.iter().map(|r| r.encoder).collect();
    let d = |k: usize| a[k] - a[k - 1];
    let n = rows.len();
    let got = arcs(&out);
    assert!((got[0].0 - (a[0] - d(1))).abs() < 1e-14);
    for k in 0..n - 1 {
        let want = a[k] + (d(k + 1) - if k == 0 { d(1) } else { d(k) }) / 4.0;
        assert!((got[k].1 - want).abs() < 1e-14, "edge after {k}");
        assert_eq!(got[k].1, got[k + 1].0);
    }
    let last = a[n - 1] + (d(n - 2) - d(n - 1)) / 4.0;
    assert!((got[n - 1].1 - last).abs() < 1e-14);
}

/// End to end: 7200 rows of 0.05° at 100 Hz are exactly one revolution, and the north finder
/// fed their midpoints uses all of it and every sample (a rate record of the same rows does the
/// same); 7199 rows are one sample short. 14 400 rows are two.
#[test]
fn a_record_of_whole_revolutions_keeps_them_all() {
    let axis = SensorAxis::PAPER;
    let config = Config::new(
        Site {
            latitude: 0.5,
            height: 0.0,
        },
        Geometry {
            gyro: axis,
            accel: axis,
        },
        Reference::Sine,
    )
    .unwrap();
    let step = 0.05_f64.to_radians();
    let rows = |n: usize| -> Vec<Sample> {
        (0..n)
            .map(|k| Sample {
                time: k as f64 * 0.01,
                encoder: (k as f64 * step).rem_euclid(TAU),
                // The spin's cos β·ω: one row's angle.
                gyro: 0.577 * step,
                accel: 5.0 + 0.1 * (k as f64 * step).cos(),
            })
            .collect()
    };
    for revolutions in [1u32, 2] {
        let n = 7200 * revolutions as usize;
        let s = NorthFinder::run(config, convert(&rows(n))).unwrap();
        assert_eq!(s.demodulation.revolutions, revolutions);
        assert_eq!(s.demodulation.samples_used, n);
        assert_eq!(s.demodulation.first_sample, 0);
    }
    match NorthFinder::run(config, convert(&rows(7199))) {
        Err(Error::TooFewRevolutions { revolutions, .. }) => {
            assert!(
                (revolutions - 7199.0 / 7200.0).abs() < 1e-9,
                "{revolutions}"
            );
        }
        other => panic!("{other:?}"),
    }
}

/// No angle is lost: ω̄_k·Δt_k = Δθ_k for every row (Δt_0 = t_1 − t_0, the mirrored interval), so
/// Σ ω̄_k·Δt_k = Σ Δθ_k over all n rows, each increment entering exactly one sample. Checked with
/// arbitrary increments, of both signs, and uneven steps.
#[test]
fn angle_is_conserved() {
    let times = uneven_times(1001);
    let mut x: u64 = 0x2545_f491_4f6c_dd1d;
    let rows: Vec<Sample> = times
        .iter()
        .map(|&t| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            row(t, (x >> 11) as f64 / (1u64 << 53) as f64 - 0.3)
        })
        .collect();
    let out = convert(&rows);
    let weighted: f64 = out
        .iter()
        .enumerate()
        .map(|(k, m)| m.gyro * (times[k] - interval_start(&times, k)))
        .sum();
    let total: f64 = rows.iter().map(|s| s.gyro).sum();
    let scale: f64 = rows.iter().map(|s| s.gyro.abs()).sum();
    assert!(
        (weighted - total).abs() < 1e-13 * scale,
        "Σ ω̄_k Δt_k = {weighted}, want {total}"
    );
}

/// Faults that the midpoints would blur are caught on the row and name it: a turn back by more
/// than 2° still gives advancing midpoints on average, a stalled encoder advancing ones at its
/// start. Also non-finite values, time not increasing and a step over `MAX_STEP`; errors stop
/// `convert`.
#[test]
fn row_faults_are_named_by_row() {
    let times: Vec<f64> = (0..60).map(|k| k as f64 * 0.01).collect();
    let rows: Vec<Sample> = times.iter().map(|&t| row(t, 1e-4)).collect();
    let first_error = |rows: &[Sample]| -> Error {
        let results: Vec<_> = Midpoints::convert(rows.iter().copied()).collect();
        let errors: Vec<&Error> = results.iter().filter_map(|r| r.as_ref().err()).collect();
        assert_eq!(errors.len(), 1);
        assert!(
            results.last().unwrap().is_err(),
            "convert stops at the error"
        );
        *errors[0]
    };
    for bad in [1, 2, 7, 19] {
        let mut r = rows.clone();
        r[bad].time = r[bad - 1].time;
        assert_eq!(first_error(&r), Error::TimeNotIncreasing { index: bad });

        let mut r = rows.clone();
        r[bad].encoder = r[bad - 1].encoder + 1.5 * MAX_STEP;
        match first_error(&r) {
            Error::EncoderStepTooLarge { index, step } => {
                assert_eq!(index, bad);
                assert!((step - 1.5 * MAX_STEP).abs() < 1e-14, "{step}");
            }
            e => panic!("{e:?}"),
        }
    }
    for bad in [25, 40] {
        // A turn back by 2.3° (once the direction is known, after 1°): the midpoints around it
        // would still advance on average.
        let mut r = rows.clone();
        for row in &mut r[bad..] {
            row.encoder -= 0.05;
        }
        assert_eq!(first_error(&r), Error::EncoderReversed { index: bad });
    }
    // A stalled encoder: 1001 rows that repeat a reading.
    let mut r = rows.clone();
    r.extend(std::iter::repeat_n(rows[1], 1100));
    let n = rows.len();
    for (k, row) in r.iter_mut().enumerate().skip(n) {
        row.time = rows[n - 1].time + 0.01 * (k - n + 1) as f64;
        row.encoder = rows[n - 1].encoder;
    }
    assert_eq!(first_error(&r), Error::EncoderStalled { index: n + 1000 });
    for bad in [0, 1, 10] {
        for quantity in [
            Quantity::Time,
            Quantity::Encoder,
            Quantity::Gyro,
            Quantity::Accel,
        ] {
            let mut r = rows.clone();
            let v = &mut r[bad];
            *match quantity {
                Quantity::Time => &mut v.time,
                Quantity::Encoder => &mut v.encoder,
                Quantity::Gyro => &mut v.gyro,
                _ => &mut v.accel,
            } = f64::INFINITY;
            assert_eq!(
                first_error(&r),
                Error::NonFinite {
                    index: bad,
                    quantity
                }
            );
        }
    }
}
