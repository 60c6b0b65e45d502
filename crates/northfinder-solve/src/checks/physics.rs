//! The physics a record must carry, checked on every solve: the spin the gyro sees against the
//! encoder's, gravity against the accelerometer, the Earth rate against the latitude.
//!
//! Each ratio is 1 for a record that is what its header says, to far better than the
//! thresholds below, and lands on a telling value for the usual mistakes:
//!
//! | ratio | is | usual mistakes |
//! |---|---|---|
//! | `D_g / (cos β_g · ω)`, the gyro's mean over the spin the encoder shows | 1 ± (drift + W_z)/(cos β·ω), < 10⁻² for any working RLG at ≥ 0.5 °/s | −1: the gyro's sign or the encoder's direction flipped; 0: a dead gyro; the sample interval Δt: increments under `gyro_rad_s`; 1/Δt: rates under `gyro_dtheta_rad`; 1/(π/180) = 57.3: the gyro in °/s; 0.01745: the encoder in degrees; 1000: the time in ms |
//! | `|f| / g`, the specific force the accelerometer saw, `√((D_a/cos β_a)² + (A_a/sin β_a)²)`, over normal gravity | 1 ± bias/g, < 10⁻³ for a navigation accelerometer | 1/9.80665: the accelerometer in g; 1000/9.80665: in mg; D_a < 0: its sign flipped; 0: dead |
//! | the horizontal Earth rate the gyro saw over `Ω·cos φ` ([`northfinder_core::solve::Heading::earth_rate_ratio`]) | 1 within a few of its σ, which is the heading's σ in rad | cos φ_true/cos φ: a wrong latitude; a wrong skew or gyro scale |
//!
//! Refused (the record cannot be what its header says, and no heading from it can be trusted):
//! a spin ratio off 1 by more than [`SPIN_REFUSE`], a gravity ratio off 1 by more than
//! [`GRAVITY_REFUSE`] or a negative accelerometer mean, an Earth-rate ratio outside
//! [[`EARTH_RATE_MIN`], [`EARTH_RATE_MAX`]], more than [`OUTLIERS_REFUSE`] of the rows outlying.
//! Warned (the answer stands, degraded or to be checked): a spin ratio off by more than
//! [`SPIN_WARN`], a gravity ratio off by more than [`GRAVITY_WARN`], an Earth-rate ratio more
//! than [`EARTH_RATE_SIGMAS`] of its σ and [`EARTH_RATE_WARN`] off 1 (naming every heading the
//! record fits where the same latitude in the other hemisphere fits it: a wrong sign, or a
//! mirror image of the record, [`Warning::Hemisphere`]), any gap, any outlier, a change of the
//! sampling interval ([`Warning::Resampled`]), an encoder straying from a steady turn by more
//! than [`UNSTEADY_TURN`] (a stall: then it, not the rates it corrupted, names a refusal of the
//! spin or the Earth rate, [`Implausible::UnsteadyTurn`]).

use core::fmt;

use northfinder_core::units::{ARCMIN, ARCSEC, DEG, MICRO_G, STANDARD_GRAVITY};
use northfinder_core::Solution;

use super::phase::{Slip, HEADING_SHARE, SCALE_WARN, SIGMAS};
use super::screen::{EncoderSpikes, Gaps, Outliers, Resampled, Screened, Stuck};
use crate::record::GyroOutput;
use crate::setup::Setup;

/// The spin ratio off 1 beyond which a record is refused.
pub const SPIN_REFUSE: f64 = 0.05;
/// … and warned of.
pub const SPIN_WARN: f64 = 0.01;
/// The gravity ratio off 1 beyond which a record is refused: 10% (at the skew's cos β = 0.577,
/// an accelerometer's bias of 57 mg). The units a logger may use are far beyond it (g: 0.102,
/// mg: 102, ft/s²: 3.28); within it an accelerometer's own bias and scale, which an
/// uncalibrated one has by a few mg (1% was refused before: a 10-mg bias, which leaves the
/// heading as it is, was refused as "check the units").
pub const GRAVITY_REFUSE: f64 = 0.1;
/// … and warned of (2000 µg), with the heading error a scale or skew of that share would make
/// through the tilt ([`Warning::Gravity`]).
pub const GRAVITY_WARN: f64 = 0.002;
/// The gravity ratio below which the accelerometer reads none: a dead channel.
pub const GRAVITY_DEAD: f64 = 0.01;
/// The Earth-rate ratio below which (or above [`EARTH_RATE_MAX`]) a heading is refused.
pub const EARTH_RATE_MIN: f64 = 0.5;
/// See [`EARTH_RATE_MIN`].
pub const EARTH_RATE_MAX: f64 = 2.0;
/// An Earth-rate ratio this many of its σ off 1 …
pub const EARTH_RATE_SIGMAS: f64 = 5.0;
/// … and this far off 1 is warned of: 0.2%, far above a gyro's scale-factor error (ppm) and
/// the skew's; a latitude off by δφ moves the ratio by tan φ·δφ (0.2% for 0.2° at 30°) and the
/// heading by about δφ times the tilt.
pub const EARTH_RATE_WARN: f64 = 0.002;
/// The fraction of rows repeating the encoder reading before them ([`Screened::repeats`])
/// beyond which a coarse encoder is warned of. An encoder finer than the platform's turn in a
/// sample repeats none; one with half as many counts a revolution as there are samples repeats
/// half its rows. Measured on the paper instrument (`montecarlo --set encoder.bits=…`, the
/// simulator's counts falling anew each record): at 8–12 bits (28 to 1.8 rows a count) the
/// drift is biased by +0.6 to +0.002 °/h over one revolution, and at 8 bits the heading's σ is
/// 20% low; from 13 bits (no repeats) the drift is unbiased within its standard error.
pub const REPEATS_WARN: f64 = 0.01;
/// Gyro increments in whole pulses coarser than this (rad) are warned of. The rounding of an
/// undithered counter falls in a pattern set by the spin, not as noise, and the σ may not hold
/// it. Measured on the paper instrument, whose white
/// noise is far below a pulse (`montecarlo --set 'gyro.output="increments"' --set
/// gyro.pulse_arcsec=… --set sampling.duration_s=288 --trials 2000`): the heading is within 2σ
/// in 98%, 100%, 95% of trials for 1, 1.6, 2″ pulses (paper, paper, optimal), in 87% and 70%
/// at 3″, 56% and 48% at 4″.
pub const PULSE_WARN: f64 = 2.0 * ARCSEC;
/// A gyro σ this many times what its white noise alone would give
/// ([`northfinder_core::solve::Demodulation::gyro_white`]) is warned of: the noise near the
/// rotation frequency is then mostly not the sensor's (a vehicle swaying or vibrating through
/// the lock-in's window beyond what its taper rejects, a rippling platform). The σ counts it
/// (it is the noise beside the rotation frequency, [`northfinder_core::beside`]), so the
/// warning says why the σ is large and what would shrink it. On white noise the ratio's square
/// is `1.1157²·L` (the σ's coverage factor), L the level
/// [`northfinder_core::beside::Solved::heading_level`] sets: `χ²₁₂/12` (P(χ²₁₂ > 86.7) ≈
/// 10⁻¹³), or harmonic 3's `χ²₂/2` where it stands out, above 7.23 with P ≈ e^{−7.23}·0.79 =
/// 6·10⁻⁴ (less where the other window, which the σ's choice may keep, does not stand out):
/// warned on none of 4000 paper-scenario and 2000 navigation-grade 144-s records (`montecarlo
/// --json`, `base_motion_warned_fraction`).
pub const BESIDE_WARN: f64 = 3.0;

/// How many times the noise beside the rotation frequency the gyro's noise at it must be for
/// [`Warning::AtRotation`] (a ratio of σ; the spread has already stood above the side fit's
/// level beyond chance, `northfinder_core::spread::combine`): 2, four times the variance, the
/// heading's σ doubled by what only the rotation frequency holds. A base yawing 2″ rms from 0.01
/// to 0.02 Hz on the navigation-grade instrument over four revolutions shows 3–5.
pub const ROTATION_WARN: f64 = 2.0;

/// The fraction of rows left out as outliers beyond which a record is refused.
pub const OUTLIERS_REFUSE: f64 = 0.01;

/// The fraction of rows with a sensor reading stuck ([`super::screen`]) beyond which a record
/// is refused: a sensor out for that long is a faulty sensor or logger, not a glitch.
pub const STUCK_REFUSE: f64 = 0.05;

