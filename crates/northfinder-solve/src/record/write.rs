//! Writing a record.

use std::fs::File;
use std::io::{self, BufWriter, Write};
use std::path::Path;

use super::{
    triad_accel_column, triad_gyro_column, Channels, Record, RecordError, ENCODER_COLUMN,
    TIME_COLUMN,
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
        let gyro = self.layout.gyro;
        match self.layout.channels {
            Channels::Pair => {
                writeln!(w, "{}", gyro.columns().join(","))?;
                for r in &self.rows {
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
                for r in &self.rows {
                    let ([g1, g2, g3], [a1, a2, a3]) = (r.gyro, r.accel);
                    writeln!(w, "{},{},{g1},{g2},{g3},{a1},{a2},{a3}", r.time, r.encoder)?;
                }
            }
        }
        w.flush()
    }
}
