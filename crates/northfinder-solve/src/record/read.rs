//! Reading a record a line at a time, from a file that is complete or still growing.

use std::fs::File;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;

use super::{Columns, Layout, RecordError, Row};

/// The longest line a record may have, bytes: far above a row of numbers (a triad's eight
/// values in full precision take under 200), far below what a binary file or a device that
/// never ends a line would make a reader hold.
pub const MAX_LINE: usize = 64 * 1024;

/// A record's reader: the header, then one checked [`Row`] at a time, each with its line.
///
/// It holds one line, never the file: a record of any length is read in bounded memory. At
/// the source's current end [`Reader::next_row`] returns `None` and keeps a line that has no
/// line feed yet, so that a file still being written can be read on as it grows (`solve
/// --follow`); [`Reader::finish`] takes that last line as complete when the source has ended
/// for good.
#[derive(Debug)]
pub struct Reader<R> {
    source: R,
    name: String,
    columns: Option<Columns>,
    /// Lines read so far (the next line's number is `line + 1`).
    line: u64,
    /// A line read up to the source's end, without its line feed yet.
    pending: Vec<u8>,
    previous_time: Option<f64>,
    /// The last data row read.
    previous: Option<Row>,
    rows: usize,
    /// Bytes read from the source.
    bytes: u64,
    /// The line of a last line that had no line feed, once [`Reader::finish`] took it.
    unterminated: Option<u64>,
    /// The line of a last line that had no line feed and was cut short, which
    /// [`Reader::finish`] left out.
    cut: Option<u64>,
}

impl Reader<BufReader<File>> {
    /// A reader of the file at `path`, named as `path` displays; a file that cannot be opened
    /// is [`RecordError::Io`].
    pub fn open(path: &Path) -> Result<Self, RecordError> {
        let name = path.display().to_string();
        let file = File::open(path).map_err(|source| RecordError::Io {
            file: name.clone(),
            source,
        })?;
        Ok(Reader::new(BufReader::new(file), &name))
    }
}

impl<R: BufRead> Reader<R> {
    /// A reader of `source`, which `name` names in errors.
    pub fn new(source: R, name: &str) -> Self {
        Self {
            source,
            name: name.to_owned(),
            columns: None,
            line: 0,
            pending: Vec::new(),
            previous_time: None,
            previous: None,
            rows: 0,
            bytes: 0,
            unterminated: None,
            cut: None,
        }
    }

    /// Bytes read from the source so far.
    pub fn bytes(&self) -> u64 {
        self.bytes
    }

    /// The line of the record's last line if it ended without a line feed: a file cut short
    /// (or still being written) ends so, and its last value may be cut too.
    pub fn unterminated(&self) -> Option<u64> {
        self.unterminated
    }

    /// The line of the record's last line if it ended without a line feed and was cut short
    /// (fewer fields than the header, or its last field not a number): a logger stopped in the
    /// middle of writing it. [`Reader::finish`] leaves such a line out.
    pub fn cut(&self) -> Option<u64> {
        self.cut
    }

    /// The record's name in messages.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// What the rows hold, once the header has been read.
    pub fn layout(&self) -> Option<Layout> {
        self.columns.as_ref().map(Columns::layout)
    }

    /// Data rows read so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// The next data row and its line, reading the header first; `None` at the source's current
    /// end (a line without its line feed is kept for the next call, or for
    /// [`Reader::finish`]).
    pub fn next_row(&mut self) -> Result<Option<(u64, Row)>, RecordError> {
        loop {
            let room = (MAX_LINE + 1).saturating_sub(self.pending.len()) as u64;
            let n = (&mut self.source)
                .take(room)
                .read_until(b'\n', &mut self.pending)
                .map_err(|source| RecordError::Read {
                    file: self.name.clone(),
                    source,
                })?;
            self.bytes += n as u64;
            if self.pending.last() != Some(&b'\n') {
                if self.pending.len() > MAX_LINE {
                    return Err(RecordError::LineTooLong {
                        file: self.name.clone(),
                        line: self.line + 1,
                        limit: MAX_LINE,
                    });
                }
                // The source's end for now: read_until stops only at a line feed, the limit
                // or the end.
                return Ok(None);
            }
            // The line's buffer is kept for the next one.
            let mut line = std::mem::take(&mut self.pending);
            let row = self.line(&line);
            line.clear();
            self.pending = line;
            if let Some(row) = row? {
                return Ok(Some(row));
            }
        }
    }

