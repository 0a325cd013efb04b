//! Result tables rendered as Markdown, CSV and HTML, including cells that
//! compare our value with the paper's and show the relative difference.

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::error::{Error, Result};
use crate::escape::escape_html;
use crate::html::page;

/// Text shown for a missing value in Markdown and HTML.
pub const MISSING: &str = "\u{2014}";

/// One table cell.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Cell {
    /// Free text.
    Text(String),
    /// A number shown with a fixed number of decimals.
    Number {
        /// The value.
        value: f64,
        /// Decimals shown in Markdown / HTML (CSV keeps full precision).
        decimals: usize,
    },
    /// No value.
    Missing,
    /// Our value next to the paper's, e.g. `5.02 (paper 5.0, +0.4 %)`. In CSV
    /// the column becomes `<col>_ours,<col>_paper,<col>_rel_diff_pct`.
    Compare {
        /// Our value.
        ours: Option<f64>,
        /// The paper's value, shown as given (shortest form).
        paper: Option<f64>,
        /// Decimals for our value.
        decimals: usize,
    },
}

impl Cell {
    /// A text cell.
    pub fn text(s: impl Into<String>) -> Self {
        Cell::Text(s.into())
    }

    /// A number cell.
    pub fn number(value: f64, decimals: usize) -> Self {
        Cell::Number { value, decimals }
    }

    /// An ours-vs-paper cell.
    pub fn compare(ours: Option<f64>, paper: Option<f64>, decimals: usize) -> Self {
        Cell::Compare {
            ours,
            paper,
            decimals,
        }
    }

    /// A number cell, or [`Cell::Missing`] for `None`.
    pub fn maybe_number(value: Option<f64>, decimals: usize) -> Self {
        value.map_or(Cell::Missing, |v| Cell::number(v, decimals))
    }

    /// The human-readable form used in Markdown and HTML.
    pub fn display(&self) -> String {
        match self {
            Cell::Text(s) => s.clone(),
            Cell::Number { value, decimals } => format!("{value:.decimals$}"),
            Cell::Missing => MISSING.to_string(),
            Cell::Compare { .. } => {
                let main = self.ours_text();
                match self.reference_text() {
                    Some(r) => format!("{main} ({r})"),
                    None => main,
                }
            }
        }
    }

    fn fmt_ours(&self, v: f64) -> String {
        match self {
            Cell::Compare { decimals, .. } | Cell::Number { decimals, .. } => {
                format!("{v:.decimals$}")
            }
            _ => v.to_string(),
        }
    }

    /// Our value of a compare cell as shown (`—` without one).
    pub(crate) fn ours_text(&self) -> String {
        match self {
            Cell::Compare { ours, .. } => {
                ours.map_or_else(|| MISSING.to_string(), |v| self.fmt_ours(v))
            }
            _ => self.display(),
        }
    }

    /// For a compare cell with a paper value: `paper 5.0, +0.4 %`.
    pub(crate) fn reference_text(&self) -> Option<String> {
        let Cell::Compare { ours, paper, .. } = self else {
            return None;
        };
        let p = (*paper)?;
        let mut s = format!("paper {}", fmt_shortest(p));
        if let Some(rel) = ours.and_then(|o| relative_diff_pct(o, p)) {
            s.push_str(&format!(", {}", fmt_pct(rel)));
        }
        Some(s)
    }

    fn is_numeric(&self) -> bool {
        matches!(self, Cell::Number { .. } | Cell::Compare { .. })
    }
}

impl From<&str> for Cell {
    fn from(s: &str) -> Self {
        Cell::text(s)
    }
}

impl From<String> for Cell {
    fn from(s: String) -> Self {
        Cell::Text(s)
    }
}

/// Text for a single Markdown line: newlines become spaces and `<` is
/// written as `&lt;` so it is never taken for an HTML tag.
pub(crate) fn md_text(s: &str) -> String {
    s.replace(['\n', '\r'], " ").replace('<', "&lt;")
}

/// Relative difference `(ours - paper) / paper * 100`, or `None` when the
/// paper value is zero or either value is not finite.
pub fn relative_diff_pct(ours: f64, paper: f64) -> Option<f64> {
    let r = (ours - paper) / paper * 100.0;
    (paper != 0.0 && r.is_finite()).then_some(r)
}

/// Shortest round-trip form with at least one decimal: `5.0`, `0.125`.
fn fmt_shortest(v: f64) -> String {
    let s = v.to_string();
    if v.is_finite() && !s.contains('.') {
        format!("{s}.0")
    } else {
        s
    }
}

/// Signed percentage with one decimal: `+0.4 %`, `-12.0 %`.
fn fmt_pct(rel: f64) -> String {
    let r = (rel * 10.0).round() / 10.0;
    // Avoid "-0.0 %" for tiny negative differences.
    let r = if r == 0.0 { 0.0 } else { r };
    format!("{r:+.1} %")
}

