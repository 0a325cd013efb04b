//! Behaviour of the chart renderers: output validity, legends, clipping and
//! rejection of bad data.

use std::fs;
use std::path::Path;

use reports::{
    Band, BarChart, BarGroup, Chart, Error, Figure, Format, LineChart, Series, SeriesStyle, Size,
    TrajectoryPlot,
};

const SMALL: Size = Size::new(480, 320);

fn ate_chart() -> LineChart {
    let t: Vec<f64> = (0..50).map(f64::from).collect();
    LineChart::new("ATE over time", "time [s]", "ATE [m]")
        .with_series(Series::new(
            "PiDR",
            t.clone(),
            t.iter().map(|v| 0.1 * v).collect(),
        ))
        .with_series(Series::new(
            "MoRPI-A",
            t.clone(),
            t.iter().map(|v| 0.2 * v).collect(),
        ))
        .with_series(
            Series::new(
                "closed-form reference",
                t.clone(),
                t.iter().map(|v| 0.15 * v).collect(),
            )
            .with_style(SeriesStyle::Dashed),
        )
        .with_band(Band::new(
            "PiDR",
            t.clone(),
            t.iter().map(|v| 0.08 * v).collect(),
            t.iter().map(|v| 0.12 * v).collect(),
        ))
}

fn png_dims(bytes: &[u8]) -> (u32, u32) {
    assert!(bytes.len() > 24, "PNG too short");
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR");
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    (be(&bytes[16..20]), be(&bytes[20..24]))
}

fn dir_entries(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

#[test]
fn line_chart_png_is_valid_with_requested_dimensions_when_rendered() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("ate.png");
    ate_chart()
        .render(&p, Format::Png, Size::new(640, 410))
        .unwrap();
    let bytes = fs::read(&p).unwrap();
    assert_eq!(png_dims(&bytes), (640, 410));
    assert_eq!(dir_entries(dir.path()), vec!["ate.png".to_string()]);
}

#[test]
fn line_chart_svg_contains_title_and_legend_names_when_rendered() {
    let svg = ate_chart().render_svg_string(SMALL).unwrap();
    let head = svg.trim_start();
    assert!(
        head.starts_with("<svg") || head.starts_with("<?xml"),
        "{}",
        &svg[..40]
    );
    assert!(svg.trim_end().ends_with("</svg>"));
    for text in [
        "ATE over time",
        "time [s]",
        "ATE [m]",
        "PiDR",
        "MoRPI-A",
        "closed-form reference",
    ] {
        assert!(svg.contains(text), "missing {text:?}");
    }
}

#[test]
fn legend_above_lists_every_series_once_when_selected() {
    let svg = ate_chart()
        .with_legend(reports::LegendPosition::Above)
        .render_svg_string(SMALL)
        .unwrap();
    for name in ["PiDR", "MoRPI-A", "closed-form reference"] {
        assert_eq!(svg.matches(&format!(">\n{name}\n<")).count(), 1, "{name}");
    }
}

#[test]
fn svg_escapes_markup_in_titles_when_rendered() {
    let mut c = ate_chart();
    c.title = "a<b & c".into();
    let svg = c.render_svg_string(SMALL).unwrap();
    assert!(svg.contains("a&lt;b &amp; c"));
    assert!(!svg.contains("a<b"));
}

#[test]
fn log_line_chart_renders_when_values_positive() {
    let e: Vec<f64> = (1..100).map(f64::from).collect();
    let c = LineChart::new("loss", "epoch [-]", "loss [m^2]")
        .with_log_y(true)
        .with_series(Series::new(
            "train",
            e.clone(),
            e.iter().map(|v| 10.0 / v).collect(),
        ));
    let svg = c.render_svg_string(SMALL).unwrap();
    assert!(svg.contains("train"));
}

#[test]
fn save_writes_png_and_svg_when_given_stem() {
    let dir = tempfile::tempdir().unwrap();
    let files = ate_chart()
        .save_sized(dir.path().join("figs/ate"), SMALL)
        .unwrap();
    assert_eq!(files.png, dir.path().join("figs/ate.png"));
    assert_eq!(files.svg, dir.path().join("figs/ate.svg"));
    assert_eq!(
        png_dims(&fs::read(&files.png).unwrap()),
        (SMALL.width, SMALL.height)
    );
    assert!(fs::read_to_string(&files.svg)
        .unwrap()
        .contains("ATE over time"));
    assert_eq!(
        dir_entries(&dir.path().join("figs")),
        vec!["ate.png".to_string(), "ate.svg".to_string()]
    );
}

fn drifting_trajectory() -> TrajectoryPlot {
    let n = 100;
    let a: Vec<f64> = (0..n).map(|i| f64::from(i) * 0.0628).collect();
    let e: Vec<f64> = a.iter().map(|a| 50.0 * a.sin()).collect();
    let no: Vec<f64> = a.iter().map(|a| 30.0 * (1.0 - a.cos())).collect();
    let ins_e: Vec<f64> = e
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.05 * (i * i) as f64)
        .collect();
    TrajectoryPlot::new("Trajectory 1")
        .with_series(Series::new("INS", ins_e, no.clone()))
        .with_series(Series::new(
            "PiDR",
            e.iter().map(|v| v + 1.0).collect(),
            no.clone(),
        ))
        .with_series(Series::new("GT", e, no))
}

