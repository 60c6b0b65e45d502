//! The vehicle under the instrument: small angular sway and vibration about its nominal attitude.
//!
//! Each term oscillates one Euler angle of DESIGN.md §2 — `azimuth` for yaw, `pitch`, `roll` —
//! as `a·sin(2π f t + p)`, with a phase drawn per trial.
//!
//! Narrowband random sway ([`RandomSway`], wind on a suspension) is the angle of a second-order
//! resonance driven by white noise, of PSD `p(f) ∝ 1/((f0² − f²)² + (2ζ f0 f)²)`: a Gaussian
//! process stepped exactly on the simulator's grid by [`crate::instrument::resonance`], whose
//! angles and rates [`Base::state_with`] and [`Banks::state`] add to the tones'.
//!
//! Broadband random vibration ([`Vibration`], an engine, a generator) is a sum of [`K`]
//! sinusoids drawn anew each trial, `θ(t) = Σ_j A_j·sin(2π f_j t + φ_j)`,
//! `θ̇(t) = Σ_j 2π f_j·A_j·cos(2π f_j t + φ_j)`, of a flat PSD between the band edges: `f_j`
//! uniform in [low, high], `φ_j` uniform in [0, 2π), `A_j = rms·√(2/K)`, so that, like the
//! tones, it is evaluable at any `t` with its exact rate and its variance `Σ_j A_j²/2` is
//! exactly `rms²` in every trial.
//!
//! [`Base::with_random`] draws, from its rng, the tones' phases, then each vibration term's
//! `(f_j, φ_j)` for j = 1…K (nothing for a scenario without them). The gyro feels the body's angular
//! rate, exact for Euler angles of the sequence `C_n^b = R_y(γ)·R_x(θ)·R_z(−A)`:
//!
//! `ω_nb^b = [0, γ̇, 0] + R_y(γ)·[θ̇, 0, 0] + R_y(γ)·R_x(θ)·[0, 0, −Ȧ]`,
//!
//! and both sensors feel gravity through the moving `C_n^b(t)`. The linear acceleration that an
//! angular vibration gives a sensor away from the centre of rotation is not modelled.

use std::f64::consts::TAU;

use northfinder_core::angle::Turn;
use northfinder_core::frame::{Body, Rotation, Vector};
use northfinder_core::Attitude;

use crate::instrument::phasor::{self, Bank, Lattice};
use rand::Rng;

/// Which Euler angle a motion term moves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Axis {
    /// The azimuth (yaw about the vertical; a positive amplitude turns the vehicle clockwise).
    Yaw,
    /// The pitch.
    Pitch,
    /// The roll.
    Roll,
}

impl Axis {
    /// The three, in the order of the base's phasor groups: yaw, pitch, roll.
    pub const ALL: [Axis; 3] = [Axis::Yaw, Axis::Pitch, Axis::Roll];

    /// The Euler angle (or its rate) of `attitude` this axis moves: the azimuth for yaw.
    pub fn of(self, attitude: &Attitude) -> f64 {
        match self {
            Axis::Yaw => attitude.azimuth,
            Axis::Pitch => attitude.pitch,
            Axis::Roll => attitude.roll,
        }
    }

    /// Adds `value` to this axis's angle in `angle` and `dot` to its rate in `rate`.
    pub fn add(self, angle: &mut Attitude, rate: &mut Attitude, value: f64, dot: f64) {
        let (a, r) = match self {
            Axis::Yaw => (&mut angle.azimuth, &mut rate.azimuth),
            Axis::Pitch => (&mut angle.pitch, &mut rate.pitch),
            Axis::Roll => (&mut angle.roll, &mut rate.roll),
        };
        *a += value;
        *r += dot;
    }
}

/// One sinusoidal term of the base motion (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sway {
    /// The angle it moves.
    pub axis: Axis,
    /// Amplitude, rad.
    pub amplitude: f64,
    /// Frequency, Hz.
    pub frequency: f64,
}

/// The number of sinusoids that make one random motion term.
pub const K: usize = 32;

/// One narrowband random sway term (SI): a resonance of natural frequency `frequency` and
/// damping ratio `damping` driven by white noise, with rms angle `rms`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RandomSway {
    /// The angle it moves.
    pub axis: Axis,
    /// RMS angle, rad.
    pub rms: f64,
    /// The natural frequency f0, Hz.
    pub frequency: f64,
    /// The damping ratio ζ, in (0, 1].
    pub damping: f64,
}

impl RandomSway {
    /// The resonance's PSD up to a constant: `p(f) = 1/((f0² − f²)² + (2ζ f0 f)²)`.
    pub fn psd(&self, f: f64) -> f64 {
        let (f0, z) = (self.frequency, self.damping);
        1.0 / ((f0 * f0 - f * f).powi(2) + (2.0 * z * f0 * f).powi(2))
    }
}

