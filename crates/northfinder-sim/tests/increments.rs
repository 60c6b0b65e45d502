//! Increment records: the same physical gyro signal recorded as rates and as angle increments
//! must give the same solution, and stamping Δθ_k/Δt at t_k (the wrong way) must not.
//!
//! The rate record is the simulator's, noise-free. The increment record is made here from the
//! same signal: the platform angle is α(t) = α₀ + ω·t (an ideal, steady platform, as the
//! simulator has it with its defaults), and the gyro reads the core's forward model plus its
//! drift, g(α) = u(α)·(W + ω·e_z) + d. u(α) is a constant plus a once-per-revolution sinusoid,
//! so
//!
//! `g(α) = A + s(α)`,  `A = (g(α) + g(α + π))/2`  (u(α) + u(α + π) = 2 cos β · e_z),
//!
//! with s a sinusoid of unit frequency in α. For any such s, with m the middle and 2c the width
//! of an interval, `∫_{m−c}^{m+c} s(α) dα = 2 sin(c)·s(m)` (∫ sin = cos(m−c) − cos(m+c) =
//! 2 sin m sin c, ∫ cos = 2 cos m sin c). With dα = ω dt the increment over (t_{k−1}, t_k] is
//! therefore, exactly,
//!
//! `Δθ_k = A·Δt + (2 sin(ωΔt/2)/ω) · s(α(t̄_k))`,  t̄_k = (t_{k−1} + t_k)/2
//!
//! (spot-checked against a Simpson rule below). The first row's increment covers (t₀ − Δt, t₀].
//!
//! What the solver then sees, with h = ωΔt (`northfinder_core::increments`' docs): one midpoint
//! sample per row, at t̄_k with the encoder at α(t̄_k), the gyro Δθ_k/Δt = A + sinc(h/2)·s(α(t̄_k))
//! (the mean over the interval, centred on its middle) and the accelerometer
//! (a_{k−1} + a_k)/2 = A_a + cos(h/2)·s_a(α(t̄_k)) (with ∫ above and cos(m − c) + cos(m + c) =
//! 2 cos c·cos m; row 0's midpoint is extrapolated from rows 0 and 1). The wrong way's Δθ_k/Δt
//! stamped at t_k reads A + sinc(h/2)·s(α_k − h/2) beside the unscaled accelerometer at t_k. The
//! sensor's axis turns with α, u(α) = R_z(α + δ)·u₀, so u(α − ε)·W = u(α)·(R_z(ε)·W): both read
//! like a rate gyro in an Earth rate whose body-horizontal part is scaled by sinc(h/2) and, the
//! wrong way, turned counter-clockwise about body up by ε = h/2.
//!
//! - Turning it by ε: north in the body frame is R_z(ψ)·e_y for azimuth ψ (clockwise from north
//!   to forward), so on a level base the solver finds north at R_z(ψ + ε)·e_y, azimuth ψ + ωΔt/2
//!   with ω signed counter-clockwise positive: +1.5′ at 5 °/s and 100 Hz, negative spinning
//!   clockwise.
//! - Scaling: the gyro's sinusoid by 1 − κ_g (κ_g = 1 − sinc(h/2) ≈ h²/24, 3.2 × 10⁻⁸ at 5 °/s and
//!   100 Hz), the accelerometer's by 1 − κ_a (κ_a = 1 − cos(h/2) ≈ h²/8, 9.5 × 10⁻⁸). The tilt is
//!   read κ_a·(tilt) small: 5.5 × 10⁻⁷° of the clockwise case's −4°, but 1.5 × 10⁻⁵° of 7° at
//!   12 °/s and 50 Hz. The heading is unaffected on a level base only: the solver subtracts the
//!   vertical Earth rate's projection Ω sin φ·sin θ (and ·sin γ), computed from the tilt, from the
//!   measured horizontal W, so with W scaled by 1 − κ_g and sin θ by 1 − κ_a it leaves
//!   (κ_a − κ_g)·Ω sin φ·(tilt) over: a heading error of order (h²/12)·tan φ·(tilt), below
//!   2 × 10⁻⁷° in the first cases but 3 × 10⁻⁵° at 12 °/s and 50 Hz with 7° of pitch and 5° of
//!   roll at 65° of latitude. The gyro drift, which takes W_z from the solved tilt, moves with it
//!   (by −cos β·ΔW_z, 10⁻⁸ to 10⁻⁷ °/h here). The same first-order term makes the wrong way's
//!   shift depart from ωΔt/2 by ~tan φ·(tilt) of itself (7 % at −42.5° with −4° and 3°).
//!
//! `predicted` evaluates the solver's closed form (`northfinder_core::solve`'s docs) on such a
//! modified Earth rate and accelerometer amplitude, so each effect is checked at its size, not
//! only bounded.
//!
//! Increments cover the whole record: n rows give n midpoints whose arcs tile n steps, so a
//! record of exactly N revolutions solves with all N, as its rate record does.

