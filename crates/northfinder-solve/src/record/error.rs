//! What goes wrong reading or writing a record.

use std::io;

/// What went wrong reading or writing a record.
///
/// Every message names the file (the `source_name` given to [`super::Record::read`], or the
/// path) and, where it applies, the line of the file (header = line 1), the column and the
/// offending text.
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
        missing_text(column, alternative, found)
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
        /// The offending text, trimmed (cut short when long).
        value: String,
    },
    /// A line repeats the header under it: two records' files joined (`cat a.csv b.csv`).
    #[error(
        "record `{file}`, line {line}: the line repeats the header, as two records' files \
         joined one after the other make it: a record is one file's rows under one header; \
         solve each file on its own (or delete the line, where the rows after it go on in time \
         as the same record)"
    )]
    RepeatedHeader {
        /// The file.
        file: String,
        /// The line of the file.
        line: u64,
    },
    /// The first line under the header holds no number at all: a second header line (a line
    /// of units, say).
    #[error(
        "record `{file}`, line {line}: no column of this line holds a number (`{fields}`): a \
         second header line (of units?) — a record has one header line naming its columns, each \
         in its unit (time in s, the encoder in rad, …), and rows of numbers under it: delete \
         this line, or start it with `#` (a comment)"
    )]
    SecondHeader {
        /// The file.
        file: String,
        /// The line of the file.
        line: u64,
        /// Its first fields, trimmed, joined by "`, `".
        fields: String,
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
    /// A malformed line: the wrong number of fields, invalid UTF-8, ….
    #[error("record `{file}`, line {line}: {message}")]
    Malformed {
        /// The file.
        file: String,
        /// The line of the file.
        line: u64,
        /// What is wrong.
        message: String,
    },
    /// A line longer than [`super::MAX_LINE`] bytes (a binary file, a device that never ends a
    /// line): refused without reading it whole.
    #[error(
        "record `{file}`, line {line}: the line is longer than {limit} bytes; a record's line \
         holds a few numbers (is this a CSV record?)"
    )]
    LineTooLong {
        /// The file.
        file: String,
        /// The line of the file.
        line: u64,
        /// The limit, bytes.
        limit: usize,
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

fn missing_text(column: &str, alternative: &Option<String>, found: &[String]) -> String {
    let text = match alternative {
        Some(a) => format!(
            " or `{a}` (either is accepted; columns found: {})",
            list_columns(found)
        ),
        None => format!(" (columns found: {})", list_columns(found)),
    };
    let wanted: Vec<&str> = core::iter::once(column)
        .chain(alternative.as_deref())
        .collect();
    text + &separator_hint(found) + &header_hint(found) + &unit_hint(&wanted, found)
}

/// What a first line of numbers says: the file has no header line (a logger that writes none).
fn header_hint(found: &[String]) -> String {
    if found.is_empty() || found.iter().any(|n| n.parse::<f64>().is_err()) {
        return String::new();
    }
    format!(
        ": its first line holds numbers, not names: a record's first line is a header naming \
         its columns, e.g. `{}`",
        super::COLUMNS.join(",")
    )
}

/// What a column named like the missing one in other units or letters says (`time_ms` for
/// `time_s`, `Time_s`): the names are exact, each in its unit. `wanted` is the missing column
/// and its alternative; names are compared by their stem, the part before the first `_`.
fn unit_hint(wanted: &[&str], found: &[String]) -> String {
    let stem = |name: &str| name.split('_').next().unwrap_or("").to_ascii_lowercase();
    let Some(like) = found
        .iter()
        .find(|n| wanted.iter().any(|w| stem(n) == stem(w)))
    else {
        return String::new();
    };
    let named = wanted
        .iter()
        .map(|w| format!("`{w}`"))
        .collect::<Vec<_>>()
        .join(" or ");
    if wanted.iter().any(|w| w.eq_ignore_ascii_case(like)) {
        return format!(": `{like}` is not {named}: names are matched exactly, letter case too");
    }
    format!(
        ": `{like}` is not {named}: a record's columns are named exactly, each in its unit \
         (time in s, the encoder in rad, the gyro in rad/s or its increments in rad, the \
         accelerometer in m/s²): convert the column to the unit and rename it"
    )
}

/// What a header of one column split by another separator than the comma says: the file's
/// separator, named (a spreadsheet's export in a locale whose decimal mark is the comma writes
/// `;`; a logger may write tabs).
fn separator_hint(found: &[String]) -> String {
    let [only] = found else {
        return String::new();
    };
    [(';', "`;`"), ('\t', "tabs"), ('|', "`|`")]
        .iter()
        .find(|(c, _)| only.contains(*c))
        .map(|(_, name)| {
            format!(
                ": the columns are separated by {name}; a record's columns are separated by \
                 commas, its decimal mark a point"
            )
        })
        .unwrap_or_default()
}

fn write_target(file: &Option<String>) -> String {
    match file {
        Some(f) => format!(" `{f}`"),
        None => String::new(),
    }
}
