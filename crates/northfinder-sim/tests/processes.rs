//! The sensor noise processes against their Allan deviations and correlations, and the Allan
//! estimator against exact values.
//!
//! Every record is drawn from a fixed seed, so each test is deterministic; every statistical
//! bound is nevertheless derived from the sampling distribution of its statistic, at Z = 5
//! standard errors (a two-sided normal tail of 5.7e-7), so that it would hold for practically
//! any seed and still fails for a wrong coefficient (each test says by how much).
//!
//! Allan-deviation bounds use the equivalent degrees of freedom ν of the overlapping estimator
//! (NIST SP 1065, Table 5, [`allan::edf`]): `ν·σ̂²/σ² ~ χ²_ν`, so for ν in the hundreds or more
//! `σ̂/σ ≈ 1 + ε` with ε normal of standard deviation `1/√(2ν)` (and bias −1/(4ν), below 0.1%
//! here). These approximations were checked by rerunning every statistic below over 200 seeds:
//! the errors divided by their predicted standard errors had standard deviations 0.87–1.09, so
//! Z = 5 leaves a margin of 4.5 true standard errors at worst.

use northfinder_core::units::{DEG, DEG_PER_HOUR};
use northfinder_sim::instrument::process::{
    sum_allan, BiasInstability, BiasInstabilityState, GaussMarkov, GaussMarkovState, RandomWalk,
    RandomWalkState, WhiteNoise,
};
use northfinder_sim::study::allan::{self, edf, Noise, Point};
use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;

/// Standard errors allowed by every statistical bound.
const Z: f64 = 5.0;

/// One degree per root hour, rad/√s: `(π/180)/√(3600 s)`.
const DEG_PER_ROOT_HOUR: f64 = DEG / 60.0;

/// The relative standard error of an Allan deviation with ν degrees of freedom.
fn relative_error(nu: f64) -> f64 {
    1.0 / (2.0 * nu).sqrt()
}

fn point(points: &[Point], m: usize) -> Point {
    *points.iter().find(|p| p.factor == m).unwrap()
}

/// White rate noise (angle random walk) N = 0.002 °/√h, 10⁶ samples at dt = 0.01 s.
///
/// - τ = 0.1, 1, 10 s (m = 10, 100, 1000): white-rate ν ≈ 3M/(2m) = 148 000, 15 000, 1 500,
///   relative standard errors 0.18%, 0.58%, 1.83%; bounds Z× that = 0.9%, 2.9%, 9.1% around
///   N/√τ (exact for the sampled sequence).
/// - The slope between τ = 0.1 and 10 s is `ln(σ̂₂/σ̂₁)/ln 100`; whatever the correlation of the
///   two estimates, the standard error of the log ratio is at most the sum of theirs,
///   0.0018 + 0.0183, so that of the slope at most 0.0044, and the bound is ±0.022 around −1/2.
///
/// It fails for a wrong σ per sample: N·√dt instead of N/√dt is 100× off; N 5% off already
/// leaves the τ = 1 s bound; any correlation between samples bends the slope.
#[test]
fn white_noise_is_angle_random_walk() {
    let white = WhiteNoise::new(0.002 * DEG_PER_ROOT_HOUR);
    let dt = 0.01;
    let len = 1_000_000;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x5EED_0001);
    let rates: Vec<f64> = (0..len).map(|_| white.sample(dt, &mut rng)).collect();
    let points = allan::at_factors(&rates, dt, &[10, 100, 1000]);
    for p in &points {
        let nu = edf(Noise::WhiteRate, len, p.factor);
        let expected = white.analytic_allan(p.tau);
        let bound = Z * relative_error(nu);
        let ratio = p.deviation / expected;
        assert!(
            (ratio - 1.0).abs() < bound,
            "τ = {} s: σ̂/σ = {ratio} (bound ±{bound})",
            p.tau
        );
    }
    // At τ = 1 s the deviation is N itself.
    let one = point(&points, 100);
    assert!((one.deviation / white.density - 1.0).abs() < Z * relative_error(15_000.0));
    let (a, b) = (point(&points, 10), point(&points, 1000));
    let slope = allan::slope(&a, &b);
    let bound = Z
        * (relative_error(edf(Noise::WhiteRate, len, 10))
            + relative_error(edf(Noise::WhiteRate, len, 1000)))
        / 100f64.ln();
    assert!(
        (slope + 0.5).abs() < bound,
        "slope {slope} (bound ±{bound})"
    );
}

