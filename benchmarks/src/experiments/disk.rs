//! Trajectory records from a dataset folder on disk (`dataset.toml`, see
//! [`crate::dataset_dir`]): simulated data written by `simulate --dataset`, or a recording
//! brought into the same layout. A folder with `truth.csv` is scored against its noise-free
//! truth at the GT epochs (as `reproduce` scores); one without it (a real recording) against its
//! GT, with the path length from the GT with its noise inflation removed.

use super::data::{drift_inputs, plane_of_platform, truth_at_epochs, TrajectoryRecord};
use crate::dataset_dir::DatasetFile;
use anyhow::{Context, Result};
use baselines::metrics::{path_length_denoised, polyline_length};
use std::path::Path;

/// The records `names` of the dataset folder `dir`.
///
/// # Errors
/// A name that is not in `dataset.toml` (the message lists them), a file that does not read.
pub fn records_from_dir(
    dir: &Path,
    file: &DatasetFile,
    names: &[String],
) -> Result<Vec<TrajectoryRecord>> {
    let platform = file.platform()?;
    let plane = plane_of_platform(platform);
    names
        .iter()
        .map(|n| {
            let t = file.trajectory(n).with_context(|| {
                format!(
                    "{}: no trajectory {n}; available: {}",
                    dir.join(crate::dataset_dir::DATASET_FILE).display(),
                    file.names().join(", ")
                )
            })?;
            let run = dir.join(&t.dir);
            let read = |f: &str| {
                let p = run.join(f);
                sim::io::read_poses(&p).with_context(|| format!("reading {}", p.display()))
            };
            let gt = read("gt.csv")?;
            let imu_path = dir.join(&t.imu_file);
            let imu = sim::io::read_imu(&imu_path)
                .with_context(|| format!("reading {}", imu_path.display()))?;
            let (truth, truth_at_gt, d) = if run.join("truth.csv").is_file() {
                let truth = read("truth.csv")?;
                let at = truth_at_epochs(&truth, &gt);
                let d = polyline_length(&truth, plane);
                (truth, at, d)
            } else {
                (gt.clone(), gt.clone(), path_length_denoised(&gt, plane))
            };
            let duration = truth.last().map_or(0.0, |p| p.t) - truth.first().map_or(0.0, |p| p.t);
            // the error magnitudes of the closed-form drift reference, where the run says them
            let scenario = sim::Scenario::load(&run.join("scenario.toml")).ok();
            let drift = match &scenario {
                Some(s) => s
                    .imus()
                    .iter()
                    .find(|i| i.name == t.imu)
                    .map(|cfg| drift_inputs(&cfg.model, s, d, duration)),
                None => None,
            };
            Ok(TrajectoryRecord {
                name: t.name.clone(),
                scenario: format!("{}:{}", dir.display(), t.scenario),
                imu_name: t.imu.clone(),
                imu,
                gt,
                truth_at_gt,
                truth,
                path_length_m: d,
                plane,
                full_earth: t.earth_model == "full",
                drift: drift.unwrap_or_default(),
            })
        })
        .collect()
}
