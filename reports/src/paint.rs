//! Drawing data inside a [`Frame`]: series as lines, dashes or points,
//! bands and bars, each clipped to the plotting rectangle first, and the
//! pixel footprint of all of it, from which the legend finds a free corner.

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Polygon, Rectangle};
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::{Color, RGBColor};

use crate::color::Rgb;
use crate::data::{Series, SeriesStyle};
use crate::error::{de, DrawResult};
use crate::frame::{
    clip_polygon, clip_polyline, clip_rect, clip_segment, dash, round, Frame, Px, PxRect,
};
use crate::style::{figure_colors, is_extension_tone, is_truth, DASH_CUE_ABOVE};
use crate::theme::Theme;

/// How one series is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Look {
    /// Line and marker colour.
    pub(crate) color: RGBColor,
    /// The caller's style.
    pub(crate) style: SeriesStyle,
    /// Dash a solid line as a second cue besides colour (crowded figures).
    pub(crate) dash_cue: bool,
}

impl Look {
    /// Whether a line joins the points.
    pub(crate) fn has_line(&self) -> bool {
        !matches!(self.style, SeriesStyle::Markers | SeriesStyle::Points)
    }

    /// Marker radius in pixels, if the style draws markers.
    pub(crate) fn marker_radius(&self, theme: &Theme) -> Option<f64> {
        match self.style {
            SeriesStyle::Markers | SeriesStyle::LineMarkers => {
                Some(f64::from(theme.marker_radius()))
            }
            SeriesStyle::Points | SeriesStyle::PointsLine => Some(theme.point_radius()),
            SeriesStyle::Solid | SeriesStyle::Dashed => None,
        }
    }

    /// Line width in pixels.
    pub(crate) fn line_width(&self, theme: &Theme) -> u32 {
        if self.style == SeriesStyle::PointsLine {
            1
        } else {
            theme.line_width()
        }
    }

    /// Dash pattern (on, off, ... in pixels); empty for a solid line.
    pub(crate) fn dash_pattern(&self, theme: &Theme) -> Vec<f64> {
        let s = f64::from(theme.px(1.0));
        match self.style {
            SeriesStyle::Dashed => vec![9.0 * s, 6.0 * s],
            SeriesStyle::Solid | SeriesStyle::LineMarkers if self.dash_cue => {
                vec![14.0 * s, 4.0 * s, 3.0 * s, 4.0 * s]
            }
            _ => Vec::new(),
        }
    }
}

/// Pixel footprint of the data drawn so far.
#[derive(Debug, Clone, Default)]
pub(crate) struct Coverage {
    lines: Vec<Vec<Px>>,
    points: Vec<(Px, f64)>,
    rects: Vec<PxRect>,
}

impl Coverage {
    /// How many drawn primitives touch `r`.
    pub(crate) fn hits(&self, r: &PxRect) -> usize {
        let segs = self
            .lines
            .iter()
            .flat_map(|run| run.windows(2))
            .filter(|w| clip_segment(w[0], w[1], r).is_some())
            .count();
        let pts = self
            .points
            .iter()
            .filter(|((x, y), rad)| r.inset(-rad).contains((*x, *y)))
            .count();
        let rects = self.rects.iter().filter(|o| o.overlaps(r)).count();
        segs + pts + rects
    }

    /// Adds a series' visible shapes.
    pub(crate) fn add_shapes(&mut self, s: &Shapes, look: &Look, theme: &Theme) {
        self.lines.extend(s.runs.iter().cloned());
        if let Some(rad) = look.marker_radius(theme) {
            self.points.extend(s.points.iter().map(|&p| (p, rad)));
        }
        if let Some(p) = s.dot {
            self.points.push((p, f64::from(theme.marker_radius())));
        }
    }

    /// Adds a closed outline (a band).
    pub(crate) fn add_outline(&mut self, mut poly: Vec<Px>) {
        if let Some(&first) = poly.first() {
            poly.push(first);
            self.lines.push(poly);
        }
    }

    /// Adds a filled rectangle (a bar).
    pub(crate) fn add_rect(&mut self, r: PxRect) {
        self.rects.push(r);
    }
}

