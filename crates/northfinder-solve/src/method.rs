//! The solution methods a user can choose.

use northfinder_core::Reference;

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
    /// ([`Method::removes_spin`]): the least-squares estimator of the once-per-revolution signal,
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

    /// Whether the encoder-measured `cos β·α̇` is removed from the gyro before demodulation
    /// ([`northfinder_core::finder::Config::spin_removal`]): the optimal method's.
    pub fn removes_spin(self) -> bool {
        self == Method::Optimal
    }

    /// Whether the method can run in the streaming session ([`crate::Session`]), one row at a
    /// time: the lock-in methods; not the band-pass (it filters the whole record after a first
    /// pass) nor the static baseline (it fits the whole record's dwells at once).
    pub fn streams(self) -> bool {
        matches!(self, Method::Paper | Method::Sine | Method::Optimal)
    }

    /// Whether the method fits sine and cosine references, and so can fit a linear drift with
    /// them ([`crate::Setup::linear_drift`]).
    pub fn fits_linear_drift(self) -> bool {
        matches!(self, Method::Sine | Method::Optimal)
    }
}
