//! Scenario files: an instrument, its site and its errors, in data-sheet units (TOML).
//!
//! Every table and key, with its unit and default, is listed here and in `scenarios/README.md`.
//! Unknown keys are rejected, and so is every value out of its range, with a message that names
//! the key. Angles are degrees, rates °/s or °/h, accelerometer errors µg (1 µg = 10⁻⁶ × 9.80665
//! m/s²).
//!
//! ```toml
//! [site]
//! latitude_deg = 30.0      # geodetic latitude, north positive, within ±89°
//! height_m = 50.0          # height above the WGS84 ellipsoid (default 0)
//!
//! [vehicle]
//! azimuth_deg = 60.0       # true azimuth of the body's forward axis, [0, 360)
//! pitch_deg = 1.5          # nose up positive, within ±30°
//! roll_deg = -2.0          # right side down positive, within ±30°
//!
//! [platform]
//! rate_deg_s = 5.0         # spin rate, counter-clockwise seen from above positive, non-zero
//! start_deg = 0.0          # platform angle at the first sample (default 0)
//!
//! [sampling]
//! rate_hz = 100.0          # samples per second
//! duration_s = 72.0        # record length: rate_hz × duration_s samples
//!
//! [encoder]
//! wrapped = true           # report the angle wrapped to [0°, 360°) (default) or unwrapped
//!
//! [gyro]
//! skew_deg = 54.7356       # angle of the sensitive axis from the spin axis (default arccos(1/√3))
//! azimuth_offset_deg = 0.0 # azimuth of the axis on the platform, ccw from platform zero (default 0)
//! constant_drift_deg_h = 0.01  # constant drift (default 0)
//! white_noise_deg_h = 0.05     # white random drift, 1σ per sample (default 0)
//!
//! [accelerometer]
//! skew_deg = 54.7356
//! azimuth_offset_deg = 0.0
//! constant_bias_ug = 100.0     # constant bias (default 0)
//! white_noise_ug = 20.0        # white noise, 1σ per sample (default 0)
//! ```
//!
//! The error models (each off by default; ranges in `scenarios/README.md`, meanings on each field
//! below and on the module that simulates it):
//!
//! ```toml
//! [platform]
//! spin_up_s = 0.0                   # linear ramp from rest, s (platform)
//! ripple_1x = 0.0                   # rate ripple at the rotation frequency, relative (platform)
//! ripple_1x_phase_deg = 0.0
//! ripple_2x = 0.0                   # at twice the rotation frequency
//! ripple_2x_phase_deg = 0.0
//! ripple_random = 0.0               # random rate ripple, relative 1σ
//! ripple_bandwidth_hz = 1.0         # its bandwidth
//!
//! [sampling]
//! jitter_s = 0.0                    # sampling-instant jitter, 1σ (simulate)
//!
//! [encoder]
//! bits = 0                          # resolution (0: ideal) (encoder)
//! eccentricity_arcsec = 0.0         # once-per-revolution error
//! eccentricity_phase_deg = 0.0
//! noise_arcsec = 0.0                # random error, 1σ per reading
//!
//! [gyro]
//! angle_random_walk_deg_rt_h = 0.0  # ARW (process, drift)
//! bias_instability_deg_h = 0.0      # flicker floor of the Allan deviation
//! rate_random_walk_deg_h_rt_h = 0.0 # RRW
//! markov_sigma_deg_h = 0.0          # Gauss–Markov drift, 1σ
//! markov_tau_s = 100.0              # its correlation time
//! scale_factor_ppm = 0.0            # (rlg)
//! scale_factor_asymmetry_ppm = 0.0
//! skew_error_arcsec = 0.0           # installation errors (simulate::installed)
//! tilt_error_arcsec = 0.0
//! azimuth_offset_error_arcsec = 0.0
//! lock_in_deg_s = 0.0               # lock-in threshold, beat law outside (rlg)
//! output = "rate"                   # or "increments" (record column gyro_dtheta_rad)
//! pulse_arcsec = 0.0                # pulse weight of the increments
//! delay_s = 0.0                     # gyro channel delay behind the encoder
//!
//! [accelerometer]
//! velocity_random_walk_ug_rt_hz = 0.0  # VRW
//! bias_instability_ug = 0.0         # flicker floor
//! scale_factor_ppm = 0.0            # (pendulous)
//! lsb_ug = 0.0                      # quantization
//! skew_error_arcsec = 0.0           # installation errors
//! tilt_error_arcsec = 0.0
//! azimuth_offset_error_arcsec = 0.0
//! radius_mm = 0.0                   # proof mass off the spin axis: centripetal term
//!
//! [[base.motion]]                   # sway and vibration, one table a term (base)
//! axis = "pitch"                    # "yaw", "pitch" or "roll"
//! amplitude_arcsec = 2.0
//! frequency_hz = 0.5
//! ```

