//! A platform at rest at the record's ends: a logger started before the motor, or left running
//! after the platform stopped.
//!
//! The lock-in needs the platform turning steadily; the core refuses a record that starts with
//! its encoder still for [`DIRECTION_ROWS`] rows, and one still for more than [`MAX_STILL`] rows
//! anywhere, and rows at rest at the end of a record that ends on a revolution's boundary would
//! join its last revolution (their readings all at one angle, the spin missing from the gyro),
//! and wreck it. So a run of rows reading one encoder angle (to within [`BAND`]: an encoder at
//! rest may flicker by a count) is held here until it ends, and left out:
//!
//! - at the start, when it is more than [`DIRECTION_ROWS`] rows (the core could take no
//!   direction from it), all but its last row (where the spin starts from);
//! - at the end, when its rows after the first (the spin's last) are more than
//!   [`TRAILING_ROWS`] and four times the longest run of the turning record (an encoder coarser
//!   than a sample's turn repeats its reading for as many rows as a count takes: those runs are
//!   its resolution, not a stop).
//!
//! Every other run is let through as it came, so that a record with no rest at its ends is
//! solved row for row as before. A run of more than [`MAX_STILL`] rows in the middle, the
//! platform stopped and then turned again, is refused ([`crate::SolveError::Stopped`]): a
//! lock-in cannot bridge it. What was left out is counted ([`Resting`]) and warned of.

use crate::record::Row;
use northfinder_core::sample::{DIRECTION_ROWS, MAX_STILL};

/// A trailing run of one encoder reading longer than this (and than four times the record's
/// longest while turning) is a platform stopped.
pub const TRAILING_ROWS: usize = 8;

/// Readings within this of a run's first (rad, 2″: six counts of a 22-bit encoder) are one
/// reading: an encoder at rest on the edge of a count flickers between its neighbours. A
/// platform turning takes far more a row (0.05° at 5 °/s and 100 Hz), and one whose 65 rows
/// stayed within it would be turning at 2″ in 0.65 s: a revolution in a day.
pub const BAND: f64 = 1e-5;

/// Rows left out at one end of a record: how many, and the times of the first and the last.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// Rows left out.
    pub rows: usize,
    /// The first one's time, s.
    pub from: f64,
    /// The last one's time, s.
    pub to: f64,
}

impl Span {
    fn of(held: &[(usize, u64, Row)]) -> Option<Self> {
        Some(Self {
            rows: held.len(),
            from: held.first()?.2.time,
            to: held.last()?.2.time,
        })
    }

    fn extend(&mut self, time: f64) {
        self.rows += 1;
        self.to = time;
    }
}

/// The rows left out at rest at each end.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Resting {
    /// At the start, before the platform turned.
    pub leading: Option<Span>,
    /// At the end, after it stopped.
    pub trailing: Option<Span>,
}

/// Why [`Rest`] cannot let a record through.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Still {
    /// The platform stood still for `span` and then turned again, at row `index` (0-based).
    Stopped {
        /// The row it turned again at.
        index: usize,
        /// The rows it stood still.
        span: Span,
    },
    /// The encoder read one angle in every row.
    Never {
        /// The rows.
        rows: usize,
    },
}

/// The filter (see the module docs), before the screen.
#[derive(Clone, Debug, Default)]
pub struct Rest {
    /// The current run's encoder reading.
    reading: Option<f64>,
    /// Its rows waiting (row index, line, row), until it ends or is known to be a rest: the
    /// whole first run, and of every later run its repeats (its first row has gone through).
    held: Vec<(usize, u64, Row)>,
    /// The run, once it is known to be a rest (its rows left out).
    resting: Option<Span>,
    /// Whether the encoder has changed its reading since the first row.
    turned: bool,
    /// The longest run that ended after the platform turned.
    longest: usize,
    left: Resting,
}

/// The rows a run at the start must reach to be a rest: one more than the core holds while it
/// waits for the spin's direction.
const LEADING_ROWS: usize = DIRECTION_ROWS + 1;

/// The rows a run in the middle must reach to be a stop: one more than the core takes as an
/// encoder's resolution (MAX_STILL repeats after the first reading).
const STOPPED_ROWS: usize = MAX_STILL as usize + 2;

impl Rest {
    /// What was left out so far.
    pub fn resting(&self) -> Resting {
        self.left
    }

    /// Whether `encoder` reads the current run's angle, within [`BAND`] taken the short way
    /// round (a wrapped encoder's 2π is its 0). A NaN reads none.
    #[inline]
    fn within(&self, encoder: f64) -> bool {
        self.reading
            .is_some_and(|r| northfinder_core::angle::short(encoder - r).abs() <= BAND)
    }

