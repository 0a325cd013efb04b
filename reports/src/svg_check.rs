//! Checks on a rendered SVG figure: what a reader would stop at, found
//! mechanically. [`check_svg`] reports
//!
//! - data drawn outside its plotting rectangle (every coordinate of every
//!   line, polyline, polygon, rectangle and circle inside a
//!   `<g class="plot">` group must lie inside the rectangle in its
//!   `data-plot` attribute, within [`COORD_TOLERANCE_PX`]);
//! - two series of one plot whose colours differ by less than
//!   [`MIN_SERIES_DELTA_E`] (CIEDE2000), series being the
//!   `<g class="series">` groups;
//! - two texts whose bounding boxes overlap, with widths measured from the
//!   embedded DejaVu Sans metrics at the rendered size.
//!
//! The groups are written by this crate's renderers (see the `marks`
//! module), so the check applies to any SVG they produce; an SVG without
//! them is only checked for overlapping text.
//!
//! ```
//! use reports::{svg_check::check_svg, Chart, LineChart, Series, Size};
//! # fn main() -> reports::Result<()> {
//! let chart = LineChart::new("ATE", "time [s]", "ATE [m]")
//!     .with_series(Series::new("PiDR", vec![0.0, 1.0], vec![0.0, 2.0]));
//! let svg = chart.render_svg_string(Size::new(600, 400))?;
//! assert!(check_svg(&svg).is_empty(), "{:?}", check_svg(&svg));
//! # Ok(())
//! # }
//! ```

use std::fmt;

use plotters::style::{FontDesc, FontFamily, FontStyle};

use crate::color::ciede2000;
use crate::color::Rgb;
use crate::font::{self, FAMILY};
use crate::style::MIN_SERIES_DELTA_E;

/// How far (pixels) a coordinate may lie outside the plotting rectangle
/// before it counts: rounding to whole pixels moves points by at most 0.5.
pub const COORD_TOLERANCE_PX: f64 = 0.5;

/// How far (pixels) two text boxes may overlap before it counts: glyph
/// boxes include side bearings, so boxes of touching texts overlap a little.
pub const TEXT_OVERLAP_TOLERANCE_PX: f64 = 1.0;

/// One defect found in an SVG.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Problem {
    /// A data primitive has a coordinate outside its plotting rectangle.
    OutsidePlot {
        /// The element, e.g. `polyline` of series `PiDR`.
        element: String,
        /// The offending point.
        point: (f64, f64),
        /// The plotting rectangle `[x0, y0, x1, y1]`.
        plot: [f64; 4],
    },
    /// Two series of one plot look alike.
    ColorsTooClose {
        /// First series name.
        a: String,
        /// Second series name.
        b: String,
        /// Their CIEDE2000 difference.
        delta_e: f64,
    },
    /// Two texts overlap.
    TextOverlap {
        /// First text.
        a: String,
        /// Second text.
        b: String,
    },
    /// The document could not be read.
    Malformed {
        /// What went wrong.
        message: String,
    },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::OutsidePlot {
                element,
                point,
                plot,
            } => write!(
                f,
                "{element} has point ({}, {}) outside the plot {plot:?}",
                point.0, point.1
            ),
            Problem::ColorsTooClose { a, b, delta_e } => write!(
                f,
                "series '{a}' and '{b}' differ by CIEDE2000 {delta_e:.1} (< {MIN_SERIES_DELTA_E})"
            ),
            Problem::TextOverlap { a, b } => write!(f, "text '{a}' overlaps text '{b}'"),
            Problem::Malformed { message } => write!(f, "malformed SVG: {message}"),
        }
    }
}

/// One element of the document as the scanner sees it.
#[derive(Debug, Clone)]
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    /// Text content (for `<text>`).
    text: String,
    /// Closing tag (`</g>`).
    closing: bool,
}

impl Element {
    fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    fn num(&self, key: &str) -> Option<f64> {
        self.attr(key)?.trim().parse().ok()
    }
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&#39;", "'")
        .replace("&amp;", "&")
}

