//! What is learnt from many simulated records: the Monte Carlo ([`montecarlo`], and its fused
//! form for white-noise-only scenarios, [`fused`]), the error budget without one ([`budget`],
//! from the lock-in's spectral windows, [`spectrum`]), parameter sweeps ([`sweep`]), the Allan
//! deviation ([`allan`]) and the summary statistics they share ([`stats`]).

pub mod allan;
pub mod budget;
pub mod calibration;
pub mod design;
pub mod fused;
pub mod montecarlo;
pub mod spectrum;
pub mod stats;
pub mod sweep;
