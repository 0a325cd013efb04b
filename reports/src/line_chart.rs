//! Line charts: curves over a shared x axis with optional confidence bands and
//! a logarithmic y axis (ATE over time, parameter sweeps, training losses).

use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};

use crate::axis::{self, linear_axis, log_axis, ticks_for, Margins, MeshText};
use crate::chart::{Chart, Draw};
use crate::check;
use crate::data::{Band, LegendPosition, Series, SeriesStyle, Size};
use crate::error::{DrawResult, Error, Result};
use crate::frame::{Axis, Frame};
use crate::legend::{self, Entry, Glyph};
use crate::marks::{Group, Marks};
use crate::paint::{
    band_polygon, draw_band, draw_order, draw_shapes, looks, series_shapes, Coverage,
};
use crate::theme::{linear_range, Theme};

/// A line chart. Build with [`LineChart::new`] (which requires the axis
/// labels, units included, e.g. `"time [s]"`) and the `with_*` methods.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LineChart {
    /// Title drawn above the plot.
    pub title: String,
    /// X axis label with unit, e.g. `"time [s]"`.
    pub x_label: String,
    /// Y axis label with unit, e.g. `"ATE [m]"`.
    pub y_label: String,
    /// Curves, drawn in order (later ones on top).
    pub series: Vec<Series>,
    /// Confidence bands, drawn under all curves.
    pub bands: Vec<Band>,
    /// Logarithmic y axis (all y values and band bounds must be > 0).
    pub log_y: bool,
    /// Logarithmic x axis (all x values must be > 0), e.g. for noise sweeps.
    pub log_x: bool,
    /// Legend placement.
    pub legend: LegendPosition,
}

impl LineChart {
    /// An empty chart with its title and axis labels.
    pub fn new(
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        LineChart {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series: Vec::new(),
            bands: Vec::new(),
            log_y: false,
            log_x: false,
            legend: LegendPosition::Auto,
        }
    }

    /// Adds a curve.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Adds a confidence band.
    pub fn with_band(mut self, band: Band) -> Self {
        self.bands.push(band);
        self
    }

    /// Switches the logarithmic y axis on or off.
    pub fn with_log_y(mut self, log_y: bool) -> Self {
        self.log_y = log_y;
        self
    }

    /// Switches the logarithmic x axis on or off.
    pub fn with_log_x(mut self, log_x: bool) -> Self {
        self.log_x = log_x;
        self
    }

    /// Sets the legend placement (default [`LegendPosition::Auto`]).
    pub fn with_legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }

    fn extent(&self) -> ((f64, f64), (f64, f64)) {
        let mut xs = (f64::INFINITY, f64::NEG_INFINITY);
        let mut ys = xs;
        let grow = |r: &mut (f64, f64), v: f64| {
            r.0 = r.0.min(v);
            r.1 = r.1.max(v);
        };
        for s in &self.series {
            s.x.iter().for_each(|&v| grow(&mut xs, v));
            s.y.iter().for_each(|&v| grow(&mut ys, v));
        }
        for b in &self.bands {
            b.x.iter().for_each(|&v| grow(&mut xs, v));
            b.lower
                .iter()
                .chain(&b.upper)
                .for_each(|&v| grow(&mut ys, v));
        }
        (xs, ys)
    }

    /// The axes shown: the data extent (5 % padding on a linear y axis,
    /// room for edge markers on the x axis, at least two labelled decades
    /// on a log axis).
    fn axes(&self) -> std::result::Result<(Axis, Axis), String> {
        let ((x0, x1), (y0, y1)) = self.extent();
        let markers = self.series.iter().any(|s| {
            matches!(
                s.style,
                SeriesStyle::Markers
                    | SeriesStyle::LineMarkers
                    | SeriesStyle::Points
                    | SeriesStyle::PointsLine
            )
        });
        let x = if self.log_x {
            log_axis(x0, x1, if markers { 0.03 } else { 0.0 })?
        } else {
            let pad = if markers { 0.02 } else { 0.0 };
            let (lo, hi) = if x1 > x0 {
                (x0 - (x1 - x0) * pad, x1 + (x1 - x0) * pad)
            } else {
                linear_range(x0, x1, 0.0)
            };
            linear_axis(lo, hi)?
        };
        let y = if self.log_y {
            log_axis(y0, y1, 0.03)?
        } else {
            let (lo, hi) = linear_range(y0, y1, 0.05);
            linear_axis(lo, hi)?
        };
        Ok((x, y))
    }
}

impl Chart for LineChart {
    fn title(&self) -> &str {
        &self.title
    }

