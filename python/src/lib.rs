//! `northfinder._native`: the Rust side of the Python package.
//!
//! Thin on purpose. Every answer is the one the CLI gives, built by the same function
//! (`northfinder_cli::solve::solution_json`, `montecarlo::summary_json`, …) and handed to Python
//! as the same JSON text, which `json.loads` turns back into the same floats bit for bit; every
//! refusal is the CLI's message, raised as `northfinder.Error` (a `ValueError`). The Python
//! layer (`northfinder/__init__.py`) checks the arrays' shapes and types, wraps the answers in
//! dataclasses and owns the docs; this module reads the arrays in place (no copy of a column),
//! checks their values, and releases the GIL while it works.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

use clap::ValueEnum;
use northfinder_cli::solve::{pairing, solution_json, SolverArgs, WindowArg};
use northfinder_cli::{chain, MethodArg};
use northfinder_core::units::{ARCMIN, ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_sim::simulate::Simulator;
use northfinder_sim::study::montecarlo;
use northfinder_sim::Scenario;
use northfinder_solve::record::{triad_accel_column, triad_gyro_column};
use northfinder_solve::record::{ACCEL_COLUMN, ENCODER_COLUMN, TIME_COLUMN};
use northfinder_solve::{Channels, Error as SolveFileError, GyroOutput, Layout, Record, Row};
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(
    northfinder,
    Error,
    PyValueError,
    "A refusal: bad input, or an answer the data cannot support. Its message is the CLI's."
);

/// The CLI's message of an error, as `Error`.
fn refused(e: impl Into<anyhow::Error>) -> PyErr {
    Error::new_err(chain(&e.into()))
}

/// A name from a closed set, e.g. a method: clap's spelling, the choices named when it is not
/// one of them.
fn choice<T: ValueEnum>(what: &str, name: &str) -> PyResult<T> {
    T::from_str(name, false).map_err(|_| {
        let names: Vec<String> = T::value_variants()
            .iter()
            .filter_map(|v| v.to_possible_value().map(|p| p.get_name().to_owned()))
            .collect();
        Error::new_err(format!(
            "{what} `{name}` is not one of: {}",
            names.join(", ")
        ))
    })
}

/// What a record's columns hold, from the Python side's names.
fn layout(gyro: &str, channels: usize) -> PyResult<Layout> {
    let gyro = match gyro {
        "rate" => GyroOutput::Rate,
        "increment" => GyroOutput::Increment,
        other => {
            return Err(Error::new_err(format!(
                "gyro output `{other}`: rate or increment"
            )))
        }
    };
    let channels = match channels {
        1 => Channels::Pair,
        3 => Channels::Triad,
        n => return Err(Error::new_err(format!("{n} channels: a record has 1 or 3"))),
    };
    Ok(Layout { channels, gyro })
}

/// The columns of a layout, in the order a record is written: time, encoder, each gyro, each
/// accelerometer.
fn column_names(layout: Layout) -> Vec<String> {
    let mut names = vec![TIME_COLUMN.to_owned(), ENCODER_COLUMN.to_owned()];
    match layout.channels {
        Channels::Pair => {
            names.push(layout.gyro.column().to_owned());
            names.push(ACCEL_COLUMN.to_owned());
        }
        Channels::Triad => {
            names.extend((1..=3).map(|k| triad_gyro_column(layout.gyro, k)));
            names.extend((1..=3).map(triad_accel_column));
        }
    }
    names
}

/// A record's columns lent by NumPy, read in place.
struct Columns<'py> {
    arrays: Vec<PyReadonlyArray1<'py, f64>>,
    names: Vec<String>,
    layout: Layout,
}

impl<'py> Columns<'py> {
    /// The columns `layout` needs from `dict` (which the Python side has checked: 1-D,
    /// float64, C-contiguous, of one length).
    fn of(dict: &Bound<'py, PyDict>, layout: Layout) -> PyResult<Self> {
        let names = column_names(layout);
        let arrays = names
            .iter()
            .map(|name| {
                let item = dict
                    .get_item(name)?
                    .ok_or_else(|| Error::new_err(format!("the record has no column `{name}`")))?;
                item.extract::<PyReadonlyArray1<'py, f64>>().map_err(|_| {
                    Error::new_err(format!(
                        "column `{name}`: expected a 1-D float64 NumPy array"
                    ))
                })
            })
            .collect::<PyResult<Vec<_>>>()?;
        Ok(Self {
            arrays,
            names,
            layout,
        })
    }

    /// The columns' data, in `names`' order, each one contiguous.
    fn slices(&self) -> PyResult<Vec<&[f64]>> {
        self.arrays
            .iter()
            .zip(&self.names)
            .map(|(a, name)| {
                a.as_slice().map_err(|_| {
                    Error::new_err(format!(
                        "column `{name}` is not contiguous: pass numpy.ascontiguousarray(it)"
                    ))
                })
            })
            .collect()
    }
}

