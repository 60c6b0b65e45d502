//! Solving a whole record: the one way in, for a pair or a triad, rates or increments, by any
//! method.

use std::path::Path;

use northfinder_core::{Geometry, Solution};

use core::cell::Cell;

use crate::checks::screen::Screening;
use crate::checks::{physics, Screened, Warning};
use crate::error::{Error, SolveError};
use crate::method::Method;
use crate::record::{FileRows, GyroOutput, Layout, Reader, RecentLines, Record, Row};
use crate::session::{combined, Assessed, Checker, Pairing, Session};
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
pub fn solve_rows<I>(
    setup: &Setup,
    method: Method,
    layout: Layout,
    pairing: Pairing,
    rows: I,
) -> Result<Assessed, SolveError>
where
    I: IntoIterator<Item = Row>,
    I::IntoIter: Clone,
{
    let rows = rows.into_iter();
    if method.streams() {
        let mut session = Session::new(setup, method, layout, pairing)?;
        for row in rows {
            session.push(row)?;
        }
        return session.finish();
    }
    whole(setup, method, layout, pairing, || {
        rows.clone().enumerate().map(|(k, r)| (r, k as u64 + 2))
    })
}

/// [`solve_rows`] of each of `methods` (in their order), the rows read once for all the
/// streaming ones, which share one screen and the midpoints ([`crate::session::solve_each`]):
/// the same answers, for less than the cost of solving the rows again for each.
pub fn solve_rows_each<I>(
    setup: &Setup,
    methods: &[Method],
    layout: Layout,
    pairing: Pairing,
    rows: I,
) -> Vec<Result<Assessed, SolveError>>
where
    I: IntoIterator<Item = Row>,
    I::IntoIter: Clone,
{
    let rows = rows.into_iter();
    let streaming: Vec<Method> = methods.iter().copied().filter(|m| m.streams()).collect();
    let mut streamed =
        crate::session::solve_each(setup, &streaming, layout, pairing, rows.clone()).into_iter();
    methods
        .iter()
        .map(|&method| match method.streams() {
            true => streamed.next().expect("an answer a streaming method"),
            false => solve_rows(setup, method, layout, pairing, rows.clone()),
        })
        .collect()
}

/// The band-pass and the static baseline, which take a record whole: `pass()` gives its rows
/// (with their file lines) from the start each time it is called, for a method that reads the
/// record twice; every pass goes through the screen.
fn whole<J: Iterator<Item = (Row, u64)>>(
    setup: &Setup,
    method: Method,
    layout: Layout,
    pairing: Pairing,
    mut pass: impl FnMut() -> J,
) -> Result<Assessed, SolveError> {
    setup.check_calibration(method, layout.channels)?;
    let report = Cell::new(Screened::default());
    let (channels, repair) = (
        layout.channels.count(),
        layout.gyro == GyroOutput::Increment,
    );
    let mut screened = || Screening::new(pass(), channels, repair, &report);
    let geometries = setup.channels(layout.channels);
    let pairs = pairing.pairs(layout.channels)?;
    let solution = match method {
        Method::PaperBandPass => {
            // The first pass's rows are checked on the way (the others are the same rows).
            let cell = core::cell::RefCell::new(Checker::new(setup, layout, pairing)?);
            let (checker, mut unchecked) = (&cell, true);
            let mut solutions = Vec::new();
            for (g, a) in pairs {
                let config = setup.config_for(method, pair(&geometries, g, a))?;
                let mut samples = || {
                    let check = core::mem::take(&mut unchecked);
                    let rows = pass().inspect(move |&(row, line)| {
                        if check {
                            checker.borrow_mut().push(row, line);
                        }
                    });
                    Screening::new(rows, channels, repair, &report).map(move |r| r.sample(g, a))
                };
                solutions.push(bandpass::solve(config, &mut samples, layout.gyro)?);
            }
            let solution = combined(solutions, &setup.config(method)?.problem)?;
            return cell.into_inner().assess(method, solution);
        }
        _ => match pairs.as_slice() {
            // At rest a triad's channels are fitted together: two positions suffice.
            [(g, a)] if pairing != Pairing::All => {
                let config = setup.config_for(method, pair(&geometries, *g, *a))?;
                let (g, a) = (*g, *a);
                let samples = screened().map(move |r| r.sample(g, a));
                indexed::solve(&config, samples, layout.gyro)?
            }
            _ => indexed::solve_channels(
                &setup.config(method)?,
                &geometries,
                screened(),
                layout.gyro,
            )?,
        },
    };
    let solution = setup.calibrated(method, solution)?;
    let screened = report.get();
    let warnings = physics::check(setup, layout.gyro, &solution, &screened, Default::default())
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
    let rows = record.rows.iter().copied();
    let mut solved = solve_located(
        rows,
        |k| record.line(k),
        record.layout,
        name,
        setup,
        method,
        pairing,
    )?;
    if let Some(line) = record.unterminated {
        solved.warnings.push(Warning::Unterminated { line });
    }
    if let Some(line) = record.cut {
        solved.warnings.push(Warning::CutShort { line });
    }
    Ok(solved)
}