/// The visible pixel geometry of one series.
#[derive(Debug, Clone, Default)]
pub(crate) struct Shapes {
    /// Clipped polyline runs.
    pub(crate) runs: Vec<Vec<Px>>,
    /// Marker centres (markers that fit entirely inside).
    pub(crate) points: Vec<Px>,
    /// A line series that stays on one pixel, drawn as one marker.
    pub(crate) dot: Option<Px>,
}

impl Shapes {
    /// Whether nothing of the series is visible.
    pub(crate) fn is_empty(&self) -> bool {
        self.runs.is_empty() && self.points.is_empty() && self.dot.is_none()
    }
}

/// Maps and clips a series to the frame.
pub(crate) fn series_shapes(
    frame: &Frame,
    pts: impl IntoIterator<Item = (f64, f64)>,
    look: &Look,
    theme: &Theme,
) -> Shapes {
    let r = frame.rect;
    let px = frame.polyline(pts);
    let mut out = Shapes::default();
    if look.has_line() {
        for run in &px {
            out.runs
                .extend(clip_polyline(run, &r).into_iter().filter(|r| r.len() >= 2));
        }
    }
    if let Some(rad) = look.marker_radius(theme) {
        let inner = r.inset(rad);
        out.points = px
            .iter()
            .flatten()
            .copied()
            .filter(|&p| inner.contains(p))
            .collect();
    }
    out
}

/// Draws a series' shapes and adds them to `cover`.
pub(crate) fn draw_shapes<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    shapes: &Shapes,
    look: &Look,
    theme: &Theme,
    cover: &mut Coverage,
) -> DrawResult {
    let alpha = if look.style == SeriesStyle::PointsLine {
        0.45
    } else {
        1.0
    };
    let line = look.color.mix(alpha).stroke_width(look.line_width(theme));
    let pattern = look.dash_pattern(theme);
    for run in &shapes.runs {
        for piece in dash(run, &pattern) {
            let pts: Vec<(i32, i32)> = piece.iter().copied().map(round).collect();
            root.draw(&PathElement::new(pts, line)).map_err(de)?;
        }
    }
    if let Some(rad) = look.marker_radius(theme) {
        let dot = look.color.filled();
        let r = rad.round().max(1.0) as u32;
        for &p in &shapes.points {
            root.draw(&Circle::new(round(p), r, dot)).map_err(de)?;
        }
    }
    if let Some(p) = shapes.dot {
        root.draw(&Circle::new(
            round(p),
            theme.marker_radius(),
            look.color.filled(),
        ))
        .map_err(de)?;
    }
    cover.add_shapes(shapes, look, theme);
    Ok(())
}

/// A band between `lower` and `upper` as a pixel polygon clipped to the
/// frame (fewer than 3 points when nothing is visible).
pub(crate) fn band_polygon(frame: &Frame, (x, lower, upper): (&[f64], &[f64], &[f64])) -> Vec<Px> {
    let mut poly: Vec<Px> = Vec::with_capacity(2 * x.len());
    poly.extend(x.iter().zip(upper).filter_map(|(&a, &b)| frame.px((a, b))));
    poly.extend(
        x.iter()
            .zip(lower)
            .rev()
            .filter_map(|(&a, &b)| frame.px((a, b))),
    );
    clip_polygon(&poly, &frame.rect)
}

/// Draws a band polygon made by [`band_polygon`], translucent.
pub(crate) fn draw_band<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    poly: &[Px],
    color: RGBColor,
    cover: &mut Coverage,
) -> DrawResult {
    if poly.len() < 3 {
        return Ok(());
    }
    let pts: Vec<(i32, i32)> = poly.iter().copied().map(round).collect();
    root.draw(&Polygon::new(pts, color.mix(0.2).filled()))
        .map_err(de)?;
    cover.add_outline(poly.to_vec());
    Ok(())
}

