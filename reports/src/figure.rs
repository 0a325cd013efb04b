//! [`Figure`]: any chart kind in one type, for code that handles figures
//! generically (a report's sections). It implements [`Chart`] by
//! dispatching each call to the chart it holds.

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};
use serde::{Deserialize, Serialize};

use crate::bar_chart::BarChart;
use crate::chart::{Chart, Draw};
use crate::data::Size;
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
