//! The binary as a whole: the help of each subcommand, and a closed standard output.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

mod common;

use common::*;

#[test]
fn help_of_each_subcommand_names_the_units() {
    let top = ok(["--help"]);
    for sub in ["simulate", "solve", "montecarlo"] {
        assert!(top.stdout.contains(sub), "{}", top.describe());
    }
    for (sub, needles) in [
        ("simulate", &["deg"][..]),
        ("solve", &["degrees", "metres"][..]),
        ("montecarlo", &["°"][..]),
    ] {
        let r = ok([sub, "--help"]);
        for needle in needles {
            assert!(
                r.stdout.contains(needle),
                "{sub} --help lacks {needle:?}:\n{}",
                r.stdout
            );
        }
    }
}

/// `simulate --help` and `montecarlo --help` send the user to `scenarios/README.md` for the
/// scenario keys; that file must exist.
#[test]
fn help_refers_to_files_that_exist() {
    for sub in ["simulate", "montecarlo"] {
        let r = ok([sub, "--help"]);
        if r.stdout.contains("scenarios/README.md") {
            assert!(
                root().join("scenarios/README.md").is_file(),
                "`{sub} --help` refers to scenarios/README.md, which does not exist"
            );
        }
    }
}

/// Writing the answer to a closed pipe (`northfinder … | head -0`, a reader that went away)
/// must end in an error message, not in a panic.
#[test]
fn closed_stdout_is_an_error_not_a_panic() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let scenario = paper_scenario();
    let cases: Vec<Vec<&str>> = vec![
        vec!["simulate", "--scenario", p(&scenario)],
        vec!["solve", p(&csv), "--latitude-deg", "30"],
        vec!["solve", p(&csv), "--latitude-deg", "30", "--json"],
        vec!["montecarlo", "--scenario", p(&scenario), "--trials", "3"],
        vec![
            "montecarlo",
            "--scenario",
            p(&scenario),
            "--trials",
            "3",
            "--json",
        ],
    ];
    let mut panicked = Vec::new();
    for args in cases {
        let r = run_with(&args, |c| {
            let (reader, writer) = std::io::pipe().expect("create a pipe");
            drop(reader);
            c.stdout(writer);
        });
        if r.code == Some(0) || r.code == Some(101) || r.stderr.contains("panicked") {
            panicked.push(r.describe());
        }
    }
    assert!(
        panicked.is_empty(),
        "writing to a closed stdout panicked (or claimed success):\n{}",
        panicked.join("\n")
    );
}
