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

/// A Monte Carlo whose first trials are taken from another run is the run of all its trials,
/// bit for bit (wall times aside): on shared records (navigation grade) and fused (the paper
/// scenario), from fewer trials and from more, and with the progress counted for the trials
/// run alone; a run of another seed or of other methods is not taken.
#[test]
fn a_run_continued_from_its_first_trials_is_the_whole_run() {
    for (name, overrides) in [
        ("navigation-grade", &["sampling.duration_s=72"][..]),
        ("paper", &[][..]),
    ] {
        let scenario = common::scenario(name, overrides);
        let methods = [Method::Paper, Method::Optimal];
        let runs = |trials: u64, seed: u64, methods: &[Method]| -> Vec<montecarlo::Outcome> {
            montecarlo::run_each(&scenario, methods, trials, seed, &|| {})
                .into_iter()
                .map(Result::unwrap)
                .collect()
        };
        let whole = runs(7, 4, &methods);
        for (first, run) in [
            (runs(3, 4, &methods), 4),
            (runs(9, 4, &methods), 0),
            (runs(3, 5, &methods), 7),
            (runs(3, 4, &methods[..1]), 7),
        ] {
            let calls = std::sync::atomic::AtomicU64::new(0);
            let count = || {
                calls.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
            };
            let after = montecarlo::run_each_after(&scenario, &methods, 7, 4, &count, &first);
            assert_eq!(
                calls.into_inner(),
                run * methods.len() as u64,
                "{name}: trials run"
            );
            for (a, b) in after.into_iter().map(Result::unwrap).zip(&whole) {
                assert_eq!(a.trials.len(), 7);
                let mut a = a;
                a.wall_s = b.wall_s;
                assert_eq!(&a, b, "{name}");
            }
        }
    }
}

/// A sweep gives back what it ran at the point it is asked to keep: that point's own Monte
/// Carlo and budgets, the scenario's own, bit for bit; at a scenario it does not hold, nothing.
#[test]
fn a_sweep_keeps_the_runs_of_the_point_asked_for() {
    use northfinder_sim::study::budget::budgets;
    use northfinder_sim::study::sweep::{Source, Sweep};
    let text = std::fs::read_to_string(common::scenario_path("navigation-grade")).unwrap();
    let source = Source::new(text, "navigation-grade.toml", vec![]);
    let base = source.base().unwrap();
    let methods = vec![Method::Paper, Method::Optimal];
    let sweep = Sweep {
        key: "sampling.duration_s".into(),
        values: vec![72.0, 144.0, 216.0],
        methods: methods.clone(),
        trials: 3,
        seed: 2,
    };
    let (outcome, kept) = sweep
        .run_keeping(&source, &|| {}, None, Some(&base))
        .unwrap();
    let kept = kept.expect("the base's length is a point");
    assert_eq!(outcome, {
        let mut run = sweep.run(&source).unwrap();
        run.wall_s = outcome.wall_s;
        for (p, q) in run.points.iter_mut().zip(&outcome.points) {
            p.wall_s = q.wall_s;
        }
        run
    });
    let alone = montecarlo::run_each(&base, &methods, 3, 2, &|| {});
    for (mut a, b) in kept
        .outcomes
        .into_iter()
        .zip(alone.into_iter().map(Result::unwrap))
    {
        a.wall_s = b.wall_s;
        assert_eq!(a, b);
    }
    let own = budgets(&base, &methods);
    for (a, b) in kept.budgets.iter().zip(&own) {
        assert_eq!(a.as_ref().unwrap(), b.as_ref().unwrap());
    }
    let other = common::scenario("navigation-grade", &["site.latitude_deg=20.0"]);
    let (_, none) = sweep
        .run_keeping(&source, &|| {}, None, Some(&other))
        .unwrap();
    assert!(none.is_none());
}
