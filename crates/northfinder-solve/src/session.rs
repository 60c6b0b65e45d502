//! The streaming session: a record solved one row at a time, for any channel count and either
//! gyro output, by the method asked for. The batch solve ([`crate::solve`]) and `solve --follow`
//! are both this machine.
//!
//! - Rates go to one [`NorthFinder`] per solved channel.
//! - Increments first pass the channel's [`Midpoints`]: row k, with row k − 1, becomes one
//!   sample at the middle of its interval (see [`northfinder_core::increments`]); the first row
//!   is held until the second arrives.
//! - A triad's channels are solved side by side and combined after every revolution and at the
//!   end ([`crate::triad::combine`]), or one pairing is solved alone ([`Pairing::Pair`]).
//!
//! Row indices in errors are 0-based indices of the rows pushed, in both gyro modes (in
//! increment mode midpoint k comes from rows k − 1 and k and is reported as row k).

use northfinder_core::increments::Midpoints;
use northfinder_core::solve::Problem;
use northfinder_core::{Error, NorthFinder, Solution};

use crate::method::Method;
use crate::record::{Channels, GyroOutput, Layout, Row};
use crate::setup::Setup;
use crate::SolveError;

/// Which of a record's channels are solved.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Pairing {
    /// Every channel: a pair's one, or a triad's three combined.
    #[default]
    All,
    /// One gyro with one accelerometer of a triad (0-based channels, each 0…2).
    Pair {
        /// The gyro's channel.
        gyro: usize,
        /// The accelerometer's channel.
        accel: usize,
    },
}

impl Pairing {
    /// The (gyro, accelerometer) channels solved for a record of `channels`, checked.
    pub fn pairs(self, channels: Channels) -> Result<Vec<(usize, usize)>, SolveError> {
        match (self, channels) {
            (Pairing::All, c) => Ok((0..c.count()).map(|k| (k, k)).collect()),
            (Pairing::Pair { .. }, Channels::Pair) => Err(SolveError::PairNeedsTriad),
            (Pairing::Pair { gyro, accel }, Channels::Triad) if gyro < 3 && accel < 3 => {
                Ok(vec![(gyro, accel)])
            }
            (Pairing::Pair { gyro, accel }, Channels::Triad) => {
                Err(SolveError::NoSuchPair { gyro, accel })
            }
        }
    }
}

/// One solved channel: its finder and, for increments, its converter.
#[derive(Clone, Debug)]
struct Channel {
    gyro: usize,
    accel: usize,
    finder: NorthFinder,
    midpoints: Midpoints,
}

/// A record being solved, one row at a time (see the module docs).
#[derive(Clone, Debug)]
pub struct Session {
    method: Method,
    layout: Layout,
    channels: Vec<Channel>,
    /// Channel 1's problem: what combined channels are solved with.
    problem: Problem,
    rows: usize,
}

impl Session {
    /// A session solving rows laid out as `layout` with `setup` by `method`; the channels of
    /// `pairing`. A method that cannot run one row at a time ([`Method::streams`]) is refused by
    /// name.
    pub fn new(
        setup: &Setup,
        method: Method,
        layout: Layout,
        pairing: Pairing,
    ) -> Result<Self, SolveError> {
        if !method.streams() {
            return Err(SolveError::CannotStream { method });
        }
        let geometries = setup.channels(layout.channels);
        let channels = pairing
            .pairs(layout.channels)?
            .into_iter()
            .map(|(gyro, accel)| {
                let geometry = northfinder_core::Geometry {
                    gyro: geometries[gyro].gyro,
                    accel: geometries[accel].accel,
                };
                Ok(Channel {
                    gyro,
                    accel,
                    finder: NorthFinder::new(setup.config_for(method, geometry)?),
                    midpoints: Midpoints::new(),
                })
            })
            .collect::<Result<Vec<_>, Error>>()?;
        Ok(Self {
            method,
            layout,
            problem: setup.config(method)?.problem,
            channels,
            rows: 0,
        })
    }

    /// The method being run.
    pub fn method(&self) -> Method {
        self.method
    }

    /// What the rows hold.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// Rows pushed so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Whole revolutions completed so far in the steady part.
    pub fn revolutions(&self) -> u32 {
        self.channels[0].finder.revolutions()
    }

    /// Feeds one row. Returns `Some(n)` when it let revolution n complete. An error's index
    /// ([`Error::index`]) is the row's.
    pub fn push(&mut self, row: Row) -> Result<Option<u32>, Error> {
        let mut done = None;
        for c in &mut self.channels {
            let sample = row.sample(c.gyro, c.accel);
            done = match self.layout.gyro {
                GyroOutput::Rate => c.finder.push(sample)?,
                GyroOutput::Increment => {
                    let mut done = None;
                    for midpoint in c.midpoints.push(sample)? {
                        done = c.finder.push(midpoint)?.or(done);
                    }
                    done
                }
            };
        }
        self.rows += 1;
        Ok(done)
    }

    /// The estimate over the whole steady revolutions completed so far.
    pub fn estimate(&self) -> Result<Solution, Error> {
        self.combined(|c| c.finder.estimate())
    }

