//! Writing a record.

use std::io::{self, BufWriter, Write};
use std::path::Path;

use super::{
    triad_accel_column, triad_gyro_column, Channels, Layout, Record, RecordError, Row,
    ENCODER_COLUMN, TIME_COLUMN,
};

impl Record {
    /// Writes the record to `w`: the header `time_s,encoder_rad,gyro_rad_s,accel_m_s2` (with
    /// `gyro_dtheta_rad` in the place of `gyro_rad_s` for an increment record; a triad's
    /// `time_s,encoder_rad,gyro1…3,accel1…3`), then one row per line, each value in Rust's
    /// shortest round-trip `{}` form.
    ///
    /// Nothing is validated: non-finite values are written as `NaN`/`inf` (which
    /// [`Record::read`] rejects). Output is buffered internally and flushed before returning.
    pub fn write<W: Write>(&self, w: W) -> Result<(), RecordError> {
        write_rows(w, self.layout, self.rows.iter().copied())
            .map_err(|source| RecordError::Write { file: None, source })
    }

    /// Writes the record to the file at `path`, as [`Record::write`], atomically
    /// ([`crate::output`]).
    pub fn write_path(&self, path: &Path) -> Result<(), RecordError> {
        write_rows_path(path, self.layout, self.rows.iter().copied())
    }
}

/// Writes rows laid out as `layout` to `w`, as [`Record::write`] does, one at a time (a record
/// of any length in bounded memory).
pub fn write_rows<W: Write>(
    w: W,
    layout: Layout,
    rows: impl IntoIterator<Item = Row>,
) -> io::Result<()> {
    let mut w = BufWriter::new(w);
    let gyro = layout.gyro;
    match layout.channels {
        Channels::Pair => {
            writeln!(w, "{}", gyro.columns().join(","))?;
            for r in rows {
                writeln!(w, "{},{},{},{}", r.time, r.encoder, r.gyro[0], r.accel[0])?;
            }
        }
        Channels::Triad => {
            let g = |k| triad_gyro_column(gyro, k);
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
            for r in rows {
                let ([g1, g2, g3], [a1, a2, a3]) = (r.gyro, r.accel);
                writeln!(w, "{},{},{g1},{g2},{g3},{a1},{a2},{a3}", r.time, r.encoder)?;
            }
        }
    }
    w.flush()
}

/// [`write_rows`] into the file at `path`, atomically ([`crate::output`]).
pub fn write_rows_path(
    path: &Path,
    layout: Layout,
    rows: impl IntoIterator<Item = Row>,
) -> Result<(), RecordError> {
    crate::output::write_atomic(path, |w| write_rows(w, layout, rows)).map_err(|source| {
        RecordError::Write {
            file: Some(path.display().to_string()),
            source,
        }
    })
}
