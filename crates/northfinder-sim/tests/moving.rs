//! On a moving vehicle: the navigation-grade instrument with its own sway and vibration, one
//! revolution (72 s), the optimal method at its default window. Its σ must stay near the still
//! base's (the rectangular window alone gives 2.2 times it), its mean reported σ must be honest
//! and ±2σ must hold its 95.45%.

use northfinder_sim::study::montecarlo::run;
use northfinder_solve::Method;

mod common;

/// 400 trials each, moving and still (fixed seeds). Bounds from the sampling statistics:
/// - each σ has a relative standard error of 1/√(2·399) = 3.5%, their ratio √2 × that = 5.0%:
///   the moving σ within 1.10 + 4 × 0.05 = 1.30 of the still one (the bound the method is
///   built for is 1.10; the rectangular window's 2.2 would fail by 18 SE);
/// - the mean reported σ over the measured σ: 1.093 expected (the 12 degrees of freedom's
///   coverage factor), SE √(0.035² + 0.225²/400) = 3.6%: within 4 SE, [0.95, 1.24];
/// - the fraction of |error| < 2σ is binomial around 0.9545, SE √(0.9545·0.0455/400) = 1.04%:
///   within 4 SE, [0.913, 0.996].
#[test]
fn the_optimal_method_keeps_its_sigma_on_a_swaying_vehicle() {
    let moving = common::scenario("navigation-grade", &["sampling.duration_s=72.0"]);
    let still = common::scenario(
        "navigation-grade",
        &["sampling.duration_s=72.0", "base.motion=[]"],
    );
    let m = run(&moving, Method::Optimal, 400, 11).unwrap();
    let s = run(&still, Method::Optimal, 400, 12).unwrap();
    let ratio = m.azimuth.std / s.azimuth.std;
    println!(
        "moving σ {:.3e}, still σ {:.3e}: {ratio:.3}; reported/σ {:.3}; within 2σ {:.3}",
        m.azimuth.std,
        s.azimuth.std,
        m.azimuth_reported_sigma / m.azimuth.std,
        m.azimuth_within_2sigma
    );
    assert!(ratio < 1.30, "moving/still {ratio}");
    let reported = m.azimuth_reported_sigma / m.azimuth.std;
    assert!((0.95..=1.24).contains(&reported), "reported/σ {reported}");
    let f = m.azimuth_within_2sigma;
    assert!((0.913..=0.996).contains(&f), "within 2σ: {f}");
}

/// A base rocking slowly near twice the rotation frequency (2″ rms of pitch, flat from 0.02 to
/// 0.04 Hz, 2ω = 0.0278 Hz; 144 s): a sensor turning at ω sees each of its components at
/// f − ω, where the signal is, and at f + ω, around harmonic 3, in equal parts. Averaged over
/// the twelve harmonic coefficients the σ put 79% of 200 headings within 2σ; with harmonic 3
/// setting the level where it stands out ([`northfinder_core::beside::Solved::heading_level`])
/// the fraction of 400 trials (fixed seed) must be the binomial's around 0.9545, SE
/// √(0.9545·0.0455/400) = 1.04%: within 4 SE, [0.913, 0.996].
#[test]
fn a_base_rocking_at_twice_the_rotation_frequency_keeps_its_sigma_honest() {
    let rocking = common::scenario(
        "navigation-grade",
        &[
            "sampling.duration_s=144.0",
            "base.vibration=[{axis=\"pitch\",rms_arcsec=2.0,low_hz=0.02,high_hz=0.04}]",
        ],
    );
    let m = run(&rocking, Method::Optimal, 400, 13).unwrap();
    let f = m.azimuth_within_2sigma;
    println!(
        "σ {:.3e}, reported/σ {:.3}, within 2σ {f:.3}",
        m.azimuth.std,
        m.azimuth_reported_sigma / m.azimuth.std
    );
    assert!((0.913..=0.996).contains(&f), "within 2σ: {f}");
}