    /// At the source's end for good: the last line, if it had no line feed, taken as it is —
    /// or, after rows, left out where it is cut short as a logger stopped mid-line leaves it
    /// ([`Reader::cut`]); then an empty record (no header, or no data row) is an error.
    pub fn finish(&mut self) -> Result<Option<(u64, Row)>, RecordError> {
        let last = std::mem::take(&mut self.pending);
        let row = if last.is_empty() {
            None
        } else {
            match self.line(&last) {
                Ok(row) => {
                    if row.is_some() {
                        self.unterminated = Some(self.line);
                    }
                    row
                }
                Err(e) if self.rows > 0 && self.cut_short(&last, &e) => {
                    self.cut = Some(self.line);
                    None
                }
                Err(e) => return Err(e),
            }
        };
        if self.rows == 0 {
            return Err(self.empty());
        }
        Ok(row)
    }

    /// Whether `error`, of the unterminated last line `bytes`, is of a line cut short: fewer
    /// fields than the header, or all of them with the last not a number (cut within it, or
    /// empty). Any other error (a field too many, a value not a number before the last) is the
    /// line's own, and stands.
    fn cut_short(&self, bytes: &[u8], error: &RecordError) -> bool {
        let Some(columns) = &self.columns else {
            return false;
        };
        let fields = bytes.split(|&b| b == b',').count();
        match error {
            RecordError::Malformed { .. } => fields < columns.width(),
            RecordError::NotANumber { column, .. } => {
                fields == columns.width() && columns.last_name() == Some(column.as_str())
            }
            _ => false,
        }
    }

    /// The error of a record with no data rows.
    pub fn empty(&self) -> RecordError {
        RecordError::Empty {
            file: self.name.clone(),
        }
    }

    /// One line (its bytes, line feed included or not): the header, a data row, or nothing (a
    /// blank line, or a comment: a line whose first character other than whitespace is `#`,
    /// as loggers write their settings above the header; before the header, a comment that
    /// names the record's columns is the header).
    fn line(&mut self, bytes: &[u8]) -> Result<Option<(u64, Row)>, RecordError> {
        self.line += 1;
        let line = self.line;
        let bytes = bytes.strip_suffix(b"\n").unwrap_or(bytes);
        let bytes = bytes.strip_suffix(b"\r").unwrap_or(bytes);
        // A byte-order mark opens the file, whatever its first line is.
        let bytes = match line {
            1 => bytes.strip_prefix("\u{feff}".as_bytes()).unwrap_or(bytes),
            _ => bytes,
        };
        let text = bytes.trim_ascii_start();
        if text.is_empty() {
            return Ok(None);
        }
        let (bytes, comment) = match text.strip_prefix(b"#") {
            // Before the header, a comment that names the record's columns is its header
            // (`# time_s,encoder_rad,…`, as some loggers write it); any other is skipped.
            Some(rest) if self.columns.is_none() => (rest, true),
            Some(_) => return Ok(None),
            None => (bytes, false),
        };
        let mut fields = Vec::new();
        for (k, field) in bytes.split(|&b| b == b',').enumerate() {
            fields.push(
                std::str::from_utf8(field).map_err(|_| RecordError::Malformed {
                    file: self.name.clone(),
                    line,
                    message: format!("invalid UTF-8 in field {}", k + 1),
                })?,
            );
        }
        let Some(columns) = &self.columns else {
            let header = Columns::from_header(fields.iter().copied(), &self.name, line);
            self.columns = match (header, comment) {
                (Ok(columns), _) => Some(columns),
                (Err(_), true) => None,
                (Err(e), false) => return Err(e),
            };
            return Ok(None);
        };
        let row = columns
            .parse_row(&fields, &self.name, line)
            .map_err(|e| match e {
                RecordError::NotANumber { .. } if columns.is_header(&fields) => {
                    RecordError::RepeatedHeader {
                        file: self.name.clone(),
                        line,
                    }
                }
                RecordError::NotANumber { .. } if self.rows == 0 && no_numbers(&fields) => {
                    RecordError::SecondHeader {
                        file: self.name.clone(),
                        line,
                        fields: fields
                            .iter()
                            .take(4)
                            .map(|f| f.trim())
                            .collect::<Vec<_>>()
                            .join("`, `"),
                    }
                }
                e => e,
            })?;
        // A row repeated to the bit (a logger writing it twice) goes through: the session
        // leaves it out, and says so.
        let repeated = self.previous == Some(row);
        self.previous = Some(row);
        if let Some(previous) = self.previous_time.filter(|_| !repeated) {
            if row.time <= previous {
                return Err(RecordError::TimeNotIncreasing {
                    file: self.name.clone(),
                    line,
                    previous,
                    value: row.time,
                });
            }
        }
        self.previous_time = Some(row.time);
        self.rows += 1;
        Ok(Some((line, row)))
    }
}

