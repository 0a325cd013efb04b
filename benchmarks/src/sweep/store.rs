//! The files of a sweep directory and how they are written and read back.
//!
//! ```text
//! out_dir/
//!   sweep.json          manifest: engine version, sweep hash, shard, canonical spec
//!   runs/<key>.json     one per finished run: the run point and its rows
//!   failed/<key>.json   one per run that failed in the latest invocation (cleared on resume)
//!   results.csv         all rows, in run-index order          (full sweeps only)
//!   summary.csv         per grid point x method x metric stats (full sweeps only)
//! ```
//!
//! Every file is written by the shared atomic writer ([`sim::io::atomic`]) to a hidden
//! temporary file in the same directory (`.<name>.tmp-<pid>-<n>`), flushed to disk, renamed over its final name, and the directory is
//! flushed, so a process killed at any moment leaves either the complete file or none (plus
//! possibly a temporary file, which a resume deletes). Floats are stored as exact text
//! ([`format_f64`]).

use std::collections::{BTreeMap, HashMap};
use std::fs;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use super::error::{Error, Result};
use super::plan::RunPoint;
use super::record::{ResultRow, RunRecord};
use super::spec::{GridAxis, SweepSpec};
use super::value::{format_f64, ParamValue};
use super::ENGINE_VERSION;

/// File name of the manifest.
pub const MANIFEST_FILE: &str = "sweep.json";
/// Folder of the finished-run files.
pub const RUNS_DIR: &str = "runs";
/// Folder of the failed-run files.
pub const FAILED_DIR: &str = "failed";
/// File name of the per-row results.
pub const RESULTS_FILE: &str = "results.csv";
/// File name of the summary statistics.
pub const SUMMARY_FILE: &str = "summary.csv";
/// The suffix of the temporary files of sweeps written before the shared atomic writer.
const TEMP_SUFFIX: &str = ".tmp";

/// Writes `bytes` to `path` atomically (temporary file, fsync, rename, directory fsync:
/// [`sim::io::atomic::write_file`]).
///
/// # Errors
/// [`Error::Io`] naming the file that could not be written or renamed.
pub fn atomic_write(path: &Path, bytes: &[u8]) -> Result<()> {
    sim::io::atomic::write_file(path, bytes).map_err(|e| from_sim(e, path))
}

/// The sweep error of a failure of the shared writer (an I/O error naming its file).
fn from_sim(e: sim::Error, path: &Path) -> Error {
    match e {
        sim::Error::Io { path, source } => Error::Io { path, source },
        other => Error::io(path, std::io::Error::other(other.to_string())),
    }
}

/// Whether `dir` holds no sweep data: it is missing, empty, or holds nothing but temporary
/// files and empty `runs/` and `failed/` folders (a fresh start killed before its manifest
/// was in place).
pub(crate) fn is_blank(dir: &Path) -> Result<bool> {
    for (name, path) in list(dir)? {
        let blank = if name == RUNS_DIR || name == FAILED_DIR {
            path.is_dir() && list(&path)?.iter().all(|(n, _)| is_temp_name(n))
        } else {
            is_temp_name(&name)
        };
        if !blank {
            return Ok(false);
        }
    }
    Ok(true)
}

/// A temporary file of the atomic writer, or of the sweeps written before it was shared
/// (`.<name>.<pid>.tmp`), which a resume also removes.
fn is_temp_name(name: &str) -> bool {
    sim::io::atomic::is_temp_name(name) || (name.starts_with('.') && name.ends_with(TEMP_SUFFIX))
}

pub(crate) fn create_dir(dir: &Path) -> Result<()> {
    fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))
}

/// The entries of `dir` (sorted by name; none if it does not exist).
fn list(dir: &Path) -> Result<Vec<(String, PathBuf)>> {
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(Error::io(dir, e)),
    };
    let mut names = Vec::new();
    for entry in entries {
        let entry = entry.map_err(|e| Error::io(dir, e))?;
        names.push((
            entry.file_name().to_string_lossy().into_owned(),
            entry.path(),
        ));
    }
    names.sort();
    Ok(names)
}

/// Deletes leftover temporary files of interrupted writes; returns how many.
pub(crate) fn remove_temp_files(out_dir: &Path) -> Result<usize> {
    let mut removed = 0;
    for dir in [
        out_dir.to_path_buf(),
        out_dir.join(RUNS_DIR),
        out_dir.join(FAILED_DIR),
    ] {
        for (name, path) in list(&dir)? {
            if is_temp_name(&name) && path.is_file() {
                fs::remove_file(&path).map_err(|e| Error::io(&path, e))?;
                removed += 1;
            }
        }
    }
    Ok(removed)
}

