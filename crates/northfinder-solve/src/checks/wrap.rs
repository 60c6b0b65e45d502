//! Whether a wrapped encoder wraps at 2π: the full turn its readings span.
//!
//! An encoder column written wrapped with the wrong counts per revolution, or with π rounded
//! (3.1416, whose 2π is 2.3·10⁻⁶ of itself too long), reads `(1 + s)·(α mod 2π)`: it wraps
//! from 2π·(1 + s) to 0. Taken the short way round, as the core takes every step, the step
//! across a wrap is then 2π·s short of the platform's turn, once a revolution: a lock-in reads
//! that as a once-per-revolution signal, and the optimal method, which takes the encoder's rate
//! off the gyro, as a rate spike of 2π·s/Δt. The navigation-grade record written with 3.1416
//! solves 6′ off with its σ doubled (13′), and a 10⁻⁴ scale 11° off; nothing else in the record
//! names the cause.
//!
//! Each wrap (a difference beyond ±π between rows) is measured against the rates of the steps
//! either side of it, `J = Δ − Δt·(r₋ + r₊)/2`: its size |J| is the encoder's full turn,
//! 2π·(1 + s). The same measure at every ordinary step, `d − Δt·(r₋ + r₊)/2` (its noise: the
//! encoder's noise and count, the sampling jitter, the platform's ripple), gives the σ of one
//! wrap's turn, σ_d. Over n wraps `s = mean|J|/2π − 1`, its σ taken as one wrap's, `σ_d/2π`,
//! not `σ_d/(2π·√n)`: a noise-free encoder's count falls the same way at every wrap when the
//! spin is commensurate with the sampling (a count short at each, in the tests), a pattern that
//! does not average out. The readings' scale is warned of when s is more than [`SIGMAS`] of
//! that σ and more than [`SCALE_WARN`]. An unwrapped encoder has no wraps, and nothing to
//! check.

/// How many of its σ a turn's scale must be off to be warned of.
pub const SIGMAS: f64 = 5.0;

/// The scale error below which a wrap is not warned of: the step across a wrap 6.3·10⁻⁶ rad
/// off, four counts of a 22-bit encoder (π written as 3.1416 is 2.3·10⁻⁶; as 3.14159,
/// −8.4·10⁻⁷, which moves the navigation-grade heading by 3′, half its σ).
pub const SCALE_WARN: f64 = 1e-6;

/// A step longer than this many times either neighbour's is a gap's, and not measured.
const GAP: f64 = 1.5;

/// The encoder's full turn as its wraps show it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Turn {
    /// `s`: the readings span `2π·(1 + s)` a turn.
    pub scale: f64,
    /// Its σ.
    pub sigma: f64,
    /// The wraps it was measured over.
    pub wraps: u32,
}

impl Turn {
    /// The full turn the readings span, rad.
    pub fn span(&self) -> f64 {
        core::f64::consts::TAU * (1.0 + self.scale)
    }

    /// Whether it is warned of.
    pub fn off(&self) -> bool {
        self.scale.abs() > SCALE_WARN && self.scale.abs() > SIGMAS * self.sigma
    }
}

/// The wraps of an encoder's readings, measured row by row (see the module docs).
///
/// The usual row (its step and the one before it ordinary, less than π) costs a few
/// additions: its travel, and the measure of the step before it, `d − (d₋ + d₊)/2` (on a
/// uniform grid the rates' form is that, and a step of another spacing only widens the σ); the
/// wraps, the first rows and a row the core refuses go the long way.
#[derive(Clone, Copy, Debug)]
pub struct Wraps {
    /// The last row's time and reading (NaN before one).
    last: (f64, f64),
    /// The last two steps' differences and intervals, the later second (NaN before them).
    steps: [(f64, f64); 2],
    /// Σ|J| and how many wraps.
    turns: f64,
    wraps: u32,
    /// Σ of the ordinary steps' squared measure, and how many.
    squares: f64,
    measured: u32,
    /// The encoder's travel, every step taken the short way round, rad.
    travel: f64,
}

impl Default for Wraps {
    fn default() -> Self {
        Self {
            last: (f64::NAN, f64::NAN),
            steps: [(f64::NAN, f64::NAN); 2],
            turns: 0.0,
            wraps: 0,
            squares: 0.0,
            measured: 0,
            travel: 0.0,
        }
    }
}

