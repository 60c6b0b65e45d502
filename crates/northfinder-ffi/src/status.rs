//! Status codes: the C face of the core's [`Error`], and of the C API's own refusals.

use core::ffi::{c_char, CStr};

use northfinder_core::error::{Quantity, Tilt};
use northfinder_core::Error;

/// What a call did: `NF_OK`, or why it refused. Codes are stable; new ones are only ever added.
///
/// 1-9 are misuse of the API, 10-19 a bad setup, 20-29 a bad sample, 30-39 a record that gives
/// no solution.
#[allow(non_camel_case_types)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(i32)]
pub enum nf_status {
    /// Success.
    NF_OK = 0,
    /// A pointer argument that must not be NULL was NULL.
    NF_ERR_NULL_POINTER = 1,
    /// The finder's storage is not aligned for an `nf_finder`.
    NF_ERR_MISALIGNED = 2,
    /// The finder was never set up by `nf_finder_init` (or its storage was overwritten).
    NF_ERR_NOT_INITIALIZED = 3,
    /// A sample was pushed after `nf_finish`: set the finder up again to start a new record.
    NF_ERR_FINISHED = 4,
    /// `nf_setup.method` is none of the `NF_METHOD_*` values.
    NF_ERR_BAD_METHOD = 10,
    /// The latitude is beyond +-89 degrees (or not a number).
    NF_ERR_LATITUDE_OUT_OF_RANGE = 11,
    /// The height is outside [-1000, 20000] m (or not a number).
    NF_ERR_HEIGHT_OUT_OF_RANGE = 12,
    /// A sensor's skew from the spin axis is outside (0, 90] degrees (or not a number).
    NF_ERR_SKEW_OUT_OF_RANGE = 13,
    /// A sensor's azimuth offset on the platform is not a finite number.
    NF_ERR_AZIMUTH_OFFSET_NOT_FINITE = 14,
    /// The tilt limit is outside (0, 90) degrees (or not a number).
    NF_ERR_TILT_LIMIT_OUT_OF_RANGE = 15,
    /// A sample's time is NaN or infinite.
    NF_ERR_TIME_NOT_FINITE = 20,
    /// A sample's encoder angle is NaN or infinite.
    NF_ERR_ENCODER_NOT_FINITE = 21,
    /// A sample's gyro reading is NaN or infinite.
    NF_ERR_GYRO_NOT_FINITE = 22,
    /// A sample's accelerometer reading is NaN or infinite.
    NF_ERR_ACCEL_NOT_FINITE = 23,
    /// A sample's time is not after the previous sample's.
    NF_ERR_TIME_NOT_INCREASING = 24,
    /// The encoder did not move since the previous sample.
    NF_ERR_ENCODER_STALLED = 25,
    /// The encoder turned against the direction of the record's first step.
    NF_ERR_ENCODER_REVERSED = 26,
    /// The encoder moved more than 45 degrees between two samples.
    NF_ERR_ENCODER_STEP_TOO_LARGE = 27,
    /// The record holds less than one whole revolution (so far).
    NF_ERR_TOO_FEW_REVOLUTIONS = 30,
    /// The platform's rate never settled: no steady part long enough for a solution.
    NF_ERR_RATE_NOT_STEADY = 31,
    /// The measured pitch is beyond the tilt limit, or the signal is not a tilt at all.
    NF_ERR_PITCH_OUT_OF_RANGE = 32,
    /// The measured roll is beyond the tilt limit, or the signal is not a tilt at all.
    NF_ERR_ROLL_OUT_OF_RANGE = 33,
    /// The gyro saw (almost) none of the Earth rate the latitude implies.
    NF_ERR_NO_EARTH_RATE = 34,
    /// A refusal of the core that this version of the C API has no code for.
    NF_ERR_OTHER = 39,
}

use nf_status::*;

/// Every status code, in the order of their values (for tests and tools).
pub(crate) const ALL: [nf_status; 25] = [
    NF_OK,
    NF_ERR_NULL_POINTER,
    NF_ERR_MISALIGNED,
    NF_ERR_NOT_INITIALIZED,
    NF_ERR_FINISHED,
    NF_ERR_BAD_METHOD,
    NF_ERR_LATITUDE_OUT_OF_RANGE,
    NF_ERR_HEIGHT_OUT_OF_RANGE,
    NF_ERR_SKEW_OUT_OF_RANGE,
    NF_ERR_AZIMUTH_OFFSET_NOT_FINITE,
    NF_ERR_TILT_LIMIT_OUT_OF_RANGE,
    NF_ERR_TIME_NOT_FINITE,
    NF_ERR_ENCODER_NOT_FINITE,
    NF_ERR_GYRO_NOT_FINITE,
    NF_ERR_ACCEL_NOT_FINITE,
    NF_ERR_TIME_NOT_INCREASING,
    NF_ERR_ENCODER_STALLED,
    NF_ERR_ENCODER_REVERSED,
    NF_ERR_ENCODER_STEP_TOO_LARGE,
    NF_ERR_TOO_FEW_REVOLUTIONS,
    NF_ERR_RATE_NOT_STEADY,
    NF_ERR_PITCH_OUT_OF_RANGE,
    NF_ERR_ROLL_OUT_OF_RANGE,
    NF_ERR_NO_EARTH_RATE,
    NF_ERR_OTHER,
];

impl nf_status {
    /// The status of a code, if it is one.
    pub fn from_code(code: i32) -> Option<Self> {
        ALL.into_iter().find(|s| *s as i32 == code)
    }

