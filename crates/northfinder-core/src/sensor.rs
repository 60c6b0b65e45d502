//! The instrument's geometry: where each sensor's sensitive axis points on the platform.

use crate::angle::Turn;
use crate::frame::{Body, Vector};

/// The magic skew β = arccos(1/√3) = 54.7356°: the angle between each axis of an orthogonal triad
/// and the triad's body diagonal, which the paper (its §2.2) puts on the rotation axis.
pub const MAGIC_SKEW: f64 = 0.955_316_618_124_509_3;

/// A sensor's sensitive axis on the spinning platform.
///
/// The axis lies in a plane with the rotation axis (body z), at the skew β from it, and its
/// horizontal projection sits at the azimuth offset δ (right-handed about z) from the platform's
/// zero. At platform angle α it points along (DESIGN.md §2)
///
/// `u(α) = [−sin(α+δ)·sin β,  cos(α+δ)·sin β,  cos β]`  (body frame).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorAxis {
    /// Skew β from the rotation axis, rad, in (0, π/2].
    pub skew: f64,
    /// Azimuth offset δ on the platform, rad, right-handed about body z.
    pub azimuth_offset: f64,
}

impl SensorAxis {
    /// The paper's axis: skew arccos(1/√3), no azimuth offset.
    pub const PAPER: Self = Self {
        skew: MAGIC_SKEW,
        azimuth_offset: 0.0,
    };

    /// An axis at skew β and no azimuth offset.
    pub const fn skewed(skew: f64) -> Self {
        Self {
            skew,
            azimuth_offset: 0.0,
        }
    }

    /// The sensor's phase at platform angle α: α + δ.
    pub fn phase(&self, alpha: f64) -> f64 {
        alpha + self.azimuth_offset
    }

    /// The unit sensitive axis `u(α)` in the body frame.
    pub fn direction(&self, alpha: f64) -> Vector<Body> {
        Self::direction_by(Turn::of(self.phase(alpha)), Turn::of(self.skew))
    }

    /// `u = [−sin(α+δ)·sin β, cos(α+δ)·sin β, cos β]` from the turns of the phase α + δ and
    /// of the skew β.
    pub fn direction_by(phase: Turn, skew: Turn) -> Vector<Body> {
        Vector::rfu(-phase.sin * skew.sin, phase.cos * skew.sin, skew.cos)
    }
}