/// The rows of columns, read in place; every [`Rows::EVERY`] rows it tells `progress` how far
/// it has read (a method that reads the record twice reports each pass).
#[derive(Clone)]
struct Rows<'a> {
    columns: &'a [&'a [f64]],
    channels: usize,
    next: usize,
    len: usize,
    progress: Option<&'a Progress>,
}

impl<'a> Rows<'a> {
    /// Rows between two reports of progress.
    const EVERY: usize = 1 << 16;

    fn new(columns: &'a [&'a [f64]], layout: Layout) -> Self {
        Self {
            columns,
            channels: layout.channels.count(),
            next: 0,
            len: columns[0].len(),
            progress: None,
        }
    }

    fn with_progress(self, progress: &'a Progress) -> Self {
        Self {
            progress: Some(progress),
            ..self
        }
    }

    fn row(&self, k: usize) -> Row {
        let (c, n) = (self.columns, self.channels);
        let mut row = Row {
            time: c[0][k],
            encoder: c[1][k],
            ..Row::default()
        };
        for i in 0..n {
            row.gyro[i] = c[2 + i][k];
            row.accel[i] = c[2 + n + i][k];
        }
        row
    }
}

impl Iterator for Rows<'_> {
    type Item = Row;

    fn next(&mut self) -> Option<Row> {
        if let Some(p) = self.progress {
            if self.next.is_multiple_of(Self::EVERY) || self.next == self.len {
                p.report(self.next as u64, self.len as u64, false);
            }
        }
        (self.next < self.len).then(|| {
            self.next += 1;
            self.row(self.next - 1)
        })
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.len - self.next;
        (left, Some(left))
    }
}

impl ExactSizeIterator for Rows<'_> {}

/// Where row `k` is, as messages say it: its file line for a record read from a file, its row
/// index (0-based) for arrays.
fn place(lines: Option<&[u64]>, k: usize) -> String {
    match lines.and_then(|l| l.get(k)) {
        Some(line) => format!("line {line}"),
        None => format!("row {k}"),
    }
}

/// The values rules a record file's reader applies, on columns: all of one length, every
/// value finite, time strictly increasing; at least one row.
fn check_values(
    name: &str,
    names: &[String],
    columns: &[&[f64]],
    lines: Option<&[u64]>,
) -> PyResult<usize> {
    let rows = columns[0].len();
    for (c, column) in names.iter().zip(columns) {
        if column.len() != rows {
            return Err(Error::new_err(format!(
                "record `{name}`: column `{c}` has {} rows, column `{}` {rows}",
                column.len(),
                names[0]
            )));
        }
    }
    if rows == 0 {
        return Err(Error::new_err(format!(
            "record `{name}` is empty: it needs at least one row"
        )));
    }
    if let Some(l) = lines {
        if l.len() != rows {
            return Err(Error::new_err(format!(
                "record `{name}`: {} lines for {rows} rows",
                l.len()
            )));
        }
    }
    for (c, column) in names.iter().zip(columns) {
        if let Some(k) = column.iter().position(|v| !v.is_finite()) {
            return Err(Error::new_err(format!(
                "record `{name}`, {}, column `{c}`: `{}` is not finite",
                place(lines, k),
                column[k]
            )));
        }
    }
    let time = columns[0];
    if let Some(k) = (1..rows).find(|&k| time[k] <= time[k - 1]) {
        return Err(Error::new_err(format!(
            "record `{name}`, {}, column `{TIME_COLUMN}`: time {} s does not increase (previous \
             row: {} s)",
            place(lines, k),
            time[k],
            time[k - 1]
        )));
    }
    Ok(rows)
}

/// A record's file lines, lent by NumPy, as a slice.
fn lines_of<'a>(lines: Option<&'a PyReadonlyArray1<'_, u64>>) -> PyResult<Option<&'a [u64]>> {
    lines.map(|l| l.as_slice()).transpose().map_err(refused)
}

