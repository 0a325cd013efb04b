//! Rendering plumbing shared by every chart: validation, font registration,
//! PNG/SVG backends, panic containment and atomic output.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, DrawingBackend, IntoDrawingArea, SVGBackend};
use plotters::style::WHITE;

use crate::atomic;
use crate::error::{de, DrawResult, Error, Result};
use crate::figure::{Format, RenderedFiles, Size};
use crate::font;
use crate::marks::{self, Marks};

/// What a chart kind implements to be rendered by this module.
pub(crate) trait Draw {
    /// Chart title (used in error messages).
    fn title(&self) -> &str;
    /// Checks the data; called before any file is created.
    fn validate(&self) -> Result<()>;
    /// Size used by `save`.
    fn default_size(&self) -> Size;
    /// Draws onto a white root area, marking plot and series groups in
    /// `marks` (which emits them only for SVG).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, marks: &Marks) -> DrawResult;
}

fn prepare<C: Draw>(chart: &C, size: Size) -> Result<()> {
    size.validate()?;
    chart.validate()?;
    font::ensure_registered()
}

/// Runs a drawing closure, turning both errors and panics from the plotting
/// library into [`Error::Render`] for `path`.
fn guarded(path: &Path, f: impl FnOnce() -> DrawResult) -> Result<()> {
    let outcome = catch_unwind(AssertUnwindSafe(f)).unwrap_or_else(|panic| {
        let msg = panic
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| panic.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown panic".to_string());
        Err(format!("plotting library panicked: {msg}"))
    });
    outcome.map_err(|message| Error::Render {
        path: path.to_path_buf(),
        message,
    })
}

fn draw_root<C: Draw, DB: DrawingBackend>(
    chart: &C,
    root: DrawingArea<DB, Shift>,
    marks: &Marks,
) -> DrawResult {
    root.fill(&WHITE).map_err(de)?;
    chart.draw(&root, marks)?;
    root.present().map_err(de)
}

/// Renders an SVG document into memory; `path` only labels errors.
pub(crate) fn render_svg<C: Draw>(chart: &C, size: Size, path: Option<&Path>) -> Result<String> {
    prepare(chart, size)?;
    let label = path.map_or_else(|| PathBuf::from("<svg string>"), Path::to_path_buf);
    let mut out = String::new();
    let marks = Marks::new(true);
    guarded(&label, || {
        let root = SVGBackend::with_string(&mut out, (size.width, size.height)).into_drawing_area();
        draw_root(chart, root, &marks)
    })?;
    Ok(marks::finish_svg(&out, &marks.take()))
}

/// Renders to `path` atomically.
pub(crate) fn render_file<C: Draw>(
    chart: &C,
    path: &Path,
    format: Format,
    size: Size,
) -> Result<()> {
    match format {
        Format::Svg => {
            let svg = render_svg(chart, size, Some(path))?;
            atomic::write_atomic(path, svg.as_bytes())
        }
        Format::Png => {
            prepare(chart, size)?;
            // The PNG encoder picks the format from the extension, so the
            // temporary file ends in `.png` too.
            atomic::write_atomic_with(path, Some("png"), |tmp| {
                guarded(path, || {
                    let root =
                        BitMapBackend::new(tmp, (size.width, size.height)).into_drawing_area();
                    draw_root(chart, root, &Marks::new(false))
                })
            })
        }
    }
}

/// `stem` with its `.png`/`.svg` extension (if any) replaced by `format`'s.
pub(crate) fn with_format_extension(stem: &Path, format: Format) -> PathBuf {
    let base = if Format::from_path(stem).is_some() {
        stem.with_extension("")
    } else {
        stem.to_path_buf()
    };
    let mut s = base.into_os_string();
    s.push(".");
    s.push(format.extension());
    PathBuf::from(s)
}

/// Writes both `<stem>.png` and `<stem>.svg`.
pub(crate) fn save_both<C: Draw>(chart: &C, stem: &Path, size: Size) -> Result<RenderedFiles> {
    let png = with_format_extension(stem, Format::Png);
    let svg = with_format_extension(stem, Format::Svg);
    render_file(chart, &png, Format::Png, size)?;
    render_file(chart, &svg, Format::Svg, size)?;
    Ok(RenderedFiles { png, svg })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{LineChart, Series};

    /// Dark pixels in the top `rows` rows of a chart drawn into memory.
    fn dark_pixels_in_top_rows(title: &str, rows: usize) -> usize {
        font::ensure_registered().unwrap();
        let (w, h) = (400usize, 300usize);
        let chart = LineChart::new(title, "x [s]", "y [m]").with_series(Series::new(
            "a",
            vec![0.0, 1.0],
            vec![0.0, 1.0],
        ));
        let mut buf = vec![0u8; w * h * 3];
        {
            let root =
                BitMapBackend::with_buffer(&mut buf, (w as u32, h as u32)).into_drawing_area();
            draw_root(&chart, root, &Marks::new(false)).unwrap();
        }
        buf[..rows * w * 3].chunks(3).filter(|p| p[0] < 128).count()
    }

    #[test]
    fn png_title_text_is_rasterised_with_embedded_font() {
        let with_title = dark_pixels_in_top_rows("TITLE WWW", 30);
        let without = dark_pixels_in_top_rows("", 30);
        assert!(with_title > without + 40, "{with_title} vs {without}");
    }

    #[test]
    fn with_format_extension_replaces_only_image_extensions() {
        let p = |s: &str, f| with_format_extension(Path::new(s), f);
        assert_eq!(p("out/ate", Format::Png), PathBuf::from("out/ate.png"));
        assert_eq!(p("out/ate.svg", Format::Png), PathBuf::from("out/ate.png"));
        assert_eq!(p("out/ate.PNG", Format::Svg), PathBuf::from("out/ate.svg"));
        assert_eq!(
            p("out/sigma_0.5", Format::Svg),
            PathBuf::from("out/sigma_0.5.svg")
        );
    }
}