/// A small scanner for the SVG subset plotters writes: elements with
/// quoted attributes, `<text>` with character content, `<g>` nesting.
fn scan(svg: &str) -> Result<Vec<Element>, String> {
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(start) = rest.find('<') {
        rest = &rest[start + 1..];
        if rest.starts_with('?') || rest.starts_with('!') {
            let end = rest.find('>').ok_or("unterminated declaration")?;
            rest = &rest[end + 1..];
            continue;
        }
        let closing = rest.starts_with('/');
        if closing {
            rest = &rest[1..];
        }
        let name_end = rest
            .find(|c: char| c.is_whitespace() || c == '>' || c == '/')
            .ok_or("unterminated tag")?;
        let name = rest[..name_end].to_string();
        rest = &rest[name_end..];
        let mut attrs = Vec::new();
        loop {
            rest = rest.trim_start();
            if rest.starts_with("/>") {
                rest = &rest[2..];
                break;
            }
            if let Some(r) = rest.strip_prefix('>') {
                rest = r;
                break;
            }
            let eq = rest
                .find('=')
                .ok_or_else(|| format!("attribute without value in <{name}>"))?;
            let key = rest[..eq].trim().to_string();
            rest = rest[eq + 1..].trim_start();
            let quote = rest.chars().next().ok_or("unterminated attribute")?;
            if quote != '"' && quote != '\'' {
                return Err(format!("unquoted attribute {key} in <{name}>"));
            }
            let end = rest[1..]
                .find(quote)
                .ok_or("unterminated attribute value")?;
            attrs.push((key, unescape(&rest[1..1 + end])));
            rest = &rest[end + 2..];
        }
        let mut text = String::new();
        if name == "text" && !closing {
            let end = rest.find("</text>").ok_or("unterminated <text>")?;
            text = unescape(rest[..end].trim());
            rest = &rest[end + "</text>".len()..];
        }
        out.push(Element {
            name,
            attrs,
            text,
            closing,
        });
    }
    Ok(out)
}

/// Parses `points="x,y x,y ..."`.
fn points(list: &str) -> Vec<(f64, f64)> {
    list.split_whitespace()
        .filter_map(|p| {
            let (x, y) = p.split_once(',')?;
            Some((x.trim().parse().ok()?, y.trim().parse().ok()?))
        })
        .collect()
}

/// Every coordinate an element draws at (circles: their extreme points).
fn coordinates(e: &Element) -> Vec<(f64, f64)> {
    let n = |k| e.num(k).unwrap_or(0.0);
    match e.name.as_str() {
        "line" => vec![(n("x1"), n("y1")), (n("x2"), n("y2"))],
        "polyline" | "polygon" => points(e.attr("points").unwrap_or("")),
        "rect" => {
            let (x, y) = (n("x"), n("y"));
            vec![(x, y), (x + n("width"), y + n("height"))]
        }
        "circle" => {
            let (x, y, r) = (n("cx"), n("cy"), n("r"));
            vec![(x - r, y), (x + r, y), (x, y - r), (x, y + r)]
        }
        _ => Vec::new(),
    }
}

/// The colour an element is drawn in (`stroke`, else `fill`).
fn color_of(e: &Element) -> Option<Rgb> {
    let parse = |v: &str| {
        let h = v.strip_prefix('#')?;
        if h.len() != 6 {
            return None;
        }
        let c = |i: usize| u8::from_str_radix(&h[i..i + 2], 16).ok();
        Some(Rgb::new(c(0)?, c(2)?, c(4)?))
    };
    ["stroke", "fill"]
        .iter()
        .filter_map(|k| e.attr(k))
        .find_map(parse)
}

