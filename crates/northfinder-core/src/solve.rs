//! The attitude and drift solution from the demodulated channels (DESIGN.md §4).
//!
//! The accelerometer's sinusoid gives the tilt, then the gyro's the heading:
//!
//! ```text
//! θ = asin( I_a / (g·sin β_a) )            γ = asin( Q_a / (g·sin β_a·cos θ) )
//! W_y = I_g / sin β_g                      W_x = −Q_g / sin β_g
//! cos ψ = (W_y − Ω sin φ · sθ) / (Ω cos φ · cθ)
//! sin ψ = [ (W_x + Ω sin φ · sγ cθ) / (Ω cos φ) − sγ sθ · cos ψ ] / cγ
//! A = (−atan2(sin ψ, cos ψ)) mod 2π
//! b_g = D_g − cos β_g·(W_z + mean α̇)       b_a = D_a − g·cos β_a·cγ cθ
//! ```
//!
//! atan2's quadrant logic with the wrap to [0, 2π) is the paper's eight-case truth table.

use crate::angle::wrap_two_pi;
use crate::attitude::Attitude;
use crate::earth::{Site, EARTH_RATE};
use crate::error::{Error, Tilt};
use crate::lockin::Demodulated;
use crate::sensor::SensorAxis;
use crate::units::DEG;

/// The largest |latitude| at which a heading is offered: 89°. Beyond it the horizontal Earth rate
/// (∝ cos φ) is so small that the heading's σ grows without bound (DESIGN.md §5).
pub const MAX_LATITUDE: f64 = 89.0 * DEG;

/// The lowest height accepted, m: below the Dead Sea shore with margin.
pub const MIN_HEIGHT: f64 = -1000.0;
/// The highest height accepted, m: the normal-gravity formula is a near-surface one.
pub const MAX_HEIGHT: f64 = 20_000.0;

/// The default tilt limit: 30°. The paper's instrument stands on a vehicle base; a larger tilt means
/// a wrong setup, and the solution's sensitivity to errors grows as 1/cos γ.
pub const DEFAULT_MAX_TILT: f64 = 30.0 * DEG;

/// The sensors' geometry as the solver needs it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    /// The gyro's sensitive axis.
    pub gyro: SensorAxis,
    /// The accelerometer's sensitive axis.
    pub accel: SensorAxis,
}

impl Geometry {
    /// Both sensors on the paper's axis.
    pub const PAPER: Self = Self {
        gyro: SensorAxis::PAPER,
        accel: SensorAxis::PAPER,
    };
}

/// Checks a site and a geometry before any data are processed.
pub fn check_setup(site: &Site, geometry: &Geometry) -> Result<(), Error> {
    if !site.latitude.is_finite() || site.latitude.abs() > MAX_LATITUDE {
        return Err(Error::LatitudeOutOfRange {
            latitude: site.latitude,
        });
    }
    if !(site.height.is_finite() && (MIN_HEIGHT..=MAX_HEIGHT).contains(&site.height)) {
        return Err(Error::HeightOutOfRange {
            height: site.height,
        });
    }
    for skew in [geometry.gyro.skew, geometry.accel.skew] {
        if !skew.is_finite() || skew <= 0.0 || skew > 90.0 * DEG {
            return Err(Error::SkewOutOfRange { skew });
        }
    }
    Ok(())
}

/// Pitch and roll from the accelerometer's lock-in:
/// `θ = asin(I_a/(g sin β))`, `γ = asin(Q_a/(g sin β cos θ))`.
pub fn tilt(
    accel: &Demodulated,
    axis: &SensorAxis,
    gravity: f64,
    max_tilt: f64,
) -> Result<(f64, f64), Error> {
    let amplitude = gravity * libm::sin(axis.skew);
    let pitch = bounded_asin(accel.in_phase / amplitude, Tilt::Pitch, max_tilt)?;
    let roll = bounded_asin(
        accel.quadrature / (amplitude * libm::cos(pitch)),
        Tilt::Roll,
        max_tilt,
    )?;
    Ok((pitch, roll))
}

fn bounded_asin(sine: f64, tilt: Tilt, limit: f64) -> Result<f64, Error> {
    if sine.is_finite() && sine.abs() <= libm::sin(limit) {
        Ok(libm::asin(sine))
    } else {
        Err(Error::TiltOutOfRange { tilt, sine, limit })
    }
}

/// The heading part of a solution.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Heading {
    /// Azimuth A in [0, 2π), rad.
    pub azimuth: f64,
    /// |(cos ψ, sin ψ)| as measured before normalisation: 1 when the gyro saw exactly the
    /// horizontal Earth rate that the latitude implies. Far from 1 points at a wrong latitude,
    /// gyro scale, skew or record units.
    pub earth_rate_ratio: f64,
}

