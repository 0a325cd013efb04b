//! Plain data types shared by all charts (series, bands, sizes, formats) and
//! the [`Figure`] enum that renders any chart kind to PNG and SVG.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::bar_chart::BarChart;
use crate::color::Rgb;
use crate::error::{Error, Result};
use crate::line_chart::LineChart;
use crate::render::{self, Draw};
use crate::style::method_color;
use crate::trajectory::TrajectoryPlot;

/// Output image format.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Format {
    /// Raster PNG (text rasterised with the embedded DejaVu Sans).
    Png,
    /// Vector SVG (text kept as `<text>` elements, family `sans-serif`).
    Svg,
}

impl Format {
    /// File extension without the dot: `"png"` or `"svg"`.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Png => "png",
            Format::Svg => "svg",
        }
    }

    /// The format matching a path's extension (case-insensitive), if any.
    pub fn from_path(path: &Path) -> Option<Format> {
        let ext = path.extension()?.to_str()?.to_ascii_lowercase();
        match ext.as_str() {
            "png" => Some(Format::Png),
            "svg" => Some(Format::Svg),
            _ => None,
        }
    }
}

/// Image size in pixels (SVG uses it as its user-unit size).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Size {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
}

impl Size {
    /// Largest accepted side length.
    pub const MAX_SIDE: u32 = 16_384;

    /// Builds a size.
    pub const fn new(width: u32, height: u32) -> Self {
        Size { width, height }
    }

    pub(crate) fn validate(self) -> Result<()> {
        let ok = |v: u32| (1..=Self::MAX_SIDE).contains(&v);
        if ok(self.width) && ok(self.height) {
            Ok(())
        } else {
            Err(Error::InvalidSize {
                width: self.width,
                height: self.height,
            })
        }
    }
}

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum SeriesStyle {
    /// Solid line.
    #[default]
    Solid,
    /// Dashed line (e.g. a closed-form reference).
    Dashed,
    /// Markers only, no line.
    Markers,
    /// Solid line with a marker at every point (e.g. sparse sweep curves).
    LineMarkers,
    /// Small points, no line: for methods that output an independent
    /// position per epoch (PiDR, MoRPI-PINN), whose points must not be
    /// joined into spikes. Drawn below the line series.
    Points,
    /// Small points joined by a thin translucent line, for pointwise
    /// outputs whose order still matters.
    PointsLine,
}

impl SeriesStyle {
    /// Whether the style draws independent points (no full-weight line).
    pub fn is_pointwise(self) -> bool {
        matches!(self, SeriesStyle::Points | SeriesStyle::PointsLine)
    }
}

/// One named curve. The colour comes from [`method_color`] of the name
/// unless `color` overrides it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Series {
    /// Legend text and colour key (usually the method name).
    pub name: String,
    /// X values (for trajectories: East in metres).
    pub x: Vec<f64>,
    /// Y values, same length as `x` (for trajectories: North in metres).
    pub y: Vec<f64>,
    /// Line / marker style.
    pub style: SeriesStyle,
    /// Explicit colour instead of the per-method palette.
    pub color: Option<Rgb>,
}

impl Series {
    /// A solid series.
    pub fn new(name: impl Into<String>, x: Vec<f64>, y: Vec<f64>) -> Self {
        Series {
            name: name.into(),
            x,
            y,
            style: SeriesStyle::Solid,
            color: None,
        }
    }

    /// A solid series from `(x, y)` pairs.
    pub fn from_points(name: impl Into<String>, points: &[(f64, f64)]) -> Self {
        let (x, y) = points.iter().copied().unzip();
        Series::new(name, x, y)
    }

    /// Sets the style.
    pub fn with_style(mut self, style: SeriesStyle) -> Self {
        self.style = style;
        self
    }

    /// Marks the series as pointwise (independent outputs per epoch): drawn
    /// as small points, [`SeriesStyle::Points`].
    pub fn pointwise(self) -> Self {
        self.with_style(SeriesStyle::Points)
    }

