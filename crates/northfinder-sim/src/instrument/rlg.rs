//! The ring laser gyro's output chain: scale factor, lock-in, pulses.
//!
//! From the input rate ω (the projection of the body's inertial rate and the platform's spin on
//! the sensitive axis) and the slowly varying drift b (constant, Gauss–Markov, bias instability,
//! rate random walk: [`crate::instrument::drift`]) the laser beats at
//!
//! `ω_s = (1 + k ± κ/2)·ω + b`   (k the scale-factor error, κ its asymmetry, + for ω > 0),
//!
//! and the lock-in of the two counter-propagating beams (threshold Ω_L) gives the output rate
//!
//! `ω_out = 0` for `|ω_s| < Ω_L`,   `ω_out = sign(ω_s)·√(ω_s² − Ω_L²)` otherwise (the beat law).
//!
//! In increment mode the output is the angle `∫ω_out dt` over each sample interval (the
//! four-point Gauss–Lobatto rule, [`lobatto`], with the drift held at the sample's value) plus the white noise's angle,
//! counted in whole pulses of weight q: the counter keeps the running total θ and reports
//! `q·(⌊θ_k/q + φ⌋ − ⌊θ_{k−1}/q + φ⌋)`, so no angle is lost — the increments sum to the total
//! within one pulse. The counter's phase φ ∈ [0, 1), where the record's start falls between two
//! pulses, is drawn anew for each record ([`Counter::starting_at`]): in the field it is whatever
//! the counter held when logging began, so the rounding's pattern is an error of each run, not a
//! bias shared by every trial.

/// The gyro's output chain as configured (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rlg {
    /// Scale-factor error k (relative).
    pub scale_factor: f64,
    /// Scale-factor asymmetry κ (relative): the scale factor is `1 + k ± κ/2`.
    pub asymmetry: f64,
    /// Lock-in threshold Ω_L, rad/s.
    pub lock_in: f64,
    /// Pulse weight q, rad (0: no quantization).
    pub pulse: f64,
}

impl Rlg {
    /// An ideal gyro.
    pub const IDEAL: Self = Self {
        scale_factor: 0.0,
        asymmetry: 0.0,
        lock_in: 0.0,
        pulse: 0.0,
    };

    /// The output rate for input rate `omega` and drift `drift`, rad/s.
    pub fn rate(&self, omega: f64, drift: f64) -> f64 {
        let half = 0.5 * self.asymmetry;
        let scale = 1.0 + self.scale_factor + if omega >= 0.0 { half } else { -half };
        beat(scale * omega + drift, self.lock_in)
    }
}

/// The lock-in's beat law: 0 inside the dead band |ω| < Ω_L, `sign(ω)·√(ω² − Ω_L²)` outside.
pub fn beat(omega: f64, lock_in: f64) -> f64 {
    if lock_in == 0.0 {
        return omega;
    }
    let excess = omega * omega - lock_in * lock_in;
    if excess <= 0.0 {
        0.0
    } else {
        omega.signum() * excess.sqrt()
    }
}

/// The pulse counter: turns a running angle into whole-pulse increments.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counter {
    /// The true angle so far, rad.
    angle: f64,
    /// Whole pulses reported so far.
    pulses: f64,
    /// Where the start falls between two pulses, in pulses, [0, 1).
    phase: f64,
}

impl Counter {
    /// A counter whose start falls `phase` ∈ [0, 1) of a pulse past a pulse's edge.
    pub fn starting_at(phase: f64) -> Self {
        Self {
            phase,
            ..Self::default()
        }
    }

    /// The phase of a new record's counter: uniform in [0, 1), drawn from `rng` only when the
    /// gyro counts pulses (`pulse` > 0), so that unquantized records keep their draws.
    pub fn phase<R: rand::Rng>(pulse: f64, rng: &mut R) -> f64 {
        if pulse > 0.0 {
            rng.random::<f64>()
        } else {
            0.0
        }
    }

    /// Adds `increment` (rad) of true angle; returns the angle reported for it: whole pulses of
    /// weight `pulse` (or the increment itself when `pulse` is 0).
    pub fn count(&mut self, increment: f64, pulse: f64) -> f64 {
        if pulse == 0.0 {
            return increment;
        }
        self.angle += increment;
        let pulses = (self.angle / pulse + self.phase).floor();
        let reported = (pulses - self.pulses) * pulse;
        self.pulses = pulses;
        reported
    }

    /// The true angle accumulated, rad.
    pub fn angle(&self) -> f64 {
        self.angle
    }
}

