//! Where commands may write: the rules that keep a user's files safe.
//!
//! A command that writes a directory ([`OutputDir`]) may use it when it does not exist (it is
//! created, parents included), when it is empty, or when its `manifest.json` says an earlier run
//! of the *same* command wrote it. Then:
//!
//! - [`Reuse::Continue`] (`reproduce`): the run goes on in the directory, rewriting only files
//!   of its own;
//! - [`Reuse::Replace`] (`simulate`, `train`, `report`): refused unless `--force`; with it, the
//!   files the earlier manifest lists are replaced or removed and nothing else is touched.
//!
//! Anything else is refused with a message naming the directory, the first few foreign entries
//! and the way out. A file the earlier manifest does not list is never overwritten or deleted,
//! and no output may be, or contain, one of the command's inputs.
//!
//! Writing is staged: a command renders its files into a hidden staging folder inside the
//! directory, and [`OutputDir::commit`] moves them into place. The manifest is written first as
//! `complete: false` listing every file about to appear, and last as `complete: true`, so a run
//! killed at any moment leaves a directory that the next run recognises as its own; leftover
//! temporary files and staging folders are removed on the next claim. A command that fails
//! before committing leaves the directory as it found it.
//!
//! A command that writes one file uses [`check_output_file`]: an existing file is refused unless
//! `--force`, and an output that is one of the inputs is refused even with it.

use anyhow::{bail, Context, Result};
use serde_json::{Map, Value};
use sim::io::atomic;
use std::collections::BTreeSet;
use std::fs;
use std::path::{Component, Path, PathBuf};

/// The file that says which command wrote a directory and which files are its own.
pub const MANIFEST_FILE: &str = "manifest.json";
/// Prefix of the hidden staging folder inside an output directory.
const STAGING_PREFIX: &str = ".pidr-staging-";
/// How many foreign entries an error message names.
const NAMES_SHOWN: usize = 5;

/// What a command may do with a directory written by an earlier run of itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reuse {
    /// Continue the earlier run (it resumes from the files it finds).
    Continue,
    /// Replace the earlier run's files, only with `force`.
    Replace {
        /// `--force` was given.
        force: bool,
    },
}

/// An output directory claimed by one command. Dropping it without [`OutputDir::commit`]
/// removes the staging folder and, when the claim created the directory and nothing of value
/// was written, the directory itself.
#[derive(Debug)]
pub struct OutputDir {
    dir: PathBuf,
    command: &'static str,
    reuse: Reuse,
    /// Files the earlier run's manifest lists (relative, `/`-separated).
    previous: BTreeSet<String>,
    /// Files listed by the manifest as it stands now.
    listed: BTreeSet<String>,
    staging: PathBuf,
    created: bool,
    wrote_manifest: bool,
    committed: bool,
}

/// The parts of a manifest this module reads.
struct Found {
    command: String,
    complete: bool,
    files: BTreeSet<String>,
}