/// Checks the values of a record's columns (see `check_values`); gives its rows.
#[pyfunction]
#[pyo3(signature = (columns, gyro, channels, name, lines=None))]
fn check_columns(
    columns: &Bound<'_, PyDict>,
    gyro: &str,
    channels: usize,
    name: &str,
    lines: Option<PyReadonlyArray1<'_, u64>>,
) -> PyResult<usize> {
    let cols = Columns::of(columns, layout(gyro, channels)?)?;
    let slices = cols.slices()?;
    let lines = lines_of(lines.as_ref())?;
    check_values(name, &cols.names, &slices, lines)
}

/// A record's columns as NumPy arrays (each one moved, not copied), by name.
fn record_columns<'py>(py: Python<'py>, record: &Record) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    let n = record.layout.channels.count();
    let names = column_names(record.layout);
    let mut data: Vec<Vec<f64>> = (0..names.len())
        .map(|_| Vec::with_capacity(record.len()))
        .collect();
    for r in &record.rows {
        data[0].push(r.time);
        data[1].push(r.encoder);
        for i in 0..n {
            data[2 + i].push(r.gyro[i]);
            data[2 + n + i].push(r.accel[i]);
        }
    }
    for (name, column) in names.iter().zip(data) {
        dict.set_item(name, column.into_pyarray(py))?;
    }
    Ok(dict)
}

fn layout_names(layout: Layout) -> (&'static str, usize) {
    let gyro = match layout.gyro {
        GyroOutput::Rate => "rate",
        GyroOutput::Increment => "increment",
    };
    (gyro, layout.channels.count())
}

type RecordParts<'py> = (
    Bound<'py, PyDict>,
    &'static str,
    usize,
    Bound<'py, numpy::PyArray1<u64>>,
    Option<u64>,
    Option<u64>,
);

/// Reads a record file: its columns, gyro output, channels, each row's line, the line of an
/// unterminated last row, and that of a last line cut short (left out).
#[pyfunction]
fn read_record<'py>(py: Python<'py>, path: PathBuf) -> PyResult<RecordParts<'py>> {
    let record = py.detach(|| Record::read_path(&path)).map_err(refused)?;
    let (gyro, channels) = layout_names(record.layout);
    let columns = record_columns(py, &record)?;
    let lines = record.lines.clone().into_pyarray(py);
    Ok((
        columns,
        gyro,
        channels,
        lines,
        record.unterminated,
        record.cut,
    ))
}

/// Writes columns as a record file (the CLI's format; whole or not at all).
#[pyfunction]
fn write_record(
    py: Python<'_>,
    path: PathBuf,
    columns: &Bound<'_, PyDict>,
    gyro: &str,
    channels: usize,
) -> PyResult<()> {
    let cols = Columns::of(columns, layout(gyro, channels)?)?;
    let slices = cols.slices()?;
    check_values(&path.display().to_string(), &cols.names, &slices, None)?;
    let rows = Rows::new(&slices, cols.layout);
    py.detach(|| northfinder_solve::record::write_rows_path(&path, cols.layout, rows))
        .map_err(refused)
}

