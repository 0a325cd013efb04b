//! Extreme but finite inputs must give a figure or an error, never a panic
//! or a hang (plotters' tick search loops forever on infinite spans).

use reports::{BarChart, BarGroup, Chart, Error, LineChart, Series, Size, TrajectoryPlot};

const S: Size = Size::new(320, 240);

fn line(x: Vec<f64>, y: Vec<f64>, log_y: bool) -> LineChart {
    LineChart::new("extreme", "x [s]", "y [m]")
        .with_log_y(log_y)
        .with_series(Series::new("PiDR", x, y))
}

#[test]
fn infinite_axis_span_gives_render_error_instead_of_hanging() {
    for c in [
        line(vec![0.0, 1.0], vec![-1e308, 1e308], false),
        line(vec![-1e308, 1e308], vec![0.0, 1.0], false),
    ] {
        assert!(matches!(c.render_svg_string(S), Err(Error::Render { .. })));
    }
    let t = TrajectoryPlot::new("t").with_series(Series::new(
        "GT",
        vec![-1e308, 1e308],
        vec![0.0, 1.0],
    ));
    assert!(matches!(t.render_svg_string(S), Err(Error::Render { .. })));
    let b = BarChart::new("b", "e [m]", vec!["a".into()])
        .with_group(BarGroup::new("x", vec![Some(1.7e308)]));
    assert!(matches!(b.render_svg_string(S), Err(Error::Render { .. })));
}

#[test]
fn degenerate_or_tiny_ranges_render_when_finite() {
    for c in [
        line(vec![0.0, 1.0], vec![1.0, 1.0 + 1e-15], false),
        line(vec![0.0, 1e-300], vec![1e-300, 2e-300], false),
        line(vec![0.0, 1.0], vec![1e-150, 1e150], true),
        // log axes are drawn in log10 coordinates: 600 decades are finite
        line(vec![0.0, 1.0], vec![1e-300, 1e300], true),
        line(vec![5.0, 5.0], vec![5.0, 5.0], true),
        line(vec![5.0, 5.0], vec![0.0, 0.0], false),
    ] {
        c.render_svg_string(S).unwrap();
    }
    let b = BarChart::new("b", "e [m]", vec!["a".into()])
        .with_group(BarGroup::new("x", vec![Some(0.0)]));
    b.render_svg_string(S).unwrap();
    let b = BarChart::new("b", "e [m]", vec!["a".into(), "b".into()])
        .with_group(BarGroup::new("x", vec![Some(-2.0), Some(3.0)]));
    b.render_svg_string(S).unwrap();
}

#[test]
fn near_max_finite_values_render_or_fail_without_hanging() {
    for c in [
        line(vec![0.0, 1.0], vec![0.0, 1.7e308], false),
        line(vec![0.0, 1.0], vec![-1.7e308, -1.6e308], false),
        line(vec![0.0, 1.0], vec![1e300, 1.000_000_01e300], false),
    ] {
        let _ = c.render_svg_string(S);
    }
}