    /// Whether a row reading `encoder` goes straight through, taken as [`Rest::push`] would
    /// take it: the usual row, a new reading after a run of one row of a platform that has
    /// turned. Else it must go to [`Rest::push`].
    #[inline]
    pub fn through(&mut self, encoder: f64) -> bool {
        let usual =
            self.turned && self.held.is_empty() && self.resting.is_none() && !self.within(encoder);
        if usual {
            self.longest = self.longest.max(1);
            self.reading = Some(encoder);
        }
        usual
    }

    /// Takes row `index` (from `line`); calls `emit` with each row let through, in order.
    pub fn push<E: From<Still>>(
        &mut self,
        index: usize,
        line: u64,
        row: Row,
        emit: &mut impl FnMut(usize, u64, Row) -> Result<(), E>,
    ) -> Result<(), E> {
        if self.within(row.encoder) {
            match &mut self.resting {
                // At rest at the start: the run's latest row is kept, for the first step of
                // the spin; the one before it is left out.
                Some(span) if !self.turned => {
                    let kept = core::mem::replace(&mut self.held[0], (index, line, row));
                    span.extend(kept.2.time);
                }
                Some(span) => span.extend(row.time),
                None => {
                    self.held.push((index, line, row));
                    if !self.turned && self.held.len() >= LEADING_ROWS {
                        let kept = self.held.pop().expect("the run's latest row");
                        self.resting = Span::of(&self.held);
                        self.held = vec![kept];
                    } else if self.turned && 1 + self.held.len() >= STOPPED_ROWS {
                        self.resting = Span::of(&self.held);
                        self.held.clear();
                    }
                }
            }
            return Ok(());
        }
        // A new reading: the run before it has ended.
        match self.resting.take() {
            Some(span) if self.turned => return Err(Still::Stopped { index, span }.into()),
            Some(span) => self.left.leading = Some(span),
            None if self.turned => self.longest = self.longest.max(1 + self.held.len()),
            None => {}
        }
        self.turned |= self.reading.is_some();
        self.reading = Some(row.encoder);
        for (i, l, r) in self.held.drain(..) {
            emit(i, l, r)?;
        }
        // Once the platform has turned, a run's first row goes through at once (the usual
        // run is that row alone); only its repeats wait.
        if self.turned {
            return emit(index, line, row);
        }
        self.held.push((index, line, row));
        Ok(())
    }

