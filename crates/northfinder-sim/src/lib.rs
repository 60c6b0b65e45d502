//! # northfinder-sim
//!
//! The simulator of the northfinder toolkit: scenario files in data-sheet units
//! ([`scenario`]), the instrument's parts ([`instrument`]), simulated records ([`simulate`]),
//! and the studies made of many of them ([`study`]: the Monte Carlo, the error budget, sweeps,
//! the Allan deviation, time to north), and calibration campaigns ([`campaign`]). Records are
//! solved by `northfinder-solve`, as a user's are.
#![warn(missing_docs)]

pub mod calibration;
pub mod campaign;
pub mod instrument;
pub mod scenario;
pub mod simulate;
pub mod study;

pub use scenario::Scenario;
