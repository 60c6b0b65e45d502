//! Records: the instrument's rows, and the CSV files that hold them (DESIGN.md §8).
//!
//! # Format
//!
//! A record is a CSV file with one sample a row. The first line that is neither blank nor a
//! comment (below) is a header, which is required; it must name these four columns, the gyro's
//! as one of two alternatives:
//!
//! ```text
//! time_s,encoder_rad,gyro_rad_s,accel_m_s2
//! time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2
//! ```
//!
//! | column            | meaning                                                       | unit   |
//! |-------------------|---------------------------------------------------------------|--------|
//! | `time_s`          | time of the sample                                            | s      |
//! | `encoder_rad`     | platform angle from the encoder, wrapped or unwrapped         | rad    |
//! | `gyro_rad_s`      | gyro rate reading at that instant                             | rad/s  |
//! | `gyro_dtheta_rad` | the gyro's angle increment over the interval (t_{k−1}, t_k] that ends at this row's time, rad; the first row's interval is taken as long as the second's | rad |
//! | `accel_m_s2`      | accelerometer specific-force reading at that instant          | m/s²   |
//!
//! A record holds exactly one of the two gyro columns ([`GyroOutput`]): `gyro_rad_s` for a gyro
//! that reports rates, `gyro_dtheta_rad` for one that reports angle increments (a ring laser
//! gyro's pulse counts). Before they are solved ([`crate::session`]),
//! [`northfinder_core::increments::Midpoints`] turns each row, with the row before it, into one
//! sample at the middle of its interval: the mean rate Δθ/Δt over the interval, the encoder and
//! the accelerometer interpolated to its middle (for the first row, the second row's step
//! mirrored). n rows give n samples, covering the same whole revolutions as a rate record of the
//! same rows; a record of a single row gives none.
//!
//! The paper's full configuration, three gyros and three accelerometers 120° apart
//! ([`crate::triad`]), is a *triad* record: `gyro1_rad_s`, `gyro2_rad_s`, `gyro3_rad_s` (or
//! `gyroK_dtheta_rad`) and `accel1_m_s2`, `accel2_m_s2`, `accel3_m_s2` in the place of the pair.
//! Either way a row is one [`Row`]: time, encoder, and up to three gyro and accelerometer
//! readings ([`Layout`] says how many the record has).
//!
//! Reading rules:
//!
//! - Columns may come in any order; extra columns are allowed and ignored. Column names are
//!   matched exactly, after trimming surrounding whitespace (and a UTF-8 byte-order mark on the
//!   first one). A required column named twice is an error, and so is a header that names both
//!   `gyro_rad_s` and `gyro_dtheta_rad`; a header with neither is missing a column (either is
//!   accepted). [`Layout::gyro`] tells which one the file had.
//! - Every row has as many fields as the header. Fields may carry surrounding whitespace, which
//!   is trimmed before parsing, and surrounding double quotes. Blank lines (empty or whitespace
//!   only), trailing ones included, are skipped, and so are comments: lines whose first
//!   character other than whitespace is `#`, anywhere in the file (a logger's settings above
//!   the header); before the header, a comment that names the record's columns is the header
//!   (`# time_s,encoder_rad,…`, as some loggers write it). A first line under the header that holds no number at all (a line of units)
//!   is an error of its own, which says so.
//! - Every value must parse as an `f64` and be finite (no `NaN`, no `inf`, no overflow to
//!   infinity).
//! - `time_s` must be strictly increasing from row to row. `encoder_rad` is *not* checked here
//!   (the core unwraps and checks it).
//! - At least one data row is required.
//! - A line may hold at most [`MAX_LINE`] bytes.
//!
//! Line numbers in errors are lines of the file, counted from 1 (the header is normally line 1).
//! Records are read a line at a time ([`Reader`]), so a file is never held whole to be read.
//!
//! Writing emits exactly the header above, with the gyro column of [`Layout::gyro`], then one
//! row per sample, each value printed with Rust's `{}` formatting of `f64` (the shortest text
//! that parses back to the same value), rows ending in `\n`. Reading what was written gives back
//! the same rows bit for bit, and the same [`Layout`].

