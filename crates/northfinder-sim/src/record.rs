//! Reading and writing records: the instrument's samples as CSV (DESIGN.md §8).
//!
//! # Format
//!
//! A record is a CSV file with one sample a row. The first non-blank line is a header, which is
//! required; it must name these four columns, the gyro's as one of two alternatives:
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
//! gyro's pulse counts). Before they are solved ([`crate::method::run`]),
//! [`northfinder_core::increments::Midpoints`] turns each row, with the row before it, into one
//! sample at the middle of its interval: the mean rate Δθ/Δt over the interval, the encoder and
//! the accelerometer interpolated to its middle (for the first row, the second row's step
//! mirrored). n rows give n samples, covering the same whole revolutions as a rate record of the
//! same rows; a record of a single row gives none.
//!
//! Reading rules:
//!
//! - Columns may come in any order; extra columns are allowed and ignored. Column names are
//!   matched exactly, after trimming surrounding whitespace (and a UTF-8 byte-order mark on the
//!   first one). A required column named twice is an error, and so is a header that names both
//!   `gyro_rad_s` and `gyro_dtheta_rad`; a header with neither is missing a column (either is
//!   accepted). [`Record::gyro`] tells which one the file had.
//! - Every row has as many fields as the header. Fields may carry surrounding whitespace, which
//!   is trimmed before parsing. Blank lines (empty or whitespace only), trailing ones included,
//!   are skipped.
//! - Every value must parse as an `f64` and be finite (no `NaN`, no `inf`, no overflow to
//!   infinity).
//! - `time_s` must be strictly increasing from row to row. `encoder_rad` is *not* checked here
//!   (the core unwraps and checks it).
//! - At least one data row is required.
//!
//! Line numbers in errors are lines of the file, counted from 1 (the header is normally line 1).
//!
//! Writing emits exactly the header above, with the gyro column of [`Record::gyro`], then one
//! row per sample, each value printed with Rust's `{}` formatting of `f64` (the shortest text
//! that parses back to the same value), rows ending in `\n`. Reading what was written gives back
//! the same samples bit for bit, and the same [`GyroOutput`].

use std::fs::File;
use std::io::{self, BufWriter, Read, Write};
use std::path::Path;

use northfinder_core::Sample;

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

/// What a record's gyro column holds, and so what [`Sample::gyro`] holds.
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

/// A recorded run of the instrument: its samples, in time order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Record {
    /// The samples, time strictly increasing when read from a file. Their `gyro` is what the
    /// gyro column holds: a rate (rad/s) or an increment (rad), as [`Record::gyro`] says.
    pub samples: Vec<Sample>,
    /// The line of the file each sample was read from (header = line 1); empty for a record
    /// that was not read from a file.
    pub lines: Vec<u64>,
    /// What the samples' `gyro` holds: which gyro column the file has, or will be written with.
    pub gyro: GyroOutput,
    /// A triad record's further readings, one entry a sample: gyro 2, gyro 3, accelerometer 2,
    /// accelerometer 3 (the samples hold gyro 1 and accelerometer 1); empty for a single pair.
    pub more: Vec<[f64; 4]>,
}