    fn validate(&self) -> Result<()> {
        let t = self.title.as_str();
        check::label(t, "title", t)?;
        check::label(t, "x_label", &self.x_label)?;
        check::label(t, "y_label", &self.y_label)?;
        if self.series.is_empty() {
            return Err(Error::NoData {
                chart: t.to_string(),
            });
        }
        for s in &self.series {
            check::series(t, s, self.log_y)?;
            check::values(t, &s.name, "x", &s.x, self.log_x)?;
        }
        for b in &self.bands {
            if b.x.is_empty() {
                return Err(Error::EmptySeries {
                    chart: t.to_string(),
                    series: b.name.clone(),
                });
            }
            check::len(t, &b.name, "lower", b.x.len(), b.lower.len())?;
            check::len(t, &b.name, "upper", b.x.len(), b.upper.len())?;
            check::values(t, &b.name, "x", &b.x, self.log_x)?;
            check::values(t, &b.name, "lower", &b.lower, self.log_y)?;
            check::values(t, &b.name, "upper", &b.upper, self.log_y)?;
            if let Some(index) = b.lower.iter().zip(&b.upper).position(|(l, u)| l > u) {
                return Err(Error::InvertedBand {
                    chart: t.to_string(),
                    band: b.name.clone(),
                    index,
                });
            }
        }
        Ok(())
    }

    fn default_size(&self) -> Size {
        Size::new(1000, 620)
    }
}

impl Draw for LineChart {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, marks: &Marks) -> DrawResult {
        let theme = Theme::for_dims(root.dim_in_pixel());
        let area = theme.titled(root, &self.title)?;
        let (xa, ya) = self.axes()?;
        let (w, h) = area.dim_in_pixel();
        let xt = ticks_for(&xa, w, theme.px(100.0));
        let yt = ticks_for(&ya, h, theme.px(60.0));
        let series: Vec<&Series> = self.series.iter().collect();
        let looks = looks(&series);
        let entries: Vec<Entry> = self
            .series
            .iter()
            .zip(&looks)
            .map(|(s, &look)| Entry {
                label: s.name.clone(),
                glyph: Glyph::Line(look),
            })
            .collect();
        let margins = Margins {
            outer: theme.px(18.0),
            x_area: theme.px(58.0),
            y_area: theme.px(76.0),
        };
        let band_color = |b: &Band| -> RGBColor {
            match self
                .series
                .iter()
                .position(|s| s.name == b.name && b.color.is_none())
            {
                Some(i) => looks[i].color,
                None => b.resolved_color().into(),
            }
        };
        let footprint = |frame: &Frame| {
            let mut cover = Coverage::default();
            for b in &self.bands {
                cover.add_outline(band_polygon(frame, (&b.x, &b.lower, &b.upper)));
            }
            for (s, look) in self.series.iter().zip(&looks) {
                let shapes = series_shapes(
                    frame,
                    s.x.iter().copied().zip(s.y.iter().copied()),
                    look,
                    &theme,
                );
                cover.add_shapes(&shapes, look, &theme);
            }
            cover
        };
        let layout = legend::place(&theme, &area, self.legend, &entries, |a| {
            let (_, frame) = axis::build(a, margins, (&xa, &ya), (&xt, &yt))?;
            Ok((frame.rect, footprint(&frame)))
        })?;
        let (mut chart, frame) = axis::build(&layout.area, margins, (&xa, &ya), (&xt, &yt))?;
        let text = MeshText {
            x_desc: Some(&self.x_label),
            y_desc: &self.y_label,
            x_labels: true,
        };
        axis::draw_mesh(&mut chart, root, &theme, &frame, (&xt, &yt), &text)?;

        let mut cover = Coverage::default();
        marks.begin(root, Group::Plot, "", &frame.rect)?;
        for b in &self.bands {
            marks.begin(root, Group::Band, &b.name, &frame.rect)?;
            let poly = band_polygon(&frame, (&b.x, &b.lower, &b.upper));
            draw_band(root, &poly, band_color(b), &mut cover)?;
            marks.end(root)?;
        }
        for i in draw_order(&series) {
            let (s, look) = (&self.series[i], &looks[i]);
            marks.begin(root, Group::Series, &s.name, &frame.rect)?;
            let shapes = series_shapes(
                &frame,
                s.x.iter().copied().zip(s.y.iter().copied()),
                look,
                &theme,
            );
            draw_shapes(root, &shapes, look, &theme, &mut cover)?;
            marks.end(root)?;
        }
        marks.end(root)?;
        legend::draw(&theme, root, &layout, &entries)
    }
}
