//! A dataset on disk: a folder of run folders (one per trajectory, as `simulate` writes them)
//! described by `dataset.toml` (platform, run, trajectories with their IMU files, mountings
//! and rates, train/test splits). `simulate --dataset` writes it; `train --dataset DIR` reads
//! it.
//!
//! ```toml
//! name = "auv"
//! platform = "auv"            # robot | auv
//! description = "..."
//! run = 1                     # the Monte Carlo run index of every scenario
//!
//! [[trajectories]]
//! name = "T10"
//! dir = "T10"                 # truth.csv, gt.csv, imu-ins.csv, scenario.toml, manifest.json
//! scenario = "auv-t10"
//! scenario_seed = 210
//! imu = "ins"
//! imu_file = "T10/imu-ins.csv"
//! lever_arm_m = [0.0, 0.0, 0.0]
//! mounting_deg = [0.0, 0.0, 0.0]
//! imu_rate_hz = 100.0
//! gt_rate_hz = 1.0
//! duration_s = 396.0
//! earth_model = "full"
//!
//! [[splits]]
//! name = "set-1"
//! train = ["T1", "T2", "T3", "T5", "T6", "T7", "T8"]
//! test = ["T10", "T11", "T13"]
//! ```

use anyhow::{bail, Context, Result};
use std::path::Path;

/// The description file of a dataset folder.
pub const DATASET_FILE: &str = "dataset.toml";

/// The `dataset.toml` of a dataset folder.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DatasetFile {
    /// Dataset name.
    pub name: String,
    /// `robot` or `auv`.
    pub platform: String,
    /// What it stands in for.
    pub description: String,
    /// The Monte Carlo run index of every scenario (`reproduce --run`; 0 for an imported
    /// recording). Files written before the field was renamed call it `seed`.
    #[serde(alias = "seed")]
    pub run: u64,
    /// One entry per trajectory.
    pub trajectories: Vec<TrajectoryEntry>,
    /// Train/test splits (trajectory names); the first is the primary split.
    pub splits: Vec<SplitEntry>,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
/// One trajectory of a dataset folder.
pub struct TrajectoryEntry {
    /// Trajectory name as in the tables.
    pub name: String,
    /// Folder of the run (truth.csv, gt.csv, the IMU's files, scenario.toml, manifest.json).
    pub dir: String,
    /// Built-in scenario it was simulated from.
    pub scenario: String,
    /// The scenario's master seed.
    pub scenario_seed: u64,
    /// IMU name within the scenario.
    pub imu: String,
    /// Rate-sample file of the IMU, relative to the dataset folder.
    pub imu_file: String,
    /// Lever arm from the body reference point, body axes \[m\].
    pub lever_arm_m: [f64; 3],
    /// Mounting rotation roll, pitch, yaw of the IMU axes on the body \[deg\].
    pub mounting_deg: [f64; 3],
    /// IMU rate \[Hz\].
    pub imu_rate_hz: f64,
    /// GT rate \[Hz\].
    pub gt_rate_hz: f64,
    /// Duration \[s\].
    pub duration_s: f64,
    /// Earth model of the simulation (`flat` or `full`).
    pub earth_model: String,
}

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
/// One train/test split (trajectory names).
pub struct SplitEntry {
    /// Split name.
    pub name: String,
    /// Training trajectories.
    pub train: Vec<String>,
    /// Test trajectories.
    pub test: Vec<String>,
}

impl DatasetFile {
    /// Reads `dir/dataset.toml`.
    ///
    /// # Errors
    /// A missing or unreadable file, or one that does not parse (the message names the file,
    /// line and field).
    pub fn read(dir: &Path) -> Result<Self> {
        let path = dir.join(DATASET_FILE);
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("reading {}", path.display()))?;
        let file: Self =
            toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        if file.platform != "robot" && file.platform != "auv" {
            bail!(
                "{}: platform = '{}': allowed values are robot, auv",
                path.display(),
                file.platform
            );
        }
        Ok(file)
    }

    /// The platform.
    ///
    /// # Errors
    /// A platform other than `robot` or `auv`.
    pub fn platform(&self) -> Result<sim::datasets::Platform> {
        match self.platform.as_str() {
            "robot" => Ok(sim::datasets::Platform::Robot),
            "auv" => Ok(sim::datasets::Platform::Auv),
            other => bail!("platform = '{other}': allowed values are robot, auv"),
        }
    }

    /// The trajectory called `name`.
    pub fn trajectory(&self, name: &str) -> Option<&TrajectoryEntry> {
        self.trajectories.iter().find(|t| t.name == name)
    }

    /// The trajectory names, in file order.
    pub fn names(&self) -> Vec<String> {
        self.trajectories.iter().map(|t| t.name.clone()).collect()
    }
}
