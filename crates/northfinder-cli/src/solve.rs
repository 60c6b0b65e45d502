//! `northfinder solve`.

use std::path::PathBuf;

use anyhow::{anyhow, Result};
use northfinder_core::sensor::MAGIC_SKEW;
use northfinder_core::units::{ARCMIN, ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_core::window::Window;
use northfinder_core::{Geometry, SensorAxis, Site};
use northfinder_solve::{Channels, GyroOutput, Method, Pairing, Setup, Solved};
use serde_json::json;

use crate::{emit, MethodArg};

/// The record and the solver's options, shared by the commands that solve a record (`solve`,
/// `plot`).
#[derive(clap::Args, Debug)]
pub struct SolverArgs {
    /// Record CSV: header with time_s, encoder_rad, gyro_rad_s or gyro_dtheta_rad, accel_m_s2
    /// (any order, extra columns ignored); encoder wrapped to [0, 2π) or unwrapped. The gyro
    /// column is either the rate at each row's instant (gyro_rad_s, rad/s) or the angle increment
    /// over the interval ending at the row's time (gyro_dtheta_rad, rad), which is solved as the
    /// mean rate over each interval at its midpoint. A spin-up at the start is found from the
    /// encoder and left out. `-` reads standard input.
    #[arg(value_name = "RECORD")]
    pub record: PathBuf,
    /// Geodetic latitude of the site, degrees, north positive (|φ| ≤ 89°).
    #[arg(long, allow_hyphen_values = true)]
    pub latitude_deg: f64,
    /// Height above the WGS84 ellipsoid, metres (sets the normal gravity).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    pub height_m: f64,
    /// Skew of both sensors' axes from the spin axis, degrees [default: arccos(1/√3) = 54.73561°].
    #[arg(long, allow_hyphen_values = true)]
    pub skew_deg: Option<f64>,
    /// Solution method.
    #[arg(long, value_enum, default_value_t = MethodArg::Optimal)]
    pub method: MethodArg,
    /// Estimate a linear drift of each sensor jointly with its mean and the once-per-revolution
    /// signal (sine and optimal methods): a drifting bias then does not leak into the heading,
    /// at the price of more noise over few revolutions (2.5× in one part's variance over one
    /// revolution, 1.2× over two).
    #[arg(long)]
    pub linear_drift: bool,
    /// Largest |pitch| and |roll| accepted, degrees; beyond it the solution is refused.
    #[arg(long, default_value_t = 30.0, allow_hyphen_values = true)]
    pub max_tilt_deg: f64,
    /// The lock-ins' window (sine and optimal methods): `auto` keeps, on every estimate, the one
    /// whose heading σ the record shows to be the smaller (the taper where a vehicle's sway or
    /// vibration leaks through the rectangular window, the rectangular one, at the Cramér–Rao
    /// bound, on a still base); `rectangular` and `tapered` force one. The paper's method is
    /// always rectangular.
    #[arg(long, value_enum, default_value_t = WindowArg::Auto)]
    pub window: WindowArg,
    /// Apply this calibration (`northfinder calibrate`'s file; see the README): the gyro's and
    /// accelerometer's offsets and gains and the platform's once-per-revolution terms come off
    /// before the heading is solved, the spin terms off the drift, and the heading's σ gains the
    /// calibration's own.
    #[arg(long, value_name = "FILE")]
    pub calibration: Option<PathBuf>,
}

/// A calibration file read and checked, with what the solver applies.
pub struct Calibrated {
    /// The file as given.
    pub path: String,
    /// Its contents.
    pub file: northfinder_sim::calibration::CalibrationFile,
    /// What the solver applies.
    pub calibration: northfinder_solve::calibration::Calibration,
}

/// Reads `--calibration FILE`, if given.
pub fn read_calibration(path: Option<&std::path::Path>) -> Result<Option<Calibrated>> {
    let Some(path) = path else {
        return Ok(None);
    };
    let name = path.display().to_string();
    let file = northfinder_sim::calibration::CalibrationFile::read_path(path)?;
    let calibration = file.calibration(&name)?;
    Ok(Some(Calibrated {
        path: name,
        file,
        calibration,
    }))
}

impl Calibrated {
    /// What `--json` says of it.
    pub fn to_json(calibrated: Option<&Self>) -> serde_json::Value {
        calibrated.map_or(serde_json::Value::Null, |c| {
            json!({
                "file": c.path,
                "serial": c.file.serial,
                "date": c.file.date,
                "campaign": c.file.campaign,
                "version": c.file.version,
            })
        })
    }
}

/// The lock-ins' window ([`northfinder_core::window`]).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowArg {
    /// The one the record shows to be the better.
    Auto,
    /// Every sample weighted alike.
    Rectangular,
    /// Both ends of the record tapered over a tenth of a revolution.
    Tapered,
}