/// One broadband random vibration term (SI): a flat PSD between `low` and `high`, with rms
/// angle `rms`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vibration {
    /// The angle it moves.
    pub axis: Axis,
    /// RMS angle, rad.
    pub rms: f64,
    /// The band's lower edge, Hz.
    pub low: f64,
    /// The band's upper edge, Hz.
    pub high: f64,
}

impl Vibration {
    /// One trial's K tones, drawing `(f_j, φ_j)` for each from `rng`: `f_j` uniform in
    /// [low, high], `A_j = rms·√(2/K)`.
    fn draw<R: Rng>(&self, rng: &mut R) -> Vec<(Sway, f64)> {
        let amplitude = self.rms * (2.0 / K as f64).sqrt();
        (0..K)
            .map(|_| {
                let f = self.low + (self.high - self.low) * rng.random::<f64>();
                (tone(self.axis, amplitude, f), TAU * rng.random::<f64>())
            })
            .collect()
    }
}

fn tone(axis: Axis, amplitude: f64, frequency: f64) -> Sway {
    Sway {
        axis,
        amplitude,
        frequency,
    }
}

/// One trial's base motion: the terms with their phases drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Base {
    nominal: Attitude,
    terms: Vec<(Sway, f64)>,
}

/// The attitude of the moving base at one instant, with its angular rate.
#[derive(Clone, Copy, Debug)]
pub struct State {
    /// The attitude matrix `C_n^b`.
    pub nav_to_body: Rotation<northfinder_core::frame::Nav, Body>,
    /// `ω_nb^b`, rad/s.
    pub rate: Vector<Body>,
}

impl Base {
    /// The base at `nominal` attitude with `terms`, each given a uniform random phase from `rng`
    /// (nothing is drawn when there are no terms).
    pub fn new<R: Rng>(nominal: Attitude, terms: &[Sway], rng: &mut R) -> Self {
        Self::with_random(nominal, terms, &[], rng)
    }

    /// The base at `nominal` attitude with the tones `terms` (each given a uniform random
    /// phase), then the `vibration` terms, each drawn as [`K`] tones, from `rng` in that order
    /// (see the module's doc; the random sway is [`crate::instrument::resonance`]'s).
    pub fn with_random<R: Rng>(
        nominal: Attitude,
        terms: &[Sway],
        vibration: &[Vibration],
        rng: &mut R,
    ) -> Self {
        let mut terms: Vec<(Sway, f64)> = terms
            .iter()
            .map(|s| (*s, TAU * rng.random::<f64>()))
            .collect();
        for v in vibration {
            terms.extend(v.draw(rng));
        }
        Self { nominal, terms }
    }

    /// Whether the base stands still.
    pub fn is_still(&self) -> bool {
        self.terms.is_empty()
    }

    /// The attitude (Euler angles) and their rates at time `t`.
    pub fn euler(&self, t: f64) -> (Attitude, Attitude) {
        let mut angle = self.nominal;
        let mut rate = Attitude {
            azimuth: 0.0,
            pitch: 0.0,
            roll: 0.0,
        };
        for (s, phase) in &self.terms {
            let w = TAU * s.frequency;
            let (sin, cos) = (w * t + phase).sin_cos();
            s.axis.add(
                &mut angle,
                &mut rate,
                s.amplitude * sin,
                s.amplitude * w * cos,
            );
        }
        (angle, rate)
    }

    /// The attitude matrix and body rate at time `t`.
    pub fn state(&self, t: f64) -> State {
        self.state_with(t, None)
    }

    /// [`Base::state`] with the Euler angles and rates `with` (the random sway's, from
    /// [`crate::instrument::resonance::Resonances::euler`]) added to the tones'.
    pub fn state_with(&self, t: f64, with: Option<(Attitude, Attitude)>) -> State {
        let (mut angle, mut dot) = self.euler(t);
        if let Some((a, r)) = with {
            for axis in Axis::ALL {
                axis.add(&mut angle, &mut dot, axis.of(&a), axis.of(&r));
            }
        }
        Self::state_by(
            [
                Turn::of(angle.yaw()),
                Turn::of(angle.pitch),
                Turn::of(angle.roll),
            ],
            dot,
        )
    }

    /// The attitude matrix and body rate from the turns of yaw, pitch and roll and the Euler
    /// angles' rates `dot`.
    ///
    /// The body rate `(0, γ̇, 0) + R_y(γ)·(θ̇, 0, 0) + R_y(γ)·R_x(θ)·(0, 0, −Ȧ)` multiplied out:
    /// `(c_γ·θ̇ − s_γ·c_θ·w, γ̇ + s_θ·w, s_γ·θ̇ + c_γ·c_θ·w)` with `w = −Ȧ`. The products by the
    /// matrices' zeros are left out: they add only zeros to the nonzero terms, so the components
    /// equal those of the matrices applied (a zero's sign aside, which the Earth rate added to
    /// them removes; tested).
    fn state_by([yaw, pitch, roll]: [Turn; 3], dot: Attitude) -> State {
        let (sr, cr) = (roll.sin, roll.cos);
        let w = -dot.azimuth;
        let (u1, u2) = (pitch.sin * w, pitch.cos * w);
        let rate = Vector::rfu(
            cr * dot.pitch + -sr * u2,
            dot.roll + u1,
            sr * dot.pitch + cr * u2,
        );
        State {
            nav_to_body: Attitude::nav_to_body_by(yaw, pitch, roll),
            rate,
        }
    }