/// Bias instability, floor 0.003 °/h over 1…1000 s, 4·10⁶ samples at dt = 1 s.
///
/// - The analytic curves: the continuous-time one within 5% of the floor over the band (the
///   requirement; it is within 0.1%), and the exact curve of the sampled sequence at every
///   τ = m·dt of the band likewise (it is within 1%).
/// - The estimates at τ = 1, 2, 5, …, 1000 s against the exact sampled curve: the process is
///   flicker in the band but a sum of Gauss–Markov terms, each white above and random-walk-like
///   below its correlation time, so ν is taken as the smallest of the white-, flicker- and
///   random-walk-rate formulas; at τ = 1000 s that is the random walk's ≈ M/m = 4000, a relative
///   standard error of 1.1%, and the bound Z× that = 5.6% (tighter at shorter τ: 0.3% at 1 s).
/// - And, as required, within 10% of the floor itself; the derived bound plus the 1% flatness
///   already implies it (6.6% at worst).
///
/// It fails for an unfitted sum (equal weights, even scaled to the right mean level, miss at the
/// band's edges), for a wrong Gauss–Markov drive, or for a floor mistaken for B (0.664× off).
/// (A start at 0 would not show here: the longest component, 3162 s, relaxes within 0.1% of
/// the record; the Gauss–Markov test checks the start.)
#[test]
fn bias_instability_is_flat() {
    let config = BiasInstability::new(0.003 * DEG_PER_HOUR);
    assert_eq!((config.tau_min, config.tau_max), (1.0, 1000.0));
    let dt = 1.0;
    let len = 4_000_000;

    // The continuous-time curve over the band, 1000 log-spaced points.
    let components = config.components();
    for j in 0..=1000 {
        let tau = 1000f64.powf(j as f64 / 1000.0);
        let d = sum_allan(&components, tau) / config.floor;
        assert!((d - 1.0).abs() < 0.05, "analytic at τ = {tau} s: {d}");
    }
    assert!((config.analytic_allan(31.0) / config.floor - 1.0).abs() < 0.05);

    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x5EED_0002);
    let mut state = BiasInstabilityState::new(config, dt, &mut rng);
    // The exact sampled curve at every m of the band.
    for m in 1..=1000 {
        let d = state.sampled_allan(m) / config.floor;
        assert!((d - 1.0).abs() < 0.05, "sampled analytic at m = {m}: {d}");
    }

    let rates: Vec<f64> = (0..len).map(|_| state.step(&mut rng)).collect();
    let factors = [1, 2, 5, 10, 20, 50, 100, 200, 500, 1000];
    for p in allan::at_factors(&rates, dt, &factors) {
        let m = p.factor;
        let nu = [Noise::WhiteRate, Noise::FlickerRate, Noise::RandomWalkRate]
            .map(|n| edf(n, len, m))
            .into_iter()
            .fold(f64::INFINITY, f64::min);
        let bound = Z * relative_error(nu);
        let ratio = p.deviation / state.sampled_allan(m);
        assert!(
            (ratio - 1.0).abs() < bound,
            "τ = {} s: σ̂/σ = {ratio} (bound ±{bound})",
            p.tau
        );
        let to_floor = p.deviation / config.floor;
        assert!(
            (to_floor - 1.0).abs() < 0.10,
            "τ = {} s: σ̂/floor = {to_floor}",
            p.tau
        );
    }
}

/// Rate random walk K = 0.01 °/h/√h, 4·10⁶ samples, at dt = 1 s and again at dt = 0.25 s.
///
/// - Value at m = 100 and 1000 (τ = 100 s and 1000 s at dt = 1 s) against the exact sampled
///   `K·√(dt(2m² + 1)/(6m))` (which is K·√(τ/3) to 2.5·10⁻⁵ and 2.5·10⁻⁷): random-walk
///   ν ≈ (M/m)(1 − 3m/M) = 40 000 and 4 000, relative standard errors 0.35% and 1.1%, bounds
///   1.8% and 5.6%.
/// - Slope between m = 100 and 10 000 (two decades of τ): ν(10 000) ≈ 397, standard error 3.5%;
///   the slope's standard error is at most (0.35% + 3.5%)/ln 100 = 0.0085, the bound ±0.042
///   around the exact sampled slope (1/2 − 1.1·10⁻⁵).
///
/// It fails for a wrong increment: K·dt instead of K·√dt is invisible at dt = 1 s but 2× off at
/// dt = 0.25 s; a process that is not a walk has slope 0 or −1/2.
#[test]
fn rate_random_walk() {
    let walk = RandomWalk::new(0.01 * DEG_PER_HOUR / 60.0);
    let len = 4_000_000;
    for (dt, seed) in [(1.0, 0x5EED_0003), (0.25, 0x5EED_0004)] {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let mut state = RandomWalkState::new(walk, dt);
        let rates: Vec<f64> = (0..len).map(|_| state.step(&mut rng)).collect();
        let points = allan::at_factors(&rates, dt, &[100, 1000, 10_000]);
        assert_eq!(points.len(), 3);
        for p in &points[..2] {
            let nu = edf(Noise::RandomWalkRate, len, p.factor);
            let bound = Z * relative_error(nu);
            let ratio = p.deviation / walk.sampled_allan(dt, p.factor);
            assert!(
                (ratio - 1.0).abs() < bound,
                "dt = {dt}, τ = {} s: σ̂/σ = {ratio} (bound ±{bound})",
                p.tau
            );
            let exact = walk.sampled_allan(dt, p.factor) / walk.analytic_allan(p.tau);
            assert!((exact - 1.0).abs() < 1e-4);
        }
        let (a, b) = (points[0], points[2]);
        let expected = (walk.sampled_allan(dt, b.factor) / walk.sampled_allan(dt, a.factor)).ln()
            / (b.tau / a.tau).ln();
        let bound = Z
            * (relative_error(edf(Noise::RandomWalkRate, len, a.factor))
                + relative_error(edf(Noise::RandomWalkRate, len, b.factor)))
            / (b.tau / a.tau).ln();
        let slope = allan::slope(&a, &b);
        assert!(
            (slope - expected).abs() < bound,
            "dt = {dt}: slope {slope}, expected {expected} (bound ±{bound})"
        );
        assert!((expected - 0.5).abs() < 1e-4);
    }
}

