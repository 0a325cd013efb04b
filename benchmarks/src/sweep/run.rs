//! Running a sweep: in parallel, resumable, sharded, with a progress bar.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;

use super::error::{Error, Result, RunFailure};
use super::plan::{RunPoint, Shard};
use super::record::{ResultRow, RunRecord};
use super::results::SweepResults;
use super::spec::SweepSpec;
use super::store::{self, Manifest, FAILED_DIR, RUNS_DIR};

/// How [`run_sweep`] runs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SweepOptions {
    /// Worker threads; `None` uses rayon's global pool (all cores).
    pub threads: Option<usize>,
    /// Continue the sweep stored in the output directory: skip every run whose result file
    /// exists and parses, delete stray temporary files and failure records, redo the rest.
    /// A missing or empty directory starts fresh.
    pub resume: bool,
    /// Run only this slice of the run list; see [`Shard`] for a SLURM job-array example.
    /// A shard writes `sweep.json` and `runs/` only; [`merge`](super::merge) writes the CSVs.
    pub shard: Option<Shard>,
    /// No progress bar (it is also hidden when stderr is not a terminal).
    pub quiet: bool,
    /// Start no new run after the first failure (runs in flight still finish).
    pub fail_fast: bool,
    /// Settings outside the spec that change results (for example the training profile);
    /// recorded in the manifest and part of the sweep hash, so a resume or merge with a
    /// different context is refused.
    pub context: String,
}

/// What [`run_sweep`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepOutcome {
    /// Runs in this invocation's slice (all runs when not sharded).
    pub planned: usize,
    /// Runs computed now.
    pub computed: usize,
    /// Runs skipped because a finished result was already stored (resume).
    pub skipped: usize,
    /// Stored result files that did not parse and were redone.
    pub redone_unreadable: usize,
    /// Stray temporary files deleted (resume).
    pub removed_temp_files: usize,
    /// All results, for a full sweep; `None` for a shard.
    pub results: Option<SweepResults>,
    /// Wall time of this invocation.
    pub elapsed: Duration,
}

enum Exec {
    Done(Box<RunRecord>),
    Failed(RunFailure),
    NotStarted,
}

/// Runs every run of `spec` (or of `options.shard`) through `run_fn`, in parallel, storing
/// each finished run atomically under `out_dir/runs/`, then (for a full sweep) writes
/// `results.csv` and `summary.csv`.
///
/// `run_fn` gets each [`RunPoint`] once and must derive all its randomness from
/// [`RunPoint::seed`]; the outputs are then byte-identical for any thread count, sharding
/// or interruption. A run whose `run_fn` returns an error or panics is recorded under
/// `out_dir/failed/` and reported; the other runs go on (unless `fail_fast`).
///
/// # Errors
/// - [`Error::OutDirNotEmpty`] when `out_dir` holds files and `resume` is off;
/// - [`Error::NotASweepDir`] / [`Error::SweepMismatch`] when resuming a directory without a
///   manifest, or one of another spec, context, engine version or shard;
/// - [`Error::InvalidOption`] for `threads = Some(0)`;
/// - [`Error::RunsFailed`] listing the failed runs (the finished ones stay stored);
/// - [`Error::Io`] / [`Error::CorruptFile`] for file trouble.
pub fn run_sweep<F>(
    spec: &SweepSpec,
    out_dir: &Path,
    options: &SweepOptions,
    run_fn: F,
) -> Result<SweepOutcome>
where
    F: Fn(&RunPoint) -> anyhow::Result<Vec<ResultRow>> + Send + Sync,
{
    let started = Instant::now();
    let pool = match options.threads {
        Some(0) => {
            return Err(Error::InvalidOption {
                field: "threads".into(),
                value: "0".into(),
                allowed: "at least 1 (or leave it out for all cores)".into(),
            })
        }
        Some(threads) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| Error::ThreadPool {
                    threads,
                    message: e.to_string(),
                })?,
        ),
        None => None,
    };
    let plan = spec.plan()?;
    let manifest = Manifest::new(spec, &options.context, options.shard.map(|s| s.to_string()));
    let prepared = prepare_dir(out_dir, options, &manifest, &plan)?;
    let mut records = prepared.records;

    let selected: Vec<&RunPoint> = plan
        .iter()
        .filter(|p| options.shard.is_none_or(|s| s.contains(p.index)))
        .collect();
    let planned = selected.len();
    let todo: Vec<&RunPoint> = selected
        .into_iter()
        .filter(|p| !records.contains_key(&p.index))
        .collect();
    let skipped = planned - todo.len();

    let progress = progress_bar(spec, options, todo.len());
    let stop = AtomicBool::new(false);
    let hash = manifest.sweep_hash.as_str();
    let execute = |point: &&RunPoint| -> Result<Exec> {
        if stop.load(Ordering::Relaxed) {
            return Ok(Exec::NotStarted);
        }
        let exec = execute_one(point, &run_fn, out_dir, hash);
        if matches!(exec, Ok(Exec::Failed(_)) | Err(_)) && options.fail_fast {
            stop.store(true, Ordering::Relaxed);
        }
        progress.inc(1);
        exec
    };
    let executed: Vec<Result<Exec>> = match &pool {
        Some(pool) => pool.install(|| todo.par_iter().map(execute).collect()),
        None => todo.par_iter().map(execute).collect(),
    };
    progress.finish_and_clear();

    let computed_before = records.len();
    let mut failures = Vec::new();
    let mut not_started = 0;
    for exec in executed {
        match exec? {
            Exec::Done(record) => {
                records.insert(record.point.index, *record);
            }
            Exec::Failed(failure) => failures.push(failure),
            Exec::NotStarted => not_started += 1,
        }
    }
    if !failures.is_empty() || not_started > 0 {
        return Err(Error::RunsFailed {
            failures,
            not_started,
            total: todo.len(),
        });
    }
    let computed = records.len() - computed_before;
    let results = if options.shard.is_none() {
        let runs: Vec<RunRecord> = records.into_values().collect();
        let results = SweepResults::new(spec.clone(), manifest.sweep_hash.clone(), runs);
        results.write_csvs(out_dir)?;
        Some(results)
    } else {
        None
    };
    Ok(SweepOutcome {
        planned,
        computed,
        skipped,
        redone_unreadable: prepared.redone_unreadable,
        removed_temp_files: prepared.removed_temp_files,
        results,
        elapsed: started.elapsed(),
    })
}

