//! What a record is checked for before its answer is given: the rows' screen (gaps and spikes,
//! [`screen`]), the physics the record must carry ([`physics`]) and whether its signal keeps
//! its phase in the encoder's angle ([`phase`]), whether a wrapped encoder wraps at 2π
//! ([`wrap`]), and a platform at rest at the record's ends ([`rest`]).

pub mod phase;
pub mod physics;
pub mod rest;
pub mod screen;
pub mod wrap;

pub use phase::{Phase, Phases, Slip, Turned};
pub use physics::{Implausible, Warning};
pub use rest::{Rest, Resting};
pub use screen::{Gaps, Outliers, Screen, Screened};
pub use wrap::{Turn, Wraps};
