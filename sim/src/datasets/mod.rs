//! Built-in datasets standing in for the paper's, reproducible from their seeds.
//!
//! | dataset | scenarios | trajectories | stands in for |
//! |---|---|---|---|
//! | `rosbot` | `rosbot-circle`, `rosbot-rect` | R1-R3 (circle; IMUs `dot-a`, `dot-b`, `dot-c`), R4-R6 (rectangle) | the ROSbot XL sessions with Xsens DOT IMUs: one run seen by three IMUs (the paper protocol) |
//! | `rosbot-reruns` | as `rosbot` for R1, R4; `rosbot-circle-run2`, `-run3`, `rosbot-rect-run2`, `-run3` for the others | R1-R6 | the same sessions if R2/R3 and R5/R6 were separate runs of the nominal path |
//! | `auv` | `auv-t01` .. `auv-t13` | T1-T13 | the Snapir AUV missions: varied shapes, speeds through the water from the paper's path lengths, water current and speed variation drawn per run |
//! | `auv-template` | `auv-template-t01` .. `-t13` | T1-T13 | missions that all fly one survey pattern from one launch point (the structure a map from time to position needs) |
//!
//! Small scenarios for tests and examples: `static` (at rest, full Earth model, 60 s) and
//! `snake` (MoRPI-like weave, flat model, 60 s). [`names`] lists every built-in scenario and
//! [`scenario`] returns one, validated; [`dataset`] returns a dataset's trajectory list (each
//! a scenario and the IMU that records it) and its train/test splits.
//!
//! The error levels of the dataset IMUs (turn-on biases in particular) are set so that a plain
//! INS started from the first ground-truth sample lands on the scale of the paper's INS rows
//! (2D INS about 8 m PRMSE on the robot, 3D INS about 500 m on the AUV); see the `rosbot` and
//! `auv` modules and `examples/ins_calibration.rs`, which prints the INS PRMSE per trajectory.

mod auv;
mod auv_template;
mod rosbot;
mod small;

use crate::scenario::{Scenario, ScenarioSpec};
use crate::{Error, Result};

/// One trajectory of a dataset: a scenario recorded by one of its IMUs.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DatasetTrajectory {
    /// Trajectory name as in the paper (R1, T10, ...).
    pub name: String,
    /// Built-in scenario name.
    pub scenario: String,
    /// IMU name within the scenario.
    pub imu: String,
}

/// The platform a dataset records: it decides the mechanization and the error plane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    /// A ground robot: planar motion, horizontal errors, 2D INS.
    Robot,
    /// An AUV: 3D motion, 3D errors, 3D INS on the full Earth model.
    Auv,
}

/// A train/test split of a dataset (trajectory names).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Split {
    /// Split name.
    pub name: String,
    /// Training trajectories.
    pub train: Vec<String>,
    /// Test trajectories.
    pub test: Vec<String>,
}

/// A built-in dataset.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Dataset {
    /// Name.
    pub name: String,
    /// The platform.
    pub platform: Platform,
    /// What it stands in for.
    pub description: String,
    /// The trajectories.
    pub trajectories: Vec<DatasetTrajectory>,
    /// Train/test splits; the first is the paper's primary split.
    pub splits: Vec<Split>,
}

impl Dataset {
    /// The trajectory called `name`.
    pub fn trajectory(&self, name: &str) -> Option<&DatasetTrajectory> {
        self.trajectories.iter().find(|t| t.name == name)
    }
}

/// Names of the built-in scenarios.
pub fn names() -> Vec<String> {
    let mut v = vec!["static".to_string(), "snake".to_string()];
    v.extend(rosbot::scenario_names().iter().map(|s| s.to_string()));
    v.extend(auv::scenario_names());
    v.extend(auv_template::scenario_names());
    v
}

/// Names of the built-in datasets.
pub fn dataset_names() -> Vec<&'static str> {
    vec!["rosbot", "rosbot-reruns", "auv", "auv-template"]
}

/// The spec of built-in scenario `name`.
///
/// # Errors
/// [`Error::UnknownName`] listing the available names.
pub fn scenario_spec(name: &str) -> Result<ScenarioSpec> {
    if let Some(s) = small::spec(name)? {
        return Ok(s);
    }
    if let Some(s) = rosbot::spec(name)? {
        return Ok(s);
    }
    if let Some(s) = auv::spec(name)? {
        return Ok(s);
    }
    if let Some(s) = auv_template::spec(name)? {
        return Ok(s);
    }
    Err(Error::UnknownName {
        kind: "scenario".into(),
        name: name.into(),
        available: names().join(", "),
    })
}

/// The validated built-in scenario `name`.
///
/// # Errors
/// [`Error::UnknownName`] listing the available names.
pub fn scenario(name: &str) -> Result<Scenario> {
    let spec = scenario_spec(name)?;
    Scenario::from_spec(&spec, &format!("<built-in {name}>"))
}

/// The built-in dataset `name` (one of [`dataset_names`]).
///
/// # Errors
/// [`Error::UnknownName`] listing the available datasets.
pub fn dataset(name: &str) -> Result<Dataset> {
    match name {
        "rosbot" => Ok(rosbot::dataset()),
        "rosbot-reruns" => Ok(rosbot::reruns_dataset()),
        "auv" => Ok(auv::dataset()),
        "auv-template" => Ok(auv_template::dataset()),
        _ => Err(Error::UnknownName {
            kind: "dataset".into(),
            name: name.into(),
            available: dataset_names().join(", "),
        }),
    }
}

/// An error-spec override table from TOML text (built-in data; a failure is a bug reported as
/// an error, not a panic).
fn table(text: &str, what: &str) -> Result<toml::Table> {
    text.parse::<toml::Table>().map_err(|e| Error::Toml {
        path: format!("<built-in {what}>"),
        message: e.to_string(),
    })
}