/// The azimuth from the gyro's lock-in, given the tilt.
pub fn heading(
    gyro: &Demodulated,
    axis: &SensorAxis,
    site: &Site,
    pitch: f64,
    roll: f64,
) -> Heading {
    let sb = libm::sin(axis.skew);
    let (w_y, w_x) = (gyro.in_phase / sb, -gyro.quadrature / sb);
    let (sphi, cphi) = libm::sincos(site.latitude);
    let (st, ct) = libm::sincos(pitch);
    let (sg, cg) = libm::sincos(roll);
    let (vertical, horizontal) = (EARTH_RATE * sphi, EARTH_RATE * cphi);
    let cos_psi = (w_y - vertical * st) / (horizontal * ct);
    let sin_psi = ((w_x + vertical * sg * ct) / horizontal - sg * st * cos_psi) / cg;
    let psi = libm::atan2(sin_psi, cos_psi);
    Heading {
        azimuth: wrap_two_pi(-psi),
        earth_rate_ratio: libm::hypot(sin_psi, cos_psi),
    }
}

/// The gyro's constant drift `b_g = D_g − cos β·(W_z + mean α̇)`, with W_z, the vertical body
/// component of Earth rate, from the solved attitude. rad/s.
pub fn gyro_drift(
    gyro: &Demodulated,
    axis: &SensorAxis,
    site: &Site,
    attitude: &Attitude,
    mean_rate: f64,
) -> f64 {
    let w_z = attitude.nav_to_body().apply(site.earth_rate()).z;
    gyro.mean - libm::cos(axis.skew) * (w_z + mean_rate)
}

/// The accelerometer's constant bias `b_a = D_a − g·cos β·cγ·cθ`, m/s².
pub fn accel_bias(
    accel: &Demodulated,
    axis: &SensorAxis,
    gravity: f64,
    pitch: f64,
    roll: f64,
) -> f64 {
    accel.mean - gravity * libm::cos(axis.skew) * libm::cos(roll) * libm::cos(pitch)
}

/// Everything the lock-in stage hands to the solver.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Demodulation {
    /// The gyro channel's lock-in output.
    pub gyro: Demodulated,
    /// The accelerometer channel's lock-in output.
    pub accel: Demodulated,
    /// Mean platform rate α̇ over the revolutions used (angle-weighted, as in D_g), rad/s.
    pub mean_rate: f64,
    /// Whole revolutions used.
    pub revolutions: u32,
    /// Samples whose arcs lie in the revolutions used.
    pub samples_used: usize,
    /// Index in the record of the first sample used: where the platform's rate was found steady.
    pub first_sample: usize,
    /// Time of the first sample used, s.
    pub start_time: f64,
    /// The noise on the gyro channel's I and Q (1σ), as estimated from the record.
    pub gyro_noise: Noise,
    /// The noise on the accelerometer channel's I and Q (1σ).
    pub accel_noise: Noise,
    /// The σ on the gyro's I and Q (the RMS of the two) that its sample-to-sample scatter
    /// would give were its noise white: what the σ would be without the noise near the rotation
    /// frequency that is not the sensor's white noise (a vehicle's sway or vibration through the
    /// window, a rippling platform). None where [`Demodulation::gyro_noise`] is itself the
    /// white-noise σ (another's readings solved on a traced run, a static record).
    pub gyro_white: Option<f64>,
    /// The channels' lines at three times the rotation frequency, against their other
    /// harmonics' noise ([`crate::beside::Solved::line`]): a base swaying at twice the rotation
    /// frequency puts one as strong into the signal, which no window tells from the Earth's.
    /// None where the side fit is not made.
    pub third: Option<crate::beside::Third>,
    /// The lock-ins' window ([`crate::window`]).
    pub window: crate::window::Window,
    /// How far the encoder's angle strays from a steady turn: the rms residual of its fit
    /// (offset, slope and the harmonics 1…7 of the angle, [`crate::finder::EncoderFit`]), rad.
    /// An encoder's noise and counts make it a fraction of an arcsecond; a platform that stalls
    /// or steps its rate for a moment, which the gyro reads and the steady spin the solver
    /// takes out does not hold, makes it degrees. None where no encoder fit is made.
    pub turn_residual: Option<f64>,
    /// How many times the noise beside the rotation frequency the gyro's noise at the rotation
    /// frequency itself is (a ratio of σ), where the revolutions' spread stood above the side
    /// fit's level beyond chance and set the gyro's σ alone ([`crate::spread::combine`]): a
    /// base yawing near the rotation frequency, whose rate the gyro reads as the Earth's and
    /// nothing beside it shows. None elsewhere.
    pub at_rotation: Option<f64>,
}

impl Demodulation {
    /// The gyro's σ on I and Q (their RMS) over what its white noise alone would give,
    /// `√((σ_I² + σ_Q²)/2)/σ_white` ([`Demodulation::gyro_white`]): about 1 on a still base
    /// (1.093 on average with the σ's coverage factor), far above where a vehicle's motion
    /// reaches the heading; None where it is not measured.
    pub fn base_motion_ratio(&self) -> Option<f64> {
        let n = &self.gyro_noise;
        let sigma = libm::hypot(n.in_phase, n.quadrature) / core::f64::consts::SQRT_2;
        self.gyro_white
            .filter(|&white| white > 0.0)
            .map(|white| sigma / white)
    }
}

