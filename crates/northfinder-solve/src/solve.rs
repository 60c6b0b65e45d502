//! Solving a whole record: the one way in, for a pair or a triad, rates or increments, by any
//! method.

use std::path::Path;

use northfinder_core::{Geometry, Solution};

use crate::checks::{physics, Screen, Screened, Warning};
use crate::error::{Error, SolveError};
use crate::method::Method;
use crate::record::{GyroOutput, Layout, Reader, RecentLines, Record, Row};
use crate::session::{combined, Assessed, Pairing, Session};
use crate::setup::Setup;
use crate::{bandpass, indexed};

/// A solved record: the answer and what it was checked for, what the record held, and how many
/// rows it had.
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    /// The answer.
    pub solution: Solution,
    /// What it stands with ([`crate::checks::physics`]).
    pub warnings: Vec<Warning>,
    /// What the screen saw of the rows: the sampling interval, gaps, outliers.
    pub screened: Screened,
    /// What the record's columns held.
    pub layout: Layout,
    /// The record's data rows.
    pub rows: usize,
}

impl Solved {
    /// A record's answer as assessed, with what the record held and its rows.
    pub fn new(assessed: Assessed, layout: Layout, rows: usize) -> Self {
        Self {
            solution: assessed.solution,
            warnings: assessed.warnings,
            screened: assessed.screened,
            layout,
            rows,
        }
    }
}

/// Solves rows laid out as `layout` with `setup` by `method`, the channels of `pairing`.
///
/// The lock-in methods run the streaming [`Session`]; the band-pass solves each channel in two
/// passes ([`bandpass`]) and the static baseline fits the dwells ([`indexed`]), both on the rows
/// the screen lets through. Every answer is checked ([`crate::checks`]). An error's row index is
/// the 0-based index in `rows`.
pub fn solve_rows(
    setup: &Setup,
    method: Method,
    layout: Layout,
    pairing: Pairing,
    rows: impl IntoIterator<Item = Row>,
) -> Result<Assessed, SolveError> {
    if method.streams() {
        let mut session = Session::new(setup, method, layout, pairing)?;
        for row in rows {
            session.push(row)?;
        }
        return session.finish();
    }
    // The band-pass and the static baseline take the whole record: the rows the screen lets
    // through.
    let mut screen = Screen::new(
        layout.channels.count(),
        layout.gyro == GyroOutput::Increment,
    );
    let mut kept: Vec<Row> = Vec::new();
    let mut keep = |_: usize, r: Row| -> Result<(), SolveError> {
        kept.push(r);
        Ok(())
    };
    for (index, row) in rows.into_iter().enumerate() {
        screen.push(index, index as u64 + 2, row, &mut keep)?;
    }
    screen.settle();
    screen.finish(&mut keep)?;
    let geometries = setup.channels(layout.channels);
    let pairs = pairing.pairs(layout.channels)?;
    let solution = match method {
        Method::PaperBandPass => {
            let solutions = pairs
                .into_iter()
                .map(|(g, a)| {
                    let config = setup.config_for(method, pair(&geometries, g, a))?;
                    bandpass::solve(config, kept.iter().map(|r| r.sample(g, a)), layout.gyro)
                })
                .collect::<Result<Vec<_>, _>>()?;
            combined(solutions, &setup.config(method)?.problem)?
        }
        _ => match pairs.as_slice() {
            // At rest a triad's channels are fitted together: two positions suffice.
            [(g, a)] if pairing != Pairing::All => {
                let config = setup.config_for(method, pair(&geometries, *g, *a))?;
                let samples = kept.iter().map(|r| r.sample(*g, *a));
                indexed::solve(&config, samples, layout.gyro)?
            }
            _ => indexed::solve_channels(
                &setup.config(method)?,
                &geometries,
                kept.iter().copied(),
                layout.gyro,
            )?,
        },
    };
    let screened = screen.screened();
    let warnings = physics::check(setup, layout.gyro, &solution, &screened)
        .map_err(SolveError::Implausible)?;
    Ok(Assessed {
        solution,
        warnings,
        screened,
    })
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
) -> Result<Solved, Error> {
    let assessed = if method.streams() {
        // Each row with its line, so that the warnings name the file's lines.
        let mut session = Session::new(setup, method, record.layout, pairing)
            .map_err(|e| Error::solve(name, |i| record.line(i), e))?;
        for (k, row) in record.rows.iter().enumerate() {
            session
                .push_line(*row, record.line(k))
                .map_err(|e| Error::solve(name, |i| record.line(i), e))?;
        }
        session.finish()
    } else {
        solve_rows(
            setup,
            method,
            record.layout,
            pairing,
            record.rows.iter().copied(),
        )
    }
    .map_err(|e| Error::solve(name, |i| record.line(i), e))?;
    Ok(Solved::new(assessed, record.layout, record.len()))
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
        return solve(&record, &name, setup, method, pairing);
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
        session.push_line(row, line).map_err(|e| fail(&lines, e))?;
    }
    let session = session.ok_or_else(|| reader.empty())?;
    let (layout, rows) = (session.layout(), session.rows());
    let assessed = session.finish().map_err(|e| fail(&lines, e))?;
    Ok(Solved::new(assessed, layout, rows))
}
