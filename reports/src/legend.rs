//! Legends: a centred, wrapping strip between the title and the plot, or a
//! box in a corner of the plot. [`LegendPosition::Auto`] puts the box in a
//! corner where it covers no drawn data (counted from the data's pixel
//! footprint) and falls back to the strip when every corner is taken.

use plotters::coord::Shift;
use plotters::element::{Circle, PathElement, Rectangle, Text};
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::{Color, RGBColor, BLACK, WHITE};

use crate::data::{LegendPosition, SeriesStyle};
use crate::error::{de, DrawResult};
use crate::frame::{dash, round, PxRect};
use crate::paint::{Coverage, Look};
use crate::theme::Theme;

/// What an entry's sample looks like.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Glyph {
    /// A line / marker sample of a series.
    Line(Look),
    /// A filled square (bar charts).
    Swatch(RGBColor),
}

/// One legend entry.
#[derive(Debug, Clone)]
pub(crate) struct Entry {
    pub(crate) label: String,
    pub(crate) glyph: Glyph,
}

/// Where the legend ends up.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Placement {
    /// No legend.
    Hidden,
    /// The strip above the plot.
    Above,
    /// A box with this top-left corner (backend pixels).
    Inside((f64, f64)),
}

/// One laid-out row: (entry index, x offset) pairs and the row width.
type Row = (Vec<(usize, i32)>, i32);

/// A legend strip (if any) and the area left for the plot.
type Split<DB> = (Option<DrawingArea<DB, Shift>>, DrawingArea<DB, Shift>);

fn glyph_len(theme: &Theme) -> i32 {
    theme.px(26.0) as i32
}

fn text_gap(theme: &Theme) -> i32 {
    theme.px(8.0) as i32
}

fn row_height(theme: &Theme) -> i32 {
    theme.px(24.0) as i32
}

fn text_width<DB: DrawingBackend>(
    theme: &Theme,
    area: &DrawingArea<DB, Shift>,
    s: &str,
) -> Result<i32, String> {
    let (w, _) = area.estimate_text_size(s, &theme.font(16.0)).map_err(de)?;
    Ok(w as i32)
}

