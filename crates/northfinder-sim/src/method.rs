//! The solution methods a user can choose, and solving a record of either gyro output.

use northfinder_core::increments::Midpoints;
use northfinder_core::{finder::Config, Error, NorthFinder, Reference, Sample, Solution};

use crate::record::GyroOutput;
use crate::scenario::Truth;

/// A north-finding method.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Method {
    /// The paper's: square-wave lock-in references switched at the encoder's multiples of 90°.
    Paper,
    /// The same lock-in with sine and cosine references.
    Sine,
    /// Sine and cosine references from the encoder angle, angle-domain weighting, the mean
    /// estimated jointly (it is orthogonal to both references over whole revolutions), and the
    /// encoder-measured `cos β·α̇` removed from the gyro before demodulation
    /// (`Config::spin_removal`): the least-squares estimator of the once-per-revolution signal,
    /// at the Cramér–Rao bound on white noise and deaf to the platform's rate ripple.
    Optimal,
    /// The paper's square-wave lock-in behind its band-pass pre-filter (its §4.3.1), centred on
    /// the rotation frequency measured from the encoder ([`crate::bandpass`]).
    PaperBandPass,
    /// Static N-position north finding on an index-and-dwell record (`[platform.index]`): the
    /// dwell means fitted by least squares ([`crate::indexed`]); the baseline to compare with.
    Indexed,
}

impl Method {
    /// Every method, in the order they are listed to users.
    pub const ALL: [Method; 5] = [
        Method::Paper,
        Method::PaperBandPass,
        Method::Sine,
        Method::Optimal,
        Method::Indexed,
    ];

    /// The lock-in methods for a spinning platform (those the error budget covers).
    pub const DYNAMIC: [Method; 3] = [Method::Paper, Method::Sine, Method::Optimal];

    /// The method's name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            Method::Paper => "paper",
            Method::Sine => "sine",
            Method::Optimal => "optimal",
            Method::PaperBandPass => "paper-bandpass",
            Method::Indexed => "indexed",
        }
    }

    /// The method of a name.
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == name)
    }

    /// The lock-in reference the method uses.
    pub fn reference(self) -> Reference {
        match self {
            Method::Paper | Method::PaperBandPass => Reference::Square,
            Method::Sine | Method::Optimal | Method::Indexed => Reference::Sine,
        }
    }

    /// The factor by which the method's azimuth σ on white gyro noise exceeds the Cramér–Rao
    /// bound: π/(2√2) for the paper's square wave (which spends power on its harmonics), 1 for
    /// the others (behind the band-pass the square wave sees only the fundamental).
    pub fn white_noise_factor(self) -> f64 {
        match self {
            Method::Paper => northfinder_core::bound::SQUARE_WAVE_PENALTY,
            _ => 1.0,
        }
    }

    /// The north finder's configuration for this method at `site` with `geometry` (default tilt
    /// limit), checked as [`Config::new`] checks it.
    pub fn config(
        self,
        site: northfinder_core::Site,
        geometry: northfinder_core::Geometry,
    ) -> Result<Config, Error> {
        let mut config = Config::new(site, geometry, self.reference())?;
        config.spin_removal = self == Method::Optimal;
        Ok(config)
    }

    /// Solves a stream of samples, whose `gyro` is a rate (rad/s), for the site and geometry of
    /// `truth`: [`Method::solve_output`] with [`GyroOutput::Rate`].
    pub fn solve(
        self,
        truth: &Truth,
        samples: impl IntoIterator<Item = Sample>,
    ) -> Result<Solution, Error> {
        self.solve_output(truth, samples, GyroOutput::Rate)
    }

    /// Solves a stream of samples whose `gyro` holds readings of the kind `output` (a rate or
    /// an angle increment) for the site and geometry of `truth`, with the default tilt limit.
    /// See [`run`] for what increments become and how errors name samples.
    pub fn solve_output(
        self,
        truth: &Truth,
        samples: impl IntoIterator<Item = Sample>,
        output: GyroOutput,
    ) -> Result<Solution, Error> {
        let config = self.config(truth.site, truth.geometry)?;
        self.run(config, samples, output)
    }

    /// Solves a whole stream of samples with `config` by this method: [`run`] for the dynamic
    /// methods, [`crate::indexed::solve`] for [`Method::Indexed`].
    pub fn run(
        self,
        config: Config,
        samples: impl IntoIterator<Item = Sample>,
        output: GyroOutput,
    ) -> Result<Solution, Error> {
        if self == Method::PaperBandPass {
            return crate::bandpass::solve(config, samples, output);
        }
        if self != Method::Indexed {
            return run(config, samples, output);
        }
        crate::indexed::solve(&config, samples, output)
    }
}

