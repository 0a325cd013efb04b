//! How wide a [`Table`] comes out in a report's HTML, estimated before it is written, so that a
//! caller can choose a layout that fits the content column (turn a table with many value
//! columns, say).
//!
//! The estimate follows the style sheet in `html.rs` and measures text with the embedded DejaVu
//! Sans (the first of the style sheet's fonts a Linux browser has): a table is set at
//! [`TABLE_FONT_PX`], a cell has 0.4 em of padding either side and a 1 px border, a number never
//! wraps, the paper's value stands on a line of its own at 0.88 of the size, and header cells
//! (bold) wrap between words and after hyphens.
//!
//! | symbol | meaning |
//! |---|---|
//! | `f_px` | table font size \[px\] |
//! | `w_px` | a column's width \[px\], padding and border included |

use plotters::style::{FontDesc, FontFamily, FontStyle};

use crate::font::{self, FAMILY};
use crate::table::{Cell, Table};

/// Width of the report's content column \[px\]: the `max-width` of `body` in the style sheet.
pub const CONTENT_WIDTH_PX: f64 = 1040.0;

/// Font size of table text \[px\]: `.84em` of the browser's default 16 px.
pub const TABLE_FONT_PX: f64 = 16.0 * 0.84;

/// Size of the paper's value under ours, relative to the table font (`span.ref`).
const REF_SCALE: f64 = 0.88;

/// Horizontal padding of a cell, both sides together \[em\] (`padding:.25em .4em`).
const PADDING_EM: f64 = 0.8;

/// Border between two cells \[px\] (`border:1px`, collapsed).
const BORDER_PX: f64 = 1.0;

/// Bold DejaVu Sans (header cells) is about this much wider than the regular face the
/// embedded font measures (the advance of `a` is 0.675 em against 0.613 em, of a digit 0.696 em
/// against 0.636 em).
const BOLD_FACTOR: f64 = 1.1;

/// `plotters` sizes a font by its ascent plus descent, for DejaVu Sans (1901 + 483) / 2048 =
/// 1.164 em: the size to ask for to measure text set at a CSS pixel size.
const PLOTTERS_SCALE: f64 = (1901.0 + 483.0) / 2048.0;

/// Width of `text` on one line at `f_px` \[px\], from the embedded font's metrics (a
/// conservative 0.62 em per character if the font cannot measure it).
pub(crate) fn text_width_px(text: &str, f_px: f64) -> f64 {
    if text.is_empty() {
        return 0.0;
    }
    let measured = font::ensure_registered().ok().and_then(|()| {
        FontDesc::new(
            FontFamily::Name(FAMILY),
            f_px * PLOTTERS_SCALE,
            FontStyle::Normal,
        )
        .box_size(text)
        .ok()
    });
    match measured {
        Some((w, _)) => f64::from(w),
        None => 0.62 * f_px * text.chars().count() as f64,
    }
}

