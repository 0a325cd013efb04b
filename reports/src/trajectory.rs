//! Trajectory plots in the North-East plane with an equal aspect ratio and
//! optional clipping of the view to the ground-truth extent so drifting
//! estimates do not squash it. Tracks are cut geometrically at the frame;
//! pointwise series (see [`crate::SeriesStyle::Points`]) are drawn as points
//! under the lines, and the ground truth last, in black, on top.

use plotters::coord::Shift;
use plotters::element::Text;
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

use crate::axis::{self, linear_ticks, Margins, MeshText, Ticks};
use crate::chart::{Chart, Draw};
use crate::check;
use crate::data::{LegendPosition, Series, Size};
use crate::error::{de, DrawResult, Error, Result};
use crate::frame::{Axis, Frame};
use crate::legend::{self, Entry, Glyph};
use crate::marks::{Group, Marks};
use crate::paint::{draw_order, draw_shapes, looks, series_shapes, Coverage, Shapes};
use crate::style::is_truth;
use crate::theme::{checked_linear, Theme};

/// Horizontal axis label of every trajectory plot.
pub const EAST_LABEL: &str = "East [m]";
/// Vertical axis label of every trajectory plot.
pub const NORTH_LABEL: &str = "North [m]";

/// Trajectories in the North-East plane: each [`Series`] has `x` = East in metres
/// and `y` = North in metres. One metre spans the same number of pixels on both
/// axes. Series named `GT` / `truth` are drawn in black, last (on top), and
/// listed first in the legend.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrajectoryPlot {
    /// Title drawn above the plot.
    pub title: String,
    /// Trajectories (`x` = East, `y` = North, metres).
    pub series: Vec<Series>,
    /// When set to `m` (>= 1), the axes cover the ground-truth bounding box
    /// scaled by `m` about its centre (then widened for equal aspect);
    /// series leaving that view are cut at its edge and marked
    /// `(clipped)` in the legend (`(out of view)` when nothing of them is
    /// inside), and a note under the plot states the limit.
    pub clip_to_truth_margin: Option<f64>,
    /// Legend placement.
    pub legend: LegendPosition,
}

impl TrajectoryPlot {
    /// An empty plot with a title.
    pub fn new(title: impl Into<String>) -> Self {
        TrajectoryPlot {
            title: title.into(),
            series: Vec::new(),
            clip_to_truth_margin: None,
            legend: LegendPosition::Auto,
        }
    }

    /// Adds a trajectory.
    pub fn with_series(mut self, series: Series) -> Self {
        self.series.push(series);
        self
    }

    /// Limits the axes to the ground-truth extent times `margin` (e.g. 1.2).
    pub fn with_clip_to_truth_margin(mut self, margin: f64) -> Self {
        self.clip_to_truth_margin = Some(margin);
        self
    }

    /// Sets the legend placement.
    pub fn with_legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }

    /// Centre and half-spans of the region that must be visible.
    fn region(&self) -> ((f64, f64), (f64, f64)) {
        let truth_only = self.clip_to_truth_margin.is_some();
        let mut bx = (f64::INFINITY, f64::NEG_INFINITY);
        let mut by = bx;
        for s in self
            .series
            .iter()
            .filter(|s| !truth_only || is_truth(&s.name))
        {
            for (&x, &y) in s.x.iter().zip(&s.y) {
                bx = (bx.0.min(x), bx.1.max(x));
                by = (by.0.min(y), by.1.max(y));
            }
        }
        let centre = ((bx.0 + bx.1) / 2.0, (by.0 + by.1) / 2.0);
        let (mut hx, mut hy) = ((bx.1 - bx.0) / 2.0, (by.1 - by.0) / 2.0);
        match self.clip_to_truth_margin {
            Some(m) => {
                hx *= m;
                hy *= m;
            }
            None => {
                let pad = 0.05 * hx.max(hy);
                hx += pad;
                hy += pad;
            }
        }
        if hx.max(hy) < 0.5 {
            // A (near-)stationary trajectory: show at least 1 m.
            hx = 0.5;
            hy = 0.5;
        }
        (centre, (hx, hy))
    }
}

/// Visible data window.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct View {
    pub(crate) x: (f64, f64),
    pub(crate) y: (f64, f64),
}

impl View {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        (self.x.0..=self.x.1).contains(&x) && (self.y.0..=self.y.1).contains(&y)
    }
}

