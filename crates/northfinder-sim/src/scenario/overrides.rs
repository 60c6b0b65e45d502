//! Overrides (`--set table.key=value`): one key of a file's TOML replaced before the scenario is
//! read from it, so that an override is checked like the file (and may add a key the file
//! leaves at its default). A list entry's key is named by the entry's index:
//! `base.motion.0.frequency_hz`.

/// Why an override cannot be applied.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OverrideError {
    /// No `=`.
    #[error("expected `table.key=value`")]
    Form,
    /// A line break in the override (which would smuggle in more TOML than one value).
    #[error("an override is one line: `table.key=value` without a line break")]
    LineBreak,
    /// The value is not TOML.
    #[error("`{0}` is not a TOML value (quote strings)")]
    Value(String),
    /// A part of the path is a value, not a table.
    #[error("`{0}` is not a table")]
    NotATable(String),
    /// A list of tables named without an entry's index.
    #[error("`{list}` is a list of tables: name an entry by its index, as in `{list}.0.{key}`")]
    NoIndex {
        /// The list (`base.motion`).
        list: String,
        /// The key after it.
        key: String,
    },
    /// An entry past the list's end.
    #[error(
        "the scenario has {} `[[{list}]]`, so no entry {index}",
        entries(*.len)
    )]
    NoEntry {
        /// The list (`base.motion`).
        list: String,
        /// The entry asked for.
        index: usize,
        /// The entries there are.
        len: usize,
    },
}

fn entries(len: usize) -> String {
    match len {
        0 => "no entries in".to_owned(),
        1 => "one entry (0) in".to_owned(),
        n => format!("{n} entries (0…{}) in", n - 1),
    }
}

/// Applies one `table.key=value` override to a file's parsed TOML.
pub(super) fn set(table: &mut toml::Table, assignment: &str) -> Result<(), OverrideError> {
    if assignment.contains(['\n', '\r']) {
        return Err(OverrideError::LineBreak);
    }
    let (path, value) = assignment.split_once('=').ok_or(OverrideError::Form)?;
    let value: toml::Value = toml::from_str::<toml::Table>(&format!("v = {}", value.trim()))
        .ok()
        .and_then(|mut t| t.remove("v"))
        .ok_or_else(|| OverrideError::Value(value.trim().to_owned()))?;
    let parts: Vec<&str> = path.trim().split('.').collect();
    let index = |part: &str| {
        part.bytes()
            .all(|b| b.is_ascii_digit())
            .then(|| part.parse::<usize>().ok())
            .flatten()
    };
    let mut at = table;
    let mut i = 0;
    // Every part but the last names a table, or a list of tables and then an entry's index.
    while i + 1 < parts.len() {
        let (part, next) = (parts[i], parts[i + 1]);
        let list = parts[..=i].join(".");
        if !at.contains_key(part) && index(next).is_some() {
            return Err(OverrideError::NoEntry {
                list,
                index: index(next).unwrap_or_default(),
                len: 0,
            });
        }
        let entry = at
            .entry(part.to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        at = match entry {
            toml::Value::Table(t) => t,
            toml::Value::Array(entries) => {
                let Some(n) = index(next) else {
                    return Err(OverrideError::NoIndex {
                        list,
                        key: parts[i + 1..].join("."),
                    });
                };
                let len = entries.len();
                if n >= len {
                    return Err(OverrideError::NoEntry {
                        list,
                        index: n,
                        len,
                    });
                }
                if i + 2 == parts.len() {
                    // The whole entry.
                    entries[n] = value;
                    return Ok(());
                }
                i += 1;
                entries[n]
                    .as_table_mut()
                    .ok_or_else(|| OverrideError::NotATable(format!("{list}.{n}")))?
            }
            _ => return Err(OverrideError::NotATable(part.to_owned())),
        };
        i += 1;
    }
    at.insert(parts[parts.len() - 1].to_owned(), value);
    Ok(())
}