impl WindowArg {
    /// The window it forces, None for `auto`.
    pub fn window(self) -> Option<Window> {
        match self {
            WindowArg::Auto => None,
            WindowArg::Rectangular => Some(Window::Rectangular),
            WindowArg::Tapered => Some(Window::Tapered),
        }
    }
}

impl SolverArgs {
    /// The record's name as errors and reports show it.
    pub fn file(&self) -> String {
        self.record.display().to_string()
    }

    /// The method and the setup these options ask for, checked.
    pub fn setup(&self) -> Result<(Method, Setup)> {
        self.prepare().map(|(method, setup, _)| (method, setup))
    }

    /// [`SolverArgs::setup`], with the calibration file read (once) for what reports say of it.
    pub fn prepare(&self) -> Result<(Method, Setup, Option<Calibrated>)> {
        let method = Method::from(self.method);
        let skew = self.skew_deg.map_or(MAGIC_SKEW, |s| s * DEG);
        let axis = SensorAxis::skewed(skew);
        let site = Site {
            latitude: self.latitude_deg * DEG,
            height: self.height_m,
        };
        if !(self.max_tilt_deg > 0.0 && self.max_tilt_deg < 90.0) {
            return Err(anyhow!(
                "--max-tilt-deg {} is out of range (0, 90)",
                self.max_tilt_deg
            ));
        }
        let mut setup = Setup::new(
            site,
            Geometry {
                gyro: axis,
                accel: axis,
            },
        )?;
        setup.max_tilt = self.max_tilt_deg * DEG;
        let calibrated = read_calibration(self.calibration.as_deref())?;
        setup.calibration = calibrated.as_ref().map(|c| c.calibration);
        setup.window = self.window.window();
        if self.linear_drift {
            if !method.fits_linear_drift() {
                return Err(anyhow!(
                    "--linear-drift needs the sine or optimal method (sine and cosine references)"
                ));
            }
            setup.linear_drift = true;
        }
        Ok((method, setup, calibrated))
    }
}

/// Solve a record: azimuth, pitch, roll and the sensors' constant drifts.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    solver: SolverArgs,
    /// For a triad record (columns gyro1…3, accel1…3): solve one gyro–accelerometer pairing
    /// `G,A` (1…3 each) instead of combining all three channels.
    #[arg(long, value_name = "G,A")]
    pair: Option<String>,
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Read the record as it grows (a file being written, or `-` for standard input) and print
    /// each whole revolution's estimate as it completes (a JSON object a line with `--json`),
    /// then the final answer.
    #[arg(long)]
    follow: bool,
    /// With `--follow`: stop when the file has not grown for this long, seconds.
    #[arg(long, default_value_t = 5.0, value_name = "S")]
    idle_s: f64,
}

pub fn run(args: Args) -> Result<()> {
    let file = args.solver.file();
    let (method, setup, calibrated) = args.solver.prepare()?;
    let pairing = pairing(args.pair.as_deref())?;
    let solved = if args.follow {
        if !(args.idle_s.is_finite() && (0.0..=MAX_IDLE_S).contains(&args.idle_s)) {
            return Err(anyhow!(
                "--idle-s {} must be within 0…{MAX_IDLE_S} s",
                args.idle_s
            ));
        }
        let idle = std::time::Duration::from_secs_f64(args.idle_s);
        crate::follow::follow(
            &args.solver.record,
            &setup,
            method,
            pairing,
            idle,
            args.json,
        )?
    } else {
        solve_file(&args.solver.record, &setup, method, pairing, args.json)?
    };
    warn(&solved);
    if args.json {
        let v = solution_json(
            &solved,
            method,
            pairing,
            (args.solver.latitude_deg, args.solver.height_m),
            calibrated.as_ref(),
        );
        // Following, one object a line, like the revolutions' before it.
        let json = if args.follow {
            serde_json::to_string(&v)?
        } else {
            serde_json::to_string_pretty(&v)?
        };
        emit(&format!("{json}\n"))
    } else {
        let mut text = table(&solved, method, pairing, &file);
        if let Some(c) = &calibrated {
            let serial = if c.file.serial.is_empty() {
                String::new()
            } else {
                format!(", serial {}", c.file.serial)
            };
            text += &format!("  calibration  {}{serial}\n", c.path);
        } else if Method::DYNAMIC.contains(&method) {
            text += &uncalibrated(&solved, &setup);
        }
        emit(&text)
    }
}

