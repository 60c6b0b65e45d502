//! # northfinder-plot
//!
//! Small, domain-neutral plots for reports: a line/point [`Chart`], a [`Histogram`] with its
//! normal fit, and [`Panels`] (charts stacked vertically on one shared x axis). Each is written
//! as SVG or PNG, the format chosen by the path's extension (`.svg` or `.png`, any case), or
//! rendered to an SVG string for inlining into an HTML page.
//!
//! No system library is used: text is laid out and rasterised by `ab_glyph` with the DejaVu Sans
//! font embedded in this crate (`fonts/`, Bitstream Vera licence), so PNG output never looks for
//! system fonts. SVG output emits `<text>` elements with `font-family="DejaVu Sans, sans-serif"`:
//! a viewer draws them with its own fonts, nothing is needed at render time.
//!
//! Axis labels carry their units (`"duration (s)"`, `"azimuth error σ (′)"`). Data are checked
//! before anything is drawn: nothing to plot, a non-finite value, or a non-positive value on a
//! logarithmic axis is a [`DataError`], never a panic.
//!
//! ```no_run
//! use northfinder_plot::{Chart, Series};
//!
//! let chart = Chart::new("Azimuth error against duration", "duration (s)", "azimuth error σ (′)")
//!     .log_x(true)
//!     .log_y(true)
//!     .series(Series::line("Monte Carlo", vec![(72.0, 0.30), (144.0, 0.21), (288.0, 0.15)]))
//!     .series(Series::dashed("Cramér–Rao bound", vec![(72.0, 0.27), (288.0, 0.135)]));
//! chart.write("sigma.svg")?;
//! # Ok::<(), northfinder_plot::Error>(())
//! ```
#![warn(missing_docs)]

/// A figure type's three outputs, `write`, `to_svg` and `to_png` (one home for them; `$the`
/// and `$The` name the figure in their docs), over its [`Render`].
macro_rules! outputs {
    ($the:literal, $The:literal) => {
        #[doc = concat!("Writes ", $the, " to `path`: SVG or PNG as its extension says.")]
        pub fn write(&self, path: impl AsRef<std::path::Path>) -> Result<(), crate::Error> {
            crate::write(self, path.as_ref())
        }

        #[doc = concat!($The, " as an SVG document (for inlining into HTML).")]
        pub fn to_svg(&self) -> Result<String, crate::Error> {
            crate::to_svg(self)
        }

        #[doc = concat!($The, " as the bytes of a PNG file.")]
        pub fn to_png(&self) -> Result<Vec<u8>, crate::Error> {
            crate::to_png(self)
        }
    };
}

mod chart;
mod draw;
mod histogram;
mod panels;

use std::path::{Path, PathBuf};

pub use chart::{Chart, Series, Style};
pub use histogram::Histogram;
pub use panels::Panels;

/// The font family the plots are drawn with; registered with plotters under this name (and as
/// `sans-serif`, plotters' default) from the embedded font, and written as is into SVG.
pub const FONT_FAMILY: &str = "DejaVu Sans, sans-serif";

/// The embedded font: DejaVu Sans (fonts/LICENSE-DejaVu.txt).
static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");

/// Registers the embedded font with plotters, once.
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        use plotters::style::{register_font, FontStyle};
        for name in [FONT_FAMILY, "sans-serif"] {
            for style in [FontStyle::Normal, FontStyle::Bold] {
                // The font is a fixed, known-good file: it cannot fail to parse.
                if register_font(name, style, FONT).is_err() {
                    unreachable!("the embedded font does not parse");
                }
            }
        }
    });
}

/// An image format, from a path's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Format {
    /// Scalable vector graphics (`.svg`).
    Svg,
    /// Portable network graphics (`.png`).
    Png,
}

impl Format {
    /// The format a path names by its extension (`.svg` or `.png`, any case).
    pub fn of_path(path: &Path) -> Result<Self, Error> {
        match path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref()
        {
            Some("svg") => Ok(Self::Svg),
            Some("png") => Ok(Self::Png),
            _ => Err(Error::UnknownFormat {
                path: path.to_owned(),
            }),
        }
    }
}

