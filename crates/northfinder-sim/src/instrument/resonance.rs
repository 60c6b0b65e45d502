//! Narrowband random sway as what it is: the angle of a second-order resonance driven by white
//! noise (wind on a vehicle's suspension), simulated exactly on the phasors' grid.
//!
//! The angle x and its rate v obey
//!
//! ```text
//! ẋ = v,   v̇ = −ω0²·x − 2ζω0·v + √q·ξ(t),   ξ white of unit intensity,
//! ```
//!
//! a Gaussian process of one-sided PSD `S(f) = q/(2π)⁴·2/((f0² − f²)² + (2ζ f0 f)²)` (the shape
//! of [`crate::instrument::base::RandomSway::psd`]) and stationary covariance
//! `P = diag(σ², σ²ω0²)` when `q = 4ζω0³σ²`, σ the rms angle. Between two instants `h` apart
//! the state moves by the exact discretisation
//!
//! ```text
//! s(t + h) = Φ(h)·s(t) + L(h)·(z₁, z₂),   Φ(h) = e^{A·h},   A = [[0, 1], [−ω0², −2ζω0]],
//! L·Lᵀ = Q(h) = q·∫₀ʰ φ(u)·φ(u)ᵀ du,   φ(u) = Φ(u)·(0, 1)ᵀ,
//! ```
//!
//! `z₁, z₂` standard normal draws: no approximation at any step length, so the record's sway
//! has the resonance's spectrum at every frequency, the rotation frequency's flat tail
//! `S(0) = 8ζσ²/ω0`-level included (which a few random tones carry only on average, in a rare
//! heavy tone: that made the Monte Carlo σ of a swaying scenario heavy-tailed). With
//! `a = ζω0`, `ω_d = ω0·√(1 − ζ²)`, `c = cos ω_d h`, `s = sin(ω_d h)/ω_d` (`s = h` at ζ = 1):
//!
//! ```text
//! Φ(h) = e^{−a h}·[[c + a·s, s], [−ω0²·s, c − a·s]].
//! ```
//!
//! `Q(h)` is integrated by 8-point Gauss–Legendre quadrature on pieces of `ω0·h ≤ 1/2` (its
//! integrand is entire; the rule is exact for polynomials of degree 15, and the error on such a
//! piece is below 10⁻¹⁵ of the integral), not as `P − Φ·P·Φᵀ`, whose difference cancels for a
//! slow resonance on a fine grid (tested against each other where both are accurate).
//!
//! An instant `δ` off the grid (the sampling's jitter, a gyro's delay) reads the state's
//! conditional mean `Φ(δ)·s` (the innovation over `δ` left out: its rms over the rate's is
//! `√(4ζω0·|δ|)`, 10⁻³ for a 1-Hz resonance and 1 µs of jitter).
//!
//! The rate's path is continuous but not smooth (a white force's integral), so the gyro's
//! Lobatto rule integrates it to about `0.11·√(q·h³)` a sample interval h rather than to its
//! order (a fine-grid simulation of the path, 1000 intervals): for 2″ of 0.47-Hz sway at
//! ζ = 0.1 on the navigation-grade gyro's 100 Hz a white rate error of 1.2·10⁻⁴ °/√h, 6% of its
//! angle random walk in amplitude, 0.35% in variance.

use rand::Rng;
use rand_distr::StandardNormal;

use crate::instrument::base::{Axis, RandomSway};
use crate::instrument::phasor::{Lattice, POINTS};
use northfinder_core::Attitude;

/// A 2×2 matrix, row by row.
type Matrix = [[f64; 2]; 2];

/// The angle and its rate.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct State {
    /// The angle x, rad.
    pub angle: f64,
    /// Its rate v, rad/s.
    pub rate: f64,
}

/// One resonance (SI): natural angular frequency, damping ratio, rms angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Resonance {
    /// ω0 = 2π·f0, rad/s.
    pub omega: f64,
    /// ζ, in (0, 1].
    pub zeta: f64,
    /// σ, the stationary rms angle, rad.
    pub sigma: f64,
}

impl Resonance {
    /// The resonance of a `[[base.sway]]` term.
    pub fn of(sway: &RandomSway) -> Self {
        Self {
            omega: std::f64::consts::TAU * sway.frequency,
            zeta: sway.damping,
            sigma: sway.rms,
        }
    }

