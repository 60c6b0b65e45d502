use super::*;
use northfinder_core::Sample;
use std::io::{self, Read, Write};
use std::path::Path;

fn read_str(text: &str) -> Result<Record, RecordError> {
    Record::read(text.as_bytes(), "test.csv")
}

fn err_str(text: &str) -> (RecordError, String) {
    let e = read_str(text).expect_err("expected an error");
    let msg = e.to_string();
    (e, msg)
}

fn sample(time: f64, encoder: f64, gyro: f64, accel: f64) -> Sample {
    Sample {
        time,
        encoder,
        gyro,
        accel,
    }
}

/// A pair's rate record of `samples`.
fn pair(samples: Vec<Sample>) -> Record {
    Record::pair(samples, GyroOutput::Rate)
}

/// A pair record's samples.
fn samples(r: &Record) -> Vec<Sample> {
    r.samples(0, 0).collect()
}

fn bits(r: &Record) -> Vec<[u64; 4]> {
    samples(r)
        .iter()
        .map(|s| {
            [
                s.time.to_bits(),
                s.encoder.to_bits(),
                s.gyro.to_bits(),
                s.accel.to_bits(),
            ]
        })
        .collect()
}

fn round_trip(r: &Record) -> Record {
    let mut buf = Vec::new();
    r.write(&mut buf).unwrap();
    Record::read(buf.as_slice(), "round-trip").unwrap()
}

#[test]
fn round_trip_is_bit_exact() {
    let r = pair(vec![
        sample(-1e300, -0.0, f64::MIN_POSITIVE, f64::MAX),
        sample(0.0, 0.1 + 0.2, 5e-324, -f64::MAX),
        sample(1e-300, std::f64::consts::TAU - 1e-16, 1.0 / 3.0, 9.80665),
        sample(0.01, 1e22, -2.2250738585072014e-308, 123_456_789.123_456_79),
        sample(1e300, 2.5, 7.292115e-5, -0.0),
    ]);
    let back = round_trip(&r);
    assert_eq!(bits(&back), bits(&r));
    assert!(samples(&back)[0].encoder.is_sign_negative());
}

#[test]
fn write_format_is_exact() {
    let r = pair(vec![
        sample(0.0, 0.5, -1e-7, 9.8),
        sample(0.01, 1.0, 2.0, 3.0),
    ]);
    let mut buf = Vec::new();
    r.write(&mut buf).unwrap();
    assert_eq!(
        String::from_utf8(buf).unwrap(),
        "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,0.5,-0.0000001,9.8\n0.01,1,2,3\n"
    );
}

proptest::proptest! {
    #[test]
    fn round_trip_any_finite(
        rows in proptest::collection::vec(
            (proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL
                 | proptest::num::f64::ZERO,
             proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL
                 | proptest::num::f64::ZERO,
             proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL
                 | proptest::num::f64::ZERO),
            1..50),
        start in -1e6f64..1e6,
        steps in proptest::collection::vec(1e-9f64..10.0, 50),
    ) {
        let mut t = start;
        let samples = rows
            .iter()
            .zip(steps.iter())
            .map(|(&(e, g, a), &dt)| {
                t += dt;
                sample(t, e, g, a)
            })
            .collect::<Vec<_>>();
        let r = pair(samples);
        proptest::prop_assert_eq!(bits(&round_trip(&r)), bits(&r));
    }
}

#[test]
fn path_round_trip() {
    let path = std::env::temp_dir().join(format!(
        "northfinder-record-test-{}-{:?}.csv",
        std::process::id(),
        std::thread::current().id()
    ));
    let r = pair(vec![sample(1.0, 2.0, 3.0, 4.0), sample(1.5, 2.5, 3.5, 4.5)]);
    r.write_path(&path).unwrap();
    let back = Record::read_path(&path);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(bits(&back.unwrap()), bits(&r));
}

#[test]
fn any_column_order_and_extra_columns() {
    let r = read_str(
        " extra , accel_m_s2 ,gyro_rad_s,notes,time_s,encoder_rad\n\
         x, 9.8 , 0.001 ,hello, 0 , 0.5\n\
         y,9.7,0.002,,0.01,0.6\n",
    )
    .unwrap();
    assert_eq!(
        samples(&r),
        vec![sample(0.0, 0.5, 0.001, 9.8), sample(0.01, 0.6, 0.002, 9.7)]
    );
}