/// Deletes the failure records of an earlier invocation (their runs will be retried).
pub(crate) fn clear_failures(out_dir: &Path) -> Result<()> {
    for (name, path) in list(&out_dir.join(FAILED_DIR))? {
        if name.ends_with(".json") {
            fs::remove_file(&path).map_err(|e| Error::io(&path, e))?;
        }
    }
    Ok(())
}

// ----------------------------------------------------------------------------------------
// Manifest and canonical spec

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct AxisRecord {
    name: String,
    kind: String,
    values: Vec<String>,
}

/// The canonical form of a validated spec: exact, order-preserving, schema-free.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct SpecRecord {
    name: String,
    base: String,
    methods: Vec<String>,
    seeds: Vec<u64>,
    master_seed: u64,
    // left out when false, so the records (and hashes) of sweeps without it are unchanged
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    common_random_numbers: bool,
    grid: Vec<AxisRecord>,
}

impl SpecRecord {
    pub(crate) fn of(spec: &SweepSpec) -> Self {
        Self {
            name: spec.name.clone(),
            base: spec.base.clone(),
            methods: spec.methods.clone(),
            seeds: spec.seeds.clone(),
            master_seed: spec.master_seed,
            common_random_numbers: spec.common_random_numbers,
            grid: spec
                .grid
                .iter()
                .map(|axis| AxisRecord {
                    name: axis.name.clone(),
                    kind: axis
                        .values
                        .first()
                        .map_or("float", ParamValue::kind_tag)
                        .to_owned(),
                    values: axis.values.iter().map(ParamValue::canonical).collect(),
                })
                .collect(),
        }
    }

    fn to_spec(&self) -> Option<SweepSpec> {
        let grid = self
            .grid
            .iter()
            .map(|axis| {
                let values = axis
                    .values
                    .iter()
                    .map(|text| ParamValue::decode(&axis.kind, text))
                    .collect::<Option<Vec<_>>>()?;
                (!values.is_empty()).then(|| GridAxis {
                    name: axis.name.clone(),
                    values,
                })
            })
            .collect::<Option<Vec<_>>>()?;
        let sorted = grid.windows(2).all(|w| w[0].name < w[1].name);
        (sorted && !self.seeds.is_empty() && !self.methods.is_empty()).then(|| SweepSpec {
            name: self.name.clone(),
            base: self.base.clone(),
            methods: self.methods.clone(),
            seeds: self.seeds.clone(),
            master_seed: self.master_seed,
            common_random_numbers: self.common_random_numbers,
            grid,
        })
    }
}

/// The sweep hash: SHA-256 (hex) of the canonical spec and the caller's context string.
/// Two directories with the same hash hold runs of the same sweep.
pub fn sweep_hash(spec: &SweepSpec, context: &str) -> String {
    hash_record(&SpecRecord::of(spec), context)
}

fn hash_record(record: &SpecRecord, context: &str) -> String {
    #[derive(Serialize)]
    struct HashInput<'a> {
        spec: &'a SpecRecord,
        context: &'a str,
    }
    // Serialising plain strings and integers to JSON cannot fail.
    let bytes = serde_json::to_vec(&HashInput {
        spec: record,
        context,
    })
    .unwrap_or_default();
    hex(&Sha256::digest(&bytes))
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

/// The contents of `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct Manifest {
    pub engine_version: String,
    pub sweep_hash: String,
    /// `K/N`, or `None` for a full sweep (or a merge).
    pub shard: Option<String>,
    pub runs_total: usize,
    pub context: String,
    spec: SpecRecord,
}

impl Manifest {
    pub(crate) fn new(spec: &SweepSpec, context: &str, shard: Option<String>) -> Self {
        let record = SpecRecord::of(spec);
        Self {
            engine_version: ENGINE_VERSION.to_owned(),
            sweep_hash: hash_record(&record, context),
            shard,
            runs_total: spec.n_runs(),
            context: context.to_owned(),
            spec: record,
        }
    }

