//! The per-metric tables of a group: one table per metric, the floors among the methods, in
//! one of two layouts.
//!
//! - Runs as columns ([`Layout::Columns`]): methods as rows, one column per test run, the
//!   average and the improvement using PiDR-EKF; the paper's layout, kept while it fits the
//!   report's content column.
//! - Turned ([`Layout::Turned`]), when it does not: per metric a summary (per method the mean,
//!   median and worst over the runs it was scored on, with the counts of scored and failed
//!   runs), then the runs as rows (grouped by what their names share, `super::runs`) and the
//!   methods as columns.
//!
//! In both a failed run is a cell marked [`FAILED`]; each method and reason is listed once, with
//! the runs it hit, in the notes of the first table (`super::failures`).

use super::failures::{self, FAILED};
use super::{best_floor, failed_cell, improvement_cell, mean, method_label, runs, BELOW_FLOOR};
use crate::experiments::paper::MainTable;
use crate::experiments::results::Group;
use crate::registry::{paper_row, Metric, METRICS};
use crate::vocabulary::names;
use reports::{Cell, Table};

/// How the per-metric tables of a group are laid out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// Methods as rows, runs as columns.
    Columns,
    /// A summary per method, then runs as rows and methods as columns.
    Turned,
}

/// What a failed run shows in a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum FailedAs {
    /// `failed: <short reason>` (the long-form CSV, which has no notes).
    Reason,
    /// [`FAILED`] (the shown tables, whose notes list the reasons).
    Mark,
}

/// The paper-layout table of one part (robot or AUV) in long form, for the CSV: metric x
/// method rows, trajectories, average and "improvement using PiDR-EKF" columns, ours beside
/// the paper's; a failed run says why in its cell.
pub fn main_table(title: &str, group: &Group, paper: &MainTable) -> Table {
    metric_table(title, group, paper, &METRICS, true, FailedAs::Reason)
}

/// The same content as [`main_table`], one table per metric (methods as rows, the unit in the
/// title), runs as columns; the notes, the failures among them, are on the first.
pub fn main_tables(title: &str, group: &Group, paper: &MainTable) -> Vec<Table> {
    METRICS
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let t = metric_table(
                &format!("{title}: {}", m.label()),
                group,
                paper,
                std::slice::from_ref(m),
                false,
                FailedAs::Mark,
            );
            if i > 0 {
                Table {
                    notes: Vec::new(),
                    ..t
                }
            } else {
                let notes = failures::table_notes(group);
                notes.into_iter().fold(t, Table::with_note)
            }
        })
        .collect()
}

/// The per-metric tables as the report shows them, and their layout.
///
/// The turn is decided by the column, not by a count of runs: the runs stay columns while every
/// per-metric table fits the report's content column by `reports::Table::estimated_width_px`
/// (every value and row label on one line at the table font, measured with the embedded DejaVu
/// Sans), else all four turn, so that the metrics read alike. A two-decimal value column takes
/// about 50 px, so beside the longest row labels (`PiDR-window-EKF (≤ floor)`), the average and
/// the improvement 13 runs fit a table without paper values (the test
/// `the_turn_comes_where_the_value_columns_stop_fitting`); the paper's own tables (3 or 4 runs,
/// each cell with the paper's value under ours) keep their layout.
pub fn shown_tables(title: &str, group: &Group, paper: &MainTable) -> (Vec<Table>, Layout) {
    let wide = main_tables(title, group, paper);
    if wide.iter().all(Table::fits_column) {
        return (wide, Layout::Columns);
    }
    let mut tables = summary_tables(title, group, paper);
    tables.extend(METRICS.iter().enumerate().map(|(i, m)| {
        let t = turned_table(title, group, paper, m);
        if i == 0 {
            t
        } else {
            Table {
                notes: Vec::new(),
                ..t
            }
        }
    }));
    (tables, Layout::Turned)
}

/// Per metric, the summary of every method over the test runs: mean, median and worst (with
/// its run) over the runs it was scored on, the counts of scored and failed runs, and the
/// improvement using PiDR-EKF where it ran; the notes, the failures among them, on the first.
pub fn summary_tables(title: &str, group: &Group, paper: &MainTable) -> Vec<Table> {
    METRICS
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let t = summary_table(title, group, paper, m);
            if i > 0 {
                return Table { notes: Vec::new(), ..t };
            }
            let n = group.test.len();
            let t = t.with_note(format!("Each row: a method over the {n} test runs. Mean, median and worst (the largest error, with its run) are over the runs it was scored on ('Scored'), so they compare between methods scored on the same runs; 'Failed' counts the runs in which it could not work."));
            let with_improvement = has_improvement(group);
            let t = general_notes(group, paper, with_improvement, Layout::Turned)
                .into_iter()
                .fold(t, Table::with_note);
            failures::table_notes(group)
                .into_iter()
                .fold(t, Table::with_note)
        })
        .collect()
}

