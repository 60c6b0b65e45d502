//! The calibration file: what `northfinder calibrate` writes and `--calibration FILE` reads.
//!
//! TOML, versioned ([`CALIBRATION_VERSION`]). Every parameter is a `[[method.parameter]]` with
//! its name, value, 1σ and unit; the model they belong to, and each one's sign, is
//! [`northfinder_solve::calibration`]'s. An example (values abridged):
//!
//! ```toml
//! version = 1
//! serial = "NF-0042"                # the instrument's serial number (yours to fill in)
//! date = "2026-12-15"               # when the campaign was taken
//! campaign = "campaign/manifest.toml"
//! gyro_skew_deg = 54.7356           # the nominal skews it was made against
//! accel_skew_deg = 54.7356
//! rates_deg_s = [5.0]               # the campaign's spin rates
//! spin_separated = false            # the gyro mean's spin terms hold at every rate
//!
//! [[method]]
//! name = "optimal"
//! refused = ["gyro.spin.inverse: one spin rate: …"]
//! covariance = [[…], …]             # of (g.re, g.im, c₊.re, c₊.im, c₋.re, c₋.im), ppm²
//!
//! [[method.parameter]]
//! name = "gyro.azimuth_offset"      # Δ: how much further round the platform (right-handed
//! value = 4.24                      # about the spin axis) the gyro's axis sits than the
//! sigma = 0.91                      # solver is told, its tilt out of the plane included
//! unit = "arcsec"
//! ```
//!
//! The parameters a correction is built from:
//!
//! | name | unit | meaning |
//! |---|---|---|
//! | `gyro.azimuth_offset` | arcsec | Δ = −arg g |
//! | `gyro.gain` | ppm | \|g\| − 1 |
//! | `gyro.once.forward.in_phase`, `….quadrature` | ppm | c₊, the once-per-revolution term per unit spin rate (ω > 0) |
//! | `gyro.once.reverse.in_phase`, `….quadrature` | ppm | c₋ (ω < 0) |
//! | `gyro.spin.linear` | ppm | ℓ = (1 + k)·cos β − cos β₀ |
//! | `gyro.spin.absolute` | ppm | a = (κ/2)·cos β |
//! | `gyro.spin.inverse` | (°/s)² | v = −Ω_L²/(2 cos β) |
//! | `accel.azimuth_offset` | arcsec | the accelerometer's Δ |
//! | `accel.gain` | ppm | \|g_a\| − 1 |
//! | `accel.mean_scale` | ppm | m |
//!
//! and those reported only: `gyro.drift` (°/h) and `accel.bias` (µg), the campaign's own turn-on
//! values; `gyro.skew_error` and `accel.skew_error` (arcsec), `gyro.scale_factor` and
//! `gyro.asymmetry` (ppm), `gyro.lock_in_squared` (Ω_L², (°/s)²), `accel.centripetal` (mm).

use northfinder_core::units::{ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_solve::calibration::fit::Fit;
use northfinder_solve::calibration::{Calibration, Correction, Phasor, Spin};
use northfinder_solve::Method;

/// The calibration format this toolkit writes and reads.
pub const CALIBRATION_VERSION: u32 = 1;

/// A calibration file.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationFile {
    /// The format's version ([`CALIBRATION_VERSION`]).
    pub version: u32,
    /// The instrument's serial number.
    #[serde(default)]
    pub serial: String,
    /// When the campaign was taken.
    #[serde(default)]
    pub date: String,
    /// The manifest of the campaign it was made from.
    pub campaign: String,
    /// The nominal gyro skew it was made against, degrees.
    pub gyro_skew_deg: f64,
    /// The nominal accelerometer skew it was made against, degrees.
    pub accel_skew_deg: f64,
    /// The campaign's spin rates (|ω|), °/s.
    pub rates_deg_s: Vec<f64>,
    /// Whether the gyro mean's spin terms hold at every rate.
    pub spin_separated: bool,
    /// Each method's calibration.
    pub method: Vec<MethodCalibration>,
}

/// One method's part of a [`CalibrationFile`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MethodCalibration {
    /// The method's name.
    pub name: String,
    /// What the campaign could not determine, each with why.
    #[serde(default)]
    pub refused: Vec<String>,
    /// The covariance of (g.re, g.im, c₊.re, c₊.im, c₋.re, c₋.im), ppm².
    pub covariance: Vec<Vec<f64>>,
    /// The parameters.
    pub parameter: Vec<Parameter>,
}