/// What an uncalibrated gyro drift holds besides the drift: the gyro reads `cos β·ω` of the
/// platform's spin, so a scale error ε of the gyro moves its drift by `ε·cos β·|ω|` and a skew
/// error δβ by `δβ·sin β·|ω|` (DESIGN §3's mean; the navigation-grade instrument's −3.2 °/h
/// uncalibrated is its −179 ppm of spin scale, README's calibration section). Said per ppm and
/// per arcsecond at the record's own spin, so that the line reads as what it is rather than as
/// the sensor's drift.
fn uncalibrated(solved: &Solved, setup: &Setup) -> String {
    let rate = solved.solution.demodulation.mean_rate.abs();
    let skew = setup.geometry.gyro.skew;
    let (per_ppm, per_arcsec) = (
        1e-6 * skew.cos() * rate / DEG_PER_HOUR,
        ARCSEC * skew.sin() * rate / DEG_PER_HOUR,
    );
    format!(
        "  uncalibrated drift + {per_ppm:.4} °/h a ppm of gyro scale error, {per_arcsec:.4} °/h \
         an arcsecond of skew error (`northfinder calibrate`)\n"
    )
}

/// The longest `--idle-s`: a day (a file not written for longer has ended).
const MAX_IDLE_S: f64 = 86_400.0;

/// Prints an answer's warnings on standard error, one a line.
pub fn warn(solved: &Solved) {
    for w in &solved.warnings {
        eprintln!("northfinder: warning: {w}");
    }
}

/// The pairing `--pair G,A` asks for (1-based on the command line).
pub fn pairing(text: Option<&str>) -> Result<Pairing> {
    let Some(text) = text else {
        return Ok(Pairing::All);
    };
    let parsed: Option<(usize, usize)> = text
        .split_once(',')
        .and_then(|(g, a)| Some((g.trim().parse().ok()?, a.trim().parse().ok()?)));
    match parsed {
        Some((g, a)) if (1..=3).contains(&g) && (1..=3).contains(&a) => Ok(Pairing::Pair {
            gyro: g - 1,
            accel: a - 1,
        }),
        _ => Err(anyhow!(
            "--pair `{text}`: expected G,A with G and A each 1, 2 or 3"
        )),
    }
}

/// What `solve --json` prints of a solved record (and the Python package's `solve` returns):
/// `site` is the latitude (°) and height (m) as given, `calibrated` the calibration applied.
pub fn solution_json(
    solved: &Solved,
    method: Method,
    pairing: Pairing,
    site: (f64, f64),
    calibrated: Option<&Calibrated>,
) -> serde_json::Value {
    let (s, total, gyro) = (&solved.solution, solved.rows, solved.layout.gyro);
    let d = &s.demodulation;
    let mut v = json!({
        "azimuth_deg": s.attitude.azimuth / DEG,
        "pitch_deg": s.attitude.pitch / DEG,
        "roll_deg": s.attitude.roll / DEG,
        "gyro_bias_deg_h": s.gyro_drift / DEG_PER_HOUR,
        "accel_bias_ug": s.accel_bias / MICRO_G,
        "revolutions": d.revolutions,
        "samples_used": d.samples_used,
        "samples_total": total,
        "method": method.name(),
        "mean_rate_deg_s": d.mean_rate / DEG,
        "earth_rate_ratio": s.earth_rate_ratio,
        "beside_ratio": northfinder_solve::checks::physics::beside_ratio(s),
        "turn_residual_arcsec": d.turn_residual.map(|r| r / ARCSEC),
        "window": match d.window {
            Window::Tapered => "tapered",
            _ => "rectangular",
        },
        "latitude_deg": site.0,
        "height_m": site.1,
        "gyro_column": gyro.column(),
        "first_sample": d.first_sample,
        "start_time_s": d.start_time,
        "azimuth_sigma_deg": s.sigma.azimuth / DEG,
        "pitch_sigma_deg": s.sigma.pitch / DEG,
        "roll_sigma_deg": s.sigma.roll / DEG,
        "warnings": solved.warnings.iter().map(|w| w.to_string()).collect::<Vec<_>>(),
        "gaps": {
            "count": solved.screened.gaps.count,
            "longest_s": solved.screened.gaps.longest.map_or(0.0, |(t, _)| t),
            "total_s": solved.screened.gaps.total,
        },
        "outliers": solved.screened.outliers.count,
        "sampling_interval_s": solved.screened.interval,
        "calibration": Calibrated::to_json(calibrated),
    });
    if solved.layout.channels == Channels::Triad {
        v["channels"] = json!(3);
        v["pair"] = match pairing {
            Pairing::Pair { gyro, accel } => json!([gyro + 1, accel + 1]),
            Pairing::All => serde_json::Value::Null,
        };
    }
    v
}

