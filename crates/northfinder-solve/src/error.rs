//! Why a record could not be solved.

use core::fmt;

use crate::checks::Implausible;
use crate::method::Method;
use crate::record::RecordError;

/// Why a solve was refused, before or while its rows were solved.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum SolveError {
    /// The core refused a row ([`northfinder_core::Error::index`] names it: 0-based, in the rows
    /// given) or the answer.
    Core(northfinder_core::Error),
    /// The method cannot run one row at a time ([`Method::streams`]).
    CannotStream {
        /// The method.
        method: Method,
    },
    /// A pairing of channels was asked of a record of one pair.
    PairNeedsTriad,
    /// Rows are missing over more of the platform's turn than the lock-in can bridge.
    GapTooLong {
        /// The row after the gap, 0-based.
        index: usize,
        /// The time between the rows around it, s.
        time: f64,
        /// The encoder's step across it, rad.
        step: f64,
    },
    /// The encoder's reading changed in one row by more than a turn in radians can (or fell by
    /// about 360, as a column of degrees does at its wrap, or by about 1, as a column of turns
    /// does): the column is not in radians.
    EncoderUnits {
        /// The row, 0-based.
        index: usize,
        /// The column's change across it, in the column's unit.
        step: f64,
        /// Whether it is a column of turns wrapping at 1.
        turns: bool,
    },
    /// The record cannot be what its header says ([`crate::checks::physics`]).
    Implausible(Implausible),
    /// The platform stood still in the middle of the record and then turned again
    /// ([`crate::checks::rest`]).
    Stopped {
        /// The row it turned again at, 0-based.
        index: usize,
        /// The rows it stood still.
        rows: usize,
        /// For how long, s.
        seconds: f64,
    },
    /// The encoder read one angle in every row: the platform never turned.
    NeverTurned {
        /// The rows.
        rows: usize,
    },
    /// The band-pass cannot ring down and leave a whole revolution in the record's steady part.
    RingDown {
        /// The ring-down the band-pass drops, s.
        settle: f64,
        /// The steady part's length, s.
        steady: f64,
        /// One revolution, s.
        revolution: f64,
    },
    /// A calibration was given for a triad record.
    CalibratedTriad,
    /// The calibration was made against another nominal skew than the solve is told.
    CalibrationSkew {
        /// "gyro" or "accelerometer".
        sensor: &'static str,
        /// The skew the solve is told, rad.
        told: f64,
        /// The skew the calibration was made against, rad.
        calibrated: f64,
    },
    /// The calibration has no correction for the method.
    NotCalibrated {
        /// The method.
        method: Method,
    },
    /// A pairing of channels the triad does not have.
    NoSuchPair {
        /// The gyro's channel, 0-based.
        gyro: usize,
        /// The accelerometer's channel, 0-based.
        accel: usize,
    },
}

impl From<northfinder_core::Error> for SolveError {
    fn from(e: northfinder_core::Error) -> Self {
        SolveError::Core(e)
    }
}

impl SolveError {
    /// The 0-based index of the row the error concerns, if it concerns one.
    pub fn index(&self) -> Option<usize> {
        match self {
            SolveError::Core(e) => e.index(),
            SolveError::GapTooLong { index, .. } => Some(*index),
            SolveError::EncoderUnits { index, .. } => Some(*index),
            SolveError::Stopped { index, .. } => Some(*index),
            _ => None,
        }
    }

    /// The message without the row index, for callers that name the row their own way (a
    /// file's line, say).
    pub fn problem(&self) -> String {
        match self {
            SolveError::Core(e) => e.problem().to_string(),
            other => other.to_string(),
        }
    }
}

