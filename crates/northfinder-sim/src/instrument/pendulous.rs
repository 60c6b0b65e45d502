//! The pendulous accelerometer's output chain: scale factor, bias, noise, quantization.
//!
//! For a specific force f along its (true) sensitive axis the accelerometer reads
//!
//! `a = lsb · round( ((1 + k)·f + b(t) + n) / lsb )`,
//!
//! with k the scale-factor error, b the bias (constant plus bias instability: [`crate::instrument::drift`]),
//! n the white noise (the per-sample white noise and the velocity random walk combined), and no
//! quantization when the LSB is 0. Rounding to the nearest LSB keeps the quantization unbiased.
//! The centripetal term of a proof mass off the rotation axis is part of f
//! ([`crate::simulate`]); so is the motion of the base.

/// The accelerometer as configured (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pendulous {
    /// Scale-factor error k (relative).
    pub scale_factor: f64,
    /// One least significant bit, m/s² (0: no quantization).
    pub lsb: f64,
    /// Distance of the proof mass from the rotation axis, m.
    pub radius: f64,
}

impl Pendulous {
    /// The reading for specific force `f`, bias `bias` and noise `noise` (all m/s²).
    pub fn read(&self, f: f64, bias: f64, noise: f64) -> f64 {
        let a = (1.0 + self.scale_factor) * f + bias + noise;
        if self.lsb > 0.0 {
            self.lsb * (a / self.lsb).round()
        } else {
            a
        }
    }
}