#[test]
fn trajectory_marks_clipped_series_when_clip_margin_set() {
    let svg = drifting_trajectory()
        .with_clip_to_truth_margin(1.2)
        .render_svg_string(Size::new(500, 450))
        .unwrap();
    assert!(svg.contains("INS (clipped)"));
    assert!(!svg.contains("PiDR (clipped)"));
    assert!(svg.contains("GT extent"));
    assert!(svg.contains("East [m]") && svg.contains("North [m]"));
}

#[test]
fn trajectory_draws_truth_first_when_listed_last() {
    let svg = drifting_trajectory()
        .render_svg_string(Size::new(500, 450))
        .unwrap();
    // The legend follows drawing order, so GT's label comes first.
    let gt = svg.find(">\nGT\n<").expect("GT label");
    let ins = svg.find(">\nINS\n<").expect("INS label");
    assert!(gt < ins);
    assert!(!svg.contains("(clipped)"));
}

#[test]
fn trajectory_png_is_valid_with_requested_dimensions_when_rendered() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("traj.png");
    drifting_trajectory()
        .with_clip_to_truth_margin(1.5)
        .render(&p, Format::Png, Size::new(420, 400))
        .unwrap();
    assert_eq!(png_dims(&fs::read(&p).unwrap()), (420, 400));
}

fn bars() -> BarChart {
    BarChart::new(
        "Final error",
        "error [m]",
        vec!["traj 1".into(), "traj 2".into()],
    )
    .with_group(BarGroup::new("PiDR", vec![Some(5.02), None]))
    .with_group(BarGroup::new("paper", vec![Some(5.0), Some(6.1)]))
}

#[test]
fn bar_chart_renders_png_and_svg_when_values_missing() {
    let dir = tempfile::tempdir().unwrap();
    let files = bars().save_sized(dir.path().join("bars"), SMALL).unwrap();
    assert_eq!(png_dims(&fs::read(&files.png).unwrap()), (480, 320));
    let svg = fs::read_to_string(&files.svg).unwrap();
    for text in [
        "Final error",
        "error [m]",
        "traj 1",
        "traj 2",
        "PiDR",
        "paper",
    ] {
        assert!(svg.contains(text), "missing {text:?}");
    }
    let log = bars().with_log_y(true).render_svg_string(SMALL).unwrap();
    assert!(log.contains("traj 2"));
}