    /// The white force's intensity `q = 4ζω0³σ²`, rad²/s³.
    pub fn intensity(&self) -> f64 {
        4.0 * self.zeta * self.omega.powi(3) * self.sigma * self.sigma
    }

    /// The stationary covariance `P = diag(σ², σ²ω0²)`.
    pub fn stationary(&self) -> Matrix {
        let v = self.sigma * self.sigma;
        [[v, 0.0], [0.0, v * self.omega * self.omega]]
    }

    /// `Φ(h) = e^{A·h}` in closed form (module docs), for h of either sign.
    pub fn transition(&self, h: f64) -> Matrix {
        let a = self.zeta * self.omega;
        let wd = self.omega * (1.0 - self.zeta * self.zeta).max(0.0).sqrt();
        let (s, c) = if wd == 0.0 {
            (h, 1.0)
        } else {
            let (sin, cos) = (wd * h).sin_cos();
            (sin / wd, cos)
        };
        let e = (-a * h).exp();
        [
            [e * (c + a * s), e * s],
            [-e * self.omega * self.omega * s, e * (c - a * s)],
        ]
    }

    /// `Φ(δ)` for an instant off the grid: its Taylor series to δ³ where `|ω0·δ| < 10⁻³` (the
    /// rest below 4·10⁻¹⁴), else [`Resonance::transition`].
    fn near(&self, delta: f64) -> Matrix {
        if (self.omega * delta).abs() >= 1e-3 {
            return self.transition(delta);
        }
        let a = self.generator();
        let a2 = mul(&a, &a);
        let a3 = mul(&a, &a2);
        let (d, d2, d3) = (delta, delta * delta / 2.0, delta * delta * delta / 6.0);
        core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                let one = if i == j { 1.0 } else { 0.0 };
                one + a[i][j] * d + a2[i][j] * d2 + a3[i][j] * d3
            })
        })
    }

    /// `A = [[0, 1], [−ω0², −2ζω0]]`.
    fn generator(&self) -> Matrix {
        [
            [0.0, 1.0],
            [-self.omega * self.omega, -2.0 * self.zeta * self.omega],
        ]
    }

    /// `Q(h) = q·∫₀ʰ φ(u)·φ(u)ᵀ du`, h ≥ 0, by Gauss–Legendre on pieces of `ω0·h ≤ 1/2`.
    pub fn innovation(&self, h: f64) -> Matrix {
        let pieces = ((self.omega * h / 0.5).ceil() as usize).max(1);
        let width = h / pieces as f64;
        let q = self.intensity();
        let mut sum = [[0.0; 2]; 2];
        for p in 0..pieces {
            let mid = (p as f64 + 0.5) * width;
            for (x, w) in GAUSS_8 {
                for sign in [-1.0, 1.0] {
                    let u = mid + sign * x * width / 2.0;
                    let phi = self.transition(u);
                    let (f0, f1) = (phi[0][1], phi[1][1]);
                    let weight = q * w * width / 2.0;
                    sum[0][0] += weight * f0 * f0;
                    sum[0][1] += weight * f0 * f1;
                    sum[1][1] += weight * f1 * f1;
                }
            }
        }
        sum[1][0] = sum[0][1];
        sum
    }

    /// A state of the stationary law: `(σ·z₁, σω0·z₂)`.
    pub fn start<R: Rng>(&self, rng: &mut R) -> State {
        let (z1, z2): (f64, f64) = (rng.sample(StandardNormal), rng.sample(StandardNormal));
        State {
            angle: self.sigma * z1,
            rate: self.sigma * self.omega * z2,
        }
    }

    /// The conditional mean at `delta` from `state`: `Φ(δ)·s`.
    pub fn at(&self, state: State, delta: f64) -> State {
        apply(&self.near(delta), state)
    }
}

/// The 8-point Gauss–Legendre rule on [−1, 1], its positive nodes and their weights (each node
/// ±x): Abramowitz and Stegun, *Handbook of Mathematical Functions*, Table 25.4.
const GAUSS_8: [(f64, f64); 4] = [
    (0.183_434_642_495_649_8, 0.362_683_783_378_362),
    (0.525_532_409_916_329, 0.313_706_645_877_887_3),
    (0.796_666_477_413_626_7, 0.222_381_034_453_374_5),
    (0.960_289_856_497_536_3, 0.101_228_536_290_376_3),
];