#[test]
fn blank_and_crlf_lines_are_accepted() {
    let r = read_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\r\n0,1,2,3\r\n\r\n1,2,3,4\n\n   \n")
        .unwrap();
    assert_eq!(
        samples(&r),
        vec![sample(0.0, 1.0, 2.0, 3.0), sample(1.0, 2.0, 3.0, 4.0)]
    );
}

#[test]
fn comments_are_skipped_and_counted_as_lines() {
    // A logger's settings above the header, and a note among the rows.
    let text = "# logger v2.1, started 2026-12-21T10:00:00Z\n  # site: roof\n\
                time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n# paused\n1,2,3,4\n2,3,x,5\n";
    let (e, msg) = err_str(text);
    assert!(
        matches!(e, RecordError::NotANumber { line: 7, .. }),
        "{e:?}"
    );
    assert!(msg.contains("line 7"), "{msg}");
    let r = read_str(&text.replace("2,3,x,5\n", "")).unwrap();
    assert_eq!(
        samples(&r),
        vec![sample(0.0, 1.0, 2.0, 3.0), sample(1.0, 2.0, 3.0, 4.0)]
    );
}

#[test]
fn a_commented_header_is_the_header() {
    let r = read_str("\u{feff}# run 7\n# time_s, encoder_rad, gyro_rad_s, accel_m_s2\n0,1,2,3\n")
        .unwrap();
    assert_eq!(samples(&r), vec![sample(0.0, 1.0, 2.0, 3.0)]);
    // Once the header is read, a comment naming columns is only a comment.
    let r = read_str(
        "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n#time_s,encoder_rad,gyro_rad_s,accel_m_s2\n",
    )
    .unwrap();
    assert_eq!(r.len(), 1);
}

#[test]
fn a_repeated_header_is_named_as_files_joined() {
    let h = "time_s,encoder_rad,gyro_rad_s,accel_m_s2";
    let (e, msg) = err_str(&format!("{h}\n0,1,2,3\n{h}\n1,2,3,4\n"));
    assert!(
        matches!(e, RecordError::RepeatedHeader { line: 3, .. }),
        "{e:?}"
    );
    assert!(msg.contains("two records' files"), "{msg}");
    // Quoted and spaced as a writer may, and right under the first.
    let (e, _) = err_str(&format!(
        "{h}\n \"time_s\", encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n"
    ));
    assert!(
        matches!(e, RecordError::RepeatedHeader { line: 2, .. }),
        "{e:?}"
    );
}

#[test]
fn a_line_of_units_under_the_header_is_named() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\ns,rad,rad/s,m/s2\n0,1,2,3\n");
    assert!(
        matches!(e, RecordError::SecondHeader { line: 2, .. }),
        "{e:?}"
    );
    assert!(msg.contains("(`s`, `rad`, `rad/s`, `m/s2`)"), "{msg}");
    assert!(msg.contains("second header line"), "{msg}");
    // A row with one field that is not a number is that field's error, not a second header.
    let (e, _) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,x,3\n");
    assert!(
        matches!(e, RecordError::NotANumber { line: 2, .. }),
        "{e:?}"
    );
    // Nor is a row of words further down.
    let (e, _) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\na,b,c,d\n");
    assert!(
        matches!(e, RecordError::NotANumber { line: 3, .. }),
        "{e:?}"
    );
}

#[test]
fn byte_order_mark_is_ignored() {
    let r = read_str("\u{feff}time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n").unwrap();
    assert_eq!(samples(&r), vec![sample(0.0, 1.0, 2.0, 3.0)]);
}

#[test]
fn missing_file_is_io() {
    let e = Record::read_path(Path::new("/nonexistent/dir/x.csv")).unwrap_err();
    assert!(matches!(e, RecordError::Io { .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.starts_with("cannot open record `/nonexistent/dir/x.csv`: No such file or directory"),
        "{msg}"
    );
}

#[test]
fn header_only_is_empty() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n\n");
    assert!(matches!(e, RecordError::Empty { .. }), "{e:?}");
    assert!(msg.contains("`test.csv`") && msg.contains("empty"), "{msg}");
}

#[test]
fn empty_input_is_empty() {
    for text in ["", "\n\n", "  \n"] {
        let (e, msg) = err_str(text);
        assert!(matches!(e, RecordError::Empty { .. }), "{text:?}: {e:?}");
        assert!(msg.contains("`test.csv`"), "{msg}");
    }
}

#[test]
fn missing_column_lists_found_columns() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro,accel_m_s2\n0,1,2,3\n");
    assert!(
        matches!(&e, RecordError::MissingColumn { column, .. } if column == "gyro_rad_s"),
        "{e:?}"
    );
    assert!(msg.contains("`test.csv`"), "{msg}");
    assert!(msg.contains("no column `gyro_rad_s`"), "{msg}");
    assert!(
        msg.contains("`time_s`, `encoder_rad`, `gyro`, `accel_m_s2`"),
        "{msg}"
    );
}

