//! Where the platform's rate became steady, found from the encoder alone.
//!
//! The lock-in of the paper needs a steady spin: the gyro reads `cos β · α̇` (≈ 10 000 °/h at
//! 5 °/s), a thousand times the Earth-rate signal, so a part of a spin-up left in the record
//! leaks into the heading by degrees. Nothing tells the solver when the spin-up ended; the
//! encoder does.
//!
//! The record is cut into windows of [`Steady::window`] seconds from its first sample. Each
//! window's rate is the least-squares slope of the unwrapped encoder angle against time,
//!
//! `ω_w = (n·Σtα − Σt·Σα) / (n·Σt² − (Σt)²)`,
//!
//! which averages the encoder's noise and quantization down (a 1″ random error at 100 Hz gives
//! a 2-s slope good to ≈ 7 × 10⁻⁶ of 5 °/s), with its standard error `SE_w` from the residuals'
//! scatter about the line. Two consecutive windows *agree* when
//! `|ω_w − ω_{w−1}| ≤ tolerance · |ω_w| + 5·√(SE_w² + SE_{w−1}²)`: within the tolerance, or
//! within what the encoder's noise, quantization and the sampling jitter make two steady
//! windows differ by ([`NOISE_SIGMAS`]), whichever the record shows. The steady part starts
//!
//! - at the first sample, if windows 0 and 1 agree (a record taken at speed);
//! - otherwise at the start of window w, for the first w ≥ 2 such that windows w − 1 and w agree.
//!   Window w − 1 may hold the last moments of the ramp (that is all the tolerance lets through),
//!   window w cannot: a window inside a ramp differs from its successor by the ramp's whole
//!   change over one window.
//!
//! Once steady, the gate is closed for the rest of the record. A record too short for two
//! windows, or sampled more slowly than one sample a window, is taken as steady: the gate only
//! rejects data on evidence.

/// The steadiness test: window length and tolerance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steady {
    /// Window length, s.
    pub window: f64,
    /// Largest relative change of the rate between consecutive windows that counts as steady.
    pub tolerance: f64,
}

impl Steady {
    /// 2-s windows, 10⁻⁴ of the rate: ten times the window-to-window change that a 10⁻⁴
    /// once-per-revolution ripple at 5 °/s makes, and ≈ 15σ of a 1″-noise encoder's slope.
    pub const DEFAULT: Self = Self {
        window: 2.0,
        tolerance: 1e-4,
    };
}

impl Steady {
    /// No test: every record counts as steady from its first sample (for records whose rate
    /// varies on purpose, e.g. a test of the angle weighting under a large ripple).
    pub const OFF: Self = Self {
        window: f64::INFINITY,
        tolerance: f64::INFINITY,
    };
}

impl Default for Steady {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// Two windows' rates may differ by this many standard errors of their difference and still
/// agree: by chance that happens once in 1.7 million window pairs, while a spin-up's windows
/// differ by its whole change over a window, hundreds of times more.
pub const NOISE_SIGMAS: f64 = 5.0;

/// What a sample means to the gate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// Still settling: this sample belongs to a window the test has not judged.
    Settling,
    /// Settling, and the windows so far are rejected: restart the solution at this sample.
    Restart,
    /// Steady: the solution kept so far stands; carry on.
    Steady,
}

/// Least-squares sums of one window, relative to its first sample.
#[derive(Clone, Copy, Debug, Default)]
struct Window {
    t0: f64,
    a0: f64,
    n: f64,
    st: f64,
    sa: f64,
    stt: f64,
    sta: f64,
    saa: f64,
}

impl Window {
    fn start(time: f64, angle: f64) -> Self {
        Self {
            t0: time,
            a0: angle,
            ..Self::default()
        }
    }

    fn add(&mut self, time: f64, angle: f64) {
        let (t, a) = (time - self.t0, angle - self.a0);
        self.n += 1.0;
        self.st += t;
        self.sa += a;
        self.stt += t * t;
        self.sta += t * a;
        self.saa += a * a;
    }