/// The inner nodes of the four-point Gauss–Lobatto rule, as fractions of the interval:
/// `(1 ∓ 1/√5)/2`.
pub const INNER: [f64; 2] = [0.276_393_202_250_021_06, 0.723_606_797_749_978_9];

/// `∫ f` over `[a, b]` by the four-point Gauss–Lobatto rule, from f at a, at the [`INNER`]
/// nodes and at b: `(b − a)·(f₀ + 5f₁ + 5f₂ + f₃)/12`, exact for polynomials of degree 5, its
/// error `−(b − a)⁷·f⁽⁶⁾/1 512 000`. For a tone of angular frequency ω over one sample
/// interval Δt that is a relative `(ωΔt)⁶/1.5·10⁶`, below the composite Simpson rule's
/// `(ωΔt)⁴/46 080` on four panels (five evaluations, three inner) at every frequency up to
/// the Nyquist frequency: 9·10⁻⁶ against 1.2·10⁻⁴ at 24.3 Hz and 100 Hz sampling, 9·10⁻⁴
/// against 2.3·10⁻³ at 50 Hz; with two inner evaluations a sample instead of three.
pub fn lobatto(values: [f64; 4], a: f64, b: f64) -> f64 {
    let [f0, f1, f2, f3] = values;
    (b - a) / 12.0 * (f0 + f3 + 5.0 * (f1 + f2))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The nodes are `(1 ∓ 1/√5)/2`, and the rule integrates every power up to t⁵ exactly
    /// (`∫₀¹ tⁿ = 1/(n + 1)`), t⁶ not (its error `−6!/1 512 000` by the error term).
    #[test]
    fn the_rule_is_exact_to_degree_five() {
        let c = 1.0 / 5f64.sqrt();
        assert!((INNER[0] - (1.0 - c) / 2.0).abs() < 1e-16);
        assert!((INNER[1] - (1.0 + c) / 2.0).abs() < 1e-16);
        let at = |f: &dyn Fn(f64) -> f64| [f(0.0), f(INNER[0]), f(INNER[1]), f(1.0)];
        for n in 0..=5 {
            let rule = lobatto(at(&|t: f64| t.powi(n)), 0.0, 1.0);
            assert!(
                (rule - 1.0 / f64::from(n + 1)).abs() < 1e-15,
                "t^{n}: {rule}"
            );
        }
        let error = lobatto(at(&|t: f64| t.powi(6)), 0.0, 1.0) - 1.0 / 7.0;
        assert!((error - 720.0 / 1_512_000.0).abs() < 1e-12, "t^6: {error}");
    }

    /// A tone `cos(ωt + p)` over one interval of 10 ms (100 Hz sampling) against its closed form
    /// `(sin(ωΔt + p) − sin p)/ω`, the worst over 63 phases, relative to the integral's amplitude
    /// `2·sin(ωΔt/2)/ω`: within 1.2× the error term's `(ωΔt)⁶/1 512 000` at 10 and 24.3 Hz, and
    /// below the four-panel Simpson rule's error at every frequency up to the Nyquist frequency.
    #[test]
    fn a_tone_is_integrated_better_than_by_simpson() {
        let dt = 0.01;
        let simpson = |f: &dyn Fn(f64) -> f64| {
            dt / 12.0
                * (f(0.0) + 4.0 * f(0.25 * dt) + 2.0 * f(0.5 * dt) + 4.0 * f(0.75 * dt) + f(dt))
        };
        for hz in [1.0, 10.0, 24.3, 31.7, 45.0, 50.0] {
            let w = core::f64::consts::TAU * hz;
            let amplitude = 2.0 * (w * dt / 2.0).sin() / w;
            let (mut ours, mut theirs) = (0.0f64, 0.0f64);
            for k in 0..63 {
                let p = 0.1 * f64::from(k);
                let f = |t: f64| (w * t + p).cos();
                let exact = ((w * dt + p).sin() - p.sin()) / w;
                let rule = lobatto([f(0.0), f(INNER[0] * dt), f(INNER[1] * dt), f(dt)], 0.0, dt);
                ours = ours.max((rule - exact).abs() / amplitude);
                theirs = theirs.max((simpson(&f) - exact).abs() / amplitude);
            }
            assert!(
                ours < theirs,
                "{hz} Hz: {ours:e} against Simpson's {theirs:e}"
            );
            if hz <= 25.0 {
                let term = (w * dt).powi(6) / 1_512_000.0;
                assert!(ours < 1.2 * term, "{hz} Hz: {ours:e} against {term:e}");
            }
        }
    }
}