/// A spreadsheet's export with `;` between columns (and a decimal comma), or a logger's with
/// tabs, is one column to a comma-separated reader: the message names the separator.
#[test]
fn another_separator_is_named() {
    for (text, name) in [
        (
            "time_s;encoder_rad;gyro_rad_s;accel_m_s2\n0;1,5;2;3\n",
            "separated by `;`",
        ),
        (
            "time_s\tencoder_rad\tgyro_rad_s\taccel_m_s2\n0\t1\t2\t3\n",
            "separated by tabs",
        ),
    ] {
        let (e, msg) = err_str(text);
        assert!(matches!(&e, RecordError::MissingColumn { .. }), "{e:?}");
        assert!(msg.contains(name), "{msg}");
        assert!(msg.contains("separated by commas"), "{msg}");
    }
    // A comma-separated header names no separator.
    let (_, msg) = err_str("time_s,encoder_rad,gyro,accel_m_s2\n0,1,2,3\n");
    assert!(!msg.contains("separated by"), "{msg}");
}

#[test]
fn column_names_are_exact() {
    let (e, msg) = err_str("Time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n");
    assert!(
        matches!(&e, RecordError::MissingColumn { column, .. } if column == "time_s"),
        "{e:?}"
    );
    assert!(
        msg.ends_with(": `Time_s` is not `time_s`: names are matched exactly, letter case too"),
        "{msg}"
    );
}

#[test]
fn a_column_in_other_units_is_named_with_the_unit_it_must_have() {
    // A logger's own names: milliseconds, degrees a second. Each is refused (no silent
    // conversion), naming the column found and the unit the record needs.
    for (text, column, like) in [
        (
            "time_ms,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n",
            "time_s",
            "time_ms",
        ),
        (
            "time_s,encoder_deg,gyro_rad_s,accel_m_s2\n0,1,2,3\n",
            "encoder_rad",
            "encoder_deg",
        ),
        (
            "time_s,encoder_rad,gyro_deg_s,accel_m_s2\n0,1,2,3\n",
            "gyro_rad_s",
            "gyro_deg_s",
        ),
        (
            "time_s,encoder_rad,gyro_rad_s,accel_g\n0,1,2,3\n",
            "accel_m_s2",
            "accel_g",
        ),
    ] {
        let (e, msg) = err_str(text);
        assert!(
            matches!(&e, RecordError::MissingColumn { column: c, .. } if c == column),
            "{e:?}"
        );
        assert!(
            msg.contains(&format!(": `{like}` is not `{column}`")),
            "{msg}"
        );
        assert!(
            msg.contains("convert the column to the unit and rename it"),
            "{msg}"
        );
    }
    // The gyro's two names are both offered.
    let (_, msg) = err_str("time_s,encoder_rad,gyro_deg_s,accel_m_s2\n0,1,2,3\n");
    assert!(
        msg.contains("`gyro_deg_s` is not `gyro_rad_s` or `gyro_dtheta_rad`"),
        "{msg}"
    );
    // A column of another stem gets no such hint.
    let (_, msg) = err_str("t,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n");
    assert!(!msg.contains("is not"), "{msg}");
}

#[test]
fn a_first_line_of_numbers_is_named_as_no_header() {
    let (e, msg) = err_str("0.0,0.1,0.05,5.8\n0.01,0.2,0.05,5.8\n");
    assert!(matches!(&e, RecordError::MissingColumn { .. }), "{e:?}");
    assert!(
        msg.ends_with(
            ": its first line holds numbers, not names: a record's first line is a header \
             naming its columns, e.g. `time_s,encoder_rad,gyro_rad_s,accel_m_s2`"
        ),
        "{msg}"
    );
    // A header of names, one of them numeric-looking, is not taken for data.
    let (_, msg) = err_str("time,1,gyro_rad_s,accel_m_s2\n0,1,2,3\n");
    assert!(!msg.contains("holds numbers"), "{msg}");
}

