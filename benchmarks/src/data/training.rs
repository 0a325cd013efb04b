//! The training set `pidr-bench train --dataset` names: a built-in dataset's trajectories
//! (`--train`, default its primary split's), a dataset folder's (`dataset.toml`), or the IMUs
//! of one `simulate` run folder; as records (with their IMU figures) or as the networks'
//! training data (GT on the IMU's epochs). [`training_data`] picks the source from the argument.

use super::simulated::load_dataset;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{bail, Context, Result};
use nav::PoseSample;
use pidr::TrajectoryData;
use std::path::Path;

/// The training data of `--dataset` (a dataset folder, a `simulate` run folder or a built-in
/// dataset) with `--train` and `--run`.
///
/// # Errors
/// A missing or malformed folder, an unknown dataset or trajectory (named).
pub fn training_data(dataset: &str, train: &[String], run: u64) -> Result<Vec<TrajectoryData>> {
    let path = Path::new(dataset);
    if path.join(crate::dataset_dir::DATASET_FILE).is_file() {
        from_dataset_dir(path, train)
    } else if path.is_dir() {
        from_dir(path, train)
    } else {
        built_in(dataset, train, run)
    }
}

/// Training trajectories of a built-in dataset (`--train` or the paper's split).
pub fn built_in(name: &str, train: &[String], run: u64) -> Result<Vec<TrajectoryData>> {
    built_in_records(name, train, run)?
        .iter()
        .map(TrajectoryRecord::training_data)
        .collect()
}

/// The records of [`built_in`]'s training trajectories.
pub fn built_in_records(name: &str, train: &[String], run: u64) -> Result<Vec<TrajectoryRecord>> {
    let ds = sim::datasets::dataset(name)?;
    let names: Vec<String> = if train.is_empty() {
        ds.splits
            .first()
            .map(|s| s.train.clone())
            .unwrap_or_default()
    } else {
        train.to_vec()
    };
    let records = load_dataset(name, run)?;
    names
        .iter()
        .map(|n| {
            records.get(n).cloned().with_context(|| {
                format!(
                    "dataset {name} has no trajectory {n}; available: {}",
                    records.keys().cloned().collect::<Vec<_>>().join(", ")
                )
            })
        })
        .collect()
}

/// Training trajectories of a directory written by `simulate` (or a real recording in the same
/// schema): `gt.csv` and one `imu-<name>.csv` per IMU; `--train` picks IMU names.
pub fn from_dir(dir: &Path, train: &[String]) -> Result<Vec<TrajectoryData>> {
    let gt_path = dir.join("gt.csv");
    let gt: Vec<PoseSample> =
        sim::io::read_poses(&gt_path).with_context(|| format!("reading {}", gt_path.display()))?;
    let mut names = Vec::new();
    for e in
        std::fs::read_dir(dir).with_context(|| format!("reading directory {}", dir.display()))?
    {
        let f = e?.file_name().to_string_lossy().into_owned();
        if let Some(n) = f.strip_prefix("imu-").and_then(|s| s.strip_suffix(".csv")) {
            if !n.ends_with("-ideal") && !n.ends_with("-increments") {
                names.push(n.to_string());
            }
        }
    }
    names.sort();
    if !train.is_empty() {
        for t in train {
            if !names.contains(t) {
                bail!(
                    "{}: no imu-{t}.csv; available IMUs: {}",
                    dir.display(),
                    names.join(", ")
                );
            }
        }
        names = train.to_vec();
    }
    if names.is_empty() {
        bail!("{}: no imu-<name>.csv files", dir.display());
    }
    names
        .iter()
        .map(|n| {
            let p = dir.join(format!("imu-{n}.csv"));
            let imu = sim::io::read_imu(&p).with_context(|| format!("reading {}", p.display()))?;
            // a real reference is off the IMU's epochs: put it onto them
            let (imu, gt) = super::disk::on_imu_epochs(&imu, &gt)
                .with_context(|| format!("{} against {}", gt_path.display(), p.display()))?;
            Ok(TrajectoryData::new(n.clone(), imu, gt)?)
        })
        .collect()
}

/// Training trajectories of a dataset folder (`dataset.toml`, as `simulate --dataset` writes
/// it): `--train` names trajectories, default the primary split's training set.
pub fn from_dataset_dir(dir: &Path, train: &[String]) -> Result<Vec<TrajectoryData>> {
    dataset_dir_records(dir, train)?
        .iter()
        .map(TrajectoryRecord::training_data)
        .collect()
}

/// The records of [`from_dataset_dir`]'s training trajectories.
pub fn dataset_dir_records(dir: &Path, train: &[String]) -> Result<Vec<TrajectoryRecord>> {
    let file = crate::dataset_dir::DatasetFile::read(dir)?;
    let names = if train.is_empty() {
        file.splits
            .first()
            .map(|s| s.train.clone())
            .with_context(|| {
                format!(
                    "{}: no split; name the trajectories with --train",
                    dir.display()
                )
            })?
    } else {
        train.to_vec()
    };
    super::disk::records_from_dir(dir, &file, &names)
}

/// The platform of a `--dataset` argument: a built-in dataset's, a dataset folder's, or the
/// AUV's (3D lengths) for a single run folder.
pub fn platform_of(path: &Path, name: &str) -> sim::datasets::Platform {
    if let Ok(ds) = sim::datasets::dataset(name) {
        return ds.platform;
    }
    match crate::dataset_dir::DatasetFile::read(path) {
        Ok(f) if f.platform == "robot" => sim::datasets::Platform::Robot,
        _ => sim::datasets::Platform::Auv,
    }
}
