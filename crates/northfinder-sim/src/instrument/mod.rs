//! The instrument's parts, each the model of one physical thing and its errors: the spinning
//! [`platform`] and the vehicle's [`base`] under it, the [`encoder`] that reads the platform
//! angle, the ring laser gyro ([`rlg`]) and the [`pendulous`] accelerometer, and the noise
//! processes their drifts are made of ([`drift`], [`process`]), and the random sway's
//! resonance ([`resonance`]).

pub mod base;
pub mod drift;
pub mod encoder;
pub mod pendulous;
pub mod phasor;
pub mod platform;
pub mod process;
pub mod resonance;
pub mod rlg;