    /// The motion's phasors on `lattice` from its point `first`
    /// ([`crate::instrument::phasor`]): one bank per axis (yaw, pitch, roll), each tone weighted
    /// `A` in its angle (S) and `2πf·A` in its rate (C).
    pub fn banks(&self, lattice: Lattice, first: i64) -> Banks {
        let axis = |axis: Axis| {
            self.terms
                .iter()
                .filter(|(s, _)| s.axis == axis)
                .map(|(s, phase)| phasor::Tone {
                    frequency: TAU * s.frequency,
                    phase: *phase,
                    sin_weight: s.amplitude,
                    cos_weight: s.amplitude * TAU * s.frequency,
                })
                .collect()
        };
        let n = self.nominal;
        let groups = Axis::ALL.into_iter().map(axis).collect();
        Banks {
            axes: Bank::new(groups, lattice, first),
            nominal: [n.yaw(), n.pitch, n.roll],
            turns: [Turn::of(n.yaw()), Turn::of(n.pitch), Turn::of(n.roll)],
        }
    }
}

/// A trial's base motion on a grid: [`Base::banks`].
#[derive(Clone, Debug)]
pub struct Banks {
    /// Three groups: yaw, pitch, roll.
    axes: Bank,
    /// The nominal yaw ψ = −A, pitch and roll, rad.
    nominal: [f64; 3],
    /// Their turns.
    turns: [Turn; 3],
}

impl Banks {
    /// Steps every axis to the next grid point.
    pub fn advance(&mut self) {
        self.axes.advance();
    }

    /// [`Base::state_with`] at `t_m + delta`, the same to rounding, or `None` when the offset
    /// is too large for the phasors' series (the caller then asks [`Base::state_with`]).
    pub fn state(&self, delta: f64, with: Option<(Attitude, Attitude)>) -> Option<State> {
        let mut sums = [(0.0, 0.0); 3];
        if !self.axes.sums(delta, &mut sums) {
            return None;
        }
        if let Some((a, r)) = with {
            // The groups are the axes in `Axis::ALL`'s order.
            for (sum, axis) in sums.iter_mut().zip(Axis::ALL) {
                sum.0 += axis.of(&a);
                sum.1 += axis.of(&r);
            }
        }
        let [yaw, pitch, roll] = sums;
        // ψ = −A: the yaw turns by −(the azimuth's sway).
        let angles = [-yaw.0, pitch.0, roll.0];
        let turns = [0, 1, 2].map(|i| phasor::turned(self.nominal[i], self.turns[i], angles[i]));
        let dot = Attitude {
            azimuth: yaw.1,
            pitch: pitch.1,
            roll: roll.1,
        };
        Some(Base::state_by(turns, dot))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use northfinder_core::frame::{rot_x_by, rot_y_by};
    use std::f64::consts::PI;

    /// The body rate multiplied out equals the matrices applied: over 20 000 attitudes
    /// and Euler rates spread over ±π and ±10 rad/s, with some rates exactly 0 (an axis
    /// without sway).
    #[test]
    fn the_body_rate_is_the_matrices_applied() {
        let mut state = 0x853c_49e6_748f_ea9b_u64;
        let mut draw = |scale: f64| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2.0 * scale
        };
        for k in 0..20_000 {
            let turns = [0, 1, 2].map(|_| Turn::of(draw(PI)));
            let mut dot = Attitude {
                azimuth: draw(10.0),
                pitch: draw(10.0),
                roll: draw(10.0),
            };
            match k % 4 {
                1 => dot.azimuth = 0.0,
                2 => dot.pitch = 0.0,
                3 => dot.roll = 0.0,
                _ => {}
            }
            let ry: Rotation<Body, Body> = rot_y_by(turns[2]);
            let rx: Rotation<Body, Body> = rot_x_by(turns[1]);
            let reference = Vector::rfu(0.0, dot.roll, 0.0)
                + ry.apply(Vector::rfu(dot.pitch, 0.0, 0.0))
                + ry.apply(rx.apply(Vector::rfu(0.0, 0.0, -dot.azimuth)));
            let rate = Base::state_by(turns, dot).rate;
            for (a, b) in [
                (rate.x, reference.x),
                (rate.y, reference.y),
                (rate.z, reference.z),
            ] {
                assert!(a == b, "{k}: {a:e} against {b:e}");
            }
        }
    }
}