/// Solves a record's columns; gives `solve --json`'s object as JSON text.
#[pyfunction]
#[pyo3(signature = (
    columns, gyro, channels, name, lines, unterminated, *, latitude_deg, height_m, skew_deg,
    method, calibration, linear_drift, max_tilt_deg, window, pair, progress=None, cut=None
))]
#[allow(clippy::too_many_arguments)]
fn solve(
    py: Python<'_>,
    columns: &Bound<'_, PyDict>,
    gyro: &str,
    channels: usize,
    name: &str,
    lines: Option<PyReadonlyArray1<'_, u64>>,
    unterminated: Option<u64>,
    latitude_deg: f64,
    height_m: f64,
    skew_deg: Option<f64>,
    method: &str,
    calibration: Option<PathBuf>,
    linear_drift: bool,
    max_tilt_deg: f64,
    window: &str,
    pair: Option<(usize, usize)>,
    progress: Option<Py<PyAny>>,
    cut: Option<u64>,
) -> PyResult<String> {
    let args = SolverArgs {
        record: PathBuf::from(name),
        latitude_deg,
        height_m,
        skew_deg,
        method: choice::<MethodArg>("method", method)?,
        linear_drift,
        max_tilt_deg,
        window: choice::<WindowArg>("window", window)?,
        calibration,
    };
    let (method, setup, calibrated) = args.prepare().map_err(refused)?;
    let pairing = pairing(pair.map(|(g, a)| format!("{g},{a}")).as_deref()).map_err(refused)?;
    let cols = Columns::of(columns, layout(gyro, channels)?)?;
    let slices = cols.slices()?;
    let lines = lines_of(lines.as_ref())?;
    let count = check_values(name, &cols.names, &slices, lines)?;
    let bar = Progress::new(progress, count as u64);
    let rows = Rows::new(&slices, cols.layout).with_progress(&bar);
    // Warnings name a row by its file line, or, for arrays, by the line `Record.write` would
    // give it (header on line 1).
    let line = |k: usize| lines.map_or(k as u64 + 2, |l| l[k]);
    let solved = py
        .detach(|| {
            northfinder_solve::solve_located(rows, line, cols.layout, name, &setup, method, pairing)
        })
        .map_err(|e| match (&e, lines) {
            // Arrays have rows, not lines.
            (
                SolveFileError::Solve {
                    file,
                    line: Some(l),
                    error,
                },
                None,
            ) => Error::new_err(format!(
                "record `{file}`, row {}: {}",
                l.saturating_sub(2),
                error.problem()
            )),
            _ => refused(e),
        })?;
    bar.report(count as u64, count as u64, true);
    bar.finish()?;
    let mut solved = solved;
    if let Some(line) = unterminated {
        solved
            .warnings
            .push(northfinder_solve::Warning::Unterminated { line });
    }
    if let Some(line) = cut {
        solved
            .warnings
            .push(northfinder_solve::Warning::CutShort { line });
    }
    let json = solution_json(
        &solved,
        method,
        pairing,
        (latitude_deg, height_m),
        calibrated.as_ref(),
    );
    Ok(json.to_string())
}

/// A scenario from a file (`kind` "path"), TOML text ("toml") or a table given as JSON text
/// ("json"), with `overrides` (`table.key=value`) and a calibration file.
fn scenario_of(
    kind: &str,
    source: &str,
    overrides: &[String],
    calibration: Option<&Path>,
) -> anyhow::Result<(Scenario, String)> {
    let (mut scenario, name) = match kind {
        "path" => (
            Scenario::read_path_with(Path::new(source), overrides)?,
            source.to_owned(),
        ),
        "toml" => (
            Scenario::from_toml_with(source, "<toml>", overrides)?,
            "<toml>".to_owned(),
        ),
        "json" => {
            let value: serde_json::Value = serde_json::from_str(source)?;
            let table = toml::Value::try_from(value)
                .map_err(|e| anyhow::anyhow!("the scenario dict is not a TOML table: {e}"))?;
            let text = toml::to_string(&table)
                .map_err(|e| anyhow::anyhow!("the scenario dict is not a TOML table: {e}"))?;
            (
                Scenario::from_toml_with(&text, "<dict>", overrides)?,
                "<dict>".to_owned(),
            )
        }
        other => anyhow::bail!("scenario source `{other}`: path, toml or json"),
    };
    scenario.calibration =
        northfinder_cli::solve::read_calibration(calibration)?.map(|c| c.calibration);
    Ok((scenario, name))
}

/// Simulates a scenario's record (Monte Carlo trial 0 of `seed`, as `northfinder simulate`):
/// its columns, gyro output, channels, and the truth as JSON text.
#[pyfunction]
fn simulate<'py>(
    py: Python<'py>,
    kind: &str,
    source: &str,
    overrides: Vec<String>,
    seed: u64,
) -> PyResult<(Bound<'py, PyDict>, &'static str, usize, String)> {
    let (scenario, _) = scenario_of(kind, source, &overrides, None).map_err(refused)?;
    let record = py.detach(|| Simulator::new(&scenario).record(seed));
    let (gyro, channels) = layout_names(record.layout);
    let truth = northfinder_cli::simulate::truth_json(&scenario, seed);
    Ok((
        record_columns(py, &record)?,
        gyro,
        channels,
        truth.to_string(),
    ))
}

/// Calls a Python progress callback `(done, total)` from any thread, at most ten times a
/// second and once at the end; the first exception it raises is kept for the caller.
struct Progress {
    callback: Option<Py<PyAny>>,
    total: u64,
    done: AtomicU64,
    last: Mutex<Option<Instant>>,
    error: Mutex<Option<PyErr>>,
}

