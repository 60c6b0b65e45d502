//! Scenario files: an instrument, its site and its errors, in data-sheet units (TOML).
//!
//! A scenario is one file of tables — `[site]`, `[vehicle]`, `[platform]` (with an optional
//! `[platform.index]`), `[sampling]`, `[encoder]`, `[gyro]`, `[accelerometer]`, `[[base.motion]]`
//! terms (and random `[[base.sway]]` and `[[base.vibration]]`) and `[triad]` — read into
//! [`Scenario`]. Every key, with its unit, default, range and meaning, is a row of the one table
//! in [`keys`] (and of `scenarios/README.md`, generated from it). Unknown keys are rejected, and so is every value out of its range, with a message that
//! names the key ([`Scenario::check`]). Angles are degrees, rates °/s or °/h, accelerometer errors
//! µg (1 µg = 10⁻⁶ × 9.80665 m/s²).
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
//!
//! [sampling]
//! rate_hz = 100.0          # samples per second
//! duration_s = 72.0        # record length: rate_hz × duration_s samples
//!
//! [gyro]
//! constant_drift_deg_h = 0.01  # constant drift (default 0)
//! white_noise_deg_h = 0.05     # white random drift, 1σ per sample (default 0)
//!
//! [accelerometer]
//! constant_bias_ug = 100.0     # constant bias (default 0)
//! white_noise_ug = 20.0        # white noise, 1σ per sample (default 0)
//!
//! [[base.motion]]              # sway and vibration, one table a term
//! axis = "pitch"
//! amplitude_arcsec = 2.0
//! frequency_hz = 0.5
//!
//! [[base.sway]]                # narrowband random sway (a resonance driven by white noise)
//! axis = "roll"
//! rms_arcsec = 3.0
//! frequency_hz = 0.6           # natural frequency f0, at most rate_hz/2
//! damping = 0.05               # damping ratio ζ, (0, 1]
//!
//! [[base.vibration]]           # broadband random vibration (flat between the band edges)
//! axis = "yaw"
//! rms_arcsec = 0.5
//! low_hz = 10.0
//! high_hz = 30.0               # above low_hz, at most rate_hz/2
//! ```
//!
//! Every error model is off by default. A file's keys can be overridden before it is checked
//! ([`Scenario::read_path_with`]: `gyro.angle_random_walk_deg_rt_h=0.004`,
//! `base.motion.0.frequency_hz=0.7`).

mod check;
pub mod keys;
mod overrides;

use std::path::Path;

use northfinder_core::units::{DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_core::{sensor::MAGIC_SKEW, Attitude, Geometry, SensorAxis, Site};
use northfinder_solve::GyroOutput;
use serde::{Deserialize, Serialize};

pub use overrides::OverrideError;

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
    /// A calibration campaign: positions of the whole instrument ([`crate::campaign`]).
    #[serde(default, skip_serializing_if = "CampaignSpec::is_empty")]
    pub campaign: CampaignSpec,
    /// The calibration every record of the scenario is solved with (`--calibration FILE`):
    /// the solver's, not the instrument's, so never a key of the file. None by default.
    #[serde(skip)]
    pub calibration: Option<northfinder_solve::calibration::Calibration>,
    /// The lock-ins' window every record of the scenario is solved with (`--window`): None (the
    /// default) to keep, on every estimate, the one the record shows to be the better
    /// ([`northfinder_core::window`]); the solver's, not the instrument's, so never a key of the
    /// file.
    #[serde(skip)]
    pub window: Option<northfinder_core::window::Window>,
}

/// `[campaign]`: a calibration campaign, the whole instrument set on a turntable or an indexing
/// table at each of `[[campaign.position]]` in turn, its errors the same at every position and
/// its noise fresh in each ([`crate::campaign`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CampaignSpec {
    /// The positions, in the order they are taken.
    #[serde(default)]
    pub position: Vec<PositionSpec>,
}

impl CampaignSpec {
    /// Whether the campaign has no position.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }
}

/// `[[campaign.position]]`: one position of a campaign. Every key defaults to the scenario's own
/// value.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PositionSpec {
    /// The instrument's heading, degrees (the scenario's `vehicle.azimuth_deg`).
    pub heading_deg: Option<f64>,
    /// Its pitch, degrees (`vehicle.pitch_deg`).
    pub pitch_deg: Option<f64>,
    /// Its roll, degrees (`vehicle.roll_deg`).
    pub roll_deg: Option<f64>,
    /// The spin rate, °/s, negative for the other direction (`platform.rate_deg_s`).
    pub rate_deg_s: Option<f64>,
    /// The record's length, s (`sampling.duration_s`).
    pub duration_s: Option<f64>,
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