/// One estimated parameter.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Parameter {
    /// Its name (see the module docs).
    pub name: String,
    /// The estimate, in `unit`.
    pub value: f64,
    /// Its 1σ, in `unit`.
    pub sigma: f64,
    /// The unit.
    pub unit: String,
}

/// A parameter's unit and its size in SI.
pub fn unit(name: &str) -> Option<(&'static str, f64)> {
    Some(match name {
        "gyro.azimuth_offset" | "accel.azimuth_offset" | "gyro.skew_error" | "accel.skew_error" => {
            ("arcsec", ARCSEC)
        }
        "gyro.gain"
        | "gyro.once.forward.in_phase"
        | "gyro.once.forward.quadrature"
        | "gyro.once.reverse.in_phase"
        | "gyro.once.reverse.quadrature"
        | "gyro.spin.linear"
        | "gyro.spin.absolute"
        | "gyro.scale_factor"
        | "gyro.asymmetry"
        | "accel.gain"
        | "accel.mean_scale" => ("ppm", 1e-6),
        "gyro.spin.inverse" | "gyro.lock_in_squared" => ("(°/s)²", DEG * DEG),
        "gyro.drift" => ("°/h", DEG_PER_HOUR),
        "accel.bias" => ("µg", MICRO_G),
        "accel.centripetal" => ("mm", 1e-3),
        _ => return None,
    })
}

/// Why a calibration file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CalibrationError {
    /// It could not be read.
    #[error("cannot read the calibration `{file}`: {source}")]
    Io {
        /// The file.
        file: String,
        /// Why.
        source: std::io::Error,
    },
    /// It is not a calibration file.
    #[error("`{file}` is not a calibration file: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The TOML reader's message (with the line).
        message: String,
    },
    /// Another version.
    #[error(
        "`{file}` is a calibration of format version {version}; this toolkit reads version \
         {CALIBRATION_VERSION}"
    )]
    Version {
        /// The file.
        file: String,
        /// Its version.
        version: u32,
    },
    /// A value that cannot be.
    #[error("`{file}`: {what}")]
    Invalid {
        /// The file.
        file: String,
        /// What is wrong.
        what: String,
    },
}

impl CalibrationFile {
    /// The file of each method's fit, made against `skews` (rad).
    pub fn of(fits: &[(Method, Fit)], skews: [f64; 2], campaign: &str) -> Self {
        let rates = fits
            .first()
            .map(|(_, f)| f.rates.clone())
            .unwrap_or_default();
        Self {
            version: CALIBRATION_VERSION,
            serial: String::new(),
            date: String::new(),
            campaign: campaign.to_owned(),
            gyro_skew_deg: skews[0] / DEG,
            accel_skew_deg: skews[1] / DEG,
            rates_deg_s: rates.iter().map(|r| r / DEG).collect(),
            spin_separated: fits.iter().all(|(_, f)| f.spin_separated),
            method: fits
                .iter()
                .map(|(m, f)| MethodCalibration {
                    name: m.name().to_owned(),
                    refused: f
                        .refused
                        .iter()
                        .map(|r| format!("{}: {}", r.name, r.why))
                        .collect(),
                    covariance: f
                        .correction
                        .covariance
                        .iter()
                        .map(|row| row.iter().map(|x| x * 1e12).collect())
                        .collect(),
                    parameter: f
                        .estimates
                        .iter()
                        .map(|e| {
                            let (unit, size) = unit(e.name).unwrap_or(("", 1.0));
                            Parameter {
                                name: e.name.to_owned(),
                                value: e.value / size,
                                sigma: e.sigma / size,
                                unit: unit.to_owned(),
                            }
                        })
                        .collect(),
                })
                .collect(),
        }
    }

