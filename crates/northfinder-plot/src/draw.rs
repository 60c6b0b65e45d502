//! Drawing one chart into an area: ranges, axes, series, legend placement.

use plotters::coord::ranged1d::{
    AsRangedCoord, DefaultFormatting, KeyPointHint, Ranged, ValueFormatter,
};
use plotters::coord::Shift;
use plotters::prelude::*;

use crate::chart::{Chart, Style};
use crate::{draw_error, Error, FONT_FAMILY};

/// Series colours (colour-blind-friendly, in order).
const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(86, 180, 233),
    RGBColor(230, 159, 0),
];

/// Histogram bar fill.
const BAR: RGBColor = RGBColor(158, 202, 225);

/// Pixels left of the plot for the y axis label, besides the tick labels.
const Y_DESC_WIDTH: f64 = 36.0;
/// Pixels below the plot for the x tick labels and the x axis label.
pub(crate) const X_LABEL_AREA: u32 = 55;
/// Pixels around the chart.
const MARGIN: u32 = 12;
/// Legend text size, pixels.
const LEGEND_FONT: f64 = 15.0;

/// How a chart sits in its area.
pub(crate) struct Frame {
    /// Title font size, pixels.
    pub caption_size: f64,
    /// Draw the x axis label.
    pub x_desc: bool,
    /// Draw the x tick labels (the x label area is left out when false).
    pub x_ticks: bool,
    /// A logarithmic x axis.
    pub log_x: bool,
    /// A fixed x range.
    pub x_range: Option<(f64, f64)>,
    /// Pixels below the plot when there are no x tick labels.
    pub bottom_margin: u32,
    /// Pixels left of the plot for the y labels (the same for stacked panels, so that their
    /// plots line up); `None`: as the chart's own tick labels need.
    pub y_label_area: Option<u32>,
}

/// Pixels left of the plot that the y tick labels and the y axis label need: the widest of the
/// tick labels at the ends and the middle of the range (13-pixel text, ~0.62 em a digit).
pub(crate) fn y_label_area(chart: &Chart) -> u32 {
    let yr = y_range(chart);
    let f = tick_format(yr, chart.log_y);
    let mid = if chart.log_y {
        (yr.0 * yr.1).sqrt()
    } else {
        0.5 * (yr.0 + yr.1)
    };
    let chars = [yr.0, mid, yr.1]
        .iter()
        .map(|v| f(v).chars().count() + 1)
        .max()
        .unwrap_or(4);
    (Y_DESC_WIDTH + chars as f64 * 0.62 * 13.0).clamp(60.0, 140.0) as u32
}

/// The x range a chart's data spans, padded, or the fixed one.
pub(crate) fn x_range(chart: &Chart, log: bool, fixed: Option<(f64, f64)>) -> (f64, f64) {
    if let Some(r) = fixed {
        return r;
    }
    let xs = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.0))
        .chain(
            chart
                .bars
                .iter()
                .flat_map(|b| b.bins.iter().flat_map(|b| [b.0, b.1])),
        );
    let (lo, hi) = bounds(xs);
    if chart.bars.is_some() {
        // Bars fill the axis edge to edge.
        return if lo < hi { (lo, hi) } else { pad(lo, hi, log) };
    }
    pad(lo, hi, log)
}

/// The y range of a chart's data, padded (from zero for bars).
fn y_range(chart: &Chart) -> (f64, f64) {
    let ys = chart
        .series
        .iter()
        .flat_map(|s| s.points.iter().map(|p| p.1))
        .chain(chart.bars.iter().flat_map(|b| b.bins.iter().map(|b| b.2)));
    let (lo, hi) = bounds(ys);
    if chart.bars.is_some() {
        let hi = if hi > 0.0 { hi * 1.05 } else { 1.0 };
        return (0.0, hi);
    }
    pad(lo, hi, chart.log_y)
}

fn bounds(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
        (lo.min(v), hi.max(v))
    })
}

