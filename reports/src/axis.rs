//! Axes: checked axis ranges, tick positions (nice linear steps; every
//! decade on a log axis, with minor ticks at 2..9 times each decade), the
//! plotters chart built on them, and the [`Frame`] that maps data to the
//! plotting rectangle.

use plotters::chart::{ChartBuilder, ChartContext};
use std::ops::Range;

use plotters::coord::ranged1d::{DefaultFormatting, KeyPointHint, Ranged};
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::PathElement;
use plotters::prelude::{Cartesian2d, DrawingArea, DrawingBackend};
use plotters::style::Color;

use crate::error::{de, DrawResult};
use crate::frame::{Axis, Frame, PxRect};
use crate::theme::{checked_linear, fmt_tick, Theme, INK};

/// The coordinate system of every chart: linear in plotters' terms, in
/// log10 of the value on a log axis, with our own tick positions.
pub(crate) type Coord = Cartesian2d<TickRange, TickRange>;

/// A linear plotters range whose grid lines and labels sit at our ticks.
pub(crate) struct TickRange {
    inner: RangedCoordf64,
    bold: Vec<f64>,
    light: Vec<f64>,
}

impl Ranged for TickRange {
    type FormatOption = DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: KeyPointHint>(&self, hint: Hint) -> Vec<f64> {
        if hint.weight().allow_light_points() {
            self.light.clone()
        } else {
            self.bold.clone()
        }
    }

    fn range(&self) -> Range<f64> {
        self.inner.range()
    }
}

/// Most decades that each get a label; longer log axes label every n-th.
const MAX_LABELLED_DECADES: usize = 10;

/// Tick positions of one axis, in data units.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct Ticks {
    /// Labelled ticks with a grid line.
    pub(crate) major: Vec<f64>,
    /// Unlabelled minor ticks (log axes: 2..9 times each decade).
    pub(crate) minor: Vec<f64>,
}

/// A "nice" step (1, 2, 2.5 or 5 times a power of ten) giving about
/// `target` intervals over `span`.
fn nice_step(span: f64, target: usize) -> f64 {
    let raw = span / target.max(1) as f64;
    let mag = 10f64.powf(raw.log10().floor());
    let m = raw / mag;
    let nice = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 2.5 {
        2.5
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    nice * mag
}

/// Ticks of a linear axis from `lo` to `hi`, about `target` intervals.
pub(crate) fn linear_ticks(lo: f64, hi: f64, target: usize) -> Ticks {
    let span = hi - lo;
    if !(span > 0.0 && span.is_finite()) {
        return Ticks::default();
    }
    let step = nice_step(span, target);
    let first = (lo / step).ceil();
    let mut major = Vec::new();
    let mut k = first;
    while k * step <= hi + step * 1e-9 && major.len() < 100 {
        let v = k * step;
        // snap rounding noise at zero ("1e-17")
        major.push(if v.abs() < step * 1e-9 { 0.0 } else { v });
        k += 1.0;
    }
    Ticks {
        major,
        minor: Vec::new(),
    }
}

/// A log axis range covering `min..=max` (both > 0), padded by `pad` of
/// the span in decades on each side (at most 0.2 decades); widened to
/// whole decades when fewer
/// than two decades would fall inside, so at least two carry a label.
pub(crate) fn log_extent(min: f64, max: f64, pad: f64) -> (f64, f64) {
    let (a, b) = (min.log10(), max.log10());
    let pad = (pad * (b - a)).min(0.2);
    let (mut lo, mut hi) = (a - pad, b + pad);
    let decades_inside = (hi + 1e-9).floor() - (lo - 1e-9).ceil() + 1.0;
    if decades_inside < 2.0 {
        lo = (lo + 1e-9).floor();
        hi = (hi - 1e-9).ceil();
        if hi <= lo {
            hi = lo + 1.0;
        }
    }
    (10f64.powf(lo), 10f64.powf(hi))
}

/// Ticks of a log axis from `lo` to `hi`: a labelled tick at every decade
/// (every n-th when there are more than [`MAX_LABELLED_DECADES`]), minor
/// ticks at 2..9 times each decade; on an axis of at most two decades the
/// 2x and 5x ticks are labelled too.
pub(crate) fn log_ticks(lo: f64, hi: f64) -> Ticks {
    let (e0, e1) = (lo.log10().floor() as i32, hi.log10().ceil() as i32);
    let decades = (e1 - e0).max(1) as usize;
    let every = decades.div_ceil(MAX_LABELLED_DECADES).max(1);
    let inside = |v: f64| v >= lo * (1.0 - 1e-9) && v <= hi * (1.0 + 1e-9);
    let mut t = Ticks::default();
    for e in e0..=e1 {
        let decade = 10f64.powi(e);
        for m in 1..=9 {
            let v = decade * f64::from(m);
            if !inside(v) {
                continue;
            }
            let labelled = if m == 1 {
                ((e - e0) as usize).is_multiple_of(every)
            } else {
                decades <= 2 && (m == 2 || m == 5)
            };
            if labelled {
                t.major.push(v);
            } else {
                t.minor.push(v);
            }
        }
    }
    t
}

/// A tick label: the value in its shortest readable form.
pub(crate) fn tick_label(v: f64) -> String {
    fmt_tick(v)
}

fn key_points(axis: &Axis, ticks: &Ticks) -> TickRange {
    let (a, b) = axis.t_range();
    TickRange {
        inner: (a..b).into(),
        bold: ticks.major.iter().map(|&v| axis.t(v)).collect(),
        light: ticks.minor.iter().map(|&v| axis.t(v)).collect(),
    }
}

/// Sizes of the label areas around the plot.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Margins {
    /// Outer margin.
    pub(crate) outer: u32,
    /// Height of the x label area.
    pub(crate) x_area: u32,
    /// Width of the y label area.
    pub(crate) y_area: u32,
}