#[test]
fn bar_chart_rejects_wrong_value_count_with_length_mismatch() {
    let c = bars().with_group(BarGroup::new("MoRPI", vec![Some(1.0)]));
    match c.validate() {
        Err(Error::LengthMismatch {
            series,
            field,
            expected,
            found,
            ..
        }) => {
            assert_eq!(
                (series.as_str(), field, expected, found),
                ("MoRPI", "values", 2, 1)
            );
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn bar_chart_rejects_only_missing_values_with_no_data() {
    let c =
        BarChart::new("t", "e [m]", vec!["a".into()]).with_group(BarGroup::new("PiDR", vec![None]));
    assert!(matches!(c.validate(), Err(Error::NoData { .. })));
}

#[test]
fn nan_value_gives_non_finite_error_naming_series() {
    let c = LineChart::new("t", "x [s]", "y [m]").with_series(Series::new(
        "PiDR",
        vec![0.0, 1.0, 2.0],
        vec![0.0, f64::NAN, 1.0],
    ));
    match c.render_svg_string(SMALL) {
        Err(Error::NonFinite {
            series,
            field,
            index,
            ..
        }) => {
            assert_eq!((series.as_str(), field, index), ("PiDR", "y", 1));
        }
        other => panic!("unexpected {other:?}"),
    }
}

#[test]
fn empty_series_gives_empty_series_error() {
    let c = LineChart::new("t", "x [s]", "y [m]").with_series(Series::new("INS", vec![], vec![]));
    assert!(matches!(
        c.validate(),
        Err(Error::EmptySeries { ref series, .. }) if series == "INS"
    ));
    let none = LineChart::new("t", "x [s]", "y [m]");
    assert!(matches!(none.validate(), Err(Error::NoData { .. })));
}

#[test]
fn mismatched_lengths_give_length_mismatch_error() {
    let c = LineChart::new("t", "x [s]", "y [m]").with_series(Series::new(
        "EKF-NHC",
        vec![0.0, 1.0, 2.0],
        vec![0.0, 1.0],
    ));
    assert!(matches!(
        c.validate(),
        Err(Error::LengthMismatch { ref series, field: "y", expected: 3, found: 2, .. }) if series == "EKF-NHC"
    ));
    let b = ate_chart().with_band(Band::new("X", vec![0.0, 1.0], vec![0.0], vec![1.0, 2.0]));
    assert!(matches!(
        b.validate(),
        Err(Error::LengthMismatch { field: "lower", .. })
    ));
}

#[test]
fn inverted_band_gives_inverted_band_error() {
    let c = ate_chart().with_band(Band::new(
        "Q",
        vec![0.0, 1.0],
        vec![0.0, 2.0],
        vec![1.0, 1.5],
    ));
    assert!(matches!(
        c.validate(),
        Err(Error::InvertedBand { index: 1, .. })
    ));
}

#[test]
fn log_axis_with_zero_gives_non_positive_error() {
    let c = LineChart::new("t", "x [s]", "y [m]")
        .with_log_y(true)
        .with_series(Series::new("PiDR", vec![0.0, 1.0], vec![1.0, 0.0]));
    assert!(matches!(
        c.validate(),
        Err(Error::NonPositiveOnLogAxis { index: 1, .. })
    ));
}

#[test]
fn log_x_axis_with_zero_gives_non_positive_error_and_renders_when_positive() {
    let c = LineChart::new("sweep", "sigma [m/s^2]", "err [m]")
        .with_log_x(true)
        .with_series(Series::new("PiDR", vec![0.0, 0.1], vec![1.0, 2.0]));
    assert!(matches!(
        c.validate(),
        Err(Error::NonPositiveOnLogAxis {
            field: "x",
            index: 0,
            ..
        })
    ));
    let ok = LineChart::new("sweep", "sigma [m/s^2]", "err [m]")
        .with_log_x(true)
        .with_log_y(true)
        .with_series(
            Series::new("PiDR", vec![0.01, 0.1, 0.5], vec![0.1, 1.0, 4.0])
                .with_style(SeriesStyle::LineMarkers),
        );
    let svg = ok.render_svg_string(SMALL).unwrap();
    assert!(svg.contains("0.01") && svg.contains("sigma [m/s^2]"));
}

#[test]
fn missing_axis_label_gives_missing_label_error() {
    let c = LineChart::new("t", "", "y [m]").with_series(Series::new("a", vec![1.0], vec![1.0]));
    assert!(matches!(
        c.validate(),
        Err(Error::MissingLabel {
            what: "x_label",
            ..
        })
    ));
}

#[test]
fn clip_without_truth_gives_missing_truth_error() {
    let c = TrajectoryPlot::new("t")
        .with_series(Series::new("INS", vec![0.0, 1.0], vec![0.0, 1.0]))
        .with_clip_to_truth_margin(1.2);
    assert!(matches!(c.validate(), Err(Error::MissingTruth { .. })));
    let bad = drifting_trajectory().with_clip_to_truth_margin(0.5);
    assert!(matches!(bad.validate(), Err(Error::InvalidOption { .. })));
}

#[test]
fn zero_size_gives_invalid_size_error() {
    let dir = tempfile::tempdir().unwrap();
    let err = ate_chart()
        .render(dir.path().join("x.png"), Format::Png, Size::new(0, 100))
        .unwrap_err();
    assert!(matches!(
        err,
        Error::InvalidSize {
            width: 0,
            height: 100
        }
    ));
}

#[test]
fn bad_data_leaves_no_file_or_temp_file() {
    let dir = tempfile::tempdir().unwrap();
    let c = LineChart::new("t", "x [s]", "y [m]").with_series(Series::new(
        "a",
        vec![0.0, f64::INFINITY],
        vec![0.0, 1.0],
    ));
    assert!(c
        .render(dir.path().join("a.png"), Format::Png, SMALL)
        .is_err());
    assert!(c.save(dir.path().join("b")).is_err());
    assert!(dir_entries(dir.path()).is_empty());
}

#[test]
fn single_point_series_renders_without_panicking() {
    let c = LineChart::new("one point", "x [s]", "y [m]")
        .with_series(Series::new("PiDR", vec![3.0], vec![3.0]).with_style(SeriesStyle::Markers));
    c.render_svg_string(SMALL).unwrap();
    let t = TrajectoryPlot::new("still").with_series(Series::new("GT", vec![1.0], vec![1.0]));
    t.render_svg_string(SMALL).unwrap();
}

/// Renders through the `Chart` trait only, as generic code would.
fn svg_via_trait<C: Chart>(chart: &C) -> String {
    chart.render_svg_string(SMALL).unwrap()
}

#[test]
fn figure_renders_the_same_svg_as_the_chart_it_holds() {
    let kinds: Vec<(&str, Figure, String)> = vec![
        ("line", ate_chart().into(), svg_via_trait(&ate_chart())),
        (
            "trajectory",
            drifting_trajectory().into(),
            svg_via_trait(&drifting_trajectory()),
        ),
        ("bar", bars().into(), svg_via_trait(&bars())),
    ];
    let mut distinct = std::collections::HashSet::new();
    for (kind, figure, direct) in &kinds {
        assert_eq!(&svg_via_trait(figure), direct, "{kind}");
        assert!(
            distinct.insert(direct.clone()),
            "{kind}: same SVG as another kind"
        );
    }
    assert_eq!(Chart::title(&kinds[0].1), ate_chart().title);
    assert_eq!(Chart::default_size(&kinds[1].1), Size::new(900, 800));
}