#[test]
fn duplicate_column() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2,time_s\n0,1,2,3,4\n");
    assert!(matches!(e, RecordError::DuplicateColumn { .. }), "{e:?}");
    assert!(
        msg.contains("`test.csv`") && msg.contains("line 1") && msg.contains("`time_s`"),
        "{msg}"
    );
}

#[test]
fn not_a_number() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1, 2 ,abc ,4\n");
    assert!(
        matches!(&e, RecordError::NotANumber { line: 3, column, value, .. }
            if column == "gyro_rad_s" && value == "abc"),
        "{e:?}"
    );
    assert_eq!(
        msg,
        "record `test.csv`, line 3, column `gyro_rad_s`: `abc` is not a number"
    );
}

#[test]
fn empty_field_is_not_a_number() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,,2,3\n");
    assert!(
        matches!(&e, RecordError::NotANumber { line: 2, column, .. } if column == "encoder_rad"),
        "{e:?}"
    );
    assert!(msg.contains("line 2") && msg.contains("``"), "{msg}");
}

#[test]
fn not_finite() {
    for bad in ["NaN", "inf", "-infinity", "1e999"] {
        let text = format!("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n\n1,2,3,{bad}\n");
        let (e, msg) = err_str(&text);
        assert!(
            matches!(&e, RecordError::NotFinite { line: 4, column, value, .. }
                if column == "accel_m_s2" && value == bad),
            "{e:?}"
        );
        assert_eq!(
            msg,
            format!("record `test.csv`, line 4, column `accel_m_s2`: `{bad}` is not finite")
        );
    }
}

#[test]
fn time_not_increasing() {
    // The time repeated with other readings (a row repeated to the bit is no error: the
    // session leaves it out, `a_row_repeated_to_the_bit_is_read`).
    for t in ["0.5", "1"] {
        let text =
            format!("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1,1,2,3\n{t},1,2,4\n");
        let (e, msg) = err_str(&text);
        assert!(
            matches!(e, RecordError::TimeNotIncreasing { line: 4, previous, .. }
                if previous == 1.0),
            "{e:?}"
        );
        assert!(
            msg.contains("`test.csv`")
                && msg.contains("line 4")
                && msg.contains("`time_s`")
                && msg.contains(&format!("time {t} s"))
                && msg.contains("previous row: 1 s"),
            "{msg}"
        );
    }
}

#[test]
fn encoder_is_not_checked_for_monotonicity() {
    let r = read_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,6.2,0,0\n1,0.1,0,0\n2,-5,0,0\n")
        .unwrap();
    assert_eq!(r.len(), 3);
}

#[test]
fn line_numbers_count_skipped_blank_lines() {
    let (e, msg) = err_str("\n\r\ntime_s,encoder_rad,gyro_rad_s,accel_m_s2,time_s\n0,1,2,3,4\n");
    assert!(
        matches!(e, RecordError::DuplicateColumn { line: 3, .. }),
        "{e:?}"
    );
    assert!(msg.contains("line 3"), "{msg}");

    let text = "time_s,encoder_rad,gyro_rad_s,accel_m_s2\r\n0,1,2,3\r\n\r\n  \r\n\n1,2,x,4";
    let (e, msg) = err_str(text);
    assert!(
        matches!(e, RecordError::NotANumber { line: 6, .. }),
        "{e:?}"
    );
    assert!(msg.contains("line 6"), "{msg}");
}

#[test]
fn failing_reader_is_read_error() {
    struct Broken;
    impl Read for Broken {
        fn read(&mut self, _: &mut [u8]) -> io::Result<usize> {
            Err(io::Error::other("cable unplugged"))
        }
    }
    let e = Record::read(Broken, "dev.csv").unwrap_err();
    assert!(matches!(e, RecordError::Read { .. }), "{e:?}");
    assert_eq!(
        e.to_string(),
        "cannot read record `dev.csv`: cable unplugged"
    );
}

#[test]
fn wrong_field_count_is_csv() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1,2,3\n");
    assert!(matches!(e, RecordError::Malformed { line: 3, .. }), "{e:?}");
    assert_eq!(
        msg,
        "record `test.csv`, line 3: expected 4 fields as in the header, found 3"
    );
}

