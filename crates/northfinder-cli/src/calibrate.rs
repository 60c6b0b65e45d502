//! `northfinder calibrate`.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use northfinder_core::sensor::MAGIC_SKEW;
use northfinder_core::units::DEG;
use northfinder_core::{Geometry, SensorAxis, Site};
use northfinder_sim::calibration::{self, CalibrationFile};
use northfinder_sim::campaign::{Entry, Manifest, MANIFEST_VERSION};
use northfinder_sim::Scenario;
use northfinder_solve::calibration::fit::{self, Fit, Position};
use northfinder_solve::output::write_atomic;
use northfinder_solve::{Method, Pairing, Record, Setup};
use serde_json::{json, Value};

use crate::emit;

/// Calibrate the instrument from a campaign: records taken at known headings, tilts and spin
/// rates, listed in a manifest (`simulate --campaign` writes one; see the README for its
/// keys). Estimates, each with its σ, the gyro's and the accelerometer's azimuth offsets (their
/// tilts out of the plane included), gains and skews, the gyro's scale factor, lock-in and
/// scale asymmetry, and each method's view of the platform's once-per-revolution terms; refuses,
/// naming it and what would fix it, every parameter the campaign cannot separate. Writes the
/// calibration file that `--calibration` of solve, montecarlo, sweep, budget and report applies.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The campaign's manifest (`manifest.toml`); its records beside it.
    pub manifest: PathBuf,
    /// Latitude of the campaign's site, degrees.
    #[arg(long, allow_hyphen_values = true)]
    pub latitude_deg: f64,
    /// Height above the ellipsoid, m.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub height_m: f64,
    /// The sensors' nominal skew from the spin axis, degrees (default arccos(1/√3) = 54.7356°).
    #[arg(long)]
    pub skew_deg: Option<f64>,
    /// Calibrate for this method (repeatable; default: paper, sine and optimal).
    #[arg(long, value_enum)]
    pub method: Vec<crate::MethodArg>,
    /// Where to write the calibration (TOML).
    #[arg(short, long, value_name = "FILE")]
    pub output: PathBuf,
    /// The instrument's serial number, written into the file.
    #[arg(long, default_value = "")]
    pub serial: String,
    /// The campaign's date, written into the file.
    #[arg(long, default_value = "")]
    pub date: String,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    pub json: bool,
}

/// The largest difference between a record's heading (solved without calibration) and the
/// manifest's, beyond 5σ, before the record is called another position's, degrees: far beyond
/// any installation offset a calibration is for.
const HEADING_MISMATCH_DEG: f64 = 2.0;

/// The largest relative difference between a record's spin or sample rate and the manifest's.
const RATE_MISMATCH: f64 = 0.02;

pub fn run(args: Args) -> Result<()> {
    let bar = progress(args.json);
    let tick = |done: usize, total: usize| {
        if let Some(b) = &bar {
            b.set_length(total as u64);
            b.set_position(done as u64);
        }
    };
    let made = calibrate(&args, &tick)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if args.json {
        emit(&(serde_json::to_string_pretty(&made_json(&args, &made))? + "\n"))
    } else {
        emit(&table(&args, &made.fits, &made.truth))
    }
}