/// Whether no field of a line is a number: a second header line (of units, say), where the
/// first data row should be.
fn no_numbers(fields: &[&str]) -> bool {
    fields
        .iter()
        .all(|f| super::columns::unquote(f.trim()).parse::<f64>().is_err())
}

/// The file lines of the last rows read: a row error names one of the last few rows read (the
/// finder checks each row as it arrives, the screen holds at most its warm-up's rows), so a
/// streaming solve keeps these, not every line.
#[derive(Clone, Copy, Debug)]
pub struct RecentLines {
    lines: [u64; RECENT],
    rows: usize,
}

/// How many lines [`RecentLines`] keeps: twice the screen's warm-up.
const RECENT: usize = 2 * crate::checks::screen::WARM_UP;

impl Default for RecentLines {
    fn default() -> Self {
        Self {
            lines: [0; RECENT],
            rows: 0,
        }
    }
}

impl RecentLines {
    /// Notes the line of the next row.
    pub fn push(&mut self, line: u64) {
        self.lines[self.rows % RECENT] = line;
        self.rows += 1;
    }

    /// Row `index`'s line, if it is one of the last kept (else 0, which no file line is).
    pub fn line(&self, index: usize) -> u64 {
        if index < self.rows && self.rows - index <= RECENT {
            self.lines[index % RECENT]
        } else {
            0
        }
    }
}

/// A record file's rows as an iterator of (row, line), for a solve that reads the file more
/// than once: the first error ends the rows and is kept in `error`, the lines read in `lines`.
pub struct FileRows<'a> {
    reader: Reader<BufReader<File>>,
    error: &'a core::cell::RefCell<Option<RecordError>>,
    lines: &'a core::cell::RefCell<RecentLines>,
    ended: bool,
}

impl<'a> FileRows<'a> {
    /// The rows of the file at `path`.
    pub fn open(
        path: &Path,
        error: &'a core::cell::RefCell<Option<RecordError>>,
        lines: &'a core::cell::RefCell<RecentLines>,
    ) -> Result<Self, RecordError> {
        *lines.borrow_mut() = RecentLines::default();
        Ok(Self {
            reader: Reader::open(path)?,
            error,
            lines,
            ended: false,
        })
    }
}

impl Iterator for FileRows<'_> {
    type Item = (Row, u64);

    fn next(&mut self) -> Option<(Row, u64)> {
        if self.ended {
            return None;
        }
        let next = match self.reader.next_row() {
            Ok(Some(row)) => Ok(Some(row)),
            Ok(None) => self.reader.finish(),
            Err(e) => Err(e),
        };
        match next {
            Ok(Some((line, row))) => {
                self.lines.borrow_mut().push(line);
                Some((row, line))
            }
            Ok(None) => {
                self.ended = true;
                None
            }
            Err(e) => {
                self.ended = true;
                self.error.borrow_mut().get_or_insert(e);
                None
            }
        }
    }
}