    /// The status's message: static, NUL-terminated, one line of ASCII.
    pub fn message(self) -> &'static CStr {
        match self {
            NF_OK => c"success",
            NF_ERR_NULL_POINTER => c"a required pointer argument is NULL",
            NF_ERR_MISALIGNED => c"the finder's storage is not aligned for an nf_finder",
            NF_ERR_NOT_INITIALIZED => {
                c"the finder was not set up by nf_finder_init (or its storage was overwritten)"
            }
            NF_ERR_FINISHED => {
                c"the record was finished: set the finder up again with nf_finder_init to start a new one"
            }
            NF_ERR_BAD_METHOD => {
                c"unknown method: use NF_METHOD_PAPER, NF_METHOD_SINE or NF_METHOD_OPTIMAL"
            }
            NF_ERR_LATITUDE_OUT_OF_RANGE => {
                c"latitude out of range: north finding needs |latitude| <= 89 degrees"
            }
            NF_ERR_HEIGHT_OUT_OF_RANGE => c"height out of range [-1000, 20000] m",
            NF_ERR_SKEW_OUT_OF_RANGE => c"sensor skew out of range (0, 90] degrees",
            NF_ERR_AZIMUTH_OFFSET_NOT_FINITE => c"a sensor's azimuth offset is not a finite number",
            NF_ERR_TILT_LIMIT_OUT_OF_RANGE => c"tilt limit out of range (0, 90) degrees",
            NF_ERR_TIME_NOT_FINITE => c"the sample's time is not a finite number",
            NF_ERR_ENCODER_NOT_FINITE => c"the sample's encoder angle is not a finite number",
            NF_ERR_GYRO_NOT_FINITE => c"the sample's gyro reading is not a finite number",
            NF_ERR_ACCEL_NOT_FINITE => c"the sample's accelerometer reading is not a finite number",
            NF_ERR_TIME_NOT_INCREASING => c"the sample's time does not increase",
            NF_ERR_ENCODER_STALLED => {
                c"the encoder did not move since the previous sample; the platform must spin steadily"
            }
            NF_ERR_ENCODER_REVERSED => {
                c"the encoder turned backwards; the platform must spin one way"
            }
            NF_ERR_ENCODER_STEP_TOO_LARGE => {
                c"the encoder moved more than 45 degrees between two samples"
            }
            NF_ERR_TOO_FEW_REVOLUTIONS => {
                c"the record holds less than one whole revolution of the platform"
            }
            NF_ERR_RATE_NOT_STEADY => {
                c"the platform's rate never settled long enough for a solution"
            }
            NF_ERR_PITCH_OUT_OF_RANGE => {
                c"pitch beyond the tilt limit, or an accelerometer signal larger than gravity allows"
            }
            NF_ERR_ROLL_OUT_OF_RANGE => {
                c"roll beyond the tilt limit, or an accelerometer signal larger than gravity allows"
            }
            NF_ERR_NO_EARTH_RATE => {
                c"the gyro measured almost none of the Earth rate the latitude implies"
            }
            NF_ERR_OTHER => c"the north finder refused its input (no C status code for the reason)",
        }
    }

    /// The message as a C pointer.
    pub fn message_ptr(self) -> *const c_char {
        self.message().as_ptr()
    }
}

/// The message of a code that is no status.
pub(crate) const UNKNOWN: &CStr = c"unknown status code";

/// The status of a refusal of the core, with the quantity it concerns (SI; NaN when none).
pub(crate) fn of_error(error: &Error) -> (nf_status, f64) {
    match *error {
        Error::NonFinite { quantity, .. } => (
            match quantity {
                Quantity::Time => NF_ERR_TIME_NOT_FINITE,
                Quantity::Encoder => NF_ERR_ENCODER_NOT_FINITE,
                Quantity::Gyro => NF_ERR_GYRO_NOT_FINITE,
                Quantity::Accel => NF_ERR_ACCEL_NOT_FINITE,
                _ => NF_ERR_OTHER,
            },
            f64::NAN,
        ),
        Error::TimeNotIncreasing { .. } => (NF_ERR_TIME_NOT_INCREASING, f64::NAN),
        Error::EncoderStalled { .. } => (NF_ERR_ENCODER_STALLED, f64::NAN),
        Error::EncoderReversed { .. } => (NF_ERR_ENCODER_REVERSED, f64::NAN),
        Error::EncoderStepTooLarge { step, .. } => (NF_ERR_ENCODER_STEP_TOO_LARGE, step),
        Error::TooFewRevolutions { revolutions, .. } => (NF_ERR_TOO_FEW_REVOLUTIONS, revolutions),
        Error::RateNotSteady { time, .. } => (NF_ERR_RATE_NOT_STEADY, time),
        Error::TiltOutOfRange { tilt, sine, .. } => (
            match tilt {
                Tilt::Pitch => NF_ERR_PITCH_OUT_OF_RANGE,
                Tilt::Roll => NF_ERR_ROLL_OUT_OF_RANGE,
                _ => NF_ERR_OTHER,
            },
            sine,
        ),
        Error::NoEarthRate { ratio } => (NF_ERR_NO_EARTH_RATE, ratio),
        Error::LatitudeOutOfRange { latitude } => (NF_ERR_LATITUDE_OUT_OF_RANGE, latitude),
        Error::HeightOutOfRange { height } => (NF_ERR_HEIGHT_OUT_OF_RANGE, height),
        Error::SkewOutOfRange { skew } => (NF_ERR_SKEW_OUT_OF_RANGE, skew),
        _ => (NF_ERR_OTHER, f64::NAN),
    }
}