/// A margin of 4% of the span on each side (in log space on a log axis); a zero span is
/// widened around its value.
fn pad(lo: f64, hi: f64, log: bool) -> (f64, f64) {
    if log {
        let (l, h) = (lo.log10(), hi.log10());
        let (l, h) = if h > l {
            let m = 0.04 * (h - l);
            (l - m, h + m)
        } else {
            (l - 0.3, h + 0.3)
        };
        return (10f64.powf(l), 10f64.powf(h));
    }
    if hi > lo {
        let m = 0.04 * (hi - lo);
        (lo - m, hi + m)
    } else {
        let m = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        (lo - m, hi + m)
    }
}

/// Position in [0, 1] of `v` on an axis `range`.
fn normalise(v: f64, (lo, hi): (f64, f64), log: bool) -> f64 {
    if log {
        (v.log10() - lo.log10()) / (hi.log10() - lo.log10())
    } else {
        (v - lo) / (hi - lo)
    }
}

/// The inverse of [`normalise`].
fn denormalise(u: f64, (lo, hi): (f64, f64), log: bool) -> f64 {
    if log {
        10f64.powf(lo.log10() + u * (hi.log10() - lo.log10()))
    } else {
        lo + u * (hi - lo)
    }
}

/// A logarithmic axis (base 10) whose ticks are at 1–2–5-type steps within each decade, as
/// many as fit, or at evenly spaced round values when the range spans too little of a decade
/// for two such ticks.
#[derive(Clone, Debug)]
struct LogAxis {
    lo: f64,
    hi: f64,
}

impl LogAxis {
    fn new((lo, hi): (f64, f64)) -> Self {
        Self { lo, hi }
    }

    /// Ticks at mantissas `m` of every decade, within the range.
    fn at(&self, mantissas: &[f64]) -> Vec<f64> {
        let (first, last) = (
            self.lo.log10().floor() as i32,
            self.hi.log10().ceil() as i32,
        );
        let mut out = Vec::new();
        for e in first..=last {
            for m in mantissas {
                // 10^e as a literal power for negative e too (0.07, not 0.07000000000000001).
                let v = if e >= 0 {
                    m * 10f64.powi(e)
                } else {
                    m / 10f64.powi(-e)
                };
                if v >= self.lo * (1.0 - 1e-12) && v <= self.hi * (1.0 + 1e-12) {
                    out.push(v);
                }
            }
        }
        out
    }
}

impl Ranged for LogAxis {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        let u = normalise(*value, (self.lo, self.hi), true);
        limit.0 + (u * f64::from(limit.1 - limit.0)).round() as i32
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        let max = hint.max_num_points().max(1);
        let sets: [&[f64]; 5] = [
            &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0],
            &[1.0, 2.0, 3.0, 5.0],
            &[1.0, 2.0, 5.0],
            &[1.0, 3.0],
            &[1.0],
        ];
        for set in sets {
            let ticks = self.at(set);
            if ticks.len() <= max {
                if ticks.len() >= 2 {
                    return ticks;
                }
                // Too little of a decade: round values evenly spaced.
                return linear_ticks(self.lo, self.hi, max);
            }
        }
        // Many decades: every k-th.
        let decades = self.at(&[1.0]);
        let k = decades.len().div_ceil(max);
        decades
            .into_iter()
            .filter(|v| (v.log10().round() as i64).rem_euclid(k as i64) == 0)
            .collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.lo..self.hi
    }
}

/// At most `max` round values (1, 2 or 5 × 10ᵏ apart) within [lo, hi].
fn linear_ticks(lo: f64, hi: f64, max: usize) -> Vec<f64> {
    let raw = (hi - lo) / max as f64;
    let power = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .iter()
        .map(|m| m * power)
        .find(|&s| ((hi - lo) / s).floor() as usize <= max)
        .unwrap_or(10.0 * power);
    let first = (lo / step).ceil() as i64;
    let last = (hi / step).floor() as i64;
    (first..=last).map(|k| k as f64 * step).collect()
}

