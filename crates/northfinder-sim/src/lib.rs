//! # northfinder-sim
//!
//! The simulator and the data files of the northfinder toolkit: scenario files in data-sheet
//! units ([`scenario`]), simulated records ([`simulate`]), record CSV files ([`record`]) and the
//! Monte Carlo ([`montecarlo`]) and its parameter sweeps ([`sweep`]).
#![warn(missing_docs)]

pub mod allan;
pub mod base;
pub mod budget;
pub mod drift;
pub mod encoder;
pub mod fused;
pub mod montecarlo;
pub mod pendulous;
pub mod platform;
pub mod process;
pub mod rlg;
pub mod scenario;
pub mod simulate;
pub mod spectrum;
pub mod stats;
pub mod sweep;

pub use scenario::Scenario;