    /// The least-squares slope and its standard error (from the residuals' scatter about the
    /// line: the encoder's noise, quantization and jitter, and what of the ripple a window
    /// holds; 0 with fewer than three samples), if the window holds two samples or more.
    fn slope(&self) -> Option<(f64, f64)> {
        let n = self.n;
        let sxx = self.stt - self.st * self.st / n;
        let sxy = self.sta - self.st * self.sa / n;
        let syy = self.saa - self.sa * self.sa / n;
        if !(n >= 2.0 && sxx > 0.0) {
            return None;
        }
        let slope = sxy / sxx;
        let se = if n > 2.0 {
            libm::sqrt(((syy - slope * sxy) / (n - 2.0)).max(0.0) / sxx)
        } else {
            0.0
        };
        Some((slope, se))
    }
}

/// The running state of the steadiness test.
#[derive(Clone, Copy, Debug)]
pub struct Gate {
    config: Steady,
    /// Time of the first sample.
    origin: Option<f64>,
    /// Index of the open window, and its sums.
    index: u64,
    open: Window,
    /// The last closed window's slope and its standard error (None before the first closes,
    /// or if it was too sparse).
    last: Option<(f64, f64)>,
    /// Whether a comparison has failed, with the time and size of the latest failure.
    failed: Option<(f64, f64)>,
    steady: bool,
}

impl Gate {
    /// A gate that has seen nothing.
    pub const fn new(config: Steady) -> Self {
        Self {
            config,
            origin: None,
            index: 0,
            open: Window {
                t0: 0.0,
                a0: 0.0,
                n: 0.0,
                st: 0.0,
                sa: 0.0,
                stt: 0.0,
                sta: 0.0,
                saa: 0.0,
            },
            last: None,
            failed: None,
            steady: false,
        }
    }

    /// Whether the steady part has been found.
    pub fn is_steady(&self) -> bool {
        self.steady
    }

    /// The latest disagreement (time, relative change), if the rate has been seen changing and
    /// is not yet steady.
    pub fn unsteady(&self) -> Option<(f64, f64)> {
        if self.steady {
            None
        } else {
            self.failed
        }
    }

    /// Judges the next sample (time s, unwrapped encoder angle rad).
    pub fn judge(&mut self, time: f64, angle: f64) -> Verdict {
        if self.steady {
            return Verdict::Steady;
        }
        let origin = *self.origin.get_or_insert(time);
        let index = crate::angle::floor((time - origin) / self.config.window) as u64;
        let mut verdict = Verdict::Settling;
        if index > self.index {
            verdict = self.close(time);
            self.index = index;
            self.open = Window::start(time, angle);
        } else if self.open.n == 0.0 {
            self.open = Window::start(time, angle);
        }
        self.open.add(time, angle);
        verdict
    }

    /// Closes the open window when the sample at `time` opens the next one.
    fn close(&mut self, time: f64) -> Verdict {
        let Some((slope, se)) = self.open.slope() else {
            // Too sparse to judge: take the record as steady.
            self.steady = true;
            return Verdict::Steady;
        };
        let verdict = match self.last {
            // The first window: nothing to compare with yet.
            None => Verdict::Settling,
            Some((last, last_se)) => {
                let change = libm::fabs(slope - last) / libm::fabs(slope);
                // The windows' own noise: their slopes differ by chance by √(SE₁² + SE₂²).
                let noise = NOISE_SIGMAS * libm::hypot(se, last_se) / libm::fabs(slope);
                if change <= self.config.tolerance + noise {
                    self.steady = true;
                    Verdict::Steady
                } else {
                    self.failed = Some((time, change));
                    Verdict::Restart
                }
            }
        };
        // A window that follows a failure starts the candidate solution afresh: so does the
        // solution it restarts (see the module docs).
        self.last = Some((slope, se));
        verdict
    }
}