impl OutputDir {
    /// Claims `dir` for `command` (the subcommand name), refusing it when it holds anything
    /// that is not an earlier output of the same command, or when it is or contains one of
    /// `inputs`.
    ///
    /// # Errors
    /// The refusals above, each naming the directory and the way out; I/O failures.
    pub fn claim(
        dir: &Path,
        command: &'static str,
        reuse: Reuse,
        inputs: &[&Path],
    ) -> Result<Self> {
        let previous = inspect(dir, command, reuse, inputs)?;
        let created = !dir.exists();
        if created {
            fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        let entries = list_entries(dir)?;
        for name in entries.iter().filter(|n| is_leftover(n)) {
            remove_leftover(&dir.join(name))?;
        }
        remove_temp_files(dir)?;
        let staging = dir.join(format!("{STAGING_PREFIX}{}", std::process::id()));
        let mut out = Self {
            dir: dir.to_path_buf(),
            command,
            reuse,
            listed: previous.clone(),
            previous,
            staging,
            created,
            wrote_manifest: false,
            committed: false,
        };
        if out.reuse == Reuse::Continue {
            // in-place writers are recognised as ours from their first file on
            out.write_manifest(false, &Map::new())?;
        }
        Ok(out)
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.dir
    }

    /// The staging folder (created on first call): write the files to commit here, with the
    /// same relative paths they are to have in the directory.
    ///
    /// # Errors
    /// I/O failures.
    pub fn staging(&self) -> Result<&Path> {
        fs::create_dir_all(&self.staging)
            .with_context(|| format!("creating {}", self.staging.display()))?;
        Ok(&self.staging)
    }

    /// Writes one file directly into the directory, atomically (for files that must survive a
    /// kill, such as the stored parts a resumed `reproduce` reuses). The manifest lists the
    /// file before it appears.
    ///
    /// # Errors
    /// A file of that name that is not ours; I/O failures.
    pub fn write_in_place(&mut self, rel: &str, bytes: &[u8]) -> Result<()> {
        let target = self.dir.join(rel);
        self.refuse_foreign(rel, &target)?;
        if self.listed.insert(rel.to_string()) {
            self.write_manifest(false, &Map::new())?;
        }
        Ok(atomic::write_file(&target, bytes)?)
    }

    /// Moves every staged file into the directory and writes the final manifest: `details`
    /// (command-specific fields), `command`, `complete` and `files`. With [`Reuse::Replace`],
    /// files of the earlier run that this one did not write are removed; with
    /// [`Reuse::Continue`] they stay listed.
    ///
    /// # Errors
    /// A staged file whose target exists and is not ours (nothing is moved then); I/O failures.
    pub fn commit(mut self, details: Map<String, Value>) -> Result<Vec<String>> {
        let staged = if self.staging.is_dir() {
            walk_files(&self.staging, "")?
        } else {
            Vec::new()
        };
        let staged: Vec<String> = staged.into_iter().filter(|r| r != MANIFEST_FILE).collect();
        for rel in &staged {
            self.refuse_foreign(rel, &self.dir.join(rel))?;
        }
        self.listed.extend(staged.iter().cloned());
        self.write_manifest(false, &details)?;
        let mut dirs = BTreeSet::new();
        for rel in &staged {
            let target = self.dir.join(rel);
            let parent = atomic::parent_of(&target);
            fs::create_dir_all(&parent)
                .with_context(|| format!("creating {}", parent.display()))?;
            let staged = self.staging.join(rel);
            // whatever wrote the staged file (a library, an image encoder), it is on disk
            // before its name is
            fs::File::open(&staged)
                .and_then(|f| f.sync_all())
                .with_context(|| format!("flushing {}", staged.display()))?;
            fs::rename(&staged, &target)
                .with_context(|| format!("moving {} into place", target.display()))?;
            dirs.insert(parent);
        }
        for d in &dirs {
            atomic::sync_dir(d)?;
        }
        let staged_set: BTreeSet<String> = staged.iter().cloned().collect();
        if matches!(self.reuse, Reuse::Replace { .. }) {
            for rel in self.previous.difference(&staged_set) {
                let p = self.dir.join(rel);
                if p.is_file() && rel != MANIFEST_FILE {
                    fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
                }
            }
            self.listed = staged_set;
        } else {
            let dir = self.dir.clone();
            self.listed.retain(|rel| dir.join(rel).is_file());
        }
        self.write_manifest(true, &details)?;
        if self.staging.exists() {
            fs::remove_dir_all(&self.staging)
                .with_context(|| format!("removing {}", self.staging.display()))?;
        }
        self.committed = true;
        Ok(self.listed.iter().cloned().collect())
    }

    /// Refuses to write `target` when it exists and neither the earlier manifest nor this run
    /// lists it.
    fn refuse_foreign(&self, rel: &str, target: &Path) -> Result<()> {
        if target.exists() && !self.listed.contains(rel) {
            bail!(
                "{} exists and is not listed in {}: pidr-bench does not overwrite files it did not \
                 write; move it away or choose another --out",
                target.display(),
                self.dir.join(MANIFEST_FILE).display()
            );
        }
        Ok(())
    }

    fn write_manifest(&mut self, complete: bool, details: &Map<String, Value>) -> Result<()> {
        let mut m = details.clone();
        m.insert("command".into(), Value::from(self.command));
        m.insert("complete".into(), Value::from(complete));
        let mut files: Vec<Value> = self
            .listed
            .iter()
            .map(|f| Value::from(f.as_str()))
            .collect();
        files.push(Value::from(MANIFEST_FILE));
        m.insert("files".into(), Value::Array(files));
        let mut text = serde_json::to_string_pretty(&Value::Object(m))?;
        text.push('\n');
        atomic::write_file(&self.dir.join(MANIFEST_FILE), text.as_bytes())?;
        self.wrote_manifest = true;
        Ok(())
    }
}

impl Drop for OutputDir {
    fn drop(&mut self) {
        if self.committed {
            return;
        }
        let _ = fs::remove_dir_all(&self.staging);
        let only_manifest = list_entries(&self.dir)
            .map(|e| e.iter().all(|n| n == MANIFEST_FILE || is_leftover(n)))
            .unwrap_or(false);
        if self.previous.is_empty() && self.wrote_manifest && only_manifest {
            let _ = fs::remove_file(self.dir.join(MANIFEST_FILE));
        }
        if self.created {
            // removes the directory only when it is empty
            let _ = fs::remove_dir(&self.dir);
        }
    }
}

/// Checks, without writing anything, that [`OutputDir::claim`] would accept `dir` (for a
/// command that wants to refuse a bad `--out` before hours of work).
///
/// # Errors
/// As [`OutputDir::claim`].
pub fn check_dir(dir: &Path, command: &'static str, reuse: Reuse, inputs: &[&Path]) -> Result<()> {
    inspect(dir, command, reuse, inputs).map(|_| ())
}

/// The claim's checks: returns the files an earlier run of `command` in `dir` lists.
fn inspect(
    dir: &Path,
    command: &'static str,
    reuse: Reuse,
    inputs: &[&Path],
) -> Result<BTreeSet<String>> {
    refuse_inputs(dir, inputs, true)?;
    if dir.exists() && !dir.is_dir() {
        bail!(
            "--out {} is a file, not a directory; choose a directory path",
            dir.display()
        );
    }
    if !dir.exists() {
        return Ok(BTreeSet::new());
    }
    let entries = list_entries(dir)?;
    let foreign: Vec<&String> = entries.iter().filter(|n| !is_leftover(n)).collect();
    if foreign.is_empty() {
        return Ok(BTreeSet::new());
    }
    let Some(found) = read_manifest(dir)? else {
        bail!(
            "--out {} is not empty and was not written by `pidr-bench {command}`: it holds {}. \
             pidr-bench writes only into a new or empty directory, or one of its own earlier \
             outputs; choose another --out",
            dir.display(),
            name_list(&foreign)
        );
    };
    if found.command != command {
        bail!(
            "--out {} holds the output of `pidr-bench {}`, not of `pidr-bench {command}`; \
             choose another --out",
            dir.display(),
            found.command
        );
    }
    if reuse == (Reuse::Replace { force: false }) && found.complete {
        bail!(
            "--out {} holds an earlier output of `pidr-bench {command}`; pass --force to \
             replace the {} files its manifest.json lists (nothing else is touched), or \
             choose another --out",
            dir.display(),
            found.files.len()
        );
    }
    Ok(found.files)
}

/// Checks a single output file before anything is written: an existing file is refused unless
/// `force`; an output that is one of `inputs`, or lies inside an input directory, is refused
/// even with `force`.
///
/// # Errors
/// The refusals above, naming the path.
pub fn check_output_file(out: &Path, inputs: &[&Path], force: bool) -> Result<()> {
    refuse_inputs(out, inputs, false)?;
    if out.is_dir() {
        bail!(
            "--out {} is a directory; give the path of the file to write",
            out.display()
        );
    }
    if out.exists() && !force {
        bail!(
            "--out {} exists; pass --force to replace it, or choose another path",
            out.display()
        );
    }
    Ok(())
}

/// Refuses an output that is one of the inputs, lies inside an input directory, or (for a
/// directory output) contains an input.
fn refuse_inputs(out: &Path, inputs: &[&Path], out_is_dir: bool) -> Result<()> {
    let out_c = canonical(out)?;
    for input in inputs {
        let Ok(in_c) = input.canonicalize() else {
            continue;
        };
        if in_c == out_c {
            bail!(
                "--out {} is the input {}; refusing to overwrite an input (even with --force)",
                out.display(),
                input.display()
            );
        }
        if out_is_dir && in_c.starts_with(&out_c) {
            bail!(
                "--out {} contains the input {}; refusing to write over an input (even with --force)",
                out.display(),
                input.display()
            );
        }
        if in_c.is_dir() && out_c.starts_with(&in_c) && !out_is_dir {
            bail!(
                "--out {} lies inside the input directory {}; choose a path outside it",
                out.display(),
                input.display()
            );
        }
    }
    Ok(())
}

/// The canonical form of a path that may not exist yet: its deepest existing ancestor
/// canonicalised, with the remaining components appended.
fn canonical(path: &Path) -> Result<PathBuf> {
    let abs = if path.is_absolute() {
        path.to_path_buf()
    } else {
        std::env::current_dir()
            .context("reading the current directory")?
            .join(path)
    };
    let mut rest = Vec::new();
    let mut cur = abs.as_path();
    loop {
        if let Ok(c) = cur.canonicalize() {
            let mut out = c;
            for comp in rest.iter().rev() {
                match comp {
                    Component::ParentDir => {
                        out.pop();
                    }
                    Component::CurDir => {}
                    other => out.push(other.as_os_str()),
                }
            }
            return Ok(out);
        }
        let Some(last) = cur.components().next_back() else {
            return Ok(abs);
        };
        rest.push(last);
        match cur.parent() {
            Some(p) => cur = p,
            None => return Ok(abs),
        }
    }
}

fn read_manifest(dir: &Path) -> Result<Option<Found>> {
    let path = dir.join(MANIFEST_FILE);
    let Ok(text) = fs::read_to_string(&path) else {
        return Ok(None);
    };
    let Ok(Value::Object(m)) = serde_json::from_str::<Value>(&text) else {
        return Ok(None);
    };
    let (Some(Value::String(command)), Some(Value::Array(files))) =
        (m.get("command"), m.get("files"))
    else {
        return Ok(None);
    };
    let files = files
        .iter()
        .filter_map(Value::as_str)
        .filter(|f| is_relative_inside(f))
        .map(str::to_string)
        .collect();
    Ok(Some(Found {
        command: command.clone(),
        complete: m.get("complete").and_then(Value::as_bool).unwrap_or(true),
        files,
    }))
}

/// A manifest entry may only name a file below the directory.
fn is_relative_inside(rel: &str) -> bool {
    let p = Path::new(rel);
    !rel.is_empty() && p.components().all(|c| matches!(c, Component::Normal(_)))
}

/// Whether a top-level entry is a leftover of an interrupted write of ours.
fn is_leftover(name: &str) -> bool {
    name.starts_with(STAGING_PREFIX) || atomic::is_temp_name(name)
}

fn remove_leftover(path: &Path) -> Result<()> {
    if path.is_dir() {
        fs::remove_dir_all(path)
    } else {
        fs::remove_file(path)
    }
    .with_context(|| format!("removing the leftover {}", path.display()))
}

/// Removes leftover temporary files of interrupted atomic writes below `dir` (they are never a
/// user's: the names carry this program's marker).
///
/// # Errors
/// I/O failures.
pub fn remove_temp_files(dir: &Path) -> Result<()> {
    for name in list_entries(dir)? {
        let p = dir.join(&name);
        if atomic::is_temp_name(&name) && p.is_file() {
            fs::remove_file(&p).with_context(|| format!("removing {}", p.display()))?;
        } else if p.is_dir() && !name.starts_with('.') {
            remove_temp_files(&p)?;
        }
    }
    Ok(())
}

fn list_entries(dir: &Path) -> Result<Vec<String>> {
    let mut names = Vec::new();
    for e in fs::read_dir(dir).with_context(|| format!("reading {}", dir.display()))? {
        let e = e.with_context(|| format!("reading {}", dir.display()))?;
        names.push(e.file_name().to_string_lossy().into_owned());
    }
    names.sort();
    Ok(names)
}

/// Every file below `dir`, as `/`-separated paths relative to it, sorted.
fn walk_files(dir: &Path, prefix: &str) -> Result<Vec<String>> {
    let mut out = Vec::new();
    for name in list_entries(dir)? {
        let p = dir.join(&name);
        let rel = if prefix.is_empty() {
            name.clone()
        } else {
            format!("{prefix}/{name}")
        };
        if p.is_dir() {
            out.extend(walk_files(&p, &rel)?);
        } else {
            out.push(rel);
        }
    }
    Ok(out)
}

fn name_list(names: &[&String]) -> String {
    let shown: Vec<&str> = names.iter().take(NAMES_SHOWN).map(|s| s.as_str()).collect();
    let more = names.len().saturating_sub(NAMES_SHOWN);
    if more > 0 {
        format!("{} and {more} more", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stage(out: &OutputDir, rel: &str, text: &str) {
        let p = out.staging().unwrap().join(rel);
        fs::create_dir_all(p.parent().unwrap()).unwrap();
        fs::write(p, text).unwrap();
    }

    #[test]
    fn a_missing_directory_is_created_with_its_parents_and_listed_in_the_manifest() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("a/b");
        let out = OutputDir::claim(&dir, "simulate", Reuse::Replace { force: false }, &[]).unwrap();
        stage(&out, "x.csv", "1");
        stage(&out, "sub/y.csv", "2");
        let files = out.commit(Map::new()).unwrap();
        assert_eq!(files, vec!["sub/y.csv", "x.csv"]);
        let m: Value =
            serde_json::from_str(&fs::read_to_string(dir.join(MANIFEST_FILE)).unwrap()).unwrap();
        assert_eq!(m["command"], "simulate");
        assert_eq!(m["complete"], true);
        let names = list_entries(&dir).unwrap();
        assert_eq!(names, vec!["manifest.json", "sub", "x.csv"]);
    }

    #[test]
    fn a_foreign_directory_is_refused_and_left_byte_for_byte() {
        let root = tempfile::tempdir().unwrap();
        fs::write(root.path().join("thesis.tex"), "precious").unwrap();
        for reuse in [Reuse::Continue, Reuse::Replace { force: true }] {
            let err = OutputDir::claim(root.path(), "train", reuse, &[]).unwrap_err();
            let msg = err.to_string();
            assert!(
                msg.contains("thesis.tex") && msg.contains("not written by"),
                "{msg}"
            );
        }
        assert_eq!(list_entries(root.path()).unwrap(), vec!["thesis.tex"]);
        assert_eq!(
            fs::read_to_string(root.path().join("thesis.tex")).unwrap(),
            "precious"
        );
    }

    #[test]
    fn force_replaces_only_the_files_the_earlier_manifest_lists() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("o");
        let out = OutputDir::claim(&dir, "report", Reuse::Replace { force: false }, &[]).unwrap();
        stage(&out, "old.png", "old");
        stage(&out, "kept.md", "v1");
        out.commit(Map::new()).unwrap();
        fs::write(dir.join("mine.txt"), "user").unwrap();

        let err =
            OutputDir::claim(&dir, "report", Reuse::Replace { force: false }, &[]).unwrap_err();
        assert!(err.to_string().contains("--force"), "{err}");
        let err =
            OutputDir::claim(&dir, "simulate", Reuse::Replace { force: true }, &[]).unwrap_err();
        assert!(err.to_string().contains("pidr-bench report"), "{err}");

        let out = OutputDir::claim(&dir, "report", Reuse::Replace { force: true }, &[]).unwrap();
        stage(&out, "kept.md", "v2");
        out.commit(Map::new()).unwrap();
        assert_eq!(
            list_entries(&dir).unwrap(),
            vec!["kept.md", "manifest.json", "mine.txt"]
        );
        assert_eq!(fs::read_to_string(dir.join("kept.md")).unwrap(), "v2");
        assert_eq!(fs::read_to_string(dir.join("mine.txt")).unwrap(), "user");
    }

    #[test]
    fn a_staged_file_over_an_unlisted_file_is_refused_before_anything_moves() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("o");
        let out = OutputDir::claim(&dir, "reproduce", Reuse::Continue, &[]).unwrap();
        drop(out);
        assert!(!dir.exists(), "an abandoned fresh claim leaves nothing");
        let mut out = OutputDir::claim(&dir, "reproduce", Reuse::Continue, &[]).unwrap();
        out.write_in_place("results/part.json", b"{}").unwrap();
        drop(out);
        fs::write(dir.join("index.html"), "user's").unwrap();
        let out = OutputDir::claim(&dir, "reproduce", Reuse::Continue, &[]).unwrap();
        stage(&out, "index.html", "ours");
        stage(&out, "a.md", "ours");
        let err = out.commit(Map::new()).unwrap_err();
        assert!(err.to_string().contains("index.html"), "{err}");
        assert_eq!(
            fs::read_to_string(dir.join("index.html")).unwrap(),
            "user's"
        );
        assert!(!dir.join("a.md").exists());
        assert_eq!(
            list_entries(&dir).unwrap(),
            vec!["index.html", "manifest.json", "results"]
        );
    }