/// First-order Gauss–Markov, σ = 2, τ_c = 10 s, 4·10⁶ samples at dt = 1 s (φ = e^{−0.1}).
///
/// With the known zero mean, `ĉ(L) = Σ_{k<n−L} x_k x_{k+L}/(n − L)`. By Isserlis' theorem,
/// `Cov(x_k x_{k+L}, x_l x_{l+L}) = γ(d)² + γ(d + L)γ(d − L)` (d = l − k, γ(d) = σ²φ^|d|), so
/// `Var ĉ(L) ≈ (σ⁴/n)·Σ_d [φ^{2|d|} + φ^{|d+L|+|d−L|}]`
/// `= (σ⁴/n)·[(1 + φ²)/(1 − φ²) + (2L + 1)φ^{2L} + 2φ^{2L+2}/(1 − φ²)]`:
///
/// - lag L = τ_c/dt = 10: expected σ²e^{−1} = 1.4715 exactly (φ^L = e^{−1}); standard error
///   0.0075 (0.51%), bound ±2.6%;
/// - lag 0, the stationary variance σ² = 4: standard error σ²·√(2(1 + φ²)/((1 − φ²)n)) = 0.0090
///   (0.22%), bound ±1.1%.
/// - The start: 20 000 fresh states' x₀ must be N(0, σ²): the sample variance has relative
///   standard error √(2/n) = 1%, bound ±5%; the mean, σ/√n, bound ±0.071.
///
/// It fails for a wrong φ (τ_c 10% off moves the lag-10 correlation by 9.5%), a wrong drive
/// (σ·√(dt/τ_c) instead of σ·√(1 − φ²) gives variance 0.55σ²) or a start at 0.
#[test]
fn gauss_markov_correlation_and_variance() {
    let config = GaussMarkov::new(2.0, 10.0);
    let dt = 1.0;
    let n = 4_000_000;
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x5EED_0005);
    let mut state = GaussMarkovState::new(config, dt, &mut rng);
    let phi = state.phi();
    assert!((phi - (-0.1f64).exp()).abs() < 1e-15);
    let x: Vec<f64> = (0..n).map(|_| state.step(&mut rng)).collect();
    let var = config.sigma * config.sigma;
    let c =
        |lag: usize| x.iter().zip(&x[lag..]).map(|(a, b)| a * b).sum::<f64>() / (n - lag) as f64;
    let phi2 = phi * phi;
    let lag = 10;
    let l = lag as f64;
    let se_lag = var
        * ((1.0 + phi2) / (1.0 - phi2)
            + (2.0 * l + 1.0) * phi.powi(2 * lag as i32)
            + 2.0 * phi.powi(2 * lag as i32 + 2) / (1.0 - phi2))
            .sqrt()
        / ((n - lag) as f64).sqrt();
    let expected = var * (-1.0f64).exp();
    let got = c(lag);
    assert!(
        (got - expected).abs() < Z * se_lag,
        "ĉ({lag}) = {got}, expected {expected} ± {}",
        Z * se_lag
    );
    let se_var = var * (2.0 * (1.0 + phi2) / ((1.0 - phi2) * n as f64)).sqrt();
    let got = c(0);
    assert!(
        (got - var).abs() < Z * se_var,
        "ĉ(0) = {got}, expected {var} ± {}",
        Z * se_var
    );

    // The stationary start.
    let starts = 20_000;
    let x0: Vec<f64> = (0..starts)
        .map(|_| GaussMarkovState::new(config, dt, &mut rng).value())
        .collect();
    let mean = x0.iter().sum::<f64>() / starts as f64;
    let s2 = x0.iter().map(|v| v * v).sum::<f64>() / starts as f64;
    assert!(mean.abs() < Z * config.sigma / (starts as f64).sqrt());
    assert!(
        (s2 / var - 1.0).abs() < Z * (2.0 / starts as f64).sqrt(),
        "{s2}"
    );
}

