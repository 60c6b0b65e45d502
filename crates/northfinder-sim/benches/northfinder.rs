//! `cargo bench`: the solver on one record, the streaming core per sample, the Monte Carlo.
//!
//! Figures are per iteration; divan prints the median and spread. Monte Carlo trials per second
//! = 1 / (time per trial); the `montecarlo` benches run their trials on all cores per iteration.
//! The Monte Carlo floor is trials × samples × 2 draws × `gaussian_draw` ÷ cores.

use divan::{black_box, Bencher};
use northfinder_core::finder::Config;
use northfinder_core::{NorthFinder, Sample};
use northfinder_sim::simulate::Simulator;
use northfinder_sim::study::montecarlo;
use northfinder_sim::Scenario;
use northfinder_solve::{Method, Pairing};

fn main() {
    // The streaming north finder's whole state lives in this value: no heap.
    println!(
        "NorthFinder state: {} bytes (no heap)",
        std::mem::size_of::<NorthFinder>()
    );
    divan::main();
}

fn paper() -> Scenario {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/paper.toml");
    Scenario::read_path(path.as_ref()).unwrap()
}

/// Solving one 7200-sample record (paper scenario) in batch, per method.
#[divan::bench(args = Method::DYNAMIC)]
fn solve_record(bencher: Bencher, method: Method) {
    bench_solve(bencher, &Simulator::new(&paper()), 1, method);
}

/// Solves trial 0 of `seed`'s record of `sim` by `method`, per iteration.
fn bench_solve(bencher: Bencher, sim: &Simulator, seed: u64, method: Method) {
    let record = sim.record(seed);
    let setup = sim.setup().unwrap();
    bencher
        .counter(divan::counter::ItemsCount::new(record.len()))
        .bench(|| {
            northfinder_solve::solve_rows(
                &setup,
                method,
                record.layout,
                Pairing::All,
                black_box(record.rows.iter().copied()),
            )
            .unwrap()
        });
}

/// The streaming north finder fed one sample at a time (both channels), per method.
#[divan::bench(args = Method::DYNAMIC)]
fn streaming_push(bencher: Bencher, method: Method) {
    let sc = paper();
    let sim = Simulator::new(&sc);
    let samples: Vec<Sample> = sim.record(1).samples(0, 0).collect();
    let config: Config = sim.setup().unwrap().config(method).unwrap();
    bencher
        .counter(divan::counter::ItemsCount::new(samples.len()))
        .bench(|| {
            let mut finder = NorthFinder::new(config);
            for s in &samples {
                finder.push(black_box(*s)).unwrap();
            }
            finder
        });
}

/// One fused Monte Carlo trial of the paper scenario ([`northfinder_sim::study::fused`]): 7200 samples,
/// two Gaussian draws each, dotted with the traced weights, then solved. Per sample, against
/// twice `gaussian_draw`: how close a trial comes to the random-number floor.
#[divan::bench(args = Method::DYNAMIC)]
fn fused_trial(bencher: Bencher, method: Method) {
    use northfinder_sim::study::fused::{Plan, Scratch};
    let sim = Simulator::new(&paper());
    let plan = Plan::new(&sim, method).unwrap();
    let mut scratch = Scratch::default();
    let mut index = 0;
    bencher
        .counter(divan::counter::ItemsCount::new(sim.len()))
        .bench_local(|| {
            index += 1;
            let mut rng = northfinder_sim::simulate::rng(1, index);
            plan.trial(&mut rng, &mut scratch).unwrap()
        });
}

/// Tracing the paper scenario's noise-free record into a fused plan (once per Monte Carlo).
#[divan::bench(args = Method::DYNAMIC)]
fn fused_plan(bencher: Bencher, method: Method) {
    let sim = Simulator::new(&paper());
    bencher.bench(|| northfinder_sim::study::fused::Plan::new(&sim, black_box(method)).unwrap());
}

/// Generating one paper-scenario record (7200 samples, two Gaussian draws each).
#[divan::bench]
fn simulate_record(bencher: Bencher) {
    let sim = Simulator::new(&paper());
    bencher
        .counter(divan::counter::ItemsCount::new(sim.len()))
        .bench(|| sim.record(black_box(3)));
}

/// 2000 Monte Carlo trials of the paper scenario on all cores (fused).
#[divan::bench(args = Method::DYNAMIC, sample_count = 10)]
fn montecarlo_2000_trials(bencher: Bencher, method: Method) {
    let sc = paper();
    bencher
        .counter(divan::counter::ItemsCount::new(2000usize))
        .bench(|| montecarlo::run(&sc, method, 2000, black_box(1)).unwrap());
}

/// The Gaussian generator alone: standard normals from Xoshiro256++ (rand_distr's ziggurat),
/// the floor under any Monte Carlo (a paper-scenario sample needs two). The draws fill a buffer
/// from a generator held in a local, as a trial's do (its state in registers): summing them
/// would time the additions' latency chain, and a generator reached through the closure's
/// capture would time its state's loads and stores.
#[divan::bench]
fn gaussian_draw(bencher: Bencher) {
    use rand::Rng;
    let mut rng = northfinder_sim::simulate::rng(1, 0);
    let mut buffer = vec![0.0f64; 1000];
    bencher
        .counter(divan::counter::ItemsCount::new(buffer.len()))
        .bench_local(|| {
            let mut local = rng.clone();
            for x in buffer.iter_mut() {
                *x = local.sample(rand_distr::StandardNormal);
            }
            rng = local;
            black_box(&mut buffer);
        });
}

fn navigation_grade() -> Scenario {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/navigation-grade.toml"
    );
    Scenario::read_path(path.as_ref()).unwrap()
}

/// Generating one navigation-grade record (14 400 samples, every error model on).
#[divan::bench(sample_count = 20)]
fn simulate_navigation_grade(bencher: Bencher) {
    let sim = Simulator::new(&navigation_grade());
    bencher
        .counter(divan::counter::ItemsCount::new(sim.len()))
        .bench(|| sim.record(black_box(3)));
}

/// Solving one navigation-grade record (14 400 pulse-counted increments, the moving base), per
/// method: the other half of a navigation-grade trial beside [`simulate_navigation_grade`].
#[divan::bench(args = Method::DYNAMIC, sample_count = 20)]
fn solve_navigation_grade(bencher: Bencher, method: Method) {
    bench_solve(bencher, &Simulator::new(&navigation_grade()), 3, method);
}

/// 20 Monte Carlo trials of the navigation-grade scenario on all cores (paper method).
#[divan::bench(sample_count = 10)]
fn montecarlo_navigation_grade_20_trials(bencher: Bencher) {
    let sc = navigation_grade();
    bencher
        .counter(divan::counter::ItemsCount::new(20usize))
        .bench(|| montecarlo::run(&sc, Method::Paper, 20, black_box(1)).unwrap());
}

/// The streamed Allan deviation ([`northfinder_sim::study::allan::stream::Stream`]) fed 10⁶
/// samples, per sample: what `northfinder allan` spends on a column beside reading the CSV.
#[divan::bench(sample_count = 10)]
fn allan_stream_push(bencher: Bencher) {
    use northfinder_sim::study::allan::stream::Stream;
    let samples: Vec<f64> = (0..1_000_000u64)
        .map(|k| ((k.wrapping_mul(6364136223846793005) >> 33) as f64) * 1e-9)
        .collect();
    bencher
        .counter(divan::counter::ItemsCount::new(samples.len()))
        .bench(|| {
            let mut s = Stream::new(0.01, 10);
            for &y in &samples {
                s.push(black_box(y));
            }
            s.points().len()
        });
}
