//! `reports` renders plain data — curves, trajectories, bar groups, tables and
//! prose — to report files: PNG and SVG figures, Markdown / CSV / HTML tables,
//! and a `report.md` plus a self-contained `index.html` per report.
//!
//! It depends on none of the project's other crates: callers convert their
//! results into the plain types here ([`LineChart`], [`TrajectoryPlot`],
//! [`BarChart`], [`Table`], [`Report`]). Every chart kind implements the
//! [`Chart`] trait (validate, render, save; also available as inherent
//! methods) and [`Figure`] holds any of them. All data is validated before
//! any file is created (bad data gives an [`Error`] naming the chart and
//! series, never a panic), every file is written atomically (temporary file
//! in the same folder, then rename), and text is drawn with an embedded
//! DejaVu Sans font (`assets/LICENSE-DejaVu.txt`), so output never depends
//! on the fonts installed on the machine.
//!
//! Colours: a caller sets a series' colour (`with_color`, the benchmarks
//! take theirs from the Okabe–Ito based [`PALETTE`] through their method
//! registry, so a method looks the same in every figure); a series without
//! one gets [`method_color`] of its name (black for the ground truth, else
//! derived from the name); a figure whose series would come out too alike
//! gives them other palette colours ([`figure_colors`], CIEDE2000 >= 20). All data is
//! clipped to the plotting rectangle before drawing, methods that output
//! independent points per epoch can be drawn as points
//! ([`Series::pointwise`]), and [`svg_check::check_svg`] checks a rendered
//! SVG for data outside its frame, look-alike series and overlapping text.
//!
//! ```
//! use reports::{Band, Cell, LineChart, Report, Section, Series, SeriesStyle, Table};
//!
//! # fn main() -> reports::Result<()> {
//! let t: Vec<f64> = (0..=60).map(f64::from).collect();
//! let ate = LineChart::new("ATE over time", "time [s]", "ATE [m]")
//!     .with_series(Series::new("PiDR", t.clone(), t.iter().map(|s| 0.05 * s).collect()))
//!     .with_band(Band::new(
//!         "PiDR",
//!         t.clone(),
//!         t.iter().map(|s| 0.04 * s).collect(),
//!         t.iter().map(|s| 0.06 * s).collect(),
//!     ))
//!     .with_series(
//!         Series::new("closed-form reference", t.clone(), t.iter().map(|s| 0.07 * s).collect())
//!             .with_style(SeriesStyle::Dashed),
//!     );
//!
//! let table = Table::new("ATE [m]", vec!["method".into(), "traj 1".into()])
//!     .with_row(vec![Cell::text("PiDR"), Cell::compare(Some(5.02), Some(5.0), 2)]);
//! assert!(table.to_markdown()?.contains("5.02 (paper 5.0, +0.4 %)"));
//!
//! let dir = tempfile::tempdir().unwrap();
//! let files = Report::new("Experiment 1")
//!     .with_section(
//!         Section::new("Accuracy")
//!             .paragraph("Shaded: 95 % CI over seeds.")
//!             .chart(ate, "figures/ate", "ATE of PiDR vs the closed-form reference")
//!             .table(table),
//!     )
//!     .write(dir.path())?;
//! assert!(files.html.ends_with("index.html"));
//! assert!(dir.path().join("figures/ate.png").is_file());
//! # Ok(())
//! # }
//! ```

// Modules by layer; each uses only modules of its own or a lower layer.
// - plain data and helpers: error, color, style, data, check, escape, frame,
//   font, atomic
// - drawing: theme, marks, axis, paint, legend, and chart (the `Chart`
//   trait and the render pipeline)
// - chart kinds: line_chart, bar_chart, trajectory, then figure (any kind)
// - documents: html, table (and table_width, its width in HTML), report; svg_check reads
//   rendered SVGs
mod atomic;
mod axis;
mod bar_chart;
mod chart;
mod check;
mod color;
mod data;
mod error;
mod escape;
mod figure;
mod font;
mod frame;
mod html;
mod legend;
mod line_chart;
mod marks;
mod paint;
mod report;
mod style;
pub mod svg_check;
mod table;
mod table_width;
mod theme;
mod trajectory;

pub use atomic::{remove_interrupted_writes, write_atomic, write_json};
pub use bar_chart::{BarChart, BarGroup};
pub use chart::Chart;
pub use color::{ciede2000, ciede2000_lab, srgb_to_lab, tint, Lab, Rgb};
pub use data::{Band, Format, LegendPosition, RenderedFiles, Series, SeriesStyle, Size};
pub use error::{Error, Result};
pub use escape::escape_html;
pub use figure::Figure;
pub use line_chart::LineChart;
pub use report::{Block, Report, ReportFiles, Section};
pub use style::{
    figure_colors, is_truth, method_color, normalize_method_name, paper_tint, DASH_CUE_ABOVE,
    MIN_SERIES_DELTA_E, PALETTE, PAPER_TINT,
};
pub use table::{relative_diff_pct, Cell, Table, MISSING};
pub use table_width::{CONTENT_WIDTH_PX, TABLE_FONT_PX};
pub use trajectory::{TrajectoryPlot, EAST_LABEL, NORTH_LABEL};