fn mul(a: &Matrix, b: &Matrix) -> Matrix {
    core::array::from_fn(|i| core::array::from_fn(|j| a[i][0] * b[0][j] + a[i][1] * b[1][j]))
}

fn apply(m: &Matrix, s: State) -> State {
    State {
        angle: m[0][0] * s.angle + m[0][1] * s.rate,
        rate: m[1][0] * s.angle + m[1][1] * s.rate,
    }
}

/// One step of the exact discretisation: `Φ(h)` and the Cholesky factor of `Q(h)`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Step {
    phi: Matrix,
    /// `L = [[l11, 0], [l21, l22]]`.
    l11: f64,
    l21: f64,
    l22: f64,
}

impl Step {
    /// The step of length `h` of `resonance`.
    pub fn new(resonance: &Resonance, h: f64) -> Self {
        let q = resonance.innovation(h);
        let l11 = q[0][0].max(0.0).sqrt();
        let l21 = if l11 > 0.0 { q[1][0] / l11 } else { 0.0 };
        let l22 = (q[1][1] - l21 * l21).max(0.0).sqrt();
        Self {
            phi: resonance.transition(h),
            l11,
            l21,
            l22,
        }
    }

    /// `Φ·s + L·(z₁, z₂)`.
    pub fn apply(&self, state: State, z1: f64, z2: f64) -> State {
        let mean = apply(&self.phi, state);
        State {
            angle: mean.angle + self.l11 * z1,
            rate: mean.rate + self.l21 * z1 + self.l22 * z2,
        }
    }
}

/// One `[[base.sway]]` term on the grid: its axis, resonance, the steps after each of the
/// lattice's places, and its state at the current point.
#[derive(Clone, Debug)]
struct Term {
    axis: Axis,
    resonance: Resonance,
    steps: [Step; POINTS],
    state: State,
}

/// A trial's narrowband random sway on the phasors' [`Lattice`]: every term's state at the
/// current grid point, stepped point by point with two draws a term from a stream of its own.
#[derive(Clone, Debug)]
pub struct Resonances<R> {
    terms: Vec<Term>,
    lattice: Lattice,
    /// The current point's period and place ([`Lattice::position`]).
    position: (i64, usize),
    rng: R,
}

impl<R: Rng> Resonances<R> {
    /// The terms `sway` on `lattice` from its point `first`, each starting in its stationary
    /// law, drawing from `rng` (its start states in the terms' order, then two draws a term a
    /// step).
    pub fn new(sway: &[RandomSway], lattice: Lattice, first: i64, mut rng: R) -> Self {
        let terms = sway
            .iter()
            .map(|s| {
                let resonance = Resonance::of(s);
                Term {
                    axis: s.axis,
                    resonance,
                    steps: core::array::from_fn(|j| {
                        if j < lattice.points() {
                            Step::new(&resonance, lattice.step(j))
                        } else {
                            Step::default()
                        }
                    }),
                    state: resonance.start(&mut rng),
                }
            })
            .collect();
        Self {
            terms,
            lattice,
            position: lattice.position(first),
            rng,
        }
    }

    /// Whether there is no term.
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The current grid point's time, s.
    pub fn time(&self) -> f64 {
        self.lattice.time_at(self.position.0, self.position.1)
    }

    /// Steps every term to the next grid point.
    pub fn advance(&mut self) {
        let j = self.position.1;
        for term in &mut self.terms {
            let (z1, z2): (f64, f64) = (
                self.rng.sample(StandardNormal),
                self.rng.sample(StandardNormal),
            );
            term.state = term.steps[j].apply(term.state, z1, z2);
        }
        self.position = self.lattice.next(self.position);
    }

