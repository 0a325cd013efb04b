//! Every figure kind, rendered with data that used to break the figures
//! (tracks far out of frame, spiky pointwise tracks, log axes inside one
//! decade, many series, same-method variants, missing paper values), must
//! pass [`reports::svg_check::check_svg`]: data inside the plot rectangle,
//! series colours at least CIEDE2000 20 apart, no overlapping text.
//!
//! Set `REPORTS_TEST_FIGURES=<dir>` to keep the PNG and SVG files for
//! looking at them.

use reports::svg_check::{check_svg, Problem};
use reports::Chart;
use reports::{
    Band, BarChart, BarGroup, Figure, LineChart, Series, SeriesStyle, Size, TrajectoryPlot,
};

/// A deterministic pseudo-random sequence in [-1, 1) (64-bit LCG, Knuth's
/// MMIX constants), so the spiky tracks are the same on every run.
fn noise(seed: u64, n: usize) -> Vec<f64> {
    let mut s = seed;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (s >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        })
        .collect()
}

/// A robot circling, like the rosbot trajectories.
fn circle(n: usize, r: f64) -> (Vec<f64>, Vec<f64>) {
    (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * 6.0 * std::f64::consts::PI;
            (1.5 + r * a.cos(), r * a.sin())
        })
        .unzip()
}

fn trajectory() -> TrajectoryPlot {
    let n = 600;
    let (gx, gy) = circle(n, 1.5);
    let spikes = |seed: u64, amp: f64| {
        let e = noise(seed, 2 * n);
        let x: Vec<f64> = gx
            .iter()
            .zip(&e)
            .map(|(g, d)| g + amp * d.powi(9) * 20.0 + 0.1 * d)
            .collect();
        let y: Vec<f64> = gy
            .iter()
            .zip(&e[n..])
            .map(|(g, d)| g + amp * d.powi(9) * 20.0 + 0.1 * d)
            .collect();
        (x, y)
    };
    let (px, py) = spikes(1, 1.0);
    let (mx, my) = spikes(2, 1.0);
    let drift = |k: f64| -> (Vec<f64>, Vec<f64>) {
        (
            gx.iter()
                .enumerate()
                .map(|(i, g)| g + k * (i as f64 / 40.0).powi(2))
                .collect(),
            gy.iter()
                .enumerate()
                .map(|(i, g)| g - k * (i as f64 / 60.0).powi(2))
                .collect(),
        )
    };
    let (ix, iy) = drift(0.05);
    let (ex, ey) = drift(0.01);
    TrajectoryPlot::new("rosbot R2: N-E trajectories (primary)")
        .with_series(Series::new("GT", gx.clone(), gy.clone()))
        .with_series(Series::new("stay-at-start", vec![gx[0]; n], vec![gy[0]; n]))
        .with_series(Series::new(
            "train-mean",
            gx.iter().map(|v| 0.8 * v).collect(),
            gy.iter().map(|v| 0.8 * v).collect(),
        ))
        .with_series(Series::new("2D INS", ix, iy))
        .with_series(Series::new("EKF-NHC", ex, ey))
        // far out of frame from the first epoch on: must say so, not vanish
        .with_series(Series::new(
            "MoRPI-A",
            vec![500.0, 900.0],
            vec![500.0, -400.0],
        ))
        .with_series(Series::new("MoRPI-PINN", mx, my).pointwise())
        .with_series(Series::new("PiDR", px, py).pointwise())
        .with_series(Series::new(
            "PiDR-EKF",
            gx.iter().map(|v| v + 0.05).collect(),
            gy.iter().map(|v| v - 0.05).collect(),
        ))
        .with_clip_to_truth_margin(1.6)
}

fn ate() -> LineChart {
    let t: Vec<f64> = (0..=600).map(|i| f64::from(i) * 0.5).collect();
    let e = noise(7, t.len());
    let mut c = LineChart::new(
        "rosbot R2: ATE over time (primary)",
        "time [s]",
        "horizontal ATE [m]",
    )
    .with_log_y(true);
    for (k, name) in [
        "stay-at-start",
        "train-mean",
        "motion-prior",
        "2D INS",
        "EKF-NHC",
        "MoRPI-PINN",
        "PiDR",
        "PiDR-EKF",
    ]
    .iter()
    .enumerate()
    {
        let y: Vec<f64> = t
            .iter()
            .zip(&e)
            .map(|(s, d)| {
                (0.2 + 0.1 * k as f64)
                    * (1.0 + 0.04 * s).powf(0.3 + 0.1 * k as f64)
                    * (1.0 + 0.5 * d.abs())
            })
            .collect();
        c = c.with_series(Series::new(*name, t.clone(), y));
    }
    c.with_series(
        Series::new(
            "unaided-INS reference",
            t.clone(),
            t.iter().map(|s| 0.01 * s * s + 0.01).collect(),
        )
        .with_style(SeriesStyle::Dashed),
    )
    .with_band(Band::new(
        "PiDR",
        t.clone(),
        t.iter().map(|s| 0.2 + 0.002 * s).collect(),
        t.iter().map(|s| 0.4 + 0.004 * s).collect(),
    ))
}