    /// Overrides the palette colour.
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }

    /// The report-wide colour of this series (a figure may pick another
    /// palette colour when two of its series would look alike; see
    /// [`crate::figure_colors`]).
    pub fn resolved_color(&self) -> Rgb {
        self.color.unwrap_or_else(|| method_color(&self.name))
    }
}

/// A confidence band drawn as a translucent area between `lower` and
/// `upper`. Give it the same `name` as the series it belongs to so it shares
/// that series' colour; bands get no legend entry of their own.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Colour key (normally the name of the matching series).
    pub name: String,
    /// X values.
    pub x: Vec<f64>,
    /// Lower bound per x.
    pub lower: Vec<f64>,
    /// Upper bound per x (must be >= `lower`).
    pub upper: Vec<f64>,
    /// Explicit colour instead of the per-method palette.
    pub color: Option<Rgb>,
}

impl Band {
    /// Builds a band.
    pub fn new(name: impl Into<String>, x: Vec<f64>, lower: Vec<f64>, upper: Vec<f64>) -> Self {
        Band {
            name: name.into(),
            x,
            lower,
            upper,
            color: None,
        }
    }

    /// Overrides the palette colour.
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }

    /// The colour this band is drawn in (before transparency).
    pub fn resolved_color(&self) -> Rgb {
        self.color.unwrap_or_else(|| method_color(&self.name))
    }
}

/// Where the legend goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum LegendPosition {
    /// A corner of the plot where the box covers no drawn data (tried in
    /// the order upper right, upper left, lower right, lower left), else
    /// the strip above the plot ([`LegendPosition::Above`]). The default
    /// of line charts and trajectory plots.
    #[default]
    Auto,
    /// Top left corner (even where it covers data).
    UpperLeft,
    /// Top right corner.
    UpperRight,
    /// Bottom left corner.
    LowerLeft,
    /// Bottom right corner.
    LowerRight,
    /// A centred row between the title and the plot, never covering data
    /// (the bar chart default).
    Above,
    /// No legend.
    Hidden,
}

/// Paths written by a `save` call.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct RenderedFiles {
    /// The PNG file.
    pub png: PathBuf,
    /// The SVG file.
    pub svg: PathBuf,
}

/// Any chart kind, for code that handles figures generically (e.g.
/// [`crate::Section::chart`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Figure {
    /// A line chart.
    Line(LineChart),
    /// A North-East trajectory plot.
    Trajectory(TrajectoryPlot),
    /// A grouped bar chart.
    Bar(BarChart),
}

impl From<LineChart> for Figure {
    fn from(c: LineChart) -> Self {
        Figure::Line(c)
    }
}

impl From<TrajectoryPlot> for Figure {
    fn from(c: TrajectoryPlot) -> Self {
        Figure::Trajectory(c)
    }
}

impl From<BarChart> for Figure {
    fn from(c: BarChart) -> Self {
        Figure::Bar(c)
    }
}

/// Forwards a call to whichever chart the figure holds.
macro_rules! with_chart {
    ($fig:expr, $c:ident => $body:expr) => {
        match $fig {
            Figure::Line($c) => $body,
            Figure::Trajectory($c) => $body,
            Figure::Bar($c) => $body,
        }
    };
}

impl Figure {
    /// The chart's title.
    pub fn title(&self) -> &str {
        with_chart!(self, c => Draw::title(c))
    }

    /// Checks the data without drawing anything.
    pub fn validate(&self) -> Result<()> {
        with_chart!(self, c => Draw::validate(c))
    }

    /// Size used by [`Figure::save`].
    pub fn default_size(&self) -> Size {
        with_chart!(self, c => Draw::default_size(c))
    }

    /// Renders to `path` in `format` (atomically).
    pub fn render(&self, path: impl AsRef<Path>, format: Format, size: Size) -> Result<()> {
        with_chart!(self, c => render::render_file(c, path.as_ref(), format, size))
    }

    /// Renders to an SVG document in memory.
    pub fn render_svg_string(&self, size: Size) -> Result<String> {
        with_chart!(self, c => render::render_svg(c, size, None))
    }

    /// Writes `<stem>.png` and `<stem>.svg` at the default size. A trailing
    /// `.png` / `.svg` extension on `stem` is replaced, anything else is kept.
    pub fn save(&self, stem: impl AsRef<Path>) -> Result<RenderedFiles> {
        self.save_sized(stem, self.default_size())
    }

