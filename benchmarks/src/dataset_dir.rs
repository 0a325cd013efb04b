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
    /// The IMU's figures for the filters (an imported recording: estimated from its static
    /// window or taken from the map's preset); a simulated run's are in its `scenario.toml`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imu_figures: Option<ImuFiguresEntry>,
    /// What `import` found and did (an imported recording only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub import: Option<ImportFacts>,
    /// The reference's position noise, one sigma per axis \[m\] (an imported recording: its
    /// map's `reference.position_sigma_m`, e.g. about 0.1 for RTK); the filters start no
    /// more certain than it, and their NEES is taken against P plus it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference_sigma_m: Option<f64>,
    /// The prior of the water current of a recording that has none in a `scenario.toml` (a
    /// real AUV mission: its magnitude range, direction range, slow variation and its
    /// correlation time, the keys of a scenario's `[current]`, `sim::environment::current`);
    /// PiDR-window-EKF carries the current as states with it. A simulated run's is in its
    /// `scenario.toml`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub current: Option<sim::environment::CurrentSpec>,
}

/// The IMU figures of a recording, in the units of their names.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuFiguresEntry {
    /// Where the figures come from (the static window and how, or the preset).
    pub source: String,
    /// Accelerometer white-noise density (root mean square over the axes) [ug/sqrt(Hz)].
    pub accel_noise_density_ug_per_rthz: f64,
    /// Gyro white-noise density (root mean square over the axes) [deg/s/sqrt(Hz)].
    pub gyro_noise_density_deg_per_s_per_rthz: f64,
    /// Accelerometer turn-on bias sigma, one axis \[mg\]; absent where neither the log (a
    /// static window cannot tell a bias from a tilt) nor the preset gives one: a filter then
    /// keeps its configured initial accelerometer-bias sigma.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accel_turn_on_bias_mg: Option<f64>,
    /// Gyro turn-on bias sigma, one axis (after any calibration: what is left) [deg/s].
    pub gyro_turn_on_bias_deg_per_s: f64,
    /// Accelerometer white-noise density per sensor axis of the static window [ug/sqrt(Hz)].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub accel_noise_density_per_axis_ug_per_rthz: Option<[f64; 3]>,
    /// Gyro white-noise density per axis of the static window [deg/s/sqrt(Hz)].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gyro_noise_density_per_axis_deg_per_s_per_rthz: Option<[f64; 3]>,
}

impl ImuFiguresEntry {
    /// The figures in SI; an accelerometer turn-on bias the entry does not give is
    /// `configured_accel_bias` (the filter's own initial sigma) \[m/s^2\].
    pub fn to_si(&self, configured_accel_bias: f64) -> baselines::ekf::ImuFigures {
        use nav::units::{MICRO_G, MILLI_G};
        baselines::ekf::ImuFigures {
            accel_noise_density: self.accel_noise_density_ug_per_rthz * MICRO_G,
            gyro_noise_density: self.gyro_noise_density_deg_per_s_per_rthz.to_radians(),
            accel_turn_on_bias: self
                .accel_turn_on_bias_mg
                .map_or(configured_accel_bias, |b| b * MILLI_G),
            gyro_turn_on_bias: self.gyro_turn_on_bias_deg_per_s.to_radians(),
        }
    }

    /// `filter` matched to these figures ([`baselines::ekf::FilterParams::with_imu`]).
    ///
    /// # Errors
    /// A figure out of range (named).
    pub fn match_filter(
        &self,
        filter: baselines::ekf::FilterParams,
    ) -> baselines::Result<baselines::ekf::FilterParams> {
        let own = filter.initial_sigma().accel_bias();
        filter.with_imu(&self.to_si(own))
    }
}

