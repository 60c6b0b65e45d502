//! The error budget against its closed forms and against the Monte Carlo.

use northfinder_core::bound::{azimuth_crlb, SQUARE_WAVE_PENALTY};
use northfinder_core::units::DEG_PER_HOUR;
use northfinder_sim::study::budget::{budget, noise_free};
use northfinder_sim::study::montecarlo::run;
use northfinder_solve::Method;

mod common;

use common::scenario;

/// The paper scenario's budget is its white noise: the Cramér–Rao bound for the sine and the
/// optimal methods, π/(2√2) times it for the paper's (Parseval, to the 0.5% the spectral window's
/// truncated harmonics allow), and no bias.
#[test]
fn paper_budget_is_the_bound() {
    let sc = scenario("paper", &[]);
    let truth = sc.truth();
    let n = 0.05 * DEG_PER_HOUR / 10.0;
    let crlb = azimuth_crlb(n, 72.0, &truth.site, truth.geometry.gyro.skew);
    for method in Method::DYNAMIC {
        let b = budget(&sc, method).unwrap();
        let expected = match method {
            Method::Paper => SQUARE_WAVE_PENALTY * crlb,
            _ => crlb,
        };
        // The accelerometer's term (via the tilt) adds ≈ 1e-5 of it in quadrature.
        assert!(
            (b.sigma() / expected - 1.0).abs() < 5e-3,
            "{method:?}: {}",
            b.sigma() / expected
        );
        assert_eq!(b.bias(), 0.0);
    }
}

/// On the navigation-grade instrument with only its random gyro errors on (ARW, bias
/// instability, a Gauss–Markov drift, random ripple), the budget's σ predicts the Monte Carlo's:
/// 400 trials, relative standard error of a σ 1/√798 = 3.5%, bound 4 SE = 14% — for the optimal
/// method, which removes the ripple, and the sine method, which does not.
#[test]
fn budget_predicts_the_monte_carlo() {
    let nav = scenario("navigation-grade", &[]);
    let mut sc = noise_free(&nav);
    sc.gyro.angle_random_walk_deg_rt_h = 0.002;
    sc.gyro.bias_instability_deg_h = 0.01;
    sc.gyro.markov_sigma_deg_h = 0.005;
    sc.gyro.markov_tau_s = 60.0;
    sc.platform.ripple_random = 3e-6;
    sc.platform.ripple_bandwidth_hz = 1.0;
    for method in [Method::Optimal, Method::Sine] {
        let predicted = budget(&sc, method).unwrap().sigma();
        let measured = run(&sc, method, 400, 5).unwrap().azimuth.std;
        assert!(
            (measured / predicted - 1.0).abs() < 0.14,
            "{method:?}: measured {measured}, predicted {predicted}"
        );
    }
}

/// A method that cannot solve the error-free record (here the band-pass, whose ring-down leaves
/// no steady revolution in the paper scenario's 72 s) has that record's refusal for its budget,
/// the same refusal a plain solve of it gives; and its presence changes nothing in the other
/// methods' budgets.
#[test]
fn a_refused_method_leaves_the_others_as_they_are() {
    use northfinder_sim::simulate::{rng, Simulator};
    use northfinder_sim::study::budget::{budgets, Budget, BudgetError};
    let sc = scenario("paper", &[]);
    let with = budgets(
        &sc,
        &[Method::Paper, Method::PaperBandPass, Method::Optimal],
    );
    let without = budgets(&sc, &[Method::Paper, Method::Optimal]);
    let refusal = Simulator::new(&noise_free(&sc))
        .solve(Method::PaperBandPass, rng(0, 0))
        .expect_err("the band-pass rings down past the record");
    assert!(
        matches!(refusal, northfinder_solve::SolveError::RingDown { .. }),
        "{refusal:?}"
    );
    let refused = with[1].as_ref().expect_err("the band-pass is refused");
    assert_eq!(refused.error, refusal);
    assert_eq!(refused.term, "nothing (the error-free instrument)");
    let ok = |b: &Result<Budget, BudgetError>| b.as_ref().expect("solved").clone();
    assert_eq!(ok(&with[0]), ok(&without[0]));
    assert_eq!(ok(&with[2]), ok(&without[1]));
}
