//! Solving a whole record: the one way in, for a pair or a triad, rates or increments, by any
//! method.

use std::path::Path;

use northfinder_core::{Geometry, Solution};

use crate::error::{Error, SolveError};
use crate::method::Method;
use crate::record::{Layout, Reader, RecentLines, Record, Row};
use crate::session::{combined, Pairing, Session};
use crate::setup::Setup;
use crate::{bandpass, indexed};

/// A solved record file: the answer, what the record held, and how many rows it had.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solved {
    /// The answer.
    pub solution: Solution,
    /// What the record's columns held.
    pub layout: Layout,
    /// The record's data rows.
    pub rows: usize,
}

/// Solves rows laid out as `layout` with `setup` by `method`, the channels of `pairing`.
///
/// The lock-in methods run the streaming [`Session`]; the band-pass solves each channel in two
/// passes ([`bandpass`]) and the static baseline fits the dwells ([`indexed`]). An error's row
/// index is the 0-based index in `rows`.
pub fn solve_rows(
    setup: &Setup,
    method: Method,
    layout: Layout,
    pairing: Pairing,
    rows: impl IntoIterator<Item = Row>,
) -> Result<Solution, SolveError> {
    match method {
        Method::PaperBandPass => {
            let rows: Vec<Row> = rows.into_iter().collect();
            let geometries = setup.channels(layout.channels);
            let solutions = pairing
                .pairs(layout.channels)?
                .into_iter()
                .map(|(g, a)| {
                    let config = setup.config_for(method, pair(&geometries, g, a))?;
                    bandpass::solve(config, rows.iter().map(|r| r.sample(g, a)), layout.gyro)
                })
                .collect::<Result<Vec<_>, _>>()?;
            Ok(combined(solutions, &setup.config(method)?.problem)?)
        }
        Method::Indexed => {
            let geometries = setup.channels(layout.channels);
            match pairing.pairs(layout.channels)?.as_slice() {
                // At rest a triad's channels are fitted together: two positions suffice.
                [(g, a)] if pairing != Pairing::All => {
                    let config = setup.config_for(method, pair(&geometries, *g, *a))?;
                    let samples = rows.into_iter().map(|r| r.sample(*g, *a));
                    Ok(indexed::solve(&config, samples, layout.gyro)?)
                }
                _ => Ok(indexed::solve_channels(
                    &setup.config(method)?,
                    &geometries,
                    rows,
                    layout.gyro,
                )?),
            }
        }
        _ => {
            let mut session = Session::new(setup, method, layout, pairing)?;
            for row in rows {
                session.push(row)?;
            }
            Ok(session.finish()?)
        }
    }
}

/// Gyro `g`'s and accelerometer `a`'s axes.
fn pair(geometries: &[Geometry], g: usize, a: usize) -> Geometry {
    Geometry {
        gyro: geometries[g].gyro,
        accel: geometries[a].accel,
    }
}

/// Solves a record read into memory; `name` names it in errors, which give the file's line of
/// the row at fault.
pub fn solve(
    record: &Record,
    name: &str,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
) -> Result<Solution, Error> {
    solve_rows(
        setup,
        method,
        record.layout,
        pairing,
        record.rows.iter().copied(),
    )
    .map_err(|e| Error::solve(name, |i| record.line(i), e))
}

/// Solves the record file at `path`. The lock-in methods read it a line at a time through the
/// streaming session, in bounded memory whatever its length; the band-pass and the static
/// baseline read it whole first.
pub fn solve_path(
    path: &Path,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
) -> Result<Solved, Error> {
    let name = path.display().to_string();
    if !method.streams() {
        let record = Record::read_path(path)?;
        let solution = solve(&record, &name, setup, method, pairing)?;
        return Ok(Solved {
            solution,
            layout: record.layout,
            rows: record.len(),
        });
    }
    let mut reader = Reader::open(path)?;
    let mut session: Option<Session> = None;
    let mut lines = RecentLines::default();
    let fail = |lines: &RecentLines, e: SolveError| Error::solve(&name, |i| lines.line(i), e);
    loop {
        let next = match reader.next_row()? {
            Some(row) => Some(row),
            None => reader.finish()?,
        };
        let Some((line, row)) = next else { break };
        let session = match &mut session {
            Some(s) => s,
            None => {
                let layout = reader.layout().expect("a row comes after the header");
                session.insert(
                    Session::new(setup, method, layout, pairing).map_err(|e| fail(&lines, e))?,
                )
            }
        };
        lines.push(line);
        session
            .push(row)
            .map_err(|e| fail(&lines, SolveError::Core(e)))?;
    }
    let session = session.ok_or_else(|| reader.empty())?;
    let (layout, rows) = (session.layout(), session.rows());
    let solution = session
        .finish()
        .map_err(|e| fail(&lines, SolveError::Core(e)))?;
    Ok(Solved {
        solution,
        layout,
        rows,
    })
}