/// Narrowband random sway (2″ rms of pitch at 0.47 Hz and of roll at 0.73 Hz, ζ = 0.1: wind on
/// a suspension) over eight revolutions (576 s), where the revolutions' spread sets the σ
/// ([`northfinder_core::spread`]): the side fit's harmonics alone hold 17 times the sway the
/// tapered heading takes (`bench/side_level.py`). 400 trials each, moving and still (fixed
/// seeds); with the spread cut out (its `ALONE_DOF` beyond reach) these same trials gave 399 of
/// 400 within 2σ, a reported σ 2.00 times the error and a moving σ 1.31 times the still one,
/// failing all three bounds. Bounds from the sampling statistics, as above:
/// - the fraction of |error| < 2σ, binomial around 0.9545, within 4 SE: [0.913, 0.996];
/// - the mean reported σ over the measured σ: the spread's own expectation is its coverage
///   factor for 14 degrees of freedom, 1.10, times its 6% excess of sway and E[√(χ²₁₄/14)] =
///   0.98: 1.14, more where a record's spread pools with the harmonics; at most 1.45, 4 SE of
///   3.6% above 1.25 (the harmonics' 2.00 fails it by 15 SE);
/// - the moving σ within 1.30 of the still one (the Gaussian bound for this sway with the taper
///   is 1.15, `bench/sway_bound.py`; the ratio's SE 5%: 1.15 + 3 SE): the σ chooses the window,
///   and the harmonics' σ, overstated more in the taper than in the rectangular window, kept
///   the rectangular one where it leaks the sway.
#[test]
fn the_optimal_sigma_sees_a_random_sway_where_the_heading_does() {
    let sway = "base.sway=[{axis=\"pitch\",rms_arcsec=2.0,frequency_hz=0.47,damping=0.1},\
                {axis=\"roll\",rms_arcsec=2.0,frequency_hz=0.73,damping=0.1}]";
    let duration = "sampling.duration_s=576.0";
    let moving = common::scenario("navigation-grade", &[duration, "base.motion=[]", sway]);
    let still = common::scenario("navigation-grade", &[duration, "base.motion=[]"]);
    let m = run(&moving, Method::Optimal, 400, 14).unwrap();
    let s = run(&still, Method::Optimal, 400, 15).unwrap();
    let ratio = m.azimuth.std / s.azimuth.std;
    let reported = m.azimuth_reported_sigma / m.azimuth.std;
    let f = m.azimuth_within_2sigma;
    println!(
        "moving σ {:.3e}, still σ {:.3e}: {ratio:.3}; reported/σ {reported:.3}; within 2σ {f:.3}",
        m.azimuth.std, s.azimuth.std
    );
    assert!((0.913..=0.996).contains(&f), "within 2σ: {f}");
    assert!((0.95..=1.45).contains(&reported), "reported/σ {reported}");
    assert!(ratio < 1.30, "moving/still {ratio}");
}

/// A base yawing near the rotation frequency (2″ rms from 0.01 to 0.02 Hz; the rotation's is
/// 0.0139 Hz): the gyro reads the yaw's rate there as it reads the Earth's, and nothing beside
/// the rotation frequency shows it, so the side fit's σ alone put 35% of 200 headings within 2σ
/// over four revolutions (error σ 20.7′ against a mean σ of 5.0′). The revolutions' spread sees
/// it wander from one revolution to the next ([`northfinder_core::spread`]): measured 90.5% of
/// 200 (seed 1) and 86.8% of this test's 400 (seed 16). At least 81%: 4 SE (1.6% at 0.88, their
/// mean) below 0.88, which the side fit's σ fails by 28 SE. (Not the 95.45% of an honest σ: the
/// yaw's spectrum
/// falls off across each revolution's own window, which the heading's longer one does not
/// reach.)
#[test]
fn a_base_yawing_at_the_rotation_frequency_is_not_answered_confidently() {
    let yaw = common::scenario(
        "navigation-grade",
        &[
            "sampling.duration_s=288.0",
            "base.vibration=[{axis=\"yaw\",rms_arcsec=2.0,low_hz=0.01,high_hz=0.02}]",
        ],
    );
    let m = run(&yaw, Method::Optimal, 400, 16).unwrap();
    let f = m.azimuth_within_2sigma;
    println!(
        "σ {:.3e}, reported/σ {:.3}, within 2σ {f:.3}",
        m.azimuth.std,
        m.azimuth_reported_sigma / m.azimuth.std
    );
    assert!(f >= 0.81, "within 2σ: {f}");
}