/// Whether the improvement using PiDR-EKF is shown: only where PiDR-EKF was scored on every
/// test run (a benchmark may leave it out, or it may fail), else the column holds nothing.
fn has_improvement(group: &Group) -> bool {
    average(group, names::PIDR_EKF, &METRICS[0]).is_some()
}

/// The values of `metric` of `method` on the runs it was scored on, with the run.
fn scored<'a>(group: &'a Group, method: &str, metric: &Metric) -> Vec<(&'a str, f64)> {
    group
        .test
        .iter()
        // a metric the stored results lack (written before it existed) reads NaN: not scored
        .filter_map(|tr| group.get(method, tr).map(|e| (tr.as_str(), (metric.of)(e))))
        .filter(|(_, v)| v.is_finite())
        .collect()
}

/// The mean of `metric` of `method` over every test run; `None` unless scored on all.
fn average(group: &Group, method: &str, metric: &Metric) -> Option<f64> {
    let v: Vec<f64> = scored(group, method, metric)
        .iter()
        .map(|(_, v)| *v)
        .collect();
    (v.len() == group.test.len()).then(|| mean(&v)).flatten()
}

/// The improvement cell of `method`: the relative change of its average against PiDR-EKF's
/// in % (a metric that is itself a percentage, TDE or drift, by percentage points), with the
/// paper's beside it.
fn improvement(group: &Group, paper: &MainTable, method: &str, metric: &Metric) -> Cell {
    let key = metric.id;
    // a metric in % (TDE, drift) changes by percentage points
    let percent = metric.unit == "%";
    let (avg, ekf) = (
        average(group, method, metric),
        average(group, names::PIDR_EKF, metric),
    );
    let imp = match (avg, ekf) {
        (Some(a), Some(k)) if method != names::PIDR_EKF && percent => Some(a - k),
        (Some(a), Some(k)) if method != names::PIDR_EKF && a > 0.0 => Some((a - k) / a * 100.0),
        _ => None,
    };
    if percent {
        // a difference of percentages is not comparable with the paper's ratio
        return Cell::text(imp.map_or_else(|| "—".to_string(), |v| format!("{v:+.1} pp")));
    }
    let column = paper.columns.last().cloned().unwrap_or_default();
    // the paper's improvement beside ours, without a relative difference (a ratio of two
    // percentages means nothing)
    improvement_cell(
        imp,
        paper_row(method).and_then(|r| paper.value(key, r, &column)),
    )
}

/// The cell of `method` on `trajectory`: a failure, or ours beside the paper's.
fn run_cell(
    group: &Group,
    paper: &MainTable,
    method: &str,
    trajectory: &str,
    metric: &Metric,
    failed: FailedAs,
) -> Cell {
    if group.failure(method, trajectory).is_some() {
        return match failed {
            FailedAs::Mark => Cell::text(FAILED),
            FailedAs::Reason => failed_cell(group, method, trajectory).unwrap_or(Cell::Missing),
        };
    }
    let ours = group
        .get(method, trajectory)
        .map(metric.of)
        .filter(|v| v.is_finite());
    let p = paper_row(method).and_then(|r| paper.value(metric.id, r, trajectory));
    Cell::compare(ours, p, metric.decimals)
}

fn metric_table(
    title: &str,
    group: &Group,
    paper: &MainTable,
    metrics: &[Metric],
    metric_column: bool,
    failed: FailedAs,
) -> Table {
    let mut columns = Vec::new();
    if metric_column {
        columns.push("Metric".to_string());
    }
    columns.push("Method".to_string());
    columns.extend(group.test.iter().cloned());
    columns.push("Average".into());
    let with_improvement = has_improvement(group);
    if with_improvement {
        columns.push(paper.columns.last().cloned().unwrap_or_default());
    }
    let mut t = Table::new(title, columns);
    for metric in metrics {
        for m in group.methods() {
            let mut row = Vec::new();
            if metric_column {
                row.push(Cell::text(metric.label()));
            }
            row.push(Cell::text(method_label(group, &m)));
            for tr in &group.test {
                row.push(run_cell(group, paper, &m, tr, metric, failed));
            }
            row.push(Cell::compare(
                average(group, &m, metric),
                paper_row(&m).and_then(|r| paper.value(metric.id, r, "Average")),
                metric.decimals,
            ));
            if with_improvement {
                row.push(improvement(group, paper, &m, metric));
            }
            t.push_row(row);
        }
    }
    general_notes(group, paper, with_improvement, Layout::Columns)
        .into_iter()
        .fold(t, Table::with_note)
}