#[test]
fn invalid_utf8_is_csv() {
    let bytes = b"time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1,2,\xff,4\n";
    let e = Record::read(&bytes[..], "test.csv").unwrap_err();
    assert!(matches!(e, RecordError::Malformed { line: 3, .. }), "{e:?}");
    let msg = e.to_string();
    assert!(
        msg.contains("`test.csv`, line 3") && msg.contains("UTF-8"),
        "{msg}"
    );
}

#[test]
fn write_error() {
    struct Broken;
    impl Write for Broken {
        fn write(&mut self, _: &[u8]) -> io::Result<usize> {
            Err(io::Error::other("disk on fire"))
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }
    let r = pair(vec![sample(0.0, 0.0, 0.0, 0.0)]);
    let e = r.write(Broken).unwrap_err();
    assert!(matches!(e, RecordError::Write { file: None, .. }), "{e:?}");
    assert_eq!(e.to_string(), "cannot write record: disk on fire");

    let e = r
        .write_path(Path::new("/nonexistent/dir/out.csv"))
        .unwrap_err();
    assert!(
        matches!(e, RecordError::Write { file: Some(_), .. }),
        "{e:?}"
    );
    let msg = e.to_string();
    assert!(
        msg.starts_with("cannot write record `/nonexistent/dir/out.csv`: "),
        "{msg}"
    );
}

#[test]
fn increment_column_is_read_as_increments() {
    let r = read_str(
        "accel_m_s2, gyro_dtheta_rad ,time_s,encoder_rad,x\n9.8,1e-4,0,0.5,a\n9.7,2e-4,0.01,0.6,b\n",
    )
    .unwrap();
    assert_eq!(r.layout.gyro, GyroOutput::Increment);
    assert_eq!(
        samples(&r),
        vec![sample(0.0, 0.5, 1e-4, 9.8), sample(0.01, 0.6, 2e-4, 9.7)]
    );
    assert_eq!(r.lines, vec![2, 3]);
    let rate = read_str("time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n").unwrap();
    assert_eq!(rate.layout.gyro, GyroOutput::Rate);
}

#[test]
fn increment_record_round_trip_is_bit_exact() {
    let r = Record::pair(
        vec![
            sample(0.0, 0.1, 8.726646259971648e-4, 9.8),
            sample(0.01, 0.2, -1.0 / 3.0, -0.0),
            sample(0.02, 0.3, 5e-324, 1e-300),
        ],
        GyroOutput::Increment,
    );
    let mut buf = Vec::new();
    r.write(&mut buf).unwrap();
    let text = String::from_utf8(buf).unwrap();
    assert!(
        text.starts_with("time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2\n0,0.1,"),
        "{text}"
    );
    let back = round_trip(&r);
    assert_eq!(back.layout.gyro, GyroOutput::Increment);
    assert_eq!(bits(&back), bits(&r));
}

#[test]
fn gyro_output_columns() {
    assert_eq!(GyroOutput::default(), GyroOutput::Rate);
    assert_eq!(GyroOutput::Rate.column(), "gyro_rad_s");
    assert_eq!(GyroOutput::Increment.column(), "gyro_dtheta_rad");
    assert_eq!(GyroOutput::Rate.columns(), COLUMNS);
    for g in GyroOutput::ALL {
        assert_eq!(GyroOutput::from_column(g.column()), Some(g));
    }
    assert_eq!(GyroOutput::from_column("gyro"), None);
    assert_eq!(Record::default().layout.gyro, GyroOutput::Rate);
    assert_eq!(pair(vec![]).layout.gyro, GyroOutput::Rate);
}

#[test]
fn both_gyro_columns_is_an_error() {
    let (e, msg) =
        err_str("\ntime_s,gyro_dtheta_rad,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3,4\n");
    assert!(
        matches!(e, RecordError::BothGyroColumns { line: 2, .. }),
        "{e:?}"
    );
    assert!(
        msg.contains("`test.csv`")
            && msg.contains("line 2")
            && msg.contains("`gyro_rad_s`")
            && msg.contains("`gyro_dtheta_rad`"),
        "{msg}"
    );
}

#[test]
fn neither_gyro_column_names_both() {
    let (e, msg) = err_str("time_s,encoder_rad,accel_m_s2\n0,1,3\n");
    assert!(
        matches!(&e, RecordError::MissingColumn { column, alternative: Some(a), .. }
            if column == "gyro_rad_s" && a == "gyro_dtheta_rad"),
        "{e:?}"
    );
    assert_eq!(
        msg,
        "record `test.csv` has no column `gyro_rad_s` or `gyro_dtheta_rad` (either is \
         accepted; columns found: `time_s`, `encoder_rad`, `accel_m_s2`)"
    );
    // Other columns have no alternative.
    let (e, msg) = err_str("time_s,gyro_dtheta_rad,accel_m_s2\n0,1,3\n");
    assert!(
        matches!(&e, RecordError::MissingColumn { column, alternative: None, .. }
            if column == "encoder_rad"),
        "{e:?}"
    );
    assert!(!msg.contains(" or "), "{msg}");
}

#[test]
fn duplicate_increment_column() {
    let (e, _) =
        err_str("time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2,gyro_dtheta_rad\n0,1,2,3,4\n");
    assert!(
        matches!(&e, RecordError::DuplicateColumn { column, .. } if column == "gyro_dtheta_rad"),
        "{e:?}"
    );
}

#[test]
fn increment_errors_name_the_increment_column() {
    let (e, msg) = err_str("time_s,encoder_rad,gyro_dtheta_rad,accel_m_s2\n0,1,2,3\n1,2,nan,4\n");
    assert!(
        matches!(&e, RecordError::NotFinite { line: 3, column, .. } if column == "gyro_dtheta_rad"),
        "{e:?}"
    );
    assert_eq!(
        msg,
        "record `test.csv`, line 3, column `gyro_dtheta_rad`: `nan` is not finite"
    );
}

#[test]
fn reads_paper_noiseless_vector() {
    let path = Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../vectors/paper-noiseless.csv"
    ));
    let r = Record::read_path(path).unwrap();
    assert_eq!(r.len(), 7200);
    assert_eq!(
        samples(&r)[0],
        sample(0.0, 0.0, 5.043157167240664e-02, 5.858956481909867e+00)
    );
    assert_eq!(
        samples(&r)[1],
        sample(
            0.01,
            8.726646259971648e-04,
            5.043160972151107e-02,
            5.858712962243237e+00
        )
    );
}

