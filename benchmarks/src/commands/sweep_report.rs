//! `pidr-bench report --results SWEEP_DIR`: a finished sweep as a report: per metric a table
//! of every grid point and method (mean, 95 % confidence half-width, replicates), the curves,
//! and the sweep's own files copied under `results/`, so the report can be re-rendered.

use crate::cli::ReportArgs;
use crate::experiments::sweep_render::sweep_charts;
use crate::output::{OutputDir, Reuse};
use crate::sweep;
use anyhow::{Context, Result};
use reports::{Cell, Report, Section, Table};
use std::path::{Path, PathBuf};

/// The folder holding a sweep's `sweep.json` under `dir` (the sweep's own output, or a sweep
/// report's `results/`), if any.
pub fn sweep_dir(dir: &Path) -> Option<PathBuf> {
    [dir.to_path_buf(), dir.join("results")]
        .into_iter()
        .find(|d| d.join(sweep::MANIFEST_FILE).is_file())
}

/// The grid point's label: `name=value` of every grid parameter.
fn point_label(row: &sweep::SummaryRow) -> String {
    row.params
        .iter()
        .map(|(k, v)| format!("{k}={}", v.canonical()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// One table per metric: grid points as rows, methods as columns.
fn summary_tables(summary: &[sweep::SummaryRow], methods: &[String]) -> Vec<Table> {
    let mut metrics: Vec<String> = Vec::new();
    for r in summary {
        if !metrics.contains(&r.metric) {
            metrics.push(r.metric.clone());
        }
    }
    let last = metrics.len().saturating_sub(1);
    metrics
        .iter()
        .enumerate()
        .map(|(i, metric)| {
            let mut columns = vec!["grid point".to_string()];
            columns.extend(methods.iter().cloned());
            let mut t = Table::new(
                format!("{metric}: mean ± 95 % confidence half-width over the seeds (n)"),
                columns,
            );
            let mut points: Vec<usize> = summary.iter().map(|r| r.point).collect();
            points.dedup();
            for p in points {
                let rows: Vec<&sweep::SummaryRow> = summary
                    .iter()
                    .filter(|r| r.point == p && &r.metric == metric)
                    .collect();
                let Some(first) = rows.first() else {
                    continue;
                };
                let mut cells = vec![Cell::text(point_label(first))];
                for m in methods {
                    let cell = rows.iter().find(|r| &r.method == m).map_or_else(
                        || "—".to_string(),
                        |r| match (r.stats.mean, r.stats.ci95_half_width) {
                            (Some(v), Some(h)) => format!("{v:.3} ± {h:.3} ({})", r.stats.n),
                            (Some(v), None) => format!("{v:.3} ({})", r.stats.n),
                            _ => format!("— ({} finite)", r.stats.n),
                        },
                    );
                    cells.push(Cell::text(cell));
                }
                t.push_row(cells);
            }
            if i == last {
                t.with_note("A method with failed trajectories keeps only `failed_trajectories` at that point (no mean over the survivors); the floors (stay-at-start, train-mean, motion-prior) are columns like any method.")
            } else {
                t
            }
        })
        .collect()
}

/// Every file of `dir` (recursively) as (path relative to `dir`, bytes).
fn files_of(dir: &Path, prefix: &str, out: &mut Vec<(String, Vec<u8>)>) -> Result<()> {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .with_context(|| format!("reading {}", dir.display()))?
        .collect::<std::io::Result<_>>()?;
    entries.sort_by_key(|e| e.file_name());
    for e in entries {
        let name = e.file_name().to_string_lossy().into_owned();
        let path = e.path();
        if path.is_dir() {
            files_of(&path, &format!("{prefix}{name}/"), out)?;
        } else if !name.starts_with('.') {
            out.push((
                format!("{prefix}{name}"),
                std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?,
            ));
        }
    }
    Ok(())
}

/// Renders the sweep in `dir` (see [`sweep_dir`]) into `args.out`.
///
/// # Errors
/// An unfinished or corrupt sweep (named), an output directory that is not ours, I/O.
pub fn report(args: &ReportArgs, dir: &Path) -> Result<()> {
    let results = sweep::load_results(dir)
        .with_context(|| format!("loading the sweep in {}", dir.display()))?;
    let out = OutputDir::claim(
        &args.out,
        "report",
        Reuse::Replace { force: args.force },
        &[&args.results],
    )?;
    let staging = out.staging()?.to_path_buf();
    // the sweep's manifest and runs travel with the report (re-renderable)
    let mut copies = vec![(
        sweep::MANIFEST_FILE.to_string(),
        std::fs::read(dir.join(sweep::MANIFEST_FILE))?,
    )];
    let runs = dir.join("runs");
    if runs.is_dir() {
        files_of(&runs, "runs/", &mut copies)?;
    }
    for (rel, bytes) in &copies {
        sim::io::atomic::write_file(&staging.join("results").join(rel), bytes)?;
    }
    results.write_csvs(&staging)?;
    let spec = results.spec();
    let summary = results.summary();
    let grid: Vec<String> = spec.grid().iter().map(|a| a.name.clone()).collect();
    let mut report = Report::new(format!("pidr-bench sweep: {}", spec.name())).with_intro(format!(
        "Base dataset `{}`, {} seed(s) per grid point (master seed {}, common random numbers: {}), {} runs; grid: {}. \
         Methods: {}. Each cell is the mean over the seeds of the test-set mean of a metric, with the half-width of its \
         95 % confidence interval (Student t) and the number of seeds. Rendered from the stored runs by `pidr-bench report`.",
        spec.base(),
        spec.seed_indices().len(),
        spec.master_seed(),
        spec.common_random_numbers(),
        results.runs().len(),
        spec.grid()
            .iter()
            .map(|a| format!(
                "{} = [{}]",
                a.name,
                a.values.iter().map(|v| v.canonical()).collect::<Vec<_>>().join(", ")
            ))
            .collect::<Vec<_>>()
            .join("; "),
        spec.methods().join(", ")
    ));
    let mut tables = Section::new("Summary");
    for t in summary_tables(&summary, spec.methods()) {
        tables = tables.table(t);
    }
    report.push_section(tables);
    let mut curves = Section::new("Curves");
    for (stem, chart) in sweep_charts(&summary, grid) {
        curves = curves.chart(
            chart,
            format!("figures/{stem}"),
            format!("{stem}: mean over the seeds with its 95 % confidence band (log axis; the band's lower end is cut at a thousandth of the mean)."),
        );
    }
    report.push_section(curves);
    report
        .write(&staging)
        .with_context(|| format!("writing the report into {}", args.out.display()))?;
    let mut details = serde_json::Map::new();
    details.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
    details.insert("results".into(), dir.display().to_string().into());
    details.insert("sweep".into(), spec.name().into());
    out.commit(details)?;
    eprintln!(
        "report written to {}",
        args.out.join("index.html").display()
    );
    Ok(())
}
