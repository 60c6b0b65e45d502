//! `northfinder plot`.

use std::f64::consts::TAU;
use std::path::PathBuf;

use anyhow::{anyhow, Context, Result};
use northfinder_core::lockin::Demodulated;
use northfinder_core::units::{DEG, DEG_PER_HOUR, MICRO_G};
use northfinder_core::{Sample, Solution};
use northfinder_plot::{Chart, Format, Panels, Series};
use northfinder_solve::{Channels, GyroOutput, Method, Pairing, Record};

use crate::solve::SolverArgs;

/// One milli-g, m/s².
const MILLI_G: f64 = 1e3 * MICRO_G;

/// Plot a record against the platform angle: the gyro and accelerometer readings with the
/// sinusoids the solution fitted to them (mean + I·cos(α+δ) + Q·sin(α+δ)), and the residuals.
///
/// The record is read and solved as `northfinder solve` does (same options, same errors). Four
/// panels on the platform angle (encoder, 0–360°): gyro readings (°/h) and fit, gyro residuals
/// (°/h), accelerometer readings (mg) and fit, accelerometer residuals (µg). Only the samples of
/// the whole revolutions the solution used are drawn (all samples for the indexed method); an
/// increment record's gyro is drawn as the mean rate over each interval, at its midpoint. A
/// record with more than --max-points samples is thinned to every k-th sample (the panel titles
/// say so); the fit and the residuals are those of the samples drawn.
#[derive(clap::Args, Debug)]
pub struct Args {
    #[command(flatten)]
    solver: SolverArgs,
    /// Output image; its extension chooses the format: .svg or .png.
    #[arg(short = 'o', long = "out", value_name = "FILE")]
    out: PathBuf,
    /// Most samples drawn per panel: a longer record is thinned to every k-th sample.
    #[arg(long, default_value_t = 2000, value_name = "N")]
    max_points: usize,
}

pub fn run(args: Args) -> Result<()> {
    // A wrong extension is said before the record is read and solved.
    Format::of_path(&args.out)?;
    if args.max_points < 2 {
        return Err(anyhow!("--max-points must be at least 2"));
    }
    let file = args.solver.file();
    let (method, setup) = args.solver.setup()?;
    let record = Record::read_path(&args.solver.record)?;
    if record.layout.channels == Channels::Triad {
        return Err(anyhow!(
            "plot draws a record of one gyro and one accelerometer; `{file}` is a triad record \
             (solve it with `northfinder solve`, --pair G,A for one pairing)"
        ));
    }
    let solved = northfinder_solve::solve(&record, &file, &setup, method, Pairing::All)?;
    crate::solve::warn(&solved);
    let solution = solved.solution;
    let samples = rate_samples(&record).with_context(|| format!("record `{file}`"))?;
    let d = &solution.demodulation;
    let used = if method == Method::Indexed {
        &samples[..]
    } else {
        let end = (d.first_sample + d.samples_used).min(samples.len());
        &samples[d.first_sample.min(end)..end]
    };
    let geometry = setup.geometry;
    let panels = panels(
        &file,
        method,
        &solution,
        used,
        (geometry.gyro.azimuth_offset, geometry.accel.azimuth_offset),
        args.max_points,
    );
    panels.write(&args.out)?;
    Ok(())
}

/// The record's samples with the gyro as a rate: an increment record's rows become the mean
/// rate over each interval at its midpoint, one sample a row (as the solver sees them).
fn rate_samples(record: &Record) -> Result<Vec<Sample>, northfinder_core::Error> {
    let samples = record.samples(0, 0);
    match record.layout.gyro {
        GyroOutput::Rate => Ok(samples.collect()),
        GyroOutput::Increment => {
            let mut midpoints = northfinder_core::increments::Midpoints::new();
            let mut out = Vec::with_capacity(record.len());
            for row in samples {
                out.extend(midpoints.push(row)?);
            }
            Ok(out)
        }
    }
}

/// The fitted once-per-revolution signal at platform angle α: `D + I·cos(α+δ) + Q·sin(α+δ)`.
fn fit(d: &Demodulated, delta: f64, alpha: f64) -> f64 {
    let (s, c) = (alpha + delta).sin_cos();
    d.mean + d.in_phase * c + d.quadrature * s
}

