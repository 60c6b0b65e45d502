//! [`Histogram`]: the distribution of a set of values, with its normal fit.

use crate::chart::{Bars, Chart, Series};
use crate::draw::Frame;
use crate::{DataError, Error, Render};

/// A histogram of values, with the normal density of their mean and standard deviation
/// overlaid (scaled to counts: n · bin width · pdf), its mean and σ in the legend.
///
/// The bin count is [`Histogram::bins`] if given, else the Freedman–Diaconis rule
/// (width 2·IQR·n^(−1/3)), or √n where the interquartile range is zero; at most 200 bins.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    title: String,
    x_label: String,
    values: Vec<f64>,
    bins: Option<usize>,
    normal_fit: bool,
    unit: String,
}

impl Histogram {
    /// Image size of a histogram, pixels (width, height).
    pub const SIZE: (u32, u32) = (800, 500);

    /// Most bins the automatic rule picks.
    pub const MAX_BINS: usize = 200;

    /// A histogram of `values` titled `title`, the x axis labelled `x_label` (with the unit:
    /// `"azimuth error (′)"`); the y axis counts values per bin.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        values: impl IntoIterator<Item = f64>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            values: values.into_iter().collect(),
            bins: None,
            normal_fit: true,
            unit: String::new(),
        }
    }

    /// A fixed number of bins (at least 1) instead of the automatic rule.
    pub fn bins(mut self, bins: usize) -> Self {
        self.bins = Some(bins);
        self
    }

    /// Whether to overlay the normal fit (on by default; it needs two or more distinct values).
    pub fn normal_fit(mut self, on: bool) -> Self {
        self.normal_fit = on;
        self
    }

    /// The unit written after the fit's mean and σ in the legend (`"′"`, `" µg"`); none by
    /// default.
    pub fn unit(mut self, unit: impl Into<String>) -> Self {
        self.unit = unit.into();
        self
    }

    /// The values' mean and sample standard deviation (n − 1), `None` for fewer than two.
    pub fn fit(&self) -> Option<(f64, f64)> {
        let n = self.values.len();
        if n < 2 {
            return None;
        }
        let mean = self.values.iter().sum::<f64>() / n as f64;
        let var = self.values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0);
        Some((mean, var.sqrt()))
    }

    /// The number of bins drawn.
    pub fn bin_count(&self) -> usize {
        if let Some(b) = self.bins {
            return b;
        }
        let n = self.values.len();
        if n == 0 {
            return 1;
        }
        let mut sorted = self.values.clone();
        sorted.sort_by(f64::total_cmp);
        let range = sorted[n - 1] - sorted[0];
        let sqrt = (n as f64).sqrt().ceil() as usize;
        let iqr = quantile(&sorted, 0.75) - quantile(&sorted, 0.25);
        let bins = if range > 0.0 && iqr > 0.0 {
            let width = 2.0 * iqr / (n as f64).cbrt();
            // A hair below, so that a ratio a rounding error above an integer does not add a bin.
            (range / width * (1.0 - 1e-12)).ceil() as usize
        } else if range > 0.0 {
            sqrt
        } else {
            1
        };
        bins.clamp(1, Self::MAX_BINS)
    }

    outputs!("the histogram", "The histogram");

    fn problem(&self) -> Option<DataError> {
        if self.values.is_empty() {
            return Some(DataError::Empty);
        }
        if self.bins == Some(0) {
            return Some(DataError::NoBins);
        }
        self.values
            .iter()
            .position(|v| !v.is_finite())
            .map(|index| DataError::NonFiniteValue {
                index,
                value: self.values[index],
            })
    }

    /// The chart the histogram is drawn as (bars and the fit's dashed curve).
    fn chart(&self) -> Chart {
        let n = self.values.len();
        let bins = self.bin_count();
        let (lo, hi) = self
            .values
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), &v| {
                (l.min(v), h.max(v))
            });
        let (lo, hi) = if hi > lo {
            (lo, hi)
        } else {
            let m = if lo == 0.0 { 0.5 } else { 0.05 * lo.abs() };
            (lo - m, hi + m)
        };
        let width = (hi - lo) / bins as f64;
        let mut counts = vec![0u64; bins];
        for v in &self.values {
            let k = (((v - lo) / width).floor() as usize).min(bins - 1);
            counts[k] += 1;
        }
        let mut chart = Chart::new(&self.title, &self.x_label, "count");
        chart.bars = Some(Bars {
            label: format!("{n} values, {bins} bins"),
            bins: counts
                .iter()
                .enumerate()
                .map(|(k, &c)| {
                    let l = lo + k as f64 * width;
                    (l, l + width, c as f64)
                })
                .collect(),
        });
        if let (true, Some((mean, std))) = (self.normal_fit, self.fit()) {
            if std > 0.0 {
                let scale = n as f64 * width / (std * (2.0 * std::f64::consts::PI).sqrt());
                let curve = (0..=200).map(|k| {
                    let x = lo + (hi - lo) * f64::from(k) / 200.0;
                    (x, scale * (-0.5 * ((x - mean) / std).powi(2)).exp())
                });
                chart.push(Series::dashed(
                    format!(
                        "normal fit: mean {}{u}, σ {}{u}",
                        sig(mean),
                        sig(std),
                        u = self.unit
                    ),
                    curve,
                ));
            }
        }
        chart
    }
}

/// Four significant digits, no trailing zeros.
fn sig(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    let d = (3.0 - v.abs().log10().floor()).clamp(0.0, 12.0) as usize;
    let text = format!("{v:.d$}");
    let text = if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text
    };
    if text == "-0" {
        "0".to_owned()
    } else {
        text
    }
}

/// The q-quantile of sorted values, linearly interpolated.
fn quantile(sorted: &[f64], q: f64) -> f64 {
    let pos = q * (sorted.len() - 1) as f64;
    let (i, f) = (pos.floor() as usize, pos.fract());
    let next = sorted[(i + 1).min(sorted.len() - 1)];
    sorted[i] + f * (next - sorted[i])
}

impl Render for Histogram {
    fn size(&self) -> (u32, u32) {
        Self::SIZE
    }

    fn check(&self) -> Result<(), Error> {
        match self.problem() {
            Some(problem) => Err(Error::Data {
                path: None,
                chart: self.title.clone(),
                problem,
            }),
            None => Ok(()),
        }
    }

    fn render<DB: plotters::prelude::DrawingBackend>(
        &self,
        area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), Error> {
        use plotters::prelude::*;
        area.fill(&WHITE).map_err(crate::draw_error)?;
        crate::draw::chart(
            area,
            &self.chart(),
            &Frame {
                caption_size: 22.0,
                x_desc: true,
                x_ticks: true,
                log_x: false,
                x_range: None,
                bottom_margin: 10,
                y_label_area: None,
            },
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn freedman_diaconis_bins() {
        // 1000 evenly spread values on [0, 1): IQR 0.5, width 2·0.5/10 = 0.1 → 10 bins.
        let h = Histogram::new("t", "x", (0..1000).map(|k| f64::from(k) / 1000.0));
        assert_eq!(h.bin_count(), 10);
        let same = Histogram::new("t", "x", [3.0; 5]);
        assert_eq!(same.bin_count(), 1);
        assert!(same.to_svg().is_ok());
    }

    #[test]
    fn fit_is_mean_and_sample_std() {
        let h = Histogram::new("t", "x", [1.0, 2.0, 3.0]);
        assert_eq!(h.fit(), Some((2.0, 1.0)));
        assert_eq!(sig(0.299_148), "0.2991");
        assert_eq!(sig(-1234.5678), "-1235");
    }
}
