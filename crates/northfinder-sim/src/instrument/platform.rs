//! The spinning platform: its angle and rate as exact functions of time.
//!
//! The nominal spin is a constant rate ω reached from rest by a linear ramp of `spin_up` seconds
//! (the record starts at rest when `spin_up` > 0):
//!
//! `α̇₀(t) = ω·t/R` for t < R, then ω;   `α₀(t) = α_s + ω·t²/(2R)` for t < R, then `α_s + ω·(t − R/2)`.
//!
//! On it rides a rate ripple, relative to ω, each term a sinusoid `ω·a·sin(ν t + p)` integrated
//! in closed form (`α` gains `ω·a·(cos p − cos(ν t + p))/ν`), so that the angle and the rate agree
//! exactly at any instant (jittered samples, delayed channels, sub-sample integration):
//!
//! - harmonic ripple at 1× and 2× the rotation frequency ν₁ = |ω| (relative amplitude, phase);
//! - random ripple of relative σ, band-limited white from 0 to a bandwidth B, realised per trial as
//!   [`RANDOM_TONES`] sinusoids with frequencies drawn uniformly in (0, B], uniform phases and
//!   equal amplitudes σ·√(2/n): the ensemble has variance σ² and a flat spectrum on (0, B].

use std::f64::consts::TAU;

use northfinder_core::angle::Turn;
use rand::Rng;

use crate::instrument::phasor::{self, Bank, Lattice};

/// The number of sinusoids that realise the random ripple.
pub const RANDOM_TONES: usize = 16;

/// One rate-ripple term: `δα̇ = ω·relative·sin(frequency·t + phase)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tone {
    /// Amplitude relative to the spin rate.
    pub relative: f64,
    /// Angular frequency, rad/s.
    pub frequency: f64,
    /// Phase, rad.
    pub phase: f64,
}

/// The platform as configured (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Platform {
    /// Angle at t = 0, rad.
    pub start: f64,
    /// Steady spin rate ω, rad/s (signed: counter-clockwise seen from above positive).
    pub rate: f64,
    /// Ramp time from rest, s (0: at speed from the first sample).
    pub spin_up: f64,
    /// Ripple at 1× the rotation frequency (its `frequency` is set from the rate).
    pub ripple_1x: Tone,
    /// Ripple at 2× the rotation frequency.
    pub ripple_2x: Tone,
    /// Random ripple: relative σ.
    pub random_sigma: f64,
    /// Random ripple: bandwidth, Hz.
    pub random_bandwidth: f64,
    /// Index and dwell instead of spinning.
    pub index: Option<Index>,
}

/// An index-and-dwell profile (SI): rest at a position for `dwell`, then a move of `step` in
/// `time`, with the cosine velocity profile `α̇ = step·π/(2·time)·sin(π·u)`, u ∈ [0, 1] the
/// fraction of the move, so that the platform starts and stops smoothly.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Index {
    /// Angle from one position to the next, rad (signed).
    pub step: f64,
    /// Rest at each position, s.
    pub dwell: f64,
    /// Duration of a move, s.
    pub time: f64,
    /// Settling after each move: `δα = ringing·e^(−t/tau)·sin(2π·frequency·t)` (rad, s, Hz).
    pub ringing: f64,
    /// The ringing's decay time constant, s.
    pub tau: f64,
    /// The ringing's frequency, Hz.
    pub frequency: f64,
}

/// One trial's platform motion: the configuration with the random ripple drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Spin {
    start: f64,
    rate: f64,
    spin_up: f64,
    tones: Vec<Ripple>,
    index: Option<Index>,
}

/// A drawn ripple tone, with cos φ kept: the constant of its angle's integral, which every
/// instant would otherwise evaluate again (half the navigation-grade generator's cosines).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Ripple {
    tone: Tone,
    cos_phase: f64,
}

impl Ripple {
    fn new(tone: Tone) -> Self {
        Self {
            tone,
            cos_phase: tone.phase.cos(),
        }
    }

    /// The tone's phase ωt + φ at time t.
    fn phase(&self, t: f64) -> f64 {
        self.tone.frequency * t + self.tone.phase
    }

    /// Its part of the relative rate, a·sin(ωt + φ), from the sine of its phase.
    fn rate(&self, sin: f64) -> f64 {
        self.tone.relative * sin
    }

    /// Its part of the angle over the nominal rate, `∫₀ᵗ a·sin(ωu + φ) du = a·(cos φ − cos(ωt + φ))/ω`,
    /// from the cosine of its phase.
    fn angle(&self, cos: f64) -> f64 {
        self.tone.relative * (self.cos_phase - cos) / self.tone.frequency
    }
}

impl Platform {
    /// A trial's motion, drawing the random ripple's tones from `rng` (nothing is drawn when the
    /// random ripple is off).
    pub fn spin<R: Rng>(&self, rng: &mut R) -> Spin {
        let mut tones: Vec<Tone> = [self.ripple_1x, self.ripple_2x]
            .into_iter()
            .filter(|t| t.relative != 0.0)
            .collect();
        if self.random_sigma > 0.0 {
            let relative = self.random_sigma * (2.0 / RANDOM_TONES as f64).sqrt();
            for _ in 0..RANDOM_TONES {
                let f: f64 = rng.random::<f64>();
                let p: f64 = rng.random::<f64>();
                tones.push(Tone {
                    relative,
                    frequency: TAU * self.random_bandwidth * (1.0 - f),
                    phase: TAU * p,
                });
            }
        }
        Spin {
            start: self.start,
            rate: self.rate,
            spin_up: self.spin_up,
            tones: tones.into_iter().map(Ripple::new).collect(),
            index: self.index,
        }
    }
}