/// The four panels: readings and fit, residuals, for each sensor.
fn panels(
    file: &str,
    method: Method,
    solution: &Solution,
    used: &[Sample],
    (gyro_delta, accel_delta): (f64, f64),
    max_points: usize,
) -> Panels {
    let step = used.len().div_ceil(max_points).max(1);
    let drawn: Vec<&Sample> = used.iter().step_by(step).collect();
    let note = if step == 1 {
        String::new()
    } else {
        format!(" (every {} of {} samples shown)", ordinal(step), used.len())
    };
    let d = &solution.demodulation;
    let angle = |s: &Sample| s.encoder.rem_euclid(TAU) / DEG;
    let curve = |dm: Demodulated, delta: f64, unit: f64| {
        (0..=360).map(move |k| {
            let a = f64::from(k);
            (a, fit(&dm, delta, a * DEG) / unit)
        })
    };
    let channel = |name: &str,
                   value: fn(&Sample) -> f64,
                   dm: Demodulated,
                   delta: f64,
                   (unit, unit_name): (f64, &str),
                   (res_unit, res_unit_name): (f64, &str)| {
        let readings = drawn.iter().map(|s| (angle(s), value(s) / unit));
        let residuals = drawn
            .iter()
            .map(|s| (angle(s), (value(s) - fit(&dm, delta, s.encoder)) / res_unit));
        let signal = Chart::new(
            format!(
                "{name}: D {:.4}, I {:.4}, Q {:.4} {unit_name}{note}",
                dm.mean / unit,
                dm.in_phase / unit,
                dm.quadrature / unit
            ),
            "",
            format!("{name} ({unit_name})"),
        )
        .series(Series::points("readings", readings))
        .series(Series::dashed(
            "fit D + I·cos(α+δ) + Q·sin(α+δ)",
            curve(dm, delta, unit),
        ));
        let residual = Chart::new(
            format!("{name} residuals: reading − fit"),
            "",
            format!("{name} residual ({res_unit_name})"),
        )
        .series(Series::points("residuals", residuals));
        [signal, residual]
    };
    let a = &solution.attitude;
    let name = std::path::Path::new(file)
        .file_name()
        .map_or_else(|| file.to_owned(), |n| n.to_string_lossy().into_owned());
    let mut panels = Panels::new(
        format!(
            "{name}: {} method, azimuth {:.4}°, pitch {:.4}°, roll {:.4}°",
            method.name(),
            a.azimuth / DEG,
            a.pitch / DEG,
            a.roll / DEG
        ),
        "platform angle α (encoder, °)",
    )
    .x_range(0.0, 360.0);
    for chart in channel(
        "gyro",
        |s| s.gyro,
        d.gyro,
        gyro_delta,
        (DEG_PER_HOUR, "°/h"),
        (DEG_PER_HOUR, "°/h"),
    )
    .into_iter()
    .chain(channel(
        "accel",
        |s| s.accel,
        d.accel,
        accel_delta,
        (MILLI_G, "mg"),
        (MICRO_G, "µg"),
    )) {
        panels.push(chart);
    }
    panels
}

/// 2 → "2nd", 3 → "3rd", 11 → "11th".
fn ordinal(n: usize) -> String {
    let suffix = match (n % 10, n % 100) {
        (_, 11..=13) => "th",
        (1, _) => "st",
        (2, _) => "nd",
        (3, _) => "rd",
        _ => "th",
    };
    format!("{n}{suffix}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use northfinder_core::model::Inputs;
    use northfinder_core::sensor::MAGIC_SKEW;
    use northfinder_core::{Attitude, Geometry, SensorAxis, Site};

    /// On a noise-free record the drawn fit is the readings: the convention of the sinusoid
    /// (phase α + δ, I on cos, Q on sin, D the mean) is the solver's, whatever the spin's
    /// direction and the sensors' azimuth offsets.
    #[test]
    fn the_fit_reproduces_a_noise_free_record() {
        let site = Site {
            latitude: 30.0 * DEG,
            height: 50.0,
        };
        let attitude = Attitude {
            azimuth: 60.0 * DEG,
            pitch: 1.5 * DEG,
            roll: -2.0 * DEG,
        };
        let geometry = Geometry {
            gyro: SensorAxis {
                skew: MAGIC_SKEW,
                azimuth_offset: 0.3,
            },
            accel: SensorAxis {
                skew: MAGIC_SKEW,
                azimuth_offset: -0.2,
            },
        };
        let inputs = Inputs::at(&site, &attitude);
        for (rate, method) in [(-6.0 * DEG, Method::Sine), (5.0 * DEG, Method::Paper)] {
            let samples: Vec<Sample> = (0..14_400)
                .map(|k| {
                    let t = f64::from(k) / 100.0;
                    let alpha = 200.0 * DEG + rate * t;
                    Sample {
                        time: t,
                        encoder: alpha.rem_euclid(TAU),
                        gyro: inputs.gyro(&geometry.gyro, alpha, rate),
                        accel: inputs.accel(&geometry.accel, alpha),
                    }
                })
                .collect();
            let record = Record::pair(samples, GyroOutput::Rate);
            let setup = northfinder_solve::Setup::new(site, geometry).unwrap();
            let solution = northfinder_solve::solve(&record, "test", &setup, method, Pairing::All)
                .unwrap()
                .solution;
            assert!((solution.attitude.azimuth / DEG - 60.0).abs() < 1e-3);
            let d = &solution.demodulation;
            let (mut gyro, mut accel) = (0f64, 0f64);
            for s in &rate_samples(&record).unwrap() {
                gyro = gyro.max((s.gyro - fit(&d.gyro, 0.3, s.encoder)).abs());
                accel = accel.max((s.accel - fit(&d.accel, -0.2, s.encoder)).abs());
            }
            // Signal amplitudes ~10 °/h and ~0.2 m/s².
            assert!(gyro < 1e-4 * DEG_PER_HOUR, "gyro residual {gyro} rad/s");
            assert!(accel < 1e-3 * MICRO_G, "accel residual {accel} m/s²");
            let panels = panels(
                "dir/test.csv",
                method,
                &solution,
                &record.samples(0, 0).collect::<Vec<_>>(),
                (0.3, -0.2),
                500,
            );
            let svg = panels.to_svg().unwrap();
            for text in [
                "test.csv",
                "every 29th of 14400 samples shown",
                "accel residual (µg)",
            ] {
                assert!(svg.contains(text), "{text:?}");
            }
        }
    }

    #[test]
    fn ordinals() {
        let o: Vec<String> = [1, 2, 3, 4, 11, 12, 13, 21, 22, 101, 111]
            .map(ordinal)
            .into();
        assert_eq!(
            o,
            [
                "1st", "2nd", "3rd", "4th", "11th", "12th", "13th", "21st", "22nd", "101st",
                "111th"
            ]
        );
    }
}
