//! The [`Chart`] trait every chart kind implements, and the rendering
//! behind its provided methods: validation, font registration, PNG/SVG
//! backends, panic containment and atomic output.

use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::{BitMapBackend, DrawingArea, DrawingBackend, IntoDrawingArea, SVGBackend};
use plotters::style::WHITE;

use crate::atomic;
use crate::data::{with_format_extension, Format, RenderedFiles, Size};
use crate::error::{de, DrawResult, Error, Result};
use crate::font;
use crate::marks::{self, Marks};

/// The drawing half of a chart kind. Sealed: this module is private, so only
/// the chart kinds of this crate implement it (and with it [`Chart`]).
pub trait Draw {
    /// Draws onto a white root area, marking plot and series groups in
    /// `marks` (which emits them only for SVG).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>, marks: &Marks) -> DrawResult;
}

/// A chart that can be checked and rendered to PNG and SVG: implemented by
/// [`LineChart`](crate::LineChart), [`TrajectoryPlot`](crate::TrajectoryPlot),
/// [`BarChart`](crate::BarChart) and [`Figure`](crate::Figure) (which
/// dispatches to the chart it holds).
///
/// The chart kinds also have these methods as inherent methods, so calling
/// them needs no import of this trait; the trait is for code generic over
/// chart kinds. It is sealed: the drawing itself is internal to the crate.
///
/// Every rendering method validates the size and the data first, so bad
/// data creates no file; files are written atomically (temporary file in
/// the same folder, then rename).
///
/// ```
/// use reports::{BarChart, BarGroup, Chart, LineChart, Series, Size};
///
/// /// Works for every chart kind.
/// fn svg_bytes(chart: &impl Chart) -> reports::Result<usize> {
///     Ok(chart.render_svg_string(Size::new(400, 300))?.len())
/// }
///
/// # fn main() -> reports::Result<()> {
/// let line = LineChart::new("ATE", "time [s]", "ATE [m]")
///     .with_series(Series::new("PiDR", vec![0.0, 1.0], vec![0.0, 2.0]));
/// let bars = BarChart::new("Final error", "error [m]", vec!["traj 1".into()])
///     .with_group(BarGroup::new("PiDR", vec![Some(5.0)]));
/// assert!(svg_bytes(&line)? > 0 && svg_bytes(&bars)? > 0);
/// assert_eq!(Chart::title(&bars), "Final error");
/// # Ok(())
/// # }
/// ```
pub trait Chart: Draw {
    /// The chart's title (also used in error messages).
    fn title(&self) -> &str;

    /// Checks the data without drawing anything.
    ///
    /// # Errors
    /// The first problem found ([`Error::NoData`], [`Error::EmptySeries`],
    /// [`Error::LengthMismatch`], [`Error::NonFinite`], ...), naming the
    /// chart and series.
    fn validate(&self) -> Result<()>;

    /// Size used by [`Chart::save`].
    fn default_size(&self) -> Size;

    /// Renders to `path` in `format` (atomically: temp file + rename).
    ///
    /// # Errors
    /// [`Error::InvalidSize`], a validation error, or an I/O or
    /// [`Error::Render`] error naming `path`.
    fn render(&self, path: impl AsRef<Path>, format: Format, size: Size) -> Result<()> {
        render_file(self, path.as_ref(), format, size)
    }

    /// Renders to an SVG document in memory.
    ///
    /// # Errors
    /// As [`Chart::render`].
    fn render_svg_string(&self, size: Size) -> Result<String> {
        render_svg(self, size, None)
    }

    /// Writes `<stem>.png` and `<stem>.svg` at the default size. A trailing
    /// `.png` / `.svg` extension on `stem` is replaced, anything else is kept.
    ///
    /// # Errors
    /// As [`Chart::render`].
    fn save(&self, stem: impl AsRef<Path>) -> Result<RenderedFiles> {
        save_both(self, stem.as_ref(), self.default_size())
    }

    /// Like [`Chart::save`] with an explicit size.
    ///
    /// # Errors
    /// As [`Chart::render`].
    fn save_sized(&self, stem: impl AsRef<Path>, size: Size) -> Result<RenderedFiles> {
        save_both(self, stem.as_ref(), size)
    }
}

fn prepare<C: Chart + ?Sized>(chart: &C, size: Size) -> Result<()> {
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

fn draw_root<C: Draw + ?Sized, DB: DrawingBackend>(
    chart: &C,
    root: DrawingArea<DB, Shift>,
    marks: &Marks,
) -> DrawResult {
    root.fill(&WHITE).map_err(de)?;
    chart.draw(&root, marks)?;
    root.present().map_err(de)
}

/// Renders an SVG document into memory; `path` only labels errors.
fn render_svg<C: Chart + ?Sized>(chart: &C, size: Size, path: Option<&Path>) -> Result<String> {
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
fn render_file<C: Chart + ?Sized>(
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

/// Writes both `<stem>.png` and `<stem>.svg`.
fn save_both<C: Chart + ?Sized>(chart: &C, stem: &Path, size: Size) -> Result<RenderedFiles> {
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
}