impl fmt::Display for SolveError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SolveError::Core(e) => write!(f, "{e}"),
            SolveError::CannotStream { method } => write!(
                f,
                "the {} method cannot follow a record as it grows ({}); solve the finished \
                 record without --follow",
                method.name(),
                match method {
                    Method::PaperBandPass =>
                        "it band-passes the whole record after a first pass over it",
                    Method::Indexed => "it fits the dwells of the whole record at once",
                    _ => "it needs the whole record",
                }
            ),
            SolveError::GapTooLong { time, step, .. } => write!(
                f,
                "rows missing: the platform turned {:.2}° in the {time:.3} s since the previous \
                 row (at most {:.0}° can be bridged; the lock-in needs the platform's whole turn \
                 covered)",
                step.abs() / northfinder_core::units::DEG,
                northfinder_core::finder::MAX_STEP / northfinder_core::units::DEG
            ),
            SolveError::EncoderUnits { step, .. } if (step.abs() - 360.0).abs() < 45.0 => write!(
                f,
                "the encoder's reading jumped by {step:+.4} in one row, as a column of degrees \
                 does where it wraps at 360 (a turn is 2π rad): the column must be in radians; \
                 multiply it by π/180"
            ),
            SolveError::EncoderUnits {
                step, turns: true, ..
            } => write!(
                f,
                "the encoder's reading changed by {step:+.6} in one row, as a column of turns (a \
                 fraction of a revolution) does where it wraps at 1 (a turn is 2π rad): the \
                 column must be in radians; multiply it by 2π"
            ),
            SolveError::EncoderUnits { step, .. } => write!(
                f,
                "the encoder's reading changed by {step:+.6} in one row, more than a whole turn \
                 (2π) in radians: the column must be in radians; if it holds an encoder's \
                 counts, multiply it by 2π over the counts in a revolution; if degrees, by π/180"
            ),
            SolveError::Implausible(i) => write!(f, "{i}"),
            SolveError::Stopped { rows, seconds, .. } => write!(
                f,
                "the platform stood still for {seconds:.2} s ({rows} rows, the encoder reading \
                 one angle) and then turned again: the lock-in needs one steady spin; solve the \
                 parts before and after the stop apart"
            ),
            SolveError::NeverTurned { rows } => write!(
                f,
                "the platform did not turn: the encoder read one angle in all {rows} rows"
            ),
            SolveError::RingDown {
                settle,
                steady,
                revolution,
            } => write!(
                f,
                "the band-pass rings down for {settle:.1} s (9 Q/(π f_r)) and then needs a whole \
                 revolution, {revolution:.1} s: the record's steady part is only {steady:.1} s \
                 (record at least {:.0} s, or solve with the paper method)",
                (settle + revolution).ceil()
            ),
            SolveError::CalibratedTriad => f.write_str(
                "a calibration applies to one gyro–accelerometer pair; this record is a triad \
                 (calibrate and solve each pairing with --pair)",
            ),
            SolveError::CalibrationSkew {
                sensor,
                told,
                calibrated,
            } => write!(
                f,
                "the calibration was made against a nominal {sensor} skew of {:.4}°, and this \
                 solve is told {:.4}°: solve with the skew it was made against, or calibrate \
                 again",
                calibrated / northfinder_core::units::DEG,
                told / northfinder_core::units::DEG
            ),
            SolveError::NotCalibrated { method } => write!(
                f,
                "the calibration has no terms for the {} method (each method sees the \
                 platform's once-per-revolution terms its own way): calibrate with --method {}",
                method.name(),
                method.name()
            ),
            SolveError::PairNeedsTriad => f.write_str(
                "a pairing of channels needs a triad record (columns gyro1…3, accel1…3); this \
                 record has one pair",
            ),
            SolveError::NoSuchPair { gyro, accel } => write!(
                f,
                "there is no pairing of gyro {} with accelerometer {}: a triad has channels 1, 2 \
                 and 3",
                gyro + 1,
                accel + 1
            ),
        }
    }
}

impl std::error::Error for SolveError {}

/// Why a record file could not be solved: it could not be read, or its rows could not be
/// solved. Either message names the file and, where it can, the line.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The file could not be read as a record.
    #[error(transparent)]
    Record(#[from] RecordError),
    /// The record was read but not solved.
    #[error("{}", located(file, *line, error))]
    Solve {
        /// The record's name.
        file: String,
        /// The line of the row at fault, if a row is.
        line: Option<u64>,
        /// Why.
        error: SolveError,
    },
}

fn located(file: &str, line: Option<u64>, error: &SolveError) -> String {
    match line {
        Some(line) => format!("record `{file}`, line {line}: {}", error.problem()),
        None => format!("record `{file}`: {error}"),
    }
}

impl Error {
    /// A solve error on record `file`, its row index turned into a line by `line`.
    pub fn solve(file: &str, line: impl FnOnce(usize) -> u64, error: SolveError) -> Self {
        Error::Solve {
            file: file.to_owned(),
            line: error.index().map(line),
            error,
        }
    }
}

impl From<crate::checks::rest::Still> for SolveError {
    fn from(still: crate::checks::rest::Still) -> Self {
        use crate::checks::rest::Still;
        match still {
            Still::Stopped { index, span } => SolveError::Stopped {
                index,
                rows: span.rows,
                seconds: span.to - span.from,
            },
            Still::Never { rows } => SolveError::NeverTurned { rows },
        }
    }
}