    /// Reads and checks a calibration file.
    pub fn read_path(path: &std::path::Path) -> Result<Self, CalibrationError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| CalibrationError::Io {
            file: file.clone(),
            source,
        })?;
        Self::parse(&text, &file)
    }

    /// Parses and checks a calibration file's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Self, CalibrationError> {
        // The version first, so that another version's keys are not the complaint.
        #[derive(serde::Deserialize)]
        struct Versioned {
            version: Option<u32>,
        }
        let versioned: Result<Versioned, _> = toml::from_str(text);
        if let Ok(Versioned {
            version: Some(version),
        }) = versioned
        {
            if version != CALIBRATION_VERSION {
                return Err(CalibrationError::Version {
                    file: file.to_owned(),
                    version,
                });
            }
        }
        let c: Self = toml::from_str(text).map_err(|e| CalibrationError::Parse {
            file: file.to_owned(),
            message: e.to_string().trim_end().to_owned(),
        })?;
        c.calibration(file)?;
        Ok(c)
    }

    /// The calibration the solver applies, checked; `file` names it in errors.
    pub fn calibration(&self, file: &str) -> Result<Calibration, CalibrationError> {
        let invalid = |what: String| CalibrationError::Invalid {
            file: file.to_owned(),
            what,
        };
        let skews = [self.gyro_skew_deg, self.accel_skew_deg];
        if skews
            .iter()
            .any(|s| !(s.is_finite() && *s > 0.0 && *s <= 90.0))
        {
            return Err(invalid(format!(
                "the nominal skews {:?}° are not in (0°, 90°]",
                skews
            )));
        }
        let mut c = Calibration::empty(skews.map(|s| s * DEG));
        c.spin_separated = self.spin_separated;
        if self.rates_deg_s.len() > c.rates.len()
            || self
                .rates_deg_s
                .iter()
                .any(|r| !(r.is_finite() && *r > 0.0))
        {
            return Err(invalid(format!(
                "rates_deg_s = {:?}: up to four rates above 0",
                self.rates_deg_s
            )));
        }
        for (slot, r) in c.rates.iter_mut().zip(&self.rates_deg_s) {
            *slot = r * DEG;
        }
        if self.method.is_empty() {
            return Err(invalid("it holds no `[[method]]`".into()));
        }
        for m in &self.method {
            let method = Method::from_name(&m.name)
                .ok_or_else(|| invalid(format!("method `{}` is not a method", m.name)))?;
            if c.correction(method).is_some() {
                return Err(invalid(format!("method `{}` appears twice", m.name)));
            }
            c.set(method, correction(m).map_err(invalid)?);
        }
        Ok(c)
    }
}

/// One method's correction from its parameters.
fn correction(m: &MethodCalibration) -> Result<Correction, String> {
    let mut values = std::collections::HashMap::new();
    for p in &m.parameter {
        let (unit, size) = unit(&p.name).ok_or_else(|| {
            format!(
                "method `{}`: parameter `{}` is not a calibration parameter",
                m.name, p.name
            )
        })?;
        if p.unit != unit {
            return Err(format!(
                "method `{}`: parameter `{}` is in `{}`; it must be in `{unit}`",
                m.name, p.name, p.unit
            ));
        }
        if !(p.value.is_finite() && p.sigma.is_finite() && p.sigma >= 0.0) {
            return Err(format!(
                "method `{}`: parameter `{}` has value {} and σ {}: both must be numbers, σ ≥ 0",
                m.name, p.name, p.value, p.sigma
            ));
        }
        if values.insert(p.name.as_str(), p.value * size).is_some() {
            return Err(format!(
                "method `{}`: parameter `{}` appears twice",
                m.name, p.name
            ));
        }
    }
    let get = |name: &str| values.get(name).copied();
    let gain = |offset: Option<f64>, gain: Option<f64>| {
        let (offset, gain) = (offset.unwrap_or(0.0), gain.unwrap_or(0.0));
        Phasor::new((1.0 + gain) * offset.cos(), -(1.0 + gain) * offset.sin())
    };
    let once = |dir: &str| {
        Phasor::new(
            get(&format!("gyro.once.{dir}.in_phase")).unwrap_or(0.0),
            get(&format!("gyro.once.{dir}.quadrature")).unwrap_or(0.0),
        )
    };
    if m.covariance.len() != 6 || m.covariance.iter().any(|r| r.len() != 6) {
        return Err(format!(
            "method `{}`: its covariance must be 6 rows of 6 (ppm²)",
            m.name
        ));
    }
    let mut covariance = [[0.0; 6]; 6];
    for (i, row) in m.covariance.iter().enumerate() {
        for (j, x) in row.iter().enumerate() {
            if !x.is_finite() {
                return Err(format!(
                    "method `{}`: covariance row {} column {} is {x}",
                    m.name,
                    i + 1,
                    j + 1
                ));
            }
            covariance[i][j] = x * 1e-12;
        }
    }
    Ok(Correction {
        gyro_gain: gain(get("gyro.azimuth_offset"), get("gyro.gain")),
        once: [once("forward"), once("reverse")],
        covariance,
        spin: Spin {
            linear: get("gyro.spin.linear").unwrap_or(0.0),
            absolute: get("gyro.spin.absolute").unwrap_or(0.0),
            inverse: get("gyro.spin.inverse").unwrap_or(0.0),
            separated: get("gyro.spin.inverse").is_some(),
        },
        accel_gain: gain(get("accel.azimuth_offset"), get("accel.gain")),
        accel_mean: get("accel.mean_scale").unwrap_or(0.0),
    })
}

