//! The price of a gap: the paper scenario's Monte Carlo with one 2-s gap at a random place in
//! each 72-s record (200 rows left out) against the same records whole, the same noise (common
//! random numbers), for each lock-in method. Run:
//! `cargo run --release -p northfinder-sim --example gaps [TRIALS] [GAP_S]`.

use northfinder_core::angle::wrap_pi;
use northfinder_core::units::ARCMIN;
use northfinder_sim::simulate::{rng, Simulator};
use northfinder_sim::Scenario;
use northfinder_solve::{solve_rows, Method, Pairing};
use rand::{Rng, SeedableRng};

fn main() {
    let trials: u64 = std::env::args().nth(1).map_or(2000, |t| t.parse().unwrap());
    let gap_s: f64 = std::env::args().nth(2).map_or(2.0, |t| t.parse().unwrap());
    let sc = Scenario::read_path("scenarios/paper.toml".as_ref()).unwrap();
    let sim = Simulator::new(&sc);
    let (setup, layout) = (sim.setup().unwrap(), sim.layout());
    let truth = sim.truth().attitude.azimuth;
    let gap = (gap_s * sc.sampling.rate_hz).round() as usize;
    let mut where_ = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(99);
    for method in Method::DYNAMIC {
        let (mut whole, mut gapped) = (Vec::new(), Vec::new());
        for trial in 0..trials {
            let rows: Vec<_> = sim.readings(rng(1, trial)).collect();
            let at = where_.random_range(1..rows.len() - gap - 1);
            let kept: Vec<_> = rows[..at]
                .iter()
                .chain(&rows[at + gap..])
                .copied()
                .collect();
            let error = |rows: Vec<_>| {
                let s = solve_rows(&setup, method, layout, Pairing::All, rows).unwrap();
                wrap_pi(s.solution.attitude.azimuth - truth) / ARCMIN
            };
            whole.push(error(rows));
            gapped.push(error(kept));
        }
        let sd = |x: &[f64]| {
            let m = x.iter().sum::<f64>() / x.len() as f64;
            (x.iter().map(|v| (v - m).powi(2)).sum::<f64>() / (x.len() as f64 - 1.0)).sqrt()
        };
        let (a, b) = (sd(&whole), sd(&gapped));
        println!(
            "{}: σ whole {a:.4}′, with one {gap_s}-s gap {b:.4}′: ratio {:.4} (information left: √(72/{}) = {:.4}); {trials} trials",
            method.name(),
            b / a,
            72.0 - gap_s,
            (72.0 / (72.0 - gap_s)).sqrt()
        );
    }
}