fn table(solved: &Solved, method: Method, pairing: Pairing, file: &str) -> String {
    let (s, total, gyro) = (&solved.solution, solved.rows, solved.layout.gyro);
    let d = &s.demodulation;
    let what = match (solved.layout.channels, pairing) {
        (Channels::Pair, _) => String::new(),
        (Channels::Triad, Pairing::Pair { gyro, accel }) => format!(
            " (triad, gyro {} with accelerometer {})",
            gyro + 1,
            accel + 1
        ),
        (Channels::Triad, Pairing::All) => " (triad, three channels combined)".to_owned(),
    };
    let a = &s.attitude;
    let plural = if d.revolutions == 1 { "" } else { "s" };
    // The azimuth as printed: rounded to the digits shown, and 360 shown as 0.
    let azimuth = (a.azimuth / DEG * 1e5).round() / 1e5 % 360.0;
    [
        format!("northfinder solve: {file}, {} method{what}", method.name()),
        format!(
            "  {total} samples, {} whole revolution{plural} used ({} samples from t = {:.3} s), \
             {} window",
            d.revolutions,
            d.samples_used,
            d.start_time,
            match d.window {
                Window::Tapered => "tapered",
                _ => "rectangular",
            }
        ),
        match gyro {
            GyroOutput::Rate => format!("  gyro column  {}: rates", gyro.column()),
            GyroOutput::Increment => format!(
                "  gyro column  {}: angle increments, as mean rates at mid-interval (one sample \
                 a row)",
                gyro.column()
            ),
        },
        format!(
            "  azimuth      {azimuth:>12.5} °    {}   ± {:.3}′ (1σ)",
            dms(azimuth),
            s.sigma.azimuth / ARCMIN
        ),
        format!(
            "  pitch        {:>12.5} °    {}",
            a.pitch / DEG,
            dms(a.pitch / DEG)
        ),
        format!(
            "  roll         {:>12.5} °    {}",
            a.roll / DEG,
            dms(a.roll / DEG)
        ),
        format!("  gyro drift   {:>12.5} °/h", s.gyro_drift / DEG_PER_HOUR),
        format!("  accel bias   {:>12.2} µg", s.accel_bias / MICRO_G),
        format!("  spin rate    {:>12.5} °/s (mean)", d.mean_rate / DEG),
        format!("  Earth rate   {:>12.4} × expected", s.earth_rate_ratio),
    ]
    .join("\n")
        + "\n"
}

/// Degrees as `±DDD° MM′ SS.S″` (an azimuth that rounds up to 360° shows as 0°).
fn dms(deg: f64) -> String {
    let sign = if deg < 0.0 { "-" } else { " " };
    let total = (deg.abs() * 36000.0).round() as i64 % (360 * 36000); // tenths of an arcsecond
    let (d, rest) = (total / 36000, total % 36000);
    format!(
        "{sign}{d:>3}° {:02}′ {:04.1}″",
        rest / 600,
        (rest % 600) as f64 / 10.0
    )
}

/// The record at `path` solved as [`northfinder_solve::solve_path`] solves it, a lock-in
/// method's file read through a progress bar of its bytes when stderr is a terminal (a record
/// of 10⁸ rows takes minutes). Standard input, and the band-pass and the static baseline (which
/// read a file whole, twice), go without one.
fn solve_file(
    path: &std::path::Path,
    setup: &Setup,
    method: Method,
    pairing: Pairing,
    json: bool,
) -> Result<Solved> {
    if !method.streams() || path.as_os_str() == "-" {
        return Ok(northfinder_solve::solve_path(path, setup, method, pairing)?);
    }
    let name = path.display().to_string();
    let file = std::fs::File::open(path).map_err(|source| {
        northfinder_solve::Error::from(northfinder_solve::record::RecordError::Io {
            file: name.clone(),
            source,
        })
    })?;
    let size = file.metadata().map_or(0, |m| m.len());
    let bar = crate::text::Progress::bytes(size, json);
    let reader =
        northfinder_solve::record::Reader::new(std::io::BufReader::new(bar.read(file)), &name);
    let solved = northfinder_solve::solve_stream(
        reader,
        setup,
        method,
        pairing,
        |_| Ok::<_, northfinder_solve::Error>(false),
        |_, _, _| Ok(()),
    );
    bar.finish();
    Ok(solved?)
}