/// What went wrong reading or writing a record.
///
/// Every message names the file (the `source_name` given to [`Record::read`], or the path) and,
/// where it applies, the line of the file (header = line 1), the column and the offending text.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RecordError {
    /// The file could not be opened.
    #[error("cannot open record `{file}`: {source}")]
    Io {
        /// The file.
        file: String,
        /// The underlying error.
        source: io::Error,
    },
    /// Reading failed after the file was opened.
    #[error("cannot read record `{file}`: {source}")]
    Read {
        /// The file.
        file: String,
        /// The underlying error.
        source: io::Error,
    },
    /// The file has no header, or a header but no data rows.
    #[error("record `{file}` is empty: it needs a header and at least one data row")]
    Empty {
        /// The file.
        file: String,
    },
    /// A required column is not in the header.
    #[error(
        "record `{file}` has no column `{column}`{}",
        missing_text(alternative, found)
    )]
    MissingColumn {
        /// The file.
        file: String,
        /// The required column that is missing.
        column: String,
        /// The column that is accepted in its place, if there is one (`gyro_dtheta_rad` for
        /// `gyro_rad_s`), which is missing too.
        alternative: Option<String>,
        /// The (trimmed) column names the header does have, in order.
        found: Vec<String>,
    },
    /// The header names both gyro columns, `gyro_rad_s` and `gyro_dtheta_rad`.
    #[error(
        "record `{file}`, line {line}: the header has both `gyro_rad_s` and `gyro_dtheta_rad`; \
         a record holds exactly one of them (the gyro's rate or its angle increment)"
    )]
    BothGyroColumns {
        /// The file.
        file: String,
        /// The header's line.
        line: u64,
    },
    /// A required column is named more than once in the header.
    #[error(
        "record `{file}`, line {line}: column `{column}` appears more than once in the header"
    )]
    DuplicateColumn {
        /// The file.
        file: String,
        /// The header's line.
        line: u64,
        /// The repeated column.
        column: String,
    },
    /// A value does not parse as a number.
    #[error("record `{file}`, line {line}, column `{column}`: `{value}` is not a number")]
    NotANumber {
        /// The file.
        file: String,
        /// The line of the file.
        line: u64,
        /// The column.
        column: String,
        /// The offending text, trimmed.
        value: String,
    },
    /// A value is NaN or infinite (or overflows to infinity).
    #[error("record `{file}`, line {line}, column `{column}`: `{value}` is not finite")]
    NotFinite {
        /// The file.
        file: String,
        /// The line of the file.
        line: u64,
        /// The column.
        column: String,
        /// The offending text, trimmed.
        value: String,
    },
    /// `time_s` does not increase strictly from the previous data row.
    #[error(
        "record `{file}`, line {line}, column `time_s`: time {value} s does not increase \
         (previous row: {previous} s)"
    )]
    TimeNotIncreasing {
        /// The file.
        file: String,
        /// The line of the file.
        line: u64,
        /// The previous row's time, s.
        previous: f64,
        /// This row's time, s.
        value: f64,
    },
    /// Malformed CSV: a row with the wrong number of fields, invalid UTF-8, ….
    #[error("record `{file}`, line {line}: {message}")]
    Csv {
        /// The file.
        file: String,
        /// The line of the file where the bad row starts.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// Writing (or creating the file) failed.
    #[error("cannot write record{}: {source}", write_target(file))]
    Write {
        /// The file, when writing to a path.
        file: Option<String>,
        /// The underlying error.
        source: io::Error,
    },
}