/// A titled table with notes printed under it.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Table {
    /// Caption / title.
    pub title: String,
    /// Column headers.
    pub columns: Vec<String>,
    /// Rows; each must have exactly `columns.len()` cells.
    pub rows: Vec<Vec<Cell>>,
    /// Notes printed under the table (not part of the CSV).
    pub notes: Vec<String>,
}

impl Table {
    /// An empty table.
    pub fn new(title: impl Into<String>, columns: Vec<String>) -> Self {
        Table {
            title: title.into(),
            columns,
            rows: Vec::new(),
            notes: Vec::new(),
        }
    }

    /// Adds a row (checked when rendering).
    pub fn with_row(mut self, row: Vec<Cell>) -> Self {
        self.rows.push(row);
        self
    }

    /// Adds a row in place.
    pub fn push_row(&mut self, row: Vec<Cell>) {
        self.rows.push(row);
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Self {
        self.notes.push(note.into());
        self
    }

    /// Checks that every row has one cell per column.
    pub fn validate(&self) -> Result<()> {
        for (row, cells) in self.rows.iter().enumerate() {
            if cells.len() != self.columns.len() {
                return Err(Error::RowLength {
                    table: self.title.clone(),
                    row,
                    expected: self.columns.len(),
                    found: cells.len(),
                });
            }
        }
        Ok(())
    }

    fn numeric_column(&self, col: usize) -> bool {
        let mut cells = self
            .rows
            .iter()
            .map(|r| &r[col])
            .filter(|c| **c != Cell::Missing);
        let mut any = false;
        let all = cells.all(|c| {
            any = true;
            c.is_numeric()
        });
        any && all
    }

    fn compare_column(&self, col: usize) -> bool {
        self.rows
            .iter()
            .any(|r| matches!(r[col], Cell::Compare { .. }))
    }

    /// The table alone as a Markdown pipe table (no title, no notes).
    pub(crate) fn markdown_body(&self) -> Result<String> {
        self.validate()?;
        let md = |s: &str| md_text(s).replace('|', "\\|");
        let mut out = String::new();
        let header: Vec<String> = self.columns.iter().map(|c| md(c)).collect();
        out.push_str(&format!("| {} |\n", header.join(" | ")));
        let align: Vec<&str> = (0..self.columns.len())
            .map(|c| {
                if self.numeric_column(c) {
                    "---:"
                } else {
                    ":---"
                }
            })
            .collect();
        out.push_str(&format!("|{}|\n", align.join("|")));
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|c| md(&c.display())).collect();
            out.push_str(&format!("| {} |\n", cells.join(" | ")));
        }
        Ok(out)
    }

    /// Markdown: bold title, pipe table, then one line per note.
    pub fn to_markdown(&self) -> Result<String> {
        let mut out = String::new();
        if !self.title.is_empty() {
            out.push_str(&format!("**{}**\n\n", md_text(&self.title)));
        }
        out.push_str(&self.markdown_body()?);
        for note in &self.notes {
            out.push_str(&format!("\nNote: {}\n", md_text(note)));
        }
        Ok(out)
    }

    /// Header row of [`Table::to_csv`]: compare columns expand to
    /// `<col>_ours`, `<col>_paper`, `<col>_rel_diff_pct`.
    pub fn csv_header(&self) -> Vec<String> {
        let mut h = Vec::new();
        for (i, c) in self.columns.iter().enumerate() {
            if !self.rows.is_empty() && self.compare_column(i) {
                h.push(format!("{c}_ours"));
                h.push(format!("{c}_paper"));
                h.push(format!("{c}_rel_diff_pct"));
            } else {
                h.push(c.clone());
            }
        }
        h
    }

    /// CSV with a header row; numbers keep full precision, missing values
    /// are empty fields. Title and notes are not included.
    pub fn to_csv(&self) -> Result<String> {
        self.validate()?;
        let csv_err = |source| Error::Csv {
            table: self.title.clone(),
            source,
        };
        let compare: Vec<bool> = (0..self.columns.len())
            .map(|i| self.compare_column(i))
            .collect();
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(self.csv_header()).map_err(csv_err)?;
        let num = |v: Option<f64>| v.map_or_else(String::new, |v| v.to_string());
        for row in &self.rows {
            let mut rec: Vec<String> = Vec::new();
            for (cell, &is_cmp) in row.iter().zip(&compare) {
                let first = match cell {
                    Cell::Text(s) => s.clone(),
                    Cell::Number { value, .. } => num(Some(*value)),
                    Cell::Missing => String::new(),
                    Cell::Compare { ours, .. } => num(*ours),
                };
                rec.push(first);
                if is_cmp {
                    let (paper, rel) = match cell {
                        Cell::Compare { ours, paper, .. } => (
                            *paper,
                            ours.zip(*paper).and_then(|(o, p)| relative_diff_pct(o, p)),
                        ),
                        _ => (None, None),
                    };
                    rec.push(num(paper));
                    rec.push(num(rel));
                }
            }
            w.write_record(&rec).map_err(csv_err)?;
        }
        let bytes = w
            .into_inner()
            .map_err(|e| csv_err(csv::Error::from(e.into_error())))?;
        // Every field came from a `String`, so the output is valid UTF-8.
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    /// The table as an HTML fragment (`<table>` with caption, then notes);
    /// all text is escaped.
    pub fn to_html(&self) -> Result<String> {
        self.html_with_caption(&escape_html(&self.title))
    }

    /// Like [`Table::to_html`] with a caller-supplied, already escaped caption.
    pub(crate) fn html_with_caption(&self, caption_html: &str) -> Result<String> {
        self.validate()?;
        let mut out = String::from("<div class=\"table-wrap\">\n<table>\n");
        if !caption_html.is_empty() {
            out.push_str(&format!("<caption>{caption_html}</caption>\n"));
        }
        out.push_str("<thead><tr>");
        for c in &self.columns {
            out.push_str(&format!("<th>{}</th>", escape_html(c)));
        }
        out.push_str("</tr></thead>\n<tbody>\n");
        for row in &self.rows {
            out.push_str("<tr>");
            for cell in row {
                out.push_str(&cell_html(cell));
            }
            out.push_str("</tr>\n");
        }
        out.push_str("</tbody>\n</table>\n</div>\n");
        for note in &self.notes {
            out.push_str(&format!(
                "<p class=\"note\">Note: {}</p>\n",
                escape_html(note)
            ));
        }
        Ok(out)
    }

    /// Writes [`Table::to_markdown`] to `path` atomically.
    pub fn write_markdown(&self, path: impl AsRef<Path>) -> Result<()> {
        write_atomic(path, self.to_markdown()?.as_bytes())
    }

    /// Writes [`Table::to_csv`] to `path` atomically.
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<()> {
        write_atomic(path, self.to_csv()?.as_bytes())
    }

    /// Writes a standalone HTML page holding [`Table::to_html`] atomically.
    pub fn write_html(&self, path: impl AsRef<Path>) -> Result<()> {
        write_atomic(path, page(&self.title, &self.to_html()?).as_bytes())
    }
}