/// A bar between data corners `a` and `b` in pixels, clipped to the
/// frame; a corner a log axis cannot show (a base of 0) runs to the
/// bottom edge.
pub(crate) fn bar_rect(frame: &Frame, a: (f64, f64), b: (f64, f64)) -> Option<PxRect> {
    let r = frame.rect;
    let corner = |p: (f64, f64)| {
        frame
            .px(p)
            .or_else(|| frame.px((p.0, frame.y.lo)).map(|q| (q.0, r.y1 + 1.0)))
    };
    let (p, q) = clip_rect(corner(a)?, corner(b)?, &r)?;
    Some(PxRect {
        x0: p.0,
        y0: p.1,
        x1: q.0,
        y1: q.1,
    })
}

/// Draws a bar made by [`bar_rect`].
pub(crate) fn draw_bar<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    bar: &PxRect,
    color: RGBColor,
    cover: &mut Coverage,
) -> DrawResult {
    root.draw(&Rectangle::new(
        [round((bar.x0, bar.y0)), round((bar.x1, bar.y1))],
        color.filled(),
    ))
    .map_err(de)?;
    cover.add_rect(*bar);
    Ok(())
}

/// The looks of a figure's series: report-wide colours made distinct per
/// figure (the ground truth first, so it keeps black), dashes as a second
/// cue for the palette's extension tones in crowded figures.
pub(crate) fn looks(series: &[&Series]) -> Vec<Look> {
    let mut order: Vec<usize> = (0..series.len())
        .filter(|&i| is_truth(&series[i].name))
        .collect();
    order.extend((0..series.len()).filter(|&i| !is_truth(&series[i].name)));
    let preferred: Vec<Rgb> = order.iter().map(|&i| series[i].resolved_color()).collect();
    let assigned = figure_colors(&preferred);
    let mut colors = vec![Rgb::new(0, 0, 0); series.len()];
    for (k, &i) in order.iter().enumerate() {
        colors[i] = assigned[k];
    }
    let crowded = series.len() > DASH_CUE_ABOVE;
    series
        .iter()
        .zip(colors)
        .map(|(s, c)| Look {
            color: c.into(),
            style: s.style,
            dash_cue: crowded && is_extension_tone(c),
        })
        .collect()
}

/// Drawing order: pointwise series first (underneath), then lines, the
/// ground truth last, on top.
pub(crate) fn draw_order(series: &[&Series]) -> Vec<usize> {
    let rank = |s: &Series| {
        if is_truth(&s.name) {
            2
        } else if s.style.is_pointwise() {
            0
        } else {
            1
        }
    };
    let mut idx: Vec<usize> = (0..series.len()).collect();
    idx.sort_by_key(|&i| rank(series[i]));
    idx
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Axis;

    fn frame() -> Frame {
        let ax = Axis {
            lo: 0.0,
            hi: 10.0,
            log: false,
        };
        Frame {
            rect: PxRect {
                x0: 100.0,
                y0: 50.0,
                x1: 300.0,
                y1: 250.0,
            },
            x: ax,
            y: ax,
        }
    }

    #[test]
    fn series_shapes_end_lines_on_the_frame_and_drop_outside_points() {
        let theme = Theme::for_dims((1000, 620));
        let look = Look {
            color: RGBColor(0, 0, 0),
            style: SeriesStyle::PointsLine,
            dash_cue: false,
        };
        let f = frame();
        let s = series_shapes(&f, [(5.0, 5.0), (500.0, 5.0), (5.0, 6.0)], &look, &theme);
        assert_eq!(s.runs.len(), 2);
        assert!(s.runs.iter().flatten().all(|&p| f.rect.contains(p)));
        assert_eq!(s.points.len(), 2, "the far point is not drawn");
    }

    #[test]
    fn coverage_counts_segments_crossing_a_box() {
        let mut c = Coverage::default();
        c.lines.push(vec![(0.0, 0.0), (100.0, 100.0)]);
        let hit = PxRect {
            x0: 40.0,
            y0: 40.0,
            x1: 60.0,
            y1: 60.0,
        };
        let miss = PxRect {
            x0: 80.0,
            y0: 0.0,
            x1: 100.0,
            y1: 20.0,
        };
        assert_eq!(c.hits(&hit), 1);
        assert_eq!(c.hits(&miss), 0);
    }
}