    /// Like [`Figure::save`] with an explicit size.
    pub fn save_sized(&self, stem: impl AsRef<Path>, size: Size) -> Result<RenderedFiles> {
        with_chart!(self, c => render::save_both(c, stem.as_ref(), size))
    }
}

/// Adds the shared rendering methods to a chart type.
macro_rules! impl_render_methods {
    ($t:ty) => {
        impl $t {
            /// Checks the data without drawing anything.
            pub fn validate(&self) -> $crate::Result<()> {
                $crate::render::Draw::validate(self)
            }

            /// Renders to `path` in `format` (atomically: temp file + rename).
            pub fn render(
                &self,
                path: impl AsRef<std::path::Path>,
                format: $crate::Format,
                size: $crate::Size,
            ) -> $crate::Result<()> {
                $crate::render::render_file(self, path.as_ref(), format, size)
            }

            /// Renders to an SVG document in memory.
            pub fn render_svg_string(&self, size: $crate::Size) -> $crate::Result<String> {
                $crate::render::render_svg(self, size, None)
            }

            /// Writes `<stem>.png` and `<stem>.svg` at the default size. A
            /// trailing `.png` / `.svg` on `stem` is replaced, anything else
            /// is kept.
            pub fn save(
                &self,
                stem: impl AsRef<std::path::Path>,
            ) -> $crate::Result<$crate::RenderedFiles> {
                let size = $crate::render::Draw::default_size(self);
                $crate::render::save_both(self, stem.as_ref(), size)
            }

            /// Like `save` with an explicit size.
            pub fn save_sized(
                &self,
                stem: impl AsRef<std::path::Path>,
                size: $crate::Size,
            ) -> $crate::Result<$crate::RenderedFiles> {
                $crate::render::save_both(self, stem.as_ref(), size)
            }
        }
    };
}
pub(crate) use impl_render_methods;

/// Validation shared by the chart kinds.
pub(crate) mod check {
    use crate::error::{Error, Result};

    /// Rejects an empty required text.
    pub(crate) fn label(chart: &str, what: &'static str, text: &str) -> Result<()> {
        if text.trim().is_empty() {
            Err(Error::MissingLabel {
                chart: chart.to_string(),
                what,
            })
        } else {
            Ok(())
        }
    }

    /// Rejects a length different from `expected`.
    pub(crate) fn len(
        chart: &str,
        series: &str,
        field: &'static str,
        expected: usize,
        found: usize,
    ) -> Result<()> {
        if expected == found {
            Ok(())
        } else {
            Err(Error::LengthMismatch {
                chart: chart.to_string(),
                series: series.to_string(),
                field,
                expected,
                found,
            })
        }
    }

    /// Rejects NaN / infinite values, and non-positive ones when `log`.
    pub(crate) fn values<'a>(
        chart: &str,
        series: &str,
        field: &'static str,
        values: impl IntoIterator<Item = &'a f64>,
        log: bool,
    ) -> Result<()> {
        for (index, &value) in values.into_iter().enumerate() {
            if !value.is_finite() {
                return Err(Error::NonFinite {
                    chart: chart.to_string(),
                    series: series.to_string(),
                    field,
                    index,
                    value,
                });
            }
            if log && value <= 0.0 {
                return Err(Error::NonPositiveOnLogAxis {
                    chart: chart.to_string(),
                    series: series.to_string(),
                    field,
                    index,
                    value,
                });
            }
        }
        Ok(())
    }

    /// Full check of one series: non-empty, parallel, finite.
    pub(crate) fn series(chart: &str, s: &crate::Series, log_y: bool) -> Result<()> {
        if s.x.is_empty() {
            return Err(Error::EmptySeries {
                chart: chart.to_string(),
                series: s.name.clone(),
            });
        }
        len(chart, &s.name, "y", s.x.len(), s.y.len())?;
        values(chart, &s.name, "x", &s.x, false)?;
        values(chart, &s.name, "y", &s.y, log_y)
    }
}