/// A text's box `[x0, y0, x1, y1]`, from the embedded font's metrics.
fn text_box(e: &Element) -> Option<[f64; 4]> {
    let svg_size = e.num("font-size")?;
    // plotters writes `size / 1.24` as the SVG font size.
    let size = svg_size * 1.24;
    let (w, h) = FontDesc::new(FontFamily::Name(FAMILY), size, FontStyle::Normal)
        .box_size(&e.text)
        .map(|(w, h)| (f64::from(w), f64::from(h)))
        // a conservative estimate when the font cannot measure the text
        .unwrap_or((0.62 * size * e.text.chars().count() as f64, size));
    let (x, y) = (e.num("x")?, e.num("y")?);
    let dx0 = match e.attr("text-anchor").unwrap_or("start") {
        "middle" => -w / 2.0,
        "end" => -w,
        _ => 0.0,
    };
    let dy0 = match e.attr("dy").unwrap_or("") {
        "0.76em" => 0.0,
        "0.5ex" => -h / 2.0,
        "-0.5ex" => -h,
        _ => -0.8 * h,
    };
    let (dx1, dy1) = (dx0 + w, dy0 + h);
    let transform = e.attr("transform").unwrap_or("");
    let b = if transform.starts_with("rotate(270") {
        [x + dy0, y - dx1, x + dy1, y - dx0]
    } else if transform.starts_with("rotate(90") {
        [x - dy1, y + dx0, x - dy0, y + dx1]
    } else {
        [x + dx0, y + dy0, x + dx1, y + dy1]
    };
    Some(b)
}

/// Runs every check on `svg` and lists the problems found (empty: none).
pub fn check_svg(svg: &str) -> Vec<Problem> {
    let elements = match scan(svg) {
        Ok(e) => e,
        Err(message) => return vec![Problem::Malformed { message }],
    };
    if font::ensure_registered().is_err() {
        return vec![Problem::Malformed {
            message: "the embedded font could not be registered".into(),
        }];
    }
    let mut problems = Vec::new();
    // Group stack: (class, plot rectangle, series name).
    let mut stack: Vec<(String, Option<[f64; 4]>, String)> = Vec::new();
    // Per plot: (series name, colour) in order.
    let mut series_colors: Vec<(String, Rgb)> = Vec::new();
    let mut texts: Vec<(String, [f64; 4])> = Vec::new();
    for e in &elements {
        if e.name == "g" {
            if e.closing {
                if let Some((class, ..)) = stack.pop() {
                    if class == "plot" {
                        check_colors(&series_colors, &mut problems);
                        series_colors.clear();
                    }
                }
            } else {
                let class = e.attr("class").unwrap_or("").to_string();
                let plot = e.attr("data-plot").map(|p| {
                    let v: Vec<f64> = p
                        .split_whitespace()
                        .filter_map(|n| n.parse().ok())
                        .collect();
                    [
                        v.first().copied().unwrap_or(0.0),
                        v.get(1).copied().unwrap_or(0.0),
                        v.get(2).copied().unwrap_or(0.0),
                        v.get(3).copied().unwrap_or(0.0),
                    ]
                });
                let name = e.attr("data-name").unwrap_or("").to_string();
                stack.push((class, plot, name));
            }
            continue;
        }
        if e.name == "text" && !e.closing {
            if !e.text.trim().is_empty() {
                if let Some(b) = text_box(e) {
                    texts.push((e.text.clone(), b));
                }
            }
            continue;
        }
        let Some(plot) = stack.iter().rev().find_map(|(_, p, _)| *p) else {
            continue;
        };
        let series = stack.iter().rev().find(|(c, ..)| c == "series");
        let label = stack
            .iter()
            .rev()
            .find(|(c, ..)| c != "plot")
            .map_or(String::new(), |(c, _, n)| format!(" of {c} '{n}'"));
        let t = COORD_TOLERANCE_PX;
        if let Some(&p) = coordinates(e).iter().find(|&&(x, y)| {
            !(x >= plot[0] - t && x <= plot[2] + t && y >= plot[1] - t && y <= plot[3] + t)
        }) {
            problems.push(Problem::OutsidePlot {
                element: format!("{}{label}", e.name),
                point: p,
                plot,
            });
        }
        if let (Some((_, _, name)), Some(c)) = (series, color_of(e)) {
            if !series_colors.iter().any(|(n, _)| n == name) {
                series_colors.push((name.clone(), c));
            }
        }
    }
    check_texts(&texts, &mut problems);
    problems
}

