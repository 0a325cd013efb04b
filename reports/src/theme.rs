//! The shared look of all charts: font sizes scaled to the image, grid and
//! axis styling, tick formatting and legend boxes.

use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::Ranged;
use plotters::coord::Shift;
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::{Color, IntoFont, RGBColor, TextStyle, BLACK};

use crate::error::de;
use crate::font::FAMILY;

/// Scale factor and derived sizes for one image.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Theme {
    scale: f64,
}

/// Dark grey used for axes and text that is not a title.
pub(crate) const INK: RGBColor = RGBColor(40, 40, 40);

impl Theme {
    /// Sizes are designed for 1000x620 px and scale with the smaller ratio.
    pub(crate) fn for_dims((w, h): (u32, u32)) -> Self {
        let scale = (f64::from(w) / 1000.0)
            .min(f64::from(h) / 620.0)
            .clamp(0.45, 4.0);
        Theme { scale }
    }

    /// A length in pixels scaled from its 1000x620 design value.
    pub(crate) fn px(&self, base: f64) -> u32 {
        (base * self.scale).round().max(1.0) as u32
    }

    /// Font size in pixels, rounded to an even number: plotters positions
    /// each glyph at `size / 2 + top`, truncated, so odd sizes shift some
    /// glyphs (e.g. the decimal point) by a pixel.
    fn font_px(&self, base: f64) -> f64 {
        ((base * self.scale / 2.0).round() * 2.0).max(8.0)
    }

    /// Text style at a design size.
    pub(crate) fn font(&self, base: f64) -> TextStyle<'static> {
        (FAMILY, self.font_px(base)).into_font().color(&INK)
    }

    /// Title text style.
    pub(crate) fn title_font(&self) -> TextStyle<'static> {
        (FAMILY, self.font_px(26.0)).into_font().color(&BLACK)
    }

    /// Draws the title at the top of `root` and returns the area below it.
    pub(crate) fn titled<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        title: &str,
    ) -> Result<DrawingArea<DB, Shift>, String> {
        let top = self.px(10.0) as i32;
        root.margin(top, 0, 0, 0)
            .titled(title, self.title_font())
            .map_err(de)
    }

    /// Data line width.
    pub(crate) fn line_width(&self) -> u32 {
        self.px(2.2)
    }

    /// Marker radius.
    pub(crate) fn marker_radius(&self) -> u32 {
        self.px(4.0)
    }

    /// Radius of the small points of pointwise series.
    pub(crate) fn point_radius(&self) -> f64 {
        (2.0 * self.scale).max(1.0)
    }

    /// Applies grid, axis and label styling to a mesh.
    pub(crate) fn style_mesh<X, Y, DB>(&self, mesh: &mut MeshStyle<'_, '_, X, Y, DB>)
    where
        X: Ranged,
        Y: Ranged,
        DB: DrawingBackend,
    {
        mesh.bold_line_style(BLACK.mix(0.12).stroke_width(1))
            .light_line_style(BLACK.mix(0.05).stroke_width(1))
            .max_light_lines(1)
            .axis_style(INK.stroke_width(self.px(1.2)))
            .label_style(self.font(16.0))
            .axis_desc_style(self.font(19.0))
            .set_all_tick_mark_size(self.px(5.0));
    }
}

/// Formats a tick value compactly: `0`, `0.25`, `1500`, `1e-4`, `2.5e6`.
pub(crate) fn fmt_tick(v: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v == 0.0 {
            "0".to_string()
        } else {
            v.to_string()
        };
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        let s = format!("{v:.1e}");
        // "1.0e-4" -> "1e-4"
        return s.replace(".0e", "e");
    }
    let decimals = (3 - a.log10().floor() as i32).clamp(0, 6) as usize;
    trim_zeros(format!("{v:.decimals$}"))
}

/// Formats a data value with three significant digits (bar labels).
pub(crate) fn fmt_value(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-3..1e6).contains(&a) {
        return format!("{v:.2e}");
    }
    let decimals = if a == 0.0 {
        0
    } else {
        (2 - a.log10().floor() as i32).clamp(0, 6) as usize
    };
    format!("{v:.decimals$}")
}

fn trim_zeros(s: String) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// Padded `[lo, hi]` for a linear axis covering `min..max`.
pub(crate) fn linear_range(min: f64, max: f64, pad_frac: f64) -> (f64, f64) {
    if max > min {
        let pad = (max - min) * pad_frac;
        (min - pad, max + pad)
    } else {
        let half = if min == 0.0 { 1.0 } else { min.abs() * 0.1 };
        (min - half, max + half)
    }
}

/// Makes a linear axis range safe for plotters' tick search, which loops
/// forever on infinite spans and misbehaves on spans that vanish next to
/// the values' magnitude: the span must be finite, and thin spans are
/// widened to a relative 1e-9 around their centre.
pub(crate) fn checked_linear(lo: f64, hi: f64) -> Result<(f64, f64), String> {
    let span = hi - lo;
    if !(lo.is_finite() && hi.is_finite() && span.is_finite()) {
        return Err(format!("axis range {lo:e}..{hi:e} is too wide to draw"));
    }
    let min_span = lo.abs().max(hi.abs()) * 1e-9;
    if span < min_span {
        let c = lo / 2.0 + hi / 2.0;
        return Ok((c - min_span / 2.0, c + min_span / 2.0));
    }
    Ok((lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fmt_tick_is_compact_for_typical_values() {
        assert_eq!(fmt_tick(0.0), "0");
        assert_eq!(fmt_tick(0.25), "0.25");
        assert_eq!(fmt_tick(1500.0), "1500");
        assert_eq!(fmt_tick(12.5), "12.5");
        assert_eq!(fmt_tick(-2.0), "-2");
        assert_eq!(fmt_tick(1e-4), "1e-4");
        assert_eq!(fmt_tick(2.5e6), "2.5e6");
    }

    #[test]
    fn fmt_value_keeps_three_significant_digits() {
        assert_eq!(fmt_value(5.0234), "5.02");
        assert_eq!(fmt_value(123.4), "123");
        assert_eq!(fmt_value(0.01234), "0.0123");
        assert_eq!(fmt_value(0.0), "0");
    }

    #[test]
    fn ranges_pad_degenerate_input() {
        assert_eq!(linear_range(0.0, 0.0, 0.05), (-1.0, 1.0));
        let (lo, hi) = linear_range(0.0, 10.0, 0.05);
        assert!((lo + 0.5).abs() < 1e-12 && (hi - 10.5).abs() < 1e-12);
    }

    #[test]
    fn checked_ranges_reject_infinite_and_widen_thin_spans() {
        assert!(checked_linear(-1e308, 1e308).is_err());
        assert!(checked_linear(0.0, f64::INFINITY).is_err());
        let (lo, hi) = checked_linear(1.0, 1.0 + 1e-15).unwrap();
        assert!(hi - lo >= 1e-9 * 0.999 && lo < 1.0 && hi > 1.0);
        assert_eq!(checked_linear(0.0, 2.0).unwrap(), (0.0, 2.0));
    }
}
