//! The calibration's σ honest over many campaigns of the navigation-grade instrument on a lab
//! turntable (`scenarios/navigation-grade-lab.toml`: 8 headings 45° apart, both spin
//! directions, 144 s each), every parameter against its truth; and the heading a calibration
//! leaves unbiased, its spread the calibration's own σ.
//!
//! The figures of the closing note are the ignored test's, with 200 campaigns:
//! `cargo test --release -p northfinder-sim --test calibration_coverage -- --ignored --nocapture`.

use std::path::Path;

use northfinder_core::units::ARCMIN;
use northfinder_sim::calibration::unit;
use northfinder_sim::study::calibration::{coverage, Coverage};
use northfinder_sim::Scenario;
use northfinder_solve::Method;

fn lab() -> Scenario {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/navigation-grade-lab.toml");
    Scenario::read_path(&path).unwrap()
}

fn print(c: &Coverage, campaigns: u64) {
    println!("{campaigns} campaigns");
    println!(
        "  {:<24} {:>12} {:>12} {:>12} {:>8} {:>8} {:>8}  unit",
        "parameter", "truth", "mean", "mean σ", "z std", "≤2σ", "≤3σ"
    );
    for p in &c.parameters {
        let (u, size) = unit(p.name).unwrap_or(("", 1.0));
        println!(
            "  {:<24} {:>12.4} {:>12.4} {:>12.4} {:>8.3} {:>8.3} {:>8.3}  {u}",
            p.name,
            p.truth / size,
            p.mean / size,
            p.sigma / size,
            p.z_spread,
            p.within_2sigma,
            p.within_3sigma
        );
    }
    for l in &c.left {
        println!(
            "  {}: heading's fixed error {:+.4}′ before; after: mean {:+.4}′ (± {:.4}′), spread \
             {:.4}′, the calibration's own σ {:.4}′",
            l.method.name(),
            l.before / ARCMIN,
            l.after.mean / ARCMIN,
            l.after.std / ARCMIN / (campaigns as f64).sqrt(),
            l.after.std / ARCMIN,
            l.sigma / ARCMIN
        );
    }
}

/// 40 campaigns, seed 1. Bounds from the statistics of 40 draws: the fraction within 2σ has a
/// binomial standard error √(0.954·0.046/40) = 0.033, so ≥ 0.84 is 3.5 of them below 0.954;
/// within 3σ (0.997) ≥ 0.9 allows four misses, whose chance is below 1e-4 for honest σ; the
/// spread of z, from 40 values, has a standard error of 11% and the Birge-scaled σ (26
/// degrees of freedom) a Student-t spread of 1.04, so 0.65–1.4. The heading's mean after
/// calibration is within 3.5 of its standard errors of 0, and its spread within 0.65–1.4 of the
/// calibration's own σ.
#[test]
fn the_calibrations_sigma_is_honest_over_campaigns() {
    let campaigns = 40;
    let c = coverage(&lab(), campaigns, 1, &[Method::Optimal], &|| {}).unwrap();
    print(&c, campaigns);
    let names: Vec<&str> = c.parameters.iter().map(|p| p.name).collect();
    for name in [
        "gyro.azimuth_offset",
        "gyro.gain",
        "gyro.spin.linear",
        "gyro.drift",
        "accel.azimuth_offset",
        "accel.gain",
        "accel.bias",
    ] {
        assert!(names.contains(&name), "{name} not estimated");
    }
    for p in &c.parameters {
        assert_eq!(p.campaigns as u64, campaigns);
        assert!(
            p.within_2sigma >= 0.84,
            "{}: {} within 2σ",
            p.name,
            p.within_2sigma
        );
        assert!(
            p.within_3sigma >= 0.9,
            "{}: {} within 3σ",
            p.name,
            p.within_3sigma
        );
        assert!(
            (0.65..=1.4).contains(&p.z_spread),
            "{}: z spread {}",
            p.name,
            p.z_spread
        );
    }
    let l = &c.left[0];
    let se = l.after.std / (campaigns as f64).sqrt();
    assert!(
        l.after.mean.abs() <= 3.5 * se,
        "left {} ± {se}",
        l.after.mean
    );
    let ratio = l.after.std / l.sigma;
    assert!((0.65..=1.4).contains(&ratio), "spread over σ {ratio}");
}

#[test]
#[ignore = "the closing note's figures: 200 campaigns, two methods (a few minutes)"]
fn two_hundred_campaigns() {
    let campaigns = 200;
    let c = coverage(
        &lab(),
        campaigns,
        1000,
        &[Method::Optimal, Method::Paper],
        &|| {},
    )
    .unwrap();
    print(&c, campaigns);
}

/// The lab campaign with `headings` headings equally spaced, each spun both ways, `duration`
/// s a record.
fn campaign_of(headings: usize, duration: f64) -> Scenario {
    let mut sc = lab();
    sc.campaign.position = (0..headings)
        .flat_map(|k| {
            [5.0, -5.0].map(|rate| northfinder_sim::scenario::PositionSpec {
                heading_deg: Some(360.0 / headings as f64 * k as f64),
                rate_deg_s: Some(rate),
                duration_s: Some(duration),
                ..Default::default()
            })
        })
        .collect();
    sc
}

#[test]
#[ignore = "the closing note's figure: how many positions, how long each (a minute)"]
fn positions_needed() {
    println!("the calibration's own σ at the lab's heading (optimal; mean of 4 campaigns), arcmin");
    println!(
        "  {:>9} {:>8} {:>8} {:>8}",
        "positions", "72 s", "144 s", "288 s"
    );
    for headings in [2, 4, 8, 16] {
        let row: Vec<String> = [72.0, 144.0, 288.0]
            .iter()
            .map(|&d| {
                let c =
                    coverage(&campaign_of(headings, d), 4, 7, &[Method::Optimal], &|| {}).unwrap();
                format!("{:>8.3}", c.left[0].sigma / ARCMIN)
            })
            .collect();
        println!("  {:>9} {}", 2 * headings, row.join(" "));
    }
}
