//! `northfinder`'s commands: simulate a dynamic gyro north finder, solve its records, run its
//! Monte Carlo, plot them.
//!
//! The binary (`src/main.rs`) parses the command line into a [`Cli`] and gives it to [`run`].
//! The Python package reaches the same commands' answers through the `pub` functions that build
//! their JSON objects ([`solve::solution_json`], [`montecarlo::summary_json`], …), so that a
//! field the CLI prints is the field Python returns, computed once.

#[macro_use]
mod text;

pub mod allan;
pub mod budget;
pub mod calibrate;
pub mod design;
pub mod follow;
pub mod montecarlo;
pub mod plot;
pub mod report;
pub mod simulate;
pub mod solve;
pub mod sweep;
pub mod table3;

use clap::{Parser, Subcommand, ValueEnum};

use northfinder_solve::Method;

/// Dynamic gyro north finding: true north, pitch and roll from a ring laser gyro and an
/// accelerometer spinning on a single-axis platform.
///
/// Conventions: azimuth clockwise from true north to the body's forward axis, in [0°, 360°);
/// pitch nose-up positive; roll right-side-down positive; platform angle counter-clockwise seen
/// from above. Records are CSV with columns time_s, encoder_rad, gyro_rad_s, accel_m_s2.
#[derive(Parser, Debug)]
#[command(name = "northfinder", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Command,
}

/// The commands.
#[derive(Subcommand, Debug)]
pub enum Command {
    Simulate(simulate::Args),
    Allan(allan::Args),
    Solve(solve::Args),
    Montecarlo(montecarlo::Args),
    Budget(budget::Args),
    Calibrate(calibrate::Args),
    Design(design::Args),
    Sweep(sweep::Args),
    Table3(table3::Args),
    Plot(plot::Args),
    Report(report::Args),
}

/// Where a command's scenario comes from: its file and any overrides.
#[derive(clap::Args, Debug)]
pub struct ScenarioArgs {
    /// Scenario file (TOML, data-sheet units; see scenarios/README.md).
    #[arg(long, value_name = "FILE")]
    pub scenario: std::path::PathBuf,
    /// Override a scenario key, `table.key=value` (value in TOML syntax, strings quoted:
    /// `--set gyro.angle_random_walk_deg_rt_h=0.004 --set 'gyro.output="rate"'`; a
    /// `[[base.motion]]`, `[[base.sway]]` or `[[base.vibration]]` entry's key by its index,
    /// `base.motion.0.frequency_hz=0.7`, `base.sway.0.frequency_hz=0.6`); repeatable.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub set: Vec<String>,
    /// Solve every trial with this calibration applied (`northfinder calibrate`'s file): the
    /// budget then shows what it leaves of the fixed errors it covers, and its own σ.
    #[arg(long, value_name = "FILE")]
    pub calibration: Option<std::path::PathBuf>,
    /// Solve every trial in this window of the lock-ins (sine and optimal methods), as `solve
    /// --window`: `auto` keeps, on every estimate, the one whose heading σ the record shows to
    /// be the smaller; `rectangular` and `tapered` force one, to study what each gives. The
    /// budget's spectral terms are the rectangular window's whatever this says; its base motion
    /// and quantization terms are solved in this window.
    #[arg(long, value_enum, default_value_t = solve::WindowArg::Auto)]
    pub window: solve::WindowArg,
}

impl ScenarioArgs {
    /// The scenario, read, overridden and checked, with `--calibration`'s calibration and
    /// `--window`'s window.
    pub fn read(&self) -> anyhow::Result<northfinder_sim::Scenario> {
        let mut s = northfinder_sim::Scenario::read_path_with(&self.scenario, &self.set)?;
        s.calibration = self.calibration()?;
        s.window = self.window.window();
        Ok(s)
    }

    /// The scenario's source, for a sweep, with `--calibration`'s calibration and `--window`'s
    /// window.
    pub fn source(&self) -> anyhow::Result<northfinder_sim::study::sweep::Source> {
        Ok(
            northfinder_sim::study::sweep::Source::read_path(&self.scenario, self.set.clone())?
                .with_calibration(self.calibration()?)
                .with_window(self.window.window()),
        )
    }

    /// `--calibration`'s calibration, read and checked.
    pub fn calibration(
        &self,
    ) -> anyhow::Result<Option<northfinder_solve::calibration::Calibration>> {
        Ok(solve::read_calibration(self.calibration.as_deref())?.map(|c| c.calibration))
    }
}

/// A north-finding method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum MethodArg {
    /// The paper's: square-wave lock-in references switched at multiples of 90° of the encoder.
    Paper,
    /// The paper's lock-in behind its band-pass pre-filter at the rotation frequency (needs a
    /// few revolutions: the filter rings down for 9 Q/(π f_r), 206 s at 5 °/s).
    PaperBandpass,
    /// The same lock-in with sine and cosine references.
    Sine,
    /// Sine/cosine references, the encoder-measured cos β·α̇ removed from the gyro: the
    /// least-squares estimator, at the Cramér–Rao bound and deaf to rate ripple, its window
    /// tapered where a vehicle's sway or vibration leaks through the rectangular one (the
    /// default).
    Optimal,
    /// Static N-position: the dwell means of an index-and-dwell record, fitted by least squares
    /// (the baseline to compare with; needs ≥ 3 positions).
    Indexed,
}

impl From<MethodArg> for Method {
    fn from(m: MethodArg) -> Self {
        match m {
            MethodArg::Paper => Method::Paper,
            MethodArg::PaperBandpass => Method::PaperBandPass,
            MethodArg::Sine => Method::Sine,
            MethodArg::Optimal => Method::Optimal,
            MethodArg::Indexed => Method::Indexed,
        }
    }
}

/// Runs a parsed command line.
pub fn run(cli: Cli) -> anyhow::Result<()> {
    match cli.command {
        Command::Simulate(args) => simulate::run(args),
        Command::Allan(args) => allan::run(args),
        Command::Solve(args) => solve::run(args),
        Command::Montecarlo(args) => montecarlo::run(args),
        Command::Budget(args) => budget::run(args),
        Command::Calibrate(args) => calibrate::run(args),
        Command::Design(args) => design::run(args),
        Command::Sweep(args) => sweep::run(args),
        Command::Table3(args) => table3::run(args),
        Command::Plot(args) => plot::run(args),
        Command::Report(args) => report::run(args),
    }
}

/// An error with its causes, each cause left out where the message before it already says it
/// (compared without trailing whitespace: a parser's message may end in a newline).
pub fn chain(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let cause = cause.to_string();
        let cause = cause.trim_end();
        if !text.contains(cause) {
            text = format!("{text}: {cause}");
        }
    }
    text
}

/// Writes a command's output to stdout; a failure (a reader that closed the pipe, a full disk)
/// is reported as an error, not a panic.
pub fn emit(text: &str) -> anyhow::Result<()> {
    use anyhow::Context;
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes())
        .and_then(|()| out.flush())
        .context("cannot write to standard output")
}
