//! What a solve is told besides the record: the site, the sensors' geometry and the solver's
//! options.

use northfinder_core::finder::Config;
use northfinder_core::solve::{check_setup, DEFAULT_MAX_TILT};
use northfinder_core::window::Window;
use northfinder_core::{Error, Geometry, Site, Solution};

use crate::calibration::Calibration;
use crate::method::Method;
use crate::record::Channels;
use crate::SolveError;

/// The site, the sensors' nominal geometry and the solver's options: everything a record is
/// solved with besides its rows and the method.
///
/// For a triad record `geometry` is channel 1's; channel k's sensors are turned by 120°·(k − 1)
/// round the spin axis ([`crate::triad::channels`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Setup {
    /// Where the instrument stands.
    pub site: Site,
    /// The sensors' axes (channel 1's of a triad).
    pub geometry: Geometry,
    /// Largest accepted |pitch| and |roll|, rad ([`DEFAULT_MAX_TILT`] by default); beyond it a
    /// solution is refused.
    pub max_tilt: f64,
    /// Estimate a linear drift of each sensor jointly with its mean and the once-per-revolution
    /// signal ([`northfinder_core::lockin::Lockin::demodulate`] with its trend; the sine and optimal
    /// methods only).
    pub linear_drift: bool,
    /// The lock-ins' window ([`northfinder_core::window`]): None (the default) to keep, on
    /// every estimate, the one whose heading σ the record shows to be the smaller; the paper's
    /// method is always rectangular.
    pub window: Option<Window>,
    /// The instrument's calibration, applied to every answer ([`crate::calibration`]); None
    /// (the default) for the nominal instrument.
    pub calibration: Option<Calibration>,
}

/// The largest difference between the nominal skew a solve is told and the one its calibration
/// was made against, rad (0.01°: a skew written to fewer digits): within it the calibration is
/// re-referenced exactly ([`crate::calibration::Correction::referenced`]); beyond it the solve
/// is refused, for it is another instrument's.
pub const SKEW_TOLERANCE: f64 = 0.01 * northfinder_core::units::DEG;

impl Setup {
    /// A setup with the default options, checked: a latitude beyond ±89°, a height outside the
    /// normal-gravity formula's range or a skew outside (0°, 90°] is refused.
    pub fn new(site: Site, geometry: Geometry) -> Result<Self, Error> {
        check_setup(&site, &geometry)?;
        Ok(Self {
            site,
            geometry,
            max_tilt: DEFAULT_MAX_TILT,
            linear_drift: false,
            window: None,
            calibration: None,
        })
    }

    /// The north finder's configuration for `method` with the sensors of `geometry` (one
    /// channel's).
    pub fn config_for(&self, method: Method, geometry: Geometry) -> Result<Config, Error> {
        let mut config = Config::new(self.site, geometry, method.reference())?;
        config.spin_removal = method.removes_spin();
        config.problem.max_tilt = self.max_tilt;
        config.linear_drift = self.linear_drift;
        config.window = self.window;
        if self.linear_drift && !method.fits_linear_drift() {
            return Err(Error::DriftModelNeedsSine);
        }
        Ok(config)
    }

    /// The north finder's configuration for `method` (channel 1's sensors).
    pub fn config(&self, method: Method) -> Result<Config, Error> {
        self.config_for(method, self.geometry)
    }

    /// Whether this setup's calibration can be applied to records of `channels` solved by
    /// `method`: made against the same nominal skews, with a correction for the method, of
    /// one pair (a triad's channels are each their own instrument). Nothing to check without
    /// one.
    pub fn check_calibration(&self, method: Method, channels: Channels) -> Result<(), SolveError> {
        let Some(c) = &self.calibration else {
            return Ok(());
        };
        if channels == Channels::Triad {
            return Err(SolveError::CalibratedTriad);
        }
        let told = [self.geometry.gyro.skew, self.geometry.accel.skew];
        for (sensor, (&told, &made)) in ["gyro", "accelerometer"]
            .into_iter()
            .zip(told.iter().zip(&c.skews))
        {
            if (told - made).abs() > SKEW_TOLERANCE {
                return Err(SolveError::CalibrationSkew {
                    sensor,
                    told,
                    calibrated: made,
                });
            }
        }
        if c.correction(method).is_none() {
            return Err(SolveError::NotCalibrated { method });
        }
        Ok(())
    }

    /// `solution` with this setup's calibration applied ([`crate::calibration::Correction::apply`])
    /// for `method`; as it is without one.
    pub fn calibrated(&self, method: Method, solution: Solution) -> Result<Solution, SolveError> {
        let Some(c) = &self.calibration else {
            return Ok(solution);
        };
        let told = [self.geometry.gyro.skew, self.geometry.accel.skew];
        let correction = c
            .correction(method)
            .ok_or(SolveError::NotCalibrated { method })?
            .referenced(c.skews, told);
        let problem = self.config(method)?.problem;
        Ok(correction.apply(&problem, &solution)?)
    }

    /// Each channel's geometry: one, or the triad's three.
    pub fn channels(&self, channels: Channels) -> Vec<Geometry> {
        match channels {
            Channels::Pair => vec![self.geometry],
            Channels::Triad => crate::triad::channels(self.geometry),
        }
    }
}
