//! Tables, figures and the report from stored [`StudyResults`]: used by `reproduce` after
//! computing and by `report` to re-render without recomputing.

use super::methods::{names, Evaluation};
use super::paper::{MainTable, PaperTables};
use super::results::{Group, PartResults, StudyResults, TrainingRecord};
use anyhow::{Context, Result};
use reports::{
    BarChart, BarGroup, Cell, LineChart, Report, Section, Series, SeriesStyle, Table,
    TrajectoryPlot,
};
use std::path::Path;

use crate::registry::{paper_row, Metric, METRICS};

/// A series named for a method, in the method's registry colour (other names keep the
/// figure's default colour).
fn series(name: &str, x: Vec<f64>, y: Vec<f64>) -> Series {
    let s = Series::new(name, x, y);
    match crate::registry::colour_of(name) {
        Some(c) => s.with_color(c),
        None => s,
    }
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The mean of `metric` of `method` over every test trajectory of `group`; `None` unless it
/// was scored on all of them.
fn mean_over_test(group: &Group, method: &str, metric: fn(&Evaluation) -> f64) -> Option<f64> {
    let v: Vec<f64> = group
        .test
        .iter()
        .filter_map(|tr| group.get(method, tr).map(metric))
        .collect();
    (v.len() == group.test.len()).then(|| mean(&v)).flatten()
}

/// The mean PRMSE of `method` over every test trajectory of `group`.
fn mean_prmse(group: &Group, method: &str) -> Option<f64> {
    mean_over_test(group, method, |e| e.prmse_m)
}

/// The floor with the lowest mean PRMSE in `group`, with that PRMSE.
fn best_floor(group: &Group) -> Option<(&'static str, f64)> {
    crate::registry::floor_names()
        .iter()
        .filter_map(|f| mean_prmse(group, f).map(|v| (*f, v)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Whether a (non-floor) method fails to beat the best floor of `group` in mean PRMSE.
fn below_floor(group: &Group, method: &str) -> bool {
    if crate::registry::is_floor(method) {
        return false;
    }
    match (mean_prmse(group, method), best_floor(group)) {
        (Some(v), Some((_, f))) => v >= f,
        _ => false,
    }
}

/// An improvement in %, ours with the paper's beside it and no relative difference (a ratio
/// of two percentages means nothing).
fn improvement_cell(ours: Option<f64>, paper: Option<f64>) -> Cell {
    Cell::text(match (ours, paper) {
        (Some(v), Some(p)) => format!("{v:+.0} % (paper {p:+.1} %)"),
        (Some(v), None) => format!("{v:+.0} %"),
        (None, Some(p)) => format!("— (paper {p:+.1} %)"),
        (None, None) => "—".to_string(),
    })
}

/// Marker for a row that does not beat the best floor.
const BELOW_FLOOR: &str = " (≤ floor)";

/// The cell of a method that could not run: the failure and its short reason.
fn failed_cell(group: &Group, method: &str, trajectory: &str) -> Option<Cell> {
    group
        .failure(method, trajectory)
        .map(|f| Cell::text(format!("failed: {}", f.short())))
}

/// The row label of a method: floors say so, rows that do not beat the best floor are marked.
fn method_label(group: &Group, method: &str) -> String {
    if crate::registry::is_floor(method) {
        format!("{method} (floor)")
    } else if below_floor(group, method) {
        format!("{method}{BELOW_FLOOR}")
    } else {
        method.to_string()
    }
}

/// The paper-layout table of one part (robot or AUV) in long form, for the CSV: metric x
/// method rows, trajectories, average and "improvement using PiDR-EKF" columns, ours beside
/// the paper's.
pub fn main_table(title: &str, group: &Group, paper: &MainTable) -> Table {
    metric_table(title, group, paper, &METRICS, true)
}

/// The same content as [`main_table`], one table per metric (methods as rows, the unit in the
/// title), as the report shows it; the notes are on the first.
pub fn main_tables(title: &str, group: &Group, paper: &MainTable) -> Vec<Table> {
    METRICS
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let mut t = metric_table(
                &format!("{title}: {}", m.label()),
                group,
                paper,
                std::slice::from_ref(m),
                false,
            );
            if i > 0 {
                t.notes.clear();
            }
            t
        })
        .collect()
}

fn metric_table(
    title: &str,
    group: &Group,
    paper: &MainTable,
    metrics: &[Metric],
    metric_column: bool,
) -> Table {
    let improvement_col = paper.columns.last().cloned().unwrap_or_default();
    let mut columns = Vec::new();
    if metric_column {
        columns.push("Metric".to_string());
    }
    columns.push("Method".to_string());
    columns.extend(group.test.iter().cloned());
    columns.push("Average".into());
    // the improvement column only where PiDR-EKF ran (a benchmark may leave it out)
    let with_improvement = group.methods().iter().any(|m| m == names::PIDR_EKF);
    if with_improvement {
        columns.push(improvement_col.clone());
    }
    let mut t = Table::new(title, columns);
    for metric in metrics {
        let (key, label, dec) = (metric.id, metric.label(), metric.decimals);
        let ekf_avg = mean(
            &group
                .test
                .iter()
                .filter_map(|tr| group.get(names::PIDR_EKF, tr).map(metric.of))
                .collect::<Vec<_>>(),
        );
        for m in group.methods() {
            let prow = paper_row(&m);
            let mut row = Vec::new();
            if metric_column {
                row.push(Cell::text(&label));
            }
            row.push(Cell::text(method_label(group, &m)));
            let mut ours_vals = Vec::new();
            for tr in &group.test {
                let ours = group.get(&m, tr).map(metric.of);
                if let Some(v) = ours {
                    ours_vals.push(v);
                }
                let p = prow.and_then(|r| paper.value(key, r, tr));
                row.push(failed_cell(group, &m, tr).unwrap_or_else(|| Cell::compare(ours, p, dec)));
            }
            let avg = if ours_vals.len() == group.test.len() {
                mean(&ours_vals)
            } else {
                None
            };
            row.push(Cell::compare(
                avg,
                prow.and_then(|r| paper.value(key, r, "Average")),
                dec,
            ));
            // an error metric improves by a relative change; TDE, a percentage, by points
            let imp = match (avg, ekf_avg) {
                (Some(a), Some(k)) if m != names::PIDR_EKF && key == "tde_pct" => Some(a - k),
                (Some(a), Some(k)) if m != names::PIDR_EKF && a > 0.0 => Some((a - k) / a * 100.0),
                _ => None,
            };
            if !with_improvement {
                t.push_row(row);
                continue;
            }
            row.push(if key == "tde_pct" {
                // a difference of percentages is not comparable with the paper's ratio
                Cell::text(imp.map_or_else(|| "—".to_string(), |v| format!("{v:+.1} pp")))
            } else {
                // the paper's improvement beside ours, without a relative difference (a ratio
                // of two percentages means nothing)
                improvement_cell(
                    imp,
                    prow.and_then(|r| paper.value(key, r, &improvement_col)),
                )
            });
            t.push_row(row);
        }
    }
    let floor_note = match best_floor(group) {
        Some((f, v)) => format!(
            "Floors (trivial predictors, `baselines::floors`): stay-at-start holds the first GT pose; train-mean predicts the mean of the training runs' GT at the same time since start; motion-prior integrates the gyro attitude at the training runs' mean speed. The best floor here is {f} (mean PRMSE {v:.2} m); a row marked{BELOW_FLOOR} does not beat it."
        ),
        None => "Floors: none could be scored on every test trajectory.".to_string(),
    };
    if paper.label.is_empty() {
        // a user's dataset: no paper to compare with
        let t = t
            .with_note("Each cell: ours, against the noise-free truth at every GT epoch where the dataset has a truth, else against its GT.")
            .with_note(floor_note)
            .with_note("A cell 'failed: ...' is a run in which the method could not work (MoRPI without periodic peaks, say); its full reason is in the notes below. Averages are shown only for methods scored on every trajectory.");
        return if with_improvement {
            t.with_note("Improvement using PiDR-EKF: the relative change (row average minus PiDR-EKF's, over the row's) of PRMSE, MATE and FDE in %; for TDE, itself a percentage, the difference in percentage points (pp).")
        } else {
            t
        };
    }
    t.with_note("Each cell: ours (paper value, relative difference). Ours: noise-free truth at every GT epoch; paper: its GT.")
        .with_note(floor_note)
        .with_note("A cell 'failed: ...' is a run in which the method could not work (MoRPI without periodic peaks, say); its full reason is in the notes below. Averages are shown only for methods scored on every trajectory.")
        .with_note("TDE is PRMSE / D x 100 by the paper's own definition; the paper's TDE column does not always follow it (its robot table gives PiDR on R5 a PRMSE of 0.3 m with a TDE of 18 %), so large TDE differences partly reflect the paper's inconsistency.")
        .with_note("Improvement using PiDR-EKF: the relative change (row average minus PiDR-EKF's, over the row's) of PRMSE, MATE and FDE in %, with the paper's printed improvement beside it (no relative difference: a ratio of two percentages means nothing); for TDE, itself a percentage, the difference in percentage points (pp).")
        .with_note("MoRPI-A is compared with the paper's 'MoRPI' row (the accelerometer variant of the original MoRPI); MoRPI-G, EKF-NHC have no paper row. MoRPI-PINN is our re-derivation (its internals are not public).")
}

fn part_figures(mut s: Section, part: &PartResults, group: &Group, dir_prefix: &str) -> Section {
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
        let mut plot = TrajectoryPlot::new(format!("{platform} {tr}: N-E trajectories{context}"));
        if let Some(truth) = part.truth_tracks.get(tr) {
            plot = plot.with_series(Series::new(
                "GT",
                truth.iter().map(|p| p[2]).collect(),
                truth.iter().map(|p| p[1]).collect(),
            ));
        }
        let mut ate = LineChart::new(
            format!("{platform} {tr}: ATE over time{context}"),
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
                    format!("auv {tr}: depth over time"),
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

fn bars(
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

fn losses(part: &PartResults, s: Section) -> Section {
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

fn training_table(part: &PartResults, paper: &PaperTables) -> Table {
    let mut t = Table::new(
        format!("{}: training cost (CPU)", part.title),
        vec![
            "Training".into(),
            "Epochs".into(),
            "Steps".into(),
            "Wall [s]".into(),
            "ms / step".into(),
            "Stop".into(),
        ],
    );
    let mut seen = std::collections::BTreeSet::new();
    for r in part
        .trainings
        .iter()
        .filter(|r| seen.insert(r.label.clone()))
    {
        t.push_row(vec![
            Cell::text(&r.label),
            Cell::number(r.epochs as f64, 0),
            Cell::number(r.steps as f64, 0),
            Cell::number(r.wall_s, 1),
            Cell::number(r.ms_per_step, 2),
            Cell::text(&r.stop),
        ]);
    }
    t.with_note(format!(
        "Paper: {:.1} s training and {:.2} GB peak GPU memory on an NVIDIA RTX 4090 (Table 'Software configuration').",
        paper.training.time_s, paper.training.peak_gpu_memory_gb
    ))
}

fn crossval_table(part: &PartResults, paper: &PaperTables) -> Table {
    let mut t = Table::new(
        "Cross-validation on the AUV: PRMSE [m]",
        vec![
            "Set".into(),
            "Train".into(),
            "Test".into(),
            "PiDR".into(),
            "PiDR-EKF".into(),
            "Improvement [%]".into(),
            "Best floor".into(),
        ],
    );
    for (i, g) in part.groups.iter().enumerate() {
        let p = paper.crossval.get(i);
        for (j, tr) in g.test.iter().enumerate() {
            let a = g.get(names::PIDR, tr).map(|e| e.prmse_m);
            let b = g.get(names::PIDR_EKF, tr).map(|e| e.prmse_m);
            let imp = match (a, b) {
                (Some(a), Some(b)) if a > 0.0 => Some((a - b) / a * 100.0),
                _ => None,
            };
            let floor = crate::registry::floor_names()
                .iter()
                .filter_map(|f| g.get(f, tr).map(|e| (*f, e.prmse_m)))
                .min_by(|x, y| x.1.total_cmp(&y.1));
            let mark = |v: Option<f64>| match (v, floor) {
                (Some(v), Some((_, f))) => v >= f,
                _ => false,
            };
            let cell = |v: Option<f64>, paper: Option<f64>, method: &str| {
                if let Some(c) = failed_cell(g, method, tr) {
                    return c;
                }
                let c = Cell::compare(v, paper, 2);
                if mark(v) {
                    Cell::text(format!("{}{BELOW_FLOOR}", c.display()))
                } else {
                    c
                }
            };
            t.push_row(vec![
                Cell::text(&g.name),
                Cell::text(g.train.join(",")),
                Cell::text(tr),
                cell(
                    a,
                    p.and_then(|p| p.pidr_prmse_m.get(j).copied()),
                    names::PIDR,
                ),
                cell(
                    b,
                    p.and_then(|p| p.pidr_ekf_prmse_m.get(j).copied()),
                    names::PIDR_EKF,
                ),
                improvement_cell(imp, p.and_then(|p| p.improvement_pct.get(j).copied())),
                Cell::text(
                    floor
                        .map(|(f, v)| format!("{v:.2} ({f})"))
                        .unwrap_or_else(|| "-".into()),
                ),
            ]);
        }
    }
    t.with_note("Paper: Table 'Cross-validation results'. The paper's sets are transcribed in benchmarks/data/paper_tables.toml.")
        .with_note(format!("Best floor: the lowest PRMSE [m] of stay-at-start, train-mean and motion-prior on the same mission; a cell marked{BELOW_FLOOR} does not beat it."))
}

fn ablation_table(part: &PartResults, paper: &PaperTables) -> Table {
    let mut t = Table::new(
        "Ablation on AUV Set-1: MATE [m] averaged over the test missions",
        vec!["Variant".into(), "MATE [m]".into()],
    );
    let mean_mate = |g: &Group, method: &str| mean_over_test(g, method, |e| e.mate_m);
    let floors = part
        .groups
        .iter()
        .find(|g| g.name == super::parts::FLOORS_GROUP);
    let best = floors.and_then(|g| {
        crate::registry::floor_names()
            .iter()
            .filter_map(|f| mean_mate(g, f))
            .min_by(f64::total_cmp)
    });
    for g in part
        .groups
        .iter()
        .filter(|g| g.name != super::parts::FLOORS_GROUP)
    {
        let avg = mean_mate(g, &g.name);
        let label = match (avg, best) {
            (Some(a), Some(b)) if a >= b => format!("{}{BELOW_FLOOR}", g.name),
            _ => g.name.clone(),
        };
        let failed = g.test.iter().find_map(|tr| failed_cell(g, &g.name, tr));
        t.push_row(vec![
            Cell::text(label),
            failed.unwrap_or_else(|| Cell::compare(avg, paper.ablation_mate(&g.name), 1)),
        ]);
    }
    if let Some(g) = floors {
        for f in crate::registry::floor_names() {
            t.push_row(vec![
                Cell::text(format!("{f} (floor)")),
                Cell::maybe_number(mean_mate(g, f), 1),
            ]);
        }
    }
    t.with_note("Paper: Table 'Ablation and sensitivity analysis'. Same training budget for every variant (the profile's).")
}

/// The protocols part in long form (every group a column), for the CSV.
fn protocols_table(part: &PartResults) -> Table {
    let groups: Vec<&Group> = part.groups.iter().collect();
    let columns = groups
        .iter()
        .map(|g| format!("{} [{}]", g.name, g.test.join(", ")))
        .collect();
    protocols_of(part, "Mean PRMSE [m] under each protocol", &groups, columns)
}

/// The short column header of a protocols group: the platform prefix and the long
/// explanations (kept in the notes) removed.
fn short_protocol(name: &str) -> String {
    let s = name
        .trim_start_matches("robot: ")
        .trim_start_matches("AUV: ")
        .replace(" (test IMU as collocation points)", "")
        .replace(" (test GT in training)", "");
    s.replace("(same motion, other IMU)", "(other IMU)")
}

/// The protocols part as the report shows it: one table per platform, short column headers,
/// the test trajectories of each column in a note.
fn protocols_tables(part: &PartResults) -> Vec<Table> {
    let tables = [("robot", "Robot"), ("AUV", "AUV")]
        .iter()
        .filter_map(|(prefix, title)| {
            let groups: Vec<&Group> = part
                .groups
                .iter()
                .filter(|g| g.name.starts_with(prefix))
                .collect();
            if groups.is_empty() {
                return None;
            }
            let columns = groups.iter().map(|g| short_protocol(&g.name)).collect();
            let t = protocols_of(
                part,
                &format!("{title}: mean PRMSE [m] under each protocol and dataset variant"),
                &groups,
                columns,
            );
            let tests = groups
                .iter()
                .map(|g| format!("{}: {}", short_protocol(&g.name), g.test.join(", ")))
                .collect::<Vec<_>>()
                .join("; ");
            Some((t, format!("Test trajectories per column: {tests}.")))
        })
        .collect::<Vec<_>>();
    // the shared notes once, under the last table
    let n = tables.len();
    tables
        .into_iter()
        .enumerate()
        .map(|(i, (mut t, tests))| {
            if i + 1 < n {
                t.notes.clear();
            }
            t.notes.insert(0, tests);
            t
        })
        .collect()
}

fn protocols_of(part: &PartResults, title: &str, groups: &[&Group], columns: Vec<String>) -> Table {
    let mut methods: Vec<String> = Vec::new();
    for g in groups {
        for m in g.methods() {
            if !methods.contains(&m) {
                methods.push(m);
            }
        }
    }
    let mut header = vec!["Method".to_string()];
    header.extend(columns);
    let mut t = Table::new(title, header);
    for m in &methods {
        let label = if crate::registry::is_floor(m) {
            format!("{m} (floor)")
        } else {
            m.clone()
        };
        let mut row = vec![Cell::text(label)];
        for g in groups {
            let failed = g.test.iter().find_map(|tr| failed_cell(g, m, tr));
            row.push(match (mean_prmse(g, m), failed) {
                (_, Some(cell)) => cell,
                (Some(v), None) if below_floor(g, m) => Cell::text(format!("{v:.2}{BELOW_FLOOR}")),
                (v, None) => Cell::maybe_number(v, 2),
            });
        }
        t.push_row(row);
    }
    let mut row = vec![Cell::text(format!(
        "{} (RMS of 1-sigma; covariance analysis along the path)",
        names::INS_REFERENCE
    ))];
    for g in groups {
        let v: Vec<f64> = g
            .test
            .iter()
            .filter_map(|tr| part.reference_curves.get(tr))
            .map(|c| (c.iter().map(|p| p[1] * p[1]).sum::<f64>() / c.len().max(1) as f64).sqrt())
            .collect();
        row.push(Cell::maybe_number(mean(&v), 2));
    }
    t.push_row(row);
    t.with_note(format!("A cell marked{BELOW_FLOOR} does not beat the best floor of its column (stay-at-start, train-mean, motion-prior; see the main tables' notes); 'failed: ...' is a run in which the method could not work, with the reason in the notes."))
        .with_note("Paper protocol on the robot: test trajectories are the training motions recorded by other IMUs. Separate runs (rosbot-reruns): R2, R3, R5, R6 are other runs of the nominal circle and rectangle (speed and size within 3 %, another start time). Unseen path: other radius, speed, direction, start heading and timing.")
        .with_note("AUV: the missions fly through a water current drawn per run (0-0.3 m/s, any direction) at speeds through the water drawn around each mission's nominal speed. Template (auv-template): all 13 missions fly one survey pattern from one launch point with small variations (heading within 2 deg, 2-6 s launch timing, 0-0.05 m/s current), the structure under which a map from time to position can work.")
        .with_note("Transductive: PiDR trained with the test trajectories' IMU streams as extra collocation points (the paper's 'collocation points from all trajectories', read literally; no test GT). Aided: PiDR trained with the test trajectories and their GT, the upper bound of recall. Both show what the paper's numbers would need of the protocol; the floors are fitted on the training runs alone.")
        .with_note("A network mapping (t, f, w) to absolute position can carry position only through t: under the unseen-path protocol it has no information about where the vehicle is. EKF-NHC uses motion constraints (information the paper's methods do not use) and is the classical aided baseline.")
}

/// NEES and NIS of the filters of a group, with their 95 % intervals and verdicts.
fn consistency_table(title: &str, g: &Group) -> Option<Table> {
    let rows: Vec<&Evaluation> = g
        .evaluations
        .iter()
        .filter(|e| e.consistency.is_some())
        .collect();
    if rows.is_empty() {
        return None;
    }
    let mut t = Table::new(
        format!("{title}: filter consistency (NEES against the truth, NIS of the updates)"),
        vec![
            "Filter".into(),
            "Trajectory".into(),
            "Position NEES (3 dof)".into(),
            "NEES verdict".into(),
            "NIS".into(),
            "NIS verdict".into(),
        ],
    );
    let show = |s: &Option<super::methods::Statistic>| match s {
        Some(s) => (
            format!(
                "{:.2} ({} dof, 95 % interval {:.2} to {:.2}, n = {})",
                s.mean, s.dof, s.lo, s.hi, s.count
            ),
            s.verdict.clone(),
        ),
        None => ("-".into(), "-".into()),
    };
    for e in rows {
        let c = e.consistency.as_ref()?;
        let (nees, nees_v) = show(&c.nees_position);
        let (nis, nis_v) = show(&c.nis);
        t.push_row(vec![
            Cell::text(&e.method),
            Cell::text(&e.trajectory),
            Cell::text(nees),
            Cell::text(nees_v),
            Cell::text(nis),
            Cell::text(nis_v),
        ]);
    }
    Some(t
        .with_note("A consistent filter has a mean NEES equal to the error's dimension and a mean NIS equal to the measurement's. Over-confident by a factor k: the filter's covariance is k times too small (its errors are larger than it believes); under-confident: k times too large.")
        .with_note("The intervals treat the values of one run as independent; along a run they are correlated in time, so the true intervals are wider. Read the factor first. EKF-NHC's NIS is that of its non-holonomic updates (2 dof); PiDR-EKF's that of the network's pose fixes."))
}

/// The verdict: per platform and protocol, the best floor and every method that beats it, by
/// how much (mean PRMSE over the test trajectories).
fn verdict_table(results: &StudyResults) -> Table {
    let mut t = Table::new(
        "Verdict: mean PRMSE [m] against the best floor, per platform and protocol",
        vec![
            "Platform and protocol".into(),
            "Best floor".into(),
            "Methods that beat it (PRMSE, change against the floor)".into(),
            "Best method".into(),
        ],
    );
    for part in &results.parts {
        let groups: Vec<&Group> = match part.part.as_str() {
            "rosbot" | "auv" => part.groups.iter().take(1).collect(),
            "protocols" => part
                .groups
                .iter()
                .filter(|g| {
                    g.name == "robot: unseen path"
                        || g.name.contains("re-recorded")
                        || g.name == super::parts::RERUNS_GROUP
                        || g.name == super::parts::TEMPLATE_GROUP
                        || g.name == super::parts::VIB_ROBOT_GROUP
                        || g.name == super::parts::VIB_UNSEEN_GROUP
                        || g.name == super::parts::VIB_AUV_GROUP
                })
                .collect(),
            _ => Vec::new(),
        };
        for g in groups {
            let Some(cells) = verdict_cells(g) else {
                continue;
            };
            let label = if part.part == "protocols" {
                g.name.clone()
            } else {
                part.title.clone()
            };
            let mut row = vec![Cell::text(label)];
            row.extend(cells);
            t.push_row(row);
        }
    }
    t.with_note("Floors: stay-at-start (the first GT pose held), train-mean (the mean of the training runs' GT at the same time since start: all a map from time alone can know), motion-prior (gyro attitude times the training runs' mean speed). A method that does not beat the best floor has shown nothing the floor does not already know.")
        .with_note("Why the learned rows differ from the paper: PiDR and MoRPI-PINN map (t, f, w) to an absolute position. Where the test motion is the training motion (the robot's paper protocol, the AUV missions re-recorded) or every mission flies one survey pattern (auv-template), that map can recall where the vehicle was at time t; on paths it has not seen (the robot's unseen paths, the AUV's unseen missions) it has nothing but t, and it lands near the stay-at-start and train-mean floors. The simulated AUV missions fly through a water current drawn per run (0-0.3 m/s) at speeds through the water of 0.64-0.90 m/s, so a constant-speed dead reckoner (the motion-prior floor) drifts with the current instead of recovering the track from one speed; the template missions show the data structure the paper's AUV numbers need. Where a method fails (MoRPI without periodic peaks) it is not listed.")
}

/// A relative change in percent: whole percent, or one decimal below 1 % (so a small win does
/// not read "-0 %").
fn change_pct(x: f64) -> String {
    if x.abs() < 1.0 {
        format!("{x:+.1} %")
    } else {
        format!("{x:+.0} %")
    }
}

/// The verdict of one group: the best floor, the methods that beat it (with the change
/// against it) and the best method; `None` without a floor scored on every trajectory.
fn verdict_cells(g: &Group) -> Option<Vec<Cell>> {
    let (floor, fv) = best_floor(g)?;
    let mut scored: Vec<(String, f64)> = g
        .methods()
        .into_iter()
        .filter(|m| !crate::registry::is_floor(m))
        .filter_map(|m| mean_prmse(g, &m).map(|v| (m, v)))
        .collect();
    scored.sort_by(|a, b| a.1.total_cmp(&b.1));
    let beating: Vec<String> = scored
        .iter()
        .filter(|(_, v)| *v < fv)
        .map(|(m, v)| format!("{m} {v:.2} ({})", change_pct((v - fv) / fv * 100.0)))
        .collect();
    Some(vec![
        Cell::text(format!("{floor} {fv:.2}")),
        Cell::text(if beating.is_empty() {
            "none".to_string()
        } else {
            beating.join("; ")
        }),
        Cell::text(
            scored
                .first()
                .map_or_else(|| "-".into(), |(m, v)| format!("{m} {v:.2}")),
        ),
    ])
}

fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() {
                c.to_ascii_lowercase()
            } else {
                '-'
            }
        })
        .collect::<String>()
        .split('-')
        .filter(|p| !p.is_empty())
        .collect::<Vec<_>>()
        .join("-")
}

fn notes_paragraph(part: &PartResults, s: Section) -> Section {
    if part.notes.is_empty() {
        return s;
    }
    let mut text = String::from("Methods that could not run:\n\n");
    for n in &part.notes {
        text.push_str(&format!("- {n}\n"));
    }
    s.paragraph(text)
}

/// The training budget actually used, from the training records (never the profile's free
/// text): the range of epochs and of optimisation steps per training.
fn training_budget(results: &StudyResults) -> String {
    let runs: Vec<&super::results::TrainingRecord> =
        results.parts.iter().flat_map(|p| &p.trainings).collect();
    let range = |v: Vec<u64>| match (v.iter().min(), v.iter().max()) {
        (Some(a), Some(b)) if a == b => a.to_string(),
        (Some(a), Some(b)) => format!("{a} to {b}"),
        _ => "-".into(),
    };
    if runs.is_empty() {
        return "no training".into();
    }
    format!(
        "{} epochs and {} optimisation steps per training",
        range(runs.iter().map(|r| r.epochs as u64).collect()),
        range(runs.iter().map(|r| r.steps).collect())
    )
}

/// Builds the report of a study and writes it, with every table as Markdown and CSV under
/// `tables/`, into `out`.
///
/// # Errors
/// Rendering or I/O failures, naming the file.
pub fn write_report(results: &StudyResults, out: &Path) -> Result<()> {
    let paper = PaperTables::load()?;
    let budget = training_budget(results);
    let mut report = Report::new("pidr-bench: the PiDR study re-done on simulated data").with_intro(format!(
        "Profile `{}` ({budget}), Monte Carlo run {} of every dataset, training seed {}, pidr-bench {}. Every number below was regenerated from seeds in this run \
         (wall time {:.0} s); each table cell shows our value with the paper's printed value and the relative \
         difference beside it. The data are simulated stand-ins for the paper's recordings (see the README), so \
         agreement is not expected cell by cell: what matters is which methods work under which protocol.",
        results.profile, results.run.unwrap_or(results.seed), results.seed, results.crate_version, results.wall_s
    ));
    let tables_dir = out.join("tables");
    let mut tables: Vec<(String, Table)> = Vec::new();
    // the main tables: one Markdown file of per-metric tables, one long-form CSV
    let mut markdown: Vec<(String, String)> = Vec::new();
    let mut csv_only: Vec<(String, Table)> = Vec::new();
    let verdict = verdict_table(results);
    tables.push(("verdict".into(), verdict.clone()));
    report.push_section(Section::new("Verdict: which methods beat the floors").table(verdict));
    for part in &results.parts {
        let mut s = Section::new(&part.title);
        match part.part.as_str() {
            "rosbot" | "auv" => {
                let pt = if part.part == "rosbot" {
                    &paper.robot
                } else {
                    &paper.auv
                };
                if let Some(g) = part.groups.first() {
                    let long =
                        main_table(&format!("{}: ours beside the paper's", part.title), g, pt);
                    let per_metric = main_tables(&part.title, g, pt);
                    markdown.push((
                        part.part.clone(),
                        per_metric
                            .iter()
                            .map(Table::to_markdown)
                            .collect::<reports::Result<Vec<_>>>()?
                            .join("\n"),
                    ));
                    csv_only.push((part.part.clone(), long));
                    for t in per_metric {
                        s = s.table(t);
                    }
                    if let Some(c) = consistency_table(&part.title, g) {
                        tables.push((format!("{}-consistency", part.part), c.clone()));
                        s = s.table(c);
                    }
                    s = bars(part, g, pt, &part.part, s);
                    s = part_figures(s, part, g, &part.part);
                }
            }
            "crossval" => {
                let t = crossval_table(part, &paper);
                tables.push(("crossval".into(), t.clone()));
                s = s.table(t);
            }
            "ablation" => {
                let t = ablation_table(part, &paper);
                tables.push(("ablation".into(), t.clone()));
                s = s.table(t);
            }
            "protocols" => {
                let shown = protocols_tables(part);
                markdown.push((
                    "protocols".into(),
                    shown
                        .iter()
                        .map(Table::to_markdown)
                        .collect::<reports::Result<Vec<_>>>()?
                        .join("\n"),
                ));
                csv_only.push(("protocols".into(), protocols_table(part)));
                for t in shown {
                    s = s.table(t);
                }
                for (i, g) in part.groups.iter().enumerate() {
                    if (g.name == "robot: unseen path" || g.name == super::parts::TEMPLATE_GROUP)
                        && part.truth_tracks.keys().any(|k| g.test.contains(k))
                    {
                        s = part_figures(s, part, g, &format!("protocols-{i}"));
                    }
                }
            }
            _ => {}
        }
        let tt = training_table(part, &paper);
        if !part.trainings.is_empty() {
            tables.push((format!("{}-training", part.part), tt.clone()));
            s = s.table(tt);
        }
        s = losses(part, s);
        s = notes_paragraph(part, s);
        report.push_section(s);
    }
    std::fs::create_dir_all(&tables_dir)
        .with_context(|| format!("creating {}", tables_dir.display()))?;
    for (name, t) in &tables {
        t.write_markdown(tables_dir.join(format!("{name}.md")))?;
        t.write_csv(tables_dir.join(format!("{name}.csv")))?;
    }
    for (name, text) in &markdown {
        reports::write_atomic(tables_dir.join(format!("{name}.md")), text.as_bytes())?;
    }
    for (name, t) in &csv_only {
        t.write_csv(tables_dir.join(format!("{name}.csv")))?;
    }
    report
        .write(out)
        .with_context(|| format!("writing the report into {}", out.display()))?;
    Ok(())
}

/// A paper table with no values: the benchmark of a user's dataset has no paper to compare
/// with, so its cells show ours alone.
fn no_paper() -> MainTable {
    MainTable {
        label: String::new(),
        caption: String::new(),
        columns: vec!["Improvement [%] using PiDR-EKF".into()],
        prmse_m: Default::default(),
        mate_m: Default::default(),
        fde_m: Default::default(),
        tde_pct: Default::default(),
    }
}

/// The report of `pidr-bench benchmark` (part `benchmark`): a verdict (best floor, the methods
/// that beat it), one table per metric with the floors, filter consistency, the figures,
/// the training cost and loss curves, and the methods that could not run.
///
/// # Errors
/// No benchmark part in `results`, rendering or I/O failures.
pub fn write_benchmark_report(results: &StudyResults, out: &Path) -> Result<()> {
    let part = results
        .part("benchmark")
        .context("the results hold no benchmark part")?;
    let group = part.groups.first().context("the benchmark has no group")?;
    let paper = PaperTables::load()?;
    let budget = training_budget(results);
    let mut report = Report::new(format!("pidr-bench: {}", part.title)).with_intro(format!(
        "Dataset `{}`, split `{}`: trained or fitted on {}, scored on {}. Profile `{}` ({budget}), training seed {}, \
         pidr-bench {} (wall time {:.0} s). Every table carries the floors (stay-at-start, train-mean, motion-prior): \
         a method's number means something only beside them.",
        part.dataset,
        group.name,
        group.train.join(", "),
        group.test.join(", "),
        results.profile,
        results.seed,
        results.crate_version,
        results.wall_s
    ));
    let empty = no_paper();
    let mut verdict = Table::new(
        "Verdict: mean PRMSE [m] against the best floor",
        vec![
            "Best floor".into(),
            "Methods that beat it (PRMSE, change against the floor)".into(),
            "Best method".into(),
        ],
    );
    if let Some(cells) = verdict_cells(group) {
        verdict.push_row(cells);
    }
    let tables_dir = out.join("tables");
    std::fs::create_dir_all(&tables_dir)
        .with_context(|| format!("creating {}", tables_dir.display()))?;
    verdict.write_markdown(tables_dir.join("verdict.md"))?;
    verdict.write_csv(tables_dir.join("verdict.csv"))?;
    report.push_section(Section::new("Verdict").table(verdict));
    let mut s = Section::new(&part.title);
    let per_metric = main_tables(&part.title, group, &empty);
    reports::write_atomic(
        tables_dir.join("benchmark.md"),
        per_metric
            .iter()
            .map(Table::to_markdown)
            .collect::<reports::Result<Vec<_>>>()?
            .join("\n")
            .as_bytes(),
    )?;
    main_table(&part.title, group, &empty).write_csv(tables_dir.join("benchmark.csv"))?;
    for t in per_metric {
        s = s.table(t);
    }
    if let Some(c) = consistency_table(&part.title, group) {
        c.write_csv(tables_dir.join("benchmark-consistency.csv"))?;
        s = s.table(c);
    }
    s = part_figures(s, part, group, "benchmark");
    if !part.trainings.is_empty() {
        let tt = training_table(part, &paper);
        tt.write_csv(tables_dir.join("benchmark-training.csv"))?;
        s = s.table(tt);
    }
    s = losses(part, s);
    s = notes_paragraph(part, s);
    report.push_section(s);
    report
        .write(out)
        .with_context(|| format!("writing the report into {}", out.display()))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_small_change_keeps_a_decimal_and_a_large_one_does_not() {
        assert_eq!(super::change_pct(-0.29), "-0.3 %");
        assert_eq!(super::change_pct(-14.2), "-14 %");
        assert_eq!(super::change_pct(72.0), "+72 %");
    }
}