    /// Reads `dir/sweep.json` and checks it is self-consistent.
    pub(crate) fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(MANIFEST_FILE);
        let not_sweep = |reason: String| Error::NotASweepDir {
            path: dir.to_path_buf(),
            reason,
        };
        let bytes = fs::read(&path)
            .map_err(|e| not_sweep(format!("cannot read {}: {e}", path.display())))?;
        let manifest: Self = serde_json::from_slice(&bytes)
            .map_err(|e| not_sweep(format!("{} does not parse: {e}", path.display())))?;
        if manifest.engine_version == ENGINE_VERSION
            && hash_record(&manifest.spec, &manifest.context) != manifest.sweep_hash
        {
            return Err(Error::CorruptFile {
                path,
                reason: "the recorded sweep hash does not match the recorded spec".into(),
            });
        }
        Ok(manifest)
    }

    pub(crate) fn write(&self, dir: &Path) -> Result<()> {
        let bytes = to_json(self, &dir.join(MANIFEST_FILE))?;
        atomic_write(&dir.join(MANIFEST_FILE), &bytes)
    }

    /// The spec this manifest records.
    pub(crate) fn spec(&self, dir: &Path) -> Result<SweepSpec> {
        self.spec.to_spec().ok_or_else(|| Error::CorruptFile {
            path: dir.join(MANIFEST_FILE),
            reason: "the recorded spec is malformed".into(),
        })
    }

    /// Errors unless `self` (read from `dir`) records the same engine and sweep as `expected`.
    pub(crate) fn check_same_sweep(&self, expected: &Self, dir: &Path) -> Result<()> {
        let mismatch = |what: &str, expected: &str, found: &str| Error::SweepMismatch {
            path: dir.to_path_buf(),
            what: what.into(),
            expected: expected.into(),
            found: found.into(),
        };
        if self.engine_version != expected.engine_version {
            return Err(mismatch(
                "engine version",
                &expected.engine_version,
                &self.engine_version,
            ));
        }
        if self.sweep_hash != expected.sweep_hash {
            return Err(mismatch(
                "sweep hash (spec and context)",
                &expected.sweep_hash,
                &self.sweep_hash,
            ));
        }
        Ok(())
    }
}

fn to_json<T: Serialize>(value: &T, path: &Path) -> Result<Vec<u8>> {
    let mut bytes =
        serde_json::to_vec_pretty(value).map_err(|e| Error::io(path, std::io::Error::other(e)))?;
    bytes.push(b'\n');
    Ok(bytes)
}

// ----------------------------------------------------------------------------------------
// Run and failure files

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RowFile {
    method: String,
    metric: String,
    /// Exact text of the value ([`format_f64`]).
    value: String,
}

#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RunFile {
    engine_version: String,
    sweep_hash: String,
    index: usize,
    key: String,
    point: usize,
    seed_index: u64,
    seed: u64,
    /// For people; the engine takes the params from the plan.
    params: serde_json::Value,
    rows: Vec<RowFile>,
    elapsed_s: f64,
}

#[derive(Debug, Serialize)]
struct FailureFile<'a> {
    engine_version: &'a str,
    sweep_hash: &'a str,
    index: usize,
    key: &'a str,
    seed_index: u64,
    seed: u64,
    params: &'a BTreeMap<String, ParamValue>,
    message: &'a str,
    elapsed_s: f64,
}

/// Path of a run's result file.
pub(crate) fn run_path(out_dir: &Path, key: &str) -> PathBuf {
    out_dir.join(RUNS_DIR).join(format!("{key}.json"))
}

/// Writes a finished run atomically.
pub(crate) fn write_run(out_dir: &Path, sweep_hash: &str, record: &RunRecord) -> Result<()> {
    let point = &record.point;
    let path = run_path(out_dir, &point.key);
    let file = RunFile {
        engine_version: ENGINE_VERSION.to_owned(),
        sweep_hash: sweep_hash.to_owned(),
        index: point.index,
        key: point.key.clone(),
        point: point.point,
        seed_index: point.seed_index,
        seed: point.seed,
        params: serde_json::to_value(&point.params)
            .map_err(|e| Error::io(&path, std::io::Error::other(e)))?,
        rows: record
            .rows
            .iter()
            .map(|row| RowFile {
                method: row.method.clone(),
                metric: row.metric.clone(),
                value: format_f64(row.value),
            })
            .collect(),
        elapsed_s: record.elapsed_s,
    };
    atomic_write(&path, &to_json(&file, &path)?)
}

/// Writes the failure record of a run atomically.
pub(crate) fn write_failure(
    out_dir: &Path,
    sweep_hash: &str,
    point: &RunPoint,
    message: &str,
    elapsed_s: f64,
) -> Result<()> {
    let path = out_dir.join(FAILED_DIR).join(format!("{}.json", point.key));
    let file = FailureFile {
        engine_version: ENGINE_VERSION,
        sweep_hash,
        index: point.index,
        key: &point.key,
        seed_index: point.seed_index,
        seed: point.seed,
        params: &point.params,
        message,
        elapsed_s,
    };
    atomic_write(&path, &to_json(&file, &path)?)
}

/// A run file found in a sweep directory.
#[derive(Debug)]
pub(crate) struct FoundRun {
    pub record: RunRecord,
    pub path: PathBuf,
}

/// The run files of a sweep directory.
#[derive(Debug, Default)]
pub(crate) struct Scan {
    /// Readable run files of the plan, by run index.
    pub runs: BTreeMap<usize, FoundRun>,
    /// Run files of the plan that do not parse, with the parser's message.
    pub unreadable: Vec<(PathBuf, String)>,
}

