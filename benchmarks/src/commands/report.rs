//! `pidr-bench report`: re-renders a report from stored results without recomputing: a
//! study's or benchmark's `results/study.json` (copied into the new report, so that it can
//! itself be re-rendered), or a finished sweep (`super::sweep_report`).

use crate::cli::ReportArgs;
use crate::experiments::render;
use crate::experiments::results::{StudyResults, RESULTS_VERSION};
use crate::output::{OutputDir, Reuse};
use anyhow::{Context, Result};

/// Runs `report`: re-renders from `results/study.json` without recomputing.
///
/// # Errors
/// A missing or malformed results file (named), or a rendering failure.
pub fn run(args: ReportArgs) -> Result<()> {
    let reuse = Reuse::Replace { force: args.force };
    crate::output::check_dir(&args.out, "report", reuse, &[&args.results])?;
    if let Some(dir) = super::sweep_report::sweep_dir(&args.results) {
        return super::sweep_report::report(&args, &dir);
    }
    let candidates = [
        args.results.join("results").join("study.json"),
        args.results.join("study.json"),
    ];
    let path = candidates.iter().find(|p| p.is_file()).with_context(|| {
        format!(
            "no study.json under {} (expected {} or {})",
            args.results.display(),
            candidates[0].display(),
            candidates[1].display()
        )
    })?;
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let results: StudyResults = serde_json::from_str(&text)
        .with_context(|| format!("{}: not a study results file", path.display()))?;
    anyhow::ensure!(
        results.version == RESULTS_VERSION,
        "{}: results format version {} (this pidr-bench reads {RESULTS_VERSION})",
        path.display(),
        results.version
    );
    let out = OutputDir::claim(
        &args.out,
        "report",
        Reuse::Replace { force: args.force },
        &[path],
    )?;
    let staging = out.staging()?.to_path_buf();
    // the results travel with the report, so that it can itself be re-rendered
    sim::io::atomic::write_file(&staging.join("results").join("study.json"), text.as_bytes())?;
    if results.part("benchmark").is_some() {
        render::write_benchmark_report(&results, &staging)?;
    } else {
        render::write_report(&results, &staging)?;
    }
    let mut details = serde_json::Map::new();
    details.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
    details.insert("results".into(), path.display().to_string().into());
    details.insert("profile".into(), results.profile.clone().into());
    details.insert("seed".into(), results.seed.into());
    out.commit(details)?;
    eprintln!(
        "report written to {}",
        args.out.join("index.html").display()
    );
    Ok(())
}