/// Training losses inside one decade, near-identical report colours.
fn loss() -> LineChart {
    let ep: Vec<f64> = (0..300).map(f64::from).collect();
    let mut c = LineChart::new(
        "Mobile robot (ROSbot stand-in), paper protocol: training loss",
        "epoch",
        "total loss",
    )
    .with_log_y(true);
    for (k, name) in ["MoRPI-PINN rosbot [R1,R4]", "PiDR rosbot [R1,R4]"]
        .iter()
        .enumerate()
    {
        let y = ep
            .iter()
            .map(|e| 9.0 + (30.0 + 20.0 * k as f64) * (-e / 60.0).exp())
            .collect();
        c = c.with_series(Series::new(*name, ep.clone(), y));
    }
    c
}

/// Nine variants of one method: distinct hues, dash cue.
fn ablation() -> LineChart {
    let ep: Vec<f64> = (0..300).map(f64::from).collect();
    let names = [
        "PiDR auv [T1,T2,T3,T5,T6,T7,T8]",
        "PiDR fixed_weights auv",
        "PiDR position_loss_only auv",
        "PiDR collocation_700 auv",
        "PiDR data_only auv",
        "PiDR physics_only auv",
        "PiDR velocity_orientation_only auv",
        "PiDR time_only auv",
        "PiDR no_time auv",
    ];
    let mut c = LineChart::new(
        "Ablation on AUV Set-1 (no EKF): training loss",
        "epoch",
        "total loss",
    )
    .with_log_y(true);
    for (k, name) in names.iter().enumerate() {
        let e = noise(k as u64 + 20, ep.len());
        let y = ep
            .iter()
            .zip(&e)
            .map(|(x, d)| {
                (1.5 + 3.0 * k as f64) * (1.0 + 3.0 * (-x / 10.0).exp()) * (1.0 + 0.03 * d)
            })
            .collect();
        c = c.with_series(Series::new(*name, ep.clone(), y));
    }
    c
}

/// A log-x sweep with markers.
fn sweep() -> LineChart {
    let x = vec![0.01, 0.03, 0.1, 0.3, 1.0, 3.0];
    LineChart::new(
        "AUV: PRMSE vs gyro noise",
        "gyro noise [deg/s]",
        "PRMSE [m]",
    )
    .with_log_x(true)
    .with_log_y(true)
    .with_series(
        Series::new("PiDR", x.clone(), x.iter().map(|v| 2.0 + v).collect())
            .with_style(SeriesStyle::LineMarkers),
    )
    .with_series(
        Series::new(
            "3D INS",
            x.clone(),
            x.iter().map(|v| 5.0 * v * 100.0).collect(),
        )
        .with_style(SeriesStyle::LineMarkers),
    )
}

