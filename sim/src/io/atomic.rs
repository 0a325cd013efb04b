//! Atomic output, the one writer of every crate above `nav` (the `reports` crate, which depends on
//! none of ours, keeps its own): write to a temporary sibling, flush it to disk, rename it into
//! place, then flush the directory. A crash at any moment leaves either the old file (or none)
//! or the complete new one, plus at most a hidden temporary file that [`is_temp_name`]
//! recognises. A directory is published the same way ([`publish_dir`]).

use crate::error::{Error, Result};
use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

/// The marker every temporary name of this module carries (`.<name>.tmp-<pid>-<n>`).
const TEMP_MARK: &str = ".tmp-";

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

/// Writes `bytes` to `path` atomically (temporary sibling + fsync + rename + directory fsync).
///
/// # Errors
/// [`Error::Io`] naming the file.
pub fn write_file(path: &Path, bytes: &[u8]) -> Result<()> {
    write_with(path, |tmp| {
        let mut f = fs::File::create(tmp).map_err(io(tmp))?;
        f.write_all(bytes).map_err(io(tmp))
    })
}

/// Writes `path` atomically with `produce`, which creates the file at the temporary path it is
/// given; the temporary file is then synced, renamed over `path` and the directory synced. On
/// failure the temporary file is removed and `path` is untouched.
///
/// # Errors
/// Whatever `produce` returns; [`Error::Io`] naming the file, converted into `E`.
pub fn write_with<E: From<Error>>(
    path: &Path,
    produce: impl FnOnce(&Path) -> std::result::Result<(), E>,
) -> std::result::Result<(), E> {
    let dir = parent_of(path);
    fs::create_dir_all(&dir).map_err(io(&dir))?;
    let tmp = temp_sibling(path);
    let result = produce(&tmp).and_then(|()| {
        fs::File::open(&tmp)
            .and_then(|f| f.sync_all())
            .map_err(io(&tmp))?;
        fs::rename(&tmp, path).map_err(io(path))?;
        Ok(())
    });
    if result.is_err() {
        let _ = fs::remove_file(&tmp);
        return result;
    }
    Ok(sync_dir(&dir)?)
}

/// Moves a finished directory `staged` to `dir` (an absent or empty `dir` only) and flushes
/// the parent directory, so the whole directory appears at once. On failure `staged` is left
/// for the caller to remove.
///
/// # Errors
/// [`Error::Io`] naming `dir`.
pub fn publish_dir(staged: &Path, dir: &Path) -> Result<()> {
    if dir.exists() {
        // an empty directory is replaced by the finished one; the caller refused anything else
        fs::remove_dir(dir).map_err(io(dir))?;
    }
    fs::rename(staged, dir).map_err(io(dir))?;
    sync_dir(&parent_of(dir))
}

/// Flushes a directory's entries (the renames into it) to disk.
///
/// # Errors
/// [`Error::Io`] naming the directory.
#[cfg(unix)]
pub fn sync_dir(dir: &Path) -> Result<()> {
    fs::File::open(dir)
        .and_then(|f| f.sync_all())
        .map_err(io(dir))
}

/// Flushes a directory's entries to disk (a no-op where directories cannot be opened; the
/// rename is still atomic).
///
/// # Errors
/// None on this platform.
#[cfg(not(unix))]
pub fn sync_dir(_dir: &Path) -> Result<()> {
    Ok(())
}

/// The directory a path lives in (`.` for a bare file name).
pub fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// A fresh temporary sibling path for writing `path` (unique within the process, and across
/// processes by the process id).
pub fn temp_sibling(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "out".into());
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    path.with_file_name(format!(".{name}{TEMP_MARK}{}-{n}", std::process::id()))
}

/// Whether a file name is one of this module's temporary names.
pub fn is_temp_name(name: &str) -> bool {
    name.starts_with('.') && name.contains(TEMP_MARK)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn write_file_leaves_only_the_final_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.txt");
        write_file(&p, b"hello").unwrap();
        write_file(&p, b"world").unwrap();
        assert_eq!(fs::read_to_string(&p).unwrap(), "world");
        assert_eq!(names(dir.path()), ["a.txt"]);
    }

    #[test]
    fn write_with_removes_the_temporary_file_when_the_producer_fails() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("b.csv");
        fs::write(&p, b"old").unwrap();
        let err = write_with(&p, |tmp| {
            fs::write(tmp, b"half").unwrap();
            Err(Error::Io {
                path: tmp.to_path_buf(),
                source: std::io::Error::other("producer failed"),
            })
        })
        .unwrap_err();
        assert!(err.to_string().contains("producer failed"));
        assert_eq!(fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(names(dir.path()), ["b.csv"]);
    }

    #[test]
    fn a_staged_directory_replaces_an_empty_one_whole() {
        let dir = tempfile::tempdir().unwrap();
        let (staged, target) = (dir.path().join(".t.tmp-1"), dir.path().join("t"));
        fs::create_dir(&staged).unwrap();
        fs::write(staged.join("x"), b"1").unwrap();
        fs::create_dir(&target).unwrap();
        publish_dir(&staged, &target).unwrap();
        assert_eq!(names(dir.path()), ["t"]);
        assert_eq!(names(&target), ["x"]);
    }

    #[test]
    fn temporary_names_are_recognised_and_unique() {
        let p = Path::new("dir/x.json");
        let (a, b) = (temp_sibling(p), temp_sibling(p));
        assert_ne!(a, b);
        let name = a.file_name().unwrap().to_string_lossy().into_owned();
        assert!(is_temp_name(&name), "{name}");
        assert!(!is_temp_name("x.json") && !is_temp_name(".hidden"));
    }
}