/// Builds the chart (drawing nothing yet) and the frame it defines.
pub(crate) fn build<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    m: Margins,
    (x, y): (&Axis, &Axis),
    (xt, yt): (&Ticks, &Ticks),
) -> Result<(ChartContext<'a, DB, Coord>, Frame), String> {
    let chart = ChartBuilder::on(area)
        .margin(m.outer)
        .x_label_area_size(m.x_area)
        .y_label_area_size(m.y_area)
        .build_cartesian_2d(key_points(x, xt), key_points(y, yt))
        .map_err(de)?;
    let (x0, y1) = chart.backend_coord(&(x.t(x.lo), y.t(y.lo)));
    let (x1, y0) = chart.backend_coord(&(x.t(x.hi), y.t(y.hi)));
    let rect = PxRect {
        x0: f64::from(x0.min(x1)),
        y0: f64::from(y0.min(y1)),
        x1: f64::from(x0.max(x1)),
        y1: f64::from(y0.max(y1)),
    };
    Ok((chart, Frame { rect, x: *x, y: *y }))
}

/// What the mesh shows besides the grid.
pub(crate) struct MeshText<'s> {
    /// X axis caption.
    pub(crate) x_desc: Option<&'s str>,
    /// Y axis caption.
    pub(crate) y_desc: &'s str,
    /// Whether x ticks get labels (bar charts label categories instead).
    pub(crate) x_labels: bool,
}

