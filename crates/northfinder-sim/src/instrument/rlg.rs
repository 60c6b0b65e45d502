//! The ring laser gyro's output chain: scale factor, lock-in, pulses.
//!
//! From the input rate ω (the projection of the body's inertial rate and the platform's spin on
//! the sensitive axis) and the slowly varying drift b (constant, Gauss–Markov, bias instability,
//! rate random walk: [`crate::instrument::drift`]) the laser beats at
//!
//! `ω_s = (1 + k ± κ/2)·ω + b`   (k the scale-factor error, κ its asymmetry, + for ω > 0),
//!
//! and the lock-in of the two counter-propagating beams (threshold Ω_L) gives the output rate
//!
//! `ω_out = 0` for `|ω_s| < Ω_L`,   `ω_out = sign(ω_s)·√(ω_s² − Ω_L²)` otherwise (the beat law).
//!
//! In increment mode the output is the angle `∫ω_out dt` over each sample interval (Simpson's
//! rule on two panels, with the drift held at the sample's value) plus the white noise's angle,
//! counted in whole pulses of weight q: the counter keeps the running total θ and reports
//! `q·(⌊θ_k/q + φ⌋ − ⌊θ_{k−1}/q + φ⌋)`, so no angle is lost — the increments sum to the total
//! within one pulse. The counter's phase φ ∈ [0, 1), where the record's start falls between two
//! pulses, is drawn anew for each record ([`Counter::starting_at`]): in the field it is whatever
//! the counter held when logging began, so the rounding's pattern is an error of each run, not a
//! bias shared by every trial.

/// The gyro's output chain as configured (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rlg {
    /// Scale-factor error k (relative).
    pub scale_factor: f64,
    /// Scale-factor asymmetry κ (relative): the scale factor is `1 + k ± κ/2`.
    pub asymmetry: f64,
    /// Lock-in threshold Ω_L, rad/s.
    pub lock_in: f64,
    /// Pulse weight q, rad (0: no quantization).
    pub pulse: f64,
}

impl Rlg {
    /// An ideal gyro.
    pub const IDEAL: Self = Self {
        scale_factor: 0.0,
        asymmetry: 0.0,
        lock_in: 0.0,
        pulse: 0.0,
    };

    /// The output rate for input rate `omega` and drift `drift`, rad/s.
    pub fn rate(&self, omega: f64, drift: f64) -> f64 {
        let half = 0.5 * self.asymmetry;
        let scale = 1.0 + self.scale_factor + if omega >= 0.0 { half } else { -half };
        beat(scale * omega + drift, self.lock_in)
    }
}

/// The lock-in's beat law: 0 inside the dead band |ω| < Ω_L, `sign(ω)·√(ω² − Ω_L²)` outside.
pub fn beat(omega: f64, lock_in: f64) -> f64 {
    if lock_in == 0.0 {
        return omega;
    }
    let excess = omega * omega - lock_in * lock_in;
    if excess <= 0.0 {
        0.0
    } else {
        omega.signum() * excess.sqrt()
    }
}

/// The pulse counter: turns a running angle into whole-pulse increments.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counter {
    /// The true angle so far, rad.
    angle: f64,
    /// Whole pulses reported so far.
    pulses: f64,
    /// Where the start falls between two pulses, in pulses, [0, 1).
    phase: f64,
}

impl Counter {
    /// A counter whose start falls `phase` ∈ [0, 1) of a pulse past a pulse's edge.
    pub fn starting_at(phase: f64) -> Self {
        Self {
            phase,
            ..Self::default()
        }
    }

    /// The phase of a new record's counter: uniform in [0, 1), drawn from `rng` only when the
    /// gyro counts pulses (`pulse` > 0), so that unquantized records keep their draws.
    pub fn phase<R: rand::Rng>(pulse: f64, rng: &mut R) -> f64 {
        if pulse > 0.0 {
            rng.random::<f64>()
        } else {
            0.0
        }
    }

    /// Adds `increment` (rad) of true angle; returns the angle reported for it: whole pulses of
    /// weight `pulse` (or the increment itself when `pulse` is 0).
    pub fn count(&mut self, increment: f64, pulse: f64) -> f64 {
        if pulse == 0.0 {
            return increment;
        }
        self.angle += increment;
        let pulses = (self.angle / pulse + self.phase).floor();
        let reported = (pulses - self.pulses) * pulse;
        self.pulses = pulses;
        reported
    }

    /// The true angle accumulated, rad.
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

/// `∫ f` over `[a, b]` by Simpson's rule on two panels, from f at a, ¼, ½, ¾ and b.
pub fn simpson(values: [f64; 5], a: f64, b: f64) -> f64 {
    let [f0, f1, f2, f3, f4] = values;
    (b - a) / 12.0 * (f0 + 4.0 * f1 + 2.0 * f2 + 4.0 * f3 + f4)
}
