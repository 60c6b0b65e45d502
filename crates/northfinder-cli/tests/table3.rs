//! `table3`: the paper's table of ten groups.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

mod common;

use common::*;

#[test]
fn table3_prints_ten_groups_then_mean_and_std() {
    let r = ok(paper_cmd("table3", &["--seed", "3"]));
    let mut groups = Vec::new();
    let mut summary = Vec::new();
    for line in r.stdout.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        if t.len() != 9 || t[1..].iter().any(|c| c.parse::<f64>().is_err()) {
            continue;
        }
        match t[0].parse::<u64>() {
            Ok(k) => groups.push(k),
            Err(_) => summary.push(t[0].to_owned()),
        }
    }
    assert_eq!(groups, (1..=10).collect::<Vec<_>>(), "{}", r.stdout);
    assert_eq!(summary, ["mean", "std"], "{}", r.stdout);
    assert!(r.stdout.contains("truth: azimuth 60°"), "{}", r.stdout);
    assert!(r.stderr.is_empty(), "{}", r.describe());

    let v = ok(paper_cmd("table3", &["--seed", "3", "--json"])).json();
    let groups = v["groups"].as_array().expect("groups");
    assert_eq!(groups.len(), 10, "{v:#}");
    assert_eq!(v["method"].as_str(), Some("paper"));
    assert_eq!(num(&v["truth"], "azimuth_deg"), 60.0);
    // Group k is Monte Carlo trial k − 1 of the seed.
    let mc = montecarlo_json(10, 3, "paper");
    let mean_err = groups
        .iter()
        .map(|g| num(g, "azimuth_error_arcmin"))
        .sum::<f64>()
        / 10.0;
    assert!((mean_err - num(&mc["azimuth_error_arcmin"], "mean")).abs() < 1e-9);
    assert!((num(&v["mean"], "azimuth_error_arcmin") - mean_err).abs() < 1e-9);
    for g in groups {
        let err = angle_diff_deg(num(g, "azimuth_deg"), 60.0) * 60.0;
        assert!((err - num(g, "azimuth_error_arcmin")).abs() < 1e-6, "{g}");
        assert!(num(g, "pitch_error_arcsec").abs() < 5.0, "{g}");
    }
}
