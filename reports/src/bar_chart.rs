//! Grouped bar charts: one cluster per category, one bar per group (e.g. per
//! trajectory: ours vs paper for each method). Missing values leave a gap.

use std::ops::Range;

use plotters::coord::Shift;
use plotters::element::Text;
use plotters::prelude::{DrawingArea, DrawingBackend};
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::RGBColor;
use serde::{Deserialize, Serialize};

use crate::axis::{self, linear_axis, log_axis, ticks_for, Margins, MeshText, Ticks};
use crate::chart::{Chart, Draw};
use crate::check;
use crate::color::Rgb;
use crate::data::{LegendPosition, Series, Size};
use crate::error::{de, DrawResult, Error, Result};
use crate::frame::{Axis, Frame, PxRect};
use crate::legend::{self, Entry, Glyph};
use crate::marks::{Group, Marks};
use crate::paint::{bar_rect, draw_bar, looks, Coverage};
use crate::style::{method_color, paper_tint};
use crate::theme::{fmt_value, Theme};

/// One bar per category for a named group (e.g. a method, or "paper").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BarGroup {
    /// Legend text and colour key.
    pub name: String,
    /// One value per category; `None` draws no bar.
    pub values: Vec<Option<f64>>,
    /// Explicit colour instead of the per-method palette.
    pub color: Option<Rgb>,
    /// The paper's value per category, drawn beside ours in a lighter tint
    /// of the group's colour (empty: no paper bars).
    #[serde(default)]
    pub paper: Vec<Option<f64>>,
}

impl BarGroup {
    /// Builds a group.
    pub fn new(name: impl Into<String>, values: Vec<Option<f64>>) -> Self {
        BarGroup {
            name: name.into(),
            values,
            color: None,
            paper: Vec::new(),
        }
    }

    /// Adds the paper's values (one per category, `None` where the paper
    /// has none): each is drawn right of ours in a lighter tint of this
    /// group's colour, and the chart gets one legend entry "paper". The
    /// slot stays reserved where a value is missing, so bars never shift.
    pub fn with_paper(mut self, paper: Vec<Option<f64>>) -> Self {
        self.paper = paper;
        self
    }

    /// Overrides the palette colour.
    pub fn with_color(mut self, color: Rgb) -> Self {
        self.color = Some(color);
        self
    }

    /// The colour this group is drawn in.
    pub fn resolved_color(&self) -> Rgb {
        self.color.unwrap_or_else(|| method_color(&self.name))
    }
}

/// A grouped bar chart.
///
/// A group named `"<name> (paper)"` that follows a group `<name>` without
/// paper values of its own is taken as that group's paper values (as if
/// given with [`BarGroup::with_paper`]; its own colour is not used).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BarChart {
    /// Title drawn above the plot.
    pub title: String,
    /// Y axis label with unit, e.g. `"ATE [m]"`.
    pub y_label: String,
    /// Optional x axis caption (categories need no unit), e.g. `"trajectory"`.
    pub x_label: Option<String>,
    /// Category names along the x axis.
    pub categories: Vec<String>,
    /// Bar groups; each has one value per category.
    pub groups: Vec<BarGroup>,
    /// Logarithmic y axis (all present values must be > 0).
    pub log_y: bool,
    /// Print each bar's value above it (skipped when bars are too narrow).
    pub show_values: bool,
    /// Legend placement.
    pub legend: LegendPosition,
}

impl BarChart {
    /// An empty chart with title, y label and categories.
    pub fn new(
        title: impl Into<String>,
        y_label: impl Into<String>,
        categories: Vec<String>,
    ) -> Self {
        BarChart {
            title: title.into(),
            y_label: y_label.into(),
            x_label: None,
            categories,
            groups: Vec::new(),
            log_y: false,
            show_values: true,
            legend: LegendPosition::Above,
        }
    }

    /// Adds a group of bars.
    pub fn with_group(mut self, group: BarGroup) -> Self {
        self.groups.push(group);
        self
    }

    /// Sets the x axis caption.
    pub fn with_x_label(mut self, label: impl Into<String>) -> Self {
        self.x_label = Some(label.into());
        self
    }

    /// Switches the logarithmic y axis on or off.
    pub fn with_log_y(mut self, log_y: bool) -> Self {
        self.log_y = log_y;
        self
    }

    /// Switches value labels on or off.
    pub fn with_values_shown(mut self, show: bool) -> Self {
        self.show_values = show;
        self
    }

    /// Sets the legend placement.
    pub fn with_legend(mut self, legend: LegendPosition) -> Self {
        self.legend = legend;
        self
    }