/// Why a record was refused: it cannot be what its header says.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Implausible {
    /// The time column scatters beyond a sampler's clock ([`TIMING_WARN`]), and a check of
    /// the rates taken from it refused the record.
    Timing(Timing),
    /// The encoder's angle strays from a steady turn ([`UNSTEADY_TURN`]), and a check of the
    /// rates refused the record.
    UnsteadyTurn {
        /// The encoder fit's rms residual, rad
        /// ([`northfinder_core::solve::Demodulation::turn_residual`]).
        residual: f64,
    },
    /// The gyro's mean is not cos β times the spin the encoder shows.
    Spin {
        /// `D_g / (cos β·ω)`.
        ratio: f64,
        /// The sampling interval, s.
        interval: f64,
        /// Whether the record's gyro column holds increments.
        increments: bool,
        /// Whether the column grew by cos β times the encoder's travel: the cumulative angle.
        cumulative: bool,
        /// Whether the column holds whole numbers (its readings' lattice is 1), far above the
        /// spin in rad: a pulse counter's counts.
        counts: bool,
    },
    /// The accelerometer did not see gravity.
    Gravity {
        /// `|f|/g`.
        ratio: f64,
        /// The sign of its mean.
        sign: f64,
        /// Whether the column holds whole numbers (its readings' lattice is 1), far above
        /// gravity in m/s²: a converter's codes.
        codes: bool,
        /// The specific force along the spin axis, `D_a/cos β_a`, over normal gravity: about
        /// 0 (while the tilt's once-per-revolution part is there) where gravity was taken out.
        along: f64,
    },
    /// The gyro saw far less or far more Earth rate than the latitude implies.
    EarthRate {
        /// The ratio.
        ratio: f64,
        /// The latitude given, rad.
        latitude: f64,
        /// The record's sampling interval, s (0 if unknown).
        interval: f64,
    },
    /// Too few revolutions from an encoder whose readings all lie within [0, 1] and travel
    /// about a turn or more: a column of turns? ([`encoder_in_turns`]).
    EncoderInTurns {
        /// The travel, in the column's unit.
        turns: f64,
    },
    /// A wrapped encoder's readings span more than [`TURN_REFUSE`] off 2π a turn
    /// ([`super::wrap`]).
    EncoderTurn(super::Turn),
    /// Too many readings jump out of their neighbours.
    Outliers {
        /// Rows left out.
        count: usize,
        /// Rows in all.
        rows: usize,
    },
    /// Too many rows hold a sensor reading stuck at one value.
    Stuck {
        /// The stuck readings.
        stuck: Stuck,
        /// Rows in all.
        rows: usize,
    },
    /// Too many of the encoder's readings are off the platform's turn.
    EncoderSpikes {
        /// Readings replaced.
        count: usize,
        /// Rows in all.
        rows: usize,
    },
}

/// What an answer that stands is warned of.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Warning {
    /// Rows are missing.
    Gaps {
        /// The gaps.
        gaps: Gaps,
        /// The sampling interval, s.
        interval: f64,
    },
    /// The sampling interval changed, from a row to the record's end ([`Resampled`]).
    Resampled {
        /// Where, and to what.
        resampled: Resampled,
        /// The interval before, s.
        interval: f64,
    },
    /// Rows were left out as outliers.
    Outliers(Outliers),
    /// Rows with a sensor reading stuck at one value were left out, as a gap
    /// ([`super::screen`]).
    Stuck(Stuck),
    /// Encoder readings off the platform's turn were replaced by the turn's
    /// ([`super::screen`]).
    EncoderSpikes(EncoderSpikes),
    /// The gyro's mean is off the spin by more than [`SPIN_WARN`].
    Spin {
        /// `D_g / (cos β·ω)`.
        ratio: f64,
    },
    /// The accelerometer saw a specific force off gravity by more than [`GRAVITY_WARN`].
    Gravity {
        /// `|f|/g`.
        ratio: f64,
        /// The heading error, rad, were it the accelerometer's scale or skew that is off by
        /// `ratio − 1`: the tilt off by that share, which the heading takes `tan φ` times,
        /// `tan φ·|ratio − 1|·tilt` (a bias leaves both as they are).
        heading: f64,
    },
    /// The accelerometer's signal slips in phase against the encoder's angle
    /// ([`super::phase`]), by more than [`HEADING_SHARE`] of the heading's σ.
    PhaseSlip {
        /// The slip.
        slip: Slip,
        /// The heading error it implies, rad ([`Slip::heading`]).
        heading: f64,
    },
    /// A wrapped encoder's readings span more or less than 2π a turn ([`super::wrap`]).
    EncoderTurn(super::Turn),
    /// The time column's intervals scatter by more than [`TIMING_WARN`] of the sampling
    /// interval.
    Timing(Timing),
    /// The encoder's angle strays from a steady turn by more than [`UNSTEADY_TURN`].
    UnsteadyTurn {
        /// The encoder fit's rms residual, rad.
        residual: f64,
    },
    /// Rows that repeated the row before them to the bit were left out.
    Duplicates {
        /// How many.
        rows: usize,
    },
    /// A line at three times the rotation frequency, in the gyro or the accelerometer, may
    /// come with a bias at the rotation frequency more than [`HEADING_SHARE`] of the heading's
    /// σ: a base swaying at twice the rotation frequency ([`Sway`]).
    SwayAtTwice(Sway),
    /// The gyro's mean trends over the revolutions solved by more than [`TURN_SIGMAS`] of its σ,
    /// leaking more than [`HEADING_SHARE`] of the heading's σ into it, and the solve fitted no
    /// linear drift ([`super::phase::Trend`]).
    GyroTrend {
        /// The trend.
        trend: super::phase::Trend,
        /// The heading error it makes, rad.
        heading: f64,
    },
    /// The gyro's once-per-revolution signal turned against the accelerometer's by more than
    /// [`TURN_SIGMAS`] of its σ and the heading's σ ([`super::phase::Phase::turned`]): the vehicle
    /// turned during the record.
    VehicleTurned(super::Turned),
    /// The encoder repeats its reading in more than [`REPEATS_WARN`] of the rows: its count is
    /// coarser than the platform's turn in a sample.
    CoarseEncoder {
        /// Rows repeating the reading before them.
        repeats: usize,
        /// Rows in all.
        rows: usize,
    },
    /// The gyro's noise at the rotation frequency, from the revolutions' spread, is more than
    /// [`ROTATION_WARN`] times the noise beside it and set the σ
    /// ([`Demodulation::at_rotation`](northfinder_core::solve::Demodulation::at_rotation)).
    AtRotation {
        /// Their ratio (of σ).
        ratio: f64,
    },
    /// The gyro's σ is more than [`BESIDE_WARN`] times what its white noise would give: noise
    /// near the rotation frequency that is not the sensor's.
    BaseMotion {
        /// Their ratio.
        ratio: f64,
    },
    /// The gyro's increments are whole pulses coarser than [`PULSE_WARN`].
    CoarsePulses {
        /// The pulse weight, rad.
        pulse: f64,
    },
    /// Rows at the record's start or end, the platform at rest, were left out
    /// ([`super::rest`]).
    AtRest(super::Resting),
    /// The record's last line ended without a line feed: it may have been cut short.
    Unterminated {
        /// Its line.
        line: u64,
    },
    /// The record's last line ended without a line feed and was cut short (fewer fields than
    /// the header, or its last not a number), as a logger stopped mid-line leaves it: the row
    /// was left out.
    CutShort {
        /// Its line.
        line: u64,
    },
    /// The Earth rate is off what the latitude implies, beyond its noise (as
    /// [`Warning::EarthRate`]), and fits the same latitude in the other hemisphere: the
    /// latitude's sign is wrong, or the record is a mirror image (the encoder and the gyro both
    /// counting the other way), or (when it fits one) the latitude's magnitude is wrong, or the
    /// gyro's scale or skew is off. Their headings differ, the record cannot tell which it is,
    /// and the warning names each. (A warning, not a refusal: a true record whose ratio is off
    /// for another reason by about the hemispheres' difference fits the other one by chance;
    /// one of a hundred navigation-grade trials at 40 °/s did, 5.7σ off.)
    Hemisphere {
        /// The Earth-rate ratio at the latitude given.
        ratio: f64,
        /// Its σ.
        sigma: f64,
        /// The latitude given, rad.
        latitude: f64,
        /// The heading at the latitude given, rad.
        given: f64,
        /// The heading at −φ (where the ratio fits), rad.
        azimuth: f64,
        /// The latitude of the given sign whose Earth rate the ratio fits, and the heading
        /// there (rad); None if none does.
        magnitude: Option<(f64, f64)>,
    },
    /// The Earth rate is off what the latitude implies, beyond its noise.
    EarthRate {
        /// The ratio.
        ratio: f64,
        /// Its σ.
        sigma: f64,
        /// The latitude given, rad.
        latitude: f64,
    },
    /// The calibration's spin terms were measured at one rate and the record spins at
    /// another ([`crate::calibration::Calibration::spin_separated`]).
    CalibrationRate {
        /// The record's |ω|, rad/s.
        rate: f64,
        /// The campaign's |ω|, rad/s.
        campaign: f64,
    },
}