/// Tick label text for an axis over `range`: as many decimals as the tick spacing needs,
/// exponent notation for very large or very small magnitudes.
fn tick_format((lo, hi): (f64, f64), log: bool) -> impl Fn(&f64) -> String {
    let magnitude = lo.abs().max(hi.abs());
    let decimals = if log {
        None
    } else {
        let step = (hi - lo) / 20.0;
        Some((-step.log10()).ceil().clamp(0.0, 9.0) as usize)
    };
    move |v: &f64| {
        let v = *v;
        if v == 0.0 {
            return "0".to_owned();
        }
        if !(1e-3..1e6).contains(&magnitude) {
            return trim_exp(&format!("{v:.2e}"));
        }
        let text = match decimals {
            Some(d) => format!("{v:.d$}"),
            None => {
                // Log axis: three significant digits.
                let d = (2.0 - v.abs().log10().floor()).clamp(0.0, 9.0) as usize;
                format!("{v:.d$}")
            }
        };
        let text = trim_zeros(&text);
        if text == "-0" {
            "0".to_owned()
        } else {
            text
        }
    }
}

fn trim_zeros(text: &str) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_owned()
    } else {
        text.to_owned()
    }
}

fn trim_exp(text: &str) -> String {
    match text.split_once('e') {
        Some((m, e)) => format!("{}e{e}", trim_zeros(m)),
        None => text.to_owned(),
    }
}

/// Where the legend goes, and how much the y range must grow at the top to make room for it.
/// Picks a corner of the plot whose legend-sized box holds no data; if there is none, keeps the
/// upper right and returns the headroom (a fraction of the plot height) to add above the data.
fn legend_place(
    chart: &Chart,
    x: ((f64, f64), bool),
    y: ((f64, f64), bool),
    plot_px: (f64, f64),
) -> (SeriesLabelPosition, f64) {
    let labels: Vec<&str> = chart
        .series
        .iter()
        .map(|s| s.label.as_str())
        .chain(chart.bars.iter().map(|b| b.label.as_str()))
        .filter(|l| !l.is_empty())
        .collect();
    let longest = labels.iter().map(|l| l.chars().count()).max().unwrap_or(0) as f64;
    // Legend box: swatch, gap and text at ~0.6 em a character, plus the margin from the edge.
    let w = ((longest * 0.6 * LEGEND_FONT + 45.0 + 15.0) / plot_px.0).min(1.0);
    let h = ((labels.len() as f64 * (LEGEND_FONT + 6.0) + 20.0) / plot_px.1).min(1.0);
    // The data's positions in [0, 1]², lines sampled between their points.
    let mut at: Vec<(f64, f64)> = Vec::new();
    for s in &chart.series {
        let p: Vec<(f64, f64)> = s
            .points
            .iter()
            .map(|&(px, py)| (normalise(px, x.0, x.1), normalise(py, y.0, y.1)))
            .collect();
        at.extend(&p);
        if s.style != Style::Points {
            for pair in p.windows(2) {
                for k in 1..16 {
                    let t = f64::from(k) / 16.0;
                    at.push((
                        pair[0].0 + t * (pair[1].0 - pair[0].0),
                        pair[0].1 + t * (pair[1].1 - pair[0].1),
                    ));
                }
            }
        }
    }
    let bars: Vec<(f64, f64, f64)> = chart
        .bars
        .iter()
        .flat_map(|b| b.bins.iter())
        .map(|&(l, r, c)| {
            (
                normalise(l, x.0, x.1),
                normalise(r, x.0, x.1),
                normalise(c, y.0, y.1),
            )
        })
        .collect();
    let corners = [
        (SeriesLabelPosition::UpperRight, 1.0 - w, 1.0, 1.0 - h, 1.0),
        (SeriesLabelPosition::UpperLeft, 0.0, w, 1.0 - h, 1.0),
        (SeriesLabelPosition::LowerRight, 1.0 - w, 1.0, 0.0, h),
        (SeriesLabelPosition::LowerLeft, 0.0, w, 0.0, h),
    ];
    for (pos, x0, x1, y0, y1) in corners {
        let points_in = at
            .iter()
            .any(|&(u, v)| (x0..=x1).contains(&u) && (y0..=y1).contains(&v));
        // A bar covers [l, r] × [0, c].
        let bars_in = bars.iter().any(|&(l, r, c)| r >= x0 && l <= x1 && c >= y0);
        if !points_in && !bars_in {
            return (pos, 0.0);
        }
    }
    (SeriesLabelPosition::UpperRight, h.min(0.5))
}

