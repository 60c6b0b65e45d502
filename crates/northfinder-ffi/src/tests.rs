//! The C API exercised from Rust: every call through its `extern "C"` function, as C sees it.
//! (`tests/c/` does the same from C, linked against the static library.)

use std::ffi::CStr;
use std::mem::{align_of, size_of};
use std::ptr;

use super::*;
use northfinder_core::units::{ARCSEC, DEG, DEG_PER_HOUR, MICRO_G};

const VECTORS: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../vectors/");

/// A zeroed finder, as C's `static nf_finder f;` is.
fn zeroed() -> Box<nf_finder> {
    Box::new(nf_finder {
        opaque_bytes: [0; NF_FINDER_SIZE],
    })
}

fn init(f: &mut nf_finder, setup: &nf_setup) -> nf_status {
    // SAFETY: both are valid references.
    unsafe { nf_finder_init(f, setup) }
}

fn push(f: &mut nf_finder, s: [f64; 4], revolutions: &mut u32) -> nf_status {
    // SAFETY: valid references.
    unsafe { nf_push(f, s[0], s[1], s[2], s[3], revolutions) }
}

fn estimate(f: &nf_finder) -> Result<nf_solution, nf_status> {
    let mut out = nf_solution::default();
    // SAFETY: valid references.
    match unsafe { nf_estimate(f, &mut out) } {
        NF_OK => Ok(out),
        s => Err(s),
    }
}

fn finish(f: &mut nf_finder) -> Result<nf_solution, nf_status> {
    let mut out = nf_solution::default();
    // SAFETY: valid references.
    match unsafe { nf_finish(f, &mut out) } {
        NF_OK => Ok(out),
        s => Err(s),
    }
}

fn last_error(f: &nf_finder) -> nf_error {
    let mut out = nf_error::NONE;
    // SAFETY: valid references.
    assert_eq!(unsafe { nf_last_error(f, &mut out) }, NF_OK);
    out
}

fn message(code: i32) -> String {
    // SAFETY: `nf_status_message` returns a static NUL-terminated string.
    unsafe { CStr::from_ptr(nf_status_message(code)) }
        .to_str()
        .unwrap()
        .to_owned()
}