/// Reads every `runs/<key>.json` of `out_dir`.
///
/// A file that does not parse is listed in [`Scan::unreadable`]; a file that parses but
/// belongs to another sweep, or whose key is not in the plan, is an error.
pub(crate) fn scan_runs(out_dir: &Path, sweep_hash: &str, plan: &[RunPoint]) -> Result<Scan> {
    let by_key: HashMap<&str, &RunPoint> = plan.iter().map(|p| (p.key.as_str(), p)).collect();
    let mut scan = Scan::default();
    for (name, path) in list(&out_dir.join(RUNS_DIR))? {
        let Some(key) = name.strip_suffix(".json") else {
            continue;
        };
        if name.starts_with('.') {
            continue;
        }
        let corrupt = |reason: String| Error::CorruptFile {
            path: path.clone(),
            reason,
        };
        let Some(&point) = by_key.get(key) else {
            return Err(corrupt(format!("key {key} is not a run of this sweep")));
        };
        let bytes = fs::read(&path).map_err(|e| Error::io(&path, e))?;
        let file: RunFile = match serde_json::from_slice(&bytes) {
            Ok(file) => file,
            Err(e) => {
                scan.unreadable.push((path, e.to_string()));
                continue;
            }
        };
        let rows = file
            .rows
            .iter()
            .map(|row| {
                row.value
                    .parse::<f64>()
                    .map(|value| ResultRow::new(row.method.clone(), row.metric.clone(), value))
            })
            .collect::<Result<Vec<_>, _>>();
        let Ok(rows) = rows else {
            scan.unreadable
                .push((path, "a row value is not a number".to_owned()));
            continue;
        };
        if file.engine_version != ENGINE_VERSION || file.sweep_hash != sweep_hash {
            return Err(corrupt(format!(
                "written by engine {} for sweep {}, not by {ENGINE_VERSION} for sweep {sweep_hash}",
                file.engine_version, file.sweep_hash
            )));
        }
        let expected = (point.index, point.point, point.seed_index, point.seed);
        if (file.index, file.point, file.seed_index, file.seed) != expected || file.key != key {
            return Err(corrupt(format!(
                "records run {} (seed {}), but key {key} is run {} (seed {})",
                file.index, file.seed, point.index, point.seed
            )));
        }
        scan.runs.insert(
            point.index,
            FoundRun {
                record: RunRecord {
                    point: point.clone(),
                    rows,
                    elapsed_s: file.elapsed_s,
                },
                path,
            },
        );
    }
    Ok(scan)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_content_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().expect("tempdir");
        let path = dir.path().join("a.json");
        atomic_write(&path, b"first").expect("write");
        atomic_write(&path, b"second").expect("overwrite");
        assert_eq!(fs::read(&path).expect("read"), b"second");
        let names: Vec<String> = list(dir.path())
            .expect("list")
            .into_iter()
            .map(|(n, _)| n)
            .collect();
        assert_eq!(names, ["a.json"]);
    }

    #[test]
    fn remove_temp_files_removes_only_hidden_temp_files() {
        let dir = tempfile::tempdir().expect("tempdir");
        let runs = dir.path().join(RUNS_DIR);
        create_dir(&runs).expect("mkdir");
        fs::write(runs.join(".abc.json.123.tmp"), b"half").expect("write");
        fs::write(runs.join("abc.json"), b"{}").expect("write");
        fs::write(dir.path().join(".results.csv.9.tmp"), b"half").expect("write");
        assert_eq!(remove_temp_files(dir.path()).expect("clean"), 2);
        assert!(runs.join("abc.json").exists());
        assert_eq!(remove_temp_files(dir.path()).expect("clean"), 0);
    }

    #[test]
    fn dirs_with_only_temp_files_and_empty_folders_count_as_blank() {
        let dir = tempfile::tempdir().expect("tempdir");
        assert!(is_blank(&dir.path().join("nope")).expect("ok"));
        assert!(is_blank(dir.path()).expect("ok"));
        create_dir(&dir.path().join(RUNS_DIR)).expect("mkdir");
        fs::write(dir.path().join(".sweep.json.7.tmp"), b"{").expect("write");
        assert!(is_blank(dir.path()).expect("ok"));
        fs::write(dir.path().join(RUNS_DIR).join("k.json"), b"{}").expect("write");
        assert!(!is_blank(dir.path()).expect("ok"));
        fs::write(dir.path().join("notes.txt"), b"").expect("write");
        fs::remove_file(dir.path().join(RUNS_DIR).join("k.json")).expect("rm");
        assert!(!is_blank(dir.path()).expect("ok"));
    }
}