impl Progress {
    const EVERY: Duration = Duration::from_millis(100);

    fn new(callback: Option<Py<PyAny>>, total: u64) -> Self {
        Self {
            callback,
            total,
            done: AtomicU64::new(0),
            last: Mutex::new(None),
            error: Mutex::new(None),
        }
    }

    /// One more done.
    fn tick(&self) {
        let done = self.done.fetch_add(1, Ordering::Relaxed) + 1;
        self.report(done, self.total, false);
    }

    /// `done` of `total`, reported when due (or `now`).
    fn report(&self, done: u64, total: u64, now: bool) {
        let Some(callback) = &self.callback else {
            return;
        };
        let Ok(mut last) = self.last.try_lock() else {
            return;
        };
        let due = now || done == total || last.is_none_or(|t| t.elapsed() >= Self::EVERY);
        if !due {
            return;
        }
        *last = Some(Instant::now());
        Python::attach(|py| {
            if let Err(e) = callback.call1(py, (done, total)) {
                self.error
                    .lock()
                    .unwrap_or_else(|p| p.into_inner())
                    .get_or_insert(e);
            }
        });
    }

    /// The callback's first exception, if any.
    fn finish(self) -> PyResult<()> {
        match self.error.into_inner().unwrap_or_else(|p| p.into_inner()) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

type MonteCarloParts<'py> = (String, Bound<'py, PyDict>);

/// A Monte Carlo of a scenario: `montecarlo --json`'s summary as JSON text, and every trial's
/// figures as arrays (the columns of `montecarlo --per-trial`).
#[pyfunction]
#[pyo3(signature = (kind, source, overrides, *, trials, seed, method, calibration, progress))]
#[allow(clippy::too_many_arguments)]
fn monte_carlo<'py>(
    py: Python<'py>,
    kind: &str,
    source: &str,
    overrides: Vec<String>,
    trials: u64,
    seed: u64,
    method: &str,
    calibration: Option<PathBuf>,
    progress: Option<Py<PyAny>>,
) -> PyResult<MonteCarloParts<'py>> {
    if trials == 0 {
        return Err(Error::new_err("trials must be at least 1"));
    }
    let method = northfinder_solve::Method::from(choice::<MethodArg>("method", method)?);
    let (scenario, name) =
        scenario_of(kind, source, &overrides, calibration.as_deref()).map_err(refused)?;
    let bar = Progress::new(progress, trials);
    let (outcome, predicted) = py.detach(|| {
        let outcome = montecarlo::run_with(&scenario, method, trials, seed, &|| bar.tick());
        let predicted = northfinder_sim::study::budget::budget(&scenario, method).ok();
        (outcome, predicted)
    });
    bar.finish()?;
    let outcome = outcome.map_err(refused)?;
    let summary =
        northfinder_cli::montecarlo::summary_json(&outcome, predicted.as_ref(), &name).to_string();
    let v = &scenario.vehicle;
    let dict = PyDict::new(py);
    let column = |f: &dyn Fn(&montecarlo::Trial) -> f64| -> Vec<f64> {
        outcome.trials.iter().map(f).collect()
    };
    let truth = (v.azimuth_deg, v.pitch_deg, v.roll_deg);
    let columns: [(&str, Vec<f64>); 17] = [
        ("truth_azimuth_deg", column(&|_| truth.0)),
        ("truth_pitch_deg", column(&|_| truth.1)),
        ("truth_roll_deg", column(&|_| truth.2)),
        (
            "azimuth_deg",
            column(&|t| t.solution.attitude.azimuth / DEG),
        ),
        ("pitch_deg", column(&|t| t.solution.attitude.pitch / DEG)),
        ("roll_deg", column(&|t| t.solution.attitude.roll / DEG)),
        (
            "azimuth_sigma_arcmin",
            column(&|t| t.solution.sigma.azimuth / ARCMIN),
        ),
        (
            "pitch_sigma_arcsec",
            column(&|t| t.solution.sigma.pitch / ARCSEC),
        ),
        (
            "roll_sigma_arcsec",
            column(&|t| t.solution.sigma.roll / ARCSEC),
        ),
        (
            "azimuth_error_arcmin",
            column(&|t| t.azimuth_error / ARCMIN),
        ),
        ("pitch_error_arcsec", column(&|t| t.pitch_error / ARCSEC)),
        ("roll_error_arcsec", column(&|t| t.roll_error / ARCSEC)),
        (
            "gyro_bias_deg_h",
            column(&|t| t.solution.gyro_drift / DEG_PER_HOUR),
        ),
        (
            "accel_bias_ug",
            column(&|t| t.solution.accel_bias / MICRO_G),
        ),
        (
            "gyro_bias_error_deg_h",
            column(&|t| t.gyro_drift_error / DEG_PER_HOUR),
        ),
        (
            "accel_bias_error_ug",
            column(&|t| t.accel_bias_error / MICRO_G),
        ),
        (
            "revolutions",
            column(&|t| f64::from(t.solution.demodulation.revolutions)),
        ),
    ];
    let index: Vec<u64> = outcome.trials.iter().map(|t| t.index).collect();
    dict.set_item("trial", index.into_pyarray(py))?;
    for (name, data) in columns {
        dict.set_item(name, data.into_pyarray(py))?;
    }
    Ok((summary, dict))
}

