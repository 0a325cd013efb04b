//! The run directory, written atomically.

use super::{write_imu, write_increments, write_poses};
use crate::scenario::Scenario;
use crate::simulate::SimulationOutput;
use crate::{Error, Result};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The `manifest.json` of a run directory.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Scenario name.
    pub scenario: String,
    /// Master seed.
    pub seed: u64,
    /// Monte Carlo run index.
    pub run: u64,
    /// SHA-256 of `scenario.toml` (lower-case hex).
    pub scenario_sha256: String,
    /// Version of the `sim` crate that wrote the run.
    pub crate_version: String,
    /// `flat` or `full`.
    pub earth_model: String,
    /// IMU rate \[Hz\].
    pub imu_rate_hz: f64,
    /// Ground-truth rate \[Hz\].
    pub gt_rate_hz: f64,
    /// The files of the directory.
    pub files: Vec<String>,
}

fn io_err(path: &Path) -> impl Fn(std::io::Error) -> Error + '_ {
    move |source| Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn write_contents(
    dir: &Path,
    out: &SimulationOutput,
    scenario: &Scenario,
    ideal: bool,
) -> Result<Vec<String>> {
    let mut files = Vec::new();
    let full = out.earth.is_full();
    let mut put = |name: String| {
        let p = dir.join(&name);
        files.push(name);
        p
    };
    write_poses(&put("truth.csv".into()), &out.truth_trajectory(), full)?;
    write_poses(&put("gt.csv".into()), &out.gt, full)?;
    for imu in &out.imus {
        write_imu(&put(format!("imu-{}.csv", imu.name)), &imu.rates)?;
        write_increments(
            &put(format!("imu-{}-increments.csv", imu.name)),
            &imu.increments,
        )?;
        if ideal {
            write_imu(
                &put(format!("imu-{}-ideal.csv", imu.name)),
                &imu.ideal_rates,
            )?;
            write_increments(
                &put(format!("imu-{}-ideal-increments.csv", imu.name)),
                &imu.ideal_increments,
            )?;
        }
    }
    let toml = scenario.to_toml()?;
    let p = put("scenario.toml".into());
    std::fs::write(&p, &toml).map_err(io_err(&p))?;
    files.push("manifest.json".into());
    let manifest = Manifest {
        scenario: out.scenario.clone(),
        seed: out.seed,
        run: out.run,
        scenario_sha256: scenario.sha256()?,
        crate_version: env!("CARGO_PKG_VERSION").into(),
        earth_model: if full { "full" } else { "flat" }.into(),
        imu_rate_hz: scenario.imu_rate_hz(),
        gt_rate_hz: scenario.ground_truth().rate_hz,
        files: files.clone(),
    };
    let p = dir.join("manifest.json");
    let json = serde_json::to_string_pretty(&manifest).map_err(|e| Error::Io {
        path: p.clone(),
        source: std::io::Error::other(e),
    })?;
    std::fs::write(&p, json + "\n").map_err(io_err(&p))?;
    Ok(files)
}

/// Writes a run into `dir`: `truth.csv`, `gt.csv`, per IMU `imu-<name>.csv` and
/// `imu-<name>-increments.csv` (with `ideal`, also `imu-<name>-ideal.csv` and
/// `imu-<name>-ideal-increments.csv`), the resolved `scenario.toml` and `manifest.json`.
///
/// Atomic: everything is written into a hidden temporary sibling directory that is renamed to
/// `dir` at the end; on failure it is removed and `dir` is untouched, so no partial output
/// directory is ever left. `dir` must not exist or be empty: a run is never written over
/// files, so nothing of anyone else's can be lost.
///
/// # Errors
/// [`Error::InvalidParameter`] if `out` is not a run of `scenario`, `dir` has no file name or
/// `dir` is a non-empty directory;
/// [`Error::Io`] naming the file that could not be written.
pub fn write_run(
    dir: &Path,
    out: &SimulationOutput,
    scenario: &Scenario,
    ideal: bool,
) -> Result<()> {
    if out.scenario != scenario.name() || out.seed != scenario.seed() {
        return Err(crate::validate::invalid(
            "output",
            format!("{} (seed {})", out.scenario, out.seed),
            &format!(
                "a run of scenario {} with seed {}",
                scenario.name(),
                scenario.seed()
            ),
        ));
    }
    let name = dir
        .file_name()
        .ok_or_else(|| {
            crate::validate::invalid("dir", dir.display(), "a path ending in a directory name")
        })?
        .to_string_lossy()
        .to_string();
    let parent: PathBuf = match dir.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    if dir.exists() {
        let empty = std::fs::read_dir(dir)
            .map_err(io_err(dir))?
            .next()
            .is_none();
        if !empty {
            return Err(crate::validate::invalid(
                "dir",
                dir.display(),
                "a directory that does not exist yet or is empty (a run is never written over other files)",
            ));
        }
    }
    let tmp = super::atomic::temp_sibling(&parent.join(&name));
    std::fs::create_dir(&tmp).map_err(io_err(&tmp))?;
    if let Err(e) = write_contents(&tmp, out, scenario, ideal) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    // an empty directory is replaced by the finished one; anything else is refused above
    if let Err(e) = super::atomic::publish_dir(&tmp, dir) {
        let _ = std::fs::remove_dir_all(&tmp);
        return Err(e);
    }
    Ok(())
}
