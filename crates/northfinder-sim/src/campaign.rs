//! A calibration campaign: the whole instrument set at known positions on a turntable or an
//! indexing table, one record at each.
//!
//! Each position of `[[campaign.position]]` sets the instrument's heading, pitch and roll, its
//! spin rate (negative: the other direction) and the record's length; every key it leaves out
//! keeps the scenario's own value. The instrument's errors (installation, scale factors, ripple,
//! eccentricity, lock-in, the constant drifts) are the scenario's, the same at every position.
//! The noise is fresh at each: position k (from 0) is trial k of the seed, so its random streams
//! are independent of every other position's.
//!
//! # What a campaign can observe
//!
//! A design note for `calibrate`, derived for a level instrument spinning steadily over whole
//! revolutions. It will be checked by the noise-free campaigns of its tests. Take one record at
//! heading ψ, spin rate ω (sign s) and latitude φ. The gyro's axis is at skew β from the spin axis
//! and azimuth offset δ from the encoder's zero, with scale factor 1 + k.
//!
//! - **The once-per-revolution phasor.** The lock-in's phasor of the gyro against the encoder
//!   angle is `Z = A·e^{i(δ − ψ)} + C`. Here `A = (1 + k)·sin β·Ω cos φ` is the Earth's, and `C` is
//!   the instrument's own once-per-revolution term (rate ripple at 1×, and the encoder's
//!   eccentricity through the spin removal), fixed in the platform and blind to the heading:
//!   `C = ω·c_s`, proportional to the spin rate, with its own `c_s` for each direction of spin
//!   (the ripple's phase runs the other way). The estimator is
//!   [`northfinder_solve::calibration::fit`]; the tests of `tests/calibration.rs` check each
//!   case below on noise-free campaigns.
//!   - One record sees only `δ − ψ`: a known heading fixes δ, and nothing else can.
//!   - Two headings 180° apart give `Z(ψ) + Z(ψ + π) = 2C` and `Z(ψ) − Z(ψ + π) = 2A·e^{i(δ−ψ)}`.
//!     They cancel the Earth's term and leave the instrument's.
//!   - N headings equally spaced give `C` as the mean of `Z_k` and `A·e^{iδ}` as the mean of
//!     `Z_k·e^{iψ_k}`.
//!   - Headings known only relative to the first (`ψ_k = ψ₀ + Δ_k`) fix `C`, `A`, and every
//!     difference, but not the common offset `δ − ψ₀`. The gyro's azimuth offset from the encoder
//!     zero is then unobservable, and a position at a known absolute heading is what fixes it.
//! - **The mean reading.** The mean of the gyro's rate is
//!   `M = (1 + k)·cos β·(ω + W_z) + d − Ω_L²/(2 cos β·(ω + W_z))`, W_z the vertical Earth rate
//!   in the body (Ω sin φ when level). The lock-in term is odd in ω, like the spin's, but for its
//!   share of W_z, `Ω_L²·W_z/(2 cos β·ω²)`, which is even.
//!   - One spin direction cannot split `(1 + k)·cos β` (skew and scale) from the drift d.
//!   - Both directions at one |ω| split the odd part `((1 + k)·cos β − Ω_L²/(2 cos β·ω²))·ω` from
//!     the even part (the drift, the scale's asymmetry `(κ/2)·cos β·|ω|` and the terms in W_z),
//!     which then stays in the drift: exact at that rate, not at another.
//!   - Two rates then split the part ∝ |ω| from the part ∝ 1/|ω| (the lock-in).
//!   - With φ known, `(1 + k)·cos β` from the means and `(1 + k)·sin β` from `A` give β and k
//!     apart.
//! - **The accelerometer** reads `g·sin β_a·(tilt phasor)` plus its own fixed terms. Tilts known
//!   at two or more positions fix its offset and skew the same way as the headings fix the
//!   gyro's, and level positions at opposite headings cancel the instrument's tilt.

use northfinder_core::units::DEG;
use northfinder_core::Attitude;
use northfinder_solve::calibration::fit::{self, Fit, Headings, Position};
use northfinder_solve::Method;

use crate::scenario::{PositionSpec, Scenario, ScenarioError};
use crate::simulate::{rng, Simulator};

/// One position's scenario: the campaign's scenario with the position's keys set, checked.
pub fn position(sc: &Scenario, index: usize, p: &PositionSpec) -> Result<Scenario, ScenarioError> {
    let mut s = sc.clone();
    s.campaign = Default::default();
    // A campaign is taken to calibrate the instrument: its records are solved without one.
    s.calibration = None;
    let set = |value: Option<f64>, to: &mut f64| {
        if let Some(v) = value {
            *to = v;
        }
    };
    set(p.heading_deg, &mut s.vehicle.azimuth_deg);
    set(p.pitch_deg, &mut s.vehicle.pitch_deg);
    set(p.roll_deg, &mut s.vehicle.roll_deg);
    set(p.rate_deg_s, &mut s.platform.rate_deg_s);
    set(p.duration_s, &mut s.sampling.duration_s);
    // A value out of range is named as the position's key.
    s.check("the campaign").map_err(|e| match e {
        ScenarioError::OutOfRange {
            file,
            key,
            value,
            rule,
        } => ScenarioError::OutOfRange {
            file,
            key: position_key(index, &key, p).unwrap_or(key),
            value,
            rule,
        },
        other => other,
    })?;
    Ok(s)
}