/// Checks a solution against the physics; the warnings it stands with, or why it is refused.
pub fn check(
    setup: &Setup,
    gyro: GyroOutput,
    solution: &Solution,
    screened: &Screened,
    phases: super::Phases,
) -> Result<Vec<Warning>, Implausible> {
    let mut warnings = Vec::new();
    let d = &solution.demodulation;
    let o = &screened.outliers;
    let beyond =
        |count: usize, fraction: f64| count as f64 > fraction * screened.rows.max(1) as f64;
    if beyond(o.count, OUTLIERS_REFUSE) {
        return Err(Implausible::Outliers {
            count: o.count,
            rows: screened.rows,
        });
    }
    let stuck = screened.stuck;
    if beyond(stuck.rows, STUCK_REFUSE) {
        return Err(Implausible::Stuck {
            stuck,
            rows: screened.rows,
        });
    }
    let spikes = screened.encoder;
    if beyond(spikes.count, OUTLIERS_REFUSE) {
        return Err(Implausible::EncoderSpikes {
            count: spikes.count,
            rows: screened.rows,
        });
    }

    // The spin: the gyro's mean against cos β times the encoder's (the drift and the vertical
    // Earth rate are below 10⁻² of it). A static record (the indexed method) has none.
    let spin = setup.geometry.gyro.skew.cos() * d.mean_rate;
    let ratio = d.gyro.mean / spin;
    let spinning = d.revolutions > 0;
    // A wrong turn corrupts every step across a wrap, and so every check after it. (Judged on
    // a spinning platform only: an index-and-dwell record wraps in a move, whose rate is no
    // line across three steps.)
    // Times that scatter beyond a sampler's clock make every rate taken from them as noisy
    // (the encoder's, an increment's over its interval): the checks of rates below would then
    // refuse the record for what the time column did (a wrap 10⁹ of its σ off 2π, a spin
    // 1.08 × the gyro's), and are named by it.
    let timing = screened
        .timing_scatter()
        .filter(|&scatter| spinning && scatter > TIMING_WARN)
        .map(|scatter| Timing {
            scatter,
            interval: screened.interval,
        });
    // A turn that is not steady (a stall) makes the gyro read rates the steady spin does not
    // hold: the checks of rates below would refuse the record for it, and are named by it.
    // (A wrapped encoder whose turn is off strays at every wrap: that is named instead.)
    let wrap_off = screened.turn.filter(|t| spinning && t.off());
    let unsteady = d.turn_residual.filter(|&r| {
        spinning
            && timing.is_none()
            && wrap_off.is_none()
            && r > UNSTEADY_TURN.max(screened.encoder_step)
    });
    let unsteady_or =
        |refusal| unsteady.map_or(refusal, |residual| Implausible::UnsteadyTurn { residual });
    let refused = |refusal: Implausible| {
        Err(timing.map_or_else(|| unsteady_or(refusal), Implausible::Timing))
    };
    if let Some(timing) = timing {
        warnings.push(Warning::Timing(timing));
    }
    if let Some(residual) = unsteady {
        warnings.push(Warning::UnsteadyTurn { residual });
    }
    if let Some(turn) = wrap_off {
        if turn.scale.abs() > TURN_REFUSE {
            return refused(Implausible::EncoderTurn(turn));
        }
        if timing.is_none() {
            warnings.push(Warning::EncoderTurn(turn));
        }
    }
    if spinning && !(ratio.is_finite() && (ratio - 1.0).abs() <= SPIN_REFUSE) {
        return refused(Implausible::Spin {
            ratio,
            interval: screened.interval,
            increments: gyro == GyroOutput::Increment,
            cumulative: cumulative(setup, screened),
            counts: screened.gyro_step == 1.0 && ratio.abs() > COUNTS_RATIO,
        });
    }
    if spinning && (ratio - 1.0).abs() > SPIN_WARN {
        warnings.push(Warning::Spin { ratio });
    }
    // Gravity: the specific force's two parts, along and across the spin axis.
    let g = setup.site.gravity();
    let (sa, ca) = setup.geometry.accel.skew.sin_cos();
    let along = d.accel.mean / ca;
    let across = d.accel.in_phase.hypot(d.accel.quadrature) / sa;
    let ratio = along.hypot(across) / g;
    if !(ratio.is_finite() && (ratio - 1.0).abs() <= GRAVITY_REFUSE && d.accel.mean > 0.0) {
        return Err(Implausible::Gravity {
            ratio,
            sign: d.accel.mean.signum(),
            codes: codes(screened, ratio),
            along: along / g,
        });
    }
    if (ratio - 1.0).abs() > GRAVITY_WARN {
        let a = &solution.attitude;
        let tilt = a.pitch.hypot(a.roll);
        let heading = setup.site.latitude.tan().abs() * (ratio - 1.0).abs() * tilt;
        warnings.push(Warning::Gravity { ratio, heading });
    }
    // The Earth rate: its ratio's σ is the heading's (a relative error of the horizontal rate
    // vector's length has the same noise as its angle).
    let ratio = solution.earth_rate_ratio;
    let latitude = setup.site.latitude;
    if !(EARTH_RATE_MIN..=EARTH_RATE_MAX).contains(&ratio) {
        let refusal = Implausible::EarthRate {
            ratio,
            latitude,
            interval: screened.interval,
        };
        return Err(unsteady_or(refusal));
    }
    let sigma = solution.sigma.azimuth;
    let off =
        |r: f64| (r - 1.0).abs() > EARTH_RATE_WARN && (r - 1.0).abs() > EARTH_RATE_SIGMAS * sigma;
    if off(ratio) {
        warnings.push(
            other_hemisphere(setup, solution, off).unwrap_or(Warning::EarthRate {
                ratio,
                sigma,
                latitude,
            }),
        );
    }
    if let Some(c) = &setup.calibration {
        let (rate, campaign) = (d.mean_rate.abs(), c.rates[0]);
        let elsewhere = (rate - campaign).abs() > 1e-3 * campaign;
        if !c.spin_separated && campaign.is_finite() && spinning && elsewhere {
            warnings.push(Warning::CalibrationRate { rate, campaign });
        }
    }
    // Over one revolution the drift terms lean on the signal's own (τ·sin α on sin α, τ on
    // both): their σ is not to be trusted there (a 30° "turn" at 8σ on a still base), and
    // these checks wait for two.
    if let Some(turned) = phases.turned.filter(|_| d.revolutions >= TURN_REVOLUTIONS) {
        let (angle, sigma) = (turned.angle.abs(), turned.sigma);
        let floor = TURN_FLOOR.max(solution.sigma.azimuth);
        if angle > TURN_SIGMAS * sigma && angle > floor {
            warnings.push(Warning::VehicleTurned(turned));
        }
        let trend = turned.trend;
        let heading = trend.heading(d.mean_rate);
        let significant = trend.slope.abs() > TURN_SIGMAS * trend.sigma;
        let matters = heading > TURN_FLOOR.max(HEADING_SHARE * solution.sigma.azimuth);
        if !setup.linear_drift && significant && matters {
            warnings.push(Warning::GyroTrend { trend, heading });
        }
    }
    if let Some(slip) = phases.slip {
        let heading = slip.heading(d.revolutions);
        if slip.scale.abs() > SCALE_WARN
            && slip.scale.abs() > SIGMAS * slip.sigma
            && heading > HEADING_SHARE * solution.sigma.azimuth
        {
            warnings.push(Warning::PhaseSlip { slip, heading });
        }
    }
    if spinning && screened.repeats as f64 > REPEATS_WARN * screened.rows as f64 {
        warnings.push(Warning::CoarseEncoder {
            repeats: screened.repeats,
            rows: screened.rows,
        });
    }
    if let Some(sway) = Sway::warned(setup, solution).filter(|_| spinning) {
        warnings.push(Warning::SwayAtTwice(sway));
    }
    let at_rotation = solution.demodulation.at_rotation.filter(|_| spinning);
    if let Some(ratio) = at_rotation.filter(|&r| r > ROTATION_WARN) {
        warnings.push(Warning::AtRotation { ratio });
    }
    if let Some(ratio) = beside_ratio(solution).filter(|_| spinning) {
        if ratio > BESIDE_WARN {
            warnings.push(Warning::BaseMotion { ratio });
        }
    }
    if spinning && gyro == GyroOutput::Increment && screened.gyro_step > PULSE_WARN {
        warnings.push(Warning::CoarsePulses {
            pulse: screened.gyro_step,
        });
    }
    let resting = screened.resting;
    if resting.leading.is_some() || resting.trailing.is_some() {
        warnings.push(Warning::AtRest(resting));
    }
    if let Some(resampled) = screened.resampled {
        warnings.push(Warning::Resampled {
            resampled,
            interval: screened.interval,
        });
    }
    if screened.gaps.count > 0 {
        warnings.push(Warning::Gaps {
            gaps: screened.gaps,
            interval: screened.interval,
        });
    }
    if o.count > 0 {
        warnings.push(Warning::Outliers(*o));
    }
    if spikes.count > 0 {
        warnings.push(Warning::EncoderSpikes(spikes));
    }
    if stuck.rows > 0 {
        warnings.push(Warning::Stuck(stuck));
    }
    if screened.duplicates > 0 {
        warnings.push(Warning::Duplicates {
            rows: screened.duplicates,
        });
    }
    Ok(warnings)
}

/// The warning of a record whose Earth rate is off (`off`) at the latitude given and not at
/// the same latitude in the other hemisphere, if it is one ([`Warning::Hemisphere`]): the
/// Earth-rate warning with every heading the record fits.
///
/// A record mirrored, its encoder and its gyro both negated (α → −α, g → −g: each a sign
/// flipped to pass the spin check), is the same instrument's record at latitude −φ, the
/// vertical Earth rate `Ω·sin φ` turned over: at −φ it solves with its own Earth rate, the
/// heading `180° − A` and the roll negated. At the latitude given the heading's tilt
/// correction, `W_y = Ω·cos φ·cos ψ·cos θ + Ω·sin φ·sin θ` (and its roll twin, DESIGN §3),
/// takes the vertical rate with the wrong sign, and the Earth rate comes out off 1 by about
/// `2·tan φ·tilt`: 4% at 45° and 1.4° of tilt, many times its σ. Both ratios are taken from
/// the solution's own lock-in outputs and tilt ([`northfinder_core::solve::heading`]). A level
/// base shows neither hemisphere's rate better than the other (the ratios are equal): a
/// mirrored level record cannot be told from the record, which is why the spin check's hint
/// says which way the encoder must count.
fn other_hemisphere(
    setup: &Setup,
    solution: &Solution,
    off: impl Fn(f64) -> bool,
) -> Option<Warning> {
    let d = &solution.demodulation;
    let (pitch, roll) = (solution.attitude.pitch, solution.attitude.roll);
    let at = |latitude: f64| {
        let site = northfinder_core::Site {
            latitude,
            ..setup.site
        };
        northfinder_core::solve::heading(&d.gyro, &setup.geometry.gyro, &site, pitch, roll)
    };
    let latitude = setup.site.latitude;
    let (here, there) = (at(latitude), at(-latitude));
    let distance = |r: f64| (r - 1.0).abs();
    let fits = !off(there.earth_rate_ratio)
        && distance(there.earth_rate_ratio) < distance(here.earth_rate_ratio);
    // The latitude whose horizontal rate the ratio fits: cos φ' = ratio·cos φ.
    let c = solution.earth_rate_ratio * latitude.cos();
    let magnitude = (c <= 1.0).then(|| {
        let fitted = c.acos().copysign(latitude);
        (fitted, at(fitted).azimuth)
    });
    fits.then_some(Warning::Hemisphere {
        ratio: solution.earth_rate_ratio,
        sigma: solution.sigma.azimuth,
        latitude,
        given: solution.attitude.azimuth,
        azimuth: there.azimuth,
        magnitude,
    })
}

