//! Plain data types shared by every chart kind and the renderer: series,
//! bands and their styles, legend positions, image sizes and formats, and
//! the paths a save writes. No drawing code lives here.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::color::Rgb;
use crate::error::{Error, Result};
use crate::style::method_color;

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

/// `stem` with its `.png`/`.svg` extension (if any) replaced by `format`'s.
pub(crate) fn with_format_extension(stem: &Path, format: Format) -> PathBuf {
    let base = if Format::from_path(stem).is_some() {
        stem.with_extension("")
    } else {
        stem.to_path_buf()
    };
    let mut s = base.into_os_string();
    s.push(".");
    s.push(format.extension());
    PathBuf::from(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn with_format_extension_replaces_only_image_extensions() {
        let p = |s: &str, f| with_format_extension(Path::new(s), f);
        assert_eq!(p("out/ate", Format::Png), PathBuf::from("out/ate.png"));
        assert_eq!(p("out/ate.svg", Format::Png), PathBuf::from("out/ate.png"));
        assert_eq!(p("out/ate.PNG", Format::Svg), PathBuf::from("out/ate.svg"));
        assert_eq!(
            p("out/sigma_0.5", Format::Svg),
            PathBuf::from("out/sigma_0.5.svg")
        );
    }
}