/// Wraps entries into rows that fit the area's width.
fn layout<DB: DrawingBackend>(
    theme: &Theme,
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<Vec<Row>, String> {
    let avail = area.dim_in_pixel().0 as i32 - 2 * theme.px(18.0) as i32;
    let glyph_w = glyph_len(theme) + text_gap(theme);
    let gap = theme.px(22.0) as i32;
    let mut rows: Vec<Row> = Vec::new();
    let mut cur: Vec<(usize, i32)> = Vec::new();
    let mut x = 0;
    for (i, e) in entries.iter().enumerate() {
        let w = glyph_w + text_width(theme, area, &e.label)?;
        if !cur.is_empty() && x + gap + w > avail {
            rows.push((std::mem::take(&mut cur), x));
            x = 0;
        }
        if !cur.is_empty() {
            x += gap;
        }
        cur.push((i, x));
        x += w;
    }
    if !cur.is_empty() {
        rows.push((cur, x));
    }
    Ok(rows)
}

/// Splits `area` into (legend strip, rest) for the strip placement.
pub(crate) fn split<DB: DrawingBackend>(
    theme: &Theme,
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<Split<DB>, String> {
    if entries.is_empty() {
        return Ok((None, area.clone()));
    }
    let rows = layout(theme, area, entries)?.len() as i32;
    let h = rows * row_height(theme) + theme.px(8.0) as i32;
    let (top, rest) = area.split_vertically(h);
    Ok((Some(top), rest))
}

/// Size of the corner box for `entries`.
pub(crate) fn box_size<DB: DrawingBackend>(
    theme: &Theme,
    area: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> Result<(f64, f64), String> {
    let mut w = 0;
    for e in entries {
        w = w.max(text_width(theme, area, &e.label)?);
    }
    let pad = theme.px(8.0) as i32;
    let width = 2 * pad + glyph_len(theme) + text_gap(theme) + w;
    let height = 2 * pad + entries.len() as i32 * row_height(theme);
    Ok((f64::from(width), f64::from(height)))
}

/// Picks a corner for the box: the caller's, or with `Auto` the first of
/// upper right, upper left, lower right, lower left that covers nothing
/// drawn; `None` when no corner is free (or the box does not fit).
pub(crate) fn choose_corner(
    pos: LegendPosition,
    plot: &PxRect,
    size: (f64, f64),
    margin: f64,
    cover: &Coverage,
) -> Option<(f64, f64)> {
    let (w, h) = size;
    if w + 2.0 * margin > plot.x1 - plot.x0 || h + 2.0 * margin > plot.y1 - plot.y0 {
        return None;
    }
    let left = plot.x0 + margin;
    let right = plot.x1 - margin - w;
    let top = plot.y0 + margin;
    let bottom = plot.y1 - margin - h;
    let corner = |p: LegendPosition| match p {
        LegendPosition::UpperLeft => Some((left, top)),
        LegendPosition::UpperRight => Some((right, top)),
        LegendPosition::LowerLeft => Some((left, bottom)),
        LegendPosition::LowerRight => Some((right, bottom)),
        _ => None,
    };
    if pos != LegendPosition::Auto {
        return corner(pos);
    }
    [
        LegendPosition::UpperRight,
        LegendPosition::UpperLeft,
        LegendPosition::LowerRight,
        LegendPosition::LowerLeft,
    ]
    .into_iter()
    .filter_map(corner)
    .find(|&(x, y)| {
        let r = PxRect {
            x0: x,
            y0: y,
            x1: x + w,
            y1: y + h,
        };
        cover.hits(&r) == 0
    })
}

fn draw_glyph<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    theme: &Theme,
    (x, y): (i32, i32),
    glyph: Glyph,
) -> DrawResult {
    let len = glyph_len(theme);
    match glyph {
        Glyph::Swatch(c) => {
            let s = theme.px(14.0) as i32;
            let off = (len - s) / 2;
            area.draw(&Rectangle::new(
                [(x + off, y - s / 2), (x + off + s, y + s / 2)],
                c.filled(),
            ))
            .map_err(de)?;
        }
        Glyph::Line(look) => {
            if look.has_line() {
                let line = look.color.stroke_width(look.line_width(theme));
                let run = [
                    (f64::from(x), f64::from(y)),
                    (f64::from(x + len), f64::from(y)),
                ];
                for piece in dash(&run, &look.dash_pattern(theme)) {
                    let pts: Vec<(i32, i32)> = piece.into_iter().map(round).collect();
                    area.draw(&PathElement::new(pts, line)).map_err(de)?;
                }
            }
            if let Some(r) = look.marker_radius(theme) {
                let r = r.round().max(1.0) as u32;
                let dot = look.color.filled();
                let xs: &[i32] = match look.style {
                    SeriesStyle::Points | SeriesStyle::PointsLine => {
                        &[len / 6, len / 2, 5 * len / 6]
                    }
                    _ => &[len / 2],
                };
                for &dx in xs {
                    area.draw(&Circle::new((x + dx, y), r, dot)).map_err(de)?;
                }
            }
        }
    }
    Ok(())
}

/// Draws `entries` as centred rows into a strip made by [`split`].
pub(crate) fn draw_strip<DB: DrawingBackend>(
    theme: &Theme,
    strip: &DrawingArea<DB, Shift>,
    entries: &[Entry],
) -> DrawResult {
    let width = strip.dim_in_pixel().0 as i32;
    let text_x = glyph_len(theme) + text_gap(theme);
    let font = theme.font(16.0).pos(Pos::new(HPos::Left, VPos::Center));
    for (row, (items, row_w)) in layout(theme, strip, entries)?.into_iter().enumerate() {
        let y = row as i32 * row_height(theme) + row_height(theme) / 2 + theme.px(3.0) as i32;
        let x0 = (width - row_w) / 2;
        for (i, dx) in items {
            let e = &entries[i];
            let x = x0 + dx;
            draw_glyph(strip, theme, (x, y), e.glyph)?;
            strip
                .draw(&Text::new(e.label.clone(), (x + text_x, y), font.clone()))
                .map_err(de)?;
        }
    }
    Ok(())
}

/// Draws the corner box with its top-left corner at `at` (backend pixels).
pub(crate) fn draw_box<DB: DrawingBackend>(
    theme: &Theme,
    root: &DrawingArea<DB, Shift>,
    at: (f64, f64),
    size: (f64, f64),
    entries: &[Entry],
) -> DrawResult {
    let (x0, y0) = round(at);
    let (x1, y1) = round((at.0 + size.0, at.1 + size.1));
    root.draw(&Rectangle::new(
        [(x0, y0), (x1, y1)],
        WHITE.mix(0.9).filled(),
    ))
    .map_err(de)?;
    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK.mix(0.35)))
        .map_err(de)?;
    let pad = theme.px(8.0) as i32;
    let font = theme.font(16.0).pos(Pos::new(HPos::Left, VPos::Center));
    let text_x = glyph_len(theme) + text_gap(theme);
    for (i, e) in entries.iter().enumerate() {
        let y = y0 + pad + i as i32 * row_height(theme) + row_height(theme) / 2;
        let x = x0 + pad;
        draw_glyph(root, theme, (x, y), e.glyph)?;
        root.draw(&Text::new(e.label.clone(), (x + text_x, y), font.clone()))
            .map_err(de)?;
    }
    Ok(())
}

