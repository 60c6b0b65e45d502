//! # northfinder-core
//!
//! The part of a dynamic gyro north finder that a firmware runs: `no_std`, no heap.
//!
//! A ring laser gyro and a pendulous accelerometer, both skewed from the rotation axis of a
//! single-axis platform that spins on a vehicle at rest, see Earth rate and gravity modulated into
//! once-per-revolution sinusoids. Lock-in amplifiers measure them; the accelerometer's gives pitch
//! and roll, the gyro's the heading, the means the sensors' constant drifts.
//!
//! - [`frame`], [`attitude`]: frames in the types, the attitude and its matrix `C_n^b`.
//! - [`earth`]: Earth rate and WGS84 normal gravity at a [`Site`].
//! - [`sensor`]: a sensor's sensitive axis on the platform.
//! - [`model`]: the forward model, what ideal sensors read.
//! - [`bandpass`]: the paper's band-pass pre-filter at the rotation frequency.
//! - [`lockin`]: the angle-domain lock-in amplifier (configuration apart from running sums).
//! - [`window`]: the lock-in's window, rectangular or tapered at the record's ends.
//! - [`beside`]: the noise beside the rotation frequency, the σ's measure.
//! - [`spread`]: the noise at the rotation frequency, from the revolutions' own outputs.
//! - [`solve`]: attitude and drifts from the lock-in outputs.
//! - [`increments`]: RLG angle increments turned into rates without a phase error.
//! - [`steady`]: where the platform's rate became steady, from the encoder.
//! - [`finder`]: the streaming north finder that ties them together.
//! - [`trace`]: the finder's sums as linear forms of the readings, for many records on one encoder.
//! - [`bound`]: closed-form accuracy bounds.
//! - [`units`]: data-sheet units in SI.
//!
//! Conventions (ENU navigation frame; body x right, y forward, z up; azimuth clockwise from north
//! in [0, 2π); pitch nose-up positive; roll right-side-down positive) are those of the project's
//! DESIGN.md §2. Everything is SI inside.
#![no_std]
#![warn(missing_docs)]

pub mod angle;
pub mod attitude;
pub mod bandpass;
pub mod beside;
pub mod bound;
pub mod earth;
pub mod error;
pub mod finder;
pub mod frame;
pub mod increments;
pub mod lockin;
pub mod model;
pub mod sample;
pub mod sensor;
pub mod solve;
pub mod spread;
pub mod steady;
pub mod trace;
pub mod units;
pub mod window;

// Whether the processor has AVX (for the sums worked in its 256-bit registers, without FMA: the
// same roundings as without it).
#[cfg(target_arch = "x86_64")]
cpufeatures::new!(avx, "avx");

pub use attitude::Attitude;
pub use earth::Site;
pub use error::Error;
pub use finder::{Config, NorthFinder};
pub use lockin::Reference;
pub use sample::Sample;
pub use sensor::SensorAxis;
pub use solve::{Geometry, Solution};