fn list_columns(found: &[String]) -> String {
    if found.is_empty() {
        "none".to_owned()
    } else {
        found
            .iter()
            .map(|c| format!("`{c}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

fn missing_text(alternative: &Option<String>, found: &[String]) -> String {
    match alternative {
        Some(a) => format!(
            " or `{a}` (either is accepted; columns found: {})",
            list_columns(found)
        ),
        None => format!(" (columns found: {})", list_columns(found)),
    }
}

fn write_target(file: &Option<String>) -> String {
    match file {
        Some(f) => format!(" `{f}`"),
        None => String::new(),
    }
}

/// A rate record ([`GyroOutput::Rate`]) of the samples.
impl From<Vec<Sample>> for Record {
    fn from(samples: Vec<Sample>) -> Self {
        Record::with_output(samples, GyroOutput::Rate)
    }
}

/// Where a record's columns are, from its header: the one home of the header and row rules,
/// for [`Record::read`] and for readers that take a record a line at a time (`solve --follow`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Columns {
    /// The header's trimmed names.
    names: Vec<String>,
    /// Index of time, encoder, gyro and accelerometer in a row.
    index: [usize; 4],
    /// What the gyro column holds.
    pub gyro: GyroOutput,
    /// A triad record's further columns: gyro 2, gyro 3, accelerometer 2, accelerometer 3.
    more: Option<[usize; 4]>,
}

/// A triad record's column of gyro `k` (1, 2, 3) for `output`: `gyroK_rad_s` or `gyroK_dtheta_rad`.
pub fn triad_gyro_column(output: GyroOutput, k: usize) -> String {
    match output {
        GyroOutput::Rate => format!("gyro{k}_rad_s"),
        GyroOutput::Increment => format!("gyro{k}_dtheta_rad"),
    }
}

/// A triad record's column of accelerometer `k`: `accelK_m_s2`.
pub fn triad_accel_column(k: usize) -> String {
    format!("accel{k}_m_s2")
}

impl Columns {
    /// The columns of a header (its fields, untrimmed: surrounding whitespace and a leading
    /// byte-order mark are dropped); `file` and `line` name it in errors.
    pub fn from_header<'a>(
        fields: impl IntoIterator<Item = &'a str>,
        file: &str,
        line: u64,
    ) -> Result<Self, RecordError> {
        let names: Vec<String> = fields
            .into_iter()
            .enumerate()
            .map(|(i, h)| {
                let h = if i == 0 {
                    h.trim_start_matches('\u{feff}')
                } else {
                    h
                };
                h.trim().to_owned()
            })
            .collect();
        if names.iter().all(|n| n.is_empty()) {
            return Err(RecordError::Empty {
                file: file.to_owned(),
            });
        }
        // Index of each required column in the header, in the order of `COLUMNS`; the gyro's is
        // whichever of its two alternatives the header has.
        let position = |column: &str| -> Result<Option<usize>, RecordError> {
            let mut hits = names
                .iter()
                .enumerate()
                .filter(|(_, n)| n.as_str() == column);
            match (hits.next(), hits.next()) {
                (Some((i, _)), None) => Ok(Some(i)),
                (None, _) => Ok(None),
                (Some(_), Some(_)) => Err(RecordError::DuplicateColumn {
                    file: file.to_owned(),
                    line,
                    column: column.to_owned(),
                }),
            }
        };
        let missing = |column: &str, alternative: Option<&str>| RecordError::MissingColumn {
            file: file.to_owned(),
            column: column.to_owned(),
            alternative: alternative.map(str::to_owned),
            found: names.clone(),
        };
        // A triad record: gyro1…3 and accel1…3 in the place of the single pair.
        for output in GyroOutput::ALL {
            if names.iter().any(|n| *n == triad_gyro_column(output, 1)) {
                let need =
                    |column: String| position(&column)?.ok_or_else(|| missing(&column, None));
                let index = [
                    need(TIME_COLUMN.to_owned())?,
                    need(ENCODER_COLUMN.to_owned())?,
                    need(triad_gyro_column(output, 1))?,
                    need(triad_accel_column(1))?,
                ];
                let more = [
                    need(triad_gyro_column(output, 2))?,
                    need(triad_gyro_column(output, 3))?,
                    need(triad_accel_column(2))?,
                    need(triad_accel_column(3))?,
                ];
                return Ok(Self {
                    names,
                    index,
                    gyro: output,
                    more: Some(more),
                });
            }
        }
        let mut index = [0usize; 4];
        let mut gyro = GyroOutput::Rate;
        for (slot, &column) in index.iter_mut().zip(COLUMNS.iter()) {
            *slot = if column == GYRO_COLUMN {
                let rate = names.iter().any(|n| n == GYRO_COLUMN);
                let increment = names.iter().any(|n| n == GYRO_INCREMENT_COLUMN);
                if rate && increment {
                    return Err(RecordError::BothGyroColumns {
                        file: file.to_owned(),
                        line,
                    });
                }
                gyro = if increment {
                    GyroOutput::Increment
                } else {
                    GyroOutput::Rate
                };
                position(gyro.column())?
                    .ok_or_else(|| missing(GYRO_COLUMN, Some(GYRO_INCREMENT_COLUMN)))?
            } else {
                position(column)?.ok_or_else(|| missing(column, None))?
            };
        }
        Ok(Self {
            names,
            index,
            gyro,
            more: None,
        })
    }

    /// Whether the header is a triad's.
    pub fn is_triad(&self) -> bool {
        self.more.is_some()
    }

    /// A triad row's further readings (gyro 2, gyro 3, accelerometer 2, accelerometer 3), each a
    /// finite number; None for a single-pair header. The row's field count is
    /// [`Columns::parse_row`]'s to check.
    pub fn parse_more<'a>(
        &self,
        fields: impl IntoIterator<Item = &'a str>,
        file: &str,
        line: u64,
    ) -> Result<Option<[f64; 4]>, RecordError> {
        let Some(more) = self.more else {
            return Ok(None);
        };
        let fields: Vec<&str> = fields.into_iter().collect();
        let mut values = [0.0; 4];
        for (value, &i) in values.iter_mut().zip(more.iter()) {
            let text = fields.get(i).copied().unwrap_or("");
            *value = parse_value(text, file, line, &self.names[i])?;
        }
        Ok(Some(values))
    }

    /// The sample of a data row (its fields, untrimmed): as many fields as the header, each
    /// required one a finite number. `file` and `line` name it in errors. (Whether time
    /// increases is the caller's to check, across rows.)
    pub fn parse_row<'a>(
        &self,
        fields: impl IntoIterator<Item = &'a str>,
        file: &str,
        line: u64,
    ) -> Result<Sample, RecordError> {
        let fields: Vec<&str> = fields.into_iter().collect();
        if fields.len() != self.names.len() {
            return Err(RecordError::Csv {
                file: file.to_owned(),
                line,
                message: format!(
                    "expected {} fields as in the header, found {}",
                    self.names.len(),
                    fields.len()
                ),
            });
        }
        let columns = self.gyro.columns();
        let mut values = [0.0f64; 4];
        for ((value, &i), &column) in values.iter_mut().zip(self.index.iter()).zip(columns.iter()) {
            *value = parse_value(fields[i], file, line, column)?;
        }
        let [time, encoder, gyro, accel] = values;
        Ok(Sample {
            time,
            encoder,
            gyro,
            accel,
        })
    }
}

impl Record {
    /// A record of `samples` whose `gyro` holds readings of the kind `gyro`, not read from a file.
    pub fn with_output(samples: Vec<Sample>, gyro: GyroOutput) -> Self {
        Record {
            samples,
            lines: Vec::new(),
            gyro,
            more: Vec::new(),
        }
    }

