//! The sweep engine's error type.

use std::path::PathBuf;

/// Result alias of the sweep engine.
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// How many entries of a long list an error message spells out.
const LISTED: usize = 5;

/// One run whose `run_fn` returned an error or panicked.
#[derive(Debug, Clone, PartialEq)]
pub struct RunFailure {
    /// Index of the run in the full run list.
    pub index: usize,
    /// Stable key of the run (file name stem under `runs/`).
    pub key: String,
    /// The error chain or panic message.
    pub message: String,
}

/// One run of the plan that no shard directory holds.
#[derive(Debug, Clone, PartialEq)]
pub struct MissingRun {
    /// Index of the run in the full run list.
    pub index: usize,
    /// Stable key of the run.
    pub key: String,
    /// Grid parameters and seed index, as text (`window_s=1.5, seed_index=2`).
    pub description: String,
    /// The shard (`K/N`) that should have produced it, when the shard manifests agree on N.
    pub expected_shard: Option<String>,
}

/// Everything that can go wrong in the sweep engine.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// Reading, writing, renaming or listing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file or directory involved.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A sweep spec is not valid TOML or does not have the spec's shape (unknown field,
    /// wrong type, missing field); the TOML message names the field and the line.
    #[error("{origin}: {source}")]
    SpecParse {
        /// The spec file path (or a label for in-memory text).
        origin: String,
        /// The TOML/serde error.
        #[source]
        source: toml::de::Error,
    },
    /// A sweep spec parsed but a field holds a value that is not allowed.
    #[error("{origin}: field `{field}` = {value} is invalid; allowed: {allowed}")]
    InvalidSpec {
        /// The spec file path (or a label for in-memory text).
        origin: String,
        /// The field, with the list index where there is one (`grid.window_s[2]`).
        field: String,
        /// The offending value as written.
        value: String,
        /// What would have been accepted.
        allowed: String,
    },
    /// The caller-provided schema is unusable (programming error in the caller).
    #[error("sweep schema: parameter `{name}`: {problem}")]
    InvalidSchema {
        /// The schema parameter at fault.
        name: String,
        /// What is wrong with it.
        problem: String,
    },
    /// An engine option (`shard`, `threads`) holds a value that is not allowed.
    #[error("option `{field}` = {value} is invalid; allowed: {allowed}")]
    InvalidOption {
        /// The option name.
        field: String,
        /// The offending value as given.
        value: String,
        /// What would have been accepted.
        allowed: String,
    },
    /// A fresh sweep or a merge was asked to write into a directory that already holds files.
    #[error("output directory {} is not empty; {hint}", path.display())]
    OutDirNotEmpty {
        /// The output directory.
        path: PathBuf,
        /// What to do instead.
        hint: String,
    },
    /// The merged directory could not be claimed or committed (`crate::output`: a folder that
    /// another command wrote, a file it did not write, I/O).
    #[error("{}: {reason}", path.display())]
    Output {
        /// The output directory.
        path: PathBuf,
        /// What `crate::output` reported.
        reason: String,
    },
    /// A directory that should hold a sweep has no readable manifest.
    #[error("{} is not a sweep directory: {reason}", path.display())]
    NotASweepDir {
        /// The directory.
        path: PathBuf,
        /// Why (missing or unreadable `sweep.json`).
        reason: String,
    },
    /// A directory holds a different sweep (spec, context or engine version) than asked for.
    #[error("{}: {what} is {found}, but {expected} was expected; it holds a different sweep", path.display())]
    SweepMismatch {
        /// The directory whose manifest disagrees.
        path: PathBuf,
        /// What differs (`spec hash`, `engine version`, `shard`).
        what: String,
        /// The value expected (from the spec given, or the first shard).
        expected: String,
        /// The value recorded in the directory.
        found: String,
    },
    /// A file written by the engine does not parse or does not belong to the sweep.
    #[error("{}: {reason}", path.display())]
    CorruptFile {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        reason: String,
    },
    /// Some runs failed; finished runs are stored, `--resume` retries the rest.
    #[error(
        "{} of {total} runs failed{}; finished runs are kept, rerun with --resume to retry: {}",
        failures.len(),
        not_started_note(*not_started),
        list_failures(failures)
    )]
    RunsFailed {
        /// The runs that failed, in index order.
        failures: Vec<RunFailure>,
        /// Runs not started because `fail_fast` stopped the sweep.
        not_started: usize,
        /// Runs this invocation was asked to do.
        total: usize,
    },
    /// The shard directories given to merge do not cover every run.
    #[error("merge: {} of {total} runs are missing: {}", missing.len(), list_missing(missing))]
    MissingRuns {
        /// The missing runs, in index order.
        missing: Vec<MissingRun>,
        /// Runs in the full sweep.
        total: usize,
    },
    /// Two shard directories hold the same run.
    #[error(
        "merge: run {index} (key {key}) is present in both {} and {}",
        first.display(),
        second.display()
    )]
    DuplicateRun {
        /// Index of the run.
        index: usize,
        /// Stable key of the run.
        key: String,
        /// First directory holding it.
        first: PathBuf,
        /// Second directory holding it.
        second: PathBuf,
    },
    /// A run function asked a run point for a parameter it does not have, or of another kind.
    #[error("run parameter `{name}`: {problem}")]
    Param {
        /// The parameter name.
        name: String,
        /// What is wrong.
        problem: String,
    },
    /// Two runs of a plan got the same key (a 64-bit hash collision, practically never;
    /// change a grid value or the seed list, the key does not depend on `master_seed`).
    #[error("runs {first} and {second} share the key {key}")]
    KeyCollision {
        /// Index of the first run.
        first: usize,
        /// Index of the second run.
        second: usize,
        /// The shared key.
        key: String,
    },
    /// The worker thread pool could not be built.
    #[error("building a thread pool of {threads} threads: {message}")]
    ThreadPool {
        /// Requested thread count.
        threads: usize,
        /// Rayon's message.
        message: String,
    },
}

fn not_started_note(not_started: usize) -> String {
    if not_started == 0 {
        String::new()
    } else {
        format!(" and {not_started} were not started (fail_fast)")
    }
}

fn list_failures(failures: &[RunFailure]) -> String {
    let mut text: Vec<String> = failures
        .iter()
        .take(LISTED)
        .map(|f| format!("run {} (key {}): {}", f.index, f.key, f.message))
        .collect();
    if failures.len() > LISTED {
        text.push(format!("... and {} more", failures.len() - LISTED));
    }
    text.join("; ")
}

fn list_missing(missing: &[MissingRun]) -> String {
    let mut text: Vec<String> = missing
        .iter()
        .take(LISTED)
        .map(|m| {
            let shard = m
                .expected_shard
                .as_deref()
                .map(|s| format!(", expected from shard {s}"))
                .unwrap_or_default();
            format!("run {} (key {}, {}{shard})", m.index, m.key, m.description)
        })
        .collect();
    if missing.len() > LISTED {
        text.push(format!("... and {} more", missing.len() - LISTED));
    }
    text.join("; ")
}

impl Error {
    /// Wraps an I/O error with the path it concerns.
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        Self::Io {
            path: path.into(),
            source,
        }
    }
}
