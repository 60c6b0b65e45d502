//! A record's header: where its columns are, and how a row's fields become a [`Row`].

use super::{
    Channels, GyroOutput, Layout, RecordError, Row, ACCEL_COLUMN, COLUMNS, ENCODER_COLUMN,
    GYRO_COLUMN, GYRO_INCREMENT_COLUMN, TIME_COLUMN,
};

/// Where a record's columns are, from its header: the one home of the header and row rules.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Columns {
    /// The header's trimmed names.
    names: Vec<String>,
    /// Index of time and encoder in a row.
    clock: [usize; 2],
    /// Index of each channel's gyro and accelerometer (the first `layout.channels.count()`).
    gyro: [usize; 3],
    accel: [usize; 3],
    /// What the columns hold.
    layout: Layout,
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

/// The longest value a message quotes whole, characters: a longer one is cut, so that a
/// runaway field is not echoed to the terminal.
const QUOTE: usize = 40;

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
                unquote(h.trim()).to_owned()
            })
            .collect();
        if names.iter().all(|n| n.is_empty()) {
            return Err(RecordError::Empty {
                file: file.to_owned(),
            });
        }
        // Index of a column in the header; a required column named twice is an error.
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
        let need = |column: &str| position(column)?.ok_or_else(|| missing(column, None));
        // A triad record: gyro1…3 and accel1…3 in the place of the single pair.
        for gyro in GyroOutput::ALL {
            if names.iter().any(|n| *n == triad_gyro_column(gyro, 1)) {
                let clock = [need(TIME_COLUMN)?, need(ENCODER_COLUMN)?];
                let (mut g, mut a) = ([0; 3], [0; 3]);
                for (k, slot) in g.iter_mut().enumerate() {
                    *slot = need(&triad_gyro_column(gyro, k + 1))?;
                }
                for (k, slot) in a.iter_mut().enumerate() {
                    *slot = need(&triad_accel_column(k + 1))?;
                }
                return Ok(Self {
                    names,
                    clock,
                    gyro: g,
                    accel: a,
                    layout: Layout {
                        channels: Channels::Triad,
                        gyro,
                    },
                });
            }
        }
        // In the order of `COLUMNS`, so that the first missing one is named.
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
                need(column)?
            };
        }
        let [time, encoder, g, a] = index;
        debug_assert_eq!(names[a], ACCEL_COLUMN);
        Ok(Self {
            names,
            clock: [time, encoder],
            gyro: [g; 3],
            accel: [a; 3],
            layout: Layout::pair(gyro),
        })
    }

    /// What the columns hold.
    pub fn layout(&self) -> Layout {
        self.layout
    }

    /// The number of fields a row must have: the header's.
    pub fn width(&self) -> usize {
        self.names.len()
    }

    /// The name of the header's last column.
    pub fn last_name(&self) -> Option<&str> {
        self.names.last().map(String::as_str)
    }

    /// Whether `fields` are the header's names again (trimmed and unquoted as the header's
    /// were): a header repeated under the first, as joining two records' files makes one.
    pub fn is_header(&self, fields: &[&str]) -> bool {
        fields.len() == self.names.len()
            && fields
                .iter()
                .zip(&self.names)
                .all(|(f, n)| unquote(f.trim()) == n)
    }

    /// The row of a data line's fields (untrimmed): as many fields as the header, each
    /// required one a finite number. `file` and `line` name it in errors. (Whether time
    /// increases is the caller's to check, across rows.)
    pub fn parse_row(&self, at: &[&str], file: &str, line: u64) -> Result<Row, RecordError> {
        if at.len() != self.names.len() {
            return Err(RecordError::Malformed {
                file: file.to_owned(),
                line,
                message: format!(
                    "expected {} fields as in the header, found {}",
                    self.names.len(),
                    at.len()
                ),
            });
        }
        let value = |i: usize| parse_value(at[i], file, line, &self.names[i]);
        let mut row = Row {
            time: value(self.clock[0])?,
            encoder: value(self.clock[1])?,
            ..Row::default()
        };
        let channels = self.layout.channels.count();
        // In the header's order of the pair (time, encoder, gyro, accelerometer), then the
        // triad's further channels.
        row.gyro[0] = value(self.gyro[0])?;
        row.accel[0] = value(self.accel[0])?;
        for k in 1..channels {
            row.gyro[k] = value(self.gyro[k])?;
        }
        for k in 1..channels {
            row.accel[k] = value(self.accel[k])?;
        }
        Ok(row)
    }
}

/// A field without one pair of surrounding double quotes, as a CSV writer may quote it.
pub(super) fn unquote(text: &str) -> &str {
    text.strip_prefix('"')
        .and_then(|t| t.strip_suffix('"'))
        .unwrap_or(text)
}

/// A field's text as a message quotes it: trimmed, cut short when long.
pub(super) fn quoted(text: &str) -> String {
    match text.char_indices().nth(QUOTE) {
        None => text.to_owned(),
        Some((cut, _)) => format!("{}… ({} bytes)", &text[..cut], text.len()),
    }
}

fn parse_value(text: &str, file: &str, line: u64, column: &str) -> Result<f64, RecordError> {
    let text = unquote(text.trim());
    let value: f64 = text.parse().map_err(|_| RecordError::NotANumber {
        file: file.to_owned(),
        line,
        column: column.to_owned(),
        value: quoted(text),
    })?;
    if !value.is_finite() {
        return Err(RecordError::NotFinite {
            file: file.to_owned(),
            line,
            column: column.to_owned(),
            value: quoted(text),
        });
    }
    Ok(value)
}
