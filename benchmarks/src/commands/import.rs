//! `pidr-bench import`: vendor logs into a dataset folder (see [`crate::import`]).

use crate::cli::ImportArgs;
use crate::import::dataset::write_dataset;
use crate::import::map::{ImportMap, TimeOffset};
use crate::output::{OutputDir, Reuse};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// One `--recording NAME=IMU.csv,REF.csv`.
fn parse_recording(s: &str) -> Result<(String, PathBuf, PathBuf)> {
    let (name, files) = s
        .split_once('=')
        .with_context(|| format!("--recording '{s}': expected NAME=IMU.csv,REFERENCE.csv"))?;
    let (imu, reference) = files
        .split_once(',')
        .with_context(|| format!("--recording '{s}': expected NAME=IMU.csv,REFERENCE.csv"))?;
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if !ok {
        bail!("--recording '{s}': the name must be letters, digits, '-', '_' or '.'");
    }
    Ok((name.into(), PathBuf::from(imu), PathBuf::from(reference)))
}

/// Runs `import`.
///
/// # Errors
/// A bad map or log (file, line and field named), a duplicate or unknown recording name in the
/// split, an output directory that is not ours; nothing partial is left.
pub fn run(args: ImportArgs) -> Result<()> {
    let map = ImportMap::load(&args.map)?;
    let recordings: Vec<(String, PathBuf, PathBuf)> = args
        .recording
        .iter()
        .map(|s| parse_recording(s))
        .collect::<Result<_>>()?;
    if recordings.is_empty() {
        bail!("no --recording NAME=IMU.csv,REFERENCE.csv given");
    }
    let names: Vec<String> = recordings.iter().map(|r| r.0.clone()).collect();
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            bail!("--recording name '{n}' is used twice");
        }
    }
    let pick = |list: &[String], flag: &str| -> Result<Vec<String>> {
        if list.is_empty() {
            return Ok(names.clone());
        }
        for n in list {
            if !names.contains(n) {
                bail!(
                    "{flag} {n}: no such recording; recordings: {}",
                    names.join(", ")
                );
            }
        }
        Ok(list.to_vec())
    };
    let (train, test) = (pick(&args.train, "--train")?, pick(&args.test, "--test")?);
    let mut offsets: Vec<(String, TimeOffset)> = Vec::new();
    for o in &args.offset {
        let (n, v) = o
            .split_once('=')
            .with_context(|| format!("--offset '{o}': expected NAME=SECONDS or NAME=auto"))?;
        if !names.iter().any(|x| x == n) {
            bail!(
                "--offset {o}: no such recording; recordings: {}",
                names.join(", ")
            );
        }
        if offsets.iter().any(|(x, _)| x == n) {
            bail!("--offset: recording '{n}' is given twice");
        }
        let v = TimeOffset::parse(v).map_err(|e| anyhow::anyhow!("--offset {o}: {e}"))?;
        offsets.push((n.to_string(), v));
    }
    let offset_of = |n: &str| {
        offsets
            .iter()
            .find(|(x, _)| x == n)
            .map_or(map.reference.time_offset_s, |(_, v)| *v)
    };
    let mut inputs: Vec<&Path> = vec![&args.map];
    for (_, i, r) in &recordings {
        inputs.push(i);
        inputs.push(r);
    }
    // every log is read before anything is written
    let imported = recordings
        .iter()
        .map(|(n, i, r)| {
            crate::import::import(&map, offset_of(n), i, r)
                .with_context(|| format!("importing recording {n}"))
        })
        .collect::<Result<Vec<_>>>()?;
    let dir = OutputDir::claim(
        &args.out,
        "import",
        Reuse::Replace { force: args.force },
        &inputs,
    )?;
    let staging = dir.staging()?.to_path_buf();
    let pairs: Vec<(String, &crate::import::Imported)> = recordings
        .iter()
        .map(|r| r.0.clone())
        .zip(&imported)
        .collect();
    for line in write_dataset(
        &staging,
        &pairs,
        &args.name,
        &args.platform,
        &args.map,
        train,
        test,
    )? {
        eprintln!("{line}");
    }
    let mut details = serde_json::Map::new();
    details.insert("map".into(), args.map.display().to_string().into());
    details.insert("recordings".into(), names.join(",").into());
    dir.commit(details)?;
    eprintln!(
        "imported {} recording(s) into {}",
        recordings.len(),
        args.out.display()
    );
    Ok(())
}