/// Whether a step's difference is an ordinary one: finite and less than π (NaN is not).
#[inline]
fn ordinary(d: f64) -> bool {
    d.abs() <= core::f64::consts::PI
}

impl Wraps {
    /// Takes a row's time and encoder reading.
    #[inline]
    pub fn push(&mut self, time: f64, encoder: f64) {
        let now = (encoder - self.last.1, time - self.last.0);
        self.last = (time, encoder);
        let [before, middle] = self.steps;
        self.steps = [middle, now];
        if ordinary(now.0) && ordinary(middle.0) && ordinary(before.0) && now.1 > 0.0 {
            self.travel += now.0;
            let j = middle.0 - 0.5 * (before.0 + now.0);
            self.squares += j * j;
            self.measured += 1;
            return;
        }
        self.unusual(before, middle, now);
    }

    /// [`Wraps::push`] for a step that is a wrap, follows one, or is not a step at all.
    #[inline(never)]
    fn unusual(&mut self, before: (f64, f64), middle: (f64, f64), now: (f64, f64)) {
        let (d, dt) = now;
        if !(d.is_finite() && dt > 0.0) {
            // The first row, or one the core refuses: nothing to measure across it.
            self.steps = [(f64::NAN, f64::NAN); 2];
            return;
        }
        self.travel += northfinder_core::angle::short(d);
        // A wrap between two ordinary steps of one spacing (a gap's step, whose turn the
        // readings cannot tell, is not measured), against their rates.
        let regular = middle.1 <= GAP * before.1.min(dt);
        if !ordinary(middle.0)
            && middle.0.is_finite()
            && ordinary(before.0)
            && ordinary(d)
            && regular
        {
            let j = middle.0 - middle.1 * 0.5 * (before.0 / before.1 + d / dt);
            self.turns += j.abs();
            self.wraps += 1;
        }
    }

    /// The encoder's travel so far, every step the short way round, rad.
    pub fn travel(&self) -> f64 {
        self.travel
    }

    /// The turn over the wraps so far; None without a wrap measured, or without the ordinary
    /// steps to give its σ.
    pub fn turn(&self) -> Option<Turn> {
        if self.wraps == 0 || self.measured < 2 {
            return None;
        }
        let tau = core::f64::consts::TAU;
        let spread = (self.squares / f64::from(self.measured)).sqrt();
        Some(Turn {
            scale: self.turns / f64::from(self.wraps) / tau - 1.0,
            sigma: spread / tau,
            wraps: self.wraps,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::TAU;

    /// The turn of `rows` rows of a platform turning `rate` rad/s at 100 Hz, read by an encoder
    /// of scale 1 + s wrapped at its own 2π·(1 + s), with a count of `q` rad.
    fn turn(rate: f64, s: f64, q: f64, rows: usize) -> Option<Turn> {
        let mut w = Wraps::default();
        for k in 0..rows {
            let t = k as f64 * 0.01;
            let angle = (rate * t + 0.3).rem_euclid(TAU);
            let read = (1.0 + s) * angle;
            w.push(
                t,
                if q > 0.0 {
                    q * (read / q).floor()
                } else {
                    read
                },
            );
        }
        w.turn()
    }

    /// Hand-derived: an encoder wrapped at 2π·(1 + s) shows s, to the count it reads (here a
    /// count short at each wrap: 2.4·10⁻⁷ of the turn); one wrapped at 2π, 0 as closely, not
    /// warned of; both spin directions; an unwrapped (or never wrapping) record, nothing.
    #[test]
    #[allow(clippy::approx_constant)] // π rounded on purpose, as a logger may write it
    fn a_wrap_shows_the_encoders_turn() {
        let rate = 5f64.to_radians();
        let q = TAU / 4_194_304.0;
        for sign in [1.0, -1.0] {
            let exact = turn(sign * rate, 0.0, q, 14_400).unwrap();
            assert_eq!(exact.wraps, 2);
            assert!(!exact.off(), "{exact:?}");
            let count = q / TAU;
            assert!(exact.scale.abs() <= 1.01 * count, "{exact:?}");
            // π written as 3.1416.
            let s = 3.1416 / core::f64::consts::PI - 1.0;
            let rounded = turn(sign * rate, s, q, 14_400).unwrap();
            assert!(rounded.off(), "{rounded:?}");
            assert!((rounded.scale - s).abs() <= 1.01 * count, "{rounded:?}");
        }
        assert_eq!(turn(rate, 0.0, 0.0, 3000), None);
    }
}
