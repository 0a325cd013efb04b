//! The stored results of a study: plain serialisable data, written as `results/study.json` so
//! that `pidr-bench report` can re-render every table and figure without recomputing.

use crate::vocabulary::evaluation::Evaluation;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// Format version of `study.json`.
pub const RESULTS_VERSION: u32 = 2;

/// A train/test group of one part (a split, a cross-validation set, a protocol, a variant).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Group {
    /// Name (e.g. `Set 2`, `unseen path`).
    pub name: String,
    /// Training trajectories.
    pub train: Vec<String>,
    /// Test trajectories.
    pub test: Vec<String>,
    /// Scores.
    pub evaluations: Vec<Evaluation>,
    /// Runs in which a method could not work (shown as failures, never as numbers).
    #[serde(default)]
    pub failures: Vec<Failure>,
}

/// A method that could not run on a trajectory, with the reason.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Failure {
    /// Method display name.
    pub method: String,
    /// Trajectory name.
    pub trajectory: String,
    /// The whole error, cause chain included.
    pub reason: String,
    /// The innermost cause (what went wrong, without the where).
    pub cause: String,
}

impl Failure {
    /// The cause shortened for a table cell (at most about 48 characters, cut at a word).
    pub fn short(&self) -> String {
        let head = self.cause.split(": ").next().unwrap_or(&self.cause);
        if head.chars().count() <= 48 {
            return head.to_string();
        }
        let mut out = String::new();
        for w in head.split_whitespace() {
            if out.chars().count() + w.chars().count() > 46 {
                break;
            }
            if !out.is_empty() {
                out.push(' ');
            }
            out.push_str(w);
        }
        out.push_str(" ...");
        out
    }
}

impl Group {
    /// An empty group.
    pub fn new(name: impl Into<String>, train: Vec<String>, test: Vec<String>) -> Self {
        Self {
            name: name.into(),
            train,
            test,
            evaluations: Vec::new(),
            failures: Vec::new(),
        }
    }
    /// Keeps a score, or the failure that took its place (returned).
    pub fn record(
        &mut self,
        method: &str,
        trajectory: &str,
        r: anyhow::Result<Evaluation>,
    ) -> Option<&Failure> {
        match r {
            Ok(e) => {
                self.evaluations.push(e);
                None
            }
            Err(e) => {
                self.failures.push(Failure {
                    method: method.into(),
                    trajectory: trajectory.into(),
                    reason: crate::errors::error_text(&e),
                    cause: e.root_cause().to_string(),
                });
                self.failures.last()
            }
        }
    }
    /// The failure of `method` on `trajectory`, if it failed.
    pub fn failure(&self, method: &str, trajectory: &str) -> Option<&Failure> {
        self.failures
            .iter()
            .find(|f| f.method == method && f.trajectory == trajectory)
    }
    /// The evaluation of `method` on `trajectory`.
    pub fn get(&self, method: &str, trajectory: &str) -> Option<&Evaluation> {
        self.evaluations
            .iter()
            .find(|e| e.method == method && e.trajectory == trajectory)
    }
    /// Methods in first-seen order (scored ones, then failed ones).
    pub fn methods(&self) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        let seen = self
            .evaluations
            .iter()
            .map(|e| &e.method)
            .chain(self.failures.iter().map(|f| &f.method));
        for m in seen {
            if !v.contains(m) {
                v.push(m.clone());
            }
        }
        v
    }
}

/// One training run's summary and loss curve.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct TrainingRecord {
    /// Label (method, dataset, training set, variant).
    pub label: String,
    /// Optimisation steps.
    pub steps: u64,
    /// Epochs.
    pub epochs: usize,
    /// Wall time \[s\].
    pub wall_s: f64,
    /// Mean wall time per step \[ms\].
    pub ms_per_step: f64,
    /// Why it stopped.
    pub stop: String,
    /// (epoch, total, data, physics) per epoch.
    pub curve: Vec<[f64; 4]>,
}

impl TrainingRecord {
    /// The record of a training labelled `label` that took `steps` steps in `wall_s` seconds,
    /// stopped for `stop`, with its loss `curve`.
    pub fn new(label: &str, steps: u64, wall_s: f64, stop: String, curve: Vec<[f64; 4]>) -> Self {
        Self {
            label: label.to_string(),
            steps,
            epochs: curve.len(),
            wall_s,
            ms_per_step: if steps > 0 {
                1e3 * wall_s / steps as f64
            } else {
                0.0
            },
            stop,
            curve,
        }
    }
}

/// One part of the study.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct PartResults {
    /// Part id (`rosbot`, `auv`, `crossval`, `ablation`, `protocols`).
    pub part: String,
    /// Title.
    pub title: String,
    /// Dataset name.
    pub dataset: String,
    /// Groups.
    pub groups: Vec<Group>,
    /// Trainings done for this part.
    pub trainings: Vec<TrainingRecord>,
    /// Noise-free truth tracks (t, n, e, d), thinned, by trajectory.
    pub truth_tracks: BTreeMap<String, Vec<[f64; 4]>>,
    /// Closed-form INS reference curves (t, ATE sigma \[m\]) by trajectory.
    pub reference_curves: BTreeMap<String, Vec<[f64; 2]>>,
    /// Failures and remarks (a method that could not run on a trajectory, and why).
    pub notes: Vec<String>,
    /// Wall time of the part \[s\].
    pub wall_s: f64,
    /// `robot` or `auv` where the part is about one platform of a dataset folder (the
    /// benchmark); absent for the study's parts, whose platform follows from their names.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub platform: Option<String>,
    /// The Monte Carlo consistency test (part `consistency` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub monte_carlo: Option<super::consistency::MonteCarlo>,
}

/// The whole study.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct StudyResults {
    /// Format version.
    pub version: u32,
    /// Crate version that produced it.
    pub crate_version: String,
    /// Profile name.
    pub profile: String,
    /// Profile description.
    pub profile_description: String,
    /// SHA-256 of the profile text.
    pub profile_sha256: String,
    /// Master seed of the trainings.
    pub seed: u64,
    /// Monte Carlo run index of every dataset (absent in results written before `--run`
    /// existed, when `--seed` was both: read as the seed).
    #[serde(default)]
    pub run: Option<u64>,
    /// The parts run.
    pub parts: Vec<PartResults>,
    /// Wall time \[s\].
    pub wall_s: f64,
}

impl StudyResults {
    /// The part called `name`.
    pub fn part(&self, name: &str) -> Option<&PartResults> {
        self.parts.iter().find(|p| p.part == name)
    }
}
