//! [`Chart`]: one x–y plot of several series.

use crate::draw::{self, Frame};
use crate::{DataError, Error, Render};

/// How a series is drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Style {
    /// A solid line through the points, with a marker at each point (measured values).
    Line,
    /// A dashed line through the points, no markers (predictions, bounds, fits).
    Dashed,
    /// Markers only (samples, scatter).
    Points,
}

/// One labelled set of points on a [`Chart`].
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    pub(crate) label: String,
    pub(crate) points: Vec<(f64, f64)>,
    pub(crate) style: Style,
    pub(crate) colour: Option<usize>,
}

impl Series {
    /// A series of `points` (x, y), drawn in `style`, shown in the legend as `label` (an empty
    /// label leaves it out of the legend). Lines join the points in the order given.
    pub fn new(
        label: impl Into<String>,
        points: impl IntoIterator<Item = (f64, f64)>,
        style: Style,
    ) -> Self {
        Self {
            label: label.into(),
            points: points.into_iter().collect(),
            style,
            colour: None,
        }
    }

    /// Draws the series in the palette's colour `index` (cycling), so that related series (a
    /// measurement and its prediction) share one; by default a series takes its own place in
    /// the chart.
    pub fn colour(mut self, index: usize) -> Self {
        self.colour = Some(index);
        self
    }

    /// A solid line with markers ([`Style::Line`]).
    pub fn line(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::new(label, points, Style::Line)
    }

    /// A dashed line ([`Style::Dashed`]).
    pub fn dashed(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::new(label, points, Style::Dashed)
    }

    /// Markers only ([`Style::Points`]).
    pub fn points(label: impl Into<String>, points: impl IntoIterator<Item = (f64, f64)>) -> Self {
        Self::new(label, points, Style::Points)
    }
}

/// Histogram bars drawn behind a chart's series (used by [`crate::Histogram`]).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Bars {
    pub label: String,
    /// (left edge, right edge, count).
    pub bins: Vec<(f64, f64, f64)>,
}

/// An x–y chart: a title, axis labels (with their units), linear or logarithmic axes, and
/// several [`Series`] with a legend. Drawn at [`Chart::SIZE`]; the legend goes into a corner
/// that holds no data, or into headroom added above the data when every corner is taken.
///
/// Axis ranges follow the data (with a small margin) unless [`Chart::x_range`] sets x.
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    pub(crate) title: String,
    pub(crate) x_label: String,
    pub(crate) y_label: String,
    pub(crate) log_x: bool,
    pub(crate) log_y: bool,
    pub(crate) x_range: Option<(f64, f64)>,
    pub(crate) series: Vec<Series>,
    pub(crate) bars: Option<Bars>,
}

impl Chart {
    /// Image size of a chart, pixels (width, height).
    pub const SIZE: (u32, u32) = (800, 500);

    /// An empty chart titled `title`, its axes labelled `x_label` and `y_label` (put the unit in
    /// the label: `"duration (s)"`).
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            x_range: None,
            series: Vec::new(),
            bars: None,
        }
    }

    /// A logarithmic x axis (every x must then be > 0).
    pub fn log_x(mut self, on: bool) -> Self {
        self.log_x = on;
        self
    }

    /// A logarithmic y axis (every y must then be > 0).
    pub fn log_y(mut self, on: bool) -> Self {
        self.log_y = on;
        self
    }

    /// A fixed x axis range `low..high` instead of one that follows the data.
    pub fn x_range(mut self, low: f64, high: f64) -> Self {
        self.x_range = Some((low, high));
        self
    }

    /// Adds a series (builder style).
    pub fn series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a series.
    pub fn push(&mut self, series: Series) {
        self.series.push(series);
    }

    /// The chart's title.
    pub fn title(&self) -> &str {
        &self.title
    }

    outputs!("the chart", "The chart");

    /// Checks the data for drawing with the x axis logarithmic or not (`log_x`) and the x range
    /// `x_range`.
    pub(crate) fn check_with(
        &self,
        log_x: bool,
        x_range: Option<(f64, f64)>,
    ) -> Result<usize, DataError> {
        let mut count = 0;
        for s in &self.series {
            for (index, &(x, y)) in s.points.iter().enumerate() {
                if !(x.is_finite() && y.is_finite()) {
                    return Err(DataError::NonFinite {
                        series: s.label.clone(),
                        index,
                        x,
                        y,
                    });
                }
                for (on, axis, value) in [(log_x, "x", x), (self.log_y, "y", y)] {
                    if on && value <= 0.0 {
                        return Err(DataError::NotPositive {
                            series: s.label.clone(),
                            index,
                            axis,
                            value,
                        });
                    }
                }
            }
            count += s.points.len();
        }
        if let Some(bars) = &self.bars {
            count += bars.bins.len();
        }
        if let Some((low, high)) = x_range {
            if !(low.is_finite() && high.is_finite() && low < high && (!log_x || low > 0.0)) {
                return Err(DataError::BadRange { low, high });
            }
        }
        if count == 0 {
            return Err(DataError::Empty);
        }
        Ok(count)
    }

    /// [`Chart::check_with`] as an [`Error`] naming the chart.
    pub(crate) fn checked(&self, log_x: bool, x_range: Option<(f64, f64)>) -> Result<(), Error> {
        self.check_with(log_x, x_range)
            .map(|_| ())
            .map_err(|problem| Error::Data {
                path: None,
                chart: self.title.clone(),
                problem,
            })
    }
}

impl Render for Chart {
    fn size(&self) -> (u32, u32) {
        Self::SIZE
    }

    fn check(&self) -> Result<(), Error> {
        self.checked(self.log_x, self.x_range)
    }

    fn render<DB: plotters::prelude::DrawingBackend>(
        &self,
        area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), Error> {
        use plotters::prelude::*;
        area.fill(&WHITE).map_err(crate::draw_error)?;
        draw::chart(
            area,
            self,
            &Frame {
                caption_size: 22.0,
                x_desc: true,
                x_ticks: true,
                log_x: self.log_x,
                x_range: self.x_range,
                bottom_margin: 10,
                y_label_area: None,
            },
        )
    }
}