use std::f64::consts::{PI, TAU};

use northfinder_core::earth::EARTH_RATE;
use northfinder_core::increments::Midpoints;
use northfinder_core::model::Inputs;
use northfinder_core::units::DEG;
use northfinder_core::Sample;
use northfinder_sim::scenario::{Scenario, Truth};
use northfinder_sim::simulate::Simulator;
use northfinder_solve::record::GyroOutput;
use northfinder_solve::Method;
use northfinder_solve::Record;

mod common;

const ANGLE_TOL_DEG: f64 = 1e-6;

#[derive(Clone, Copy, Debug)]
struct Case {
    azimuth: f64,
    pitch: f64,
    roll: f64,
    latitude: f64,
    /// Platform rate, °/s, counter-clockwise positive.
    rate: f64,
    start: f64,
    rate_hz: f64,
    duration: f64,
    wrapped: bool,
    gyro_offset: f64,
}

/// The first `FINE` are sampled finely enough, or level enough, that the increment record's
/// heading and tilt match the rate record's within 1e-6°; the last is not (see the module docs).
const CASES: [Case; 4] = [
    // The paper's instrument, two and a half revolutions.
    Case {
        azimuth: 60.0,
        pitch: 1.5,
        roll: -2.0,
        latitude: 30.0,
        rate: 5.0,
        start: 0.0,
        rate_hz: 100.0,
        duration: 180.0,
        wrapped: true,
        gyro_offset: 0.0,
    },
    // Southern hemisphere, clockwise, unwrapped encoder, the gyro's axis turned on the platform.
    Case {
        azimuth: 300.0,
        pitch: -4.0,
        roll: 3.0,
        latitude: -42.5,
        rate: -6.0,
        start: 200.0,
        rate_hz: 100.0,
        duration: 185.0,
        wrapped: false,
        gyro_offset: 25.0,
    },
    // Faster and coarser, 12 °/s at 50 Hz (0.24° a sample), on a level base.
    Case {
        azimuth: 137.0,
        pitch: 0.0,
        roll: 0.0,
        latitude: 65.0,
        rate: 12.0,
        start: -33.0,
        rate_hz: 50.0,
        duration: 70.0,
        wrapped: true,
        gyro_offset: 0.0,
    },
    // The same, tilted: the amplitude factors sinc(h/2) = 1 − 7.3e-7 (gyro) and cos(h/2) =
    // 1 − 2.2e-6 (accelerometer) no longer cancel in the heading, and the tilt reads 2.2e-6 of
    // itself small.
    Case {
        azimuth: 137.0,
        pitch: 7.0,
        roll: 5.0,
        latitude: 65.0,
        rate: 12.0,
        start: -33.0,
        rate_hz: 50.0,
        duration: 70.0,
        wrapped: true,
        gyro_offset: 0.0,
    },
];

/// How many of `CASES`, from the first, must match the rate record's heading and tilt within
/// 1e-6°.
const FINE: usize = 3;

fn scenario(c: &Case) -> Scenario {
    scenario_with_output(c, "rate")
}