/// What `import` found in a recording and did with it, every count and figure in the units of
/// its name.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportFacts {
    /// The vendor IMU log.
    pub imu_log: String,
    /// The reference log.
    pub reference_log: String,
    /// IMU packets with every accelerometer and gyro value exactly zero (dropped).
    pub zero_packets_dropped: usize,
    /// IMU rows with a value that is not a finite number (dropped).
    pub bad_packets_dropped: usize,
    /// IMU rows whose time repeats or steps back (dropped).
    pub time_glitch_packets_dropped: usize,
    /// File lines of the dropped rows (the first 20).
    pub dropped_lines: Vec<u64>,
    /// Packets missing from the packet counter's sequence (lost in transmission).
    pub lost_packets: usize,
    /// The longest run of lost packets.
    pub longest_gap_packets: usize,
    /// The longest interval between kept IMU samples \[s\].
    pub longest_gap_s: f64,
    /// The reference's time offset used: reference time + offset = IMU time \[s\].
    pub time_offset_s: f64,
    /// The first reference fix on the IMU clock, seconds from the first IMU sample.
    pub reference_start_s: f64,
    /// `map` (given in the map or by --offset) or `auto` (found from the data).
    pub time_offset_source: String,
    /// Auto alignment: correlation of the IMU yaw rate with the course rate at the offset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_offset_correlation: Option<f64>,
    /// Auto alignment: the runner-up peak's offset \[s\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_offset_runner_up_s: Option<f64>,
    /// Auto alignment: the runner-up peak's correlation.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time_offset_runner_up_correlation: Option<f64>,
    /// Reference rows dropped because they repeat the previous fix (a receiver logged faster
    /// than it fixes).
    pub reference_repeats_dropped: usize,
    /// Reference rows with a value that is not a number or a time that does not increase.
    pub reference_bad_rows_dropped: usize,
    /// Reference fixes kept although up to one IMU period outside the IMU log (interpolated at
    /// the log's first or last epoch).
    pub reference_fixes_clipped: usize,
    /// Reference fixes more than one IMU period outside the IMU log (dropped).
    pub reference_fixes_trimmed: usize,
    /// The static window on the IMU clock (seconds from the first IMU sample), if found.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub static_window_s: Option<[f64; 2]>,
    /// The gyro bias removed from every sample (body forward, right, down) [deg/s].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gyro_bias_removed_deg_per_s: Option<[f64; 3]>,
    /// Which GT fields came from the reference and which were derived, and how.
    pub gt_derived: String,
    /// Roll of the derived GT \[deg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll_deg: Option<f64>,
    /// Pitch of the derived GT \[deg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_deg: Option<f64>,
    /// Yaw of the derived GT at its first epoch \[deg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_yaw_deg: Option<f64>,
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
        for t in &file.trajectories {
            if let Some(c) = &t.current {
                c.check("current")
                    .with_context(|| format!("{}: trajectory {}", path.display(), t.name))?;
            }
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

#[cfg(test)]
mod tests {
    use super::*;

    const ENTRY: &str = r#"
name = "mission"
platform = "auv"
description = "a recording"
run = 0
splits = []

[[trajectories]]
name = "M1"
dir = "m1"
scenario = "imported"
scenario_seed = 0
imu = "dot"
imu_file = "m1/imu.csv"
lever_arm_m = [0.0, 0.0, 0.0]
mounting_deg = [0.0, 0.0, 0.0]
imu_rate_hz = 100.0
gt_rate_hz = 1.0
duration_s = 600.0
earth_model = "flat"
"#;

    #[test]
    fn a_recordings_current_prior_is_read_and_checked() {
        let dir = tempfile::tempdir().unwrap();
        let write = |extra: &str| {
            std::fs::write(dir.path().join(DATASET_FILE), format!("{ENTRY}{extra}")).unwrap();
        };
        write("");
        assert!(DatasetFile::read(dir.path()).unwrap().trajectories[0]
            .current
            .is_none());
        write("[trajectories.current]\nspeed_mps = [0.0, 0.2]\ncorrelation_time_s = 900.0\n");
        let c = DatasetFile::read(dir.path()).unwrap().trajectories[0]
            .current
            .clone()
            .unwrap();
        assert_eq!((c.speed_mps, c.correlation_time_s), ([0.0, 0.2], 900.0));
        let prior = crate::vocabulary::record::current_prior(&c);
        // E[m^2] / 2 per horizontal axis for a uniform direction: 0.04 / 3 / 2
        assert!((prior.mean_square_mps2[(0, 0)] - 0.04 / 6.0).abs() < 1e-12);
        write("[trajectories.current]\nspeed_mps = [0.3, 0.1]\n");
        let e = format!("{:#}", DatasetFile::read(dir.path()).unwrap_err());
        assert!(
            e.contains("trajectory M1")
                && e.contains("current.speed_mps")
                && e.contains("min <= max"),
            "{e}"
        );
    }
}