    #[test]
    fn an_output_that_is_or_contains_an_input_is_refused_even_with_force() {
        let root = tempfile::tempdir().unwrap();
        let input = root.path().join("in.csv");
        fs::write(&input, "x").unwrap();
        let dotted = root.path().join("sub/../in.csv");
        fs::create_dir(root.path().join("sub")).unwrap();
        let err = check_output_file(&dotted, &[&input], true).unwrap_err();
        assert!(err.to_string().contains("is the input"), "{err}");
        let err = OutputDir::claim(
            root.path(),
            "simulate",
            Reuse::Replace { force: true },
            &[&input],
        )
        .unwrap_err();
        assert!(err.to_string().contains("contains the input"), "{err}");
        assert!(check_output_file(&root.path().join("new.csv"), &[&input], false).is_ok());
        let err = check_output_file(&input, &[], false).unwrap_err();
        assert!(err.to_string().contains("--force"), "{err}");
        assert_eq!(fs::read_to_string(&input).unwrap(), "x");
    }

    #[test]
    fn leftovers_of_a_killed_run_count_as_empty_and_are_removed() {
        let root = tempfile::tempdir().unwrap();
        let dir = root.path().join("o");
        fs::create_dir_all(dir.join(format!("{STAGING_PREFIX}99"))).unwrap();
        fs::write(dir.join(".x.csv.tmp-99-0"), "half").unwrap();
        let out = OutputDir::claim(&dir, "simulate", Reuse::Replace { force: false }, &[]).unwrap();
        stage(&out, "x.csv", "1");
        out.commit(Map::new()).unwrap();
        assert_eq!(list_entries(&dir).unwrap(), vec!["manifest.json", "x.csv"]);
    }
}
