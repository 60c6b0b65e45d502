//! The vehicle's attitude: azimuth, pitch and roll, and its attitude matrix `C_n^b`.

use crate::angle::{wrap_two_pi, Turn};
use crate::frame::{rot_x_by, rot_y_by, rot_z_by, Body, Nav, Rotation};

/// The vehicle's attitude, in radians, in the conventions of DESIGN.md §2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attitude {
    /// Azimuth A: clockwise seen from above, from true north to the horizontal projection of
    /// body y (forward), in [0, 2π).
    pub azimuth: f64,
    /// Pitch θ: about body x, positive nose (y) up, in [−π/2, π/2].
    pub pitch: f64,
    /// Roll γ: about body y, positive right side (x) down, in (−π/2, π/2).
    pub roll: f64,
}

/// The frame after the yaw rotation (private step of the attitude sequence).
#[derive(Clone, Copy, Debug)]
struct Yawed;
/// The frame after yaw and pitch (private step of the attitude sequence).
#[derive(Clone, Copy, Debug)]
struct Pitched;

impl Attitude {
    /// Yaw ψ = −A, the angle of the right-handed rotation about Up.
    pub fn yaw(&self) -> f64 {
        -self.azimuth
    }

    /// The attitude matrix `C_n^b = R_y(γ) · R_x(θ) · R_z(ψ)`, with `v_b = C_n^b · v_n`.
    pub fn nav_to_body(&self) -> Rotation<Nav, Body> {
        Self::nav_to_body_by(
            Turn::of(self.yaw()),
            Turn::of(self.pitch),
            Turn::of(self.roll),
        )
    }

    /// [`Attitude::nav_to_body`] of the turns of yaw ψ, pitch θ and roll γ.
    pub fn nav_to_body_by(yaw: Turn, pitch: Turn, roll: Turn) -> Rotation<Nav, Body> {
        let yaw: Rotation<Nav, Yawed> = rot_z_by(yaw);
        let pitch: Rotation<Yawed, Pitched> = rot_x_by(pitch);
        let roll: Rotation<Pitched, Body> = rot_y_by(roll);
        yaw.then(&pitch).then(&roll)
    }

    /// The attitude of an attitude matrix `C_n^b` (inverse of [`Attitude::nav_to_body`]).
    ///
    /// From `C[1] = [−cθ·sψ, cθ·cψ, sθ]` and the third column `[−sγ·cθ, sθ, cγ·cθ]`:
    /// `θ = asin C₁₂`, `γ = atan2(−C₀₂, C₂₂)`, `ψ = atan2(−C₁₀, C₁₁)`, `A = −ψ mod 2π`.
    pub fn from_nav_to_body(c: &Rotation<Nav, Body>) -> Self {
        let m = &c.m;
        let pitch = libm::asin(m[1][2].clamp(-1.0, 1.0));
        let roll = libm::atan2(-m[0][2], m[2][2]);
        let yaw = libm::atan2(-m[1][0], m[1][1]);
        Self {
            azimuth: wrap_two_pi(-yaw),
            pitch,
            roll,
        }
    }
}