fn bars() -> BarChart {
    let cats: Vec<String> = ["R2", "R3", "R5", "R6"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    BarChart::new(
        "rosbot: PRMSE per trajectory, ours and the paper's",
        "PRMSE [m]",
        cats,
    )
    .with_log_y(true)
    .with_values_shown(false)
    .with_group(BarGroup::new(
        "stay-at-start",
        vec![Some(2.1), Some(2.1), Some(3.0), Some(3.0)],
    ))
    .with_group(BarGroup::new(
        "2D INS",
        vec![Some(6.0), Some(9.0), Some(8.6), Some(10.4)],
    ))
    .with_group(
        BarGroup::new(
            "2D INS (paper)",
            vec![Some(6.6), Some(7.9), Some(8.3), Some(9.5)],
        )
        .with_color(reports::method_color("paper")),
    )
    .with_group(BarGroup::new(
        "MoRPI-PINN",
        vec![Some(0.4), Some(0.4), Some(0.55), Some(0.55)],
    ))
    .with_group(
        BarGroup::new("PiDR", vec![Some(0.45), Some(0.42), Some(0.65), Some(0.62)])
            .with_paper(vec![Some(5.0), None, Some(0.3), Some(0.4)]),
    )
    .with_group(
        BarGroup::new("MoRPI-A", vec![None, None, None, None]).with_paper(vec![
            Some(16.0),
            Some(16.0),
            Some(23.0),
            Some(23.0),
        ]),
    )
}

fn linear_bars() -> BarChart {
    let cats: Vec<String> = ["T10", "T11", "T13"]
        .iter()
        .map(|s| s.to_string())
        .collect();
    BarChart::new("auv: TDE per trajectory", "TDE [%]", cats)
        .with_x_label("trajectory")
        .with_group(BarGroup::new(
            "PiDR",
            vec![Some(12.0), Some(30.5), Some(8.25)],
        ))
        .with_group(BarGroup::new(
            "PiDR-EKF",
            vec![Some(10.0), Some(-4.0), Some(7.0)],
        ))
        .with_group(BarGroup::new(
            "3D INS",
            vec![Some(40.0), Some(55.0), Some(61.0)],
        ))
}

fn figures() -> Vec<(&'static str, Figure, Size)> {
    vec![
        ("trajectory", trajectory().into(), Size::new(900, 800)),
        ("trajectory-small", trajectory().into(), Size::new(480, 420)),
        ("ate", ate().into(), Size::new(1000, 620)),
        ("loss", loss().into(), Size::new(1000, 620)),
        ("ablation", ablation().into(), Size::new(1000, 620)),
        ("sweep", sweep().into(), Size::new(1000, 620)),
        ("bars", bars().into(), Size::new(1000, 620)),
        ("linear-bars", linear_bars().into(), Size::new(800, 500)),
    ]
}

#[test]
fn every_figure_kind_passes_the_svg_checks() {
    let keep = std::env::var_os("REPORTS_TEST_FIGURES").map(std::path::PathBuf::from);
    let mut failures = Vec::new();
    for (name, fig, size) in figures() {
        let svg = fig.render_svg_string(size).unwrap();
        for p in check_svg(&svg) {
            failures.push(format!("{name}: {p}"));
        }
        if let Some(dir) = &keep {
            fig.save_sized(dir.join(name), size).unwrap();
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn out_of_view_series_is_named_in_the_legend_and_the_note() {
    let svg = trajectory().render_svg_string(Size::new(900, 800)).unwrap();
    assert!(
        svg.contains("MoRPI-A (out of view)"),
        "legend names the series"
    );
    assert!(svg.contains("2D INS (clipped)"));
    assert!(
        svg.contains("cut at the frame: "),
        "the note lists the cut series"
    );
}

#[test]
fn truth_is_drawn_last_and_pointwise_series_first() {
    let svg = trajectory().render_svg_string(Size::new(900, 800)).unwrap();
    let pos = |n: &str| svg.find(&format!("data-name=\"{n}\"")).unwrap();
    assert!(pos("PiDR") < pos("2D INS"), "points under lines");
    assert!(pos("PiDR-EKF") < pos("GT"), "truth on top");
    // pointwise series are circles, not polylines
    let pidr = &svg[pos("PiDR")..];
    let pidr = &pidr[..pidr.find("</g>").unwrap()];
    assert!(pidr.contains("<circle") && !pidr.contains("<polyline"));
}

#[test]
fn log_axes_label_every_decade() {
    let svg = loss().render_svg_string(Size::new(1000, 620)).unwrap();
    let labels: Vec<&str> = svg
        .split("</text>")
        .filter_map(|t| t.rsplit('>').next())
        .map(str::trim)
        .collect();
    for decade in ["1", "10", "100"] {
        assert!(labels.contains(&decade), "{decade} missing in {labels:?}");
    }
}

#[test]
fn paper_bars_are_tints_with_one_legend_entry_and_fixed_slots() {
    let svg = bars().render_svg_string(Size::new(1000, 620)).unwrap();
    assert_eq!(
        svg.matches(">\npaper\n</text>").count(),
        1,
        "one 'paper' entry"
    );
    assert!(!svg.contains("2D INS (paper)"), "folded into 2D INS");
    assert_eq!(svg.matches("class=\"paper\"").count(), 3);
    // PiDR's paper bar for R3 is missing, its R5 bar keeps its slot: the
    // offset from PiDR's own bar is the same in every cluster.
    let group = |class: &str, name: &str| -> Vec<f64> {
        let start = svg
            .find(&format!("<g class=\"{class}\" data-name=\"{name}\">"))
            .unwrap();
        let body = &svg[start..];
        let body = &body[..body.find("</g>").unwrap()];
        body.split("<rect x=\"")
            .skip(1)
            .map(|r| r[..r.find('"').unwrap()].parse().unwrap())
            .collect()
    };
    let ours = group("series", "PiDR");
    let paper = group("paper", "PiDR");
    assert_eq!((ours.len(), paper.len()), (4, 3));
    let off = |i: usize, j: usize| paper[j] - ours[i];
    assert!((off(0, 0) - off(2, 1)).abs() <= 1.0 && (off(0, 0) - off(3, 2)).abs() <= 1.0);
}

#[test]
fn check_fails_on_a_figure_with_data_outside_its_frame() {
    // Remove the clipping by widening the recorded rectangle's opposite:
    // shrink it, so correctly clipped data now lies outside.
    let svg = ate().render_svg_string(Size::new(1000, 620)).unwrap();
    let start = svg.find("data-plot=\"").unwrap() + "data-plot=\"".len();
    let end = start + svg[start..].find('"').unwrap();
    let v: Vec<f64> = svg[start..end]
        .split(' ')
        .map(|n| n.parse().unwrap())
        .collect();
    let shrunk = format!("{} {} {} {}", v[0] + 100.0, v[1], v[2], v[3]);
    let bad = format!("{}{}{}", &svg[..start], shrunk, &svg[end..]);
    assert!(check_svg(&bad)
        .iter()
        .any(|p| matches!(p, Problem::OutsidePlot { .. })));
}
