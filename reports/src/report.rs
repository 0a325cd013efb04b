//! Report builder: sections of prose, tables and figures written as
//! `report.md` (figures linked relatively) and a self-contained `index.html`
//! (figures embedded as data URIs, inline CSS, no external resources).

use crate::chart::Chart;
use std::fmt::Write as _;
use std::fs;
use std::path::{Component, Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::atomic::write_atomic;
use crate::data::{with_format_extension, Format};
use crate::error::{Error, Result};
use crate::escape::escape_html;
use crate::figure::Figure;
use crate::html::{page, prose_to_html};
use crate::table::{md_text, Table};

/// One item of a section, kept in insertion order.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Block {
    /// Prose. Markdown output keeps it verbatim; HTML output escapes it and
    /// honours blank-line paragraphs, `- ` lists, `` `code` `` and `**bold**`.
    Paragraph(String),
    /// A table, numbered and captioned with its title.
    Table(Table),
    /// An existing `.png` or `.svg` file, relative to the report folder.
    Figure {
        /// Path relative to the report folder.
        path: PathBuf,
        /// Caption.
        caption: String,
    },
    /// A chart rendered by [`Report::write`] to `<stem>.png` and
    /// `<stem>.svg` (relative to the report folder); the PNG is referenced.
    Chart {
        /// The chart.
        figure: Box<Figure>,
        /// Output path without extension, relative to the report folder.
        stem: PathBuf,
        /// Caption.
        caption: String,
    },
}

/// A headed section of a report.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Section {
    /// Section heading.
    pub heading: String,
    /// Content in order.
    pub blocks: Vec<Block>,
}

impl Section {
    /// An empty section.
    pub fn new(heading: impl Into<String>) -> Self {
        Section {
            heading: heading.into(),
            blocks: Vec::new(),
        }
    }

    /// Appends a paragraph.
    pub fn paragraph(mut self, text: impl Into<String>) -> Self {
        self.blocks.push(Block::Paragraph(text.into()));
        self
    }

    /// Appends a table.
    pub fn table(mut self, table: Table) -> Self {
        self.blocks.push(Block::Table(table));
        self
    }

    /// Appends an existing figure file (`.png` / `.svg`, relative to the
    /// report folder).
    pub fn figure(mut self, path: impl Into<PathBuf>, caption: impl Into<String>) -> Self {
        self.blocks.push(Block::Figure {
            path: path.into(),
            caption: caption.into(),
        });
        self
    }

    /// Appends a chart that [`Report::write`] renders to `<stem>.png` and
    /// `<stem>.svg` inside the report folder.
    pub fn chart(
        mut self,
        figure: impl Into<Figure>,
        stem: impl Into<PathBuf>,
        caption: impl Into<String>,
    ) -> Self {
        self.blocks.push(Block::Chart {
            figure: Box::new(figure.into()),
            stem: stem.into(),
            caption: caption.into(),
        });
        self
    }
}

/// A report: title, optional introduction, sections.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Report {
    /// Report title.
    pub title: String,
    /// Paragraphs shown before the first section.
    pub intro: Vec<String>,
    /// Sections in order.
    pub sections: Vec<Section>,
}

/// Files written by [`Report::write`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ReportFiles {
    /// `<dir>/report.md`.
    pub markdown: PathBuf,
    /// `<dir>/index.html`.
    pub html: PathBuf,
    /// Every figure file rendered from [`Block::Chart`] (PNG and SVG).
    pub rendered: Vec<PathBuf>,
}

/// A figure reference resolved for output.
struct FigureRef<'a> {
    rel: PathBuf,
    caption: &'a str,
}

impl Report {
    /// An empty report.
    pub fn new(title: impl Into<String>) -> Self {
        Report {
            title: title.into(),
            intro: Vec::new(),
            sections: Vec::new(),
        }
    }

    /// Appends an introduction paragraph.
    pub fn with_intro(mut self, text: impl Into<String>) -> Self {
        self.intro.push(text.into());
        self
    }

    /// Appends a section.
    pub fn with_section(mut self, section: Section) -> Self {
        self.sections.push(section);
        self
    }

    /// Appends a section in place.
    pub fn push_section(&mut self, section: Section) {
        self.sections.push(section);
    }