/// The gyro's σ on I and Q (their RMS) over what its white noise alone would give,
/// `√((σ_I² + σ_Q²)/2)/σ_white` ([`BESIDE_WARN`]); None where it is not measured.
pub fn beside_ratio(solution: &Solution) -> Option<f64> {
    solution.demodulation.base_motion_ratio()
}

/// How many of their σ the lines at three times the rotation frequency must be to count
/// ([`Sway`]). Against the noise of the other ten harmonic coefficients, a line's `z²/2` is
/// F-distributed with 2 and 10 degrees of freedom on a still base of white noise: `P(z > 6) =
/// (1 + 36/10)⁻⁵ = 4.9·10⁻⁴` for each sensor. Measured (the z's of `montecarlo` trials): on
/// 4000 paper-scenario records 0.02% of the gyro's z's and 0.05% of the accelerometer's were
/// above 6; on 2000 navigation-grade records at each of 72, 144 and 288 s at most 0.05% of the
/// gyro's and 0.15% of the accelerometer's (whose coloured noise fattens the tail; its line's
/// heading error is `tan φ` times its tilt, which rarely reaches half the heading's σ): a
/// warning on 0, 1 and 0 of those 2000 records, and on 1 of the 4000. At 5 the gyro's z's were
/// above it on 0.24% of the 144-s records. What the threshold leaves: a sway's line below it,
/// which the σ counts where it stands out of the other harmonics beyond chance
/// ([`northfinder_core::beside::Solved::heading_level`]; 1″ of pitch at twice the rotation
/// frequency on the navigation-grade instrument, 144 s: warned in 20% of 200 trials, and 94%
/// of all 200 within 2σ, 66% when the σ averaged the line over the twelve coefficients; 0.5″:
/// 84%, its line mostly within chance).
pub const LINE_SIGMAS: f64 = 6.0;

/// What the lines at three times the rotation frequency say of a base swaying at twice it
/// ([`northfinder_core::solve::Demodulation::third`]). A tilt `θ(t) = A·sin(2ωt + ψ)` of the
/// base, seen by a sensor turning at ω, is `A·sin(2ωt + ψ)·cos(ωt − χ)`: halves of A at 3ω and
/// at ω, the signal's frequency, where no window tells it from the Earth's (a sway at 4ω puts
/// its halves at 3ω and 5ω, none at ω). So a line at 3ω of amplitude L may come with a bias of
/// L at ω, in any phase: `L/|G|` of heading in the gyro (|G| its signal's amplitude), and a tilt
/// error `L/(g·sin β)` in the accelerometer, which the heading takes `tan φ` times. Each
/// counts where it is more than [`LINE_SIGMAS`] of its σ; the bound is their sum.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sway {
    /// The gyro's line in its σ, and the heading error it may make, rad (0 below
    /// [`LINE_SIGMAS`]).
    pub gyro: (f64, f64),
    /// The accelerometer's, likewise.
    pub accel: (f64, f64),
}

impl Sway {
    /// The lines of `solution`, where its side fit was made.
    pub fn of(setup: &Setup, solution: &Solution) -> Option<Self> {
        let d = &solution.demodulation;
        let third = d.third?;
        let counted = |line: northfinder_core::beside::Line, per: f64| {
            let z = line.amplitude / line.sigma;
            let z = if z.is_finite() { z } else { 0.0 };
            (
                z,
                if z > LINE_SIGMAS {
                    line.amplitude * per
                } else {
                    0.0
                },
            )
        };
        let signal = d.gyro.in_phase.hypot(d.gyro.quadrature);
        let gravity = setup.site.gravity() * setup.geometry.accel.skew.sin();
        let tan = setup.site.latitude.tan().abs();
        Some(Self {
            gyro: counted(third.gyro, 1.0 / signal),
            accel: counted(third.accel, tan / gravity),
        })
    }

    /// The heading error the lines may make, rad.
    pub fn heading(&self) -> f64 {
        self.gyro.1 + self.accel.1
    }

    /// The lines of `solution` where `solve` warns of them: where the heading error they may
    /// make is more than [`HEADING_SHARE`] of the heading's σ.
    pub fn warned(setup: &Setup, solution: &Solution) -> Option<Self> {
        Self::of(setup, solution)
            .filter(|sway| sway.heading() > HEADING_SHARE * solution.sigma.azimuth)
    }
}

/// The rms scatter of the time column's intervals, relative to the sampling interval, above
/// which it is warned of ([`Warning::Timing`]): 0.5%, 35 times a crystal-clocked sampler's
/// at 100 Hz (1 µs on each of two stamps, 1.4·10⁻⁴ of 10 ms), 3.5 times at 1 kHz, and a fiftieth
/// of a computer's clock stamping rows as they arrive (±3 ms at 100 Hz, 24%: the paper record
/// then looked like an encoder wrapping at 2π·(1 − 1.8·10⁻⁵), the navigation-grade one like a
/// gyro 1.08 × too fast; ±0.1 ms, 0.8%, put the paper σ at 5 × its own and raised a wrap
/// warning of 10⁹ σ). Where it is warned of, the wrap's warning, a measure of rates, is not
/// given.
pub const TIMING_WARN: f64 = 0.005;

/// The encoder's rms departure from a steady turn (its fit's residual: offset, slope and the
/// harmonics 1…7 of the angle) above which the platform's turn is not steady, unless the
/// encoder's own count is coarser: 30″. A 22-bit encoder's counts and read-out noise make
/// 0.1″ (the navigation-grade records, with their base's sway, gaps and jolts), a 16-bit one's
/// counts 6″; a platform stalling for 0.2 s at 5 °/s makes 300″ — whose gyro reads the spin's
/// stop, which the solver's steady spin (the encoder's fit, not its differences) does not hold:
/// the paper record was solved 14° off (σ 20°), and a 1-s stall refused as 2.3 × the Earth
/// rate.
pub const UNSTEADY_TURN: f64 = 30.0 * ARCSEC;

/// The time column's scatter ([`Screened::timing_scatter`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Timing {
    /// The intervals' rms scatter over the sampling interval.
    pub scatter: f64,
    /// The sampling interval, s.
    pub interval: f64,
}

impl Timing {
    /// What the scatter is, in words.
    fn text(&self) -> String {
        format!(
            "the time column's intervals scatter by {:.1}% of the sampling interval ({:.3} ms \
             rms), far beyond a sampler's clock: its times are likely not the sampler's (a \
             computer's clock stamping the rows as they arrive?), and every rate taken from \
             them, the encoder's and the gyro's over its intervals, is as noisy",
            100.0 * self.scatter,
            1e3 * self.scatter * self.interval
        )
    }
}

/// Whether an accelerometer column off gravity by `ratio` holds converter codes: whole numbers
/// (its lattice 1) more than [`COUNTS_RATIO`] times gravity (a code of 0.1–100 µg reads
/// 10⁴–10⁷ times it; mg, the largest unit in use, 102 times).
fn codes(screened: &Screened, ratio: f64) -> bool {
    screened.accel.1 == 1.0 && ratio > COUNTS_RATIO
}

/// The refusal of a record whose accelerometer's mean, `D/cos β`, is off gravity by more than
/// [`GRAVITY_REFUSE`] (in g, in mg, codes, flipped, dead), over the `rows` screened: for a
/// record the core refused first, its tilt out of range (a column in mg or codes is 100 or
/// 10⁴ times the tilt's signal too), whose gravity check it then never reached. None where the
/// mean is gravity's.
pub fn gravity_of_mean(setup: &Setup, screened: &Screened) -> Option<Implausible> {
    let mean = screened.accel.0 / screened.rows.max(1) as f64;
    let ratio = (mean / setup.geometry.accel.skew.cos()).abs() / setup.site.gravity();
    let off = !(ratio.is_finite() && (ratio - 1.0).abs() <= GRAVITY_REFUSE && mean > 0.0);
    off.then(|| Implausible::Gravity {
        ratio,
        sign: mean.signum(),
        codes: codes(screened, ratio),
        along: mean / setup.geometry.accel.skew.cos() / setup.site.gravity(),
    })
}