use std::path::Path;

use northfinder_core::solve::{MAX_HEIGHT, MIN_HEIGHT};
use northfinder_core::units::{DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_core::{sensor::MAGIC_SKEW, Attitude, Geometry, SensorAxis, Site};
use serde::{Deserialize, Serialize};

/// A whole scenario, as read from its TOML file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Where the instrument stands.
    pub site: SiteSpec,
    /// The vehicle's attitude (the truth the solution is compared with).
    pub vehicle: VehicleSpec,
    /// The spinning platform.
    pub platform: PlatformSpec,
    /// How the record is sampled.
    pub sampling: SamplingSpec,
    /// The encoder.
    #[serde(default)]
    pub encoder: EncoderSpec,
    /// The gyro and its errors.
    #[serde(default)]
    pub gyro: GyroSpec,
    /// The accelerometer and its errors.
    #[serde(default)]
    pub accelerometer: AccelSpec,
    /// The vehicle's sway and vibration.
    #[serde(default)]
    pub base: BaseSpec,
    /// The paper's full configuration: three gyros and three accelerometers.
    #[serde(default)]
    pub triad: TriadSpec,
}

/// `[triad]`: the paper's full configuration (its §2.2): three gyros and three accelerometers
/// along the axes of an orthogonal triad tilted so that each is `skew_deg` (arccos 1/√3 for an
/// orthogonal triad) from the spin axis, 120° apart round it: sensor k (1, 2, 3) at azimuth
/// offset `azimuth_offset_deg + 120°·(k − 1)`, each with the errors of its table and noise of its
/// own.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TriadSpec {
    /// Three of each sensor instead of one (default false).
    #[serde(default)]
    pub enabled: bool,
}

impl Scenario {
    /// The number of gyro–accelerometer channels: 3 with `[triad] enabled`, else 1.
    pub fn channels(&self) -> usize {
        if self.triad.enabled {
            3
        } else {
            1
        }
    }
}

/// `[base]`: the vehicle's angular sway and vibration, `[[base.motion]]` terms.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// Sinusoidal terms, each with its own axis, amplitude and frequency (phase random per trial).
    #[serde(default)]
    pub motion: Vec<MotionSpec>,
}

/// `[[base.motion]]`: one sinusoidal sway or vibration term.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MotionSpec {
    /// `yaw` (the azimuth), `pitch` or `roll`.
    pub axis: crate::instrument::base::Axis,
    /// Amplitude, arcsec (0…36 000).
    pub amplitude_arcsec: f64,
    /// Frequency, Hz (0…10 000].
    pub frequency_hz: f64,
}

/// `[site]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SiteSpec {
    /// Geodetic latitude, °, north positive, within ±89°.
    pub latitude_deg: f64,
    /// Height above the WGS84 ellipsoid, m, within −1000…20 000 (default 0).
    #[serde(default)]
    pub height_m: f64,
}

/// `[vehicle]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleSpec {
    /// True azimuth of body forward, °, in [0, 360).
    pub azimuth_deg: f64,
    /// Pitch, °, nose up positive, within ±30°.
    pub pitch_deg: f64,
    /// Roll, °, right side down positive, within ±30°.
    pub roll_deg: f64,
}

/// `[platform]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformSpec {
    /// Spin rate, °/s, counter-clockwise seen from above positive; non-zero, |rate| ≤ 360.
    pub rate_deg_s: f64,
    /// Platform angle at the first sample, ° (default 0).
    #[serde(default)]
    pub start_deg: f64,
    /// Spin-up: a linear ramp from rest to `rate_deg_s` over this time, s, at the start of the
    /// record (default 0: at speed from the first sample).
    #[serde(default)]
    pub spin_up_s: f64,
    /// Rate ripple at the rotation frequency, relative to the rate (default 0).
    #[serde(default)]
    pub ripple_1x: f64,
    /// Its phase, ° (default 0): `δα̇ = ω·a·sin(|ω|·t + phase)`.
    #[serde(default)]
    pub ripple_1x_phase_deg: f64,
    /// Rate ripple at twice the rotation frequency, relative (default 0).
    #[serde(default)]
    pub ripple_2x: f64,
    /// Its phase, ° (default 0).
    #[serde(default)]
    pub ripple_2x_phase_deg: f64,
    /// Random rate ripple, relative 1σ (default 0).
    #[serde(default)]
    pub ripple_random: f64,
    /// Its bandwidth: flat from 0 to this frequency, Hz (default 1).
    #[serde(default = "one")]
    pub ripple_bandwidth_hz: f64,
    /// `[platform.index]`: index and dwell instead of spinning (the static baselines); the sign
    /// of `rate_deg_s` then sets the direction of the moves (default: spin).
    #[serde(default)]
    pub index: Option<IndexSpec>,
}