#[test]
fn a_row_repeated_to_the_bit_is_read() {
    let text = "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n1,1,2,3\n1,1,2,3\n2,1,2,3\n";
    let record = Record::read(text.as_bytes(), "test.csv").unwrap();
    assert_eq!(record.rows.len(), 4);
    assert_eq!(record.rows[1], record.rows[2]);
}

/// A logger stopped in the middle of writing its last line (power lost, the program killed)
/// leaves it without a line feed and cut short: fewer fields than the header, or its last
/// value cut to nothing or to no number. That line is left out and named (`Record::cut`); the
/// rows before it stand. The same line with its line feed, or one not cut but wrong (a field
/// too many, a value before the last not a number), is the error it was.
#[test]
fn a_last_line_cut_short_is_left_out() {
    let head = "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1,2,3\n0.01,1.1,2,3\n";
    for tail in [
        "0.02,1.2,2",
        "0.02,1.2",
        "0.02",
        "0.02,1.2,2,",
        "0.02,1.2,2,3e",
        "0.02,1.2,2,-",
    ] {
        let record = Record::read(format!("{head}{tail}").as_bytes(), "test.csv")
            .unwrap_or_else(|e| panic!("{tail:?}: {e}"));
        assert_eq!(record.rows.len(), 2, "{tail:?}");
        assert_eq!(record.cut, Some(4), "{tail:?}");
        assert_eq!(record.unterminated, None, "{tail:?}");
    }
    // Whole (its last value may be cut, but it is a number): used, and named as unterminated.
    let record = Record::read(format!("{head}0.02,1.2,2,3.1").as_bytes(), "test.csv").unwrap();
    assert_eq!(
        (record.rows.len(), record.cut, record.unterminated),
        (3, None, Some(4))
    );
    for (tail, line) in [
        ("0.02,1.2,2\n", 4),   // ended: a malformed line, not a cut one
        ("0.02,1.2,2,3,4", 4), // a field too many
        ("0.02,x,2,3", 4),     // not a number before the last field
    ] {
        let e = Record::read(format!("{head}{tail}").as_bytes(), "test.csv").unwrap_err();
        assert!(
            e.to_string().contains(&format!("line {line}")),
            "{tail:?}: {e}"
        );
    }
    // A record of only a header and a cut line has no rows: empty, as before.
    let e = Record::read(
        "time_s,encoder_rad,gyro_rad_s,accel_m_s2\n0,1".as_bytes(),
        "test.csv",
    );
    assert!(e.is_err());
}