/// The refusal of a record too short for the core whose encoder may hold turns, not radians:
/// its readings all within [0, 1] (a column of turns wraps at 1), their travel nine tenths of
/// one or more (read as radians, a sixth of a revolution; a record of one revolution in turns
/// travels one less a step). None otherwise.
pub fn encoder_in_turns(screened: &Screened) -> Option<Implausible> {
    let (lo, hi) = screened.encoder_range?;
    let slack = 1e-9;
    (lo >= -slack && hi <= 1.0 + slack && screened.travel >= 0.9).then_some(
        Implausible::EncoderInTurns {
            turns: screened.travel,
        },
    )
}

/// A gyro column of whole numbers whose mean is more than this many times the spin it must
/// see holds counts ([`Implausible::Spin`]): a pulse of 0.1″–10″ reads 2·10⁴–2·10⁶ times the
/// spin in rad; a column in rad or °/s on a lattice of 1 (°/s in whole degrees) is at most 57×.
pub const COUNTS_RATIO: f64 = 1000.0;

/// A sampling interval at which the Earth-rate refusal names the time column, s: a north
/// finder samples faster than once a second (the paper's at 100 Hz), and a column of
/// milliseconds reads 1000 × slower.
pub const SLOW_INTERVAL: f64 = 1.0;

/// Whether the gyro column grew by cos β times the encoder's travel (within 5%), as a column
/// of the cumulative angle does.
fn cumulative(setup: &Setup, screened: &Screened) -> bool {
    let turned = setup.geometry.gyro.skew.cos() * screened.travel;
    screened.gyro_ends.is_some_and(|(first, last)| {
        turned.abs() > core::f64::consts::PI && ((last - first) / turned - 1.0).abs() < 0.05
    })
}

/// The unit an accelerometer's column is in, if its gravity ratio is one's (within 3%, the
/// nearest: mg reads 101.97 and cm/s² 100, 2% apart).
fn gravity_unit(ratio: f64) -> Option<&'static str> {
    [
        (
            1.0 / STANDARD_GRAVITY,
            "the accelerometer is in g: multiply its column by 9.80665",
        ),
        (
            1000.0 / STANDARD_GRAVITY,
            "the accelerometer is in mg: multiply its column by 0.00980665",
        ),
        (
            100.0,
            "the accelerometer is in cm/s² (gal): multiply its column by 0.01",
        ),
        (
            1000.0,
            "the accelerometer is in mm/s²: multiply its column by 0.001",
        ),
        (
            1.0 / 0.3048,
            "the accelerometer is in ft/s²: multiply its column by 0.3048",
        ),
    ]
    .into_iter()
    .map(|(x, unit)| ((ratio / x - 1.0).abs(), unit))
    .filter(|(off, _)| *off < 0.03)
    .min_by(|a, b| a.0.total_cmp(&b.0))
    .map(|(_, unit)| unit)
}

/// The common mistake a spin ratio points at, if any (within 3%).
fn spin_mistake(ratio: f64, interval: f64, increments: bool) -> Option<String> {
    let near = |x: f64| x != 0.0 && (ratio / x - 1.0).abs() < 0.03;
    let mut candidates: Vec<(f64, String)> = vec![
        (
            -1.0,
            "the gyro's sign is flipped, or the encoder counts the other way: negate the one \
             that is wrong (the encoder's angle must increase counter-clockwise seen from above); \
             negating the other mirrors the record, turning its heading A into 180° − A, which \
             only a tilted base shows (the Earth-rate check then warns of it)"
                .to_owned(),
        ),
        (
            1.0 / DEG,
            "the gyro is in °/s: multiply its column by π/180".to_owned(),
        ),
        (
            3600.0 / DEG,
            "the gyro is in °/h: multiply its column by π/648000".to_owned(),
        ),
        (
            DEG,
            "the encoder is in degrees: multiply its column by π/180".to_owned(),
        ),
        (
            core::f64::consts::PI / 200.0,
            "the encoder is in gradians (400 a turn): multiply its column by π/200".to_owned(),
        ),
        // A time column in ms or µs reads the spin 10³ or 10⁶ times slow, and its samples as
        // far apart; a gyro in mrad/s or µrad/s reads 10³ or 10⁶ times fast at a sampler's
        // interval.
        (
            1000.0,
            if interval >= SLOW_INTERVAL {
                "the time column is in milliseconds: divide it by 1000"
            } else {
                "the gyro is in mrad/s (mrad an increment): divide its column by 1000"
            }
            .to_owned(),
        ),
        (
            1e6,
            if interval >= 1000.0 * SLOW_INTERVAL {
                "the time column is in microseconds: divide it by 10⁶"
            } else {
                "the gyro is in µrad/s (µrad an increment): divide its column by 10⁶"
            }
            .to_owned(),
        ),
    ];
    // An increment record of which the logger kept one row in k, the others' pulses lost:
    // each row's increment is one sample's, over k samples' interval.
    let kept = (1.0 / ratio).round();
    if increments && (2.0..=20.0).contains(&kept) {
        candidates.push((
            1.0 / kept,
            format!(
                "each row's increment is 1/{kept:.0} of the angle turned in its interval, as \
                 when a logger keeps one row in {kept:.0} of the gyro's and drops the others' \
                 pulses: log every row, or sum the increments of the rows between"
            ),
        ));
    }
    if interval > 0.0 {
        if increments {
            candidates.push((
                1.0 / interval,
                "the gyro column holds rates, not increments: name it `gyro_rad_s`".to_owned(),
            ));
        } else {
            candidates.push((
                interval,
                "the gyro column holds angle increments, not rates: name it `gyro_dtheta_rad`"
                    .to_owned(),
            ));
        }
    }
    candidates
        .into_iter()
        .find(|(x, _)| near(*x))
        .map(|(_, s)| s)
}

impl fmt::Display for Implausible {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Implausible::Spin {
                ratio,
                interval,
                increments,
                cumulative,
                counts,
            } => {
                write!(
                    f,
                    "the gyro's mean is {ratio:.4} × cos β·α̇, the spin it must see on this \
                     platform (1 within 1%)"
                )?;
                if cumulative {
                    return f.write_str(
                        ": the gyro column grew by cos β times the encoder's travel, as the \
                         angle it has turned: it holds the cumulative angle, not increments \
                         or rates; give each row's reading less the one before, as \
                         `gyro_dtheta_rad`",
                    );
                }
                if counts {
                    // A count is the angle of a pulse, w: the column reads 1/w times the spin.
                    return write!(
                        f,
                        ": the gyro column holds whole numbers, a pulse counter's counts: give \
                         it in rad (rad/s), multiplying it by the angle of a pulse; this record's \
                         spin implies {:.4}″ a pulse ({:.6e} rad)",
                        (1.0 / ratio.abs()) / northfinder_core::units::ARCSEC,
                        1.0 / ratio.abs()
                    );
                }
                match spin_mistake(ratio, interval, increments) {
                    Some(cause) => write!(f, ": {cause}"),
                    None if ratio.abs() < SPIN_REFUSE => f.write_str(
                        ": the gyro reads no spin (a dead channel, or a column of zeros?)",
                    ),
                    None => f.write_str(
                        ": check the gyro's units and sign, the encoder's units and direction, \
                         the time column's units and the skew (--skew-deg)",
                    ),
                }
            }
            Implausible::Gravity {
                ratio,
                sign,
                codes,
                along,
            } => {
                write!(
                    f,
                    "the accelerometer saw {ratio:.4} × normal gravity (1 within {:.0}%)",
                    GRAVITY_REFUSE * 100.0
                )?;
                let near = |x: f64| (ratio / x - 1.0).abs() < 0.03;
                if codes {
                    // A code is w m/s²: the column reads 1/w times gravity in m/s².
                    write!(
                        f,
                        ": the accelerometer column holds whole numbers, a converter's codes: \
                         give it in m/s², multiplying it by the weight of a code; this record's \
                         gravity implies {:.4} µg a code ({:.6e} m/s²)",
                        (1.0 / ratio) / (1e-6 * STANDARD_GRAVITY),
                        1.0 / ratio
                    )
                } else if sign < 0.0 && near(1.0) {
                    f.write_str(": its sign is flipped (its mean is negative): negate its column")
                } else if let Some(unit) = gravity_unit(ratio) {
                    write!(f, ": {unit}")
                } else if ratio < GRAVITY_DEAD {
                    f.write_str(": it reads no gravity (a dead channel, or a column of zeros?)")
                } else if along.abs() < GRAVITY_DEAD {
                    write!(
                        f,
                        ": its mean is {along:+.5} × gravity along the spin axis while it turns \
                         with the tilt — gravity taken out (an IMU's \"linear acceleration\" \
                         output?): log the specific force the accelerometer measures"
                    )
                } else {
                    f.write_str(
                        ": check the accelerometer's units and sign, and its skew (--skew-deg)",
                    )
                }
            }
            Implausible::EarthRate {
                ratio,
                latitude,
                interval,
            } => {
                write!(
                    f,
                    "the gyro saw {ratio:.3} × the horizontal Earth rate latitude {:.3}° implies \
                     (at most {EARTH_RATE_MIN}–{EARTH_RATE_MAX} can be a heading): check the \
                     latitude, the skew, the gyro's scale and units",
                    latitude / DEG
                )?;
                // An increment record's time in ms passes the spin check (increments and
                // encoder steps scale alike) and shows here: the Earth's rate read 1000 × slow.
                if interval >= SLOW_INTERVAL {
                    write!(
                        f,
                        ", and the time column's: this record samples every {interval:.3} s \
                         (if its times are in milliseconds, divide them by 1000)"
                    )?;
                }
                Ok(())
            }
            Implausible::EncoderTurn(turn) => turn_text(f, turn, "the encoder's", ""),
            Implausible::EncoderInTurns { turns } => write!(
                f,
                "the record holds {:.4} revolutions of the platform, its encoder's readings \
                 all within [0, 1] and travelling {turns:.4}: if the column holds turns (a \
                 fraction of a revolution, wrapping at 1), multiply it by 2π; in radians at \
                 least one whole revolution is needed",
                turns / core::f64::consts::TAU
            ),
            Implausible::Timing(t) => write!(
                f,
                "{}, more than this record's checks of them can pass: give the sampler's own \
                 times (its sample count times its interval)",
                t.text()
            ),
            Implausible::UnsteadyTurn { residual } => write!(
                f,
                "the platform's turn was not steady: the encoder's angle strays {:.1}″ rms from \
                 a steady turn (an encoder's counts and noise make a fraction of an \
                 arcsecond): a stall, a step of the spin's rate or a wobble faster than seven \
                 times a revolution, which the gyro reads and the solver's steady spin does not \
                 hold; check the platform's drive, and solve a record of steady turning",
                residual / ARCSEC
            ),
            Implausible::Outliers { count, rows } => write!(
                f,
                "{count} of {rows} rows hold readings that jump out of their neighbours (more \
                 than {:.0}% of the rows): the logger is faulty or the columns are not what \
                 their names say",
                OUTLIERS_REFUSE * 100.0
            ),
            Implausible::Stuck { stuck, rows } => write!(
                f,
                "{} of {rows} rows hold a sensor reading stuck at one value far from the \
                 sensor's (more than {:.0}% of the rows; {}): the sensor or its logger is \
                 faulty",
                stuck.rows,
                STUCK_REFUSE * 100.0,
                stuck_first(stuck)
            ),
            Implausible::EncoderSpikes { count, rows } => write!(
                f,
                "{count} of {rows} of the encoder's readings are off the platform's turn and \
                     back on it within two rows (more than {:.0}% of the rows): the encoder's \
                     read-out is faulty, or its column is not the platform's angle in rad",
                OUTLIERS_REFUSE * 100.0
            ),
        }
    }
}

