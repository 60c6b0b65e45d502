//! The vehicle under the instrument: small angular sway and vibration about its nominal attitude.
//!
//! Each term oscillates one Euler angle of DESIGN.md §2 — `azimuth` for yaw, `pitch`, `roll` —
//! as `a·sin(2π f t + p)`, with a phase drawn per trial. The gyro feels the body's angular
//! rate, exact for Euler angles of the sequence `C_n^b = R_y(γ)·R_x(θ)·R_z(−A)`:
//!
//! `ω_nb^b = [0, γ̇, 0] + R_y(γ)·[θ̇, 0, 0] + R_y(γ)·R_x(θ)·[0, 0, −Ȧ]`,
//!
//! and both sensors feel gravity through the moving `C_n^b(t)`. The linear acceleration that an
//! angular vibration gives a sensor away from the centre of rotation is not modelled.

use std::f64::consts::TAU;

use northfinder_core::frame::{rot_x, rot_y, Body, Rotation, Vector};
use northfinder_core::Attitude;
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
        let terms = terms
            .iter()
            .map(|s| (*s, TAU * rng.random::<f64>()))
            .collect();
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
            let (value, dot) = (s.amplitude * sin, s.amplitude * w * cos);
            let (a, r) = match s.axis {
                Axis::Yaw => (&mut angle.azimuth, &mut rate.azimuth),
                Axis::Pitch => (&mut angle.pitch, &mut rate.pitch),
                Axis::Roll => (&mut angle.roll, &mut rate.roll),
            };
            *a += value;
            *r += dot;
        }
        (angle, rate)
    }

    /// The attitude matrix and body rate at time `t`.
    pub fn state(&self, t: f64) -> State {
        let (angle, dot) = self.euler(t);
        let ry: Rotation<Body, Body> = rot_y(angle.roll);
        let rx: Rotation<Body, Body> = rot_x(angle.pitch);
        let rate = Vector::rfu(0.0, dot.roll, 0.0)
            + ry.apply(Vector::rfu(dot.pitch, 0.0, 0.0))
            + ry.apply(rx.apply(Vector::rfu(0.0, 0.0, -dot.azimuth)));
        State {
            nav_to_body: angle.nav_to_body(),
            rate,
        }
    }
}
