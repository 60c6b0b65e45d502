//! What a record is checked for before its answer is given: the rows' screen (gaps and spikes,
//! [`screen`]), the physics the record must carry ([`physics`]) and whether its signal keeps
//! its phase in the encoder's angle ([`phase`]).

pub mod phase;
pub mod physics;
pub mod rest;
pub mod screen;

pub use phase::{Phase, Slip};
pub use physics::{Implausible, Warning};
pub use rest::{Rest, Resting};
pub use screen::{Gaps, Outliers, Screen, Screened};
