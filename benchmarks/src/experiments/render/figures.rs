//! The figures of a part: trajectories and ATE over time per test run, PRMSE bars, loss
//! curves.

use super::{series, slug};
use crate::experiments::paper::MainTable;
use crate::experiments::results::{Group, PartResults, TrainingRecord};
use crate::registry::{paper_row, METRICS};
use crate::vocabulary::names;
use reports::{BarChart, BarGroup, LineChart, Section, Series, SeriesStyle, TrajectoryPlot};

pub(super) fn part_figures(
    mut s: Section,
    part: &PartResults,
    group: &Group,
    dir_prefix: &str,
) -> Section {
    // the protocols part mixes platforms: its groups say which one they are
    let platform = if let Some(p) = &part.platform {
        if p == "robot" {
            "rosbot"
        } else {
            "auv"
        }
    } else if group.name.starts_with("robot") {
        "rosbot"
    } else if group.name.starts_with("AUV") || !part.dataset.starts_with("rosbot") {
        "auv"
    } else {
        "rosbot"
    };
    // the figures name what they show: a dataset folder by its name (a benchmark), a study's
    // part by its platform (the protocols part mixes datasets)
    let name = if part.platform.is_some() {
        part.dataset.as_str()
    } else {
        platform
    };
    let plane_label = if platform == "rosbot" {
        "horizontal ATE [m]"
    } else {
        "3D ATE [m]"
    };
    // the group in the title only when it is short (a split name); protocols are in the caption
    let context = if group.name.len() <= 16 {
        format!(" ({})", group.name)
    } else {
        String::new()
    };
    for tr in &group.test {
        let mut plot = TrajectoryPlot::new(format!("{name} {tr}: N-E trajectories{context}"));
        if let Some(truth) = part.truth_tracks.get(tr) {
            plot = plot.with_series(Series::new(
                "GT",
                truth.iter().map(|p| p[2]).collect(),
                truth.iter().map(|p| p[1]).collect(),
            ));
        }
        let mut ate = LineChart::new(
            format!("{name} {tr}: ATE over time{context}"),
            "time [s]",
            plane_label,
        );
        for m in group.methods() {
            if let Some(e) = group.get(&m, tr) {
                let track = series(
                    &m,
                    e.track.iter().map(|p| p[2]).collect(),
                    e.track.iter().map(|p| p[1]).collect(),
                );
                // the networks output one independent position per epoch: points, not a line
                plot = plot.with_series(if crate::registry::is_pointwise(&m) {
                    track.pointwise()
                } else {
                    track
                });
                let (x, y) = positive(&e.ate);
                // an ATE of zero everywhere (a floor fitted on the test trajectory itself)
                // has nothing to show on a log axis
                if !x.is_empty() {
                    ate = ate.with_series(series(&m, x, y));
                }
            }
        }
        if let Some(r) = part.reference_curves.get(tr) {
            let (x, y) = positive(r);
            ate =
                ate.with_series(series(names::INS_REFERENCE, x, y).with_style(SeriesStyle::Dashed));
        }
        let slug = slug(tr);
        s = s
            .chart(plot.with_clip_to_truth_margin(1.6), format!("figures/{dir_prefix}-{slug}-trajectory"), format!("{tr} ({}): GT and every method in the N-E plane (axes limited to the GT extent; clipped series say so; the networks' independent per-epoch outputs as points).", group.name))
            .chart(ate.with_log_y(true), format!("figures/{dir_prefix}-{slug}-ate"), format!("{tr} ({}): ATE over time, with the 1-sigma drift of an unaided INS with this IMU (dashed; a linear covariance analysis of the unaided 2D INS (robot) or 3D INS (AUV) along the true path).", group.name));
        if platform == "auv" {
            if let Some(truth) = part.truth_tracks.get(tr) {
                let mut depth = LineChart::new(
                    format!("{name} {tr}: depth over time"),
                    "time [s]",
                    "depth [m]",
                )
                .with_series(Series::new(
                    "GT",
                    truth.iter().map(|p| p[0]).collect(),
                    truth.iter().map(|p| p[3]).collect(),
                ));
                for m in [names::PIDR, names::PIDR_EKF] {
                    if let Some(e) = group.get(m, tr) {
                        depth = depth.with_series(series(
                            m,
                            e.track.iter().map(|p| p[0]).collect(),
                            e.track.iter().map(|p| p[3]).collect(),
                        ));
                    }
                }
                s = s.chart(
                    depth,
                    format!("figures/{dir_prefix}-{slug}-depth"),
                    format!("{tr}: depth (down) over time."),
                );
            }
        }
    }
    s
}

/// The points of a curve with a positive, finite value (for a log axis).
fn positive(points: &[[f64; 2]]) -> (Vec<f64>, Vec<f64>) {
    points
        .iter()
        .filter(|p| p[1] > 0.0 && p[1].is_finite())
        .map(|p| (p[0], p[1]))
        .unzip()
}