/// The runs as rows (grouped by their shared prefix where they have one), the methods as
/// columns.
fn turned_table(title: &str, group: &Group, paper: &MainTable, metric: &Metric) -> Table {
    // a method scored on no run has nothing to show per run: the summary and the failures
    // say so
    let (methods, unscored): (Vec<String>, Vec<String>) = group
        .methods()
        .into_iter()
        .partition(|m| group.test.iter().any(|tr| group.get(m, tr).is_some()));
    let grouped = runs::groups(&group.test);
    let mut columns = Vec::new();
    if grouped.is_some() {
        columns.push("Group".to_string());
    }
    columns.push("Run".to_string());
    columns.extend(methods.iter().map(|m| method_label(group, m)));
    let mut t = Table::new(
        format!("{title}: {}, per test run", metric.label()),
        columns,
    );
    let blocks = grouped
        .clone()
        .unwrap_or_else(|| vec![(String::new(), group.test.clone())]);
    for (prefix, names) in &blocks {
        for (i, tr) in names.iter().enumerate() {
            let mut row = Vec::new();
            if grouped.is_some() {
                // the group named on its first row only, so that the rows read as blocks
                row.push(Cell::text(if i == 0 { prefix.as_str() } else { "" }));
            }
            row.push(Cell::text(tr));
            for m in &methods {
                row.push(run_cell(group, paper, m, tr, metric, FailedAs::Mark));
            }
            t.push_row(row);
        }
    }
    let grouping = if grouped.is_some() {
        " grouped by what their names share before the last '_', '-' or '.' ('Group')"
    } else {
        ""
    };
    let t = t.with_note(format!("One row per test run{grouping}, one column per method; a cell '{FAILED}' is a run in which the method could not work (the reasons are listed under the first summary table)."));
    if unscored.is_empty() {
        return t;
    }
    t.with_note(format!(
        "Scored on no run, so without a column: {} (see the summary).",
        unscored.join(", ")
    ))
}

/// The median of `v` (not empty).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