/// Draws grid, axes, tick labels and captions, and the minor ticks of log
/// axes (outside the plotting rectangle, on the axes).
pub(crate) fn draw_mesh<DB: DrawingBackend>(
    chart: &mut ChartContext<'_, DB, Coord>,
    root: &DrawingArea<DB, Shift>,
    theme: &Theme,
    frame: &Frame,
    (xt, yt): (&Ticks, &Ticks),
    text: &MeshText<'_>,
) -> DrawResult {
    let (xa, ya) = (frame.x, frame.y);
    let fx = move |v: &f64| tick_label(if xa.log { 10f64.powf(*v) } else { *v });
    let fy = move |v: &f64| tick_label(if ya.log { 10f64.powf(*v) } else { *v });
    let mut mesh = chart.configure_mesh();
    theme.style_mesh(&mut mesh);
    mesh.y_desc(text.y_desc)
        .x_label_formatter(&fx)
        .y_label_formatter(&fy);
    if let Some(d) = text.x_desc {
        mesh.x_desc(d);
    }
    if !text.x_labels {
        mesh.disable_x_mesh().x_labels(0);
    }
    mesh.draw().map_err(de)?;

    let tick = f64::from(theme.px(3.0));
    let style = INK.stroke_width(1);
    let r = frame.rect;
    if xa.log && text.x_labels {
        for &v in &xt.minor {
            if let Some((px, _)) = frame.px((v, ya.lo)) {
                let px = px.round() as i32;
                let (y, y2) = (r.y1 as i32 + 1, (r.y1 + tick) as i32 + 1);
                root.draw(&PathElement::new(vec![(px, y), (px, y2)], style))
                    .map_err(de)?;
            }
        }
    }
    if ya.log {
        for &v in &yt.minor {
            if let Some((_, py)) = frame.px((xa.lo, v)) {
                let py = py.round() as i32;
                let (x, x2) = (r.x0 as i32 - 1, (r.x0 - tick) as i32 - 1);
                root.draw(&PathElement::new(vec![(x2, py), (x, py)], style))
                    .map_err(de)?;
            }
        }
    }
    Ok(())
}

/// A checked linear axis.
pub(crate) fn linear_axis(lo: f64, hi: f64) -> std::result::Result<Axis, String> {
    let (lo, hi) = checked_linear(lo, hi)?;
    Ok(Axis { lo, hi, log: false })
}

/// A checked log axis covering `min..=max` (see [`log_extent`]).
pub(crate) fn log_axis(min: f64, max: f64, pad: f64) -> std::result::Result<Axis, String> {
    let (lo, hi) = log_extent(min, max, pad);
    if !(lo.is_normal() && lo > 0.0 && hi.is_finite()) {
        return Err(format!("log axis range {min:e}..{max:e} cannot be drawn"));
    }
    Ok(Axis { lo, hi, log: true })
}

/// Ticks for an axis drawn over `px` pixels, one label per `per_label` px.
pub(crate) fn ticks_for(axis: &Axis, px: u32, per_label: u32) -> Ticks {
    if axis.log {
        log_ticks(axis.lo, axis.hi)
    } else {
        linear_ticks(
            axis.lo,
            axis.hi,
            (px / per_label.max(1)).clamp(2, 12) as usize,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn log_ticks_label_every_decade_and_mark_minor_ticks() {
        let t = log_ticks(0.001, 100.0);
        assert_eq!(t.major, vec![0.001, 0.01, 0.1, 1.0, 10.0, 100.0]);
        assert_eq!(t.minor.len(), 5 * 8);
        let (lo, hi) = log_extent(0.0015, 45.0, 0.0);
        assert!((lo - 0.0015).abs() < 1e-12 && (hi - 45.0).abs() < 1e-9);
        assert!(t.minor.iter().any(|&v| (v - 0.02).abs() < 1e-12));
    }

    #[test]
    fn log_extent_never_leaves_a_single_labelled_decade() {
        let (lo, hi) = log_extent(4.0, 60.0, 0.0);
        assert_eq!((lo, hi), (1.0, 100.0));
        let (lo, hi) = log_extent(3.0, 8.0, 0.05);
        assert_eq!((lo, hi), (1.0, 10.0));
        let t = log_ticks(lo, hi);
        assert_eq!(t.major, vec![1.0, 2.0, 5.0, 10.0]);
    }

    #[test]
    fn log_ticks_thin_labels_on_very_long_axes() {
        let t = log_ticks(1e-12, 1e12);
        assert!(t.major.len() <= MAX_LABELLED_DECADES + 1, "{:?}", t.major);
        assert!(t.major.len() >= 8);
    }

    #[test]
    fn linear_ticks_use_nice_steps_and_snap_zero() {
        let t = linear_ticks(-0.3, 1.05, 5);
        assert_eq!(t.major, vec![0.0, 0.5, 1.0]);
        let t = linear_ticks(-0.3, 1.05, 10);
        assert_eq!(t.major.first().copied(), Some(-0.2));
        assert!(t.major.iter().all(|v| (-0.3..=1.05).contains(v)));
        assert!(linear_ticks(1.0, 1.0, 5).major.is_empty());
    }
}