/// `[platform.index]`: the platform stops at `positions` equally spaced angles from `start_deg`
/// (2: 0°/180°, 4: 0/90/180/270°, …), dwells at each, and moves on to the next by a smooth
/// (cosine-velocity) move, round and round for the whole record.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IndexSpec {
    /// Number of positions in a turn, 2…360.
    pub positions: u32,
    /// Time at rest at each position, s (> 0).
    pub dwell_s: f64,
    /// Time of each move, s (> 0).
    pub move_s: f64,
    /// Settling: after each move the platform rings, `δα = a·e^(−t/τ)·sin(2π f t)`, with this
    /// amplitude, arcsec (default 0: it stops dead).
    #[serde(default)]
    pub ringing_arcsec: f64,
    /// The ringing's decay time constant τ, s (default 0.1).
    #[serde(default = "tenth")]
    pub ringing_tau_s: f64,
    /// The ringing's frequency f, Hz (default 5).
    #[serde(default = "five")]
    pub ringing_hz: f64,
}

fn tenth() -> f64 {
    0.1
}

fn five() -> f64 {
    5.0
}

/// `[sampling]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SamplingSpec {
    /// Sample rate, Hz, in (0, 100 000].
    pub rate_hz: f64,
    /// Record length, s; the record holds round(rate_hz × duration_s) samples (at most 10⁸).
    pub duration_s: f64,
    /// Sample-time jitter, s, 1σ: every channel is sampled at `k/rate_hz + j_k`, the row's time
    /// stays the nominal `k/rate_hz` (default 0).
    #[serde(default)]
    pub jitter_s: f64,
}

/// `[encoder]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EncoderSpec {
    /// Report the angle wrapped to [0, 2π) (default true) or as an unwrapped count.
    #[serde(default = "yes")]
    pub wrapped: bool,
    /// Resolution, bits per revolution, 0 (ideal, the default) or 8…32.
    #[serde(default)]
    pub bits: u32,
    /// Once-per-revolution eccentricity error, arcsec amplitude (default 0).
    #[serde(default)]
    pub eccentricity_arcsec: f64,
    /// Its phase, ° (default 0): error `e·sin(α + phase)`.
    #[serde(default)]
    pub eccentricity_phase_deg: f64,
    /// Random error, arcsec, 1σ per reading (default 0).
    #[serde(default)]
    pub noise_arcsec: f64,
}

impl Default for EncoderSpec {
    fn default() -> Self {
        Self {
            wrapped: true,
            bits: 0,
            eccentricity_arcsec: 0.0,
            eccentricity_phase_deg: 0.0,
            noise_arcsec: 0.0,
        }
    }
}

fn yes() -> bool {
    true
}

fn one() -> f64 {
    1.0
}

/// How the gyro reports: a rate at each sample's instant, or the angle increment over the
/// interval that ends there.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GyroOutputSpec {
    /// `gyro_rad_s`: the rate at the sample's instant.
    #[default]
    Rate,
    /// `gyro_dtheta_rad`: the angle increment, quantized to pulses.
    Increments,
}

fn magic_skew_deg() -> f64 {
    MAGIC_SKEW / DEG
}