/// A calibration made: each method's fit, and the truth of a simulated campaign (by parameter,
/// in the file's units; empty for a real one).
pub struct Made {
    /// Each method's fit.
    pub fits: Vec<(Method, Fit)>,
    /// The truth, where the manifest names one.
    pub truth: Vec<(&'static str, f64)>,
}

/// Reads and checks the campaign, fits it and writes the calibration file; `tick(done, total)`
/// is told of each record solved.
pub fn calibrate(args: &Args, tick: &dyn Fn(usize, usize)) -> Result<Made> {
    let file = args.manifest.display().to_string();
    let text = std::fs::read_to_string(&args.manifest)
        .with_context(|| format!("cannot read the manifest `{file}`"))?;
    let manifest = read_manifest(&text, &file)?;
    let lines = position_lines(&text);
    let line = |k: usize| lines.get(k).copied().unwrap_or(0);
    check_repeats(&manifest, &file, &line)?;
    let methods: Vec<Method> = if args.method.is_empty() {
        vec![Method::Paper, Method::Sine, Method::Optimal]
    } else {
        args.method.iter().map(|&m| m.into()).collect()
    };
    let skew = args.skew_deg.map_or(MAGIC_SKEW, |s| s * DEG);
    let site = Site {
        latitude: args.latitude_deg * DEG,
        height: args.height_m,
    };
    let axis = SensorAxis::skewed(skew);
    let setup = Setup::new(
        site,
        Geometry {
            gyro: axis,
            accel: axis,
        },
    )?;
    let dir = args.manifest.parent().unwrap_or(Path::new("."));
    let mut by_method: Vec<Vec<Position>> = vec![Vec::new(); methods.len()];
    for (k, entry) in manifest.position.iter().enumerate() {
        let at = format!("{file} line {} (position {})", line(k), k + 1);
        let path = dir.join(&entry.record);
        if !path.is_file() {
            bail!(
                "{at}: its record `{}` does not exist (looked for `{}`)",
                entry.record,
                path.display()
            );
        }
        let name = path.display().to_string();
        let record = Record::read_path(&path)?;
        for (m, &method) in methods.iter().enumerate() {
            let solved = northfinder_solve::solve(&record, &name, &setup, method, Pairing::All)?;
            if m == 0 {
                check_record(&manifest, entry, &solved, &at, &name)?;
            }
            by_method[m].push(Position {
                attitude: entry.attitude(),
                solution: solved.solution,
            });
        }
        tick(k + 1, manifest.position.len());
    }
    let headings = manifest.headings.into();
    let fits: Vec<(Method, Fit)> = methods
        .iter()
        .zip(&by_method)
        .map(|(&method, positions)| {
            let problem = setup.config(method)?.problem;
            let f = fit::fit(&problem, headings, positions).map_err(|e| anyhow!("{file}: {e}"))?;
            Ok((method, f))
        })
        .collect::<Result<_>>()?;
    let mut out = CalibrationFile::of(&fits, [skew, skew], &file);
    out.serial = args.serial.clone();
    out.date = args.date.clone();
    let body = toml::to_string(&out)?;
    let header = format!(
        "# A calibration made by `northfinder calibrate` from `{file}` (format version {}):\n\
         # each method's parameters with their 1σ, and what the campaign could not determine.\n",
        calibration::CALIBRATION_VERSION
    );
    write_atomic(&args.output, |w| {
        use std::io::Write;
        w.write_all(header.as_bytes())?;
        w.write_all(body.as_bytes())
    })
    .with_context(|| format!("cannot write `{}`", args.output.display()))?;
    let truth = truth_of(&manifest, dir, &fits, skew);
    Ok(Made { fits, truth })
}

/// Reads and checks a manifest.
fn read_manifest(text: &str, file: &str) -> Result<Manifest> {
    let manifest: Manifest =
        toml::from_str(text).map_err(|e| anyhow!("`{file}` is not a campaign manifest: {e}"))?;
    if manifest.version != MANIFEST_VERSION {
        bail!(
            "`{file}` is a manifest of format version {}; this toolkit reads version \
             {MANIFEST_VERSION}",
            manifest.version
        );
    }
    if manifest.position.is_empty() {
        bail!("`{file}` lists no `[[position]]`");
    }
    Ok(manifest)
}

/// The line (from 1) of each `[[position]]` of a manifest's text.
fn position_lines(text: &str) -> Vec<usize> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| l.trim() == "[[position]]")
        .map(|(k, _)| k + 1)
        .collect()
}

/// Two positions at the same heading, tilt and spin are a typo, not a campaign.
fn check_repeats(manifest: &Manifest, file: &str, line: &dyn Fn(usize) -> usize) -> Result<()> {
    let same = |a: &Entry, b: &Entry| {
        let turn = (a.heading_deg - b.heading_deg).rem_euclid(360.0);
        !(1e-6..=360.0 - 1e-6).contains(&turn)
            && a.pitch_deg == b.pitch_deg
            && a.roll_deg == b.roll_deg
            && a.rate_deg_s == b.rate_deg_s
    };
    for (k, a) in manifest.position.iter().enumerate() {
        if let Some(j) = manifest.position[..k].iter().position(|b| same(a, b)) {
            bail!(
                "{file} line {}: position {} repeats position {} (line {}): heading {}°, pitch \
                 {}°, roll {}°, {} °/s; a campaign's positions must differ",
                line(k),
                k + 1,
                j + 1,
                line(j),
                a.heading_deg,
                a.pitch_deg,
                a.roll_deg,
                a.rate_deg_s
            );
        }
    }
    Ok(())
}