/// The revolutions a record must have solved for the vehicle's turn and the gyro's trend to be
/// judged ([`Warning::VehicleTurned`], [`Warning::GyroTrend`]).
pub const TURN_REVOLUTIONS: u32 = 2;

/// How many of their σ the vehicle's turn and the gyro's trend must be to be warned of. Their
/// σ, the solution's noise near the rotation frequency carried to the drift terms, misses the
/// noise below it, where those terms listen too (as the accelerometer's bias instability for
/// the phase slip): on 120 clean navigation-grade records of 2–3 revolutions the largest z was
/// 7 (the trend) and 5 (the turn), with the heading right within its σ. At 10 they are
/// silent, and a vehicle yawing 10′ at 0.001 Hz (its rate the Earth's, its heading 64′ off)
/// shows at 125σ.
pub const TURN_SIGMAS: f64 = 10.0;

/// The vehicle's turn, and the heading error of the gyro's trend, below which neither is warned
/// of, rad (0.1′): on a noise-free record their σ and the heading's are round-off, and any
/// round-off would be "many σ".
pub const TURN_FLOOR: f64 = northfinder_core::units::ARCMIN / 10.0;

/// A wrapped encoder whose turn is off 2π by more than this is refused: the step across each
/// wrap is then 6·10⁻⁵ rad (13″) off, once a revolution, and the heading a degree or more
/// (10⁻⁴: the navigation-grade record 11° off, its σ as large).
pub const TURN_REFUSE: f64 = 1e-5;

/// What a wrapped encoder's turn off 2π means, and what to do: `whose` the readings are,
/// `verdict` after the cause.
fn turn_text(
    f: &mut fmt::Formatter<'_>,
    turn: super::Turn,
    whose: &str,
    verdict: &str,
) -> fmt::Result {
    let span = turn.span();
    write!(
        f,
        "{whose} wrapped readings span {span:.7} rad a turn, not 2π ({:+.2e} of it, {:.0} of its \
         σ, over {} wrap{}): the step across each wrap is {:.2e} rad off its neighbours', \
         which the lock-in reads as a once-per-revolution signal{verdict}; was the angle written \
         with π rounded (3.1416?) or with the wrong counts per revolution? multiply the column \
         by 2π/{span:.7}, or give it unwrapped",
        turn.scale,
        turn.scale.abs() / turn.sigma.max(f64::MIN_POSITIVE),
        turn.wraps,
        if turn.wraps == 1 { "" } else { "s" },
        span - core::f64::consts::TAU,
    )
}

/// The Earth-rate warning's last hint: a once-per-revolution error of the platform, which no
/// check of the record can tell from the Earth's signal. An encoder's eccentricity e reads as a
/// rate `e·ω·cos(α + p)` once a revolution, which the optimal method (removing the encoder's
/// rate from the gyro) takes as `cos β·e·ω` of signal: 1″ at 5 °/s moves the Earth-rate ratio
/// and the heading by up to 0.6% and 20′ together (the navigation-grade instrument's 1″ gives
/// 1.007 × on average, 1.0008 without its once-per-revolution errors). A base yawing at the
/// rotation frequency does the same: its rate, cos β times it on the gyro, is a line at the
/// signal's frequency (10″ of yaw at 1/72 Hz: the ratio 0.95, the navigation-grade heading 74′
/// off at 15σ), which neither the window nor the lines beside it can show.
const ONCE_PER_REVOLUTION: &str = "; or the platform's once-per-revolution errors are not \
     calibrated (an encoder's eccentricity, a rate ripple: `northfinder calibrate`), or the \
     base yaws at the rotation frequency (no window tells that from the Earth's signal): \
     these move the heading too";

/// Where the first run of stuck readings began, in words.
fn stuck_first(s: Stuck) -> String {
    match s.first {
        Some((line, channel, value)) => {
            format!("the first at line {line}, {channel}, reading {value}")
        }
        None => String::from("none"),
    }
}

