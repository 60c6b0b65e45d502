//! Plots: `plot` of a record's signals and `montecarlo --histogram`, as SVG and PNG.
//!
//! Every test runs the real binary (`CARGO_BIN_EXE_northfinder`) in a fresh temporary directory.

use std::fs;
use std::path::Path;

mod common;

use common::*;

/// Width and height from a PNG's header, after checking its signature.
fn png_size(bytes: &[u8]) -> (u32, u32) {
    assert!(
        bytes.len() > 24,
        "too short for a PNG: {} bytes",
        bytes.len()
    );
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "not a PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

/// `plot RECORD -o OUT` with the paper site and skew.
fn plot_paper_args(record: &Path, out: &Path) -> Vec<String> {
    let mut args = solve_paper_args(record);
    args[0] = "plot".into();
    args.extend(["-o".to_owned(), p(out).to_owned()]);
    args
}

#[test]
fn plot_draws_the_signals_as_svg_and_png() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 5);
    let svg = dir.path().join("signals.svg");
    let r = ok(plot_paper_args(&csv, &svg));
    assert!(r.stdout.is_empty(), "{}", r.describe());
    let text = fs::read_to_string(&svg).expect("the SVG was written");
    assert!(text.starts_with("<svg"), "{}", &text[..text.len().min(200)]);
    for needle in [
        "platform angle α (encoder, °)",
        "gyro (°/h)",
        "gyro residual (°/h)",
        "accel (mg)",
        "accel residual (µg)",
        "readings",
        "fit D + I·cos(α+δ) + Q·sin(α+δ)",
        // The default method.
        "optimal method",
        // 7200 samples, at most 2000 drawn: every 4th.
        "every 4th of 7200 samples shown",
    ] {
        assert!(text.contains(needle), "the SVG lacks {needle:?}");
    }
    let png = dir.path().join("signals.PNG");
    ok(plot_paper_args(&csv, &png));
    let (w, h) = png_size(&fs::read(&png).expect("the PNG was written"));
    assert_eq!(w, 900);
    assert!(h > 900, "four panels: {w}×{h}");
    // Another method, and every sample drawn.
    let sine = dir.path().join("sine.svg");
    let mut args = plot_paper_args(&csv, &sine);
    args.extend(["--method", "sine", "--max-points", "10000"].map(String::from));
    ok(args);
    let text = fs::read_to_string(&sine).unwrap();
    assert!(text.contains("sine method") && !text.contains("samples shown"));
}

#[test]
fn plot_of_an_increment_record() {
    let dir = tmp();
    let (_, dtheta) = rate_and_increment_records(dir.path(), "south", &south_scenario(true));
    let out = dir.path().join("dtheta.svg");
    ok([
        "plot",
        p(&dtheta),
        "--latitude-deg",
        "-42.5",
        "--skew-deg",
        "54.7356",
        "-o",
        p(&out),
    ]);
    assert!(fs::read_to_string(&out).unwrap().contains("gyro (°/h)"));
}

#[test]
fn plot_of_a_bad_record_fails_as_solve_does() {
    let dir = tmp();
    let (csv, _) = paper_record(dir.path(), 7);
    let out = dir.path().join("out.svg");
    for bad in [NAN_GYRO, ABC_ACCEL] {
        let record = bad.write(dir.path(), &lines(&csv));
        fails(plot_paper_args(&record, &out), bad.needles);
    }
    fails(
        plot_paper_args(&dir.path().join("no-such.csv"), &out),
        &["no-such.csv"],
    );
    assert!(!out.exists(), "no image for a bad record");
    // An unknown image format is refused before the record is solved.
    let jpg = dir.path().join("out.jpg");
    fails(plot_paper_args(&csv, &jpg), &["out.jpg", ".svg or .png"]);
    assert!(!jpg.exists());
    // An image that cannot be written names its path.
    let nowhere = dir.path().join("missing-dir/out.png");
    fails(plot_paper_args(&csv, &nowhere), &["missing-dir/out.png"]);
}

#[test]
fn montecarlo_writes_a_histogram() {
    let dir = tmp();
    for name in ["errors.svg", "errors.png"] {
        let file = dir.path().join(name);
        ok(paper_cmd(
            "montecarlo",
            &["--trials", "40", "--histogram", p(&file)],
        ));
        let bytes = fs::read(&file).expect("the histogram was written");
        if name.ends_with(".png") {
            assert_eq!(png_size(&bytes), (800, 500));
        } else {
            let text = String::from_utf8(bytes).unwrap();
            for needle in [
                "azimuth error, estimate − truth (′)",
                "40 trials",
                "normal fit: mean",
                "count",
            ] {
                assert!(text.contains(needle), "the SVG lacks {needle:?}");
            }
        }
    }
    let gif = dir.path().join("errors.gif");
    fails(
        paper_cmd("montecarlo", &["--trials", "4", "--histogram", p(&gif)]),
        &["errors.gif", ".svg or .png"],
    );
}

#[test]
fn plot_help_names_the_formats_and_units() {
    let r = ok(["plot", "--help"]);
    for needle in [".svg", ".png", "°/h", "µg", "degrees", "--max-points"] {
        assert!(
            r.stdout.contains(needle),
            "plot --help lacks {needle:?}:\n{}",
            r.stdout
        );
    }
    let r = ok(["montecarlo", "--help"]);
    assert!(r.stdout.contains("--histogram"), "{}", r.stdout);
}
