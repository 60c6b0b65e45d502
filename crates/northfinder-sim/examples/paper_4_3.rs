//! The paper's §4.3 error analysis as Monte Carlo figures, on the navigation-grade scenario.
//!
//! ```text
//! cargo run --release -p northfinder-sim --example paper_4_3 [-- TRIALS [SEED]]
//! ```
//!
//! Each sweep turns one error on alone — on the navigation-grade instrument with every other
//! error off, so that it can be compared with its closed form (DESIGN.md §5, `bound`) — and runs
//! the paper's method (square-wave lock-in) over TRIALS trials (default 200) at each value. The
//! last table is the whole navigation-grade scenario, every error on, with both methods.

use northfinder_core::bound::{
    azimuth_crlb, azimuth_flicker_sigma, ripple_azimuth_error, SQUARE_WAVE_PENALTY,
};
use northfinder_core::units::{ARCMIN, ARCSEC, DEG, DEG_PER_HOUR};
use northfinder_core::Reference;
use northfinder_sim::instrument::process::BiasInstability;
use northfinder_sim::scenario::Scenario;
use northfinder_sim::simulate::installed;
use northfinder_sim::study::budget::noise_free;
use northfinder_sim::study::montecarlo::{self, Outcome};
use northfinder_sim::study::spectrum;
use northfinder_solve::Method;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let trials: u64 = args.get(1).map_or(200, |a| a.parse().expect("TRIALS"));
    let seed: u64 = args.get(2).map_or(1, |a| a.parse().expect("SEED"));
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenarios/navigation-grade.toml"
    );
    let nav = Scenario::read_path(path.as_ref()).expect("navigation-grade scenario");
    let clean = noise_free(&nav);
    let truth = clean.truth();
    let (site, skew) = (truth.site, truth.geometry.gyro.skew);
    let time = clean.sampling.duration_s;
    println!(
        "northfinder: the paper's §4.3 on scenarios/navigation-grade.toml, {trials} trials a \
         point, seed {seed}, paper method"
    );
    println!(
        "(one error at a time, every other error off; σ and mean of the azimuth error, arcmin)\n"
    );

    // (a) Angle random walk.
    header("(a) gyro angle random walk", "ARW (°/√h)", "CRLB×1.111");
    for arw in [0.0005, 0.001, 0.002, 0.004, 0.008] {
        let mut s = clean.clone();
        s.gyro.angle_random_walk_deg_rt_h = arw;
        let n = arw * DEG / 60.0;
        let expected = SQUARE_WAVE_PENALTY * azimuth_crlb(n, time, &site, skew);
        row(&format!("{arw}"), &run(&s, trials, seed), expected, None);
    }

    // (b) Once-per-revolution rate ripple.
    header("(b) 1× rate ripple (phase 30°)", "relative", "closed form");
    for a in [1e-8, 1e-7, 3e-7, 1e-6, 1e-5] {
        let mut s = clean.clone();
        s.platform.ripple_1x = a;
        s.platform.ripple_1x_phase_deg = 30.0;
        let expected = ripple_azimuth_error(
            a,
            30.0 * DEG,
            s.platform.rate_deg_s * DEG,
            truth.attitude.azimuth,
            &site,
            skew,
        );
        row(
            &format!("{a:e}"),
            &run(&s, trials, seed),
            0.0,
            Some(expected),
        );
    }

    // (c) Installation errors.
    header("(c) gyro tilt out of its plane", "tilt (″)", "−ε");
    for t in [3.0, 6.0, 12.2, 25.0] {
        let mut s = clean.clone();
        s.gyro.tilt_error_arcsec = t;
        let eps = installed(truth.geometry.gyro, 0.0, t * ARCSEC, 0.0).azimuth_offset;
        row(&format!("{t}"), &run(&s, trials, seed), 0.0, Some(-eps));
    }
    header("(c) gyro azimuth-offset error", "offset err (″)", "−offset");
    for d in [5.0, 15.0, 30.0] {
        let mut s = clean.clone();
        s.gyro.azimuth_offset_error_arcsec = d;
        row(
            &format!("{d}"),
            &run(&s, trials, seed),
            0.0,
            Some(-d * ARCSEC),
        );
    }
    header("(c) gyro skew error", "skew err (″)", "—");
    for e in [60.0, 300.0, 900.0, 1800.0] {
        let mut s = clean.clone();
        s.gyro.skew_error_arcsec = e;
        row(&format!("{e}"), &run(&s, trials, seed), 0.0, None);
    }
    header("(c) accelerometer skew error", "skew err (″)", "—");
    for e in [60.0, 300.0, 900.0, 1800.0] {
        let mut s = clean.clone();
        s.accelerometer.skew_error_arcsec = e;
        row(&format!("{e}"), &run(&s, trials, seed), 0.0, None);
    }
    header("(c) accelerometer tilt out of its plane", "tilt (″)", "—");
    for e in [60.0, 300.0, 900.0, 1800.0] {
        let mut s = clean.clone();
        s.accelerometer.tilt_error_arcsec = e;
        row(&format!("{e}"), &run(&s, trials, seed), 0.0, None);
    }

    // (d) Encoder eccentricity.
    header(
        "(d) encoder eccentricity (phase 40°)",
        "ecc (″)",
        "0 (1st order)",
    );
    for e in [1.0, 10.0, 100.0, 1000.0] {
        let mut s = clean.clone();
        s.encoder.eccentricity_arcsec = e;
        s.encoder.eccentricity_phase_deg = 40.0;
        row(&format!("{e}"), &run(&s, trials, seed), 0.0, Some(0.0));
    }

    // (e) Bias instability at two spin rates.
    header(
        "(e) gyro bias instability (expected: locally white | exact for the realised process)",
        "BI (°/h) @ rate",
        "expected",
    );
    for rate in [5.0, 20.0] {
        for bi in [0.003, 0.01, 0.03] {
            let mut s = clean.clone();
            s.gyro.bias_instability_deg_h = bi;
            s.platform.rate_deg_s = rate;
            let floor = bi * DEG_PER_HOUR;
            let white_like =
                SQUARE_WAVE_PENALTY * azimuth_flicker_sigma(floor, rate / 360.0, time, &site, skew);
            let revolutions = (time * rate / 360.0 + 1e-9).floor() as u32;
            let dt = 1.0 / s.sampling.rate_hz;
            let exact = spectrum::azimuth_sigma(
                spectrum::bias_instability(BiasInstability::new(floor), dt),
                Reference::Square,
                rate / 360.0,
                revolutions,
                truth.attitude.azimuth,
                &site,
                skew,
            );
            let out = run(&s, trials, seed);
            println!(
                "  {:>18} {:>10.4} {:>+10.4} {:>14}",
                format!("{bi} @ {rate} °/s"),
                out.azimuth.std / ARCMIN,
                out.azimuth.mean / ARCMIN,
                format!("{:.4} | {:.4}", white_like / ARCMIN, exact / ARCMIN)
            );
        }
    }

    // Random rate ripple: the gyro reads cos β·ω·δ(t), δ flat to the bandwidth B:
    // S(f) = (cos β·ω)²·σ²/(2B) for |f| ≤ B.
    header(
        "(b′) random rate ripple, 10 Hz wide",
        "relative σ",
        "spectral σ",
    );
    for sigma in [1e-7, 1e-6, 1e-5] {
        let mut s = clean.clone();
        s.platform.ripple_random = sigma;
        s.platform.ripple_bandwidth_hz = 10.0;
        let w = s.platform.rate_deg_s * DEG;
        let level = (skew.cos() * w * sigma).powi(2) / (2.0 * 10.0);
        let expected = spectrum::azimuth_sigma(
            move |f: f64| if f.abs() <= 10.0 { level } else { 0.0 },
            Reference::Square,
            s.platform.rate_deg_s / 360.0,
            (time * s.platform.rate_deg_s / 360.0 + 1e-9).floor() as u32,
            truth.attitude.azimuth,
            &site,
            skew,
        );
        row(
            &format!("{sigma:e}"),
            &run(&s, trials, seed),
            expected,
            None,
        );
    }

    // The whole instrument.
    println!("\nnavigation-grade scenario, every error on");
    println!(
        "  {:>8} {:>12} {:>12} {:>12} {:>12}",
        "method", "σ (′)", "mean (′)", "RMS (′)", "max (′)"
    );
    for method in [Method::Paper, Method::Sine] {
        let out = montecarlo::run(&nav, method, trials, seed).expect("trials solve");
        let a = &out.azimuth;
        println!(
            "  {:>8} {:>12.3} {:>12.3} {:>12.3} {:>12.3}",
            method.name(),
            a.std / ARCMIN,
            a.mean / ARCMIN,
            a.rms / ARCMIN,
            a.max_abs / ARCMIN
        );
    }
}

fn run(s: &Scenario, trials: u64, seed: u64) -> Outcome {
    montecarlo::run(s, Method::Paper, trials, seed).expect("trials solve")
}

fn header(title: &str, what: &str, expected: &str) {
    println!("{title}");
    println!(
        "  {:>18} {:>10} {:>10} {:>14}",
        what, "σ (′)", "mean (′)", expected
    );
}

/// One row: σ and mean of the azimuth error, and the closed form (a σ, or a mean when `bias`).
fn row(label: &str, out: &Outcome, sigma: f64, bias: Option<f64>) {
    let a = &out.azimuth;
    let expected = match bias {
        Some(b) => format!("{:+.4}", b / ARCMIN),
        None if sigma > 0.0 => format!("{:.4}", sigma / ARCMIN),
        None => "—".to_owned(),
    };
    println!(
        "  {:>18} {:>10.4} {:>+10.4} {:>14}",
        label,
        a.std / ARCMIN,
        a.mean / ARCMIN,
        expected
    );
}