/// `[gyro]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GyroSpec {
    /// Skew of the sensitive axis from the spin axis, °, in (0, 90] (default arccos(1/√3)).
    #[serde(default = "magic_skew_deg")]
    pub skew_deg: f64,
    /// Azimuth of the axis on the platform, °, counter-clockwise from platform zero (default 0).
    #[serde(default)]
    pub azimuth_offset_deg: f64,
    /// Constant drift, °/h (default 0).
    #[serde(default)]
    pub constant_drift_deg_h: f64,
    /// White random drift, °/h, 1σ per sample (default 0).
    #[serde(default)]
    pub white_noise_deg_h: f64,
    /// Angle random walk, °/√h (default 0): white rate noise whose Allan deviation is N/√τ.
    #[serde(default)]
    pub angle_random_walk_deg_rt_h: f64,
    /// Bias instability, °/h: the flicker floor of the Allan deviation (default 0).
    #[serde(default)]
    pub bias_instability_deg_h: f64,
    /// Rate random walk, °/h/√h (default 0): Allan deviation K·√(τ/3).
    #[serde(default)]
    pub rate_random_walk_deg_h_rt_h: f64,
    /// First-order Gauss–Markov drift, °/h, 1σ (default 0).
    #[serde(default)]
    pub markov_sigma_deg_h: f64,
    /// Its correlation time, s (default 100).
    #[serde(default = "hundred")]
    pub markov_tau_s: f64,
    /// Scale-factor error, ppm (default 0).
    #[serde(default)]
    pub scale_factor_ppm: f64,
    /// Scale-factor asymmetry, ppm (default 0): the scale factor is `sf ± asymmetry/2` for
    /// positive and negative input rates.
    #[serde(default)]
    pub scale_factor_asymmetry_ppm: f64,
    /// Skew error: the true skew is `skew_deg` plus this, arcsec (default 0).
    #[serde(default)]
    pub skew_error_arcsec: f64,
    /// Tilt of the sensitive axis out of its plane (towards increasing platform angle), arcsec
    /// (default 0).
    #[serde(default)]
    pub tilt_error_arcsec: f64,
    /// Azimuth-offset error: the true offset is `azimuth_offset_deg` plus this, arcsec (default 0).
    #[serde(default)]
    pub azimuth_offset_error_arcsec: f64,
    /// Lock-in threshold Ω_L, °/s (default 0): output 0 for |ω| < Ω_L, else sign(ω)·√(ω² − Ω_L²).
    #[serde(default)]
    pub lock_in_deg_s: f64,
    /// `rate` (default) or `increments`.
    #[serde(default)]
    pub output: GyroOutputSpec,
    /// Pulse weight of the increments, arcsec per pulse (default 0: no quantization).
    #[serde(default)]
    pub pulse_arcsec: f64,
    /// Delay of the gyro channel behind the encoder, s, 0 up to one sample interval (default 0).
    #[serde(default)]
    pub delay_s: f64,
}

fn hundred() -> f64 {
    100.0
}

impl Default for GyroSpec {
    fn default() -> Self {
        Self {
            skew_deg: magic_skew_deg(),
            azimuth_offset_deg: 0.0,
            constant_drift_deg_h: 0.0,
            white_noise_deg_h: 0.0,
            angle_random_walk_deg_rt_h: 0.0,
            bias_instability_deg_h: 0.0,
            rate_random_walk_deg_h_rt_h: 0.0,
            markov_sigma_deg_h: 0.0,
            markov_tau_s: hundred(),
            scale_factor_ppm: 0.0,
            scale_factor_asymmetry_ppm: 0.0,
            skew_error_arcsec: 0.0,
            tilt_error_arcsec: 0.0,
            azimuth_offset_error_arcsec: 0.0,
            lock_in_deg_s: 0.0,
            output: GyroOutputSpec::Rate,
            pulse_arcsec: 0.0,
            delay_s: 0.0,
        }
    }
}

/// `[accelerometer]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AccelSpec {
    /// Skew of the sensitive axis from the spin axis, °, in (0, 90] (default arccos(1/√3)).
    #[serde(default = "magic_skew_deg")]
    pub skew_deg: f64,
    /// Azimuth of the axis on the platform, °, counter-clockwise from platform zero (default 0).
    #[serde(default)]
    pub azimuth_offset_deg: f64,
    /// Constant bias, µg (default 0).
    #[serde(default)]
    pub constant_bias_ug: f64,
    /// White noise, µg, 1σ per sample (default 0).
    #[serde(default)]
    pub white_noise_ug: f64,
    /// Velocity random walk, µg/√Hz (default 0): white noise whose Allan deviation is N/√τ.
    #[serde(default)]
    pub velocity_random_walk_ug_rt_hz: f64,
    /// Bias instability, µg: the flicker floor of the Allan deviation (default 0).
    #[serde(default)]
    pub bias_instability_ug: f64,
    /// Scale-factor error, ppm (default 0).
    #[serde(default)]
    pub scale_factor_ppm: f64,
    /// Quantization, µg per least significant bit (default 0: none).
    #[serde(default)]
    pub lsb_ug: f64,
    /// Skew error, arcsec (default 0).
    #[serde(default)]
    pub skew_error_arcsec: f64,
    /// Tilt out of the axis' plane, arcsec (default 0).
    #[serde(default)]
    pub tilt_error_arcsec: f64,
    /// Azimuth-offset error, arcsec (default 0).
    #[serde(default)]
    pub azimuth_offset_error_arcsec: f64,
    /// Distance of the proof mass from the rotation axis, mm, along the axis' own horizontal
    /// direction (default 0): adds the centripetal `−α̇²·r·sin β`.
    #[serde(default)]
    pub radius_mm: f64,
}