    /// Checks tables, charts and figure paths without writing anything.
    pub fn validate(&self) -> Result<()> {
        for block in self.sections.iter().flat_map(|s| &s.blocks) {
            match block {
                Block::Paragraph(_) => {}
                Block::Table(t) => t.validate()?,
                Block::Figure { path, .. } => {
                    check_relative(path)?;
                    if Format::from_path(path).is_none() {
                        return Err(Error::InvalidFigurePath {
                            path: path.clone(),
                            reason: "only .png and .svg figures can be embedded",
                        });
                    }
                }
                Block::Chart { figure, stem, .. } => {
                    check_relative(stem)?;
                    figure.validate()?;
                }
            }
        }
        Ok(())
    }

    /// Writes the report into `dir` (created if missing): renders every
    /// chart, then writes `report.md` and a self-contained `index.html`.
    /// Everything is validated first, so bad data writes nothing; each file
    /// is written atomically.
    pub fn write(&self, dir: impl AsRef<Path>) -> Result<ReportFiles> {
        let dir = dir.as_ref();
        self.validate()?;
        fs::create_dir_all(dir).map_err(|e| Error::io("creating folder", dir, e))?;

        let mut rendered = Vec::new();
        for block in self.sections.iter().flat_map(|s| &s.blocks) {
            if let Block::Chart { figure, stem, .. } = block {
                let files = figure.save(dir.join(stem))?;
                rendered.push(files.png);
                rendered.push(files.svg);
            }
        }

        let markdown = self.to_markdown();
        let html = self.to_html(dir)?;
        let md_path = dir.join("report.md");
        let html_path = dir.join("index.html");
        write_atomic(&md_path, markdown.as_bytes())?;
        write_atomic(&html_path, html.as_bytes())?;
        Ok(ReportFiles {
            markdown: md_path,
            html: html_path,
            rendered,
        })
    }

    fn figure_ref(block: &Block) -> Option<FigureRef<'_>> {
        match block {
            Block::Figure { path, caption } => Some(FigureRef {
                rel: path.clone(),
                caption,
            }),
            Block::Chart { stem, caption, .. } => Some(FigureRef {
                rel: with_format_extension(stem, Format::Png),
                caption,
            }),
            _ => None,
        }
    }

    /// The Markdown text of `report.md` (tables must be valid; see
    /// [`Report::validate`]).
    pub fn to_markdown(&self) -> String {
        let mut out = format!("# {}\n\n", md_text(&self.title));
        for p in &self.intro {
            let _ = write!(out, "{}\n\n", p.trim_end());
        }
        let (mut n_fig, mut n_tab) = (0, 0);
        for s in &self.sections {
            let _ = write!(out, "## {}\n\n", md_text(&s.heading));
            for block in &s.blocks {
                match block {
                    Block::Paragraph(p) => {
                        let _ = write!(out, "{}\n\n", p.trim_end());
                    }
                    Block::Table(t) => {
                        n_tab += 1;
                        let _ = write!(out, "*Table {n_tab}: {}*\n\n", md_text(&t.title));
                        out.push_str(&t.markdown_body().unwrap_or_else(|e| format!("({e})\n")));
                        for note in &t.notes {
                            let _ = write!(out, "\nNote: {}\n", md_text(note));
                        }
                        out.push('\n');
                    }
                    _ => {
                        if let Some(f) = Self::figure_ref(block) {
                            n_fig += 1;
                            let _ = write!(
                                out,
                                "![Figure {n_fig}: {}]({})\n\n*Figure {n_fig}: {}*\n\n",
                                md_text(f.caption).replace(['[', ']'], ""),
                                url_path(&f.rel),
                                md_text(f.caption)
                            );
                        }
                    }
                }
            }
        }
        out
    }

    /// The self-contained HTML of `index.html`; figures are read from `dir`.
    fn to_html(&self, dir: &Path) -> Result<String> {
        let mut body = format!("<h1>{}</h1>\n", escape_html(&self.title));
        for p in &self.intro {
            body.push_str(&prose_to_html(p));
        }
        if self.sections.len() > 1 {
            body.push_str("<nav><strong>Contents</strong>\n<ol>\n");
            for (i, s) in self.sections.iter().enumerate() {
                let _ = writeln!(
                    body,
                    "<li><a href=\"#sec-{}\">{}</a></li>",
                    i + 1,
                    escape_html(&s.heading)
                );
            }
            body.push_str("</ol>\n</nav>\n");
        }
        let (mut n_fig, mut n_tab) = (0, 0);
        for (i, s) in self.sections.iter().enumerate() {
            let _ = writeln!(
                body,
                "<section id=\"sec-{}\">\n<h2>{}</h2>",
                i + 1,
                escape_html(&s.heading)
            );
            for block in &s.blocks {
                match block {
                    Block::Paragraph(p) => body.push_str(&prose_to_html(p)),
                    Block::Table(t) => {
                        n_tab += 1;
                        let caption = format!("Table {n_tab}: {}", escape_html(&t.title));
                        body.push_str(&t.html_with_caption(&caption)?);
                    }
                    _ => {
                        if let Some(f) = Self::figure_ref(block) {
                            n_fig += 1;
                            let uri = data_uri(&dir.join(&f.rel))?;
                            let cap = escape_html(f.caption);
                            let _ = writeln!(
                                body,
                                "<figure>\n<img src=\"{uri}\" alt=\"{cap}\">\n\
                                 <figcaption>Figure {n_fig}: {cap}</figcaption>\n</figure>"
                            );
                        }
                    }
                }
            }
            body.push_str("</section>\n");
        }
        Ok(page(&self.title, &body))
    }
}

