//! A fit's files in a model directory: a JSON fit read back with the command that writes it
//! named in the error, and a model directory claimed, filled and committed through
//! `crate::output` with the method, dataset and crate version in its manifest.

use crate::output::{OutputDir, Reuse};
use crate::vocabulary::method::TrainRequest;
use anyhow::{Context, Result};
use std::path::{Path, PathBuf};

/// Reads the JSON fit `file` of a model directory written by `train --method <methods>`
/// (`what` says what it holds); its path and value.
///
/// # Errors
/// A missing, unreadable or malformed file, naming it.
pub fn read_fit<T: serde::de::DeserializeOwned>(
    dir: &Path,
    file: &str,
    what: &str,
    methods: &str,
) -> Result<(PathBuf, T)> {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "reading {} ({what} from `pidr-bench train --method {methods}`)",
            path.display()
        )
    })?;
    let fit = serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    Ok((path, fit))
}

/// Claims `request.out`, lets `extra` write its files into the staging folder, writes the fit
/// as pretty JSON to `file` and commits the folder.
///
/// # Errors
/// An output directory that cannot be claimed, I/O.
pub fn store_fit(
    request: &TrainRequest,
    file: &str,
    fit: &impl serde::Serialize,
    extra: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    store_dir(request, |staging| {
        extra(staging)?;
        sim::io::atomic::write_file(
            &staging.join(file),
            (serde_json::to_string_pretty(fit)? + "\n").as_bytes(),
        )?;
        Ok(())
    })
}

/// Claims `request.out`, lets `fill` write the model files into the staging folder, and
/// commits them with the method, dataset and crate version in the manifest.
///
/// # Errors
/// An output directory that cannot be claimed, `fill`'s failure, I/O.
pub fn store_dir(request: &TrainRequest, fill: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    store_dir_with(request, serde_json::Map::new(), fill)
}

/// [`store_dir`] with more manifest `details` (a network's seed; a `method` there stays).
///
/// # Errors
/// As [`store_dir`].
pub fn store_dir_with(
    request: &TrainRequest,
    mut details: serde_json::Map<String, serde_json::Value>,
    fill: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    let dir = OutputDir::claim(
        request.out,
        "train",
        Reuse::Replace {
            force: request.force,
        },
        &request.inputs(),
    )?;
    let staging = dir.staging()?.to_path_buf();
    fill(&staging)?;
    details
        .entry("method")
        .or_insert_with(|| request.method.into());
    details.insert("dataset".into(), request.dataset.into());
    details.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
    dir.commit(details)?;
    Ok(())
}
