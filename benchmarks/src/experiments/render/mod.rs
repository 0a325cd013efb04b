//! Tables, figures and the report from stored [`StudyResults`]: used by `reproduce` after
//! computing and by `report` to re-render without recomputing.
//!
//! | module | what |
//! |---|---|
//! | `metric` | the per-metric tables of a group: runs as columns, or turned (runs as rows) with a summary per method when the runs do not fit the column |
//! | `failures` | failures grouped by method and reason, with the runs they hit |
//! | `runs` | run names grouped by what they share and written compactly |
//! | `figures` | trajectories, ATE curves, bars and loss curves |
//! | `tables` | the verdict, training, cross-validation, ablation, protocols and consistency tables |

mod failures;
mod figures;
mod metric;
mod runs;
mod tables;

use super::paper::{MainTable, PaperTables};
use super::results::{Group, StudyResults};
use crate::vocabulary::evaluation::Evaluation;
use anyhow::{Context, Result};
use reports::{Cell, Report, Section, Series, Table};
use std::path::Path;

use failures::notes_paragraph;
use figures::{bars, losses, part_figures};
pub use metric::{main_table, main_tables, shown_tables, summary_tables, Layout};
use tables::{
    ablation_table, consistency_table, crossval_table, monte_carlo_table, protocols_table,
    protocols_tables, training_table, verdict_cells, verdict_table,
};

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
                    let (per_metric, _) = shown_tables(&part.title, g, pt);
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
            "consistency" => {
                if let Some(mc) = &part.monte_carlo {
                    let mut protocols: Vec<&str> = Vec::new();
                    for r in &mc.rows {
                        if !protocols.contains(&r.protocol.as_str()) {
                            protocols.push(&r.protocol);
                        }
                    }
                    for (i, protocol) in protocols.iter().enumerate() {
                        if let Some(t) = monte_carlo_table(mc, protocol) {
                            tables.push((format!("consistency-{}", slug(protocol)), t.clone()));
                            s = s.table(t);
                        }
                        if let Some(c) = figures::monte_carlo_figure(mc, protocol) {
                            s = s.chart(
                                c,
                                format!("figures/consistency-{i}-{}", slug(protocol)),
                                format!("{protocol}: the average position NEES over the runs at each reference epoch (log scale) per filter, pooled over the protocol's trajectories where it has several, and its 95 % band (grey): a consistent filter's curve stays inside the band at about 95 % of the epochs."),
                            );
                        }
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
        runs::ranges(&group.train, &group.train),
        runs::ranges(&group.test, &group.test),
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
    let (per_metric, layout) = shown_tables(&part.title, group, &empty);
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
    if layout == Layout::Turned {
        // the summaries in one long-form CSV, a metric column first
        let summaries = summary_tables(&part.title, group, &empty);
        if let Some(first) = summaries.first() {
            let mut columns = vec!["Metric".to_string()];
            columns.extend(first.columns.iter().cloned());
            let mut long = Table::new(format!("{}: summary", part.title), columns);
            for (m, t) in crate::registry::METRICS.iter().zip(&summaries) {
                for r in &t.rows {
                    let mut row = vec![Cell::text(m.label())];
                    row.extend(r.iter().cloned());
                    long.push_row(row);
                }
            }
            long.write_csv(tables_dir.join("benchmark-summary.csv"))?;
        }
    }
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
