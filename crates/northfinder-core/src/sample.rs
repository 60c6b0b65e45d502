//! One instant of the instrument's output, and the checks a stream of them must pass.

use crate::angle::short;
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

/// The largest backward travel of the encoder from the furthest it has turned that counts as its
/// noise (a noisy or jittered encoder, sampled faster than it steps, steps back now and then):
/// 2°. A platform that turns back by more is refused.
pub const MAX_BACK: f64 = 2.0 * crate::units::DEG;

/// The spin's direction is taken once the encoder has travelled this far from its first reading,
/// one way (1°, ten times the noisiest encoder a scenario may have), or after
/// [`DIRECTION_ROWS`] rows.
pub const DIRECTION_AFTER: f64 = crate::units::DEG;

/// The rows after which the direction is taken from the travel so far, however short.
pub const DIRECTION_ROWS: usize = 64;

/// The largest encoder reading accepted, rad: 10⁹ (160 million turns unwrapped), where an f64
/// still resolves 10⁻⁷ rad; beyond it a reading is no angle (a logger's glitch, `1e300`).
pub const MAX_ENCODER: f64 = 1e9;

/// Consecutive rows of an unchanged encoder reading that count as its resolution (a coarse
/// encoder at a slow spin repeats its reading for as many rows as a count takes): more is a
/// stopped platform or a stale encoder, refused.
pub const MAX_STILL: u32 = 1000;

/// The checks every stream of samples must pass, row by row: finite values, time increasing,
/// and an encoder that moves one way, by at most [`crate::finder::MAX_STEP`] between rows (taken
/// the short way round, so wrapped and unwrapped encoders are alike), without turning back by
/// more than [`MAX_BACK`] from the furthest it has been, nor standing still for more than
/// [`MAX_STILL`] rows. The one home of those rules, for the north finder and the increment
/// converter.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Checks {
    /// The previous row's time and encoder reading.
    last: Option<(f64, f64)>,
    /// +1 or −1 once known, 0 before.
    direction: f64,
    /// The signed sum of the steps since the first row, rad.
    travel: f64,
    /// The furthest `direction·travel` has been.
    peak: f64,
    /// Rows checked, and consecutive rows of an unchanged encoder.
    rows: usize,
    still: u32,
}

impl Checks {
    /// Checks that have seen no row.
    pub const fn new() -> Self {
        Self {
            last: None,
            direction: 0.0,
            travel: 0.0,
            peak: 0.0,
            rows: 0,
            still: 0,
        }
    }

    /// The spin's direction: +1, −1, or 0 until it is known (see [`DIRECTION_AFTER`]).
    pub fn direction(&self) -> f64 {
        self.direction
    }

    /// Checks row `index`; returns its encoder step from the previous row, the short way round
    /// (`None` for the first row).
    #[inline]
    pub fn check(&mut self, s: &Sample, index: usize) -> Result<Option<f64>, Error> {
        // The usual row, in one branch: finite, later, and a step the short way in the spin's
        // direction no larger than the limit (which is below π, so the raw difference is the
        // step; a non-finite encoder fails the bounds), the encoder at its furthest. Anything
        // else goes through the rules one by one, to name what is wrong.
        if let Some((time, encoder)) = self.last {
            let d = s.encoder - encoder;
            let forward = d * self.direction;
            let finite = s.time.is_finite() & s.gyro.is_finite() & s.accel.is_finite();
            let ahead = self.direction * self.travel >= self.peak;
            let sane = s.encoder.abs() <= MAX_ENCODER;
            if finite & sane & (s.time > time) & (forward > 0.0) & (forward <= MAX_STEP) & ahead {
                self.last = Some((s.time, s.encoder));
                self.travel += d;
                self.peak = self.direction * self.travel;
                self.still = 0;
                self.rows += 1;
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
        if s.encoder.abs() > MAX_ENCODER {
            return Err(Error::EncoderOutOfRange {
                index,
                value: s.encoder,
            });
        }
        let step = match self.last {
            None => None,
            Some((time, encoder)) => {
                if s.time <= time {
                    return Err(Error::TimeNotIncreasing { index });
                }
                let d = short(s.encoder - encoder);
                if d.abs() > MAX_STEP {
                    return Err(Error::EncoderStepTooLarge { index, step: d });
                }
                if d == 0.0 {
                    self.still += 1;
                    if self.still > MAX_STILL {
                        return Err(Error::EncoderStalled { index });
                    }
                } else {
                    self.still = 0;
                }
                self.travel += d;
                if self.direction == 0.0
                    && (self.travel.abs() >= DIRECTION_AFTER
                        || (self.rows + 1 >= DIRECTION_ROWS && self.travel != 0.0))
                {
                    self.direction = self.travel.signum();
                }
                if self.direction != 0.0 {
                    let progress = self.direction * self.travel;
                    if progress < self.peak - MAX_BACK {
                        return Err(Error::EncoderReversed { index });
                    }
                    self.peak = self.peak.max(progress);
                }
                Some(d)
            }
        };
        self.last = Some((s.time, s.encoder));
        self.rows += 1;
        Ok(step)
    }
}