/// Widens the region so metres per pixel are equal on both axes.
pub(crate) fn equal_aspect_view(
    (cx, cy): (f64, f64),
    (hx, hy): (f64, f64),
    (pw, ph): (u32, u32),
) -> View {
    let (pw, ph) = (f64::from(pw.max(1)), f64::from(ph.max(1)));
    let mpp = (2.0 * hx / pw).max(2.0 * hy / ph);
    let (hx, hy) = (mpp * pw / 2.0, mpp * ph / 2.0);
    View {
        x: (cx - hx, cx + hx),
        y: (cy - hy, cy + hy),
    }
}

impl Chart for TrajectoryPlot {
    fn title(&self) -> &str {
        &self.title
    }

    fn validate(&self) -> Result<()> {
        let t = self.title.as_str();
        check::label(t, "title", t)?;
        if self.series.is_empty() {
            return Err(Error::NoData {
                chart: t.to_string(),
            });
        }
        for s in &self.series {
            check::series(t, s, false)?;
        }
        if let Some(m) = self.clip_to_truth_margin {
            if !(m.is_finite() && m >= 1.0) {
                return Err(Error::InvalidOption {
                    chart: t.to_string(),
                    message: format!("clip_to_truth_margin must be finite and >= 1, got {m}"),
                });
            }
            if !self.series.iter().any(|s| is_truth(&s.name)) {
                return Err(Error::MissingTruth {
                    chart: t.to_string(),
                });
            }
        }
        Ok(())
    }

    fn default_size(&self) -> Size {
        Size::new(900, 800)
    }
}

impl Draw for TrajectoryPlot {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, marks: &Marks) -> DrawResult {
        let theme = Theme::for_dims(root.dim_in_pixel());
        let area = theme.titled(root, &self.title)?;
        // The clipping note goes in a line of its own under the plot.
        let note_h = theme.px(26.0) as i32;
        let (area, note_area) = if self.clip_to_truth_margin.is_some() {
            let h = area.dim_in_pixel().1 as i32;
            let (a, n) = area.split_vertically(h - note_h);
            (a, Some(n))
        } else {
            (area, None)
        };
        let series: Vec<&Series> = self.series.iter().collect();
        let looks = looks(&series);
        // Legend order: the ground truth first, then the caller's order.
        let legend_order: Vec<usize> = (0..series.len())
            .filter(|&i| is_truth(&series[i].name))
            .chain((0..series.len()).filter(|&i| !is_truth(&series[i].name)))
            .collect();
        let margins = Margins {
            outer: theme.px(18.0),
            x_area: theme.px(58.0),
            y_area: theme.px(76.0),
        };
        let (centre, half) = self.region();
        let frame_on =
            |a: &DrawingArea<DB, Shift>| -> std::result::Result<(View, Ticks, Ticks), String> {
                // Learn the plotting area's pixel size (building draws nothing),
                // then choose ranges with equal metres per pixel.
                let unit = Axis {
                    lo: 0.0,
                    hi: 1.0,
                    log: false,
                };
                let (_, probe) = axis::build(
                    a,
                    margins,
                    (&unit, &unit),
                    (&Ticks::default(), &Ticks::default()),
                )?;
                let r = probe.rect;
                let pixels = ((r.x1 - r.x0).max(1.0) as u32, (r.y1 - r.y0).max(1.0) as u32);
                let mut view = equal_aspect_view(centre, half, pixels);
                view.x = checked_linear(view.x.0, view.x.1)?;
                view.y = checked_linear(view.y.0, view.y.1)?;
                let per = theme.px(90.0).max(1);
                let xt = linear_ticks(view.x.0, view.x.1, (pixels.0 / per).clamp(2, 12) as usize);
                let yt = linear_ticks(view.y.0, view.y.1, (pixels.1 / per).clamp(2, 12) as usize);
                Ok((view, xt, yt))
            };
        let axes = |v: &View| {
            (
                Axis {
                    lo: v.x.0,
                    hi: v.x.1,
                    log: false,
                },
                Axis {
                    lo: v.y.0,
                    hi: v.y.1,
                    log: false,
                },
            )
        };
        let shapes_in = |frame: &Frame| -> Vec<Shapes> {
            series
                .iter()
                .zip(&looks)
                .map(|(s, look)| {
                    series_shapes(
                        frame,
                        s.x.iter().copied().zip(s.y.iter().copied()),
                        look,
                        &theme,
                    )
                })
                .collect()
        };
        let labels_in = |view: &View, shapes: &[Shapes]| -> Vec<String> {
            series
                .iter()
                .zip(shapes)
                .map(|(s, sh)| {
                    let outside = s.x.iter().zip(&s.y).any(|(&x, &y)| !view.contains((x, y)));
                    if self.clip_to_truth_margin.is_none() || !outside {
                        s.name.clone()
                    } else if sh.is_empty() {
                        format!("{} (out of view)", s.name)
                    } else {
                        format!("{} (clipped)", s.name)
                    }
                })
                .collect()
        };