fn record(name: &str) -> Vec<[f64; 4]> {
    let text = std::fs::read_to_string(format!("{VECTORS}{name}")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "time_s,encoder_rad,gyro_rad_s,accel_m_s2"
    );
    lines
        .filter(|l| !l.is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect()
}

fn setup(latitude_deg: f64, height_m: f64, method: nf_method) -> nf_setup {
    nf_setup {
        latitude_rad: latitude_deg * DEG,
        height_m,
        method: method as i32,
        ..nf_setup_default()
    }
}

fn run(name: &str, setup: &nf_setup) -> nf_solution {
    let mut f = zeroed();
    assert_eq!(init(&mut f, setup), NF_OK);
    let mut revolutions = u32::MAX;
    for s in record(name) {
        assert_eq!(push(&mut f, s, &mut revolutions), NF_OK);
    }
    let solution = finish(&mut f).unwrap();
    // The last sample's arc closes at `nf_finish`: a record of exactly N revolutions completes its
    // last one there.
    assert!(revolutions + 1 >= solution.revolutions && revolutions <= solution.revolutions);
    solution
}

#[test]
fn storage_fits_the_state() {
    println!(
        "State {} bytes (NorthFinder {}), storage {}",
        size_of::<State>(),
        size_of::<NorthFinder>(),
        NF_FINDER_SIZE
    );
    assert_eq!(nf_finder_size(), NF_FINDER_SIZE);
    assert_eq!(nf_finder_align(), 8);
    assert!(size_of::<State>() <= NF_FINDER_SIZE);
    assert!(align_of::<State>() <= nf_finder_align());
}

#[test]
fn status_codes_are_distinct_and_named() {
    let codes: Vec<i32> = status::ALL.iter().map(|s| *s as i32).collect();
    assert!(codes.windows(2).all(|w| w[0] < w[1]), "{codes:?}");
    for s in status::ALL {
        assert_eq!(nf_status::from_code(s as i32), Some(s));
        let m = message(s as i32);
        assert!(
            !m.is_empty() && m.is_ascii() && m != "unknown status code",
            "{s:?}: {m}"
        );
    }
    for code in [-1, 5, 9, 16, 28, 35, 40, i32::MAX, i32::MIN] {
        assert_eq!(message(code), "unknown status code");
    }
    // SAFETY: a static NUL-terminated string.
    let version = unsafe { CStr::from_ptr(nf_version()) };
    assert_eq!(version.to_str().unwrap(), env!("CARGO_PKG_VERSION"));
}

#[test]
fn the_header_is_ascii_and_generated() {
    let committed = include_str!("../include/northfinder.h");
    let generated = include_str!(concat!(env!("OUT_DIR"), "/northfinder.h"));
    assert_eq!(committed, generated, "include/northfinder.h is stale");
    assert!(committed.is_ascii());
    assert!(committed.contains(&format!("#define NF_FINDER_SIZE {NF_FINDER_SIZE}")));
}

#[test]
fn null_zeroed_and_misaligned_storage_are_refused() {
    let mut out = nf_solution::default();
    let mut error = nf_error::NONE;
    let mut revolutions = 7;
    let setup = nf_setup_default();
    // SAFETY: NULL finders and outputs are what is being tested; the other pointers are valid.
    unsafe {
        assert_eq!(nf_finder_init(ptr::null_mut(), &setup), NF_ERR_NULL_POINTER);
        assert_eq!(
            nf_push(ptr::null_mut(), 0.0, 0.0, 0.0, 0.0, &mut revolutions),
            NF_ERR_NULL_POINTER
        );
        assert_eq!(nf_estimate(ptr::null(), &mut out), NF_ERR_NULL_POINTER);
        assert_eq!(nf_finish(ptr::null_mut(), &mut out), NF_ERR_NULL_POINTER);
        assert_eq!(nf_last_error(ptr::null(), &mut error), NF_ERR_NULL_POINTER);
    }
    let mut f = zeroed();
    // SAFETY: zeroed storage is allowed; the outputs are valid or NULL.
    unsafe {
        assert_eq!(
            nf_push(&mut *f, 0.0, 0.0, 0.0, 0.0, &mut revolutions),
            NF_ERR_NOT_INITIALIZED
        );
        assert_eq!(nf_estimate(&*f, &mut out), NF_ERR_NOT_INITIALIZED);
        assert_eq!(nf_finish(&mut *f, &mut out), NF_ERR_NOT_INITIALIZED);
        assert_eq!(nf_last_error(&*f, &mut error), NF_ERR_NOT_INITIALIZED);
        assert_eq!(revolutions, 7);
        assert_eq!(nf_finder_init(&mut *f, &setup), NF_OK);
        assert_eq!(nf_estimate(&*f, ptr::null_mut()), NF_ERR_NULL_POINTER);
        assert_eq!(nf_finish(&mut *f, ptr::null_mut()), NF_ERR_NULL_POINTER);
        assert_eq!(nf_last_error(&*f, ptr::null_mut()), NF_ERR_NULL_POINTER);
        // A NULL count is allowed; a NULL output of finish did not finish the record.
        assert_eq!(nf_push(&mut *f, 0.0, 0.0, 0.0, 9.8, ptr::null_mut()), NF_OK);
    }
    // Misaligned storage: refused before any byte of it is read.
    let mut bytes = vec![0u64; NF_FINDER_SIZE / 8 + 1];
    // SAFETY: the pointer is one byte into a buffer larger than an `nf_finder`; it is only
    // checked for alignment.
    let odd = unsafe { bytes.as_mut_ptr().cast::<u8>().add(1) }.cast::<nf_finder>();
    // SAFETY: as above.
    unsafe {
        assert_eq!(nf_finder_init(odd, &setup), NF_ERR_MISALIGNED);
        assert_eq!(
            nf_push(odd, 0.0, 0.0, 0.0, 0.0, ptr::null_mut()),
            NF_ERR_MISALIGNED
        );
    }
}

#[test]
fn bad_setups_are_refused_and_kept() {
    let good = setup(30.0, 50.0, nf_method::NF_METHOD_PAPER);
    let cases = [
        (nf_setup { method: 3, ..good }, NF_ERR_BAD_METHOD, 3.0),
        (nf_setup { method: -1, ..good }, NF_ERR_BAD_METHOD, -1.0),
        (
            nf_setup {
                latitude_rad: 89.5 * DEG,
                ..good
            },
            NF_ERR_LATITUDE_OUT_OF_RANGE,
            89.5 * DEG,
        ),
        (
            nf_setup {
                height_m: 30_000.0,
                ..good
            },
            NF_ERR_HEIGHT_OUT_OF_RANGE,
            30_000.0,
        ),
        (
            nf_setup {
                accel_skew_rad: 0.0,
                ..good
            },
            NF_ERR_SKEW_OUT_OF_RANGE,
            0.0,
        ),
        (
            nf_setup {
                gyro_azimuth_offset_rad: f64::INFINITY,
                ..good
            },
            NF_ERR_AZIMUTH_OFFSET_NOT_FINITE,
            f64::INFINITY,
        ),
        (
            nf_setup {
                max_tilt_rad: 0.0,
                ..good
            },
            NF_ERR_TILT_LIMIT_OUT_OF_RANGE,
            0.0,
        ),
        (
            nf_setup {
                max_tilt_rad: 90.0 * DEG,
                ..good
            },
            NF_ERR_TILT_LIMIT_OUT_OF_RANGE,
            90.0 * DEG,
        ),
    ];
    for (bad, status, value) in cases {
        let mut f = zeroed();
        assert_eq!(init(&mut f, &bad), status, "{bad:?}");
        let e = last_error(&f);
        assert_eq!((e.status, e.sample_index, e.value), (status, -1, value));
        let mut revolutions = 0;
        assert_eq!(push(&mut f, [0.0, 0.0, 0.0, 9.8], &mut revolutions), status);
        assert_eq!(estimate(&f), Err(status));
        assert_eq!(finish(&mut f), Err(status));
        // Set up again, it works.
        assert_eq!(init(&mut f, &good), NF_OK);
        assert_eq!(last_error(&f).status, NF_OK);
    }
    let mut f = zeroed();
    // SAFETY: a valid finder and a NULL setup.
    let status = unsafe { nf_finder_init(&mut *f, ptr::null()) };
    assert_eq!(status, NF_ERR_NULL_POINTER);
    assert_eq!(last_error(&f).status, NF_ERR_NULL_POINTER);
}

/// Through the C API, every method's answer is the core's own, to the bit.
#[test]
fn the_api_gives_the_cores_answer() {
    for (method, reference, spin_removal) in [
        (nf_method::NF_METHOD_PAPER, Reference::Square, false),
        (nf_method::NF_METHOD_SINE, Reference::Sine, false),
        (nf_method::NF_METHOD_OPTIMAL, Reference::Sine, true),
    ] {
        let s = setup(30.0, 50.0, method);
        let got = run("paper-noisy-seed42.csv", &s);
        let mut config = Config::new(
            Site {
                latitude: 30.0 * DEG,
                height: 50.0,
            },
            Geometry::PAPER,
            reference,
        )
        .unwrap();
        config.spin_removal = spin_removal;
        let samples = record("paper-noisy-seed42.csv")
            .into_iter()
            .map(|s| Sample {
                time: s[0],
                encoder: s[1],
                gyro: s[2],
                accel: s[3],
            });
        let want = NorthFinder::run(config, samples).unwrap();
        assert_eq!(got, solution(&want), "{method:?}");
    }
}

/// The shared vectors' answers (vectors/vectors.json): the noise-free records to 0.001″ of the
/// truth, the noisy one to 0.01′ of the independent implementation's azimuth.
#[test]
fn the_vectors() {
    let paper = nf_method::NF_METHOD_PAPER;
    let sine = nf_method::NF_METHOD_SINE;
    let optimal = nf_method::NF_METHOD_OPTIMAL;
    // record, latitude, height, method, azimuth, pitch, roll (deg), revolutions, tolerance (″)
    let noise_free = [
        ("paper-noiseless.csv", 30.0, 50.0, paper, 60.0, 1.5, -2.0, 1),
        ("paper-noiseless.csv", 30.0, 50.0, sine, 60.0, 1.5, -2.0, 1),
        (
            "paper-noiseless.csv",
            30.0,
            50.0,
            optimal,
            60.0,
            1.5,
            -2.0,
            1,
        ),
        (
            "south-reversed-3rev.csv",
            -42.5,
            0.0,
            paper,
            300.0,
            -4.0,
            3.0,
            3,
        ),
        (
            "south-reversed-3rev.csv",
            -42.5,
            0.0,
            sine,
            300.0,
            -4.0,
            3.0,
            3,
        ),
        (
            "south-reversed-3rev.csv",
            -42.5,
            0.0,
            optimal,
            300.0,
            -4.0,
            3.0,
            3,
        ),
    ];
    for (name, lat, h, method, az, pitch, roll, revolutions) in noise_free {
        let s = run(name, &setup(lat, h, method));
        let errors = [
            s.azimuth_rad - az * DEG,
            s.pitch_rad - pitch * DEG,
            s.roll_rad - roll * DEG,
        ]
        .map(|e| e / ARCSEC);
        println!("{name} {method:?}: errors {errors:?}″");
        assert!(errors.iter().all(|e| e.abs() < 0.001), "{name} {method:?}");
        assert_eq!(s.revolutions, revolutions);
        assert!((s.gyro_drift_rad_s / DEG_PER_HOUR - 0.01).abs() < 1e-9);
        assert!((s.accel_bias_m_s2 / MICRO_G - 100.0).abs() < 1e-6);
    }
    for (method, want) in [(paper, 60.00782019454427), (sine, 60.00420181494691)] {
        let s = run("paper-noisy-seed42.csv", &setup(30.0, 50.0, method));
        let diff = (s.azimuth_rad / DEG - want) * 60.0;
        println!("noisy {method:?}: azimuth − expected {diff:.6}′");
        assert!(diff.abs() < 0.01, "{method:?}: {diff}′");
    }
}

#[test]
fn a_refused_sample_names_its_index_and_stops_the_finder() {
    let mut f = zeroed();
    assert_eq!(
        init(&mut f, &setup(30.0, 50.0, nf_method::NF_METHOD_SINE)),
        NF_OK
    );
    let samples = record("paper-noiseless.csv");
    let mut revolutions = 9;
    assert_eq!(estimate(&f), Err(NF_ERR_TOO_FEW_REVOLUTIONS));
    for s in &samples[..100] {
        assert_eq!(push(&mut f, *s, &mut revolutions), NF_OK);
    }
    assert_eq!(revolutions, 0);
    // Not a stop: an estimate before the first revolution.
    assert_eq!(estimate(&f), Err(NF_ERR_TOO_FEW_REVOLUTIONS));
    assert_eq!(last_error(&f).status, NF_OK);
    let mut late = samples[100];
    late[0] = samples[99][0];
    assert_eq!(
        push(&mut f, late, &mut revolutions),
        NF_ERR_TIME_NOT_INCREASING
    );
    let e = last_error(&f);
    assert_eq!(
        (e.status, e.sample_index),
        (NF_ERR_TIME_NOT_INCREASING, 100)
    );
    // Sticky: the good sample is refused with the same status.
    assert_eq!(
        push(&mut f, samples[100], &mut revolutions),
        NF_ERR_TIME_NOT_INCREASING
    );
    assert_eq!(finish(&mut f), Err(NF_ERR_TIME_NOT_INCREASING));
    for (k, bad, status) in [
        (5, [f64::NAN, 0.0, 0.0, 0.0], NF_ERR_TIME_NOT_FINITE),
        (6, [0.0, f64::INFINITY, 0.0, 0.0], NF_ERR_ENCODER_NOT_FINITE),
        (7, [0.0, 0.0, f64::NAN, 0.0], NF_ERR_GYRO_NOT_FINITE),
        (8, [0.0, 0.0, 0.0, f64::NAN], NF_ERR_ACCEL_NOT_FINITE),
    ] {
        assert_eq!(
            init(&mut f, &setup(30.0, 50.0, nf_method::NF_METHOD_PAPER)),
            NF_OK
        );
        for s in &samples[..k] {
            assert_eq!(push(&mut f, *s, &mut revolutions), NF_OK);
        }
        let mut s = samples[k];
        for (v, b) in s.iter_mut().zip(bad) {
            if !b.is_finite() {
                *v = b;
            }
        }
        assert_eq!(push(&mut f, s, &mut revolutions), status);
        assert_eq!(last_error(&f).sample_index, k as i64);
    }
    // A big step, with the step as the value.
    assert_eq!(
        init(&mut f, &setup(30.0, 50.0, nf_method::NF_METHOD_PAPER)),
        NF_OK
    );
    assert_eq!(push(&mut f, [0.0, 0.0, 0.0, 9.8], &mut revolutions), NF_OK);
    assert_eq!(
        push(&mut f, [0.01, 1.0, 0.0, 9.8], &mut revolutions),
        NF_ERR_ENCODER_STEP_TOO_LARGE
    );
    let e = last_error(&f);
    assert_eq!((e.sample_index, e.value), (1, 1.0));
}

#[test]
fn estimates_follow_the_record_and_finish_is_final() {
    let mut f = zeroed();
    assert_eq!(
        init(&mut f, &setup(-42.5, 0.0, nf_method::NF_METHOD_SINE)),
        NF_OK
    );
    let samples = record("south-reversed-3rev.csv");
    let mut revolutions = 0;
    let mut seen = Vec::new();
    for s in &samples {
        let before = revolutions;
        assert_eq!(push(&mut f, *s, &mut revolutions), NF_OK);
        if revolutions != before {
            let e = estimate(&f).unwrap();
            assert_eq!(e.revolutions, revolutions);
            seen.push(revolutions);
        }
    }
    assert_eq!(seen, [1, 2]);
    let last = finish(&mut f).unwrap();
    assert_eq!(last.revolutions, 3);
    assert!(last.mean_rate_rad_s < 0.0);
    assert_eq!(finish(&mut f), Ok(last));
    assert_eq!(estimate(&f), Ok(last));
    assert_eq!(
        push(&mut f, [1e3, 0.0, 0.0, 0.0], &mut revolutions),
        NF_ERR_FINISHED
    );
    assert_eq!(last_error(&f).status, NF_OK);
    // A record too short to solve: the refusal is kept, with the revolutions it held.
    assert_eq!(
        init(&mut f, &setup(-42.5, 0.0, nf_method::NF_METHOD_SINE)),
        NF_OK
    );
    for s in &samples[..3000] {
        assert_eq!(push(&mut f, *s, &mut revolutions), NF_OK);
    }
    assert_eq!(finish(&mut f), Err(NF_ERR_TOO_FEW_REVOLUTIONS));
    let e = last_error(&f);
    assert_eq!((e.status, e.sample_index), (NF_ERR_TOO_FEW_REVOLUTIONS, -1));
    assert!((e.value - 3000.0 / 6000.0).abs() < 0.01, "{}", e.value);
    assert_eq!(finish(&mut f), Err(NF_ERR_TOO_FEW_REVOLUTIONS));
}
