//! The vehicle's attitude: azimuth, pitch and roll, and its attitude matrix `C_n^b`.

use crate::angle::{wrap_two_pi, Turn};
#[cfg(test)]
use crate::frame::{rot_x_by, rot_y_by, rot_z_by};
use crate::frame::{Body, Nav, Rotation};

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

/// The frame after the yaw rotation (private step of the attitude sequence, in the reference
/// product the multiplied-out matrix is tested against).
#[cfg(test)]
#[derive(Clone, Copy, Debug)]
struct Yawed;
/// The frame after yaw and pitch (as [`Yawed`]).
#[cfg(test)]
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

    /// [`Attitude::nav_to_body`] of the turns of yaw ψ, pitch θ and roll γ: the product
    /// `R_y(γ)·R_x(θ)·R_z(ψ)` multiplied out,
    ///
    /// ```text
    /// [ cγ·cψ − sγ·(sθ·sψ)   cγ·sψ + sγ·(sθ·cψ)   −sγ·cθ ]
    /// [ −cθ·sψ               cθ·cψ                 sθ     ]
    /// [ sγ·cψ + cγ·(sθ·sψ)   sγ·sψ − cγ·(sθ·cψ)   cγ·cθ  ]
    /// ```
    ///
    /// each entry rounded as the matrices' product rounds it (their zeros add nothing), so the
    /// same bits as [`Rotation::then`] of the three elementary rotations, but for the sign of
    /// an entry that is exactly zero (tested).
    pub fn nav_to_body_by(yaw: Turn, pitch: Turn, roll: Turn) -> Rotation<Nav, Body> {
        let (cy, sy) = (yaw.cos, yaw.sin);
        let (cp, sp) = (pitch.cos, pitch.sin);
        let (cr, sr) = (roll.cos, roll.sin);
        // R_x(θ)·R_z(ψ), rows 0 and 2 (row 1 is C's own).
        let (a, b) = ([cy, sy, 0.0], [sp * sy, -sp * cy, cp]);
        Rotation::from_matrix([
            [
                cr * a[0] + -sr * b[0],
                cr * a[1] + -sr * b[1],
                cr * a[2] + -sr * b[2],
            ],
            [cp * -sy, cp * cy, sp],
            [
                sr * a[0] + cr * b[0],
                sr * a[1] + cr * b[1],
                sr * a[2] + cr * b[2],
            ],
        ])
    }

    /// The product of the elementary rotations, the reference [`Attitude::nav_to_body_by`]
    /// is tested against.
    #[cfg(test)]
    fn nav_to_body_product(yaw: Turn, pitch: Turn, roll: Turn) -> Rotation<Nav, Body> {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The multiplied-out matrix is the product of the elementary rotations to the bit (an exact
    /// zero's sign aside), over angles in every quadrant (a fixed-seed LCG's) and at the axes'
    /// own angles.
    #[test]
    fn the_multiplied_out_matrix_is_the_product_to_the_bit() {
        let mut state: u64 = 0x2545_f491_4f6c_dd1d;
        let mut angle = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 8.0 - 4.0
        };
        let q = core::f64::consts::FRAC_PI_2;
        let axes = [[0.0; 3], [q, q, q], [-q, 0.0, q], [2.0 * q, -q, 0.0]];
        for case in 0..10_004 {
            let [y, p, r] = axes
                .get(case)
                .copied()
                .unwrap_or_else(|| [angle(), angle(), angle()]);
            let (y, p, r) = (Turn::of(y), Turn::of(p), Turn::of(r));
            let fast = Attitude::nav_to_body_by(y, p, r);
            let product = Attitude::nav_to_body_product(y, p, r);
            for i in 0..3 {
                for j in 0..3 {
                    let (a, b) = (fast.m[i][j], product.m[i][j]);
                    // An exact zero may carry the other sign (the product's added zeros turn
                    // −0 into +0); any other entry is the same to the bit.
                    assert!(
                        a.to_bits() == b.to_bits() || (a == 0.0 && b == 0.0),
                        "entry {i}{j}: {a} vs {b}"
                    );
                }
            }
        }
    }
}
