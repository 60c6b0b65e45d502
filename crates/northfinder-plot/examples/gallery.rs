//! Writes one chart, one histogram and one panel stack, as SVG and PNG, into a folder:
//! `cargo run -p northfinder-plot --example gallery -- DIR`.

use northfinder_plot::{Chart, Histogram, Panels, Series};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = std::path::PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| ".".into()));
    // σ ∝ 1/√T, a Monte Carlo a little above the bound.
    let durations = [36.0, 72.0, 144.0, 288.0, 576.0, 1152.0];
    let bound = |t: f64| 0.269 * (72.0 / t).sqrt();
    let chart = Chart::new(
        "Azimuth σ against duration",
        "duration (s)",
        "azimuth error σ (′)",
    )
    .log_x(true)
    .log_y(true)
    .series(Series::line(
        "Monte Carlo (paper method)",
        durations
            .iter()
            .map(|&t| (t, 1.11 * bound(t) * (1.0 + 0.02 * (t / 100.0).sin()))),
    ))
    .series(Series::dashed(
        "Cramér–Rao bound",
        durations.iter().map(|&t| (t, bound(t))),
    ));
    // A deterministic, roughly normal sample: sums of 12 uniform-ish values.
    let mut state = 12345u64;
    let mut uniform = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let values: Vec<f64> = (0..1000)
        .map(|_| 0.3 * ((0..12).map(|_| uniform()).sum::<f64>() - 6.0))
        .collect();
    let histogram = Histogram::new("Azimuth errors, 1000 trials", "azimuth error (′)", values);
    let angle: Vec<f64> = (0..720).map(|k| f64::from(k) * 0.5).collect();
    let fit = |a: f64| 10.0 + 3.0 * a.to_radians().cos() - 2.0 * a.to_radians().sin();
    let noisy: Vec<(f64, f64)> = angle
        .iter()
        .map(|&a| (a, fit(a) + 0.4 * (uniform() - 0.5)))
        .collect();
    let panels = Panels::new("Signals against platform angle", "platform angle (°)")
        .x_range(0.0, 360.0)
        .panel(
            Chart::new("gyro", "", "gyro (°/h)")
                .series(Series::points("samples", noisy.iter().copied()))
                .series(Series::dashed("fit", angle.iter().map(|&a| (a, fit(a))))),
        )
        .panel(
            Chart::new("gyro residuals", "", "residual (°/h)").series(Series::points(
                "sample − fit",
                noisy.iter().map(|&(a, g)| (a, g - fit(a))),
            )),
        );
    for ext in ["svg", "png"] {
        chart.write(dir.join(format!("chart.{ext}")))?;
        histogram.write(dir.join(format!("histogram.{ext}")))?;
        panels.write(dir.join(format!("panels.{ext}")))?;
    }
    Ok(())
}