mod columns;
mod error;
mod read;
mod write;

#[cfg(test)]
mod tests;

use std::path::Path;

use northfinder_core::Sample;

pub use columns::{triad_accel_column, triad_gyro_column, Columns};
pub use error::RecordError;
pub use read::{FileRows, Reader, RecentLines, MAX_LINE};
pub use write::{write_rows, write_rows_path};

/// Name of the time column, s.
pub const TIME_COLUMN: &str = "time_s";
/// Name of the encoder-angle column, rad.
pub const ENCODER_COLUMN: &str = "encoder_rad";
/// Name of the gyro-rate column, rad/s.
pub const GYRO_COLUMN: &str = "gyro_rad_s";
/// Name of the gyro angle-increment column, rad: the increment over the interval that ends at
/// the row's time. The alternative to [`GYRO_COLUMN`].
pub const GYRO_INCREMENT_COLUMN: &str = "gyro_dtheta_rad";
/// Name of the accelerometer column, m/s².
pub const ACCEL_COLUMN: &str = "accel_m_s2";

/// The required columns of a rate record, in the order [`Record::write`] writes them (an
/// increment record has [`GYRO_INCREMENT_COLUMN`] in the place of [`GYRO_COLUMN`]).
pub const COLUMNS: [&str; 4] = [TIME_COLUMN, ENCODER_COLUMN, GYRO_COLUMN, ACCEL_COLUMN];

/// What a record's gyro column holds, and so what [`Row::gyro`] holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum GyroOutput {
    /// The rate at the sample's instant, rad/s (column `gyro_rad_s`).
    #[default]
    Rate,
    /// The angle increment over the interval (t_{k−1}, t_k] that ends at the sample's time, rad
    /// (column `gyro_dtheta_rad`).
    Increment,
}

impl GyroOutput {
    /// Both kinds, rate first.
    pub const ALL: [GyroOutput; 2] = [GyroOutput::Rate, GyroOutput::Increment];

    /// The name of the record column that holds this kind of reading.
    pub fn column(self) -> &'static str {
        match self {
            GyroOutput::Rate => GYRO_COLUMN,
            GyroOutput::Increment => GYRO_INCREMENT_COLUMN,
        }
    }

    /// The kind whose column is named `name`, if any.
    pub fn from_column(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|g| g.column() == name)
    }

    /// The record's columns with this gyro column, in the order [`Record::write`] writes them.
    pub fn columns(self) -> [&'static str; 4] {
        [TIME_COLUMN, ENCODER_COLUMN, self.column(), ACCEL_COLUMN]
    }
}

/// How many gyro–accelerometer channels a record holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Channels {
    /// One gyro and one accelerometer.
    #[default]
    Pair,
    /// The paper's triad: three of each, 120° apart round the spin axis ([`crate::triad`]).
    Triad,
}

impl Channels {
    /// 1 or 3.
    pub fn count(self) -> usize {
        match self {
            Channels::Pair => 1,
            Channels::Triad => 3,
        }
    }
}

/// What a record's columns hold: how many channels, and what kind of gyro reading.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Layout {
    /// One pair or a triad.
    pub channels: Channels,
    /// Rates or increments.
    pub gyro: GyroOutput,
}

impl Layout {
    /// One pair whose gyro reports `gyro`.
    pub const fn pair(gyro: GyroOutput) -> Self {
        Self {
            channels: Channels::Pair,
            gyro,
        }
    }
}

/// One row of a record, for any number of channels: the time, the encoder, and each channel's
/// gyro and accelerometer reading at that instant (channels a record does not have read 0).
///
/// All values are SI: `gyro` is a rate (rad/s) or an increment (rad) as the record's
/// [`Layout::gyro`] says; `accel` is m/s².
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Row {
    /// Time, s.
    pub time: f64,
    /// Platform angle α from the encoder, rad (wrapped or unwrapped).
    pub encoder: f64,
    /// Gyro 1, 2, 3.
    pub gyro: [f64; 3],
    /// Accelerometer 1, 2, 3.
    pub accel: [f64; 3],
}