    /// The record has ended: the last run let through, or left out as a platform stopped.
    pub fn finish<E: From<Still>>(
        &mut self,
        emit: &mut impl FnMut(usize, u64, Row) -> Result<(), E>,
    ) -> Result<(), E> {
        if let Some(span) = self.resting.take() {
            if !self.turned {
                return Err(Still::Never {
                    rows: span.rows + self.held.len(),
                }
                .into());
            }
            self.left.trailing = Some(span);
            return Ok(());
        }
        // The last run's first row, the spin's last, has gone through; its repeats, if they
        // are a stop, are left out.
        if self.turned && self.held.len() > TRAILING_ROWS.max(4 * self.longest) {
            self.left.trailing = Span::of(&self.held);
            self.held.clear();
        }
        for (i, l, r) in self.held.drain(..) {
            emit(i, l, r)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Row k at time k/100 s reading `encoder`, its gyro k (to follow it through).
    fn row(k: usize, encoder: f64) -> Row {
        Row::pair(k as f64 * 0.01, encoder, k as f64, 9.8)
    }

    /// The rows let through (their gyro, i.e. their k) and what was left out, or the error.
    fn run(encoders: &[f64]) -> Result<(Vec<usize>, Resting), Still> {
        let mut rest = Rest::default();
        let mut out = Vec::new();
        let mut emit = |i: usize, line: u64, r: Row| -> Result<(), Still> {
            assert_eq!(line, i as u64 + 2, "each row keeps its line");
            assert_eq!(r.gyro[0], i as f64, "each row keeps its index");
            out.push(i);
            Ok(())
        };
        for (k, &e) in encoders.iter().enumerate() {
            // As the session takes rows: the usual one straight through.
            if rest.through(e) {
                emit(k, k as u64 + 2, row(k, e))?;
            } else {
                rest.push(k, k as u64 + 2, row(k, e), &mut emit)?;
            }
        }
        rest.finish(&mut emit)?;
        Ok((out, rest.resting()))
    }

    /// A platform turning 0.01 rad a row for `n` rows from `from`.
    fn turning(from: f64, n: usize) -> Vec<f64> {
        (0..n).map(|k| from + 0.01 * k as f64).collect()
    }

    #[test]
    fn a_turning_record_goes_through_whole() {
        let encoders = turning(0.0, 500);
        let (out, left) = run(&encoders).unwrap();
        assert_eq!(out, (0..500).collect::<Vec<_>>());
        assert_eq!(left, Resting::default());
    }

    /// An encoder coarser than a sample's turn (a count every 28 rows): its runs are its
    /// resolution, the last one (20 rows) too, and a first one of 64 rows as well.
    #[test]
    fn a_coarse_encoders_runs_go_through() {
        let mut encoders: Vec<f64> = (0..280).map(|k| (k / 28) as f64 * 0.1).collect();
        encoders.extend([1.0; 20]);
        let (out, left) = run(&encoders).unwrap();
        assert_eq!(out.len(), 300);
        assert_eq!(left, Resting::default());
        let mut encoders = vec![0.0; 64];
        encoders.extend(turning(0.01, 100));
        assert_eq!(run(&encoders).unwrap().0.len(), 164);
    }

    /// 100 rows at rest before the spin: the first 99 left out, the last (where the spin starts
    /// from) kept; 40 at rest after it: left out, the spin's last row kept.
    #[test]
    fn rest_at_the_ends_is_left_out() {
        let mut encoders = vec![0.5; 100];
        encoders.extend(turning(0.51, 300));
        let last = *encoders.last().unwrap();
        encoders.extend([last; 40]);
        let (out, left) = run(&encoders).unwrap();
        assert_eq!(out, (99..400).collect::<Vec<_>>());
        let (leading, trailing) = (left.leading.unwrap(), left.trailing.unwrap());
        assert_eq!((leading.rows, leading.from, leading.to), (99, 0.0, 0.98));
        assert_eq!((trailing.rows, trailing.from, trailing.to), (40, 4.0, 4.39));
    }

    /// An encoder at rest flickering by a count (0.31″ of a 22-bit one) reads one angle; at
    /// rest on 2π of a wrapped one, between 2π − q and 0, too.
    #[test]
    fn a_flickering_encoder_at_rest_is_at_rest() {
        let q = core::f64::consts::TAU / 4_194_304.0;
        let flicker = |k: usize| [0.0, q, 0.0, -q][k % 4];
        let mut encoders: Vec<f64> = (0..100).map(|k| 0.5 + flicker(k)).collect();
        encoders.extend(turning(0.51, 300));
        let last = *encoders.last().unwrap();
        encoders.extend((0..40).map(|k| last + flicker(k + 1)));
        let (out, left) = run(&encoders).unwrap();
        assert_eq!(out, (99..400).collect::<Vec<_>>());
        assert_eq!(left.leading.map(|s| s.rows), Some(99));
        assert_eq!(left.trailing.map(|s| s.rows), Some(40));
        let wrapped: Vec<f64> = (0..100)
            .map(|k| {
                if k % 2 == 0 {
                    core::f64::consts::TAU - q
                } else {
                    0.0
                }
            })
            .collect();
        assert_eq!(run(&wrapped), Err(Still::Never { rows: 100 }));
    }

    /// A trailing run of eight repeats is let through (a record may end on a few), nine are
    /// a stop; four times a coarse encoder's runs likewise.
    #[test]
    fn a_stop_is_longer_than_the_encoders_runs() {
        for (repeats, stopped) in [(8, false), (9, true)] {
            let mut encoders = turning(0.0, 300);
            encoders.extend([2.99; 1].repeat(repeats));
            let (out, left) = run(&encoders).unwrap();
            assert_eq!(left.trailing.is_some(), stopped, "{repeats}");
            assert_eq!(out.len(), if stopped { 300 } else { 300 + repeats });
        }
        let mut encoders: Vec<f64> = (0..280).map(|k| (k / 28) as f64 * 0.1).collect();
        // The run's first row and 4 × 28 after it: its resolution; one more: a stop.
        encoders.extend([1.0; 28 * 4 + 1]);
        assert_eq!(run(&encoders).unwrap().0.len(), 280 + 28 * 4 + 1);
        encoders.push(1.0);
        let (out, left) = run(&encoders).unwrap();
        assert_eq!(
            (out.len(), left.trailing.map(|s| s.rows)),
            (281, Some(28 * 4 + 1))
        );
    }

    /// Still for more rows than the core takes as an encoder's resolution, then turning again:
    /// refused at the row it turns at; never turning: refused.
    #[test]
    fn a_stop_in_the_middle_and_no_spin_are_refused() {
        let mut encoders = turning(0.0, 300);
        encoders.extend([2.99; 1101]);
        encoders.extend(turning(3.0, 100));
        match run(&encoders) {
            Err(Still::Stopped { index, span }) => {
                assert_eq!(index, 1401);
                assert_eq!(span.rows, 1101);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(run(&[0.3; 200]), Err(Still::Never { rows: 200 }));
        // Shorter than a rest at the start: through, for the core to judge.
        assert_eq!(run(&[0.3; 50]).unwrap().0.len(), 50);
    }
}
