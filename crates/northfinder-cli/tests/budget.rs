//! `budget`: the predicted error budget.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

mod common;

use common::*;

/// `budget --json`: for the paper scenario, the optimal method's predicted σ is the Cramér–Rao
/// bound 0.2694′ (DESIGN.md §6; Parseval to 0.5%), the paper method's 1.111 × it; a bad override
/// is refused, naming it.
#[test]
fn budget_predicts_the_bound() {
    let r = ok(paper_cmd("budget", &["--json"]));
    let v = r.json();
    let optimal = num(&v["methods"]["optimal"], "azimuth_sigma_arcmin");
    let paper = num(&v["methods"]["paper"], "azimuth_sigma_arcmin");
    assert!((optimal / 0.26936 - 1.0).abs() < 5e-3, "optimal {optimal}′");
    assert!(
        (paper / (0.26936 * 1.1107) - 1.0).abs() < 5e-3,
        "paper {paper}′"
    );
    fails(paper_cmd("budget", &["--set", "gyro.bogus=1"]), &["bogus"]);
}