/// Every position's scenario, in order.
pub fn positions(sc: &Scenario) -> Result<Vec<Scenario>, ScenarioError> {
    sc.campaign
        .position
        .iter()
        .enumerate()
        .map(|(i, p)| position(sc, i, p))
        .collect()
}

/// The position's own spelling of a scenario key it sets (`campaign.position.2.rate_deg_s` for
/// `platform.rate_deg_s`), or `None` for a key this position leaves to the scenario.
fn position_key(index: usize, key: &str, p: &PositionSpec) -> Option<String> {
    let (own, value) = match key {
        "vehicle.azimuth_deg" => ("heading_deg", p.heading_deg),
        "vehicle.pitch_deg" => ("pitch_deg", p.pitch_deg),
        "vehicle.roll_deg" => ("roll_deg", p.roll_deg),
        "platform.rate_deg_s" => ("rate_deg_s", p.rate_deg_s),
        "sampling.duration_s" => ("duration_s", p.duration_s),
        _ => return None,
    };
    value.map(|_| format!("campaign.position.{index}.{own}"))
}

/// `DIR/manifest.toml`: which record was taken at which known position, for `calibrate`.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Manifest {
    /// The manifest's format version ([`MANIFEST_VERSION`]).
    pub version: u32,
    /// The scenario the campaign was simulated from, as given.
    pub scenario: String,
    /// The seed of its noise.
    pub seed: u64,
    /// The file (beside the manifest) holding the truth: the scenario the records were made
    /// from, every instrument error in it.
    pub truth: String,
    /// The sample rate of every record, Hz.
    pub sample_rate_hz: f64,
    /// How the headings are known: `"absolute"` (true headings, the default) or `"relative"`
    /// (each relative to the first position's).
    #[serde(default)]
    pub headings: HeadingsSpec,
    /// The positions, in order.
    pub position: Vec<Entry>,
}

/// One position of a [`Manifest`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Entry {
    /// The record's file, beside the manifest.
    pub record: String,
    /// The known heading, degrees.
    pub heading_deg: f64,
    /// The known pitch, degrees.
    pub pitch_deg: f64,
    /// The known roll, degrees.
    pub roll_deg: f64,
    /// The spin rate, °/s (negative: the other direction).
    pub rate_deg_s: f64,
    /// The record's length, s.
    pub duration_s: f64,
}

/// The manifest format this toolkit writes.
pub const MANIFEST_VERSION: u32 = 1;

impl Entry {
    /// The entry of a position's scenario, its record in `record`.
    pub fn of(s: &Scenario, record: String) -> Self {
        Self {
            record,
            heading_deg: s.vehicle.azimuth_deg,
            pitch_deg: s.vehicle.pitch_deg,
            roll_deg: s.vehicle.roll_deg,
            rate_deg_s: s.platform.rate_deg_s,
            duration_s: s.sampling.duration_s,
        }
    }
}

/// How a manifest's headings are known.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HeadingsSpec {
    /// True headings.
    #[default]
    Absolute,
    /// Each relative to the first position's.
    Relative,
}

impl From<HeadingsSpec> for Headings {
    fn from(h: HeadingsSpec) -> Self {
        match h {
            HeadingsSpec::Absolute => Headings::Absolute,
            HeadingsSpec::Relative => Headings::Relative,
        }
    }
}

impl Entry {
    /// The attitude the entry says the instrument was set to.
    pub fn attitude(&self) -> Attitude {
        Attitude {
            azimuth: self.heading_deg.rem_euclid(360.0) * DEG,
            pitch: self.pitch_deg * DEG,
            roll: self.roll_deg * DEG,
        }
    }
}

/// The scenario's campaign simulated (position k as trial k of `seed`, as `simulate
/// --campaign` writes it) and fitted by each of `methods`; the message of the first position
/// that cannot be simulated or solved.
pub fn simulate_fit(
    sc: &Scenario,
    seed: u64,
    methods: &[Method],
    headings: Headings,
) -> Result<Vec<(Method, Fit)>, String> {
    let scenarios = positions(sc).map_err(|e| e.to_string())?;
    let mut by_method: Vec<Vec<Position>> = vec![Vec::new(); methods.len()];
    for (k, s) in scenarios.iter().enumerate() {
        let sim = Simulator::new(s);
        let attitude = sim.truth().attitude;
        for (m, solved) in sim
            .solve_each(methods, rng(seed, k as u64))
            .into_iter()
            .enumerate()
        {
            let solution = solved.map_err(|e| format!("position {}: {e}", k + 1))?;
            by_method[m].push(Position { attitude, solution });
        }
    }
    let sim = Simulator::new(&scenarios[0]);
    let setup = sim.setup().map_err(|e| e.to_string())?;
    methods
        .iter()
        .zip(by_method)
        .map(|(&method, positions)| {
            let problem = setup.config(method).map_err(|e| e.to_string())?.problem;
            fit::fit(&problem, headings, &positions)
                .map(|f| (method, f))
                .map_err(|e| e.to_string())
        })
        .collect()
}