/// The case's scenario with the gyro's `output` set to `output` (`rate` or `increments`).
fn scenario_with_output(c: &Case, output: &str) -> Scenario {
    let text = format!(
        "[site]\nlatitude_deg = {}\nheight_m = 120.0\n\
         [vehicle]\nazimuth_deg = {}\npitch_deg = {}\nroll_deg = {}\n\
         [platform]\nrate_deg_s = {}\nstart_deg = {}\n\
         [sampling]\nrate_hz = {}\nduration_s = {}\n\
         [encoder]\nwrapped = {}\n\
         [gyro]\nazimuth_offset_deg = {}\nconstant_drift_deg_h = 0.01\noutput = \"{output}\"\n\
         [accelerometer]\nconstant_bias_ug = 100.0\n",
        c.latitude,
        c.azimuth,
        c.pitch,
        c.roll,
        c.rate,
        c.start,
        c.rate_hz,
        c.duration,
        c.wrapped,
        c.gyro_offset
    );
    Scenario::from_toml(&text, "increments").unwrap()
}

/// The physical gyro signal of a case: g(α) and the platform angle at t.
struct Signal {
    inputs: Inputs,
    truth: Truth,
    alpha0: f64,
    omega: f64,
    dt: f64,
}

impl Signal {
    fn new(c: &Case, truth: &Truth) -> Self {
        Self {
            inputs: Inputs::at(&truth.site, &truth.attitude),
            truth: *truth,
            alpha0: c.start * DEG,
            omega: c.rate * DEG,
            dt: 1.0 / c.rate_hz,
        }
    }

    fn alpha(&self, t: f64) -> f64 {
        self.alpha0 + self.omega * t
    }

    /// The gyro's rate reading at platform angle α, rad/s.
    fn rate(&self, alpha: f64) -> f64 {
        self.inputs
            .gyro(&self.truth.geometry.gyro, alpha, self.omega)
            + self.truth.gyro_drift
    }

    /// The constant part A of the reading.
    fn mean(&self) -> f64 {
        0.5 * (self.rate(0.3) + self.rate(0.3 + PI))
    }

    /// The accelerometer's reading at platform angle α, m/s²: likewise a constant plus a
    /// once-per-revolution sinusoid.
    fn accel(&self, alpha: f64) -> f64 {
        self.inputs.accel(&self.truth.geometry.accel, alpha) + self.truth.accel_bias
    }

    /// Its constant part A_a.
    fn accel_mean(&self) -> f64 {
        0.5 * (self.accel(0.3) + self.accel(0.3 + PI))
    }

    /// The exact increment over (t_a, t_b] (see the module docs).
    fn increment(&self, t_a: f64, t_b: f64) -> f64 {
        let a = self.mean();
        let half = 0.5 * self.omega * (t_b - t_a);
        let mid = self.alpha(0.5 * (t_a + t_b));
        a * (t_b - t_a) + 2.0 * half.sin() / self.omega * (self.rate(mid) - a)
    }

    /// The increment by a composite Simpson rule of `n` (even) panels, as a check.
    fn increment_simpson(&self, t_a: f64, t_b: f64, n: usize) -> f64 {
        let h = (t_b - t_a) / n as f64;
        let f = |i: usize| self.rate(self.alpha(t_a + i as f64 * h));
        let mut sum = f(0) + f(n);
        for i in 1..n {
            sum += if i % 2 == 1 { 4.0 } else { 2.0 } * f(i);
        }
        sum * h / 3.0
    }
}

/// The increment record of the rate record's instants: same times, encoder and accelerometer,
/// the gyro column replaced by the increment over the interval ending at each row.
fn increment_record(rate: &Record, signal: &Signal) -> Record {
    let samples: Vec<Sample> = rate
        .samples(0, 0)
        .enumerate()
        .map(|(k, s)| {
            let before = if k == 0 {
                s.time - signal.dt
            } else {
                rate.rows[k - 1].time
            };
            Sample {
                gyro: signal.increment(before, s.time),
                ..s
            }
        })
        .collect();
    Record::pair(samples, GyroOutput::Increment)
}

fn records(c: &Case) -> (Record, Record, Signal) {
    let sim = Simulator::new(&scenario(c));
    let rate = sim.record(0);
    assert_eq!(rate.layout.gyro, GyroOutput::Rate);
    let signal = Signal::new(c, sim.truth());
    // The simulator's rate record is the signal of the module docs, sampled.
    for s in rate.samples(0, 0).step_by(97) {
        let want = signal.rate(signal.alpha(s.time));
        assert!(
            (s.gyro - want).abs() < 1e-15,
            "{c:?}: simulator gyro {} vs the signal {want} at t = {}",
            s.gyro,
            s.time
        );
        let want = signal.accel(signal.alpha(s.time));
        assert!(
            (s.accel - want).abs() < 1e-14,
            "{c:?}: simulator accel {} vs the signal {want} at t = {}",
            s.accel,
            s.time
        );
    }
    let increments = increment_record(&rate, &signal);
    (rate, increments, signal)
}