/// The definition, summed directly: O(M·m), independent of the estimator's phase form.
fn direct(y: &[f64], m: usize) -> f64 {
    let terms = y.len() - 2 * m + 1;
    let sum: f64 = (0..terms)
        .map(|j| {
            let inner: f64 = (j..j + m).map(|i| y[i + m] - y[i]).sum();
            inner * inner
        })
        .sum();
    (sum / (2.0 * (m * m) as f64 * terms as f64)).sqrt()
}

/// The estimator on sequences whose Allan deviation is known exactly.
#[test]
fn allan_estimator_exact_values() {
    // A hand-computed example, y = 3 1 4 1 5 9 2 (M = 7):
    // m = 1: differences −2 3 −3 4 4 −7, Σ² = 103 over 6 terms: σ² = 103/(2·1·6);
    // m = 2: inner sums 1 1 9 5, Σ² = 108 over 4 terms: σ² = 108/(2·4·4);
    // m = 3: inner sums 7 10, Σ² = 149 over 2 terms: σ² = 149/(2·9·2);
    // m = 4: M < 2m + 1, none.
    let y = [3.0, 1.0, 4.0, 1.0, 5.0, 9.0, 2.0];
    for (m, var) in [(1, 103.0 / 12.0), (2, 108.0 / 32.0), (3, 149.0 / 36.0)] {
        let got = allan::overlapping(&y, 0.5, m).unwrap();
        assert!((got - f64::sqrt(var)).abs() < 1e-12, "m = {m}: {got}");
    }
    assert_eq!(allan::overlapping(&y, 0.5, 4), None);
    assert_eq!(allan::overlapping(&y, 0.5, 0), None);

    // A rate ramp y_k = c·k (a rate changing at R = c/dt): y_{i+m} − y_i = c·m, each inner sum
    // c·m², so σ² = c²m⁴/(2m²) and σ = c·m/√2 = R·τ/√2 (the rate ramp of IEEE Std 952) at every m.
    let (c, dt) = (0.37, 0.01);
    let ramp: Vec<f64> = (0..1000).map(|k| c * k as f64).collect();
    let points = allan::octave(&ramp, dt);
    assert_eq!(points.len(), 9); // m = 1 … 256 ≤ 1000/3
    for p in &points {
        let expected = c * p.factor as f64 / 2f64.sqrt();
        assert!(
            (p.deviation / expected - 1.0).abs() < 1e-9,
            "m = {}",
            p.factor
        );
    }
    assert!((allan::slope(&points[2], &points[7]) - 1.0).abs() < 1e-9);

    // The Nyquist tone y_k = a·(−1)^k: for even m every inner sum cancels (σ = 0); for odd m,
    // y_{i+m} = −y_i, the inner sum is −2·(±a), and σ = √(4a²/(2m²)) = √2·a/m.
    let a = 1.5;
    let tone: Vec<f64> = (0..101).map(|k| if k % 2 == 0 { a } else { -a }).collect();
    for m in 1..=33 {
        let got = allan::overlapping(&tone, 1.0, m).unwrap();
        let expected = if m % 2 == 0 {
            0.0
        } else {
            2f64.sqrt() * a / m as f64
        };
        assert!((got - expected).abs() < 1e-12, "m = {m}: {got}");
    }

    // Arbitrary data with a large offset: the phase form equals the direct double sum.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(0x5EED_0006);
    let white = WhiteNoise::new(1.0);
    let data: Vec<f64> = (0..2001)
        .map(|_| 1e3 + white.sample(1.0, &mut rng))
        .collect();
    for m in [1, 2, 3, 7, 50, 333, 666, 1000] {
        let got = allan::overlapping(&data, 1.0, m).unwrap();
        let want = direct(&data, m);
        assert!((got / want - 1.0).abs() < 1e-9, "m = {m}: {got} vs {want}");
    }
    // dt only labels τ.
    assert_eq!(
        allan::overlapping(&data, 1.0, 7),
        allan::overlapping(&data, 0.001, 7)
    );

    // The slope of two points.
    let p = |tau, deviation| Point {
        tau,
        deviation,
        factor: 1,
        terms: 1,
    };
    assert!((allan::slope(&p(1.0, 1.0), &p(100.0, 0.1)) + 0.5).abs() < 1e-15);
}