    /// A triad record: `samples` hold gyro 1 and accelerometer 1, `more` the other channels
    /// ([`Record::more`]).
    pub fn triad(samples: Vec<Sample>, more: Vec<[f64; 4]>, gyro: GyroOutput) -> Self {
        Record {
            more,
            ..Self::with_output(samples, gyro)
        }
    }

    /// The file line of sample `index`: as read, or as it would be written (header on line 1,
    /// then one sample a line).
    pub fn line(&self, index: usize) -> u64 {
        self.lines.get(index).copied().unwrap_or(index as u64 + 2)
    }

    /// Reads a record from the file at `path` (see the [module docs](self) for the format).
    ///
    /// Errors name the file as `path` displays. A file that cannot be opened is
    /// [`RecordError::Io`].
    pub fn read_path(path: &Path) -> Result<Record, RecordError> {
        let name = path.display().to_string();
        let file = File::open(path).map_err(|source| RecordError::Io {
            file: name.clone(),
            source,
        })?;
        Record::read(file, &name)
    }

    /// Reads a record from `reader` (see the [module docs](self) for the format), validating
    /// every value as it goes.
    ///
    /// `source_name` names the input in error messages (typically the file's path). The whole
    /// input is read into memory first. The record's [`Record::gyro`] is the kind of the gyro
    /// column the header has; its samples' `gyro` is that column's value, unconverted.
    pub fn read<R: Read>(mut reader: R, source_name: &str) -> Result<Record, RecordError> {
        let file = || source_name.to_owned();
        let mut data = Vec::new();
        reader
            .read_to_end(&mut data)
            .map_err(|source| RecordError::Read {
                file: file(),
                source,
            })?;
        let data = data.as_slice();
        let mut rdr = csv::ReaderBuilder::new()
            .has_headers(true)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(data);

        let header = rdr
            .headers()
            .map_err(|e| csv_error(e, data, source_name))?
            .clone();
        let header_line = header.position().map_or(1, |p| record_line(data, p));
        let columns = Columns::from_header(header.iter(), source_name, header_line)?;
        let gyro = columns.gyro;

        let mut samples = Vec::new();
        let mut lines = Vec::new();
        let mut extra = Vec::new();
        let mut row = csv::StringRecord::new();
        let mut previous_time: Option<f64> = None;
        loop {
            let more = rdr
                .read_record(&mut row)
                .map_err(|e| csv_error(e, data, source_name))?;
            if !more {
                break;
            }
            let line = row.position().map_or(0, |p| record_line(data, p));
            // A whitespace-only line reads as one empty field.
            if row.len() == 1 && row[0].trim().is_empty() {
                continue;
            }
            let sample = columns.parse_row(row.iter(), source_name, line)?;
            let time = sample.time;
            if let Some(previous) = previous_time {
                if time <= previous {
                    return Err(RecordError::TimeNotIncreasing {
                        file: file(),
                        line,
                        previous,
                        value: time,
                    });
                }
            }
            previous_time = Some(time);
            if let Some(more) = columns.parse_more(row.iter(), source_name, line)? {
                extra.push(more);
            }
            samples.push(sample);
            lines.push(line);
        }

        if samples.is_empty() {
            return Err(RecordError::Empty { file: file() });
        }
        Ok(Record {
            samples,
            lines,
            gyro,
            more: extra,
        })
    }

    /// Writes the record to `w`: the header `time_s,encoder_rad,gyro_rad_s,accel_m_s2` (with
    /// `gyro_dtheta_rad` in the place of `gyro_rad_s` for an increment record, as
    /// [`Record::gyro`] says), then one row per sample, each value in Rust's shortest round-trip
    /// `{}` form.
    ///
    /// Nothing is validated: non-finite values are written as `NaN`/`inf` (which
    /// [`Record::read`] rejects). Output is buffered internally and flushed before returning.
    pub fn write<W: Write>(&self, w: W) -> Result<(), RecordError> {
        self.write_inner(w)
            .map_err(|source| RecordError::Write { file: None, source })
    }

    /// Writes the record to a new file at `path` (created or truncated), as [`Record::write`].
    pub fn write_path(&self, path: &Path) -> Result<(), RecordError> {
        let err = |source| RecordError::Write {
            file: Some(path.display().to_string()),
            source,
        };
        let f = File::create(path).map_err(err)?;
        self.write_inner(f).map_err(err)
    }

    fn write_inner<W: Write>(&self, w: W) -> io::Result<()> {
        let mut w = BufWriter::new(w);
        if self.more.is_empty() {
            writeln!(w, "{}", self.gyro.columns().join(","))?;
            for s in &self.samples {
                writeln!(w, "{},{},{},{}", s.time, s.encoder, s.gyro, s.accel)?;
            }
        } else {
            let g = |k| triad_gyro_column(self.gyro, k);
            let a = triad_accel_column;
            writeln!(
                w,
                "{TIME_COLUMN},{ENCODER_COLUMN},{},{},{},{},{},{}",
                g(1),
                g(2),
                g(3),
                a(1),
                a(2),
                a(3)
            )?;
            for (s, m) in self.samples.iter().zip(&self.more) {
                writeln!(
                    w,
                    "{},{},{},{},{},{},{},{}",
                    s.time, s.encoder, s.gyro, m[0], m[1], s.accel, m[2], m[3]
                )?;
            }
        }
        w.flush()
    }
}

