//! `pidr-bench import`: vendor logs into a dataset folder (see [`crate::import`]).

use crate::cli::ImportArgs;
use crate::dataset_dir::{DatasetFile, SplitEntry, TrajectoryEntry, DATASET_FILE};
use crate::import::map::ImportMap;
use crate::output::{OutputDir, Reuse};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// The IMU name of an imported recording (its file is `imu-imu.csv`).
const IMU_NAME: &str = "imu";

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

/// The median sample interval's rate \[Hz\].
fn rate_of(t: &[f64]) -> f64 {
    let mut dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    dt.sort_by(f64::total_cmp);
    dt.get(dt.len() / 2).map_or(0.0, |d| 1.0 / d)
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
    let mut inputs: Vec<&Path> = vec![&args.map];
    for (_, i, r) in &recordings {
        inputs.push(i);
        inputs.push(r);
    }
    // every log is read before anything is written
    let imported = recordings
        .iter()
        .map(|(n, i, r)| {
            crate::import::import(&map, &map.derive, i, r)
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
    let mut entries = Vec::new();
    for ((name, _, _), rec) in recordings.iter().zip(&imported) {
        let folder = staging.join(name);
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("creating {}", folder.display()))?;
        sim::io::write_imu(&folder.join(format!("imu-{IMU_NAME}.csv")), &rec.imu)?;
        sim::io::write_poses(&folder.join("gt.csv"), &rec.gt, rec.geodetic)?;
        let t: Vec<f64> = rec.imu.iter().map(|s| s.t).collect();
        let g: Vec<f64> = rec.gt.iter().map(|p| p.t).collect();
        entries.push(TrajectoryEntry {
            name: name.clone(),
            dir: name.clone(),
            scenario: "imported".into(),
            scenario_seed: 0,
            imu: IMU_NAME.into(),
            imu_file: format!("{name}/imu-{IMU_NAME}.csv"),
            lever_arm_m: [0.0; 3],
            mounting_deg: [0.0; 3],
            imu_rate_hz: rate_of(&t),
            gt_rate_hz: rate_of(&g),
            duration_s: t.last().copied().unwrap_or(0.0),
            earth_model: if rec.geodetic { "full" } else { "flat" }.into(),
        });
    }
    let file = DatasetFile {
        name: args.name.clone(),
        platform: args.platform.clone(),
        description: format!(
            "imported by `pidr-bench import` with the map {}",
            args.map.display()
        ),
        run: 0,
        trajectories: entries,
        splits: vec![SplitEntry {
            name: "imported".into(),
            train,
            test,
        }],
    };
    file.platform()?;
    sim::io::atomic::write_file(
        &staging.join(DATASET_FILE),
        toml::to_string(&file)
            .context("serialising dataset.toml")?
            .as_bytes(),
    )?;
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