    fn present_values(&self) -> impl Iterator<Item = f64> + '_ {
        self.groups
            .iter()
            .flat_map(|g| g.values.iter().chain(&g.paper).flatten().copied())
    }

    /// The groups with `"<name> (paper)"` groups folded into `<name>`.
    fn paired(&self) -> Vec<BarGroup> {
        let mut out: Vec<BarGroup> = Vec::with_capacity(self.groups.len());
        for g in &self.groups {
            let base = g.name.strip_suffix(" (paper)");
            let owner = base.and_then(|b| {
                out.iter_mut()
                    .rev()
                    .find(|o| o.name == b && o.paper.is_empty())
            });
            match owner {
                Some(o) => o.paper = g.values.clone(),
                None => out.push(g.clone()),
            }
        }
        out
    }
}

impl Chart for BarChart {
    fn title(&self) -> &str {
        &self.title
    }

    fn validate(&self) -> Result<()> {
        let t = self.title.as_str();
        check::label(t, "title", t)?;
        check::label(t, "y_label", &self.y_label)?;
        if self.categories.is_empty() || self.groups.is_empty() {
            return Err(Error::NoData {
                chart: t.to_string(),
            });
        }
        for g in &self.groups {
            check::len(t, &g.name, "values", self.categories.len(), g.values.len())?;
            check::values(t, &g.name, "values", g.values.iter().flatten(), self.log_y)?;
            if !g.paper.is_empty() {
                check::len(t, &g.name, "paper", self.categories.len(), g.paper.len())?;
                check::values(t, &g.name, "paper", g.paper.iter().flatten(), self.log_y)?;
            }
        }
        if self.present_values().next().is_none() {
            return Err(Error::NoData {
                chart: t.to_string(),
            });
        }
        Ok(())
    }

    fn default_size(&self) -> Size {
        Size::new(1000, 620)
    }
}

