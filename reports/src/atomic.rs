//! Atomic file writes: content goes to a temporary file in the destination
//! folder, is flushed, and is then renamed over the destination, so a crash
//! never leaves a half-written artefact behind.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use serde::Serialize;

use crate::error::{Error, Result};

static COUNTER: AtomicU64 = AtomicU64::new(0);

/// Writes `bytes` to `path` atomically, creating missing parent folders.
pub fn write_atomic(path: impl AsRef<Path>, bytes: &[u8]) -> Result<()> {
    let path = path.as_ref();
    write_atomic_with(path, None, |tmp| {
        let mut f = fs::File::create(tmp).map_err(|e| Error::io("creating", tmp, e))?;
        f.write_all(bytes)
            .map_err(|e| Error::io("writing", tmp, e))?;
        f.sync_all().map_err(|e| Error::io("syncing", tmp, e))
    })
}

/// Serialises `value` as pretty JSON and writes it to `path` atomically
/// (handy for saving the data behind a figure next to it).
pub fn write_json<T: Serialize + ?Sized>(path: impl AsRef<Path>, value: &T) -> Result<()> {
    let path = path.as_ref();
    let mut text = serde_json::to_string_pretty(value).map_err(|source| Error::Json {
        path: path.to_path_buf(),
        source,
    })?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

/// Runs `produce` to create a temporary file next to `path` and renames it to
/// `path` on success; on failure the temporary file is removed.
///
/// `tmp_extension` is appended to the temporary name for writers that pick
/// the format from the extension (the PNG encoder does).
pub(crate) fn write_atomic_with(
    path: &Path,
    tmp_extension: Option<&str>,
    produce: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    let file_name = path
        .file_name()
        .ok_or_else(|| {
            Error::io(
                "writing",
                path,
                std::io::Error::new(std::io::ErrorKind::InvalidInput, "path has no file name"),
            )
        })?
        .to_string_lossy()
        .into_owned();
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir).map_err(|e| Error::io("creating folder", &dir, e))?;

    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let mut tmp_name = format!(".{file_name}.{}-{n}.tmp", std::process::id());
    if let Some(ext) = tmp_extension {
        tmp_name.push('.');
        tmp_name.push_str(ext);
    }
    let tmp = dir.join(tmp_name);

    let result = produce(&tmp).and_then(|()| {
        fs::rename(&tmp, path).map_err(|e| Error::io("renaming temporary file to", path, e))
    });
    if result.is_err() {
        // Best effort: the temporary may not exist if `produce` failed early.
        let _ = fs::remove_file(&tmp);
    }
    result
}

/// Whether `name` is a temporary of [`write_atomic_with`]: `.{file}.{pid}-{n}.tmp`, with an
/// optional extension after it.
fn is_temporary(name: &str) -> bool {
    let Some(rest) = name.strip_prefix('.') else {
        return false;
    };
    let Some(at) = rest.rfind(".tmp") else {
        return false;
    };
    let (head, tail) = rest.split_at(at);
    let tail = &tail[4..];
    if !(tail.is_empty() || (tail.starts_with('.') && !tail[1..].contains('.'))) {
        return false;
    }
    let Some((file, id)) = head.rsplit_once('.') else {
        return false;
    };
    let digits = |s: &str| !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit());
    !file.is_empty()
        && id
            .split_once('-')
            .is_some_and(|(p, n)| digits(p) && digits(n))
}

/// Removes from `dir` the temporaries that an atomic write killed mid-way left behind
/// (`.{file}.{pid}-{n}.tmp[.ext]`, the names [`write_atomic`] and the figure writers use);
/// returns how many. Only for a folder the caller owns and no other process writes into at
/// the same time (a resumed command's own output): another writer's temporary would go too.
/// A missing folder has none.
///
/// # Errors
/// [`Error::Io`] when the folder cannot be read or a temporary cannot be removed.
pub fn remove_interrupted_writes(dir: impl AsRef<Path>) -> Result<usize> {
    let dir = dir.as_ref();
    let entries = match fs::read_dir(dir) {
        Ok(e) => e,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(0),
        Err(e) => return Err(Error::io("reading folder", dir, e)),
    };
    let mut removed = 0;
    for entry in entries {
        let entry = entry.map_err(|e| Error::io("reading folder", dir, e))?;
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        if is_temporary(&name) && path.is_file() {
            fs::remove_file(&path).map_err(|e| Error::io("removing", &path, e))?;
            removed += 1;
        }
    }
    Ok(removed)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interrupted_writes_are_recognised_and_removed_and_nothing_else() {
        assert!(is_temporary(".a.png.8344-0.tmp.png"));
        assert!(is_temporary(".results.csv.12-7.tmp"));
        for keep in [
            "a.png",
            ".hidden",
            ".a.png.tmp",
            ".a.png.x-1.tmp",
            ".a.png.1-1.tmp.png.bak",
            "a.png.1-1.tmp",
        ] {
            assert!(!is_temporary(keep), "{keep}");
        }
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join(".fig.png.99-3.tmp.png"), b"partial").unwrap();
        fs::write(dir.path().join("fig.png"), b"done").unwrap();
        fs::write(dir.path().join(".keep"), b"a user's").unwrap();
        assert_eq!(remove_interrupted_writes(dir.path()).unwrap(), 1);
        assert_eq!(entries(dir.path()), vec![".keep", "fig.png"]);
        assert_eq!(
            remove_interrupted_writes(dir.path().join("none")).unwrap(),
            0
        );
    }

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn write_atomic_leaves_no_temp_files_on_success() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub").join("a.txt");
        write_atomic(&p, b"hello").unwrap();
        write_atomic(&p, b"world").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "world");
        assert_eq!(entries(&dir.path().join("sub")), vec!["a.txt".to_string()]);
    }

    #[test]
    fn write_atomic_leaves_no_temp_files_when_rename_fails() {
        let dir = tempfile::tempdir().unwrap();
        // A non-empty folder in the way makes the final rename fail.
        let blocker = dir.path().join("out.txt");
        fs::create_dir(&blocker).unwrap();
        fs::write(blocker.join("keep"), b"x").unwrap();
        let err = write_atomic(&blocker, b"data").unwrap_err();
        assert!(matches!(err, Error::Io { .. }), "{err}");
        assert_eq!(entries(dir.path()), vec!["out.txt".to_string()]);
    }

    #[test]
    fn write_atomic_with_removes_temp_when_producer_fails() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.png");
        let err = write_atomic_with(&p, Some("png"), |tmp| {
            fs::write(tmp, b"partial").unwrap();
            Err(Error::Font)
        })
        .unwrap_err();
        assert!(matches!(err, Error::Font));
        assert!(entries(dir.path()).is_empty());
    }

    #[test]
    fn write_json_round_trips() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("d.json");
        write_json(&p, &vec![1.5, 2.0]).unwrap();
        let back: Vec<f64> = serde_json::from_str(&fs::read_to_string(&p).unwrap()).unwrap();
        assert_eq!(back, vec![1.5, 2.0]);
    }
}
