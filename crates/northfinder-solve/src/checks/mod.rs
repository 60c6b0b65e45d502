//! What a record is checked for before its answer is given: the rows' screen (gaps and spikes,
//! [`screen`]) and the physics the record must carry ([`physics`]).

pub mod physics;
pub mod screen;

pub use physics::{Implausible, Warning};
pub use screen::{Gaps, Outliers, Screen, Screened};