/// The plot area after the legend took its place.
pub(crate) struct Layout<DB: DrawingBackend> {
    /// Area for the chart (axes and plot).
    pub(crate) area: DrawingArea<DB, Shift>,
    /// The strip, for [`Placement::Above`].
    pub(crate) strip: Option<DrawingArea<DB, Shift>>,
    /// Where the legend goes.
    pub(crate) placement: Placement,
    /// Size of the corner box.
    pub(crate) size: (f64, f64),
}

/// Decides the legend's place. `probe` builds the chart on an area without
/// drawing and returns the plotting rectangle and the data's footprint.
pub(crate) fn place<DB, F>(
    theme: &Theme,
    area: &DrawingArea<DB, Shift>,
    pos: LegendPosition,
    entries: &[Entry],
    probe: F,
) -> Result<Layout<DB>, String>
where
    DB: DrawingBackend,
    F: Fn(&DrawingArea<DB, Shift>) -> Result<(PxRect, Coverage), String>,
{
    let above = |area: &DrawingArea<DB, Shift>| -> Result<Layout<DB>, String> {
        let (strip, rest) = split(theme, area, entries)?;
        Ok(Layout {
            area: rest,
            strip,
            placement: Placement::Above,
            size: (0.0, 0.0),
        })
    };
    if entries.is_empty() || pos == LegendPosition::Hidden {
        return Ok(Layout {
            area: area.clone(),
            strip: None,
            placement: Placement::Hidden,
            size: (0.0, 0.0),
        });
    }
    if pos == LegendPosition::Above {
        return above(area);
    }
    let size = box_size(theme, area, entries)?;
    let (rect, cover) = probe(area)?;
    let margin = f64::from(theme.px(10.0));
    match choose_corner(pos, &rect, size, margin, &cover) {
        Some(at) => Ok(Layout {
            area: area.clone(),
            strip: None,
            placement: Placement::Inside(at),
            size,
        }),
        None => above(area),
    }
}

/// Draws the legend where [`place`] put it.
pub(crate) fn draw<DB: DrawingBackend>(
    theme: &Theme,
    root: &DrawingArea<DB, Shift>,
    layout: &Layout<DB>,
    entries: &[Entry],
) -> DrawResult {
    match layout.placement {
        Placement::Hidden => Ok(()),
        Placement::Above => match &layout.strip {
            Some(strip) => draw_strip(theme, strip, entries),
            None => Ok(()),
        },
        Placement::Inside(at) => draw_box(theme, root, at, layout.size, entries),
    }
}