impl Default for AccelSpec {
    fn default() -> Self {
        Self {
            skew_deg: magic_skew_deg(),
            azimuth_offset_deg: 0.0,
            constant_bias_ug: 0.0,
            white_noise_ug: 0.0,
            velocity_random_walk_ug_rt_hz: 0.0,
            bias_instability_ug: 0.0,
            scale_factor_ppm: 0.0,
            lsb_ug: 0.0,
            skew_error_arcsec: 0.0,
            tilt_error_arcsec: 0.0,
            azimuth_offset_error_arcsec: 0.0,
            radius_mm: 0.0,
        }
    }
}

/// Why a scenario was refused.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ScenarioError {
    /// The file could not be read.
    #[error("cannot read scenario `{file}`: {source}")]
    Io {
        /// The file.
        file: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not valid TOML for a scenario (syntax, unknown key, missing key, wrong type).
    #[error("scenario `{file}`: {message}")]
    Parse {
        /// The file.
        file: String,
        /// The parser's message, which names the key and the line.
        message: String,
    },
    /// A value is out of its range.
    #[error("scenario `{file}`: `{key}` = {value} is out of range: {rule}")]
    OutOfRange {
        /// The file.
        file: String,
        /// The key, as `table.key`.
        key: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
}

/// The truth a simulated record is made from, in SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Truth {
    /// Site.
    pub site: Site,
    /// Vehicle attitude.
    pub attitude: Attitude,
    /// Sensor geometry.
    pub geometry: Geometry,
    /// Gyro constant drift, rad/s.
    pub gyro_drift: f64,
    /// Accelerometer constant bias, m/s².
    pub accel_bias: f64,
}