/// Solves rows held anywhere (a [`Record`], the columns of arrays that a front end lends),
/// read in place: `line(k)` is the line that errors and warnings give for row `k`, `name` the
/// record's name in errors.
pub fn solve_located<I>(
    rows: I,
    line: impl Fn(usize) -> u64,
    layout: Layout,
    name: &str,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
) -> Result<Solved, Error>
where
    I: IntoIterator<Item = Row>,
    I::IntoIter: Clone + ExactSizeIterator,
{
    let rows = rows.into_iter();
    let count = rows.len();
    let assessed = if method.streams() {
        // Each row with its line, so that the warnings name the file's lines.
        let mut session = Session::new(setup, method, layout, pairing)
            .map_err(|e| Error::solve(name, &line, e))?;
        for (k, row) in rows.enumerate() {
            session
                .push_line(row, line(k))
                .map_err(|e| Error::solve(name, &line, e))?;
        }
        session.finish()
    } else {
        solve_rows(setup, method, layout, pairing, rows)
    }
    .map_err(|e| Error::solve(name, &line, e))?;
    Ok(Solved::new(assessed, layout, count))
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
        if path.as_os_str() == "-" {
            // Standard input cannot be read twice: held in memory.
            let record = Record::read(std::io::stdin().lock(), "-")?;
            return solve(&record, &name, setup, method, pairing);
        }
        return solve_file_twice(path, &name, setup, method, pairing);
    }
    if path.as_os_str() == "-" {
        let stdin = std::io::stdin();
        return solve_reader(Reader::new(stdin.lock(), "-"), setup, method, pairing);
    }
    solve_reader(Reader::open(path)?, setup, method, pairing)
}

/// [`solve_path`] of a record being read (a file, standard input); a lock-in method only.
fn solve_reader<R: std::io::BufRead>(
    reader: Reader<R>,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
) -> Result<Solved, Error> {
    solve_stream(
        reader,
        setup,
        method,
        pairing,
        |_| Ok(false),
        |_, _, _| Ok(()),
    )
}

/// A record solved as it is read, by a lock-in method, through the streaming [`Session`]: the
/// one loop that the batch solve of a file and `solve --follow` share.
///
/// At the source's current end, `wait(&reader)` says whether to read on (a file still being
/// written: it may sleep first, and refuse a file cut under it) or to take the record as
/// ended. After each revolution, `revolution(n, row, estimate)` is told the estimate so far
/// (or why there is none yet) and the row that completed it.
pub fn solve_stream<R: std::io::BufRead, E: From<Error>>(
    mut reader: Reader<R>,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
    mut wait: impl FnMut(&Reader<R>) -> Result<bool, E>,
    mut revolution: impl FnMut(u32, &Row, Result<Assessed, SolveError>) -> Result<(), E>,
) -> Result<Solved, E> {
    let name = reader.name().to_owned();
    if !method.streams() {
        return Err(Error::solve(&name, |_| 0, SolveError::CannotStream { method }).into());
    }
    let mut session: Option<Session> = None;
    let mut lines = RecentLines::default();
    let fail = |lines: &RecentLines, e: SolveError| Error::solve(&name, |i| lines.line(i), e);
    let mut ended = false;
    loop {
        let next = match reader.next_row().map_err(Error::from)? {
            Some(row) => Some(row),
            None if !ended && wait(&reader)? => continue,
            None => {
                ended = true;
                reader.finish().map_err(Error::from)?
            }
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
        let done = session.push_line(row, line).map_err(|e| fail(&lines, e))?;
        if let Some(n) = done {
            revolution(n, &row, session.estimate())?;
        }
    }
    let session = session.ok_or_else(|| Error::from(reader.empty()))?;
    let (layout, rows) = (session.layout(), session.rows());
    let mut assessed = session.finish().map_err(|e| fail(&lines, e))?;
    if let Some(line) = reader.unterminated() {
        assessed.warnings.push(Warning::Unterminated { line });
    }
    if let Some(line) = reader.cut() {
        assessed.warnings.push(Warning::CutShort { line });
    }
    Ok(Solved::new(assessed, layout, rows))
}

/// [`solve_path`] for the band-pass and the static baseline: the file read as many times as the
/// method needs, a line at a time.
fn solve_file_twice(
    path: &Path,
    name: &str,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
) -> Result<Solved, Error> {
    let error = core::cell::RefCell::new(None);
    let lines = core::cell::RefCell::new(RecentLines::default());
    // The header, for the layout (and the first refusals of a bad file).
    let mut probe = Reader::open(path)?;
    if probe.next_row()?.is_none() {
        probe.finish()?;
    }
    let layout = probe.layout().ok_or_else(|| probe.empty())?;
    let rows = Cell::new(0);
    let pass = || {
        rows.set(0);
        FileRows::open(path, &error, &lines)
            .map_err(|e| {
                error.borrow_mut().get_or_insert(e);
            })
            .into_iter()
            .flatten()
            .inspect(|_| rows.set(rows.get() + 1))
    };
    let result = whole(setup, method, layout, pairing, pass);
    if let Some(e) = error.borrow_mut().take() {
        return Err(e.into());
    }
    let rows = rows.get();
    let lines = lines.borrow();
    let assessed = result.map_err(|e| Error::solve(name, |i| lines.line(i), e))?;
    Ok(Solved::new(assessed, layout, rows))
}