impl Row {
    /// The row of a single pair.
    pub const fn pair(time: f64, encoder: f64, gyro: f64, accel: f64) -> Self {
        Self {
            time,
            encoder,
            gyro: [gyro, 0.0, 0.0],
            accel: [accel, 0.0, 0.0],
        }
    }

    /// The core's sample of gyro `gyro` and accelerometer `accel` (0-based channels).
    pub const fn sample(&self, gyro: usize, accel: usize) -> Sample {
        Sample {
            time: self.time,
            encoder: self.encoder,
            gyro: self.gyro[gyro],
            accel: self.accel[accel],
        }
    }
}

impl From<Sample> for Row {
    fn from(s: Sample) -> Self {
        Row::pair(s.time, s.encoder, s.gyro, s.accel)
    }
}

/// A recorded run of the instrument: its rows, in time order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// What the rows hold.
    pub layout: Layout,
    /// The rows, time strictly increasing when read from a file.
    pub rows: Vec<Row>,
    /// The line of the file each row was read from (header = line 1); empty for a record that
    /// was not read from a file.
    pub lines: Vec<u64>,
    /// The line of its last row if that ended without a line feed (see
    /// [`Reader::unterminated`]).
    pub unterminated: Option<u64>,
    /// The line of a last line that ended without a line feed and was cut short, left out (see
    /// [`Reader::cut`]).
    pub cut: Option<u64>,
}

impl Record {
    /// A record of `rows` laid out as `layout`, not read from a file.
    pub fn new(layout: Layout, rows: Vec<Row>) -> Self {
        Record {
            layout,
            rows,
            lines: Vec::new(),
            unterminated: None,
            cut: None,
        }
    }

    /// A single pair's record of `samples`, whose `gyro` holds readings of the kind `gyro`.
    pub fn pair(samples: impl IntoIterator<Item = Sample>, gyro: GyroOutput) -> Self {
        Self::new(
            Layout::pair(gyro),
            samples.into_iter().map(Row::from).collect(),
        )
    }

    /// The samples of gyro `gyro` and accelerometer `accel` (0-based channels).
    pub fn samples(&self, gyro: usize, accel: usize) -> impl Iterator<Item = Sample> + Clone + '_ {
        self.rows.iter().map(move |r| r.sample(gyro, accel))
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.rows.len()
    }

    /// Whether the record has no rows.
    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The file line of row `index`: as read, or as it would be written (header on line 1,
    /// then one row a line).
    pub fn line(&self, index: usize) -> u64 {
        self.lines.get(index).copied().unwrap_or(index as u64 + 2)
    }

    /// Reads a record from the file at `path` (see the [module docs](self) for the format).
    ///
    /// Errors name the file as `path` displays. A file that cannot be opened is
    /// [`RecordError::Io`].
    pub fn read_path(path: &Path) -> Result<Record, RecordError> {
        Record::read_rows(Reader::open(path)?)
    }

    /// Reads a record from `source` (see the [module docs](self) for the format), validating
    /// every value as it goes; `source_name` names the input in error messages (typically the
    /// file's path).
    pub fn read<R: std::io::Read>(source: R, source_name: &str) -> Result<Record, RecordError> {
        Record::read_rows(Reader::new(std::io::BufReader::new(source), source_name))
    }

    fn read_rows<R: std::io::BufRead>(mut reader: Reader<R>) -> Result<Record, RecordError> {
        let mut record = Record::default();
        while let Some((line, row)) = reader.next_row()? {
            record.rows.push(row);
            record.lines.push(line);
        }
        if let Some((line, row)) = reader.finish()? {
            record.rows.push(row);
            record.lines.push(line);
        }
        record.layout = reader.layout().ok_or_else(|| reader.empty())?;
        record.unterminated = reader.unterminated();
        record.cut = reader.cut();
        Ok(record)
    }
}