/// Calls `run_fn` once, catching panics, and stores the outcome.
fn execute_one<F>(point: &RunPoint, run_fn: &F, out_dir: &Path, hash: &str) -> Result<Exec>
where
    F: Fn(&RunPoint) -> anyhow::Result<Vec<ResultRow>> + Send + Sync,
{
    let started = Instant::now();
    let result = catch_unwind(AssertUnwindSafe(|| run_fn(point)));
    let elapsed_s = started.elapsed().as_secs_f64();
    let message = match result {
        Ok(Ok(rows)) => {
            let record = RunRecord {
                point: point.clone(),
                rows,
                elapsed_s,
            };
            store::write_run(out_dir, hash, &record)?;
            return Ok(Exec::Done(Box::new(record)));
        }
        Ok(Err(error)) => format!("{error:#}"),
        Err(payload) => {
            let text = payload
                .downcast_ref::<&str>()
                .map(|s| (*s).to_owned())
                .or_else(|| payload.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "(non-string panic payload)".to_owned());
            format!("panicked: {text}")
        }
    };
    store::write_failure(out_dir, hash, point, &message, elapsed_s)?;
    Ok(Exec::Failed(RunFailure {
        index: point.index,
        key: point.key.clone(),
        message,
    }))
}

struct Prepared {
    records: BTreeMap<usize, RunRecord>,
    redone_unreadable: usize,
    removed_temp_files: usize,
}

/// Creates a fresh sweep directory, or checks and cleans the one being resumed.
fn prepare_dir(
    out_dir: &Path,
    options: &SweepOptions,
    manifest: &Manifest,
    plan: &[RunPoint],
) -> Result<Prepared> {
    if store::is_blank(out_dir)? {
        store::create_dir(out_dir)?;
        let removed_temp_files = store::remove_temp_files(out_dir)?;
        // The manifest goes first: a directory with runs always says which sweep they are.
        manifest.write(out_dir)?;
        store::create_dir(&out_dir.join(RUNS_DIR))?;
        store::create_dir(&out_dir.join(FAILED_DIR))?;
        return Ok(Prepared {
            records: BTreeMap::new(),
            redone_unreadable: 0,
            removed_temp_files,
        });
    }
    if !options.resume && !out_dir.join(store::MANIFEST_FILE).is_file() {
        return Err(Error::OutDirNotEmpty {
            path: out_dir.to_path_buf(),
            hint: format!(
                "it holds no {} (not a sweep directory), so nothing in it is touched; choose a \
                 new or empty directory",
                store::MANIFEST_FILE
            ),
        });
    }
    if !options.resume {
        return Err(Error::OutDirNotEmpty {
            path: out_dir.to_path_buf(),
            hint: "pass --resume to continue the sweep stored there, or choose a new directory"
                .into(),
        });
    }
    let found = Manifest::read(out_dir)?;
    found.check_same_sweep(manifest, out_dir)?;
    if found.shard != manifest.shard {
        let show = |s: &Option<String>| s.clone().unwrap_or_else(|| "none (full sweep)".into());
        return Err(Error::SweepMismatch {
            path: out_dir.to_path_buf(),
            what: "shard".into(),
            expected: show(&manifest.shard),
            found: show(&found.shard),
        });
    }
    let removed_temp_files = store::remove_temp_files(out_dir)?;
    store::clear_failures(out_dir)?;
    store::create_dir(&out_dir.join(RUNS_DIR))?;
    store::create_dir(&out_dir.join(FAILED_DIR))?;
    let scan = store::scan_runs(out_dir, &manifest.sweep_hash, plan)?;
    Ok(Prepared {
        records: scan
            .runs
            .into_iter()
            .map(|(index, found)| (index, found.record))
            .collect(),
        redone_unreadable: scan.unreadable.len(),
        removed_temp_files,
    })
}

fn progress_bar(spec: &SweepSpec, options: &SweepOptions, len: usize) -> ProgressBar {
    if options.quiet || !std::io::stderr().is_terminal() {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len as u64);
    if let Ok(style) = ProgressStyle::with_template(
        "{prefix} [{elapsed_precise}] {wide_bar} {pos}/{len} runs ({per_sec}, ETA {eta})",
    ) {
        bar.set_style(style);
    }
    let prefix = match options.shard {
        Some(shard) => format!("{} shard {shard}", spec.name()),
        None => spec.name().to_owned(),
    };
    bar.set_prefix(prefix);
    bar
}
