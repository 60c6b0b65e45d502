//! What the commands that print tables of trials (`montecarlo`, `sweep`, `table3`, and the
//! `report` page) share: writing text into a String (`outln!`), the truth line, the statistics of
//! the trials' estimates, the uncertainty of a sample σ, and the progress bar on stderr.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};
use northfinder_sim::study::montecarlo::Trial;
use northfinder_sim::study::stats::Stats;
use northfinder_sim::Scenario;

/// `writeln!` into a String, which cannot fail.
macro_rules! outln {
    ($out:expr) => {
        $out.push('\n')
    };
    ($out:expr, $($arg:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($out, $($arg)*);
    }};
}

/// The scenario's truth, as one line of a table's header.
pub fn truth_line(scenario: &Scenario) -> String {
    format!(
        "  truth: azimuth {}°, pitch {}°, roll {}°, gyro drift {} °/h, accel bias {} µg",
        scenario.vehicle.azimuth_deg,
        scenario.vehicle.pitch_deg,
        scenario.vehicle.roll_deg,
        scenario.gyro.constant_drift_deg_h,
        scenario.accelerometer.constant_bias_ug
    )
}

/// The statistics of one figure of the trials (`f`, SI) in `unit`, in trial order.
pub fn stats_of(trials: &[Trial], f: impl Fn(&Trial) -> f64, unit: f64) -> Stats {
    Stats::of(trials.iter().map(|t| f(t) / unit)).expect("at least one trial")
}

/// How uncertain a sample σ of `trials` trials is, relative, in % (1σ): 100/√(2(n − 1)), with n
/// at least 2.
pub fn sigma_uncertainty_percent(trials: u64) -> f64 {
    100.0 / (2.0 * (trials.max(2) as f64 - 1.0)).sqrt()
}

/// A progress bar on stderr counting trials (or a file's bytes): drawn only when stderr is a terminal and the
/// output is not JSON (a pipe, a log file or a test capturing stderr sees nothing of it).
pub struct Progress(Option<ProgressBar>);

impl Progress {
    /// A bar for `total` trials, or none (see the type).
    pub fn new(total: u64, json: bool) -> Self {
        Self::drawn(
            total,
            json,
            "{spinner} [{elapsed_precise}] {wide_bar} {pos}/{len} trials, ETA {eta}",
        )
    }

    /// A bar for reading a file of `total` bytes, or none (see the type).
    pub fn bytes(total: u64, json: bool) -> Self {
        Self::drawn(
            total,
            json,
            "{spinner} [{elapsed_precise}] {wide_bar} {bytes}/{total_bytes} read, ETA {eta}",
        )
    }

    /// A bar of `total` drawn by `template`, or none (see the type).
    fn drawn(total: u64, json: bool, template: &str) -> Self {
        if json || !std::io::stderr().is_terminal() {
            return Self(None);
        }
        let style =
            ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar());
        Self(Some(ProgressBar::new(total).with_style(style)))
    }

    /// `source` read through the bar (as it is, without one).
    pub fn read<R: std::io::Read + 'static>(&self, source: R) -> Box<dyn std::io::Read> {
        match &self.0 {
            Some(bar) => Box::new(bar.wrap_read(source)),
            None => Box::new(source),
        }
    }

    /// One trial done (from any thread).
    pub fn inc(&self) {
        if let Some(bar) = &self.0 {
            bar.inc(1);
        }
    }

    /// Done: the bar is erased, so the table prints on a clean terminal.
    pub fn finish(&self) {
        if let Some(bar) = &self.0 {
            bar.finish_and_clear();
        }
    }
}
