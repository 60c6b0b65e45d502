//! # northfinder-solve
//!
//! Solving the records of a dynamic gyro north finder, simulated or real: what a user with
//! logger files, the Python package and any other front end depend on. No simulator inside.
//!
//! - [`record`]: the record CSV format, read a line at a time and written; one [`Row`] shape
//!   for a pair or a triad, rates or increments.
//! - [`Setup`]: the site, the sensors' geometry and the solver's options.
//! - [`Method`]: the paper's square-wave lock-in, the sine and optimal lock-ins, the band-pass
//!   ([`bandpass`]) and the static baseline ([`indexed`]).
//! - [`Session`]: the streaming session, one row at a time, that the batch solve and `solve
//!   --follow` both are.
//! - [`solve`](solve()), [`solve_path`], [`solve_rows`]: the one way in for a whole record.
//! - [`calibration`]: a campaign's calibration fitted ([`calibration::fit`]) and applied.
//! - [`triad`]: the paper's three channels combined.
//! - [`checks`]: the screen of the rows and the physics every answer is checked against.
//! - [`output`]: files written whole or not at all.
//!
//! ```no_run
//! use northfinder_solve::{solve_path, Method, Pairing, Setup};
//! use northfinder_core::{Geometry, Site};
//!
//! let site = Site { latitude: 30f64.to_radians(), height: 50.0 };
//! let setup = Setup::new(site, Geometry::PAPER)?;
//! let solved = solve_path("rec.csv".as_ref(), &setup, Method::Optimal, Pairing::All)?;
//! println!("azimuth {:.4}°", solved.solution.attitude.azimuth.to_degrees());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![warn(missing_docs)]

pub mod bandpass;
pub mod calibration;
pub mod checks;
pub mod error;
pub mod indexed;
pub mod method;
pub mod output;
pub mod record;
pub mod session;
pub mod setup;
pub mod solve;
pub mod triad;

pub use checks::Warning;
pub use error::{Error, SolveError};
pub use method::Method;
pub use record::{Channels, GyroOutput, Layout, Record, Row};
pub use session::{Assessed, Pairing, Session};
pub use setup::Setup;
pub use solve::{
    solve, solve_located, solve_path, solve_rows, solve_rows_each, solve_stream, Solved,
};