        // The legend is sized with the labels of the full-area view.
        let (view0, xt0, yt0) = frame_on(&area)?;
        let (xa0, ya0) = axes(&view0);
        let (_, frame0) = axis::build(&area, margins, (&xa0, &ya0), (&xt0, &yt0))?;
        let shapes0 = shapes_in(&frame0);
        let labels = labels_in(&view0, &shapes0);
        let entries: Vec<Entry> = legend_order
            .iter()
            .map(|&i| Entry {
                label: labels[i].clone(),
                glyph: Glyph::Line(looks[i]),
            })
            .collect();
        let layout = legend::place(&theme, &area, self.legend, &entries, |a| {
            let (view, xt, yt) = frame_on(a)?;
            let (xa, ya) = axes(&view);
            let (_, frame) = axis::build(a, margins, (&xa, &ya), (&xt, &yt))?;
            let mut cover = Coverage::default();
            for (sh, look) in shapes_in(&frame).iter().zip(&looks) {
                cover.add_shapes(sh, look, &theme);
            }
            Ok((frame.rect, cover))
        })?;

        let (view, xt, yt) = frame_on(&layout.area)?;
        let (xa, ya) = axes(&view);
        let (mut chart, frame) = axis::build(&layout.area, margins, (&xa, &ya), (&xt, &yt))?;
        let text = MeshText {
            x_desc: Some(EAST_LABEL),
            y_desc: NORTH_LABEL,
            x_labels: true,
        };
        axis::draw_mesh(&mut chart, root, &theme, &frame, (&xt, &yt), &text)?;
        let shapes = shapes_in(&frame);
        let final_labels = labels_in(&view, &shapes);
        let mut cover = Coverage::default();
        marks.begin(root, Group::Plot, "", &frame.rect)?;
        for i in draw_order(&series) {
            marks.begin(root, Group::Series, &series[i].name, &frame.rect)?;
            draw_shapes(root, &shapes[i], &looks[i], &theme, &mut cover)?;
            marks.end(root)?;
        }
        marks.end(root)?;
        legend::draw(&theme, root, &layout, &entries)?;

        if let (Some(m), Some(note_area)) = (self.clip_to_truth_margin, note_area) {
            let clipped: Vec<&str> = legend_order
                .iter()
                .filter(|&&i| final_labels[i] != series[i].name)
                .map(|&i| series[i].name.as_str())
                .collect();
            let mut note = format!("axes limited to GT extent \u{d7}{m}");
            if !clipped.is_empty() {
                note.push_str(&format!("; cut at the frame: {}", clipped.join(", ")));
            }
            let font = theme.font(14.0).pos(Pos::new(HPos::Center, VPos::Center));
            let w = note_area.dim_in_pixel().0 as i32;
            note_area
                .draw(&Text::new(note, (w / 2, note_h / 2), font))
                .map_err(de)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_aspect_view_gives_same_metres_per_pixel_on_both_axes() {
        for &(pw, ph) in &[(800u32, 600u32), (600, 900), (1000, 1000)] {
            let v = equal_aspect_view((10.0, -5.0), (300.0, 20.0), (pw, ph));
            let mx = (v.x.1 - v.x.0) / f64::from(pw);
            let my = (v.y.1 - v.y.0) / f64::from(ph);
            assert!((mx - my).abs() < 1e-12 * mx, "{pw}x{ph}: {mx} vs {my}");
            assert!(v.x.1 - v.x.0 >= 600.0 - 1e-9 && v.y.1 - v.y.0 >= 40.0 - 1e-9);
        }
    }

    #[test]
    fn region_uses_only_truth_when_clipping() {
        let p = TrajectoryPlot::new("t")
            .with_series(Series::new("GT", vec![0.0, 100.0], vec![0.0, 50.0]))
            .with_series(Series::new("INS", vec![0.0, 900.0], vec![0.0, -500.0]))
            .with_clip_to_truth_margin(1.5);
        let (c, h) = p.region();
        assert_eq!(c, (50.0, 25.0));
        assert_eq!(h, (75.0, 37.5));
    }
}