/// The true value (SI) of each parameter of the model that a scenario's instrument has, by the
/// names of [`unit()`]: from its installed axes ([`crate::simulate::installed`]), scale factors,
/// lock-in and constant drift and bias. The once-per-revolution terms, which each method sees
/// its own way, and the centripetal term have none here.
///
/// A campaign at one rate r (`one_rate`, rad/s) measures what holds at r: the gain with the
/// lock-in's slope `1 + Ω_L²/(2 cos²β·r²)`, ℓ with `v/r²` and the drift with the even parts
/// `a·r + (ℓ − v/r²)·W_z` folded in (W_z at the scenario's own attitude).
///
/// The offsets, gains and ℓ are against the nominal axes the solver is told: the scenario's,
/// or the skews `told` (gyro, accelerometer, rad) a calibration was made against.
pub fn truth(
    sc: &crate::Scenario,
    one_rate: Option<f64>,
    told: Option<[f64; 2]>,
) -> Vec<(&'static str, f64)> {
    let sim = crate::simulate::Simulator::new(sc);
    let (axes, mut nominal) = (sim.true_axes(), sim.truth().geometry);
    if let Some([gyro, accel]) = told {
        (nominal.gyro.skew, nominal.accel.skew) = (gyro, accel);
    }
    let (k, kappa) = (
        sc.gyro.scale_factor_ppm * 1e-6,
        sc.gyro.scale_factor_asymmetry_ppm * 1e-6,
    );
    let lock_in = sc.gyro.lock_in_deg_s * DEG;
    let (b, b0) = (axes.gyro.skew, nominal.gyro.skew);
    let ka = sc.accelerometer.scale_factor_ppm * 1e-6;
    let (ba, ba0) = (axes.accel.skew, nominal.accel.skew);
    let (v, a) = (-lock_in * lock_in / (2.0 * b.cos()), kappa / 2.0 * b.cos());
    let w_z = northfinder_core::model::Inputs::at(&sim.truth().site, &sim.truth().attitude)
        .earth_rate
        .z;
    let linear = (1.0 + k) * b.cos() - b0.cos();
    let (slope, folded, even) = match one_rate {
        Some(r) => (
            1.0 - v / (b.cos() * r * r),
            v / (r * r),
            a * r + (linear - v / (r * r)) * w_z,
        ),
        None => (1.0, 0.0, 0.0),
    };
    vec![
        (
            "gyro.azimuth_offset",
            axes.gyro.azimuth_offset - nominal.gyro.azimuth_offset,
        ),
        ("gyro.gain", (1.0 + k) * b.sin() / b0.sin() * slope - 1.0),
        ("gyro.spin.linear", linear + folded),
        ("gyro.spin.absolute", a),
        ("gyro.spin.inverse", v),
        ("gyro.skew_error", b - b0),
        ("gyro.scale_factor", k),
        ("gyro.lock_in_squared", lock_in * lock_in),
        ("gyro.asymmetry", kappa),
        (
            "gyro.drift",
            sc.gyro.constant_drift_deg_h * DEG_PER_HOUR + even,
        ),
        (
            "accel.azimuth_offset",
            axes.accel.azimuth_offset - nominal.accel.azimuth_offset,
        ),
        ("accel.gain", (1.0 + ka) * ba.sin() / ba0.sin() - 1.0),
        ("accel.mean_scale", (1.0 + ka) * ba.cos() / ba0.cos() - 1.0),
        ("accel.skew_error", ba - ba0),
        ("accel.bias", sc.accelerometer.constant_bias_ug * MICRO_G),
    ]
}