/// Draws `chart` into `area` as `frame` says.
pub(crate) fn chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    frame: &Frame,
) -> Result<(), Error> {
    let xr = x_range(chart, frame.log_x, frame.x_range);
    let mut yr = y_range(chart);
    let (w, h) = area.dim_in_pixel();
    let y_area = frame.y_label_area.unwrap_or_else(|| y_label_area(chart));
    let below = if frame.x_ticks {
        X_LABEL_AREA
    } else {
        frame.bottom_margin
    };
    let plot_px = (
        f64::from(w.saturating_sub(y_area + 2 * MARGIN)).max(50.0),
        (f64::from(h) - 1.6 * frame.caption_size - f64::from(below + 2 * MARGIN)).max(50.0),
    );
    let has_legend = chart.series.iter().any(|s| !s.label.is_empty())
        || chart.bars.as_ref().is_some_and(|b| !b.label.is_empty());
    let mut position = SeriesLabelPosition::UpperRight;
    if has_legend {
        let (pos, headroom) = legend_place(chart, (xr, frame.log_x), (yr, chart.log_y), plot_px);
        position = pos;
        if headroom > 0.0 {
            // Stretch the top so that the data end below the legend.
            yr.1 = denormalise(1.0 / (1.0 - headroom), yr, chart.log_y);
        }
    }
    let x = |r: (f64, f64)| r.0..r.1;
    match (frame.log_x, chart.log_y) {
        (false, false) => draw_in(
            area,
            chart,
            frame,
            (position, y_area),
            x(xr),
            x(yr),
            (xr, yr),
        ),
        (true, false) => draw_in(
            area,
            chart,
            frame,
            (position, y_area),
            LogAxis::new(xr),
            x(yr),
            (xr, yr),
        ),
        (false, true) => draw_in(
            area,
            chart,
            frame,
            (position, y_area),
            x(xr),
            LogAxis::new(yr),
            (xr, yr),
        ),
        (true, true) => draw_in(
            area,
            chart,
            frame,
            (position, y_area),
            LogAxis::new(xr),
            LogAxis::new(yr),
            (xr, yr),
        ),
    }
}