impl fmt::Display for Warning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Warning::Duplicates { rows } => write!(
                f,
                "duplicates: {rows} row(s) repeated the row before them to the bit, their time \
                 too (a logger writing a row twice?): left out"
            ),
            Warning::Timing(t) => write!(
                f,
                "timing: {}, and the answer's σ with them: give the sampler's own times if it \
                 has them",
                t.text()
            ),
            Warning::UnsteadyTurn { residual } => write!(
                f,
                "turn: the encoder's angle strays {:.1}″ rms from a steady turn (a stall, a step \
                 of the spin's rate or a wobble faster than seven times a revolution): the gyro \
                 reads it, the solver's steady spin does not hold it, and the answer's σ counts \
                 what it leaks into the heading; check the platform's drive",
                residual / ARCSEC
            ),
            Warning::SwayAtTwice(sway) => write!(
                f,
                "base motion at twice the rotation frequency: {} at three times it ({}), as a \
                 base swaying at twice it makes, which puts as much at the rotation frequency \
                 itself, where no window tells it from the Earth's: the heading may be off by \
                 up to {:.1}′, more than half its σ; spin the platform at another rate (away \
                 from half the sway's frequency), or steady the base",
                match (sway.gyro.1 > 0.0, sway.accel.1 > 0.0) {
                    (true, true) => "the gyro and the accelerometer show a line",
                    (true, false) => "the gyro shows a line",
                    _ => "the accelerometer shows a line",
                },
                match (sway.gyro.1 > 0.0, sway.accel.1 > 0.0) {
                    (true, true) =>
                        format!("{:.0} and {:.0} of their σ", sway.gyro.0, sway.accel.0),
                    (true, false) => format!("{:.0} of its σ", sway.gyro.0),
                    _ => format!("{:.0} of its σ", sway.accel.0),
                },
                sway.heading() / northfinder_core::units::ARCMIN
            ),
            Warning::GyroTrend { trend, heading } => write!(
                f,
                "gyro trend: the gyro's mean drifted during the revolutions solved ({:.0} of its \
                 σ: a bias drifting, or the vehicle turning at a changing rate), which leaks \
                 up to {:.1}′ into the heading, more than half its σ: solve with \
                 --linear-drift (by the sine or the optimal method)",
                trend.slope.abs() / trend.sigma.max(f64::MIN_POSITIVE),
                heading / northfinder_core::units::ARCMIN
            ),
            Warning::VehicleTurned(t) => write!(
                f,
                "heading: the gyro's once-per-revolution signal turned {:+.3}° against the \
                 accelerometer's during the revolutions solved ({:.0} of its σ): the vehicle \
                 turned (the encoder, on it, cannot see that), and no one heading fits the \
                 record: the answer may be off by more than its σ; solve a record taken with the \
                 vehicle still",
                t.angle / DEG,
                t.angle.abs() / t.sigma.max(f64::MIN_POSITIVE)
            ),
            Warning::EncoderTurn(turn) => turn_text(
                f,
                turn,
                "encoder: its",
                ", and the heading may be off by more than its σ",
            ),
            Warning::CoarseEncoder { repeats, rows } => write!(
                f,
                "encoder: {repeats} of {rows} rows ({:.0}%) repeat the reading before them: its \
                 count is coarser than the platform's turn in a sample, and its rounding does \
                 not average out: the gyro drift is biased and the heading carries an error its \
                 σ leaves out; use an encoder with more counts a revolution than there are \
                 samples a revolution",
                100.0 * repeats as f64 / rows.max(1) as f64
            ),
            Warning::AtRotation { ratio } => write!(
                f,
                "noise at the rotation frequency: the gyro's once-per-revolution signal wanders \
                 from one revolution to the next {ratio:.1} × as much as the noise beside the \
                 rotation frequency would make it: the base yaws (or moves) near the rotation \
                 frequency, which the gyro reads as it reads the Earth's rate; the σ counts it, \
                 and spinning the platform at another rate, steadying the base in yaw or a \
                 longer record would shrink it"
            ),
            Warning::BaseMotion { ratio } => write!(
                f,
                "base motion: the gyro's noise near the rotation frequency is {ratio:.1} × \
                 its white noise: the vehicle sways or vibrates (or the platform's rate \
                 ripples) into the lock-in's window beyond what its taper rejects; the σ \
                 counts it, and a steadier base, a longer record (leakage falls as 1/T, white \
                 noise as 1/√T) or the triad's three gyros would shrink it"
            ),
            Warning::CalibrationRate { rate, campaign } => write!(
                f,
                "calibration: its campaign spun at {:.3} °/s only and this record at {:.3} °/s, \
                 where its spin terms (the scale and the lock-in, measured as one) do not hold: \
                 the gyro drift carries the difference; calibrate with positions at two rates",
                campaign / DEG,
                rate / DEG
            ),
            Warning::CoarsePulses { pulse } => write!(
                f,
                "gyro: its increments are whole pulses of {:.2}″, coarser than the {:.0}″ whose \
                 rounding the σ is known to hold: an undithered counter's rounding falls in a \
                 pattern set by the spin, not as noise, and the heading may be off by more than \
                 its σ; use a dithered gyro, or one with finer pulses",
                pulse / ARCSEC,
                PULSE_WARN / ARCSEC
            ),
            Warning::AtRest(resting) => {
                let span = |s: &super::rest::Span| {
                    format!("{} rows, t = {:.3}–{:.3} s", s.rows, s.from, s.to)
                };
                let ends: Vec<String> = [
                    resting
                        .leading
                        .map(|s| format!("at the start ({})", span(&s))),
                    resting
                        .trailing
                        .map(|s| format!("at the end ({})", span(&s))),
                ]
                .into_iter()
                .flatten()
                .collect();
                write!(
                    f,
                    "rest: the platform stood still {}, the encoder reading one angle: those \
                     rows are left out",
                    ends.join(" and ")
                )
            }
            Warning::Resampled {
                resampled,
                interval,
            } => {
                let ratio = resampled.interval / interval;
                let kept = ratio.round();
                write!(
                    f,
                    "sampling: from line {} on, the rows are {:.3} ms apart, not {:.3} ms as \
                     before: the logger's rate changed",
                    resampled.line,
                    resampled.interval * 1e3,
                    interval * 1e3
                )?;
                if kept >= 2.0 && (ratio - kept).abs() < 0.01 * kept {
                    write!(f, " (or it keeps one row in {kept:.0} from there)")?;
                }
                write!(
                    f,
                    "; the answer and its σ count the samples there are, each at its own time"
                )
            }
            Warning::Gaps { gaps, interval } => {
                let (longest, line) = gaps.longest.unwrap_or((0.0, 0));
                write!(
                    f,
                    "gaps: {} in the time column (longest {longest:.3} s before line {line}, \
                     {:.3} s in all, at a sampling interval of {:.3} ms); the answer and its σ \
                     count only the samples there are",
                    gaps.count,
                    gaps.total,
                    interval * 1e3
                )?;
                if gaps.held > 0 {
                    write!(
                        f,
                        "; after {} of them the gyro's increments held one sample's pulses, \
                         not the gap's (its pulses in the gap were not logged): the rate after \
                         each gap is taken across it",
                        gaps.held
                    )?;
                }
                Ok(())
            }
            Warning::Stuck(s) => write!(
                f,
                "stuck: {} row(s) in {} run(s) held a sensor reading stuck at one value far \
                 from the sensor's, the platform turning on ({}: a sensor's or logger's \
                 dropout): left out, as a gap (in an increment record the rows' pulses taken \
                 at the rate after them); check the sensor and the logger",
                s.rows,
                s.runs,
                stuck_first(s)
            ),
            Warning::EncoderSpikes(s) => {
                let (line, size, z) = s.worst.unwrap_or((0, 0.0, 0.0));
                write!(
                    f,
                    "encoder: {} reading(s) off the platform's turn and back on it within two \
                     rows (a read-out's glitch; the worst at line {line}, {:.4}° off, {z:.3e} × \
                     the encoder's scatter), each replaced by the turn the rows before it show: \
                     check the encoder's read-out",
                    s.count,
                    size.to_degrees()
                )
            }
            Warning::Outliers(o) => {
                let (line, channel, z) = o.worst.unwrap_or_default();
                let done = if o.repaired {
                    "replaced by their neighbours' mean"
                } else {
                    "left out"
                };
                write!(
                    f,
                    "outliers: {} row(s) whose readings jump out of their neighbours, {done} \
                     (the worst at line {line}, {channel}, {z:.3e} × the readings' \
                     scatter); check the logger",
                    o.count
                )
            }
            Warning::PhaseSlip {
                slip: Slip { scale, sigma },
                heading,
            } => write!(
                f,
                "phase slip: the accelerometer's once-per-revolution signal slips against the \
                 encoder's angle as an encoder scale off by {scale:+.2e} would make it ({:.0} of \
                 its σ; ≈ {:.1}′ of heading): check the encoder's counts per revolution, and \
                 that the vehicle did not move during the record",
                scale.abs() / sigma.max(f64::MIN_POSITIVE),
                heading / northfinder_core::units::ARCMIN
            ),
            Warning::Unterminated { line } => write!(
                f,
                "last line: line {line} ends without a line feed: if the file was cut short (or \
                 is still being written), its last value may be cut too; the row was used"
            ),
            Warning::CutShort { line } => write!(
                f,
                "last line: line {line} ends without a line feed, cut short (fewer fields than \
                 the header, or its last value not a number), as a logger stopped in the middle \
                 of writing it leaves it: the row was left out"
            ),
            Warning::Spin { ratio } => write!(
                f,
                "spin: the gyro's mean is {ratio:.4} × cos β·α̇ (expected 1 within 1%): a scale \
                 factor, skew or drift of that size? the drift estimate carries it"
            ),
            Warning::Gravity { ratio, heading } => write!(
                f,
                "gravity: the accelerometer saw {ratio:.5} × normal gravity (≈ {:+.0} µg): a \
                 scale factor, skew or bias of that size? A bias leaves the heading as it is; \
                 a scale factor or skew off by that share moves the tilt by it, and the \
                 heading by up to {:.3}′ (tan φ × the tilt's share): check the height \
                 (--height-m), the skew and the units, or calibrate the accelerometer",
                (ratio - 1.0) * STANDARD_GRAVITY / MICRO_G,
                heading / ARCMIN
            ),
            Warning::Hemisphere {
                ratio,
                sigma,
                latitude,
                given,
                azimuth,
                magnitude,
            } => {
                let deg = |a: f64| a / DEG;
                write!(
                    f,
                    "Earth rate: the gyro saw {ratio:.4} × the horizontal Earth rate latitude {:.3}° implies \
                     ({:.1} of its σ off 1), and the record fits each of these, whose headings \
                     differ: the gyro's scale or skew off (heading {:.3}°); ",
                    deg(latitude),
                    (ratio - 1.0).abs() / sigma.max(f64::MIN_POSITIVE),
                    deg(given)
                )?;
                if let Some((fitted, at)) = magnitude {
                    write!(
                        f,
                        "latitude {:.3}° (heading {:.3}°); ",
                        deg(fitted),
                        deg(at)
                    )?;
                }
                write!(
                    f,
                    "the other hemisphere, latitude {:.3}° (heading {:.3}°); a mirror image, \
                     the encoder and the gyro both counting the other way (a sign flipped on \
                     each?), both columns to be negated (heading {:.3}°). Check the latitude, \
                     the gyro's scale, and that the encoder's angle increases counter-clockwise \
                     seen from above",
                    deg(-latitude),
                    deg(azimuth),
                    deg(northfinder_core::angle::wrap_two_pi(
                        core::f64::consts::PI - azimuth
                    )),
                )
            }
            Warning::EarthRate {
                ratio,
                sigma,
                latitude,
            } => {
                write!(
                    f,
                    "Earth rate: the gyro saw {ratio:.4} × the horizontal Earth rate latitude \
                     {:.3}° implies ({:.1} of its σ off 1)",
                    latitude / DEG,
                    (ratio - 1.0).abs() / sigma.max(f64::MIN_POSITIVE)
                )?;
                let c = ratio * latitude.cos();
                if c <= 1.0 {
                    write!(
                        f,
                        "; it fits latitude ±{:.2}°: check the latitude, the skew, the gyro's \
                         scale and units",
                        c.acos() / DEG
                    )?;
                } else {
                    f.write_str(": check the latitude, the skew, the gyro's scale and units")?;
                }
                f.write_str(ONCE_PER_REVOLUTION)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use northfinder_core::earth::EARTH_RATE;
    use northfinder_core::lockin::Demodulated;
    use northfinder_core::solve::{solve, Demodulation, Noise, Problem, DEFAULT_MAX_TILT};
    use northfinder_core::{Geometry, Site};

    /// A level instrument facing north at 30° spinning at 5 °/s, its lock-in outputs by hand
    /// (DESIGN.md §3: level and facing north, W = (0, Ω cos φ, Ω sin φ), so the gyro's
    /// I = sin β·Ω cos φ, Q = 0, D = cos β·(ω + Ω sin φ); the accelerometer's I = Q = 0,
    /// D = g cos β), with the gyro's mean times `spin`, the accelerometer's readings times
    /// `gravity`, the gyro's I times `earth`, σ of I and Q `sigma`.
    fn assessed(
        spin: f64,
        gravity: f64,
        earth: f64,
        sigma: f64,
    ) -> Result<Vec<Warning>, Implausible> {
        assessed_beside(spin, gravity, earth, sigma, None)
    }

    /// [`assessed`] with the gyro's noise beside the rotation frequency `beside`.
    fn assessed_beside(
        spin: f64,
        gravity: f64,
        earth: f64,
        sigma: f64,
        beside: Option<f64>,
    ) -> Result<Vec<Warning>, Implausible> {
        assessed_at(spin, gravity, earth, sigma, beside, None)
    }

    /// [`assessed_beside`] with the demodulation's `at_rotation`.
    fn assessed_at(
        spin: f64,
        gravity: f64,
        earth: f64,
        sigma: f64,
        beside: Option<f64>,
        at_rotation: Option<f64>,
    ) -> Result<Vec<Warning>, Implausible> {
        let site = Site {
            latitude: 30f64.to_radians(),
            height: 0.0,
        };
        let geometry = Geometry::PAPER;
        let setup = Setup::new(site, geometry).unwrap();
        let (sb, cb) = geometry.gyro.skew.sin_cos();
        let rate = 5f64.to_radians();
        let (sp, cp) = site.latitude.sin_cos();
        let g = site.gravity();
        let demodulation = Demodulation {
            gyro: Demodulated {
                in_phase: earth * sb * EARTH_RATE * cp,
                quadrature: 0.0,
                mean: spin * cb * (rate + EARTH_RATE * sp),
            },
            accel: Demodulated {
                in_phase: 0.0,
                quadrature: 0.0,
                mean: gravity * g * cb,
            },
            mean_rate: rate,
            revolutions: 1,
            samples_used: 7200,
            gyro_noise: Noise {
                in_phase: sigma,
                quadrature: sigma,
            },
            gyro_white: beside,
            at_rotation,
            ..Demodulation::default()
        };
        let problem = Problem {
            site,
            geometry,
            max_tilt: DEFAULT_MAX_TILT,
        };
        let solution = solve(&problem, &demodulation).unwrap();
        let screened = Screened {
            interval: 0.01,
            rows: 7200,
            ..Screened::default()
        };
        check(
            &setup,
            GyroOutput::Rate,
            &solution,
            &screened,
            Default::default(),
        )
    }

    fn refused(r: Result<Vec<Warning>, Implausible>, needle: &str) {
        match r {
            Err(e) => assert!(e.to_string().contains(needle), "{e}"),
            Ok(w) => panic!("not refused ({needle}): {w:?}"),
        }
    }

    #[test]
    fn a_true_record_stands_without_warning() {
        assert_eq!(assessed(1.0, 1.0, 1.0, 1e-9).unwrap(), vec![]);
    }

    /// The σ (10⁻⁹ rad/s on I and Q here) against what the white noise would give: 2.9× silent,
    /// 3.1× warned with its ratio; not measured, silent.
    #[test]
    fn beside_thresholds() {
        let sigma = 1e-9;
        assert_eq!(
            assessed_beside(1.0, 1.0, 1.0, sigma, Some(sigma / 2.9)).unwrap(),
            vec![]
        );
        let w = assessed_beside(1.0, 1.0, 1.0, sigma, Some(sigma / 3.1)).unwrap();
        assert!(
            matches!(w[..], [Warning::BaseMotion { ratio }] if (ratio - 3.1).abs() < 1e-9),
            "{w:?}"
        );
        assert!(w[0].to_string().contains(
            "base motion: the gyro's noise near the rotation \
             frequency is 3.1 × its white noise"
        ));
        assert_eq!(assessed_beside(1.0, 1.0, 1.0, sigma, None).unwrap(), vec![]);
    }

    /// The noise at the rotation frequency over its neighbours': 1.9 silent, 2.1 warned and
    /// named.
    #[test]
    fn at_rotation_thresholds() {
        let sigma = 1e-9;
        let at = |r| assessed_at(1.0, 1.0, 1.0, sigma, Some(sigma), Some(r)).unwrap();
        assert_eq!(at(1.9), vec![]);
        let w = at(2.1);
        assert!(
            matches!(w[..], [Warning::AtRotation { ratio }] if (ratio - 2.1).abs() < 1e-12),
            "{w:?}"
        );
        assert!(w[0].to_string().starts_with(
            "noise at the rotation frequency: the gyro's once-per-revolution signal wanders \
             from one revolution to the next 2.1 ×"
        ));
    }

    /// The spin ratio: within 1% silent, 1–5% warned, beyond refused, the usual mistakes named.
    /// (The ratio is the gyro's mean over cos β·ω: here 1 + Ω sin φ/ω = 1 + 4.2·10⁻⁴ for the
    /// vertical Earth rate the mean holds too, within every threshold's margin.)
    #[test]
    fn spin_thresholds() {
        assert_eq!(assessed(1.009, 1.0, 1.0, 1e-9).unwrap(), vec![]);
        assert!(matches!(
            assessed(1.02, 1.0, 1.0, 1e-9).unwrap()[..],
            [Warning::Spin { .. }]
        ));
        assert!(assessed(1.049, 1.0, 1.0, 1e-9).is_ok());
        refused(assessed(1.051, 1.0, 1.0, 1e-9), "1.051");
        refused(assessed(-1.0, 1.0, 1.0, 1e-9), "sign is flipped");
        refused(
            assessed(0.01, 1.0, 1.0, 1e-9),
            "angle increments, not rates",
        );
        // At a sampler's interval a ratio of 1000 is the gyro's unit (a time column in ms
        // would read the samples 10 s apart: `trust.rs`'s "time in ms").
        refused(assessed(1000.0, 1.0, 1.0, 1e-9), "the gyro is in mrad/s");
        refused(
            assessed(180.0 / std::f64::consts::PI, 1.0, 1.0, 1e-9),
            "°/s",
        );
        refused(
            assessed(std::f64::consts::PI / 180.0, 1.0, 1.0, 1e-9),
            "degrees",
        );
        refused(assessed(0.0, 1.0, 1.0, 1e-9), "reads no spin");
    }

    /// |f|/g: within 0.2% silent, to 10% warned, beyond refused; g and mg named.
    #[test]
    fn gravity_thresholds() {
        assert_eq!(assessed(1.0, 1.0019, 1.0, 1e-9).unwrap(), vec![]);
        assert!(matches!(
            assessed(1.0, 1.005, 1.0, 1e-9).unwrap()[..],
            [Warning::Gravity { .. }]
        ));
        assert!(matches!(
            assessed(1.0, 1.099, 1.0, 1e-9).unwrap()[..],
            [Warning::Gravity { .. }]
        ));
        refused(assessed(1.0, 1.101, 1.0, 1e-9), "1.1010");
        refused(assessed(1.0, 1.0 / 9.80665, 1.0, 1e-9), "in g");
        refused(assessed(1.0, 1000.0 / 9.80665, 1.0, 1e-9), "in mg");
        refused(assessed(1.0, -1.0, 1.0, 1e-9), "sign is flipped");
        // Gravity taken out: the mean gone, the tilt's once-per-revolution part left (2.5° of
        // tilt: 0.0436 g).
        let removed = Implausible::Gravity {
            ratio: 0.0436,
            sign: 1.0,
            codes: false,
            along: 1e-5,
        };
        assert!(
            removed.to_string().contains("gravity taken out"),
            "{removed}"
        );
        let skewed = Implausible::Gravity {
            ratio: 0.0436,
            sign: 1.0,
            codes: false,
            along: 0.0436,
        };
        assert!(
            skewed
                .to_string()
                .contains("check the accelerometer's units"),
            "{skewed}"
        );
    }

    /// The Earth-rate ratio (its σ the heading's: here σ_I over the signal): warned beyond 0.2%
    /// and 5σ, refused outside 0.5–2, with the latitude it fits (cos φ' = ratio·cos 30°).
    #[test]
    fn earth_rate_thresholds() {
        let signal =
            northfinder_core::SensorAxis::PAPER.skew.sin() * EARTH_RATE * 30f64.to_radians().cos();
        // 0.3% off, σ 0.01% of the signal: warned, and the latitude it fits named.
        let w = assessed(1.0, 1.0, 1.003, 1e-4 * signal).unwrap();
        assert!(matches!(w[..], [Warning::EarthRate { .. }]), "{w:?}");
        let fits = (1.003 * 30f64.to_radians().cos()).acos().to_degrees();
        assert!(
            w[0].to_string().contains(&format!("±{fits:.2}°")),
            "{}",
            w[0]
        );
        // 0.3% off but σ 0.1% of it: within 5σ, silent; 0.15% off: below the floor, silent.
        assert_eq!(assessed(1.0, 1.0, 1.003, 1e-3 * signal).unwrap(), vec![]);
        assert_eq!(assessed(1.0, 1.0, 1.0015, 1e-6 * signal).unwrap(), vec![]);
        refused(
            assessed(1.0, 1.0, 2.1, 1e-9),
            "2.100 × the horizontal Earth rate",
        );
        refused(
            assessed(1.0, 1.0, 0.4, 1e-9),
            "0.400 × the horizontal Earth rate",
        );
    }
}