fn cell_html(cell: &Cell) -> String {
    match cell {
        Cell::Text(s) => format!("<td>{}</td>", escape_html(s)),
        Cell::Number { .. } => format!("<td class=\"num\">{}</td>", escape_html(&cell.display())),
        Cell::Missing => format!("<td class=\"missing\">{MISSING}</td>"),
        Cell::Compare { ours, .. } => {
            let main = ours.map_or_else(|| MISSING.to_string(), |v| cell.fmt_ours(v));
            match cell.reference_text() {
                Some(r) => format!(
                    "<td class=\"num\">{} <span class=\"ref\">({})</span></td>",
                    escape_html(&main),
                    escape_html(&r)
                ),
                None => format!("<td class=\"num\">{}</td>", escape_html(&main)),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn compare_cell_displays_paper_and_relative_difference() {
        let c = Cell::compare(Some(5.02), Some(5.0), 2);
        assert_eq!(c.display(), "5.02 (paper 5.0, +0.4 %)");
        assert_eq!(
            Cell::compare(Some(4.5), Some(5.0), 1).display(),
            "4.5 (paper 5.0, -10.0 %)"
        );
        assert_eq!(
            Cell::compare(None, Some(2.5), 2).display(),
            "\u{2014} (paper 2.5)"
        );
        assert_eq!(Cell::compare(Some(1.0), None, 2).display(), "1.00");
        assert_eq!(
            Cell::compare(Some(1.0), Some(0.0), 2).display(),
            "1.00 (paper 0.0)"
        );
    }

    #[test]
    fn relative_diff_pct_matches_hand_value() {
        let r = relative_diff_pct(5.02, 5.0).unwrap();
        assert!((r - 0.4).abs() < 1e-9, "{r}");
        let r = relative_diff_pct(0.9, 1.2).unwrap();
        assert!((r + 25.0).abs() < 1e-9, "{r}");
        assert_eq!(relative_diff_pct(1.0, 0.0), None);
        assert_eq!(relative_diff_pct(f64::NAN, 1.0), None);
    }

    #[test]
    fn fmt_pct_never_prints_negative_zero() {
        assert_eq!(fmt_pct(-0.01), "+0.0 %");
        assert_eq!(fmt_pct(12.345), "+12.3 %");
    }
}