fn parse_value(text: &str, file: &str, line: u64, column: &str) -> Result<f64, RecordError> {
    let text = text.trim();
    let value: f64 = text.parse().map_err(|_| RecordError::NotANumber {
        file: file.to_owned(),
        line,
        column: column.to_owned(),
        value: text.to_owned(),
    })?;
    if !value.is_finite() {
        return Err(RecordError::NotFinite {
            file: file.to_owned(),
            line,
            column: column.to_owned(),
            value: text.to_owned(),
        });
    }
    Ok(value)
}

/// The line of `data` on which the record at `pos` starts.
///
/// The csv crate records a record's position *before* skipping the empty lines that precede it,
/// so count the line feeds in the run of `\r`/`\n` bytes that it skipped.
fn record_line(data: &[u8], pos: &csv::Position) -> u64 {
    let rest = usize::try_from(pos.byte())
        .ok()
        .and_then(|b| data.get(b..))
        .unwrap_or(&[]);
    let skipped = rest
        .iter()
        .take_while(|&&b| b == b'\r' || b == b'\n')
        .filter(|&&b| b == b'\n')
        .count();
    pos.line() + skipped as u64
}

/// Converts a csv crate error met while reading `data`.
fn csv_error(e: csv::Error, data: &[u8], file: &str) -> RecordError {
    let line = e.position().map_or(0, |p| record_line(data, p));
    let message = match e.kind() {
        csv::ErrorKind::Utf8 { err, .. } => {
            format!("invalid UTF-8 in field {}", err.field() + 1)
        }
        _ => e.to_string(),
    };
    match e.into_kind() {
        csv::ErrorKind::Io(source) => RecordError::Read {
            file: file.to_owned(),
            source,
        },
        _ => RecordError::Csv {
            file: file.to_owned(),
            line,
            message,
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn read_str(text: &str) -> Result<Record, RecordError> {
        Record::read(text.as_bytes(), "test.csv")
    }

    fn err_str(text: &str) -> (RecordError, String) {
        let e = read_str(text).expect_err("expected an error");
        let msg = e.to_string();
        (e, msg)
    }

    fn sample(time: f64, encoder: f64, gyro: f64, accel: f64) -> Sample {
        Sample {
            time,
            encoder,
            gyro,
            accel,
        }
    }

    fn bits(r: &Record) -> Vec<[u64; 4]> {
        r.samples
            .iter()
            .map(|s| {
                [
                    s.time.to_bits(),
                    s.encoder.to_bits(),
                    s.gyro.to_bits(),
                    s.accel.to_bits(),
                ]
            })
            .collect()
    }

    fn round_trip(r: &Record) -> Record {
        let mut buf = Vec::new();
        r.write(&mut buf).unwrap();
        Record::read(buf.as_slice(), "round-trip").unwrap()
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let r = Record::from(vec![
            sample(-1e300, -0.0, f64::MIN_POSITIVE, f64::MAX),
            sample(0.0, 0.1 + 0.2, 5e-324, -f64::MAX),
            sample(1e-300, std::f64::consts::TAU - 1e-16, 1.0 / 3.0, 9.80665),
            sample(0.01, 1e22, -2.2250738585072014e-308, 123_456_789.123_456_79),
            sample(1e300, 2.5, 7.292115e-5, -0.0),
        ]);
        let back = round_trip(&r);
        assert_eq!(bits(&back), bits(&r));
        assert!(back.samples[0].encoder.is_sign_negative());
    }

    #[test]
    fn write_format_is_exact() {
        let r = Record::from(vec![
            sample(0.0, 0.5, -1e-7, 9.8),
            sample(0.01, 1.0, 2.0, 3.0),
        ]);
        let mut buf = Vec::new();
        r.write(&mut buf).unwrap();
        assert_eq!(
            String::from_utf8(buf).unwrap(),
            "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,0.5,-0.0000001,9.8\n0.01,1,2,3\n"
        );
    }

    proptest::proptest! {
        #[test]
        fn round_trip_any_finite(
            rows in proptest::collection::vec(
                (proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL
                     | proptest::num::f64::ZERO,
                 proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL
                     | proptest::num::f64::ZERO,
                 proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL
                     | proptest::num::f64::ZERO),
                1..50),
            start in -1e6f64..1e6,
            steps in proptest::collection::vec(1e-9f64..10.0, 50),
        ) {
            let mut t = start;
            let samples = rows
                .iter()
                .zip(steps.iter())
                .map(|(&(e, g, a), &dt)| {
                    t += dt;
                    sample(t, e, g, a)
                })
                .collect::<Vec<_>>();
            let r = Record::from(samples);
            proptest::prop_assert_eq!(bits(&round_trip(&r)), bits(&r));
        }
    }

    #[test]
    fn path_round_trip() {
        let path = std::env::temp_dir().join(format!(
            "northfinder-record-test-{}-{:?}.csv",
            std::process::id(),
            std::thread::current().id()
        ));
        let r = Record::from(vec![sample(1.0, 2.0, 3.0, 4.0), sample(1.5, 2.5, 3.5, 4.5)]);
        r.write_path(&path).unwrap();
        let back = Record::read_path(&path);
        std::fs::remove_file(&path).unwrap();
        assert_eq!(bits(&back.unwrap()), bits(&r));
    }

    #[test]
    fn any_column_order_and_extra_columns() {
        let r = read_str(
            " extra , accel_m_s2 ,gyro_rad_s,notes,time_s,encoder_rad\n\
             x, 9.8 , 0.001 ,hello, 0 , 0.5\n\
             y,9.7,0.002,,0.01,0.6\n",
        )
        .unwrap();
        assert_eq!(
            r.samples,
            vec![sample(0.0, 0.5, 0.001, 9.8), sample(0.01, 0.6, 0.002, 9.7)]
        );
    }

    #[test]
    fn blank_and_crlf_lines_are_accepted() {
        let r =
            read_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\r\n0,1,2,3\r\n\r\n1,2,3,4\n\n   \n")
                .unwrap();
        assert_eq!(
            r.samples,
            vec![sample(0.0, 1.0, 2.0, 3.0), sample(1.0, 2.0, 3.0, 4.0)]
        );
    }

    #[test]
    fn byte_order_mark_is_ignored() {
        let r = read_str("\u{feff}time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n").unwrap();
        assert_eq!(r.samples, vec![sample(0.0, 1.0, 2.0, 3.0)]);
    }

    #[test]
    fn missing_file_is_io() {
        let e = Record::read_path(Path::new("/nonexistent/dir/x.csv")).unwrap_err();
        assert!(matches!(e, RecordError::Io { .. }), "{e:?}");
        let msg = e.to_string();
        assert!(
            msg.starts_with(
                "cannot open record `/nonexistent/dir/x.csv`: No such file or directory"
            ),
            "{msg}"
        );
    }

    #[test]
    fn header_only_is_empty() {
        let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n\n");
        assert!(matches!(e, RecordError::Empty { .. }), "{e:?}");
        assert!(msg.contains("`test.csv`") && msg.contains("empty"), "{msg}");
    }

    #[test]
    fn empty_input_is_empty() {
        for text in ["", "\n\n", "  \n"] {
            let (e, msg) = err_str(text);
            assert!(matches!(e, RecordError::Empty { .. }), "{text:?}: {e:?}");
            assert!(msg.contains("`test.csv`"), "{msg}");
        }
    }

    #[test]
    fn missing_column_lists_found_columns() {
        let (e, msg) = err_str("time_s,encoder_rad,gyro,accel_m_s2\n0,1,2,3\n");
        assert!(
            matches!(&e, RecordError::MissingColumn { column, .. } if column == "gyro_rad_s"),
            "{e:?}"
        );
        assert!(msg.contains("`test.csv`"), "{msg}");
        assert!(msg.contains("no column `gyro_rad_s`"), "{msg}");
        assert!(
            msg.contains("`time_s`, `encoder_rad`, `gyro`, `accel_m_s2`"),
            "{msg}"
        );
    }

    #[test]
    fn column_names_are_exact() {
        let (e, _) = err_str("Time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n");
        assert!(
            matches!(&e, RecordError::MissingColumn { column, .. } if column == "time_s"),
            "{e:?}"
        );
    }

    #[test]
    fn duplicate_column() {
        let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2,time_s\n0,1,2,3,4\n");
        assert!(matches!(e, RecordError::DuplicateColumn { .. }), "{e:?}");
        assert!(
            msg.contains("`test.csv`") && msg.contains("line 1") && msg.contains("`time_s`"),
            "{msg}"
        );
    }

    #[test]
    fn not_a_number() {
        let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1, 2 ,abc ,4\n");
        assert!(
            matches!(&e, RecordError::NotANumber { line: 3, column, value, .. }
                if column == "gyro_rad_s" && value == "abc"),
            "{e:?}"
        );
        assert_eq!(
            msg,
            "record `test.csv`, line 3, column `gyro_rad_s`: `abc` is not a number"
        );
    }

    #[test]
    fn empty_field_is_not_a_number() {
        let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,,2,3\n");
        assert!(
            matches!(&e, RecordError::NotANumber { line: 2, column, .. } if column == "encoder_rad"),
            "{e:?}"
        );
        assert!(msg.contains("line 2") && msg.contains("``"), "{msg}");
    }

    #[test]
    fn not_finite() {
        for bad in ["NaN", "inf", "-infinity", "1e999"] {
            let text =
                format!("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n\n1,2,3,{bad}\n");
            let (e, msg) = err_str(&text);
            assert!(
                matches!(&e, RecordError::NotFinite { line: 4, column, value, .. }
                    if column == "accel_m_s2" && value == bad),
                "{e:?}"
            );
            assert_eq!(
                msg,
                format!("record `test.csv`, line 4, column `accel_m_s2`: `{bad}` is not finite")
            );
        }
    }

    #[test]
    fn time_not_increasing() {
        for t in ["0.5", "1"] {
            let text =
                format!("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1,1,2,3\n{t},1,2,3\n");
            let (e, msg) = err_str(&text);
            assert!(
                matches!(e, RecordError::TimeNotIncreasing { line: 4, previous, .. }
                    if previous == 1.0),
                "{e:?}"
            );
            assert!(
                msg.contains("`test.csv`")
                    && msg.contains("line 4")
                    && msg.contains("`time_s`")
                    && msg.contains(&format!("time {t} s"))
                    && msg.contains("previous row: 1 s"),
                "{msg}"
            );
        }
    }

    #[test]
    fn encoder_is_not_checked_for_monotonicity() {
        let r =
            read_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,6.2,0,0\n1,0.1,0,0\n2,-5,0,0\n")
                .unwrap();
        assert_eq!(r.samples.len(), 3);
    }

    #[test]
    fn line_numbers_count_skipped_blank_lines() {
        let (e, msg) =
            err_str("\n\r\ntime_s,encoder_rad,gyro_rad_s,accel_m_s2,time_s\n0,1,2,3,4\n");
        assert!(
            matches!(e, RecordError::DuplicateColumn { line: 3, .. }),
            "{e:?}"
        );
        assert!(msg.contains("line 3"), "{msg}");

        let text = "time_s,encoder_rad,gyro_rad_s,accel_m_s2\r\n0,1,2,3\r\n\r\n  \r\n\n1,2,x,4";
        let (e, msg) = err_str(text);
        assert!(
            matches!(e, RecordError::NotANumber { line: 6, .. }),
            "{e:?}"
        );
        assert!(msg.contains("line 6"), "{msg}");
    }

    #[test]
    fn failing_reader_is_read_error() {
        struct Broken;
        impl Read for Broken {
            fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
                Err(io::Error::other("cable unplugged"))
            }
        }
        let e = Record::read(Broken, "dev.csv").unwrap_err();
        assert!(matches!(e, RecordError::Read { .. }), "{e:?}");
        assert_eq!(
            e.to_string(),
            "cannot read record `dev.csv`: cable unplugged"
        );
    }

    #[test]
    fn wrong_field_count_is_csv() {
        let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1,2,3\n");
        assert!(matches!(e, RecordError::Csv { line: 3, .. }), "{e:?}");
        assert_eq!(
            msg,
            "record `test.csv`, line 3: expected 4 fields as in the header, found 3"
        );
    }

    #[test]
    fn invalid_utf8_is_csv() {
        let bytes = b"time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1,2,\xff,4\n";
        let e = Record::read(&bytes[..], "test.csv").unwrap_err();
        assert!(matches!(e, RecordError::Csv { line: 3, .. }), "{e:?}");
        let msg = e.to_string();
        assert!(
            msg.contains("`test.csv`, line 3") && msg.contains("UTF-8"),
            "{msg}"
        );
    }

    #[test]
    fn write_error() {
        struct Broken;
        impl Write for Broken {
            fn write(&mut self, _: &[u8]) -> io::Result<usize> {
                Err(io::Error::other("disk on fire"))
            }
            fn flush(&mut self) -> io::Result<()> {
                Ok(())
            }
        }
        let r = Record::from(vec![sample(0.0, 0.0, 0.0, 0.0)]);
        let e = r.write(Broken).unwrap_err();
        assert!(matches!(e, RecordError::Write { file: None, .. }), "{e:?}");
        assert_eq!(e.to_string(), "cannot write record: disk on fire");

        let e = r
            .write_path(Path::new("/nonexistent/dir/out.csv"))
            .unwrap_err();
        assert!(
            matches!(e, RecordError::Write { file: Some(_), .. }),
            "{e:?}"
        );
        let msg = e.to_string();
        assert!(
            msg.starts_with("cannot write record `/nonexistent/dir/out.csv`: "),
            "{msg}"
        );
    }

    #[test]
    fn increment_column_is_read_as_increments() {
        let r = read_str(
            "accel_m_s2, gyro_dtheta_rad ,time_s,encoder_rad,x\n9.8,1e-4,0,0.5,a\n9.7,2e-4,0.01,0.6,b\n",
        )
        .unwrap();
        assert_eq!(r.gyro, GyroOutput::Increment);
        assert_eq!(
            r.samples,
            vec![sample(0.0, 0.5, 1e-4, 9.8), sample(0.01, 0.6, 2e-4, 9.7)]
        );
        assert_eq!(r.lines, vec![2, 3]);
        let rate = read_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n").unwrap();
        assert_eq!(rate.gyro, GyroOutput::Rate);
    }

    #[test]
    fn increment_record_round_trip_is_bit_exact() {
        let r = Record::with_output(
            vec![
                sample(0.0, 0.1, 8.726646259971648e-4, 9.8),
                sample(0.01, 0.2, -1.0 / 3.0, -0.0),
                sample(0.02, 0.3, 5e-324, 1e-300),
            ],
            GyroOutput::Increment,
        );
        let mut buf = Vec::new();
        r.write(&mut buf).unwrap();
        let text = String::from_utf8(buf).unwrap();
        assert!(
            text.starts_with("time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2\n0,0.1,"),
            "{text}"
        );
        let back = round_trip(&r);
        assert_eq!(back.gyro, GyroOutput::Increment);
        assert_eq!(bits(&back), bits(&r));
    }

    #[test]
    fn gyro_output_columns() {
        assert_eq!(GyroOutput::default(), GyroOutput::Rate);
        assert_eq!(GyroOutput::Rate.column(), "gyro_rad_s");
        assert_eq!(GyroOutput::Increment.column(), "gyro_dtheta_rad");
        assert_eq!(GyroOutput::Rate.columns(), COLUMNS);
        for g in GyroOutput::ALL {
            assert_eq!(GyroOutput::from_column(g.column()), Some(g));
        }
        assert_eq!(GyroOutput::from_column("gyro"), None);
        assert_eq!(Record::default().gyro, GyroOutput::Rate);
        assert_eq!(Record::from(vec![]).gyro, GyroOutput::Rate);
    }

    #[test]
    fn both_gyro_columns_is_an_error() {
        let (e, msg) =
            err_str("\ntime_s,gyro_dtheta_rad,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3,4\n");
        assert!(
            matches!(e, RecordError::BothGyroColumns { line: 2, .. }),
            "{e:?}"
        );
        assert!(
            msg.contains("`test.csv`")
                && msg.contains("line 2")
                && msg.contains("`gyro_rad_s`")
                && msg.contains("`gyro_dtheta_rad`"),
            "{msg}"
        );
    }

    #[test]
    fn neither_gyro_column_names_both() {
        let (e, msg) = err_str("time_s,encoder_rad,accel_m_s2\n0,1,3\n");
        assert!(
            matches!(&e, RecordError::MissingColumn { column, alternative: Some(a), .. }
                if column == "gyro_rad_s" && a == "gyro_dtheta_rad"),
            "{e:?}"
        );
        assert_eq!(
            msg,
            "record `test.csv` has no column `gyro_rad_s` or `gyro_dtheta_rad` (either is \
             accepted; columns found: `time_s`, `encoder_rad`, `accel_m_s2`)"
        );
        // Other columns have no alternative.
        let (e, msg) = err_str("time_s,gyro_dtheta_rad,accel_m_s2\n0,1,3\n");
        assert!(
            matches!(&e, RecordError::MissingColumn { column, alternative: None, .. }
                if column == "encoder_rad"),
            "{e:?}"
        );
        assert!(!msg.contains(" or "), "{msg}");
    }

    #[test]
    fn duplicate_increment_column() {
        let (e, _) =
            err_str("time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2,gyro_dtheta_rad\n0,1,2,3,4\n");
        assert!(
            matches!(&e, RecordError::DuplicateColumn { column, .. } if column == "gyro_dtheta_rad"),
            "{e:?}"
        );
    }

    #[test]
    fn increment_errors_name_the_increment_column() {
        let (e, msg) =
            err_str("time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2\n0,1,2,3\n1,2,nan,4\n");
        assert!(
            matches!(&e, RecordError::NotFinite { line: 3, column, .. } if column == "gyro_dtheta_rad"),
            "{e:?}"
        );
        assert_eq!(
            msg,
            "record `test.csv`, line 3, column `gyro_dtheta_rad`: `nan` is not finite"
        );
    }

    #[test]
    fn reads_paper_noiseless_vector() {
        let path = Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../vectors/paper-noiseless.csv"
        ));
        let r = Record::read_path(path).unwrap();
        assert_eq!(r.samples.len(), 7200);
        assert_eq!(
            r.samples[0],
            sample(0.0, 0.0, 5.043157167240664e-02, 5.858956481909867e+00)
        );
        assert_eq!(
            r.samples[1],
            sample(
                0.01,
                8.726646259971648e-04,
                5.043160972151107e-02,
                5.858712962243237e+00
            )
        );
    }
}
