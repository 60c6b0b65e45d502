//! The streaming north finder under a profiler: the paper scenario's record pushed sample by
//! sample, N times (default 2000), printing the time per sample. Run it from the repository root
//! under `perf record` or `valgrind --tool=callgrind`:
//!
//! ```sh
//! cargo build --release -p northfinder-sim --example profile_stream
//! target/release/examples/profile_stream paper 2000     # or sine, optimal
//! valgrind --tool=callgrind target/release/examples/profile_stream paper 20
//! ```
//!
//! `profile_stream simulate:SCENARIO.toml N` instead generates N records of a scenario (the record
//! generator's profile, e.g. `simulate:scenarios/navigation-grade.toml 2`).
//!
//! (`cargo bench -p northfinder-sim -- streaming_push` is the benchmark; this is its profiling
//! twin, one process doing nothing else.)

use northfinder_core::NorthFinder;
use northfinder_sim::simulate::Simulator;
use northfinder_sim::Scenario;
use northfinder_solve::Method;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let name = std::env::args().nth(1).unwrap_or_else(|| "paper".into());
    if let Some(path) = name.strip_prefix("simulate:") {
        return simulate(path);
    }
    let method = Method::from_name(&name).ok_or_else(|| format!("no method `{name}`"))?;
    let repeats: usize = match std::env::args().nth(2) {
        Some(n) => n.parse()?,
        None => 2000,
    };
    let sc = Scenario::read_path("scenarios/paper.toml".as_ref())?;
    let sim = Simulator::new(&sc);
    let samples: Vec<_> = sim.record(1).samples(0, 0).collect();
    let config = sim.setup()?.config(method)?;
    let start = std::time::Instant::now();
    let mut azimuths = 0.0;
    for _ in 0..repeats {
        let mut finder = NorthFinder::new(config);
        for s in &samples {
            finder.push(std::hint::black_box(*s))?;
        }
        azimuths += finder.finish()?.attitude.azimuth;
    }
    let per_sample = start.elapsed().as_secs_f64() / (repeats * samples.len()) as f64;
    println!(
        "{name}: {:.1} ns a sample ({:.1} per channel); Σ azimuth {azimuths}",
        per_sample * 1e9,
        per_sample * 1e9 / 2.0
    );
    Ok(())
}

/// Generates N records of the scenario at `path`, printing the rate.
fn simulate(path: &str) -> Result<(), Box<dyn std::error::Error>> {
    let repeats: u64 = match std::env::args().nth(2) {
        Some(n) => n.parse()?,
        None => 10,
    };
    let sim = Simulator::new(&Scenario::read_path(path.as_ref())?);
    let start = std::time::Instant::now();
    let mut sum = 0.0;
    for seed in 0..repeats {
        sum += sim
            .samples(northfinder_sim::simulate::rng(seed, 0))
            .map(|s| s.gyro)
            .sum::<f64>();
    }
    let samples = repeats as f64 * sim.len() as f64;
    println!(
        "{path}: {:.0} samples/s; Σ gyro {sum}",
        samples / start.elapsed().as_secs_f64()
    );
    Ok(())
}
