//! Merging shard directories into one complete sweep directory, claimed and committed through
//! `crate::output` like every command's output: the merged files are written into the claimed
//! directory's staging folder and moved into place by the commit, behind a manifest
//! (`manifest.json`, beside the sweep's own `sweep.json`) that lists them.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use super::error::{Error, Result};
use super::plan::Shard;
use super::results::{missing_runs, SweepResults};
use super::store::{self, Manifest, RUNS_DIR};
use crate::output::{OutputDir, Reuse};

/// What [`merge`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct MergeOutcome {
    /// Shard directories merged.
    pub shards: usize,
    /// Runs in the merged sweep.
    pub runs: usize,
    /// The merged results (also written as `results.csv` and `summary.csv`).
    pub results: SweepResults,
}

/// Combines the output directories of shards of one sweep into `out_dir`: the manifest, every
/// run file, `results.csv` and `summary.csv`, byte-identical to an unsharded run.
///
/// The shards may come from any split (and any mix of machines); what counts is that
/// together they hold every run of the sweep exactly once. `out_dir` must be missing or empty.
///
/// # Errors
/// - [`Error::InvalidOption`] when no shard directory is given;
/// - [`Error::NotASweepDir`] for a directory without a readable manifest;
/// - [`Error::SweepMismatch`] naming the directory whose sweep hash or engine differs;
/// - [`Error::CorruptFile`] for a run file that does not parse (resume that shard);
/// - [`Error::DuplicateRun`] naming a run held by two directories and both directories;
/// - [`Error::MissingRuns`] listing the missing runs and the shard expected to hold them;
/// - [`Error::OutDirNotEmpty`] / [`Error::Io`] for the output directory.
pub fn merge<P: AsRef<Path>>(shard_dirs: &[P], out_dir: &Path) -> Result<MergeOutcome> {
    let Some(first_dir) = shard_dirs.first().map(AsRef::as_ref) else {
        return Err(Error::InvalidOption {
            field: "shard directories".into(),
            value: "none".into(),
            allowed: "at least one shard output directory".into(),
        });
    };
    if !store::is_blank(out_dir)? {
        return Err(Error::OutDirNotEmpty {
            path: out_dir.to_path_buf(),
            hint: "merge writes a new directory; choose one that is missing or empty".into(),
        });
    }
    let reference = Manifest::read(first_dir)?;
    let mut this_engine = reference.clone();
    this_engine.engine_version = super::ENGINE_VERSION.to_owned();
    reference.check_same_sweep(&this_engine, first_dir)?;
    let mut manifests = vec![reference.clone()];
    for dir in &shard_dirs[1..] {
        let manifest = Manifest::read(dir.as_ref())?;
        manifest.check_same_sweep(&reference, dir.as_ref())?;
        manifests.push(manifest);
    }

    let spec = reference.spec(first_dir)?;
    let plan = spec.plan()?;
    let mut found: BTreeMap<usize, (PathBuf, store::FoundRun)> = BTreeMap::new();
    for dir in shard_dirs {
        let dir = dir.as_ref();
        let scan = store::scan_runs(dir, &reference.sweep_hash, &plan)?;
        if let Some((path, reason)) = scan.unreadable.into_iter().next() {
            return Err(Error::CorruptFile {
                path,
                reason: format!("{reason}; rerun this shard with --resume"),
            });
        }
        for (index, run) in scan.runs {
            if let Some((first, _)) = found.get(&index) {
                return Err(Error::DuplicateRun {
                    index,
                    key: run.record.point.key,
                    first: first.clone(),
                    second: dir.to_path_buf(),
                });
            }
            found.insert(index, (dir.to_path_buf(), run));
        }
    }
    let missing = missing_runs(
        &plan,
        |i| found.contains_key(&i),
        common_shard_count(&manifests),
    );
    if !missing.is_empty() {
        return Err(Error::MissingRuns {
            missing,
            total: plan.len(),
        });
    }

    // Everything goes into the claimed directory's staging folder, moved into place by the
    // commit, so an interrupted merge leaves no half-merged directory.
    let inputs: Vec<&Path> = shard_dirs.iter().map(AsRef::as_ref).collect();
    let out = OutputDir::claim(out_dir, "merge", Reuse::Replace { force: false }, &inputs)
        .map_err(|e| output_error(out_dir, &e))?;
    let staging = out
        .staging()
        .map_err(|e| output_error(out_dir, &e))?
        .to_path_buf();
    let mut merged = reference.clone();
    merged.shard = None;
    merged.write(&staging)?;
    store::create_dir(&staging.join(RUNS_DIR))?;
    // (no `failed/`: a merged sweep has no failed run; `--resume` creates it when needed)
    let mut runs = Vec::with_capacity(found.len());
    for (_, (_, run)) in found {
        let bytes = fs::read(&run.path).map_err(|e| Error::io(&run.path, e))?;
        store::atomic_write(&store::run_path(&staging, &run.record.point.key), &bytes)?;
        runs.push(run.record);
    }
    let results = SweepResults::new(spec, reference.sweep_hash.clone(), runs);
    results.write_csvs(&staging)?;
    let mut details = serde_json::Map::new();
    details.insert("sweep_hash".into(), reference.sweep_hash.into());
    details.insert("shards".into(), shard_dirs.len().into());
    out.commit(details).map_err(|e| output_error(out_dir, &e))?;
    Ok(MergeOutcome {
        shards: shard_dirs.len(),
        runs: plan.len(),
        results,
    })
}

/// A failure of `crate::output` (claiming or committing the merged directory) as the engine's
/// error, naming the directory.
fn output_error(out_dir: &Path, e: &anyhow::Error) -> Error {
    Error::Output {
        path: out_dir.to_path_buf(),
        reason: format!("{e:#}"),
    }
}

/// The shard count `N` if every manifest records a shard of the same `N`.
fn common_shard_count(manifests: &[Manifest]) -> Option<usize> {
    let counts: Option<Vec<usize>> = manifests
        .iter()
        .map(|m| m.shard.as_deref()?.parse::<Shard>().ok().map(|s| s.n()))
        .collect();
    let counts = counts?;
    let first = *counts.first()?;
    counts.iter().all(|&n| n == first).then_some(first)
}
