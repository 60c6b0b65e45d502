//! The optimal method: exact on noise-free records whatever the rate ripple, at the Cramér–Rao
//! bound on white noise, with an honest σ of its own; and the paper method beside it.

use northfinder_core::angle::wrap_pi;
use northfinder_core::bound::azimuth_crlb;
use northfinder_core::units::{ARCMIN, DEG};
use northfinder_sim::simulate::Simulator;
use northfinder_sim::study::montecarlo::run;
use northfinder_solve::Method;

mod common;
use northfinder_solve::GyroOutput;

use common::{noise_free_paper, paper};

/// Noise-free, with a 2·10⁻⁴ ripple at 1× and at 2× the rotation frequency, alone and together
/// (which costs the paper's and the sine lock-in degrees; a larger one the steadiness gate would
/// rightly call unsteady): the optimal method removes it, in all octants and both spin
/// directions; its own σ is small beside the white-noise record's 7.8·10⁻⁵ rad (0.27′): the side
/// fit takes the ripple's second-order harmonics (≈ cos β·ω·r₁·r₂ at 3×, cos β·ω·r²/2 at 2×,
/// which the encoder fit's first-order rate does not predict) for noise: either ripple alone
/// ≤ 1.45·10⁻⁵ rad measured, under 2·10⁻⁵ rad, at most 3% of the noisy record's σ in
/// quadrature; both, whose line at 3× then sets the level as a base rocking at 2× would
/// (2.2·10⁻⁵ rad measured), under 3·10⁻⁵ rad, 7%. Its removal is the encoder fit's first-order rate
/// `α̇ ≈ ω·(1 + b·cos − a·sin)`: exact to 1e-5° for either ripple alone (measured ≈ 3e-6°), and
/// with both, off by their cross term, second order: a rate error of at most ≈ cos β·ω·r₁·r₂
/// against the Earth-rate signal Ω cos φ·sin β, so the bound is 1e-5° plus that ratio (2.2e-3°
/// here; measured 0.3–0.4 of it).
#[test]
fn noise_free_ripple_is_removed() {
    for (r1, r2) in [(2e-4, 0.0), (0.0, 2e-4), (2e-4, 2e-4)] {
        for azimuth in [10.0, 60.0, 100.0, 170.0, 190.0, 260.0, 280.0, 350.0] {
            for rate in ["5.0", "-5.0"] {
                let sc = noise_free_paper(&[
                    &format!("vehicle.azimuth_deg={azimuth}"),
                    &format!("platform.rate_deg_s={rate}"),
                    &format!("platform.ripple_1x={r1:e}"),
                    &format!("platform.ripple_2x={r2:e}"),
                    "platform.ripple_2x_phase_deg=40.0",
                    "sampling.duration_s=73.0",
                ]);
                let sim = Simulator::new(&sc);
                let truth = *sim.truth();
                let record = sim.record(1);
                let solve = |method| {
                    common::solve(method, &truth, record.samples(0, 0), GyroOutput::Rate).unwrap()
                };
                let s = solve(Method::Optimal);
                let paper = solve(Method::Paper);
                let err = wrap_pi(s.attitude.azimuth - truth.attitude.azimuth) / DEG;
                let perr = wrap_pi(paper.attitude.azimuth - truth.attitude.azimuth) / DEG;
                let (beta, phi) = (truth.geometry.gyro.skew, truth.site.latitude);
                let cross = beta.cos() * sc.platform.rate_deg_s.abs() * DEG * r1 * r2
                    / (northfinder_core::earth::EARTH_RATE * phi.cos() * beta.sin());
                let bound = 1e-5 + cross / DEG;
                assert!(
                    err.abs() < bound,
                    "r {r1} {r2}, A {azimuth}, ω {rate}: error {err:e}° (bound {bound:e}°)"
                );
                // Both ripples make a line at 3× (their cross term), which the σ counts as
                // it would a base rocking at 2× ([`northfinder_core::beside::Solved::heading_level`]).
                let sigma_bound = if r1 * r2 > 0.0 { 3e-5 } else { 2e-5 };
                assert!(
                    s.sigma.azimuth < sigma_bound,
                    "r {r1} {r2}, A {azimuth}, ω {rate}: σ {}",
                    s.sigma.azimuth
                );
                if r1 > 0.0 {
                    // The 1× ripple is what enters the heading (2× alone makes no 1× signal).
                    assert!(perr.abs() > 0.3, "the paper method should suffer: {perr}°");
                }
            }
        }
    }
}

/// 2000 trials of the paper scenario with the optimal method. Bounds from the sampling
/// statistics, n = 2000 (fixed seed):
/// - the azimuth σ's relative standard error is 1/√(2(n−1)) = 1.58%: σ within 4 SE = 6.3% of the
///   Cramér–Rao bound (the method is the bound's estimator: no penalty factor);
/// - each trial's own σ is the noise beside the rotation frequency (12 degrees of freedom) times
///   the coverage factor 1.1157: its mean is 1.1157·E[√(χ²₁₂/12)] = 1.1157 × 0.97941 = 1.0927
///   times the bound, each trial's relative SD 1.1157·√(1 − 0.97941²) = 0.225, the mean's SE
///   0.225/√2000 = 0.50%: within 4 SE, [1.073, 1.113];
/// - the fraction of trials with |error| < 2σ is binomial around 0.9545, SE √(p(1−p)/n) = 0.47%:
///   within 4 SE, [0.936, 0.973].
#[test]
fn at_the_bound_with_an_honest_sigma() {
    let sc = paper(&[]);
    let out = run(&sc, Method::Optimal, 2000, 1).unwrap();
    let truth = sc.truth();
    let n = 0.05 * northfinder_core::units::DEG_PER_HOUR / 100f64.sqrt();
    let crlb = azimuth_crlb(n, 72.0, &truth.site, truth.geometry.gyro.skew);
    let ratio = out.azimuth.std / crlb;
    assert!((ratio - 1.0).abs() < 0.063, "σ/CRLB = {ratio}");
    let reported = out.azimuth_reported_sigma / crlb;
    assert!(
        (1.073..=1.113).contains(&reported),
        "reported σ/CRLB = {reported}"
    );
    let f = out.azimuth_within_2sigma;
    assert!((0.936..=0.973).contains(&f), "within 2σ: {f}");
}