/// Why data cannot be plotted.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum DataError {
    /// No series has a point (or the histogram has no value).
    #[error("nothing to plot (no data points)")]
    Empty,
    /// A point (or value) is NaN or infinite.
    #[error("series `{series}`, point {index}: not finite ({x}, {y})")]
    NonFinite {
        /// The series' label.
        series: String,
        /// 0-based index of the point in its series.
        index: usize,
        /// The point's x.
        x: f64,
        /// The point's y.
        y: f64,
    },
    /// A histogram's value is NaN or infinite.
    #[error("value {index} is not finite ({value})")]
    NonFiniteValue {
        /// 0-based index of the value.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A value on a logarithmic axis is zero or negative.
    #[error("series `{series}`, point {index}: {axis} = {value} cannot be shown on a logarithmic {axis} axis (it needs values > 0)")]
    NotPositive {
        /// The series' label.
        series: String,
        /// 0-based index of the point in its series.
        index: usize,
        /// `"x"` or `"y"`.
        axis: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An explicit axis range is empty, reversed, non-finite, or non-positive on a log axis.
    #[error("x range {low}..{high} is not usable (needs finite low < high, and low > 0 on a logarithmic axis)")]
    BadRange {
        /// Low end.
        low: f64,
        /// High end.
        high: f64,
    },
    /// A histogram asked for zero bins.
    #[error("a histogram needs at least one bin")]
    NoBins,
}

/// An error while plotting.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The output path's extension names no supported format.
    #[error("cannot plot to `{}`: unknown image format (the file name must end in .svg or .png)", path.display())]
    UnknownFormat {
        /// The path.
        path: PathBuf,
    },
    /// The data cannot be plotted.
    #[error("{}chart `{chart}`: {problem}", path.as_ref().map(|p| format!("cannot plot to `{}`: ", p.display())).unwrap_or_default())]
    Data {
        /// The output path, when writing to a file.
        path: Option<PathBuf>,
        /// The chart's title.
        chart: String,
        /// What is wrong.
        problem: DataError,
    },
    /// Drawing failed inside the plotting library.
    #[error("{}drawing failed: {message}", path.as_ref().map(|p| format!("cannot plot to `{}`: ", p.display())).unwrap_or_default())]
    Draw {
        /// The output path, when writing to a file.
        path: Option<PathBuf>,
        /// The library's message.
        message: String,
    },
    /// The file cannot be written.
    #[error("cannot write plot `{}`: {source}", path.display())]
    Io {
        /// The path.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
}

impl Error {
    /// The same error, naming the output path.
    fn at(self, at: &Path) -> Self {
        match self {
            Error::Data { chart, problem, .. } => Error::Data {
                path: Some(at.to_owned()),
                chart,
                problem,
            },
            Error::Draw { message, .. } => Error::Draw {
                path: Some(at.to_owned()),
                message,
            },
            other => other,
        }
    }
}

/// Something that renders into an image of a fixed size.
pub(crate) trait Render {
    /// Width and height, pixels.
    fn size(&self) -> (u32, u32);
    /// Checks the data, then draws onto `area`.
    fn render<DB: plotters::prelude::DrawingBackend>(
        &self,
        area: &plotters::prelude::DrawingArea<DB, plotters::coord::Shift>,
    ) -> Result<(), Error>;
    /// Checks the data without drawing.
    fn check(&self) -> Result<(), Error>;
}

/// Renders to an SVG document.
pub(crate) fn to_svg(item: &impl Render) -> Result<String, Error> {
    use plotters::prelude::*;
    register_font();
    item.check()?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, item.size()).into_drawing_area();
        item.render(&root)?;
        root.present().map_err(draw_error)?;
    }
    Ok(out)
}

/// Renders to a PNG file's bytes (8-bit RGB).
pub(crate) fn to_png(item: &impl Render) -> Result<Vec<u8>, Error> {
    use plotters::prelude::*;
    register_font();
    item.check()?;
    let (w, h) = item.size();
    let mut pixels = vec![0u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
        item.render(&root)?;
        root.present().map_err(draw_error)?;
    }
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, w, h);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder
        .write_header()
        .and_then(|mut writer| writer.write_image_data(&pixels))
        .map_err(|e| Error::Draw {
            path: None,
            message: format!("PNG encoding: {e}"),
        })?;
    Ok(bytes)
}