impl Draw for BarChart {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, marks: &Marks) -> DrawResult {
        let (min, max) = self
            .present_values()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
                (a.min(v), b.max(v))
            });
        let ya = if self.log_y {
            log_axis(min, max, 0.05)?
        } else {
            let y = linear_bar_range(min, max);
            linear_axis(y.start, y.end)?
        };
        let base = if ya.log {
            ya.lo
        } else {
            0.0_f64.clamp(ya.lo, ya.hi)
        };
        let ncat = self.categories.len();
        let xa = Axis {
            lo: 0.0,
            hi: ncat as f64,
            log: false,
        };
        let theme = Theme::for_dims(root.dim_in_pixel());
        let area = theme.titled(root, &self.title)?;
        let groups = self.paired();
        let series: Vec<Series> = groups
            .iter()
            .map(|g| {
                let s = Series::new(&g.name, vec![0.0], vec![0.0]);
                match g.color {
                    Some(c) => s.with_color(c),
                    None => s,
                }
            })
            .collect();
        let colors: Vec<RGBColor> = looks(&series.iter().collect::<Vec<_>>())
            .iter()
            .map(|l| l.color)
            .collect();
        let has_paper = groups.iter().any(|g| !g.paper.is_empty());
        let mut entries: Vec<Entry> = groups
            .iter()
            .zip(&colors)
            .map(|(g, &c)| Entry {
                label: g.name.clone(),
                glyph: Glyph::Swatch(c),
            })
            .collect();
        if has_paper {
            entries.push(Entry {
                label: "paper".to_string(),
                glyph: Glyph::Swatch(paper_tint(Rgb::new(80, 80, 80)).into()),
            });
        }
        let margins = Margins {
            outer: theme.px(18.0),
            x_area: theme.px(if self.x_label.is_some() { 64.0 } else { 40.0 }),
            y_area: theme.px(76.0),
        };
        let yt = ticks_for(&ya, area.dim_in_pixel().1, theme.px(60.0));
        let xt = Ticks::default();
        // Slots per cluster: one per group, two where it has paper values.
        let slots: Vec<usize> = groups
            .iter()
            .map(|g| 1 + usize::from(!g.paper.is_empty()))
            .collect();
        let total = slots.iter().sum::<usize>().max(1);
        let cluster = 0.8;
        let width = cluster / total as f64;
        let bars = |frame: &Frame| -> Vec<(usize, bool, usize, PxRect, f64)> {
            let mut out = Vec::new();
            let mut slot = 0;
            for (gi, g) in groups.iter().enumerate() {
                for (paper, values) in [(false, &g.values), (true, &g.paper)] {
                    if paper && g.paper.is_empty() {
                        continue;
                    }
                    for (ci, v) in values.iter().enumerate() {
                        let Some(v) = *v else { continue };
                        let x0 = ci as f64 + (1.0 - cluster) / 2.0 + slot as f64 * width;
                        let (a, b) = ((x0 + width * 0.06, base), (x0 + width * 0.94, v));
                        if let Some(r) = bar_rect(frame, a, b) {
                            out.push((gi, paper, ci, r, v));
                        }
                    }
                    slot += 1;
                }
            }
            out
        };
        let layout = legend::place(&theme, &area, self.legend, &entries, |a| {
            let (_, frame) = axis::build(a, margins, (&xa, &ya), (&xt, &yt))?;
            let mut cover = Coverage::default();
            for (.., r, _) in bars(&frame) {
                cover.add_rect(r);
            }
            Ok((frame.rect, cover))
        })?;
        let (mut chart, frame) = axis::build(&layout.area, margins, (&xa, &ya), (&xt, &yt))?;
        let text = MeshText {
            x_desc: self.x_label.as_deref(),
            y_desc: &self.y_label,
            x_labels: false,
        };
        axis::draw_mesh(&mut chart, root, &theme, &frame, (&xt, &yt), &text)?;

        // Category names centred under each cluster, in the label area.
        let cat_font = theme.font(16.0).pos(Pos::new(HPos::Center, VPos::Top));
        let r = frame.rect;
        for (i, c) in self.categories.iter().enumerate() {
            if let Some((x, _)) = frame.px((i as f64 + 0.5, ya.lo)) {
                let at = (x.round() as i32, (r.y1 + f64::from(theme.px(8.0))) as i32);
                root.draw(&Text::new(c.clone(), at, cat_font.clone()))
                    .map_err(de)?;
            }
        }
        let bar_px = (r.x1 - r.x0) / ncat as f64 * width;
        let longest = self
            .present_values()
            .map(|v| fmt_value(v).len())
            .max()
            .unwrap_or(1);
        let labels_fit = bar_px >= longest as f64 * 13.0 * 0.62 * f64::from(theme.px(1.0));
        let all = bars(&frame);
        let mut cover = Coverage::default();
        marks.begin(root, Group::Plot, "", &frame.rect)?;
        for (gi, g) in groups.iter().enumerate() {
            for paper in [false, true] {
                let mine: Vec<&(usize, bool, usize, PxRect, f64)> =
                    all.iter().filter(|b| b.0 == gi && b.1 == paper).collect();
                if paper && g.paper.is_empty() {
                    continue;
                }
                let color: RGBColor = if paper {
                    let c = colors[gi];
                    paper_tint(Rgb::new(c.0, c.1, c.2)).into()
                } else {
                    colors[gi]
                };
                marks.begin(
                    root,
                    if paper { Group::Paper } else { Group::Series },
                    &g.name,
                    &frame.rect,
                )?;
                for b in &mine {
                    draw_bar(root, &b.3, color, &mut cover)?;
                }
                marks.end(root)?;
            }
        }
        marks.end(root)?;
        if self.show_values && labels_fit {
            let value_font = theme.font(13.0).pos(Pos::new(HPos::Center, VPos::Bottom));
            for (.., b, v) in &all {
                let at = (
                    ((b.x0 + b.x1) / 2.0).round() as i32,
                    b.y0 as i32 - theme.px(3.0) as i32,
                );
                root.draw(&Text::new(fmt_value(*v), at, value_font.clone()))
                    .map_err(de)?;
            }
        }
        legend::draw(&theme, root, &layout, &entries)
    }
}

/// Linear bar axis: always includes 0, with head-room above the tallest bar.
fn linear_bar_range(min: f64, max: f64) -> Range<f64> {
    let lo = min.min(0.0);
    let hi = max.max(0.0);
    let span = if hi > lo { hi - lo } else { 1.0 };
    let lo = if lo < 0.0 { lo - 0.08 * span } else { 0.0 };
    let hi = if hi > 0.0 || lo == 0.0 {
        hi + 0.22 * span
    } else {
        0.0
    };
    lo..hi
}

#[cfg(test)]
mod tests {
    use super::linear_bar_range;

    #[test]
    fn linear_bar_range_includes_zero_and_headroom() {
        let r = linear_bar_range(2.0, 10.0);
        assert_eq!(r.start, 0.0);
        assert!(r.end > 10.0);
        let r = linear_bar_range(-5.0, -1.0);
        assert!(r.start < -5.0 && r.end == 0.0);
    }
}