    /// The Euler angles' sway and their rates at `t` (near the current point, module docs),
    /// summed by axis: `(angles, rates)` as [`crate::instrument::base::Base::euler`]'s.
    pub fn euler(&self, t: f64) -> (Attitude, Attitude) {
        let delta = t - self.time();
        let zero = Attitude {
            azimuth: 0.0,
            pitch: 0.0,
            roll: 0.0,
        };
        let (mut angle, mut rate) = (zero, zero);
        for term in &self.terms {
            let s = term.resonance.at(term.state, delta);
            term.axis.add(&mut angle, &mut rate, s.angle, s.rate);
        }
        (angle, rate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn resonance(f0: f64, zeta: f64) -> Resonance {
        Resonance {
            omega: std::f64::consts::TAU * f0,
            zeta,
            sigma: 2e-5,
        }
    }

    fn close(a: &Matrix, b: &Matrix, tol: f64) -> bool {
        (0..2).all(|i| (0..2).all(|j| (a[i][j] - b[i][j]).abs() <= tol))
    }

    /// Φ(h) against a fourth-order Runge–Kutta integration of the free oscillator
    /// `ẋ = v, v̇ = −ω0²x − 2ζω0v` from each unit vector, 10⁴ steps (its error ~ (h/10⁴·ω0)⁴).
    #[test]
    fn the_transition_is_the_free_oscillators_flow() {
        for (f0, zeta) in [(0.6, 0.1), (1.0, 1.0), (0.05, 0.7), (20.0, 0.02)] {
            let r = resonance(f0, zeta);
            let h = 0.37 / f0;
            let a = r.generator();
            let f = |s: [f64; 2]| [s[1], a[1][0] * s[0] + a[1][1] * s[1]];
            let mut flow = [[0.0; 2]; 2];
            for col in 0..2 {
                let mut s = [0.0; 2];
                s[col] = 1.0;
                let n = 10_000;
                let dt = h / n as f64;
                for _ in 0..n {
                    let k1 = f(s);
                    let k2 = f([s[0] + dt / 2.0 * k1[0], s[1] + dt / 2.0 * k1[1]]);
                    let k3 = f([s[0] + dt / 2.0 * k2[0], s[1] + dt / 2.0 * k2[1]]);
                    let k4 = f([s[0] + dt * k3[0], s[1] + dt * k3[1]]);
                    for i in 0..2 {
                        s[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
                    }
                }
                flow[0][col] = s[0];
                flow[1][col] = s[1];
            }
            // Columns scaled to the state's units: the rate's row is ω0 times the angle's.
            let phi = r.transition(h);
            let scale = |m: &Matrix| -> Matrix {
                [[m[0][0], m[0][1] * r.omega], [m[1][0] / r.omega, m[1][1]]]
            };
            assert!(
                close(&scale(&phi), &scale(&flow), 1e-10),
                "f0 {f0}, ζ {zeta}: {phi:?} against {flow:?}"
            );
            // The series off the grid is the closed form, either side.
            for d in [3e-7, -2e-6] {
                let d = d / f0;
                assert!(close(&scale(&r.near(d)), &scale(&r.transition(d)), 1e-13));
            }
        }
    }

    /// The quadrature's Q keeps the stationary law: `Φ·P·Φᵀ + Q = P`, on steps where the
    /// difference is well conditioned (ω0·h from 0.05 to 3), to 10⁻¹² of P.
    #[test]
    fn a_step_keeps_the_stationary_law() {
        for (f0, zeta) in [(0.6, 0.1), (1.0, 1.0), (5.0, 0.3), (0.2, 0.999_999)] {
            let r = resonance(f0, zeta);
            let p = r.stationary();
            for wh in [0.05, 0.4, 3.0] {
                let h = wh / r.omega;
                let phi = r.transition(h);
                let q = r.innovation(h);
                let phit = [[phi[0][0], phi[1][0]], [phi[0][1], phi[1][1]]];
                let kept = mul(&mul(&phi, &p), &phit);
                for i in 0..2 {
                    for j in 0..2 {
                        let scale = (p[i][i] * p[j][j]).sqrt();
                        let err = (kept[i][j] + q[i][j] - p[i][j]).abs() / scale;
                        assert!(err < 1e-12, "f0 {f0} ζ {zeta} ω0h {wh}: ({i},{j}) {err:e}");
                    }
                }
            }
        }
    }

    /// The Gauss–Legendre weights sum to 2, and the rule integrates x¹⁴ exactly (2/15).
    #[test]
    fn the_quadrature_rule_is_gauss_legendres() {
        let total: f64 = GAUSS_8.iter().map(|(_, w)| 2.0 * w).sum();
        let x14: f64 = GAUSS_8.iter().map(|(x, w)| 2.0 * w * x.powi(14)).sum();
        assert!((total - 2.0).abs() < 1e-15, "{total}");
        assert!((x14 - 2.0 / 15.0).abs() < 1e-15, "{x14}");
    }
}
