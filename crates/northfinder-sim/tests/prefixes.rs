//! A duration sweep solved in one pass: a trial's record at any length is the first samples of
//! its record at a longer one, and the streaming sessions' answers at each length are those of
//! that length's record alone, bit for bit (`Simulator::extends`,
//! `session::solve_each_prefixes`, `montecarlo::run_lengths`), on clean and on messy rows.

use northfinder_sim::simulate::{rng, Simulator};
use northfinder_sim::study::montecarlo;
use northfinder_solve::session::{solve_each, solve_each_prefixes};
use northfinder_solve::{Method, Pairing, Row};

mod common;

const STREAMING: [Method; 3] = [Method::Paper, Method::Sine, Method::Optimal];

/// Every shipped scenario, at 72 s and at 180 s: the shorter's records are the first samples
/// of the longer's, trial by trial, and only then does the longer extend it.
#[test]
fn a_shorter_record_is_the_first_samples_of_a_longer_one() {
    for name in [
        "paper",
        "navigation-grade",
        "navigation-grade-lab",
        "navigation-grade-wind",
    ] {
        let at = |duration: &str| Simulator::new(&common::scenario(name, &[duration]));
        let (short, long) = (at("sampling.duration_s=72"), at("sampling.duration_s=180"));
        assert!(long.extends(&short) && long.extends(&long), "{name}");
        assert!(
            !short.extends(&long),
            "{name}: a shorter record extends no longer one"
        );
        for trial in [0, 7] {
            let a: Vec<Row> = short.readings(rng(3, trial)).collect();
            let b: Vec<Row> = long.readings(rng(3, trial)).take(a.len()).collect();
            assert_eq!(a.len(), short.len());
            assert_eq!(a, b, "{name}, trial {trial}");
        }
        // Any other key makes another simulator.
        let other = Simulator::new(&common::scenario(
            name,
            &["sampling.duration_s=72", "site.latitude_deg=31.0"],
        ));
        assert!(!long.extends(&other), "{name}");
    }
}

/// Each prefix's answers are its own record's, method by method: clean rows, a spike, a gap
/// the encoder cannot bridge (the prefixes before it answer, those after it are refused as the
/// record would be), ends past the rows, and repeated ends.
#[test]
fn each_prefix_is_solved_as_its_own_record() {
    let sim = Simulator::new(&common::scenario(
        "navigation-grade",
        &["sampling.duration_s=300"],
    ));
    let (setup, layout) = (sim.setup().unwrap(), sim.layout());
    let clean = sim.record(2).rows;
    let mut messy = clean.clone();
    messy[8000].gyro[0] *= 50.0;
    messy[9000].accel[0] = 1e300;
    drop(messy.drain(22_000..25_000));
    for (rows, what) in [(&clean, "clean"), (&messy, "messy")] {
        let ends = [
            7200,
            7201,
            7201,
            14_400,
            21_999,
            26_000,
            rows.len(),
            1 << 40,
        ];
        let answers = solve_each_prefixes(
            &setup,
            &STREAMING,
            layout,
            Pairing::All,
            rows.iter().copied(),
            &ends,
        );
        assert_eq!(answers.len(), ends.len());
        let mut answered = 0;
        for (&end, got) in ends.iter().zip(answers) {
            let n = end.min(rows.len());
            let own = solve_each(
                &setup,
                &STREAMING,
                layout,
                Pairing::All,
                rows[..n].iter().copied(),
            );
            assert_eq!(got, own, "{what}, the first {n} rows");
            answered += got.iter().filter(|a| a.is_ok()).count();
        }
        // The clean prefixes all answer; the messy ones before the gap do, after it none.
        let expected = if what == "clean" {
            3 * ends.len()
        } else {
            3 * 5
        };
        assert_eq!(answered, expected, "{what}");
    }
}

/// A duration sweep's Monte Carlo in one pass is each length's own Monte Carlo (the wall times
/// aside), with the lengths in any order and one repeated; scenarios that are not one record at
/// several lengths run one by one, with the same result.
#[test]
fn lengths_run_together_give_each_length_own_run() {
    let methods = [Method::Paper, Method::Optimal];
    let at = |d: &str| common::scenario("navigation-grade", &[d]);
    let scenarios = [
        at("sampling.duration_s=144"),
        at("sampling.duration_s=72"),
        at("sampling.duration_s=216"),
        at("sampling.duration_s=72"),
        common::scenario(
            "navigation-grade",
            &["sampling.duration_s=72", "site.latitude_deg=20.0"],
        ),
    ];
    let calls = std::sync::atomic::AtomicU64::new(0);
    let count = || {
        calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    };
    for list in [&scenarios[..4], &scenarios[..]] {
        calls.store(0, std::sync::atomic::Ordering::Relaxed);
        let together = montecarlo::run_lengths(list, &methods, 6, 9, &count);
        // One pass (every outcome its whole wall time) only where the lengths are one record's.
        let walls: Vec<f64> = together
            .iter()
            .flatten()
            .map(|o| o.as_ref().unwrap().wall_s)
            .collect();
        assert_eq!(walls.iter().all(|&w| w == walls[0]), list.len() == 4);
        assert_eq!(
            calls.load(std::sync::atomic::Ordering::Relaxed),
            (6 * methods.len() * list.len()) as u64
        );
        for (scenario, runs) in list.iter().zip(together) {
            let alone = montecarlo::run_each(scenario, &methods, 6, 9, &|| {});
            for (mut a, mut b) in runs
                .into_iter()
                .map(Result::unwrap)
                .zip(alone.into_iter().map(Result::unwrap))
            {
                (a.wall_s, b.wall_s) = (0.0, 0.0);
                assert_eq!(a, b, "{} s", scenario.sampling.duration_s);
            }
        }
    }
}

/// The budgets of a duration sweep made in one pass are each length's own budgets: the
/// navigation-grade scenario (its quantizations and sway random terms, 32 records each) at
/// three lengths, bit for bit; with a method that cannot stream, each length on its own, the
/// same.
#[test]
fn budgets_at_several_lengths_are_each_lengths_own() {
    use northfinder_sim::study::budget::{budgets, budgets_each};
    let at = |d: &str| common::scenario("navigation-grade", &[d]);
    let scenarios = [
        at("sampling.duration_s=144"),
        at("sampling.duration_s=72"),
        at("sampling.duration_s=108"),
    ];
    for methods in [
        &[Method::Paper, Method::Optimal][..],
        &[Method::Optimal, Method::PaperBandPass][..],
    ] {
        let together = budgets_each(&scenarios, methods);
        for (scenario, together) in scenarios.iter().zip(together) {
            let alone = budgets(scenario, methods);
            assert_eq!(together.len(), alone.len());
            for (a, b) in together.iter().zip(&alone) {
                match (a, b) {
                    (Ok(a), Ok(b)) => assert_eq!(a, b, "{} s", scenario.sampling.duration_s),
                    (a, b) => assert_eq!(a.is_ok(), b.is_ok(), "{a:?} {b:?}"),
                }
            }
        }
    }
}