fn summary_table(title: &str, group: &Group, paper: &MainTable, metric: &Metric) -> Table {
    let with_improvement = has_improvement(group);
    let mut columns: Vec<String> = [
        "Method",
        "Mean",
        "Median",
        "Worst",
        "Worst run",
        "Scored",
        "Failed",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    if with_improvement {
        columns.push(paper.columns.last().cloned().unwrap_or_default());
    }
    let n = group.test.len();
    let mut t = Table::new(
        format!(
            "{title}: {} per method over the {n} test runs",
            metric.label()
        ),
        columns,
    );
    let dec = metric.decimals;
    for m in group.methods() {
        let values = scored(group, &m, metric);
        let mut v: Vec<f64> = values.iter().map(|(_, v)| *v).collect();
        let worst = values.iter().max_by(|a, b| a.1.total_cmp(&b.1));
        let failed = group
            .test
            .iter()
            .filter(|tr| group.failure(&m, tr).is_some())
            .count();
        let mut row = vec![
            Cell::text(method_label(group, &m)),
            Cell::maybe_number(mean(&v), dec),
            Cell::maybe_number((!v.is_empty()).then(|| median(&mut v)), dec),
            Cell::maybe_number(worst.map(|w| w.1), dec),
            worst.map_or(Cell::Missing, |w| Cell::text(w.0)),
            Cell::number(values.len() as f64, 0),
            Cell::number(failed as f64, 0),
        ];
        if with_improvement {
            row.push(improvement(group, paper, &m, metric));
        }
        t.push_row(row);
    }
    t
}

/// The notes of the first per-metric table: what a cell is, the floors, failures, the
/// improvement column and (with a paper) how our values compare with the paper's.
fn general_notes(
    group: &Group,
    paper: &MainTable,
    with_improvement: bool,
    layout: Layout,
) -> Vec<String> {
    let floor_note = match best_floor(group) {
        Some((f, v)) => format!(
            "Floors (trivial predictors, `baselines::floors`): stay-at-start holds the first GT pose; train-mean predicts the mean of the training runs' GT at the same time since start; motion-prior integrates the gyro attitude at the training runs' mean speed. The best floor here is {f} (mean PRMSE {v:.2} m); a {} marked{BELOW_FLOOR} does not beat it.",
            if layout == Layout::Columns { "row" } else { "method" }
        ),
        None => "Floors: none could be scored on every test trajectory.".to_string(),
    };
    let failed_note = format!("A cell '{FAILED}' is a run in which the method could not work (MoRPI without periodic peaks, say): each method and reason is listed once below, with the runs it hit, and the whole error in the notes at the end of the section. Averages and improvements are shown only for methods scored on every trajectory.");
    let improvement_note = if paper.label.is_empty() {
        "Improvement using PiDR-EKF: the relative change (average minus PiDR-EKF's, over the average) of PRMSE, MATE and FDE in %; for TDE, itself a percentage, the difference in percentage points (pp)."
    } else {
        "Improvement using PiDR-EKF: the relative change (row average minus PiDR-EKF's, over the row's) of PRMSE, MATE and FDE in %, with the paper's printed improvement beside it (no relative difference: a ratio of two percentages means nothing); for TDE, itself a percentage, the difference in percentage points (pp)."
    };
    let mut notes = Vec::new();
    if paper.label.is_empty() {
        // a user's dataset: no paper to compare with
        notes.push("Each value: ours, against the noise-free truth at every GT epoch where the dataset has a truth, else against its GT.".to_string());
        notes.push(floor_note);
        notes.push(failed_note);
        if with_improvement {
            notes.push(improvement_note.to_string());
        }
        return notes;
    }
    notes.push("Each cell: ours (paper value, relative difference). Ours: noise-free truth at every GT epoch; paper: its GT.".to_string());
    notes.push(floor_note);
    notes.push(failed_note);
    notes.push("TDE is PRMSE / D x 100 by the paper's own definition; the paper's TDE column does not always follow it (its robot table gives PiDR on R5 a PRMSE of 0.3 m with a TDE of 18 %), so large TDE differences partly reflect the paper's inconsistency.".to_string());
    notes.push(improvement_note.to_string());
    notes.push("MoRPI-A is compared with the paper's 'MoRPI' row (the accelerometer variant of the original MoRPI); MoRPI-G, EKF-NHC have no paper row. MoRPI-PINN is our re-derivation (its internals are not public).".to_string());
    notes
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiments::results::Failure;
    use crate::vocabulary::evaluation::Evaluation;

    fn eval(method: &str, run: &str, v: f64) -> Evaluation {
        Evaluation {
            method: method.into(),
            trajectory: run.into(),
            prmse_m: v,
            mate_m: v,
            fde_m: v,
            tde_pct: 10.0 * v,
            drift_pct: Some(10.0 * v),
            rte_m: Some(v),
            rte_window_s: Some(60.0),
            path_length_m: 10.0,
            epochs: 10,
            ate: Vec::new(),
            track: Vec::new(),
            consistency: None,
        }
    }

    /// Every built-in method scored on every run of `runs` (MoRPI-A failed on all), as a
    /// robot benchmark holds them.
    fn group(runs: &[String]) -> Group {
        let mut g = Group::new("primary", vec!["t_1".into()], runs.to_vec());
        let methods = [
            names::STAY_AT_START,
            names::TRAIN_MEAN,
            names::MOTION_PRIOR,
            names::INS_2D,
            names::MORPI_G,
            names::EKF_NHC,
            names::MORPI_PINN,
            names::PIDR,
            names::PIDR_EKF,
            names::WINDOW_EKF,
        ];
        for (i, r) in runs.iter().enumerate() {
            for (k, m) in methods.iter().enumerate() {
                g.evaluations
                    .push(eval(m, r, 10.0 + 7.3 * k as f64 + 0.37 * i as f64));
            }
            g.failures.push(Failure {
                method: names::MORPI_A.into(),
                trajectory: r.clone(),
                reason: format!("MoRPI-A on {r}: no periodic peaks in f_y: sigma {i}"),
                cause: format!("no periodic peaks in f_y: sigma {i}"),
            });
        }
        g
    }

    fn runs(missions: &str, imus: usize) -> Vec<String> {
        missions
            .chars()
            .flat_map(|m| (1..=imus).map(move |i| format!("{m}_{i}")))
            .collect()
    }

    fn no_paper() -> MainTable {
        super::super::no_paper()
    }

    #[test]
    fn twenty_runs_turn_into_rows_grouped_by_mission_and_every_table_fits() {
        let g = group(&runs("ghij", 5));
        let (tables, layout) = shown_tables("Benchmark of m", &g, &no_paper());
        assert_eq!(layout, Layout::Turned);
        // a summary and a per-run table per metric
        assert_eq!(tables.len(), 2 * METRICS.len());
        for t in &tables {
            assert!(
                t.fits_column(),
                "{}: {:.0} px",
                t.title,
                t.estimated_width_px()
            );
        }
        let summary = &tables[0];
        assert_eq!(summary.rows.len(), 11);
        assert_eq!(
            summary.columns[..7],
            [
                "Method",
                "Mean",
                "Median",
                "Worst",
                "Worst run",
                "Scored",
                "Failed"
            ]
        );
        let morpi = summary
            .rows
            .iter()
            .find(|r| r[0] == Cell::text(names::MORPI_A))
            .unwrap();
        assert_eq!(
            (&morpi[5], &morpi[6]),
            (&Cell::number(0.0, 0), &Cell::number(20.0, 0))
        );
        // the reason once, with its runs, and no cell that repeats it
        let notes: Vec<&String> = summary
            .notes
            .iter()
            .filter(|n| n.starts_with("Failed:"))
            .collect();
        assert_eq!(
            notes,
            ["Failed: MoRPI-A on all 20 runs: no periodic peaks in f_y."]
        );
        let turned = &tables[METRICS.len()];
        assert_eq!(turned.columns[..2], ["Group", "Run"]);
        assert_eq!(turned.rows.len(), 20);
        assert_eq!(turned.rows[0][..2], [Cell::text("g"), Cell::text("g_1")]);
        assert_eq!(turned.rows[1][..2], [Cell::text(""), Cell::text("g_2")]);
        assert_eq!(turned.rows[5][..2], [Cell::text("h"), Cell::text("h_1")]);
        for t in &tables {
            for r in &t.rows {
                assert!(
                    r.iter().all(|c| !c.display().contains("no periodic")),
                    "{r:?}"
                );
            }
        }
    }

    #[test]
    fn a_median_and_the_worst_run_are_those_of_the_scored_runs() {
        let mut g = group(&runs("ab", 2));
        // 2D INS: 31.90, 32.27, 32.64, 33.01 on a_1, a_2, b_1, b_2; drop b_2
        g.evaluations
            .retain(|e| !(e.method == names::INS_2D && e.trajectory == "b_2"));
        let t = summary_table("x", &g, &no_paper(), &METRICS[0]);
        let row = t
            .rows
            .iter()
            .find(|r| r[0].display() == names::INS_2D)
            .unwrap();
        let shown: Vec<String> = row.iter().map(Cell::display).collect();
        assert_eq!(shown[1..6], ["32.27", "32.27", "32.64", "b_1", "3"]);
    }

    #[test]
    fn a_few_runs_stay_columns_and_the_failed_cells_carry_a_mark() {
        let g = group(&runs("ab", 2));
        let (tables, layout) = shown_tables("Benchmark of m", &g, &no_paper());
        assert_eq!(layout, Layout::Columns);
        assert_eq!(tables.len(), METRICS.len());
        let row = tables[0]
            .rows
            .iter()
            .find(|r| r[0] == Cell::text(names::MORPI_A))
            .unwrap();
        assert!(
            row[1..5].iter().all(|c| *c == Cell::text(FAILED)),
            "{row:?}"
        );
        assert!(tables[0]
            .notes
            .contains(&"Failed: MoRPI-A on all 4 runs: no periodic peaks in f_y.".to_string()));
        assert!(tables[1].notes.is_empty());
        // the long-form CSV says why in the cell
        let long = main_table("m", &g, &no_paper());
        assert!(long
            .rows
            .iter()
            .any(|r| r[2].display() == "failed: no periodic peaks in f_y"));
    }

    #[test]
    fn the_turn_comes_where_the_value_columns_stop_fitting() {
        let fits = |n: usize| {
            let names: Vec<String> = (1..=n).map(|i| format!("r_{i}")).collect();
            main_tables("m", &group(&names), &no_paper())
                .iter()
                .all(Table::fits_column)
        };
        let last = (1..40).take_while(|&n| fits(n)).last().unwrap();
        eprintln!("{last} runs fit the column as columns");
        // the numbers in the doc of shown_tables
        assert!((11..=15).contains(&last), "{last} runs fit");
    }
}