/// The most samples a scenario may ask for.
pub const MAX_SAMPLES: f64 = 1e8;

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn read_path(path: &Path) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_toml(&text, &file)
    }

    /// Parses and checks a scenario from TOML text; `file` names it in messages.
    pub fn from_toml(text: &str, file: &str) -> Result<Self, ScenarioError> {
        Self::from_toml_with(text, file, &[])
    }

    /// Reads a scenario file with some keys overridden: each override is `table.key=value`, the
    /// value in TOML syntax (`gyro.angle_random_walk_deg_rt_h=0.004`, `gyro.output="rate"`). An
    /// override may add a key the file leaves at its default; the result is checked like a file.
    pub fn read_path_with(path: &Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Io {
            file: file.clone(),
            source,
        })?;
        Self::from_toml_with(&text, &file, overrides)
    }

    /// [`Scenario::from_toml`] with overrides (see [`Scenario::read_path_with`]).
    pub fn from_toml_with(
        text: &str,
        file: &str,
        overrides: &[String],
    ) -> Result<Self, ScenarioError> {
        let parse = |message: String| ScenarioError::Parse {
            file: file.to_owned(),
            message: message.trim_end().to_owned(),
        };
        if overrides.is_empty() {
            // Straight from the text, so that messages carry the file's line and column.
            let scenario: Scenario = toml::from_str(text).map_err(|e| parse(e.to_string()))?;
            scenario.check(file)?;
            return Ok(scenario);
        }
        let mut table: toml::Table = toml::from_str(text).map_err(|e| parse(e.to_string()))?;
        for o in overrides {
            set(&mut table, o).map_err(|m| parse(format!("override `{o}`: {m}")))?;
        }
        let scenario: Scenario = toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| parse(e.to_string()))?;
        scenario.check(file)?;
        Ok(scenario)
    }

    /// The scenario as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }

    /// Checks every value's range; `file` names the scenario in messages.
    pub fn check(&self, file: &str) -> Result<(), ScenarioError> {
        let rules = Rules { file };
        let fail = |key, value, rule| rules.fail(key, value, rule);
        let within = |key, value, lo, hi, rule| rules.within(key, value, lo, hi, rule);
        within(
            "site.latitude_deg",
            self.site.latitude_deg,
            -89.0,
            89.0,
            "north finding needs |latitude| ≤ 89°",
        )?;
        within(
            "site.height_m",
            self.site.height_m,
            MIN_HEIGHT,
            MAX_HEIGHT,
            "height must be within −1000…20000 m",
        )?;
        let az = self.vehicle.azimuth_deg;
        if !(az.is_finite() && (0.0..360.0).contains(&az)) {
            return Err(fail(
                "vehicle.azimuth_deg",
                az,
                "azimuth must be in [0, 360)",
            ));
        }
        within(
            "vehicle.pitch_deg",
            self.vehicle.pitch_deg,
            -30.0,
            30.0,
            "pitch must be within ±30°",
        )?;
        within(
            "vehicle.roll_deg",
            self.vehicle.roll_deg,
            -30.0,
            30.0,
            "roll must be within ±30°",
        )?;
        let rate = self.platform.rate_deg_s;
        if !(rate.is_finite() && rate != 0.0 && rate.abs() <= 360.0) {
            return Err(fail(
                "platform.rate_deg_s",
                rate,
                "the platform must spin: 0 < |rate| ≤ 360 °/s",
            ));
        }
        within(
            "platform.start_deg",
            self.platform.start_deg,
            -1e6,
            1e6,
            "start angle must be a finite angle",
        )?;
        within(
            "sampling.rate_hz",
            self.sampling.rate_hz,
            f64::MIN_POSITIVE,
            1e5,
            "sample rate must be in (0, 100000] Hz",
        )?;
        if rate.abs() / self.sampling.rate_hz > 45.0 {
            return Err(fail(
                "sampling.rate_hz",
                self.sampling.rate_hz,
                "the platform may turn at most 45° between samples",
            ));
        }
        within(
            "sampling.duration_s",
            self.sampling.duration_s,
            f64::MIN_POSITIVE,
            MAX_SAMPLES / self.sampling.rate_hz,
            "duration must be positive and the record at most 10⁸ samples",
        )?;
        for (key, skew) in [
            ("gyro.skew_deg", self.gyro.skew_deg),
            ("accelerometer.skew_deg", self.accelerometer.skew_deg),
        ] {
            if !(skew.is_finite() && skew > 0.0 && skew <= 90.0) {
                return Err(fail(key, skew, "skew must be in (0°, 90°]"));
            }
        }
        for (key, value) in [
            ("gyro.azimuth_offset_deg", self.gyro.azimuth_offset_deg),
            (
                "accelerometer.azimuth_offset_deg",
                self.accelerometer.azimuth_offset_deg,
            ),
            ("gyro.constant_drift_deg_h", self.gyro.constant_drift_deg_h),
            (
                "accelerometer.constant_bias_ug",
                self.accelerometer.constant_bias_ug,
            ),
        ] {
            within(key, value, -1e6, 1e6, "must be a finite number")?;
        }
        for (key, value) in [
            ("gyro.white_noise_deg_h", self.gyro.white_noise_deg_h),
            (
                "accelerometer.white_noise_ug",
                self.accelerometer.white_noise_ug,
            ),
        ] {
            within(key, value, 0.0, 1e6, "noise must be zero or positive")?;
        }
        self.check_errors(file)
    }

    /// Checks the error models' keys (issue 3's): see `scenarios/README.md` for each range.
    fn check_errors(&self, file: &str) -> Result<(), ScenarioError> {
        let rules = Rules { file };
        let fail = |key, value, rule| rules.fail(key, value, rule);
        let within = |key, value, lo, hi, rule| rules.within(key, value, lo, hi, rule);
        let (p, g, a, e) = (
            &self.platform,
            &self.gyro,
            &self.accelerometer,
            &self.encoder,
        );
        let interval = 1.0 / self.sampling.rate_hz;
        if !(p.spin_up_s.is_finite()
            && p.spin_up_s >= 0.0
            && p.spin_up_s < self.sampling.duration_s)
        {
            return Err(fail(
                "platform.spin_up_s",
                p.spin_up_s,
                "the spin-up must be zero or positive and shorter than the record",
            ));
        }
        for (key, value) in [
            ("platform.ripple_1x", p.ripple_1x),
            ("platform.ripple_2x", p.ripple_2x),
            ("platform.ripple_random", p.ripple_random),
        ] {
            within(key, value, 0.0, 0.1, "relative ripple must be within 0…0.1")?;
        }
        for (key, value) in [
            ("platform.ripple_1x_phase_deg", p.ripple_1x_phase_deg),
            ("platform.ripple_2x_phase_deg", p.ripple_2x_phase_deg),
            ("encoder.eccentricity_phase_deg", e.eccentricity_phase_deg),
        ] {
            within(key, value, -1e6, 1e6, "a phase must be a finite angle")?;
        }
        if let Some(index) = &p.index {
            if !(2..=360).contains(&index.positions) {
                return Err(fail(
                    "platform.index.positions",
                    f64::from(index.positions),
                    "an index table needs 2…360 positions",
                ));
            }
            within(
                "platform.index.dwell_s",
                index.dwell_s,
                f64::MIN_POSITIVE,
                1e6,
                "dwell must be positive",
            )?;
            within(
                "platform.index.move_s",
                index.move_s,
                f64::MIN_POSITIVE,
                1e6,
                "move time must be positive",
            )?;
            within(
                "platform.index.ringing_arcsec",
                index.ringing_arcsec,
                0.0,
                3600.0,
                "ringing must be within 0…3600″",
            )?;
            within(
                "platform.index.ringing_tau_s",
                index.ringing_tau_s,
                f64::MIN_POSITIVE,
                1e3,
                "ringing time constant must be positive",
            )?;
            within(
                "platform.index.ringing_hz",
                index.ringing_hz,
                f64::MIN_POSITIVE,
                1e3,
                "ringing frequency must be positive",
            )?;
        }
        within(
            "platform.ripple_bandwidth_hz",
            p.ripple_bandwidth_hz,
            f64::MIN_POSITIVE,
            1e4,
            "bandwidth must be in (0, 10000] Hz",
        )?;
        within(
            "sampling.jitter_s",
            self.sampling.jitter_s,
            0.0,
            0.1 * interval,
            "jitter must be within 0…0.1 of the sample interval",
        )?;
        if e.bits != 0 && !(8..=32).contains(&e.bits) {
            return Err(fail(
                "encoder.bits",
                f64::from(e.bits),
                "resolution must be 0 (ideal) or 8…32 bits",
            ));
        }
        for (key, value) in [
            ("encoder.eccentricity_arcsec", e.eccentricity_arcsec),
            ("encoder.noise_arcsec", e.noise_arcsec),
        ] {
            within(key, value, 0.0, 3600.0, "must be within 0…3600″")?;
        }
        for (key, value) in [
            (
                "gyro.angle_random_walk_deg_rt_h",
                g.angle_random_walk_deg_rt_h,
            ),
            ("gyro.bias_instability_deg_h", g.bias_instability_deg_h),
            (
                "gyro.rate_random_walk_deg_h_rt_h",
                g.rate_random_walk_deg_h_rt_h,
            ),
            ("gyro.markov_sigma_deg_h", g.markov_sigma_deg_h),
            (
                "accelerometer.velocity_random_walk_ug_rt_hz",
                a.velocity_random_walk_ug_rt_hz,
            ),
            ("accelerometer.bias_instability_ug", a.bias_instability_ug),
        ] {
            within(key, value, 0.0, 1e6, "noise must be zero or positive")?;
        }
        within(
            "gyro.markov_tau_s",
            g.markov_tau_s,
            f64::MIN_POSITIVE,
            1e7,
            "correlation time must be in (0, 10⁷] s",
        )?;
        for (key, value) in [
            ("gyro.scale_factor_ppm", g.scale_factor_ppm),
            (
                "gyro.scale_factor_asymmetry_ppm",
                g.scale_factor_asymmetry_ppm,
            ),
            ("accelerometer.scale_factor_ppm", a.scale_factor_ppm),
        ] {
            within(
                key,
                value,
                -1e5,
                1e5,
                "scale-factor error must be within ±10⁵ ppm",
            )?;
        }
        for (key, value) in [
            ("gyro.skew_error_arcsec", g.skew_error_arcsec),
            ("gyro.tilt_error_arcsec", g.tilt_error_arcsec),
            ("accelerometer.skew_error_arcsec", a.skew_error_arcsec),
            ("accelerometer.tilt_error_arcsec", a.tilt_error_arcsec),
            (
                "gyro.azimuth_offset_error_arcsec",
                g.azimuth_offset_error_arcsec,
            ),
            (
                "accelerometer.azimuth_offset_error_arcsec",
                a.azimuth_offset_error_arcsec,
            ),
        ] {
            within(
                key,
                value,
                -36_000.0,
                36_000.0,
                "installation errors must be within ±10°",
            )?;
        }
        for (key, skew) in [
            (
                "gyro.skew_error_arcsec",
                g.skew_deg + g.skew_error_arcsec / 3600.0,
            ),
            (
                "accelerometer.skew_error_arcsec",
                self.accelerometer.skew_deg + a.skew_error_arcsec / 3600.0,
            ),
        ] {
            if !(skew > 0.0 && skew <= 90.0) {
                return Err(fail(key, skew, "the true skew must stay in (0°, 90°]"));
            }
        }
        within(
            "gyro.lock_in_deg_s",
            g.lock_in_deg_s,
            0.0,
            10.0,
            "lock-in must be within 0…10 °/s",
        )?;
        within(
            "gyro.pulse_arcsec",
            g.pulse_arcsec,
            0.0,
            3600.0,
            "pulse weight must be within 0…3600″",
        )?;
        if g.pulse_arcsec > 0.0 && g.output != GyroOutputSpec::Increments {
            return Err(fail(
                "gyro.pulse_arcsec",
                g.pulse_arcsec,
                "pulses need `output = \"increments\"`",
            ));
        }
        within(
            "gyro.delay_s",
            g.delay_s,
            0.0,
            interval,
            "delay must be within 0…one sample interval",
        )?;
        within(
            "accelerometer.lsb_ug",
            a.lsb_ug,
            0.0,
            1e4,
            "LSB must be within 0…10⁴ µg",
        )?;
        within(
            "accelerometer.radius_mm",
            a.radius_mm,
            0.0,
            1000.0,
            "radius must be within 0…1000 mm",
        )?;
        for m in &self.base.motion {
            within(
                "base.motion.amplitude_arcsec",
                m.amplitude_arcsec,
                0.0,
                36_000.0,
                "amplitude must be within 0…36000″",
            )?;
            within(
                "base.motion.frequency_hz",
                m.frequency_hz,
                f64::MIN_POSITIVE,
                1e4,
                "frequency must be in (0, 10000] Hz",
            )?;
        }
        Ok(())
    }

    /// The number of samples: round(rate × duration).
    pub fn samples(&self) -> usize {
        (self.sampling.rate_hz * self.sampling.duration_s).round() as usize
    }

    /// The site in SI.
    pub fn site(&self) -> Site {
        Site {
            latitude: self.site.latitude_deg * DEG,
            height: self.site.height_m,
        }
    }

    /// The sensors' geometry in SI.
    pub fn geometry(&self) -> Geometry {
        Geometry {
            gyro: SensorAxis {
                skew: self.gyro.skew_deg * DEG,
                azimuth_offset: self.gyro.azimuth_offset_deg * DEG,
            },
            accel: SensorAxis {
                skew: self.accelerometer.skew_deg * DEG,
                azimuth_offset: self.accelerometer.azimuth_offset_deg * DEG,
            },
        }
    }

    /// The truth in SI.
    pub fn truth(&self) -> Truth {
        Truth {
            site: self.site(),
            attitude: Attitude {
                azimuth: self.vehicle.azimuth_deg * DEG,
                pitch: self.vehicle.pitch_deg * DEG,
                roll: self.vehicle.roll_deg * DEG,
            },
            geometry: self.geometry(),
            gyro_drift: self.gyro.constant_drift_deg_h * DEG_PER_HOUR,
            accel_bias: self.accelerometer.constant_bias_ug * MICRO_G,
        }
    }

    /// Whole revolutions in the record, counted as the solver counts them (each sample stands
    /// for one sample interval of angle).
    pub fn whole_revolutions(&self) -> u64 {
        let turned = self.samples() as f64 * self.platform.rate_deg_s.abs() / self.sampling.rate_hz;
        (turned / 360.0 + 1e-9).floor() as u64
    }
}