fn check_colors(series: &[(String, Rgb)], problems: &mut Vec<Problem>) {
    for (i, (a, ca)) in series.iter().enumerate() {
        for (b, cb) in &series[i + 1..] {
            let d = ciede2000(*ca, *cb);
            if d < MIN_SERIES_DELTA_E {
                problems.push(Problem::ColorsTooClose {
                    a: a.clone(),
                    b: b.clone(),
                    delta_e: d,
                });
            }
        }
    }
}

fn check_texts(texts: &[(String, [f64; 4])], problems: &mut Vec<Problem>) {
    let t = TEXT_OVERLAP_TOLERANCE_PX;
    for (i, (a, ba)) in texts.iter().enumerate() {
        for (b, bb) in &texts[i + 1..] {
            let overlap_x = ba[2].min(bb[2]) - ba[0].max(bb[0]);
            let overlap_y = ba[3].min(bb[3]) - ba[1].max(bb[1]);
            if overlap_x > t && overlap_y > t {
                problems.push(Problem::TextOverlap {
                    a: a.clone(),
                    b: b.clone(),
                });
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc(body: &str) -> String {
        format!(
            "<svg width=\"200\" height=\"200\" viewBox=\"0 0 200 200\" xmlns=\"http://www.w3.org/2000/svg\">\n{body}</svg>\n"
        )
    }

    #[test]
    fn check_svg_catches_a_line_drawn_outside_the_frame() {
        let inside = doc(
            "<g class=\"plot\" data-plot=\"10 10 100 100\">\n<g class=\"series\" data-name=\"PiDR\">\n\
             <polyline fill=\"none\" opacity=\"1\" stroke=\"#D55E00\" stroke-width=\"2\" points=\"20,20 90,90 \"/>\n</g>\n</g>\n",
        );
        assert!(check_svg(&inside).is_empty(), "{:?}", check_svg(&inside));
        let outside = inside.replace("90,90", "150,90");
        let p = check_svg(&outside);
        assert!(
            matches!(&p[..], [Problem::OutsidePlot { point, .. }] if *point == (150.0, 90.0)),
            "{p:?}"
        );
    }

    #[test]
    fn check_svg_catches_two_near_identical_series_colours() {
        let series = |name: &str, color: &str| {
            format!(
                "<g class=\"series\" data-name=\"{name}\">\n<line opacity=\"1\" stroke=\"{color}\" \
                 stroke-width=\"2\" x1=\"20\" y1=\"20\" x2=\"30\" y2=\"30\"/>\n</g>\n"
            )
        };
        let svg = doc(&format!(
            "<g class=\"plot\" data-plot=\"10 10 100 100\">\n{}{}</g>\n",
            series("MoRPI-PINN", "#B12541"),
            series("PiDR", "#C22961")
        ));
        let p = check_svg(&svg);
        assert!(
            matches!(&p[..], [Problem::ColorsTooClose { delta_e, .. }] if *delta_e < 10.0),
            "{p:?}"
        );
    }

    #[test]
    fn check_svg_catches_overlapping_text() {
        let t = |x: u32, s: &str| {
            format!(
                "<text x=\"{x}\" y=\"50\" dy=\"0.76em\" text-anchor=\"start\" font-family=\"sans-serif\" \
                 font-size=\"12.9\" opacity=\"1\" fill=\"#282828\">\n{s}\n</text>\n"
            )
        };
        assert!(check_svg(&doc(&(t(10, "PiDR") + &t(120, "EKF")))).is_empty());
        let p = check_svg(&doc(&(t(10, "PiDR-EKF (clipped)") + &t(40, "EKF"))));
        assert!(matches!(&p[..], [Problem::TextOverlap { .. }]), "{p:?}");
    }

    #[test]
    fn check_svg_reports_malformed_input() {
        let p = check_svg("<svg><rect x=1/></svg>");
        assert!(matches!(&p[..], [Problem::Malformed { .. }]), "{p:?}");
    }
}
