//! Whether the once-per-revolution signal keeps its phase in the encoder's angle: the
//! accelerometer's, which is strong (its noise is 10⁻⁴ of it) and carries no drift of its own.
//!
//! If the encoder's angle is the platform's true angle times 1 + s (counts per revolution off,
//! a gear ratio, an encoder on the wrong shaft), every signal that turns once per true
//! revolution slips in encoder phase by 2π·s each revolution, and the heading takes about π·s
//! rad from it (0.001 of scale: 11′). The accelerometer's fit with a phase drift,
//!
//! ```text
//! a = D + I·cos α + Q·sin α + τ·(I'·cos α + Q'·sin α)
//! ```
//!
//! (α the encoder's angle, τ the time), gives its phase's rate `φ̇ = (Q'·I − I'·Q)/(I² + Q²)`
//! (rad/s), and the encoder's scale error as seen `s = −φ̇/ω` (ω the spin). A tilt that changes
//! during the record (a vehicle settling) shows here too. Warned of when φ̇ is more than
//! [`SIGMAS`] of its σ (from the fit's residuals) and the scale more than [`SCALE_WARN`].

use northfinder_core::lockin::LeastSquares;

/// How many of its σ a phase drift must be to be warned of.
pub const SIGMAS: f64 = 5.0;

/// The scale error below which a phase drift is not warned of: 10⁻⁵, 0.1′ of heading.
pub const SCALE_WARN: f64 = 1e-5;

/// The accelerometer's fit with a phase drift (see the module docs), fed row by row.
#[derive(Clone, Copy, Debug, Default)]
pub struct Phase {
    fit: LeastSquares<5>,
    origin: Option<f64>,
}

/// A phase drift's measure: the scale error it implies and its σ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slip {
    /// `s = −φ̇/ω`.
    pub scale: f64,
    /// Its σ.
    pub sigma: f64,
}

impl Phase {
    /// Adds a row: its time, encoder angle and accelerometer reading.
    pub fn add(&mut self, time: f64, encoder: f64, accel: f64) {
        let tau = time - *self.origin.get_or_insert(time);
        let (s, c) = encoder.sin_cos();
        self.fit.add(&[1.0, c, s, tau * c, tau * s], accel);
    }

    /// The slip over the rows, at spin `rate` (rad/s); None if the rows do not determine it.
    pub fn slip(&self, rate: f64) -> Option<Slip> {
        let solved = self.fit.solve()?;
        let [_, i, q, di, dq] = solved.theta;
        let power = i * i + q * q;
        if !(power > 0.0 && rate != 0.0) {
            return None;
        }
        // φ = atan2(Q, I) over the record: dφ/dτ = (I·Q' − Q·I')/(I² + Q²).
        let rate_of_phase = (i * dq - q * di) / power;
        // Its σ, linearised in the drift terms (I, Q are far better known than I', Q').
        let (gi, gq) = (-q / power, i / power);
        let v = solved.variance
            * (gi * gi * solved.inverse[3][3]
                + 2.0 * gi * gq * solved.inverse[3][4]
                + gq * gq * solved.inverse[4][4]);
        Some(Slip {
            scale: -rate_of_phase / rate,
            sigma: v.max(0.0).sqrt() / rate.abs(),
        })
    }
}