/// Applies one `table.key=value` override to a parsed scenario.
fn set(table: &mut toml::Table, assignment: &str) -> Result<(), String> {
    let (path, value) = assignment
        .split_once('=')
        .ok_or("expected `table.key=value`")?;
    let value: toml::Value = toml::from_str::<toml::Table>(&format!("v = {}", value.trim()))
        .map_err(|_| format!("`{}` is not a TOML value (quote strings)", value.trim()))?
        .remove("v")
        .ok_or("no value")?;
    let keys: Vec<&str> = path.trim().split('.').collect();
    let (last, tables) = keys.split_last().ok_or("empty key")?;
    let mut at = table;
    for key in tables {
        let entry = at
            .entry((*key).to_owned())
            .or_insert_with(|| toml::Value::Table(toml::Table::new()));
        at = entry
            .as_table_mut()
            .ok_or_else(|| format!("`{key}` is not a table"))?;
    }
    at.insert((*last).to_owned(), value);
    Ok(())
}

/// The range rules' messages, for one file.
struct Rules<'a> {
    file: &'a str,
}

impl Rules<'_> {
    /// `key` = `value` breaks `rule`.
    fn fail(&self, key: &'static str, value: f64, rule: &'static str) -> ScenarioError {
        ScenarioError::OutOfRange {
            file: self.file.to_owned(),
            key,
            value,
            rule,
        }
    }

    /// `value` must be finite and within `lo..=hi`.
    fn within(
        &self,
        key: &'static str,
        value: f64,
        lo: f64,
        hi: f64,
        rule: &'static str,
    ) -> Result<(), ScenarioError> {
        if value.is_finite() && (lo..=hi).contains(&value) {
            Ok(())
        } else {
            Err(self.fail(key, value, rule))
        }
    }
}