/// The attitude the solver's closed form gives (`northfinder_core::solve`'s docs) when the
/// body-horizontal Earth rate the gyro measures is the true one turned counter-clockwise about
/// body up by `turn` and scaled by `gyro_scale`, and the accelerometer's sinusoid is scaled by
/// `accel_scale`: (azimuth, pitch, roll), rad.
fn predicted(truth: &Truth, gyro_scale: f64, turn: f64, accel_scale: f64) -> (f64, f64, f64) {
    // The tilt from the scaled accelerometer: its in-phase part g·sin β·sin θ and quadrature
    // g·sin β·cos θ·sin γ, both scaled.
    let (pitch, roll) = (truth.attitude.pitch, truth.attitude.roll);
    let pitch_read = (accel_scale * pitch.sin()).asin();
    let roll_read = (accel_scale * pitch.cos() * roll.sin() / pitch_read.cos()).asin();
    let w = truth.attitude.nav_to_body().apply(truth.site.earth_rate());
    let (s, c) = turn.sin_cos();
    let (w_x, w_y) = (
        gyro_scale * (c * w.x - s * w.y),
        gyro_scale * (s * w.x + c * w.y),
    );
    let (sphi, cphi) = truth.site.latitude.sin_cos();
    let (vertical, horizontal) = (EARTH_RATE * sphi, EARTH_RATE * cphi);
    let (st, ct) = pitch_read.sin_cos();
    let (sg, cg) = roll_read.sin_cos();
    let cos_psi = (w_y - vertical * st) / (horizontal * ct);
    let sin_psi = ((w_x + vertical * sg * ct) / horizontal - sg * st * cos_psi) / cg;
    (
        (-sin_psi.atan2(cos_psi)).rem_euclid(TAU),
        pitch_read,
        roll_read,
    )
}

fn sinc(x: f64) -> f64 {
    x.sin() / x
}

/// a − b, wrapped to (−180°, 180°], in degrees.
fn az_diff_deg(a: f64, b: f64) -> f64 {
    northfinder_core::angle::wrap_pi(a - b) / DEG
}

#[test]
fn closed_form_increment_matches_simpson() {
    for c in &CASES {
        let (rate, inc, signal) = records(c);
        for k in (1..rate.len()).step_by(311) {
            let (t_a, t_b) = (rate.rows[k - 1].time, rate.rows[k].time);
            let simpson = signal.increment_simpson(t_a, t_b, 16);
            let exact = inc.rows[k].gyro[0];
            // Simpson's error for a sinusoid of ωΔt ≤ 0.005 rad over 16 panels is far below the
            // round-off of the sum, ~1e-16 of the increment.
            assert!(
                (exact - simpson).abs() < 1e-14 * exact.abs(),
                "{c:?}, k = {k}: closed form {exact} vs Simpson {simpson}"
            );
        }
    }
}