/// The 1σ noise on a channel's in-phase and quadrature parts (the channel's unit).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Noise {
    /// σ of I.
    pub in_phase: f64,
    /// σ of Q.
    pub quadrature: f64,
}

/// A solution's 1σ uncertainty, rad.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Uncertainty {
    /// σ of the azimuth.
    pub azimuth: f64,
    /// σ of the pitch.
    pub pitch: f64,
    /// σ of the roll.
    pub roll: f64,
}

/// The uncertainty that the channels' noise gives the attitude, by linearising the solver:
///
/// - pitch `θ = asin(I_a/(g sin β))`: `σ_θ = σ(I_a)/(g sin β·cos θ)`;
///   roll `γ = asin(Q_a/(g sin β·cos θ))`: `σ_γ = σ(Q_a)/(g sin β·cos θ·cos γ)`;
/// - azimuth, from `ψ = atan2(W_x', W_y')` with `W_y = I_g/sin β`, `W_x = −Q_g/sin β` and the tilt's
///   vertical-rate terms removed: `δA = (sin ψ·δI_g + cos ψ·δQ_g)/(Ω cos φ·sin β)
///   − tan φ·(sin ψ·δθ + cos ψ·δγ)` (ψ = −A), so
///   `σ_A² = (sin²ψ·σ(I_g)² + cos²ψ·σ(Q_g)²)/(Ω cos φ·sin β)² + tan²φ·(sin²ψ·σ_θ² + cos²ψ·σ_γ²)`.
///
/// As good as the channels' noise figures. The north finder's are the noise beside the rotation
/// frequency ([`crate::beside`]: the channels' residual power at 2–7 times it, whatever its
/// colour, 12 degrees of freedom, times the coverage factor), carried through the lock-in's
/// weights, at every length; for the paper's square waves never below the white-noise estimate
/// (second differences of the readings), which sees the whole band their harmonics see.
pub fn uncertainty(
    problem: &Problem,
    demodulation: &Demodulation,
    attitude: &Attitude,
) -> Uncertainty {
    let Problem { site, geometry, .. } = problem;
    let (gn, an) = (&demodulation.gyro_noise, &demodulation.accel_noise);
    let amplitude = site.gravity() * libm::sin(geometry.accel.skew);
    let (ct, cg) = (libm::cos(attitude.pitch), libm::cos(attitude.roll));
    let pitch = an.in_phase / (amplitude * ct);
    let roll = an.quadrature / (amplitude * ct * cg);
    let (sp, cp) = libm::sincos(-attitude.azimuth);
    let signal = site.horizontal_earth_rate() * libm::sin(geometry.gyro.skew);
    let from_gyro =
        (sp * gn.in_phase) * (sp * gn.in_phase) + (cp * gn.quadrature) * (cp * gn.quadrature);
    let t = libm::tan(site.latitude);
    let from_tilt = t * t * ((sp * pitch) * (sp * pitch) + (cp * roll) * (cp * roll));
    Uncertainty {
        azimuth: libm::sqrt(from_gyro / (signal * signal) + from_tilt),
        pitch,
        roll,
    }
}

/// A whole solution: attitude, constant drifts and what they were computed from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Solution {
    /// The vehicle's attitude.
    pub attitude: Attitude,
    /// Gyro constant drift, rad/s.
    pub gyro_drift: f64,
    /// Accelerometer constant bias, m/s².
    pub accel_bias: f64,
    /// See [`Heading::earth_rate_ratio`].
    pub earth_rate_ratio: f64,
    /// Its 1σ uncertainty, estimated from the record ([`uncertainty`]).
    pub sigma: Uncertainty,
    /// The lock-in outputs the solution was computed from.
    pub demodulation: Demodulation,
}

/// Inputs of [`solve`] besides the demodulated channels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Problem {
    /// The site.
    pub site: Site,
    /// The sensors' geometry.
    pub geometry: Geometry,
    /// Largest accepted |pitch| and |roll|, rad.
    pub max_tilt: f64,
}

/// Solves attitude and drifts from the lock-in outputs.
pub fn solve(problem: &Problem, demodulation: &Demodulation) -> Result<Solution, Error> {
    let Problem {
        site,
        geometry,
        max_tilt,
    } = problem;
    let (gyro, accel) = (&demodulation.gyro, &demodulation.accel);
    let g = site.gravity();
    let (pitch, roll) = tilt(accel, &geometry.accel, g, *max_tilt)?;
    let h = heading(gyro, &geometry.gyro, site, pitch, roll);
    let attitude = Attitude {
        azimuth: h.azimuth,
        pitch,
        roll,
    };
    Ok(Solution {
        attitude,
        gyro_drift: gyro_drift(
            gyro,
            &geometry.gyro,
            site,
            &attitude,
            demodulation.mean_rate,
        ),
        accel_bias: accel_bias(accel, &geometry.accel, g, pitch, roll),
        earth_rate_ratio: h.earth_rate_ratio,
        sigma: uncertainty(problem, demodulation, &attitude),
        demodulation: *demodulation,
    })
}
