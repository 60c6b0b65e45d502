//! Methods solved together (`northfinder_solve::solve_rows_each`: one screen, one phase check
//! and one set of midpoints for the streaming methods) give each method's own answer, or its
//! own refusal, bit for bit: on clean records and on messy ones (a spike, rows cut out, a gap
//! too long, a record too short), in both gyro modes, a pair and a triad.

use northfinder_sim::simulate::Simulator;
use northfinder_solve::{solve_rows, solve_rows_each, Method, Pairing, Row};

mod common;

/// Every method, the streaming ones and the two that take the record whole.
const METHODS: [Method; 5] = Method::ALL;

/// Solves `rows` of `sim`'s layout by every method together and by each alone, and checks the
/// answers are the same; returns how many methods answered.
fn same_together_and_alone(sim: &Simulator, rows: &[Row], what: &str) -> usize {
    let setup = sim.setup().unwrap();
    let layout = sim.layout();
    let together = solve_rows_each(&setup, &METHODS, layout, Pairing::All, rows.iter().copied());
    assert_eq!(together.len(), METHODS.len());
    let mut answered = 0;
    for (&method, together) in METHODS.iter().zip(together) {
        let alone = solve_rows(&setup, method, layout, Pairing::All, rows.iter().copied());
        assert_eq!(together, alone, "{what}, {method:?}");
        answered += usize::from(alone.is_ok());
    }
    answered
}

/// The record's rows, with `edit` applied.
fn rows_of(sim: &Simulator, seed: u64, edit: impl FnOnce(&mut Vec<Row>)) -> Vec<Row> {
    let mut rows = sim.record(seed).rows;
    edit(&mut rows);
    rows
}

#[test]
fn increments_on_a_moving_base_clean_and_messy() {
    let sim = Simulator::new(&common::scenario(
        "navigation-grade",
        &["sampling.duration_s=72"],
    ));
    // Clean: the three lock-in methods and the band-pass answer (the static one is refused).
    let clean = rows_of(&sim, 1, |_| {});
    assert!(same_together_and_alone(&sim, &clean, "clean") >= 3);
    let spiked = rows_of(&sim, 1, |r| r[3000].gyro[0] *= 50.0);
    assert!(same_together_and_alone(&sim, &spiked, "a spike") >= 3);
    let cut = rows_of(&sim, 1, |r| drop(r.drain(2000..2200)));
    same_together_and_alone(&sim, &cut, "2 s cut out");
    // A gap the encoder cannot bridge: every method refuses, each as it would alone.
    let gap = rows_of(&sim, 1, |r| drop(r.drain(2000..5000)));
    assert_eq!(same_together_and_alone(&sim, &gap, "30 s cut out"), 0);
    let short = rows_of(&sim, 1, |r| r.truncate(3000));
    assert_eq!(same_together_and_alone(&sim, &short, "too short"), 0);
}

#[test]
fn rates_of_the_paper_scenario_clean_and_spiked() {
    let sim = Simulator::new(&common::paper(&["sampling.duration_s=72"]));
    let clean = rows_of(&sim, 2, |_| {});
    assert!(same_together_and_alone(&sim, &clean, "clean") >= 3);
    let spiked = rows_of(&sim, 2, |r| r[1000].accel[0] = 1e300);
    assert!(same_together_and_alone(&sim, &spiked, "a spike") >= 3);
}

#[test]
fn a_triad_together_and_alone() {
    let sim = Simulator::new(&common::paper(&[
        "sampling.duration_s=72",
        "triad.enabled=true",
    ]));
    let rows = rows_of(&sim, 3, |r| r[500].gyro[1] *= -1.0);
    assert!(same_together_and_alone(&sim, &rows, "a triad") >= 3);
}