/// `[base]`: the vehicle's angular sway and vibration: sinusoidal `[[base.motion]]` terms,
/// narrowband random `[[base.sway]]` and broadband random `[[base.vibration]]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BaseSpec {
    /// Sinusoidal terms, each with its own axis, amplitude and frequency (phase random per trial).
    #[serde(default)]
    pub motion: Vec<MotionSpec>,
    /// Narrowband random sway: resonances driven by white noise.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sway: Vec<SwaySpec>,
    /// Broadband random vibration: flat spectra between band edges.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub vibration: Vec<VibrationSpec>,
}

/// `[[base.sway]]`: narrowband random sway, the angle of a second-order resonance driven by
/// white noise (PSD ∝ 1/((f0² − f²)² + (2ζ f0 f)²)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwaySpec {
    /// `yaw` (the azimuth), `pitch` or `roll`.
    pub axis: crate::instrument::base::Axis,
    /// RMS angle, arcsec (0…36 000).
    pub rms_arcsec: f64,
    /// The natural frequency f0, Hz, in (0, Nyquist].
    pub frequency_hz: f64,
    /// The damping ratio ζ, in (0, 1].
    pub damping: f64,
}

/// `[[base.vibration]]`: broadband random vibration, a flat angle PSD between `low_hz` and
/// `high_hz`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VibrationSpec {
    /// `yaw` (the azimuth), `pitch` or `roll`.
    pub axis: crate::instrument::base::Axis,
    /// RMS angle, arcsec (0…36 000).
    pub rms_arcsec: f64,
    /// The band's lower edge, Hz, above 0.
    pub low_hz: f64,
    /// The band's upper edge, Hz, above `low_hz` and at most the Nyquist frequency.
    pub high_hz: f64,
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

/// `gyro.output` in a file: [`GyroOutput`] as the words `"rate"` and `"increments"` (serde
/// through this module, so that the solving crate needs no serde).
mod output_word {
    use northfinder_solve::GyroOutput;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    /// The words, as serde derives them (and so its messages: ``unknown variant `x`, expected
    /// `rate` or `increments` ``).
    #[derive(Serialize, Deserialize)]
    #[serde(rename_all = "lowercase")]
    enum Word {
        Rate,
        Increments,
    }

    pub fn serialize<S: Serializer>(output: &GyroOutput, s: S) -> Result<S::Ok, S::Error> {
        match output {
            GyroOutput::Rate => Word::Rate,
            GyroOutput::Increment => Word::Increments,
        }
        .serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<GyroOutput, D::Error> {
        Ok(match Word::deserialize(d)? {
            Word::Rate => GyroOutput::Rate,
            Word::Increments => GyroOutput::Increment,
        })
    }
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
    /// How the gyro reports: a rate at each sample's instant (`"rate"`, the default) or the angle
    /// increment over the interval that ends there (`"increments"`, quantized to pulses).
    #[serde(default, with = "output_word")]
    pub output: GyroOutput,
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
            output: GyroOutput::Rate,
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
    #[error("scenario `{file}`: {}", .source.to_string().trim_end())]
    Parse {
        /// The file.
        file: String,
        /// The parser's refusal, which names the key (and, read straight from a file, the line).
        source: Box<toml::de::Error>,
    },
    /// An override (`--set`) cannot be applied.
    #[error("scenario `{file}`: override `{assignment}`: {source}")]
    Override {
        /// The file.
        file: String,
        /// The override, as given (`table.key=value`).
        assignment: String,
        /// Why.
        source: Box<OverrideError>,
    },
    /// A value is out of its range.
    #[error("scenario `{file}`: `{key}` = {value} is out of range: {rule}")]
    OutOfRange {
        /// The file.
        file: String,
        /// The key, as `table.key` (a list entry's as `base.motion.0.frequency_hz`).
        key: String,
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
        let parse = |source: toml::de::Error| ScenarioError::Parse {
            file: file.to_owned(),
            source: Box::new(source),
        };
        if overrides.is_empty() {
            // Straight from the text, so that messages carry the file's line and column.
            let scenario: Scenario = toml::from_str(text).map_err(parse)?;
            scenario.check(file)?;
            return Ok(scenario);
        }
        let mut table: toml::Table = toml::from_str(text).map_err(parse)?;
        for o in overrides {
            overrides::set(&mut table, o).map_err(|source| ScenarioError::Override {
                file: file.to_owned(),
                assignment: o.clone(),
                source: Box::new(source),
            })?;
        }
        let scenario: Scenario = toml::Value::Table(table).try_into().map_err(parse)?;
        scenario.check(file)?;
        Ok(scenario)
    }

    /// The scenario as TOML text.
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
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
