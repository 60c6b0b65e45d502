//! The core's typed errors.

use core::fmt;

/// Which value of a sample a problem concerns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Quantity {
    /// The sample's time.
    Time,
    /// The encoder angle.
    Encoder,
    /// The gyro reading.
    Gyro,
    /// The accelerometer reading.
    Accel,
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Quantity::Time => "time",
            Quantity::Encoder => "encoder angle",
            Quantity::Gyro => "gyro reading",
            Quantity::Accel => "accelerometer reading",
        })
    }
}

/// Which attitude angle a problem concerns.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Tilt {
    /// Pitch θ.
    Pitch,
    /// Roll γ.
    Roll,
}

/// Why the north finder refused its input or its answer. `index` is the 0-based sample index.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// A value is NaN or infinite.
    NonFinite {
        /// Sample index.
        index: usize,
        /// Which value.
        quantity: Quantity,
    },
    /// A sample's time is not after the previous sample's.
    TimeNotIncreasing {
        /// Sample index.
        index: usize,
    },
    /// The encoder did not move for more than [`crate::sample::MAX_STILL`] samples.
    EncoderStalled {
        /// Sample index.
        index: usize,
    },
    /// The encoder turned back by more than [`crate::sample::MAX_BACK`] from its furthest.
    EncoderReversed {
        /// Sample index.
        index: usize,
    },
    /// The encoder reading is beyond [`crate::sample::MAX_ENCODER`]: no angle.
    EncoderOutOfRange {
        /// Sample index.
        index: usize,
        /// The reading, rad.
        value: f64,
    },
    /// The encoder moved more than [`crate::finder::MAX_STEP`] between two samples.
    EncoderStepTooLarge {
        /// Sample index.
        index: usize,
        /// The step, rad.
        step: f64,
    },
    /// The record holds less than one whole revolution.
    TooFewRevolutions {
        /// The revolutions it does hold (fractional).
        revolutions: f64,
        /// When the spin became steady, s, if the part before it was left out (a spin-up).
        steady_from: Option<f64>,
    },
    /// The platform's rate never settled: the record ended while it was still changing (a
    /// spin-up that did not finish, or a rate that wanders by more than the steadiness tolerance).
    RateNotSteady {
        /// The time of the last window whose rate disagreed with its predecessor's, s.
        time: f64,
        /// That disagreement, relative to the rate.
        change: f64,
    },
    /// A linear drift model was asked of a lock-in whose references are not sine and cosine.
    DriftModelNeedsSine,
    /// The samples do not determine the lock-in's outputs (their normal equations are
    /// singular: too few distinct encoder angles, or values out of any physical range).
    Undetermined,
    /// A static (index-and-dwell) record dwells at too few distinct positions.
    TooFewPositions {
        /// The distinct positions found.
        positions: usize,
    },
    /// At rest the gyro saw (almost) none of the Earth rate the latitude implies.
    NoEarthRate {
        /// The measured horizontal Earth rate over the expected one.
        ratio: f64,
    },
    /// The latitude is too close to a pole (or not a latitude): the horizontal Earth rate vanishes.
    LatitudeOutOfRange {
        /// The latitude, rad.
        latitude: f64,
    },
    /// The site's height is outside [`crate::solve::MIN_HEIGHT`], [`crate::solve::MAX_HEIGHT`].
    HeightOutOfRange {
        /// The height, m.
        height: f64,
    },
    /// A sensor's skew is outside (0, π/2].
    SkewOutOfRange {
        /// The skew, rad.
        skew: f64,
    },
    /// The measured tilt is beyond the configured limit, or the signal is not a tilt at all.
    TiltOutOfRange {
        /// Which angle.
        tilt: Tilt,
        /// The sine the lock-in measured for it (beyond ±1 means no tilt explains it).
        sine: f64,
        /// The configured limit, rad.
        limit: f64,
    },
}

impl Error {
    /// The 0-based index of the sample the error concerns, if it concerns one.
    pub fn index(&self) -> Option<usize> {
        match *self {
            Error::NonFinite { index, .. }
            | Error::TimeNotIncreasing { index }
            | Error::EncoderStalled { index }
            | Error::EncoderReversed { index }
            | Error::EncoderOutOfRange { index, .. }
            | Error::EncoderStepTooLarge { index, .. } => Some(index),
            _ => None,
        }
    }

    /// The same error about sample `index` instead (for callers that feed the finder a subset
    /// of their rows, and name the row they came from); errors about no sample are unchanged.
    pub fn with_index(self, index: usize) -> Self {
        match self {
            Error::NonFinite { quantity, .. } => Error::NonFinite { index, quantity },
            Error::TimeNotIncreasing { .. } => Error::TimeNotIncreasing { index },
            Error::EncoderStalled { .. } => Error::EncoderStalled { index },
            Error::EncoderReversed { .. } => Error::EncoderReversed { index },
            Error::EncoderStepTooLarge { step, .. } => Error::EncoderStepTooLarge { index, step },
            Error::EncoderOutOfRange { value, .. } => Error::EncoderOutOfRange { index, value },
            other => other,
        }
    }