/// A record must be of the instrument and position the manifest says: its sample rate, its
/// spin (rate and direction) and, within what any installation could explain, its heading.
fn check_record(
    manifest: &Manifest,
    entry: &Entry,
    solved: &northfinder_solve::Solved,
    at: &str,
    name: &str,
) -> Result<()> {
    let fs = 1.0 / solved.screened.interval;
    if !(fs.is_finite()
        && (fs - manifest.sample_rate_hz).abs() <= RATE_MISMATCH * manifest.sample_rate_hz)
    {
        bail!(
            "{at}: `{name}` is sampled at {fs:.3} Hz, the manifest says {} Hz: a record from \
             another instrument or logger setting",
            manifest.sample_rate_hz
        );
    }
    let rate = solved.solution.demodulation.mean_rate / DEG;
    let agrees = (rate - entry.rate_deg_s).abs() <= RATE_MISMATCH * entry.rate_deg_s.abs();
    if !agrees {
        bail!(
            "{at}: `{name}` spins at {rate:+.4} °/s, the manifest says {:+} °/s: a record of \
             another position (or the spin direction mistyped)",
            entry.rate_deg_s
        );
    }
    let s = &solved.solution;
    let told = entry.attitude().azimuth;
    let off = ((s.attitude.azimuth - told + std::f64::consts::PI)
        .rem_euclid(std::f64::consts::TAU)
        - std::f64::consts::PI)
        .abs();
    if manifest.headings == northfinder_sim::campaign::HeadingsSpec::Absolute
        && off > HEADING_MISMATCH_DEG * DEG + 5.0 * s.sigma.azimuth
    {
        bail!(
            "{at}: `{name}` points to {:.3}° (σ {:.3}°), the manifest says {}°: a record of \
             another heading, or a heading mistyped",
            s.attitude.azimuth / DEG,
            s.sigma.azimuth / DEG,
            entry.heading_deg
        );
    }
    Ok(())
}

/// The truth of a simulated campaign (its manifest's `truth` file), by parameter, in the
/// file's units; empty for a real campaign.
fn truth_of(
    manifest: &Manifest,
    dir: &Path,
    fits: &[(Method, Fit)],
    skew: f64,
) -> Vec<(&'static str, f64)> {
    let path = dir.join(&manifest.truth);
    let Ok(sc) = Scenario::read_path(&path) else {
        return Vec::new();
    };
    let one_rate = fits
        .first()
        .filter(|(_, f)| !f.spin_separated && f.rates.len() == 1)
        .map(|(_, f)| f.rates[0]);
    calibration::truth(&sc, one_rate, Some([skew, skew]))
        .into_iter()
        .map(|(name, v)| (name, v / calibration::unit(name).map_or(1.0, |u| u.1)))
        .collect()
}

fn progress(json: bool) -> Option<ProgressBar> {
    if json || !std::io::stderr().is_terminal() {
        return None;
    }
    let style = ProgressStyle::with_template("{bar:30} {pos}/{len} records [{elapsed_precise}]")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    Some(ProgressBar::new(0).with_style(style))
}

/// What `calibrate --json` prints (and the Python package's `calibrate` returns).
pub fn made_json(args: &Args, made: &Made) -> Value {
    let (fits, truth) = (&made.fits, &made.truth);
    let of = |name: &str| truth.iter().find(|t| t.0 == name).map(|t| t.1);
    json!({
        "manifest": args.manifest.display().to_string(),
        "calibration": args.output.display().to_string(),
        "methods": fits.iter().map(|(m, f)| json!({
            "method": m.name(),
            "parameters": f.estimates.iter().map(|e| {
                let (unit, size) = calibration::unit(e.name).unwrap_or(("", 1.0));
                json!({
                    "name": e.name,
                    "value": e.value / size,
                    "sigma": e.sigma / size,
                    "unit": unit,
                    "truth": of(e.name),
                })
            }).collect::<Vec<_>>(),
            "refused": f.refused.iter().map(|r| json!({"name": r.name, "why": r.why}))
                .collect::<Vec<_>>(),
            "chi2": f.chi2.0,
            "dof": f.chi2.1,
        })).collect::<Vec<_>>(),
    })
}

fn table(args: &Args, fits: &[(Method, Fit)], truth: &[(&str, f64)]) -> String {
    use std::fmt::Write;
    let of = |name: &str| truth.iter().find(|t| t.0 == name).map(|t| t.1);
    let mut s = format!(
        "northfinder calibrate: {} → {}\n",
        args.manifest.display(),
        args.output.display()
    );
    for (m, f) in fits {
        let _ = writeln!(
            s,
            "  {}: χ² {:.1} on {} degrees of freedom",
            m.name(),
            f.chi2.0,
            f.chi2.1
        );
        let _ = writeln!(
            s,
            "    {:<30} {:>14} {:>12} {:>14}  unit",
            "parameter", "estimate", "σ", "truth"
        );
        for e in &f.estimates {
            let (unit, size) = calibration::unit(e.name).unwrap_or(("", 1.0));
            let t = of(e.name).map_or("—".to_owned(), |t| format!("{t:.4}"));
            let _ = writeln!(
                s,
                "    {:<30} {:>14.4} {:>12.4} {:>14}  {unit}",
                e.name,
                e.value / size,
                e.sigma / size,
                t
            );
        }
        for r in &f.refused {
            let _ = writeln!(s, "    not determined: {}: {}", r.name, r.why);
        }
    }
    s
}