/// Midpoints are A + sinc(h/2)·s(α(t̄_k)) and A_a + cos(h/2)·s_a(α(t̄_k)) at t̄_k with the encoder
/// at α(t̄_k) (module docs): checked sample by sample against the signal, then the solutions. The
/// same pitch and roll but for the accelerometer's factor, the same heading but for the factors'
/// tilt·tan φ term (module docs), both below 1e-6° in the first `FINE` cases and checked at their
/// predicted size in all; the same whole revolutions, from the same first sample.
#[test]
fn increment_record_solves_like_the_rate_record() {
    for (n, c) in CASES.iter().enumerate() {
        let (rate, inc, signal) = records(c);
        let truth = signal.truth;

        let converted: Vec<Sample> = Midpoints::convert(inc.samples(0, 0))
            .collect::<Result<_, _>>()
            .unwrap();
        assert_eq!(converted.len(), rate.len());
        let (a, a_a) = (signal.mean(), signal.accel_mean());
        let h = signal.omega * signal.dt;
        for (k, s) in converted.iter().enumerate().step_by(53) {
            let r = &rate.rows[k];
            let before = if k == 0 {
                r.time - signal.dt
            } else {
                rate.rows[k - 1].time
            };
            let mid = 0.5 * (before + r.time);
            assert!((s.time - mid).abs() < 1e-12, "{c:?}, midpoint {k}");
            let alpha = signal.alpha(mid);
            let d_enc = northfinder_core::angle::wrap_pi(s.encoder - alpha);
            assert!(
                d_enc.abs() < 1e-12,
                "{c:?}, midpoint {k}: encoder off {d_enc:e}"
            );
            let want = a + sinc(h / 2.0) * (signal.rate(alpha) - a);
            assert!(
                (s.gyro - want).abs() < 1e-16,
                "{c:?}, midpoint {k}: {} vs {want}",
                s.gyro
            );
            // Row 0's midpoint is extrapolated: off by ≈ h²·(the sinusoid's amplitude). Else
            // the rounding of the phase α + δ (a few ulps of |α|, in the simulator's sines and
            // in the signal's) times the reading's scale, |f| ≤ g < 10 m/s²: far below the
            // h²·g ≈ 10⁻⁴ m/s² by which a wrong midpoint factor would miss.
            let want = a_a + (h / 2.0).cos() * (signal.accel(alpha) - a_a);
            let rounding = 8.0 * f64::EPSILON * (1.0 + alpha.abs()) * 10.0;
            let tol = if k == 0 { 2.0 * h * h } else { rounding };
            assert!(
                (s.accel - want).abs() < tol,
                "{c:?}, midpoint {k}: accel {} vs {want}",
                s.accel
            );
        }

        let exact = predicted(&truth, 1.0, 0.0, 1.0);
        let (az, pitch, roll) = predicted(&truth, sinc(h / 2.0), 0.0, (h / 2.0).cos());
        let predicted_az = az_diff_deg(az, exact.0);
        let predicted_tilt = [(pitch - exact.1) / DEG, (roll - exact.2) / DEG];
        for method in Method::DYNAMIC {
            let from_rates =
                common::solve(method, &truth, rate.samples(0, 0), GyroOutput::Rate).unwrap();
            let from_increments =
                common::solve(method, &truth, inc.samples(0, 0), GyroOutput::Increment)
                    .unwrap_or_else(|e| panic!("{c:?} {method:?}: {e}"));
            let (r, i, t) = (
                &from_rates.attitude,
                &from_increments.attitude,
                &truth.attitude,
            );
            let d_az = az_diff_deg(i.azimuth, r.azimuth);
            assert!(
                (d_az - predicted_az).abs() < 1e-9 + 0.02 * predicted_az.abs(),
                "{c:?} {method:?}: azimuth differs by {d_az:e}°, predicted {predicted_az:e}°"
            );
            if n < FINE {
                assert!(
                    d_az.abs() < ANGLE_TOL_DEG,
                    "{c:?} {method:?}: azimuth differs by {d_az:e}°"
                );
                assert!(
                    az_diff_deg(i.azimuth, t.azimuth).abs() < ANGLE_TOL_DEG,
                    "{c:?} {method:?}: azimuth error {:e}°",
                    az_diff_deg(i.azimuth, t.azimuth)
                );
            }
            // Pitch and roll: read κ_a·(tilt) small by the accelerometer's interpolation.
            for (got, rate_got, want, predicted, name) in [
                (i.pitch, r.pitch, t.pitch, predicted_tilt[0], "pitch"),
                (i.roll, r.roll, t.roll, predicted_tilt[1], "roll"),
            ] {
                let d = (got - rate_got) / DEG;
                assert!(
                    (d - predicted).abs() < 1e-9 + 0.02 * predicted.abs(),
                    "{c:?} {method:?}: {name} differs from the rate record's by {d:e}°, \
                     predicted {predicted:e}°"
                );
                if n < FINE {
                    assert!(
                        d.abs() < ANGLE_TOL_DEG,
                        "{c:?} {method:?}: {name} differs from the rate record's by {d:e}°"
                    );
                    assert!(
                        ((got - want) / DEG).abs() < ANGLE_TOL_DEG,
                        "{c:?} {method:?}: {name} error {:e}°",
                        (got - want) / DEG
                    );
                }
            }
            // The drift takes W_z from the solved attitude: it moves with the tilt's κ_a part,
            // by −cos β·ΔW_z (1.2e-6 of the 0.01 °/h drift in the paper's case, 7.6e-6 in the
            // clockwise one, 1e-5 in the last), and is otherwise as good as the rate record's.
            let w_z = |az: f64, pitch: f64, roll: f64| {
                northfinder_core::Attitude {
                    azimuth: az,
                    pitch,
                    roll,
                }
                .nav_to_body()
                .apply(truth.site.earth_rate())
                .z
            };
            let cos_beta = truth.geometry.gyro.skew.cos();
            let drift_shift = -cos_beta * (w_z(az, pitch, roll) - w_z(exact.0, exact.1, exact.2));
            let d_drift = from_increments.gyro_drift - from_rates.gyro_drift;
            for (got, want, name) in [
                (d_drift, drift_shift, "from the rate record's"),
                (
                    from_increments.gyro_drift - truth.gyro_drift,
                    drift_shift,
                    "from the truth",
                ),
            ] {
                assert!(
                    (got - want).abs() < 1e-6 * truth.gyro_drift.abs(),
                    "{c:?} {method:?}: drift differs {name} by {:e} relative, predicted {:e}",
                    got / truth.gyro_drift,
                    want / truth.gyro_drift
                );
            }
            // One midpoint a row, the same whole revolutions from the same first sample. The
            // midpoints' arcs tile [α_{−1}, α_{n−1}], the rates' [α_0 − dα/2, α_{n−1} + dα/2]:
            // the revolution boundaries fall half a step apart, so at most one sample more or
            // fewer lies in them.
            let (dr, di) = (&from_rates.demodulation, &from_increments.demodulation);
            assert_eq!(di.revolutions, dr.revolutions, "{c:?}");
            assert_eq!(di.first_sample, dr.first_sample, "{c:?}");
            assert!(
                di.samples_used.abs_diff(dr.samples_used) <= 1,
                "{c:?}: {} vs {} samples used",
                di.samples_used,
                dr.samples_used
            );
        }
    }
}