impl Spin {
    /// The platform angle α(t) (rad, unwrapped) and rate α̇(t) (rad/s) together, one sine and
    /// cosine per ripple tone (what the simulator calls at every instant it evaluates).
    pub fn state(&self, t: f64) -> (f64, f64) {
        if let Some(index) = &self.index {
            return self.indexed(index, t);
        }
        let (w, r) = (self.rate, self.spin_up);
        let (mut angle, mut rate) = if r == 0.0 || t >= r {
            (w * (t - 0.5 * r), w)
        } else if t <= 0.0 {
            (0.0, 0.0)
        } else {
            (w * t * t / (2.0 * r), w * t / r)
        };
        let (mut da, mut dr) = (0.0, 0.0);
        for k in &self.tones {
            let (s, c) = k.phase(t).sin_cos();
            da += k.angle(c);
            dr += k.rate(s);
        }
        angle = self.start + angle + w * da;
        rate += w * dr;
        (angle, rate)
    }

    /// The motion's phasors on `lattice` from its point `first`
    /// ([`crate::instrument::phasor`]), for a platform at speed from the start (`None` for a
    /// spin-up or an index-and-dwell profile, which the caller evaluates by [`Spin::state`]).
    pub fn banks(&self, lattice: Lattice, first: i64) -> Option<SpinBanks> {
        if self.index.is_some() || self.spin_up != 0.0 {
            return None;
        }
        let nominal = phasor::Tone {
            frequency: self.rate,
            phase: self.start,
            sin_weight: 1.0,
            cos_weight: 1.0,
        };
        let ripple = self
            .tones
            .iter()
            .map(|k| phasor::Tone {
                frequency: k.tone.frequency,
                phase: k.tone.phase,
                sin_weight: k.tone.relative,
                cos_weight: k.tone.relative / k.tone.frequency,
            })
            .collect();
        Some(SpinBanks {
            bank: Bank::new(vec![vec![nominal], ripple], lattice, first),
            start: self.start,
            rate: self.rate,
            offset: self
                .tones
                .iter()
                .map(|k| k.tone.relative * k.cos_phase / k.tone.frequency)
                .sum(),
        })
    }

    /// Angle and rate of the index-and-dwell profile (at rest at the start before t = 0).
    fn indexed(&self, index: &Index, t: f64) -> (f64, f64) {
        if t <= 0.0 {
            return (self.start, 0.0);
        }
        let period = index.dwell + index.time;
        let k = (t / period).floor();
        let u = t - k * period;
        let at = self.start + k * index.step;
        if u < index.dwell {
            if k == 0.0 || index.ringing == 0.0 {
                return (at, 0.0);
            }
            // Ringing down from the move that ended at the dwell's start.
            let w = std::f64::consts::TAU * index.frequency;
            let e = index.ringing * (-u / index.tau).exp();
            let (s, c) = (w * u).sin_cos();
            return (at + e * s, e * (w * c - s / index.tau));
        }
        let v = (u - index.dwell) / index.time;
        let (s, c) = (std::f64::consts::PI * v).sin_cos();
        (
            at + index.step * 0.5 * (1.0 - c),
            index.step * std::f64::consts::PI / (2.0 * index.time) * s,
        )
    }

    /// The platform angle α(t), rad (unwrapped).
    pub fn angle(&self, t: f64) -> f64 {
        if self.index.is_some() {
            return self.state(t).0;
        }
        let (w, r) = (self.rate, self.spin_up);
        let nominal = if r == 0.0 {
            w * t
        } else if t <= 0.0 {
            0.0
        } else if t < r {
            w * t * t / (2.0 * r)
        } else {
            w * (t - 0.5 * r)
        };
        let ripple: f64 = self.tones.iter().map(|k| k.angle(k.phase(t).cos())).sum();
        self.start + nominal + w * ripple
    }

    /// The platform rate α̇(t), rad/s.
    pub fn rate(&self, t: f64) -> f64 {
        if self.index.is_some() {
            return self.state(t).1;
        }
        let (w, r) = (self.rate, self.spin_up);
        let nominal = if r == 0.0 || t >= r {
            w
        } else if t <= 0.0 {
            0.0
        } else {
            w * t / r
        };
        let ripple: f64 = self.tones.iter().map(|k| k.rate(k.phase(t).sin())).sum();
        nominal + w * ripple
    }
}

/// A trial's spin on a grid: [`Spin::banks`].
#[derive(Clone, Debug)]
pub struct SpinBanks {
    /// Two groups: the nominal phase `ω·t + α_s`, as one tone of weights 1 (its S and C are
    /// its sine and cosine); the ripple tones, weighted `a` in S (the relative rate) and `a/ν`
    /// in C.
    bank: Bank,
    start: f64,
    rate: f64,
    /// `Σ a·cos p/ν`: the constant of the ripple's angle.
    offset: f64,
}

impl SpinBanks {
    /// Steps to the next grid point.
    pub fn advance(&mut self) {
        self.bank.advance();
    }

    /// [`Spin::state`] at `t = t_m + delta`, the same to rounding, with the turn of the angle;
    /// `None` when the offset is too large for the series.
    pub fn state(&self, t: f64, delta: f64) -> Option<(f64, f64, Turn)> {
        let mut sums = [(0.0, 0.0); 2];
        if !self.bank.sums(delta, &mut sums) {
            return None;
        }
        let [(sin, cos), (dr, c)] = sums;
        let ripple = self.rate * (self.offset - c);
        let nominal = self.start + self.rate * t;
        let turn = phasor::turned(nominal, Turn { sin, cos }, ripple);
        let alpha = nominal + ripple;
        Some((alpha, self.rate + self.rate * dr, turn))
    }
}