/// Rejects absolute paths and paths that leave the report folder.
fn check_relative(path: &Path) -> Result<()> {
    let bad = |reason| Error::InvalidFigurePath {
        path: path.to_path_buf(),
        reason,
    };
    if path.as_os_str().is_empty() {
        return Err(bad("path is empty"));
    }
    for c in path.components() {
        match c {
            Component::Normal(_) | Component::CurDir => {}
            Component::ParentDir => return Err(bad("must not contain `..`")),
            Component::RootDir | Component::Prefix(_) => {
                return Err(bad("must be relative to the report folder"))
            }
        }
    }
    Ok(())
}

/// A base64 data URI for a PNG or SVG file.
fn data_uri(path: &Path) -> Result<String> {
    let mime = match Format::from_path(path) {
        Some(Format::Png) => "image/png",
        Some(Format::Svg) => "image/svg+xml",
        None => {
            return Err(Error::InvalidFigurePath {
                path: path.to_path_buf(),
                reason: "only .png and .svg figures can be embedded",
            })
        }
    };
    let bytes = fs::read(path).map_err(|e| Error::io("reading figure", path, e))?;
    Ok(format!("data:{mime};base64,{}", base64::encode(&bytes)))
}

/// A relative path as a URL path: `/` separators, unsafe bytes
/// percent-encoded.
fn url_path(path: &Path) -> String {
    let joined = path
        .components()
        .filter_map(|c| match c {
            Component::Normal(s) => Some(s.to_string_lossy().into_owned()),
            _ => None,
        })
        .collect::<Vec<_>>()
        .join("/");
    let mut out = String::with_capacity(joined.len());
    for b in joined.bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            out.push(char::from(b));
        } else {
            let _ = write!(out, "%{b:02X}");
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn url_path_encodes_spaces_and_uses_slashes() {
        assert_eq!(
            url_path(Path::new("figs/ate run (1).png")),
            "figs/ate%20run%20%281%29.png"
        );
    }

    #[test]
    fn data_uri_is_padded_standard_base64_with_the_mime_type() {
        let dir = tempfile::tempdir().unwrap();
        let svg = dir.path().join("a.svg");
        // 0xff 0xfe 0xfd uses `/` (standard, not URL-safe alphabet); the
        // trailing byte needs `==` padding.
        fs::write(&svg, [0xff, 0xfe, 0xfd, b'f']).unwrap();
        assert_eq!(
            data_uri(&svg).unwrap(),
            "data:image/svg+xml;base64,//79Zg=="
        );
        let png = dir.path().join("b.png");
        fs::write(&png, b"foobar").unwrap();
        assert_eq!(data_uri(&png).unwrap(), "data:image/png;base64,Zm9vYmFy");
    }

    #[test]
    fn check_relative_rejects_absolute_and_parent_paths() {
        assert!(check_relative(Path::new("figs/a.png")).is_ok());
        assert!(matches!(
            check_relative(Path::new("/tmp/a.png")),
            Err(Error::InvalidFigurePath { .. })
        ));
        assert!(matches!(
            check_relative(Path::new("../a.png")),
            Err(Error::InvalidFigurePath { .. })
        ));
    }
}
