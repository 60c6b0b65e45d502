//! Scenario loaders shared by the simulator's integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

use northfinder_sim::Scenario;

/// The overrides that switch the paper scenario's white noise off.
pub const NOISE_OFF: [&str; 2] = [
    "gyro.white_noise_deg_h=0.0",
    "accelerometer.white_noise_ug=0.0",
];

/// The shipped scenario file `scenarios/NAME.toml`.
pub fn scenario_path(name: &str) -> PathBuf {
    PathBuf::from(format!(
        "{}/../../scenarios/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
}

/// The owned form of `table.key=value` overrides.
pub fn overrides(set: &[&str]) -> Vec<String> {
    set.iter().map(|s| s.to_string()).collect()
}

/// The shipped scenario `name` with the overrides `set`.
pub fn scenario(name: &str, set: &[&str]) -> Scenario {
    Scenario::read_path_with(&scenario_path(name), &overrides(set)).unwrap()
}

/// The paper scenario with the overrides `set`.
pub fn paper(set: &[&str]) -> Scenario {
    scenario("paper", set)
}

/// The paper scenario without its white noise, with the overrides `set`.
pub fn noise_free_paper(set: &[&str]) -> Scenario {
    let mut all = NOISE_OFF.to_vec();
    all.extend_from_slice(set);
    paper(&all)
}

/// Solves one pair's samples (rates or increments, as `gyro` says) with the site and nominal
/// geometry of `truth` and the default options, as a user solves a record: through the one way
/// in ([`northfinder_solve::solve_rows`]). A refusal of the core is returned as it is.
pub fn solve(
    method: northfinder_solve::Method,
    truth: &northfinder_sim::scenario::Truth,
    samples: impl IntoIterator<Item = northfinder_core::Sample, IntoIter: Clone>,
    gyro: northfinder_solve::GyroOutput,
) -> Result<northfinder_core::Solution, northfinder_core::Error> {
    let setup = northfinder_solve::Setup::new(truth.site, truth.geometry)?;
    let rows = samples.into_iter().map(northfinder_solve::Row::from);
    northfinder_solve::solve_rows(
        &setup,
        method,
        northfinder_solve::Layout::pair(gyro),
        northfinder_solve::Pairing::All,
        rows,
    )
    .map(|assessed| assessed.solution)
    .map_err(|e| match e {
        northfinder_solve::SolveError::Core(e) => e,
        e => panic!("not a core error: {e}"),
    })
}