/// The error budget of every method the scenario allows: `budget --json`'s object as JSON.
#[pyfunction]
fn budget(
    py: Python<'_>,
    kind: &str,
    source: &str,
    overrides: Vec<String>,
    calibration: Option<PathBuf>,
) -> PyResult<String> {
    let (scenario, name) =
        scenario_of(kind, source, &overrides, calibration.as_deref()).map_err(refused)?;
    let budgets = py
        .detach(|| northfinder_cli::budget::budgets(&scenario, &name))
        .map_err(refused)?;
    Ok(northfinder_cli::budget::budgets_json(&budgets, &name).to_string())
}

/// The Allan deviation of a static log and its terms: `allan --json`'s object as JSON.
#[pyfunction]
fn allan(
    py: Python<'_>,
    path: PathBuf,
    columns: Vec<String>,
    per_decade: u16,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    if !(1..=100).contains(&per_decade) {
        return Err(Error::new_err(format!(
            "per_decade {per_decade} is out of range 1…100"
        )));
    }
    let name = path.display().to_string();
    // The rows are not known ahead: the callback is told the rows read, with a total of 0,
    // then (rows, rows) at the end.
    let bar = Progress::new(progress, 0);
    let (analysis, fits) = py
        .detach(|| {
            northfinder_cli::allan::analyse(&path, &columns, per_decade, |rows| {
                bar.report(rows, 0, false)
            })
        })
        .map_err(refused)?;
    bar.report(analysis.rows, analysis.rows, true);
    bar.finish()?;
    Ok(northfinder_cli::allan::allan_json(&name, &analysis, &fits).to_string())
}

/// A calibration from a campaign's manifest, written to `output`: `calibrate --json`'s object.
#[pyfunction]
#[pyo3(signature = (
    manifest, *, latitude_deg, height_m, skew_deg, methods, output, serial, date, progress
))]
#[allow(clippy::too_many_arguments)]
fn calibrate(
    py: Python<'_>,
    manifest: PathBuf,
    latitude_deg: f64,
    height_m: f64,
    skew_deg: Option<f64>,
    methods: Vec<String>,
    output: PathBuf,
    serial: String,
    date: String,
    progress: Option<Py<PyAny>>,
) -> PyResult<String> {
    let method = methods
        .iter()
        .map(|m| choice::<MethodArg>("method", m))
        .collect::<PyResult<Vec<_>>>()?;
    let args = northfinder_cli::calibrate::Args {
        manifest,
        latitude_deg,
        height_m,
        skew_deg,
        method,
        output,
        serial,
        date,
        json: true,
    };
    let bar = Progress::new(progress, 0);
    let made = py
        .detach(|| {
            northfinder_cli::calibrate::calibrate(&args, &|done, total| {
                bar.report(done as u64, total as u64, true)
            })
        })
        .map_err(refused)?;
    bar.finish()?;
    Ok(northfinder_cli::calibrate::made_json(&args, &made).to_string())
}

/// The native module.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add_function(wrap_pyfunction!(check_columns, m)?)?;
    m.add_function(wrap_pyfunction!(read_record, m)?)?;
    m.add_function(wrap_pyfunction!(write_record, m)?)?;
    m.add_function(wrap_pyfunction!(solve, m)?)?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(monte_carlo, m)?)?;
    m.add_function(wrap_pyfunction!(budget, m)?)?;
    m.add_function(wrap_pyfunction!(allan, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    Ok(())
}
