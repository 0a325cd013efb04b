//! The crate's error type: every failure names the chart, series, table or
//! file it concerns, so a caller can tell what to fix without a debugger.

use std::path::PathBuf;

/// Everything that can go wrong while validating or writing a report
/// artefact.
///
/// Data errors (`EmptySeries`, `LengthMismatch`, `NonFinite`, ...) are
/// reported before any file is touched; I/O and rendering errors name the
/// path that was being written.
#[non_exhaustive]
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A chart has nothing to draw (no series, no bars, or only missing
    /// values).
    #[error("chart `{chart}` has no data to draw")]
    NoData {
        /// Title of the chart.
        chart: String,
    },
    /// A series or band has zero points.
    #[error("series `{series}` in chart `{chart}` is empty")]
    EmptySeries {
        /// Title of the chart.
        chart: String,
        /// Name of the series, band or bar group.
        series: String,
    },
    /// Two vectors that must be parallel have different lengths.
    #[error(
        "series `{series}` in chart `{chart}`: `{field}` has {found} values, expected {expected}"
    )]
    LengthMismatch {
        /// Title of the chart.
        chart: String,
        /// Name of the series, band or bar group.
        series: String,
        /// The field with the wrong length (`y`, `lower`, `values`, ...).
        field: &'static str,
        /// Length it should have had.
        expected: usize,
        /// Length it has.
        found: usize,
    },
    /// A value is NaN or infinite.
    #[error("series `{series}` in chart `{chart}`: `{field}[{index}]` is not finite ({value})")]
    NonFinite {
        /// Title of the chart.
        chart: String,
        /// Name of the series, band or bar group.
        series: String,
        /// The field holding the value (`x`, `y`, `lower`, ...).
        field: &'static str,
        /// Index of the first offending value.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A value is zero or negative on a logarithmic axis.
    #[error(
        "series `{series}` in chart `{chart}`: `{field}[{index}]` = {value} cannot be shown on a log axis"
    )]
    NonPositiveOnLogAxis {
        /// Title of the chart.
        chart: String,
        /// Name of the series, band or bar group.
        series: String,
        /// The field holding the value.
        field: &'static str,
        /// Index of the first offending value.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// A confidence band has `lower > upper` somewhere.
    #[error("band `{band}` in chart `{chart}`: lower > upper at index {index}")]
    InvertedBand {
        /// Title of the chart.
        chart: String,
        /// Name of the band.
        band: String,
        /// Index of the first inverted point.
        index: usize,
    },
    /// A required text (title or axis label) is empty.
    #[error("chart `{chart}`: {what} must not be empty")]
    MissingLabel {
        /// Title of the chart (may be empty if the title is what is missing).
        chart: String,
        /// Which label is missing (`"title"`, `"x_label"`, ...).
        what: &'static str,
    },
    /// An option has a value outside its domain.
    #[error("chart `{chart}`: invalid option: {message}")]
    InvalidOption {
        /// Title of the chart.
        chart: String,
        /// What is wrong.
        message: String,
    },
    /// `clip_to_truth_margin` was set but no series is the ground truth.
    #[error(
        "chart `{chart}`: clip_to_truth_margin needs a ground-truth series named `GT` or `truth`"
    )]
    MissingTruth {
        /// Title of the chart.
        chart: String,
    },
    /// The requested image size is zero or absurdly large.
    #[error("invalid image size {width}x{height} (each side must be 1..=16384 px)")]
    InvalidSize {
        /// Requested width in pixels.
        width: u32,
        /// Requested height in pixels.
        height: u32,
    },
    /// A table row has the wrong number of cells.
    #[error("table `{table}`: row {row} has {found} cells, expected {expected}")]
    RowLength {
        /// Title of the table.
        table: String,
        /// Zero-based row index.
        row: usize,
        /// Number of columns.
        expected: usize,
        /// Number of cells in the row.
        found: usize,
    },
    /// A figure path in a report is absolute, escapes the report folder, or
    /// is not a `.png` / `.svg` file.
    #[error("figure path `{path}` is invalid: {reason}")]
    InvalidFigurePath {
        /// The path as given.
        path: PathBuf,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The plotting library failed while drawing.
    #[error("rendering `{path}` failed: {message}")]
    Render {
        /// File being written (or `<svg string>` for in-memory renders).
        path: PathBuf,
        /// The plotting library's message.
        message: String,
    },
    /// A file-system operation failed.
    #[error("{action} `{path}` failed: {source}")]
    Io {
        /// What was being done (`"writing"`, `"renaming to"`, ...).
        action: &'static str,
        /// The path concerned.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// Writing CSV failed.
    #[error("CSV for table `{table}` failed: {source}")]
    Csv {
        /// Title of the table.
        table: String,
        /// The underlying error.
        #[source]
        source: csv::Error,
    },
    /// Serialising JSON failed.
    #[error("JSON for `{path}` failed: {source}")]
    Json {
        /// File being written.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
    /// The embedded font could not be registered with the plotting library.
    #[error("the embedded DejaVu Sans font could not be registered")]
    Font,
}

/// Result alias used throughout the crate.
pub type Result<T> = std::result::Result<T, Error>;

/// Outcome of drawing: plotting-library errors are flattened to text (the
/// renderer turns the text into [`Error::Render`] naming the file).
pub type DrawResult = std::result::Result<(), String>;

/// Turns any displayable plotting error into a [`DrawResult`] error.
pub(crate) fn de<E: std::fmt::Display>(e: E) -> String {
    e.to_string()
}

impl Error {
    /// Builds an [`Error::Io`].
    pub(crate) fn io(
        action: &'static str,
        path: impl Into<PathBuf>,
        source: std::io::Error,
    ) -> Self {
        Error::Io {
            action,
            path: path.into(),
            source,
        }
    }
}