    /// The problem without the sample index, for callers that name the sample their own way
    /// (a file's line, say).
    pub fn problem(&self) -> Problem<'_> {
        Problem(self)
    }
}

/// The message of an [`Error`] without its sample index: see [`Error::problem`].
#[derive(Clone, Copy, Debug)]
pub struct Problem<'a>(&'a Error);

impl fmt::Display for Problem<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use crate::units::DEG;
        match *self.0 {
            Error::NonFinite { quantity, .. } => {
                write!(f, "the {quantity} is not a finite number")
            }
            Error::TimeNotIncreasing { .. } => f.write_str("time does not increase"),
            Error::EncoderStalled { .. } => write!(
                f,
                "the encoder has not moved for {} samples; the platform must spin steadily",
                crate::sample::MAX_STILL + 1
            ),
            Error::EncoderReversed { .. } => write!(
                f,
                "the encoder turned back by more than {:.0}° from the furthest it had turned; \
                 the platform must spin one way",
                crate::sample::MAX_BACK / DEG
            ),
            Error::EncoderOutOfRange { value, .. } => write!(
                f,
                "the encoder reads {value:e} rad, no angle (at most {:e} rad, unwrapped)",
                crate::sample::MAX_ENCODER
            ),
            Error::EncoderStepTooLarge { step, .. } => write!(
                f,
                "the encoder moved {:.3}° in one sample (at most {:.1}° allowed)",
                step / DEG,
                crate::finder::MAX_STEP / DEG
            ),
            Error::TooFewRevolutions {
                revolutions,
                steady_from,
            } => {
                write!(
                    f,
                    "the record holds {revolutions:.4} revolutions of the platform"
                )?;
                if let Some(t) = steady_from {
                    write!(f, " after its spin became steady at t = {t:.3} s")?;
                }
                f.write_str("; at least one whole revolution is needed")
            }
            Error::RateNotSteady { time, change } => write!(
                f,
                "the platform's rate was still changing at t = {time:.3} s (by {change:.2e} of \
                 itself between windows) and the record ends before a steady part long enough \
                 for a solution"
            ),
            Error::DriftModelNeedsSine => f.write_str(
                "a linear drift can only be fitted with sine and cosine references (the sine or \
                 optimal method), not the paper's square waves",
            ),
            Error::Undetermined => f.write_str(
                "the samples do not determine the lock-in's outputs: their encoder angles or \
                 values cannot carry a once-per-revolution signal",
            ),
            Error::TooFewPositions { positions } => write!(
                f,
                "the record dwells at {positions} distinct position(s); a static north finder \
                 with one gyro needs at least 3 (two positions, 0°/180°, fix only the cosine's \
                 part: the heading is ±ψ)"
            ),
            Error::NoEarthRate { ratio } => write!(
                f,
                "at rest the gyro measured {ratio:.3} of the Earth rate the latitude implies: an \
                 RLG inside its lock-in band reads zero at rest, and no static method can find \
                 north with it"
            ),
            Error::LatitudeOutOfRange { latitude } => write!(
                f,
                "latitude {:.4}° is out of range: north finding needs |latitude| ≤ {:.0}°",
                latitude / DEG,
                crate::solve::MAX_LATITUDE / DEG
            ),
            Error::HeightOutOfRange { height } => write!(
                f,
                "height {height} m is out of range [{}, {}] m",
                crate::solve::MIN_HEIGHT,
                crate::solve::MAX_HEIGHT
            ),
            Error::SkewOutOfRange { skew } => write!(
                f,
                "sensor skew {:.4}° is out of range (0°, 90°]",
                skew / DEG
            ),
            Error::TiltOutOfRange { tilt, sine, limit } => {
                let name = match tilt {
                    Tilt::Pitch => "pitch",
                    Tilt::Roll => "roll",
                };
                if sine.is_finite() && sine.abs() < 1.0 {
                    write!(
                        f,
                        "{name} {:.3}° is beyond the ±{:.1}° this solution accepts",
                        libm::asin(sine) / DEG,
                        limit / DEG
                    )
                } else {
                    write!(
                        f,
                        "the accelerometer's {name} signal (sine {sine:.4}) is larger than gravity \
                         allows: check the sensor's skew, scale and the record's units"
                    )
                }
            }
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.index() {
            Some(index) => write!(f, "sample {index}: {}", self.problem()),
            None => write!(f, "{}", self.problem()),
        }
    }
}

impl core::error::Error for Error {}