/// A record of exactly N whole revolutions (the paper's 5 °/s at 100 Hz: 7200·N rows) solves from
/// increments with all N, as from rates: the n midpoints' arcs tile the n row intervals. (Centred
/// rates, which dropped the first and the last row, kept only N − 1.) The heading agrees with the
/// rate record's within 1e-6°; so it does for the simulator's own increment records.
#[test]
fn increment_records_of_whole_revolutions_keep_them_all() {
    for revolutions in [1u32, 2] {
        let c = Case {
            duration: 72.0 * f64::from(revolutions),
            ..CASES[0]
        };
        let rows = 7200 * revolutions as usize;
        let (rate, inc, signal) = records(&c);
        assert_eq!(inc.len(), rows);
        let truth = signal.truth;
        // The simulator's own increment record of the same scenario: its first row covers
        // (t₀ − Δt, t₀] as well.
        let simulated = Simulator::new(&scenario_with_output(&c, "increments")).record(0);
        assert_eq!(simulated.layout.gyro, GyroOutput::Increment);
        assert_eq!(simulated.len(), rows);
        for method in Method::DYNAMIC {
            let from_rates =
                common::solve(method, &truth, rate.samples(0, 0), GyroOutput::Rate).unwrap();
            assert_eq!(from_rates.demodulation.revolutions, revolutions);
            for record in [&inc, &simulated] {
                let s = common::solve(method, &truth, record.samples(0, 0), GyroOutput::Increment)
                    .unwrap_or_else(|e| panic!("{revolutions} revolutions {method:?}: {e}"));
                let d = &s.demodulation;
                assert_eq!(d.revolutions, revolutions, "{method:?}");
                assert_eq!(d.first_sample, 0, "{method:?}");
                assert_eq!(d.samples_used, rows, "{method:?}");
                let d_az = az_diff_deg(s.attitude.azimuth, from_rates.attitude.azimuth);
                assert!(
                    d_az.abs() < ANGLE_TOL_DEG,
                    "{revolutions} revolutions {method:?}: azimuth differs by {d_az:e}°"
                );
            }
        }
    }
}

