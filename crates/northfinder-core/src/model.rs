//! The forward model: what an ideal gyro and accelerometer on the platform read (DESIGN.md §3).
//!
//! It is computed with the attitude matrix, not with the closed-form sinusoids that the solver
//! inverts, so the two are independent statements of the same physics.

use crate::attitude::Attitude;
use crate::earth::Site;
use crate::frame::{Body, Vector};
use crate::sensor::SensorAxis;

/// The inputs a sensor on the platform feels while the vehicle stands still: Earth rate and
/// specific force, both resolved in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inputs {
    /// `W = ω_ie^b = C_n^b · ω_ie^n`, rad/s.
    pub earth_rate: Vector<Body>,
    /// `f^b = C_n^b · [0, 0, g]`, m/s² (the reaction to gravity, pointing up when level).
    pub specific_force: Vector<Body>,
}

impl Inputs {
    /// The inputs at a site, for a vehicle at rest with the given attitude.
    pub fn at(site: &Site, attitude: &Attitude) -> Self {
        let c = attitude.nav_to_body();
        Self {
            earth_rate: c.apply(site.earth_rate()),
            specific_force: c.apply(Vector::enu(0.0, 0.0, site.gravity())),
        }
    }

    /// An ideal gyro's reading `u(α) · (W + α̇·e_z)`, rad/s, with α̇ the platform rate (rad/s).
    pub fn gyro(&self, axis: &SensorAxis, alpha: f64, alpha_rate: f64) -> f64 {
        self.gyro_along(axis.direction(alpha), alpha_rate)
    }

    /// [`Inputs::gyro`] along the sensitive axis `u` itself: `u · (W + α̇·e_z)`.
    pub fn gyro_along(&self, u: Vector<Body>, alpha_rate: f64) -> f64 {
        let spin = Vector::rfu(0.0, 0.0, alpha_rate);
        u.dot(self.earth_rate + spin)
    }

    /// An ideal accelerometer's reading `u(α) · f^b`, m/s².
    pub fn accel(&self, axis: &SensorAxis, alpha: f64) -> f64 {
        self.accel_along(axis.direction(alpha))
    }

    /// [`Inputs::accel`] along the sensitive axis `u` itself: `u · f^b`.
    pub fn accel_along(&self, u: Vector<Body>) -> f64 {
        u.dot(self.specific_force)
    }
}