/// Solves a whole stream of samples with `config`, their `gyro` holding readings of the kind
/// `output`.
///
/// - [`GyroOutput::Rate`]: the samples go straight to [`NorthFinder::run`].
/// - [`GyroOutput::Increment`]: each `gyro` is the angle increment (rad) over the interval that
///   ends at the sample's time. [`Midpoints`] turns row k, with row k − 1, into one sample at the
///   middle of that interval (time, encoder and accelerometer interpolated, the gyro the mean
///   rate over the interval; row −1 mirrored for row 0), and the north finder solves those: n
///   rows give n samples covering the same whole revolutions as a rate record of the same rows.
///
/// Either way, an error's [`Error::index`] and the solution's `demodulation.first_sample` are
/// 0-based indices of the samples of `samples` as given, and `demodulation.samples_used` counts
/// samples one for one: midpoint k comes from rows k − 1 and k and is reported as row k. In
/// increment mode every row is first checked by [`Midpoints::push`], before its midpoint
/// reaches the north finder (finite values, increasing time, and each encoder step non-zero,
/// not too large and one way: faults the midpoints' averaging would blur), so that such an
/// error names the row at fault.
pub fn run(
    config: Config,
    samples: impl IntoIterator<Item = Sample>,
    output: GyroOutput,
) -> Result<Solution, Error> {
    match output {
        GyroOutput::Rate => NorthFinder::run(config, samples),
        GyroOutput::Increment => {
            let mut finder = NorthFinder::new(config);
            let mut midpoints = Midpoints::new();
            for row in samples {
                for midpoint in midpoints.push(row)? {
                    finder.push(midpoint)?;
                }
            }
            finder.finish()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use northfinder_core::error::Quantity;
    use northfinder_core::{Geometry, SensorAxis, Site};

    fn config() -> Config {
        let axis = SensorAxis::PAPER;
        Config::new(
            Site {
                latitude: 0.5,
                height: 0.0,
            },
            Geometry {
                gyro: axis,
                accel: axis,
            },
            Reference::Sine,
        )
        .unwrap()
    }

    /// Steady spin of 0.05° a sample; the gyro values do not matter to these errors.
    fn samples(n: usize) -> Vec<Sample> {
        (0..n)
            .map(|k| Sample {
                time: k as f64 * 0.01,
                encoder: k as f64 * 8.726_646_259_971_648e-4,
                gyro: 1e-3,
                accel: 5.0,
            })
            .collect()
    }

    #[test]
    fn increment_errors_name_the_input_sample() {
        // Row 2 is the first whose step can go against the direction of the step before it.
        for bad in [2, 3, 500, 999] {
            let mut s = samples(1000);
            s[bad].encoder = s[bad - 1].encoder - 1e-4;
            for output in GyroOutput::ALL {
                let e = run(config(), s.clone(), output).unwrap_err();
                assert_eq!(e, Error::EncoderReversed { index: bad }, "{output:?}");
            }
            let mut s = samples(1000);
            s[bad].encoder = s[bad - 1].encoder;
            for output in GyroOutput::ALL {
                let e = run(config(), s.clone(), output).unwrap_err();
                assert_eq!(e, Error::EncoderStalled { index: bad }, "{output:?}");
            }
        }
        // The midpoints around a stalled row still advance, by half a step: only the row check
        // sees it.
        let mut s = samples(1000);
        s[1].encoder = s[0].encoder;
        let e = run(config(), s, GyroOutput::Increment).unwrap_err();
        assert_eq!(e, Error::EncoderStalled { index: 1 });
        let mut s = samples(1000);
        s[600].encoder = s[599].encoder + 1.0;
        for output in GyroOutput::ALL {
            let e = run(config(), s.clone(), output).unwrap_err();
            assert!(
                matches!(e, Error::EncoderStepTooLarge { index: 600, .. }),
                "{output:?}: {e:?}"
            );
        }
    }

    #[test]
    fn increment_input_checks_come_first() {
        for bad in [0, 1, 999] {
            let mut s = samples(1000);
            s[bad].gyro = f64::NAN;
            let e = run(config(), s, GyroOutput::Increment).unwrap_err();
            assert_eq!(
                e,
                Error::NonFinite {
                    index: bad,
                    quantity: Quantity::Gyro
                }
            );
        }
        for bad in [1, 700] {
            let mut s = samples(1000);
            s[bad].time = s[bad - 1].time;
            let e = run(config(), s, GyroOutput::Increment).unwrap_err();
            assert_eq!(e, Error::TimeNotIncreasing { index: bad });
        }
    }

    #[test]
    fn increment_mode_keeps_the_rows_whole_revolutions() {
        // 7200 rows of 0.05° are exactly one revolution, in either mode: the midpoints' arcs
        // tile [α_{−1}, α_{n−1}] as the rates' tile [α_0 − dα/2, α_{n−1} + dα/2].
        for revolutions in [1u32, 2] {
            let n = 7200 * revolutions as usize;
            for output in GyroOutput::ALL {
                let s = run(config(), samples(n), output).unwrap();
                let d = &s.demodulation;
                assert_eq!(d.revolutions, revolutions, "{output:?}");
                assert_eq!(d.first_sample, 0, "{output:?}");
                assert_eq!(d.samples_used, n, "{output:?}");
            }
        }
        // One row short is not.
        for output in GyroOutput::ALL {
            let e = run(config(), samples(7199), output).unwrap_err();
            match e {
                Error::TooFewRevolutions { revolutions } => {
                    assert!((revolutions - 7199.0 / 7200.0).abs() < 1e-9, "{output:?}");
                }
                e => panic!("{output:?}: {e:?}"),
            }
        }
        // A single row gives no midpoint, and so no revolution.
        let e = run(config(), samples(1), GyroOutput::Increment).unwrap_err();
        assert!(matches!(e, Error::TooFewRevolutions { .. }), "{e:?}");
    }
}