/// The pieces a browser may put on lines of their own: split after spaces and after a hyphen
/// that follows a letter and precedes one (`stay-at-start` breaks as `stay-`, `at-`, `start`;
/// `-0.3` and `2-3` do not break).
fn segments(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut cur = String::new();
    for (i, &c) in chars.iter().enumerate() {
        if c.is_whitespace() {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            continue;
        }
        cur.push(c);
        let between_letters = i > 0
            && chars[i - 1].is_alphabetic()
            && chars.get(i + 1).is_some_and(|n| n.is_alphabetic());
        if c == '-' && between_letters {
            out.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// The width a cell's content needs \[px\]: a value on one line (numbers never wrap), the
/// paper's value (if any) on its own smaller line; text on one line where `whole` (a row
/// label), else its longest unbreakable piece (it wraps between words).
fn cell_content_px(cell: &Cell, whole: bool) -> f64 {
    match cell {
        Cell::Compare { .. } => {
            let main = cell.ours_text();
            let r = cell.reference_text().map_or(0.0, |r| {
                text_width_px(&format!("({r})"), TABLE_FONT_PX * REF_SCALE)
            });
            text_width_px(&main, TABLE_FONT_PX).max(r)
        }
        Cell::Text(s) if !whole => segments(s)
            .iter()
            .map(|p| text_width_px(p, TABLE_FONT_PX))
            .fold(0.0, f64::max),
        _ => text_width_px(&cell.display(), TABLE_FONT_PX),
    }
}

/// The width a header needs \[px\]: its longest unbreakable piece, in bold.
fn header_content_px(header: &str) -> f64 {
    segments(header)
        .iter()
        .map(|s| BOLD_FACTOR * text_width_px(s, TABLE_FONT_PX))
        .fold(0.0, f64::max)
}

impl Table {
    /// The width \[px\] the table needs in a report's HTML with no value wrapped, its row
    /// labels (the first column) on one line, and other text and the headers wrapped only
    /// between words: the sum over columns of the widest cell, padding and borders included.
    /// A table wider than [`CONTENT_WIDTH_PX`] by this estimate breaks its row labels over
    /// lines, or words, or overflows the column.
    pub fn estimated_width_px(&self) -> f64 {
        let pad_px = PADDING_EM * TABLE_FONT_PX;
        let columns: f64 = self
            .columns
            .iter()
            .enumerate()
            .map(|(c, header)| {
                let body = self
                    .rows
                    .iter()
                    .filter_map(|r| r.get(c))
                    .map(|cell| cell_content_px(cell, c == 0))
                    .fold(0.0, f64::max);
                header_content_px(header).max(body) + pad_px + BORDER_PX
            })
            .sum();
        columns + BORDER_PX
    }

    /// Whether [`Table::estimated_width_px`] fits the content column.
    pub fn fits_column(&self) -> bool {
        self.estimated_width_px() <= CONTENT_WIDTH_PX
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_style_sheet_sets_the_sizes_the_estimate_assumes() {
        let css = crate::html::CSS;
        assert!(
            css.contains(&format!("max-width:{CONTENT_WIDTH_PX}px")),
            "{css}"
        );
        assert!(css.contains("table{border-collapse:collapse;font-size:.84em"));
        assert!(css.contains("padding:.25em .4em") && css.contains("border:1px"));
        assert!(css.contains("span.ref{display:block;color:#666;font-size:.88em"));
    }

    #[test]
    fn a_digit_is_dejavu_sans_wide() {
        // DejaVu Sans digits advance 0.636 em (1303 of 2048 font units)
        let w = text_width_px("0000000000", TABLE_FONT_PX);
        let expected = 10.0 * 1303.0 / 2048.0 * TABLE_FONT_PX;
        assert!((w - expected).abs() < 0.05 * expected, "{w} vs {expected}");
    }

    #[test]
    fn headers_break_between_words_and_after_inner_hyphens() {
        assert_eq!(
            segments("stay-at-start (floor)"),
            ["stay-", "at-", "start", "(floor)"]
        );
        assert_eq!(segments("-0.3 2-3  x"), ["-0.3", "2-3", "x"]);
    }

    #[test]
    fn a_table_grows_by_a_column_per_value_column_and_stops_fitting() {
        let table = |n: usize| {
            let mut cols = vec!["Method".to_string()];
            cols.extend((0..n).map(|i| format!("r_{i}")));
            let mut row = vec![Cell::text("motion-prior (floor)")];
            row.extend((0..n).map(|_| Cell::number(12.345, 2)));
            Table::new("t", cols).with_row(row)
        };
        let (w1, w2) = (table(1).estimated_width_px(), table(2).estimated_width_px());
        let per_column = w2 - w1;
        // "12.35" at 13.44 px plus padding and border
        let value = text_width_px("12.35", TABLE_FONT_PX) + PADDING_EM * TABLE_FONT_PX + 1.0;
        assert!((per_column - value).abs() < 1e-9, "{per_column} vs {value}");
        let fit = (1..100)
            .take_while(|&n| table(n).fits_column())
            .last()
            .unwrap();
        assert!((10..25).contains(&fit), "{fit} value columns fit");
        assert!(!table(fit + 1).fits_column());
    }

    #[test]
    fn a_row_label_stays_on_one_line_and_other_text_wraps_between_words() {
        let text = "+12 % (paper +10.5 %)";
        let t = Table::new("t", vec!["a".into(), "b".into()])
            .with_row(vec![Cell::text(text), Cell::text(text)]);
        let pad = PADDING_EM * TABLE_FONT_PX + 1.0;
        let whole = text_width_px(text, TABLE_FONT_PX);
        let piece = text_width_px("(paper", TABLE_FONT_PX);
        assert!((t.estimated_width_px() - (whole + piece + 2.0 * pad + 1.0)).abs() < 1e-9);
    }

    #[test]
    fn the_papers_value_is_measured_on_its_own_smaller_line() {
        let one = Table::new("t", vec!["x".into()]).with_row(vec![Cell::compare(
            Some(5.02),
            Some(5.0),
            2,
        )]);
        let ref_px = text_width_px("(paper 5.0, +0.4 %)", TABLE_FONT_PX * REF_SCALE);
        let pad = PADDING_EM * TABLE_FONT_PX + 2.0;
        assert!((one.estimated_width_px() - (ref_px + pad)).abs() < 1e-9);
    }
}
