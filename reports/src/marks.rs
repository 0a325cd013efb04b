//! Structure marks in SVG output: the plotting rectangle and each series
//! become `<g>` groups, so [`crate::svg_check`] can tell data from axes,
//! labels and legend.
//!
//! plotters' SVG backend writes no groups, so while drawing an SVG the
//! charts emit sentinel rectangles in reserved colours; [`finish_svg`]
//! replaces each with `<g class="plot" data-plot="x0 y0 x1 y1">`,
//! `<g class="series" data-name="...">` (also `band`, `paper`) or `</g>`.
//! PNG output gets no sentinels.

use std::cell::RefCell;

use plotters::coord::Shift;
use plotters::element::Rectangle;
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::{Color, RGBColor};

use crate::error::{de, DrawResult};
use crate::escape::escape_html;
use crate::frame::{round, PxRect};

/// What a marked group holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Group {
    /// The plotting rectangle: everything inside is data.
    Plot,
    /// One series (lines, points or bars of one legend entry).
    Series,
    /// A confidence band.
    Band,
    /// The paper's bars beside a series.
    Paper,
}

impl Group {
    fn sentinel(self) -> RGBColor {
        match self {
            Group::Plot => RGBColor(1, 2, 3),
            Group::Series => RGBColor(1, 2, 4),
            Group::Band => RGBColor(1, 2, 5),
            Group::Paper => RGBColor(1, 2, 6),
        }
    }

    fn class(self) -> &'static str {
        match self {
            Group::Plot => "plot",
            Group::Series => "series",
            Group::Band => "band",
            Group::Paper => "paper",
        }
    }
}

const END: RGBColor = RGBColor(1, 2, 7);

/// Records group marks while a chart is drawn.
///
/// `pub` only because the sealed `Draw` trait names it; this module is
/// private, so it is not part of the crate's API.
#[derive(Debug, Default)]
pub struct Marks {
    enabled: bool,
    opened: RefCell<Vec<(Group, String)>>,
}

impl Marks {
    /// Marks that emit sentinels (SVG) or do nothing (PNG).
    pub(crate) fn new(enabled: bool) -> Self {
        Marks {
            enabled,
            opened: RefCell::new(Vec::new()),
        }
    }

    /// Opens a group; `rect` is the plotting rectangle (recorded for
    /// [`Group::Plot`]).
    pub(crate) fn begin<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        group: Group,
        name: &str,
        rect: &PxRect,
    ) -> DrawResult {
        if !self.enabled {
            return Ok(());
        }
        self.opened.borrow_mut().push((group, name.to_string()));
        let (a, b) = match group {
            Group::Plot => (round((rect.x0, rect.y0)), round((rect.x1, rect.y1))),
            _ => ((0, 0), (1, 1)),
        };
        root.draw(&Rectangle::new([a, b], group.sentinel().filled()))
            .map_err(de)
    }

    /// Closes the innermost open group.
    pub(crate) fn end<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult {
        if !self.enabled {
            return Ok(());
        }
        root.draw(&Rectangle::new([(0, 0), (1, 1)], END.filled()))
            .map_err(de)
    }

    /// The groups opened, in order.
    pub(crate) fn take(&self) -> Vec<(Group, String)> {
        std::mem::take(&mut self.opened.borrow_mut())
    }
}

fn hex(c: RGBColor) -> String {
    format!("fill=\"#{:02X}{:02X}{:02X}\"", c.0, c.1, c.2)
}

/// Reads a numeric attribute from one SVG element line.
fn attr(line: &str, name: &str) -> Option<f64> {
    let key = format!(" {name}=\"");
    let start = line.find(&key)? + key.len();
    let end = start + line[start..].find('"')?;
    line[start..end].parse().ok()
}

/// Replaces the sentinels of `svg` by `<g>` groups, naming them from `opened`.
pub(crate) fn finish_svg(svg: &str, opened: &[(Group, String)]) -> String {
    let end = hex(END);
    let mut names = opened.iter();
    let mut out = String::with_capacity(svg.len() + 64 * opened.len());
    for line in svg.lines() {
        let is_rect = line.trim_start().starts_with("<rect");
        let group = [Group::Plot, Group::Series, Group::Band, Group::Paper]
            .into_iter()
            .find(|g| is_rect && line.contains(&hex(g.sentinel())));
        if let Some(g) = group {
            let name = names
                .next()
                .filter(|(og, _)| *og == g)
                .map_or("", |(_, n)| n.as_str());
            out.push_str(&format!("<g class=\"{}\"", g.class()));
            if g == Group::Plot {
                let v = |k| attr(line, k).unwrap_or(0.0);
                let (x, y) = (v("x"), v("y"));
                out.push_str(&format!(
                    " data-plot=\"{} {} {} {}\"",
                    x,
                    y,
                    x + v("width"),
                    y + v("height")
                ));
            } else {
                out.push_str(&format!(" data-name=\"{}\"", escape_html(name)));
            }
            out.push_str(">\n");
        } else if is_rect && line.contains(&end) {
            out.push_str("</g>\n");
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}