/// The wrong way: Δθ_k/Δt stamped at t_k, the mean rate over (t_{k−1}, t_k], centred half a
/// sample early. On a level base (and nearly so for the paper's 1.5° and −2° at 30°) the heading
/// moves by ω·Δt/2, ω signed counter-clockwise positive: +1.5′ at 5 °/s and 100 Hz, −1.8′ for the
/// clockwise 6 °/s case (module docs). Tilted at a high latitude it moves by that plus a
/// first-order tilt·tan φ part, which `predicted` gives (the wrong way with the unscaled
/// accelerometer, the right way with the midpoints' interpolated one).
#[test]
fn increments_taken_for_rates_shift_the_heading_by_half_a_sample() {
    for (n, c) in CASES.iter().enumerate() {
        let (_, inc, signal) = records(c);
        let truth = signal.truth;
        let dt = signal.dt;
        let h = signal.omega * dt;
        let wrong: Vec<Sample> = inc
            .samples(0, 0)
            .map(|s| Sample {
                gyro: s.gyro / dt,
                ..s
            })
            .collect();
        let half_sample = c.rate * dt / 2.0; // degrees
        let predicted = az_diff_deg(
            predicted(&truth, sinc(h / 2.0), h / 2.0, 1.0).0,
            predicted(&truth, sinc(h / 2.0), 0.0, (h / 2.0).cos()).0,
        );
        for method in Method::DYNAMIC {
            let right =
                common::solve(method, &truth, inc.samples(0, 0), GyroOutput::Increment).unwrap();
            let wrong = common::solve(method, &truth, wrong.clone(), GyroOutput::Rate).unwrap();
            let shift = az_diff_deg(wrong.attitude.azimuth, right.attitude.azimuth);
            assert!(
                (shift - predicted).abs() < 0.002 * predicted.abs(),
                "{c:?} {method:?}: heading shifted by {:.5}′, predicted {:.5}′",
                shift * 60.0,
                predicted * 60.0
            );
            // The paper's case and the level ones: ω·Δt/2 within 5 %.
            if n == 0 || (c.pitch == 0.0 && c.roll == 0.0) {
                assert!(
                    (shift - half_sample).abs() < 0.05 * half_sample.abs(),
                    "{c:?} {method:?}: heading shifted by {:.4}′, expected {:.4}′",
                    shift * 60.0,
                    half_sample * 60.0
                );
            }
        }
    }
    // The paper's case: +1.5′; the clockwise one: −1.8′.
    assert!((CASES[0].rate * 0.01 / 2.0 * 60.0 - 1.5).abs() < 1e-12);
    assert!((CASES[1].rate * 0.01 / 2.0 * 60.0 + 1.8).abs() < 1e-12);
}

#[test]
fn increment_record_csv_round_trip() {
    let c = &CASES[1];
    let (_, inc, _) = records(c);
    let mut bytes = Vec::new();
    inc.write(&mut bytes).unwrap();
    let text = std::str::from_utf8(&bytes).unwrap();
    assert!(
        text.starts_with("time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2\n"),
        "{}",
        &text[..80]
    );
    let back = Record::read(bytes.as_slice(), "increments.csv").unwrap();
    assert_eq!(back.layout.gyro, GyroOutput::Increment);
    assert_eq!(back.len(), inc.len());
    for (a, b) in back.samples(0, 0).zip(inc.samples(0, 0)) {
        assert_eq!(
            [a.time, a.encoder, a.gyro, a.accel].map(f64::to_bits),
            [b.time, b.encoder, b.gyro, b.accel].map(f64::to_bits)
        );
    }
    let truth = *Simulator::new(&scenario(c)).truth();
    assert_eq!(
        common::solve(Method::Paper, &truth, back.samples(0, 0), back.layout.gyro).unwrap(),
        common::solve(
            Method::Paper,
            &truth,
            inc.samples(0, 0),
            GyroOutput::Increment
        )
        .unwrap()
    );
}
