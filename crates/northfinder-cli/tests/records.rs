//! `solve` on bad records: each is refused cleanly, with a message naming the file and, where
//! there is one, the line and the column.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;

mod common;

use common::*;

#[test]
fn missing_record_file() {
    let dir = tmp();
    let path = dir.path().join("no-such-record.csv");
    solve_fails(&path, &["no-such-record.csv"]);
}

#[test]
fn empty_record_file() {
    let dir = tmp();
    let path = dir.path().join("empty.csv");
    fs::write(&path, "").unwrap();
    solve_fails(&path, &["empty.csv", "empty"]);
}

#[test]
fn header_only_record() {
    let dir = tmp();
    let path = dir.path().join("header.csv");
    fs::write(&path, "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n").unwrap();
    solve_fails(&path, &["header.csv", "empty"]);
}

/// The paper record spoilt in one way each; every one is refused, naming the file, and the line
/// and the column where it has them.
const BAD_EDITS: [BadEdit; 10] = [
    // gyro_rad_s (the third column) dropped from every row.
    BadEdit {
        file: "no-gyro.csv",
        edit: |l| drop_gyro_column(l),
        needles: &["no-gyro.csv", "gyro_rad_s"],
    },
    // A non-numeric value.
    ABC_ACCEL,
    // A NaN.
    NAN_GYRO,
    // Time not increasing.
    BadEdit {
        file: "time.csv",
        edit: |l| set_field(l, 100, 0, "0.5"),
        needles: &["time.csv", "line 100"],
    },
    // The encoder turning back by 2.9° (more than its noise may).
    BadEdit {
        file: "back.csv",
        edit: |l| step_encoder(l, 3001, -0.05),
        needles: &["back.csv", "line 3001", "turned back"],
    },
    // The encoder stands still for 1001 rows, then turns again at line 1502.
    BadEdit {
        file: "stall.csv",
        edit: |l| stall_encoder(l, 501, 1001),
        needles: &[
            "stall.csv",
            "line 1502",
            "stood still for 10.00 s (1001 rows",
        ],
    },
    // A row with a field missing.
    BadEdit {
        file: "short-row.csv",
        edit: |l| {
            let f: Vec<&str> = l[41].split(',').collect();
            l[41] = f[..3].join(",");
        },
        needles: &["short-row.csv", "line 42"],
    },
    // Infinite and overflowing values.
    BadEdit {
        file: "inf.csv",
        edit: |l| set_field(l, 77, 1, "inf"),
        needles: &["inf.csv", "line 77", "inf"],
    },
    BadEdit {
        file: "inf.csv",
        edit: |l| set_field(l, 77, 1, "-1e999"),
        needles: &["inf.csv", "line 77", "-1e999"],
    },
    // Less than one revolution.
    BadEdit {
        file: "short.csv",
        edit: |l| l.truncate(3001),
        needles: &["short.csv", "revolution"],
    },
];

#[test]
fn bad_records_fail_cleanly() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let base = lines(&csv);
    for bad in &BAD_EDITS {
        solve_fails(&bad.write(dir.path(), &base), bad.needles);
    }
    // A directory instead of a file.
    solve_fails(dir.path(), &[p(dir.path())]);
    // Non-UTF-8 bytes.
    let path = dir.path().join("binary.csv");
    let mut bytes = fs::read(&csv).unwrap();
    bytes[100] = 0xff;
    fs::write(&path, bytes).unwrap();
    solve_fails(&path, &["binary.csv"]);
}

/// The record reader skips blank lines, and counts them in its own messages' line numbers;
/// a sample refused by the solver must be named by its line of the file too.
#[test]
fn encoder_error_names_the_file_line_despite_blank_lines() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let path = edited(dir.path(), "back-blank.csv", &lines(&csv), |l| {
        step_encoder(l, 3001, -0.05);
        l.insert(1, String::new()); // the bad row is now on line 3002
    });
    assert_eq!(
        lines(&path)[3001].split(',').nth(1).unwrap(),
        (field(&lines(&csv), 3000, 1) - 0.05).to_string()
    );
    solve_fails(&path, &["back-blank.csv", "line 3002", "turned back"]);
}

/// A file that is no record (a device that never ends a line, a binary file) is refused at its
/// first line without being read whole or echoed: `solve /dev/zero` ends at once.
#[test]
fn endless_line_is_refused_without_reading_it_whole() {
    let r = solve_fails(
        std::path::Path::new("/dev/zero"),
        &["/dev/zero", "line 1", "longer than 65536 bytes"],
    );
    assert!(r.stderr.len() < 400, "{}", r.describe());
}

/// `solve -` reads the record from standard input, in batch: the same answer as the file's.
#[test]
fn solve_reads_standard_input() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 5);
    let args = ["--json", "--latitude-deg", "30", "--height-m", "50"];
    let mut from_file = vec!["solve", p(&csv)];
    from_file.extend(args);
    let mut from_stdin = vec!["solve", "-"];
    from_stdin.extend(args);
    let file = fs::File::open(&csv).unwrap();
    let r = run_with(&from_stdin, |c| {
        c.stdin(std::process::Stdio::from(file));
    });
    assert_eq!(r.code, Some(0), "{}", r.describe());
    assert_eq!(
        num(&r.json(), "azimuth_deg"),
        num(&ok(from_file).json(), "azimuth_deg")
    );
}
