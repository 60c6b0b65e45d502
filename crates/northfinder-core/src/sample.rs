//! One instant of the instrument's output, and the checks a stream of them must pass.

use core::f64::consts::PI;

use crate::angle::wrap_pi;
use crate::error::{Error, Quantity};
use crate::finder::MAX_STEP;

/// One sample of the instrument: the encoder angle and each sensor's reading at the same instant.
///
/// All values are SI. `encoder` is the platform angle α as the encoder reports it, wrapped to
/// [0, 2π) or unwrapped (the north finder unwraps it); `gyro` is the gyro's rate reading (rad/s),
/// `accel` the accelerometer's specific-force reading (m/s²), both at `time`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub time: f64,
    /// Platform angle α from the encoder, rad.
    pub encoder: f64,
    /// Gyro reading, rad/s.
    pub gyro: f64,
    /// Accelerometer reading, m/s².
    pub accel: f64,
}

/// The checks every stream of samples must pass, row by row: finite values, time increasing,
/// and an encoder that moves between rows, one way, by at most [`crate::finder::MAX_STEP`]
/// (taken the short way round, so wrapped and unwrapped encoders are alike). The one home of
/// those rules, for the north finder and the increment converter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Checks {
    /// The previous row's time and encoder reading.
    last: Option<(f64, f64)>,
    /// +1 or −1 once the first step is known, 0 before.
    direction: f64,
}

impl Checks {
    /// Checks that have seen no row.
    pub const fn new() -> Self {
        Self {
            last: None,
            direction: 0.0,
        }
    }

    /// The spin's direction: +1, −1, or 0 before the second row.
    pub fn direction(&self) -> f64 {
        self.direction
    }

    /// Checks row `index`; returns its encoder step from the previous row, the short way round
    /// (`None` for the first row).
    #[inline]
    pub fn check(&mut self, s: &Sample, index: usize) -> Result<Option<f64>, Error> {
        // The usual row, in one branch: finite, later, and a step the short way in the spin's
        // direction no larger than the limit (which is below π, so the raw difference is the
        // step; a non-finite encoder fails the bounds). Anything else goes through the rules one by one, to name what is wrong.
        if let Some((time, encoder)) = self.last {
            let d = s.encoder - encoder;
            let forward = d * self.direction;
            let finite = s.time.is_finite() & s.gyro.is_finite() & s.accel.is_finite();
            if finite & (s.time > time) & (forward > 0.0) & (forward <= MAX_STEP) {
                self.last = Some((s.time, s.encoder));
                return Ok(Some(d));
            }
        }
        self.check_each(s, index)
    }

    /// [`Checks::check`], rule by rule.
    #[inline(never)]
    fn check_each(&mut self, s: &Sample, index: usize) -> Result<Option<f64>, Error> {
        for (value, quantity) in [
            (s.time, Quantity::Time),
            (s.encoder, Quantity::Encoder),
            (s.gyro, Quantity::Gyro),
            (s.accel, Quantity::Accel),
        ] {
            if !value.is_finite() {
                return Err(Error::NonFinite { index, quantity });
            }
        }
        let step = match self.last {
            None => None,
            Some((time, encoder)) => {
                if s.time <= time {
                    return Err(Error::TimeNotIncreasing { index });
                }
                let raw = s.encoder - encoder;
                // The difference itself when it is the short way already (an unwrapped
                // encoder), so that wrapping costs no round-off.
                let d = if -PI < raw && raw <= PI {
                    raw
                } else {
                    wrap_pi(raw)
                };
                if d == 0.0 {
                    return Err(Error::EncoderStalled { index });
                }
                if d.abs() > MAX_STEP {
                    return Err(Error::EncoderStepTooLarge { index, step: d });
                }
                if self.direction == 0.0 {
                    self.direction = d.signum();
                } else if d.signum() != self.direction {
                    return Err(Error::EncoderReversed { index });
                }
                Some(d)
            }
        };
        self.last = Some((s.time, s.encoder));
        Ok(step)
    }
}