pub(super) fn bars(
    part: &PartResults,
    group: &Group,
    paper: &MainTable,
    dir_prefix: &str,
    s: Section,
) -> Section {
    let mut chart = BarChart::new(
        format!(
            "{}: PRMSE per trajectory, ours and the paper's",
            part.dataset
        ),
        METRICS[0].label(), // PRMSE
        group.test.clone(),
    )
    .with_log_y(true)
    .with_values_shown(false);
    for m in group.methods() {
        let mut bars = BarGroup::new(
            &m,
            group
                .test
                .iter()
                .map(|tr| group.get(&m, tr).map(|e| e.prmse_m))
                .collect(),
        );
        if let Some(c) = crate::registry::colour_of(&m) {
            bars = bars.with_color(c);
        }
        if let Some(r) = paper_row(&m) {
            bars = bars.with_paper(
                group
                    .test
                    .iter()
                    .map(|tr| paper.value("prmse_m", r, tr))
                    .collect(),
            );
        }
        chart = chart.with_group(bars);
    }
    s.chart(
        chart,
        format!("figures/{dir_prefix}-prmse-bars"),
        "PRMSE per test trajectory: ours (method colour) beside the paper's (a lighter tint of the same colour, legend 'paper').",
    )
}

/// Whether a training record is the windowed network's (its loss, a likelihood, can be
/// negative: it has a figure of its own on a linear axis).
fn is_window_training(t: &TrainingRecord) -> bool {
    t.label.starts_with(crate::registry::names::WINDOW_EKF)
}

pub(super) fn losses(part: &PartResults, s: Section) -> Section {
    let s = loss_figure(part, s, false);
    loss_figure(part, s, true)
}

/// The loss curves of the part's PiDR-family trainings (log axis), or of its windowed-network
/// trainings (linear axis).
fn loss_figure(part: &PartResults, s: Section, window: bool) -> Section {
    let mut seen = std::collections::BTreeSet::new();
    let trainings: Vec<&TrainingRecord> = part
        .trainings
        .iter()
        .filter(|t| is_window_training(t) == window && seen.insert(t.label.clone()))
        .collect();
    if trainings.is_empty() {
        return s;
    }
    let (title, stem, caption) = if window {
        (
            format!("{}: training loss of the windowed network", part.title),
            format!("figures/{}-window-loss", part.part),
            "Training loss curves of the windowed network (3 x Gaussian NLL + 2 x physics loss per epoch; the NLL is negative once the variances are smaller than 1 in normalised units).",
        )
    } else {
        (
            format!("{}: training loss", part.title),
            format!("figures/{}-loss", part.part),
            "Training loss curves (total weighted loss per epoch).",
        )
    };
    let mut chart = LineChart::new(title, "epoch", "total loss").with_log_y(!window);
    for t in trainings {
        let pts: Vec<&[f64; 4]> = t
            .curve
            .iter()
            .filter(|p| p[1].is_finite() && (window || p[1] > 0.0))
            .collect();
        if pts.is_empty() {
            continue;
        }
        chart = chart.with_series(series(
            &t.label,
            pts.iter().map(|p| p[0]).collect(),
            pts.iter().map(|p| p[1]).collect(),
        ));
    }
    s.chart(chart, stem, caption)
}

/// The grey of the Monte Carlo band (a colour no method uses).
const BAND_GREY: reports::Rgb = reports::Rgb {
    r: 150,
    g: 150,
    b: 150,
};

/// The Monte Carlo ANEES of every filter of `protocol` over time since the start (pooled over
/// its trajectories where it has several), on a log axis, with the 95 % band of the pooled
/// average; `None` without a row to draw.
pub(super) fn monte_carlo_figure(
    mc: &crate::experiments::consistency::MonteCarlo,
    protocol: &str,
) -> Option<LineChart> {
    use crate::experiments::consistency::POOLED;
    let rows: Vec<_> = mc.rows.iter().filter(|r| r.protocol == protocol).collect();
    let pooled = rows.iter().any(|r| r.trajectory == POOLED);
    let shown: Vec<_> = rows
        .iter()
        .filter(|r| (r.trajectory == POOLED) == pooled && r.nees.is_some())
        .collect();
    let first = shown.first()?.nees.as_ref()?;
    let what = if pooled {
        String::new()
    } else {
        format!(" {}", shown[0].trajectory)
    };
    let mut chart = LineChart::new(
        format!("{protocol}{what}: ANEES, {} runs", mc.runs),
        "time since the start [s]",
        "average position NEES (3 dof)",
    )
    .with_log_y(true);
    let (t0, t1) = shown
        .iter()
        .filter_map(|r| r.nees.as_ref())
        .flat_map(|s| s.series.iter().map(|p| p[0]))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |a, t| {
            (a.0.min(t), a.1.max(t))
        });
    chart = chart.with_band(
        reports::Band::new(
            format!("95 % band ({} values per epoch)", first.values_per_epoch),
            vec![t0, t1],
            vec![first.lo, first.lo],
            vec![first.hi, first.hi],
        )
        .with_color(BAND_GREY),
    );
    for r in shown {
        let s = r.nees.as_ref()?;
        let (x, y) = positive(&s.series);
        if !x.is_empty() {
            chart = chart.with_series(series(&r.method, x, y));
        }
    }
    Some(chart)
}