#[allow(clippy::too_many_arguments)]
fn draw_in<DB, XS, YS>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    frame: &Frame,
    (position, y_area): (SeriesLabelPosition, u32),
    xs: XS,
    ys: YS,
    (xr, yr): ((f64, f64), (f64, f64)),
) -> Result<(), Error>
where
    DB: DrawingBackend,
    XS: AsRangedCoord<Value = f64>,
    YS: AsRangedCoord<Value = f64>,
    XS::CoordDescType: ValueFormatter<f64>,
    YS::CoordDescType: ValueFormatter<f64>,
{
    let mut builder = ChartBuilder::on(area);
    builder
        .margin(MARGIN)
        .caption(&chart.title, (FONT_FAMILY, frame.caption_size).into_font())
        .y_label_area_size(y_area);
    if frame.x_ticks {
        builder.x_label_area_size(X_LABEL_AREA);
    } else {
        builder.margin_bottom(frame.bottom_margin);
    }
    let mut ctx = builder.build_cartesian_2d(xs, ys).map_err(draw_error)?;
    let fx = tick_format(xr, frame.log_x);
    let fy = tick_format(yr, chart.log_y);
    let mut mesh = ctx.configure_mesh();
    mesh.label_style((FONT_FAMILY, 13.0).into_font())
        .axis_desc_style((FONT_FAMILY, 15.0).into_font())
        .x_label_formatter(&fx)
        .y_label_formatter(&fy)
        .x_labels(10)
        .y_labels(8)
        .bold_line_style(BLACK.mix(0.12))
        .light_line_style(BLACK.mix(0.04))
        .y_desc(chart.y_label.as_str());
    if frame.x_desc && frame.x_ticks {
        mesh.x_desc(chart.x_label.as_str());
    }
    mesh.draw().map_err(draw_error)?;

    let mut legend = false;
    if let Some(bars) = &chart.bars {
        let fill = BAR.filled();
        let edge = RGBColor(70, 130, 180).stroke_width(1);
        let drawn = ctx
            .draw_series(
                bars.bins
                    .iter()
                    .map(move |&(l, r, c)| Rectangle::new([(l, 0.0), (r, c)], fill)),
            )
            .map_err(draw_error)?;
        if !bars.label.is_empty() {
            legend = true;
            drawn
                .label(bars.label.as_str())
                .legend(move |(x, y)| Rectangle::new([(x, y - 6), (x + 20, y + 6)], BAR.filled()));
        }
        ctx.draw_series(
            bars.bins
                .iter()
                .map(move |&(l, r, c)| Rectangle::new([(l, 0.0), (r, c)], edge)),
        )
        .map_err(draw_error)?;
    }
    for (i, s) in chart.series.iter().enumerate() {
        let colour = PALETTE[s.colour.unwrap_or(i) % PALETTE.len()];
        let line = colour.stroke_width(2);
        let pts = s.points.iter().copied();
        let drawn = match s.style {
            Style::Line => ctx
                .draw_series(LineSeries::new(pts, line).point_size(3))
                .map_err(draw_error)?,
            Style::Dashed => ctx
                .draw_series(DashedLineSeries::new(pts, 8, 5, line))
                .map_err(draw_error)?,
            Style::Points => ctx
                .draw_series(pts.map(|p| Circle::new(p, 2, colour.filled())))
                .map_err(draw_error)?,
        };
        if s.label.is_empty() {
            continue;
        }
        legend = true;
        let drawn = drawn.label(s.label.as_str());
        match s.style {
            Style::Line => drawn.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (20, 0)], line)
                    + Circle::new((10, 0), 3, colour.filled())
            }),
            Style::Dashed => drawn.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (7, 0)], line)
                    + PathElement::new(vec![(12, 0), (20, 0)], line)
            }),
            Style::Points => drawn.legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + Circle::new((5, 0), 2, colour.filled())
                    + Circle::new((15, 0), 2, colour.filled())
            }),
        };
    }
    if legend {
        ctx.configure_series_labels()
            .position(position)
            .margin(10)
            .legend_area_size(25)
            .label_font((FONT_FAMILY, LEGEND_FONT).into_font())
            .background_style(WHITE.mix(0.9))
            .border_style(BLACK.mix(0.4))
            .draw()
            .map_err(draw_error)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_use_the_spacing_decimals() {
        let f = tick_format((0.0, 360.0), false);
        assert_eq!(f(&45.0), "45");
        let f = tick_format((9995.0, 10005.0), false);
        assert_eq!(f(&10000.5), "10000.5");
        let f = tick_format((-0.01, 0.01), false);
        assert_eq!(f(&0.005), "0.005");
        let f = tick_format((1e-6, 1e-4), true);
        assert_eq!(f(&1e-5), "1e-5");
        let axis = LogAxis::new((36.0, 1200.0));
        assert_eq!(
            axis.key_points(10usize),
            vec![50.0, 100.0, 200.0, 300.0, 500.0, 1000.0]
        );
        assert_eq!(
            LogAxis::new((0.07, 0.33)).key_points(8usize),
            vec![0.07, 0.08, 0.09, 0.1, 0.2, 0.3]
        );
        assert_eq!(
            LogAxis::new((0.1, 0.15)).key_points(8usize).len(),
            6 // 0.1, 0.11, … 0.15
        );
        // Every other decade: 1e-8, 1e-6, … 1e8.
        assert_eq!(LogAxis::new((1e-9, 1e9)).key_points(10usize).len(), 9);
        let f = tick_format((0.1, 100.0), true);
        assert_eq!(f(&0.2), "0.2");
        assert_eq!(f(&50.0), "50");
    }

    #[test]
    fn padding_widens_a_zero_span() {
        assert_eq!(pad(2.0, 2.0, false), (1.8, 2.2));
        let (lo, hi) = pad(10.0, 10.0, true);
        assert!(lo < 10.0 && hi > 10.0);
    }
}