    /// The answer over every whole steady revolution, the last row's arc closed.
    pub fn finish(self) -> Result<Solution, Error> {
        let problem = self.problem;
        let solutions = self
            .channels
            .into_iter()
            .map(|c| c.finder.finish())
            .collect::<Result<Vec<_>, _>>()?;
        combined(solutions, &problem)
    }

    fn combined(
        &self,
        solve: impl Fn(&Channel) -> Result<Solution, Error>,
    ) -> Result<Solution, Error> {
        let solutions = self
            .channels
            .iter()
            .map(solve)
            .collect::<Result<Vec<_>, _>>()?;
        combined(solutions, &self.problem)
    }
}

/// One channel's solution as it is; several combined ([`crate::triad::combine`]).
pub(crate) fn combined(mut solutions: Vec<Solution>, problem: &Problem) -> Result<Solution, Error> {
    if solutions.len() == 1 {
        return Ok(solutions.remove(0));
    }
    crate::triad::combine(&solutions, problem)
}

#[cfg(test)]
mod tests {
    use super::*;
    use northfinder_core::error::Quantity;
    use northfinder_core::{Geometry, Sample, Site};

    /// The sine method's session of one pair: these tests are about rows, not methods.
    fn run(samples: Vec<Sample>, output: GyroOutput) -> Result<Solution, Error> {
        let setup = Setup::new(
            Site {
                latitude: 0.5,
                height: 0.0,
            },
            Geometry::PAPER,
        )
        .unwrap();
        let mut session =
            Session::new(&setup, Method::Sine, Layout::pair(output), Pairing::All).unwrap();
        for s in samples {
            session.push(Row::from(s))?;
        }
        session.finish()
    }

    /// Steady spin of 0.05° a sample; the gyro values do not matter to these errors.
    fn samples(n: usize) -> Vec<Sample> {
        (0..n)
            .map(|k| Sample {
                time: k as f64 * 0.01,
                encoder: k as f64 * 8.726_646_259_971_648e-4,
                gyro: 1e-3,
                accel: 5.0,
            })
            .collect()
    }

    #[test]
    fn increment_errors_name_the_input_sample() {
        // Row 2 is the first whose step can go against the direction of the step before it.
        for bad in [2, 3, 500, 999] {
            let mut s = samples(1000);
            s[bad].encoder = s[bad - 1].encoder - 1e-4;
            for output in GyroOutput::ALL {
                let e = run(s.clone(), output).unwrap_err();
                assert_eq!(e, Error::EncoderReversed { index: bad }, "{output:?}");
            }
            let mut s = samples(1000);
            s[bad].encoder = s[bad - 1].encoder;
            for output in GyroOutput::ALL {
                let e = run(s.clone(), output).unwrap_err();
                assert_eq!(e, Error::EncoderStalled { index: bad }, "{output:?}");
            }
        }
        // The midpoints around a stalled row still advance, by half a step: only the row check
        // sees it.
        let mut s = samples(1000);
        s[1].encoder = s[0].encoder;
        let e = run(s, GyroOutput::Increment).unwrap_err();
        assert_eq!(e, Error::EncoderStalled { index: 1 });
        let mut s = samples(1000);
        s[600].encoder = s[599].encoder + 1.0;
        for output in GyroOutput::ALL {
            let e = run(s.clone(), output).unwrap_err();
            assert!(
                matches!(e, Error::EncoderStepTooLarge { index: 600, .. }),
                "{output:?}: {e:?}"
            );
        }
    }

    #[test]
    fn increment_input_checks_come_first() {
        for bad in [0, 1, 999] {
            let mut s = samples(1000);
            s[bad].gyro = f64::NAN;
            let e = run(s, GyroOutput::Increment).unwrap_err();
            assert_eq!(
                e,
                Error::NonFinite {
                    index: bad,
                    quantity: Quantity::Gyro
                }
            );
        }
        for bad in [1, 700] {
            let mut s = samples(1000);
            s[bad].time = s[bad - 1].time;
            let e = run(s, GyroOutput::Increment).unwrap_err();
            assert_eq!(e, Error::TimeNotIncreasing { index: bad });
        }
    }

    #[test]
    fn increment_mode_keeps_the_rows_whole_revolutions() {
        // 7200 rows of 0.05° are exactly one revolution, in either mode: the midpoints' arcs
        // tile [α_{−1}, α_{n−1}] as the rates' tile [α_0 − dα/2, α_{n−1} + dα/2].
        for revolutions in [1u32, 2] {
            let n = 7200 * revolutions as usize;
            for output in GyroOutput::ALL {
                let s = run(samples(n), output).unwrap();
                let d = &s.demodulation;
                assert_eq!(d.revolutions, revolutions, "{output:?}");
                assert_eq!(d.first_sample, 0, "{output:?}");
                assert_eq!(d.samples_used, n, "{output:?}");
            }
        }
        // One row short is not.
        for output in GyroOutput::ALL {
            let e = run(samples(7199), output).unwrap_err();
            match e {
                Error::TooFewRevolutions { revolutions } => {
                    assert!((revolutions - 7199.0 / 7200.0).abs() < 1e-9, "{output:?}");
                }
                e => panic!("{output:?}: {e:?}"),
            }
        }
        // A single row gives no midpoint, and so no revolution.
        let e = run(samples(1), GyroOutput::Increment).unwrap_err();
        assert!(matches!(e, Error::TooFewRevolutions { .. }), "{e:?}");
    }
}