/// With a 10⁻⁴ ripple at the rotation frequency (noise on): the optimal method's σ stays at its
/// ripple-free value (same seed: the same white noise, so the two σ must agree to 1%), its mean
/// within 4 standard errors of zero; the paper method is biased by the closed form's ≈ 155′.
#[test]
fn ripple_costs_the_optimal_method_nothing() {
    let clean = run(&paper(&[]), Method::Optimal, 500, 3).unwrap();
    let rippled = run(
        &paper(&["platform.ripple_1x=1e-4"]),
        Method::Optimal,
        500,
        3,
    )
    .unwrap();
    let r = rippled.azimuth.std / clean.azimuth.std;
    assert!((r - 1.0).abs() < 0.01, "σ ratio {r}");
    let se = rippled.azimuth.std / 500f64.sqrt();
    assert!(
        rippled.azimuth.mean.abs() < 4.0 * se,
        "mean {}′",
        rippled.azimuth.mean / ARCMIN
    );
    let paper = run(&paper(&["platform.ripple_1x=1e-4"]), Method::Paper, 100, 3).unwrap();
    assert!(paper.azimuth.mean.abs() > 100.0 * ARCMIN);
}

/// Over four revolutions too, each trial's σ is the noise beside the rotation frequency (12
/// degrees of freedom at any length) times 1.1157: on white noise (the paper scenario for 288 s,
/// 1000 trials) the mean reported σ over the measured σ is 1.0927 (as above), within 4 SE of the
/// two (the mean's 0.71%, the measured σ's 1/√(2·999) = 2.2%: 2.3% together, ±9.3%); the
/// fraction of errors within twice it is P(|t₁₂| < 2·1.1157) = 0.9545, binomial SE 0.66%: within
/// 4 SE, [0.928, 0.981].
#[test]
fn long_records_report_the_noise_beside_the_rotation_frequency() {
    let out = run(
        &paper(&["sampling.duration_s=288.0"]),
        Method::Optimal,
        1000,
        2,
    )
    .unwrap();
    let ratio = out.azimuth_reported_sigma / out.azimuth.std;
    assert!(
        (0.999..=1.186).contains(&ratio),
        "reported/measured {ratio}"
    );
    let f = out.azimuth_within_2sigma;
    assert!((0.928..=0.981).contains(&f), "within 2σ: {f}");
}

/// A gyro whose bias drifts linearly, b(t) = b₀ + k·t (k = 0.05 °/h per minute): the plain
/// optimal method lets the trend into the quadrature part (the sine window is antisymmetric about
/// the record's middle: ∫ t·sin α dα ≠ 0), a heading error of arcminutes; fitted jointly
/// (`Config::linear_drift`) the trend is gone, the heading exact to 1e-6° and the mean drift the
/// ramp's mid-value. Noise-free, one and two revolutions.
#[test]
fn linear_drift_is_fitted_jointly() {
    use northfinder_core::units::DEG_PER_HOUR;
    for duration in ["72.0", "144.0"] {
        let sc = noise_free_paper(&[&format!("sampling.duration_s={duration}")]);
        let sim = Simulator::new(&sc);
        let truth = *sim.truth();
        let k = 0.05 * DEG_PER_HOUR / 60.0;
        let samples: Vec<_> = sim
            .record(1)
            .samples(0, 0)
            .map(|s| northfinder_core::Sample {
                gyro: s.gyro + k * s.time,
                ..s
            })
            .collect();
        let config = |linear| {
            let mut setup = sim.setup().unwrap();
            setup.linear_drift = linear;
            setup.config(Method::Optimal).unwrap()
        };
        let plain = northfinder_core::NorthFinder::run(config(false), samples.clone()).unwrap();
        let fitted = northfinder_core::NorthFinder::run(config(true), samples.clone()).unwrap();
        let err = |s: &northfinder_core::Solution| {
            wrap_pi(s.attitude.azimuth - truth.attitude.azimuth) / DEG
        };
        assert!(
            err(&plain).abs() > 1.0 / 60.0,
            "{duration}: plain {}°",
            err(&plain)
        );
        assert!(
            err(&fitted).abs() < 1e-6,
            "{duration}: fitted {}°",
            err(&fitted)
        );
        let t_mid = 0.5 * (samples.len() as f64 - 1.0) / 100.0;
        let expected = truth.gyro_drift + k * t_mid;
        assert!(
            ((fitted.gyro_drift - expected) / expected).abs() < 1e-3,
            "{duration}: drift {} vs {}",
            fitted.gyro_drift / DEG_PER_HOUR,
            expected / DEG_PER_HOUR
        );
        // The square wave has no such fit: refused.
        let mut square = config(true);
        square.reference = northfinder_core::Reference::Square;
        let e = northfinder_core::NorthFinder::run(square, samples).unwrap_err();
        assert_eq!(e, northfinder_core::Error::DriftModelNeedsSine);
    }
}