/// Writes to `path` in the format its extension names, whole or not at all: into a temporary
/// file beside it, renamed over it (a reader never sees a part, a failure leaves the old file).
pub(crate) fn write(item: &impl Render, path: &Path) -> Result<(), Error> {
    use std::io::Write;
    let bytes = match Format::of_path(path)? {
        Format::Svg => to_svg(item).map(String::into_bytes),
        Format::Png => to_png(item),
    }
    .map_err(|e| e.at(path))?;
    let io = |source| Error::Io {
        path: path.to_owned(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let mut file = tempfile::NamedTempFile::new_in(dir).map_err(io)?;
    file.write_all(&bytes).map_err(io)?;
    file.as_file().sync_all().map_err(io)?;
    file.persist(path).map_err(|e| io(e.error))?;
    Ok(())
}

/// A plotters drawing error as ours.
pub(crate) fn draw_error<E: std::error::Error + Send + Sync>(
    e: plotters::drawing::DrawingAreaErrorKind<E>,
) -> Error {
    Error::Draw {
        path: None,
        message: e.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chart() -> Chart {
        Chart::new(
            "Azimuth error against duration",
            "duration (s)",
            "azimuth error σ (′)",
        )
        .series(Series::line(
            "Monte Carlo",
            [(72.0, 0.30), (144.0, 0.21), (288.0, 0.15), (576.0, 0.105)],
        ))
        .series(Series::dashed(
            "Cramér–Rao bound",
            [(72.0, 0.27), (576.0, 0.0955)],
        ))
        .series(Series::points("single runs", [(72.0, 0.5), (288.0, 0.1)]))
    }

    fn panels() -> Panels {
        let wave: Vec<(f64, f64)> = (0..=360)
            .map(|d| (f64::from(d), 10.0 * f64::from(d).to_radians().cos()))
            .collect();
        Panels::new("Signals against platform angle", "platform angle (°)")
            .x_range(0.0, 360.0)
            .panel(
                Chart::new("gyro", "", "gyro (°/h)")
                    .series(Series::points("samples", wave.iter().copied()))
                    .series(Series::new("fit", wave.iter().copied(), Style::Line)),
            )
            .panel(
                Chart::new("gyro residuals", "", "residual (°/h)").series(Series::points(
                    "residual",
                    wave.iter().map(|p| (p.0, 0.01 * p.1)),
                )),
            )
    }

    /// Width and height from a PNG's IHDR chunk, after checking the signature.
    fn png_size(bytes: &[u8]) -> (u32, u32) {
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
        assert_eq!(&bytes[12..16], b"IHDR");
        let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
        (be(&bytes[16..20]), be(&bytes[20..24]))
    }

    /// Series given one colour share it; otherwise each takes its place's (the palette's first
    /// two colours are #0072B2 and #D55E00).
    #[test]
    fn series_share_a_colour_when_asked() {
        let two = |second: Series| {
            Chart::new("t", "x (s)", "y (′)")
                .series(Series::line("a", [(1.0, 1.0), (2.0, 2.0)]))
                .series(second)
                .to_svg()
                .unwrap()
                .to_uppercase()
        };
        let own = two(Series::dashed("b", [(1.0, 1.5), (2.0, 2.5)]));
        assert!(
            own.contains("#D55E00"),
            "the second series takes the second colour"
        );
        let shared = two(Series::dashed("b", [(1.0, 1.5), (2.0, 2.5)]).colour(0));
        assert!(
            !shared.contains("#D55E00"),
            "the shared colour replaces the second"
        );
        assert!(shared.contains("#0072B2"));
    }

    #[test]
    fn svg_holds_title_labels_and_legend() {
        let svg = chart().log_x(true).log_y(true).to_svg().unwrap();
        assert!(svg.starts_with("<svg"));
        for text in [
            "Azimuth error against duration",
            "duration (s)",
            "azimuth error σ (′)",
            "Monte Carlo",
            "Cramér–Rao bound",
            "single runs",
            "font-family=\"DejaVu Sans, sans-serif\"",
        ] {
            assert!(svg.contains(text), "SVG lacks {text:?}");
        }
        let svg = panels().to_svg().unwrap();
        for text in [
            "Signals against platform angle",
            "platform angle (°)",
            "gyro (°/h)",
            "residual (°/h)",
        ] {
            assert!(svg.contains(text), "SVG lacks {text:?}");
        }
        let h = Histogram::new(
            "Azimuth errors",
            "azimuth error (′)",
            [0.1, -0.2, 0.3, 0.05, -0.1],
        );
        let svg = h.to_svg().unwrap();
        for text in [
            "Azimuth errors",
            "azimuth error (′)",
            "count",
            "normal fit: mean 0.03, σ 0.1924",
        ] {
            assert!(svg.contains(text), "SVG lacks {text:?}");
        }
    }

    #[test]
    fn png_is_a_png_of_the_right_size() {
        assert_eq!(png_size(&chart().to_png().unwrap()), Chart::SIZE);
        let h = Histogram::new("h", "x (m)", (0..100).map(|k| f64::from(k % 17)));
        assert_eq!(png_size(&h.to_png().unwrap()), Histogram::SIZE);
        let p = png_size(&panels().to_png().unwrap());
        assert_eq!(p.0, Panels::WIDTH);
        assert!(p.1 > 2 * Panels::PANEL_HEIGHT);
    }

    #[test]
    fn files_by_extension() {
        let dir = tempfile::tempdir().unwrap();
        let svg = dir.path().join("c.SVG");
        let png = dir.path().join("c.png");
        chart().write(&svg).unwrap();
        chart().write(&png).unwrap();
        assert!(std::fs::read_to_string(&svg)
            .unwrap()
            .contains("duration (s)"));
        png_size(&std::fs::read(&png).unwrap());
        let jpg = dir.path().join("c.jpg");
        let e = chart().write(&jpg).unwrap_err();
        assert!(matches!(e, Error::UnknownFormat { .. }));
        let text = e.to_string();
        assert!(
            text.contains("c.jpg") && text.contains(".svg or .png"),
            "{text}"
        );
        assert!(!jpg.exists());
        let e = chart().write(dir.path().join("none")).unwrap_err();
        assert!(matches!(e, Error::UnknownFormat { .. }));
        let missing = dir.path().join("no/such/dir/c.svg");
        let e = chart().write(&missing).unwrap_err();
        assert!(
            matches!(e, Error::Io { .. }) && e.to_string().contains("no/such/dir"),
            "{e}"
        );
    }

    #[test]
    fn log_axis_refuses_non_positive_values() {
        let c = Chart::new("t", "x (s)", "y (m)")
            .log_y(true)
            .series(Series::line("a", [(1.0, 2.0), (2.0, 0.0)]));
        let e = c.to_svg().unwrap_err();
        match &e {
            Error::Data {
                problem:
                    DataError::NotPositive {
                        series,
                        index,
                        axis,
                        value,
                    },
                ..
            } => {
                assert_eq!((series.as_str(), *index, *axis, *value), ("a", 1, "y", 0.0));
            }
            other => panic!("{other:?}"),
        }
        assert!(e.to_string().contains("logarithmic y axis"), "{e}");
        let c = Chart::new("t", "x (s)", "y (m)")
            .log_x(true)
            .series(Series::line("a", [(-1.0, 2.0)]));
        let e = c.write("out.png").unwrap_err();
        assert!(
            e.to_string().contains("out.png") && e.to_string().contains("x = -1"),
            "{e}"
        );
        let p = panels().log_x(true);
        assert!(matches!(
            p.to_svg(),
            Err(Error::Data {
                problem: DataError::NotPositive { .. },
                ..
            })
        ));
        let c = chart().x_range(5.0, 1.0);
        assert!(matches!(
            c.to_svg(),
            Err(Error::Data {
                problem: DataError::BadRange { .. },
                ..
            })
        ));
    }

    #[test]
    fn empty_and_non_finite_data_are_errors() {
        let empty = Chart::new("empty", "x (s)", "y (m)").series(Series::line("a", []));
        let e = empty.to_svg().unwrap_err();
        assert!(matches!(
            e,
            Error::Data {
                problem: DataError::Empty,
                ..
            }
        ));
        assert!(e.to_string().contains("empty") && e.to_string().contains("nothing to plot"));
        let nan = Chart::new("nan", "x", "y").series(Series::points("p", [(1.0, f64::NAN)]));
        assert!(matches!(
            nan.to_png(),
            Err(Error::Data {
                problem: DataError::NonFinite { index: 0, .. },
                ..
            })
        ));
        assert!(matches!(
            Histogram::new("h", "x", []).to_svg(),
            Err(Error::Data {
                problem: DataError::Empty,
                ..
            })
        ));
        assert!(matches!(
            Histogram::new("h", "x", [1.0, f64::INFINITY]).to_svg(),
            Err(Error::Data {
                problem: DataError::NonFiniteValue { index: 1, .. },
                ..
            })
        ));
        assert!(matches!(
            Histogram::new("h", "x", [1.0]).bins(0).to_svg(),
            Err(Error::Data {
                problem: DataError::NoBins,
                ..
            })
        ));
        assert!(matches!(
            Panels::new("p", "x").to_svg(),
            Err(Error::Data {
                problem: DataError::Empty,
                ..
            })
        ));
        // One value, one series of one point: drawn, not refused.
        Histogram::new("h", "x", [1.0]).to_png().unwrap();
        Chart::new("c", "x", "y")
            .series(Series::line("a", [(1.0, 1.0)]))
            .to_png()
            .unwrap();
    }
}
