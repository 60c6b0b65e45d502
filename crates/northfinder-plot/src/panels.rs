//! [`Panels`]: charts stacked vertically on one shared x axis.

use crate::chart::Chart;
use crate::draw::{self, Frame, X_LABEL_AREA};
use crate::{DataError, Error, Render};

/// Several [`Chart`]s stacked top to bottom on one shared x axis (one range, one x label, tick
/// labels under the bottom panel only), under a common title. Each panel keeps its own title
/// (shown small above it), y label, y scale, series and legend; the panels' own x labels, log-x
/// settings and x ranges are ignored in favour of the [`Panels`]' own.
#[derive(Clone, Debug, PartialEq)]
pub struct Panels {
    title: String,
    x_label: String,
    log_x: bool,
    x_range: Option<(f64, f64)>,
    panels: Vec<Chart>,
}

impl Panels {
    /// Image width, pixels.
    pub const WIDTH: u32 = 900;
    /// Height of each panel, pixels (the image is this times the panel count plus the title
    /// and the x axis).
    pub const PANEL_HEIGHT: u32 = 240;
    /// Height of the common title, pixels.
    const TITLE_HEIGHT: u32 = 44;

    /// No panels yet, titled `title`, the shared x axis labelled `x_label` (with its unit).
    pub fn new(title: impl Into<String>, x_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            log_x: false,
            x_range: None,
            panels: Vec::new(),
        }
    }

    /// A logarithmic shared x axis.
    pub fn log_x(mut self, on: bool) -> Self {
        self.log_x = on;
        self
    }

    /// A fixed shared x range `low..high` instead of one that spans every panel's data.
    pub fn x_range(mut self, low: f64, high: f64) -> Self {
        self.x_range = Some((low, high));
        self
    }

    /// Adds a panel below the others (builder style).
    pub fn panel(mut self, chart: Chart) -> Self {
        self.panels.push(chart);
        self
    }

    /// Adds a panel below the others.
    pub fn push(&mut self, chart: Chart) {
        self.panels.push(chart);
    }

    outputs!("the panels", "The panels");

    /// The shared x range: the fixed one, or the padded span of every panel's data.
    fn shared_x(&self) -> (f64, f64) {
        if let Some(r) = self.x_range {
            return r;
        }
        let (lo, hi) = self
            .panels
            .iter()
            .filter(|c| c.check_with(self.log_x, None).is_ok())
            .map(|c| draw::x_range(c, self.log_x, None))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), (a, b)| {
                (l.min(a), h.max(b))
            });
        (lo, hi)
    }
}

impl Render for Panels {
    fn size(&self) -> (u32, u32) {
        let n = self.panels.len().max(1) as u32;
        (
            Self::WIDTH,
            Self::TITLE_HEIGHT + n * Self::PANEL_HEIGHT + X_LABEL_AREA,
        )
    }

    fn check(&self) -> Result<(), Error> {
        let data = |chart: String, problem| Error::Data {
            path: None,
            chart,
            problem,
        };
        if self.panels.is_empty() {
            return Err(data(self.title.clone(), DataError::Empty));
        }
        for p in &self.panels {
            p.check_with(self.log_x, self.x_range)
                .map_err(|problem| data(format!("{} / {}", self.title, p.title), problem))?;
        }
        Ok(())
    }

    fn render<DB: plotters::prelude::DrawingBackend>(
        &self,
        area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), Error> {
        use plotters::prelude::*;
        area.fill(&WHITE).map_err(crate::draw_error)?;
        let (head, mut rest) = area.split_vertically(Self::TITLE_HEIGHT);
        head.draw(&Text::new(
            self.title.as_str(),
            (Self::WIDTH as i32 / 2, 12),
            TextStyle::from((crate::FONT_FAMILY, 22.0).into_font()).pos(
                plotters::style::text_anchor::Pos::new(
                    plotters::style::text_anchor::HPos::Center,
                    plotters::style::text_anchor::VPos::Top,
                ),
            ),
        ))
        .map_err(crate::draw_error)?;
        let x_range = Some(self.shared_x());
        let y_label_area = self.panels.iter().map(draw::y_label_area).max();
        let last = self.panels.len() - 1;
        for (i, panel) in self.panels.iter().enumerate() {
            let bottom = i == last;
            let here = if bottom {
                rest.clone()
            } else {
                let (here, below) = rest.split_vertically(Self::PANEL_HEIGHT);
                rest = below;
                here
            };
            let mut chart = panel.clone();
            chart.x_label.clone_from(&self.x_label);
            draw::chart(
                &here,
                &chart,
                &Frame {
                    caption_size: 16.0,
                    x_desc: bottom,
                    x_ticks: bottom,
                    log_x: self.log_x,
                    x_range,
                    bottom_margin: 2,
                    y_label_area,
                },
            )?;
        }
        Ok(())
    }
}
