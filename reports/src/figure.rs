//! [`Figure`]: any chart kind in one type, for code that handles figures
//! generically (a report's sections). It implements [`Chart`] by
//! dispatching each call to the chart it holds.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};
use serde::{Deserialize, Serialize};

use crate::bar_chart::BarChart;
use crate::chart::{Chart, Draw};
use crate::data::{Format, RenderedFiles, Size};
use crate::error::{DrawResult, Result};
use crate::line_chart::LineChart;
use crate::marks::Marks;
use crate::trajectory::TrajectoryPlot;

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

impl Draw for Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, marks: &Marks) -> DrawResult {
        match self {
            Figure::Line(c) => c.draw(root, marks),
            Figure::Trajectory(c) => c.draw(root, marks),
            Figure::Bar(c) => c.draw(root, marks),
        }
    }
}

impl Chart for Figure {
    fn title(&self) -> &str {
        match self {
            Figure::Line(c) => Chart::title(c),
            Figure::Trajectory(c) => Chart::title(c),
            Figure::Bar(c) => Chart::title(c),
        }
    }

    fn validate(&self) -> Result<()> {
        match self {
            Figure::Line(c) => Chart::validate(c),
            Figure::Trajectory(c) => Chart::validate(c),
            Figure::Bar(c) => Chart::validate(c),
        }
    }

    fn default_size(&self) -> Size {
        match self {
            Figure::Line(c) => Chart::default_size(c),
            Figure::Trajectory(c) => Chart::default_size(c),
            Figure::Bar(c) => Chart::default_size(c),
        }
    }
}

/// The [`Chart`] methods as inherent methods, so callers need not import
/// the trait.
impl Figure {
    /// The chart's title ([`Chart::title`]).
    pub fn title(&self) -> &str {
        Chart::title(self)
    }

    /// Checks the data without drawing anything ([`Chart::validate`]).
    ///
    /// # Errors
    /// See [`Chart::validate`].
    pub fn validate(&self) -> Result<()> {
        Chart::validate(self)
    }

    /// Size used by [`Figure::save`] ([`Chart::default_size`]).
    pub fn default_size(&self) -> Size {
        Chart::default_size(self)
    }

    /// Renders to `path` in `format`, atomically ([`Chart::render`]).
    ///
    /// # Errors
    /// See [`Chart::render`].
    pub fn render(&self, path: impl AsRef<Path>, format: Format, size: Size) -> Result<()> {
        Chart::render(self, path, format, size)
    }

    /// Renders to an SVG document in memory ([`Chart::render_svg_string`]).
    ///
    /// # Errors
    /// See [`Chart::render`].
    pub fn render_svg_string(&self, size: Size) -> Result<String> {
        Chart::render_svg_string(self, size)
    }

    /// Writes `<stem>.png` and `<stem>.svg` at the default size
    /// ([`Chart::save`]).
    ///
    /// # Errors
    /// See [`Chart::render`].
    pub fn save(&self, stem: impl AsRef<Path>) -> Result<RenderedFiles> {
        Chart::save(self, stem)
    }

    /// Like [`Figure::save`] with an explicit size ([`Chart::save_sized`]).
    ///
    /// # Errors
    /// See [`Chart::render`].
    pub fn save_sized(&self, stem: impl AsRef<Path>, size: Size) -> Result<RenderedFiles> {
        Chart::save_sized(self, stem, size)
    }
}
