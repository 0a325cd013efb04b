//! What a method is to the commands that run it: its row ([`MethodInfo`]: id, display
//! name, kind, settings table, colour, paper row, and the functions that run it on a split, on
//! one IMU file, train it and show its settings), the split it runs on, what it may ask of the
//! command running it ([`MethodContext`]), and what `train` hands it ([`TrainRequest`]).

use super::evaluation::Evaluation;
use super::record::TrajectoryRecord;
use anyhow::Result;
use nav::{ImuSample, PoseSample, Trajectory};
use reports::Rgb;
use sim::datasets::Platform;
use std::path::Path;
use std::sync::Arc;

/// What a method is, for the reader of a table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A classical navigator (INS, MoRPI, an aided filter).
    Baseline,
    /// A trained network, alone or fused in a filter.
    Learned,
    /// A trivial predictor every method must beat (`baselines::floors`).
    Floor,
    /// A profile's outside method, run as a command (see [`crate::methods::external`]).
    External,
}

impl Kind {
    /// The word shown in `--help` and the docs.
    pub fn label(self) -> &'static str {
        match self {
            Self::Baseline => "baseline",
            Self::Learned => "learned",
            Self::Floor => "floor",
            Self::External => "external",
        }
    }
}

/// What `pidr-bench train --method ID` fits and stores for `navigate --model`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fit {
    /// Nothing: the method runs from its configuration alone.
    Nothing,
    /// A network of this kind (checkpoint, loss curve, PiDR-EKF noise).
    Network(pidr::ModelKind),
    /// The MoRPI gain of this variant (`morpi.json`).
    MorpiGain(baselines::Method),
    /// The training runs' GT a floor is fitted on (`floor.json` and `floor-gt-*.csv`).
    FloorGt,
    /// The windowed network (`window.json`, `window.safetensors`).
    Window,
}

/// A training/test split a method runs on.
#[derive(Debug, Clone, Copy)]
pub struct Split<'a> {
    /// The dataset's name (labels of trainings).
    pub dataset: &'a str,
    /// Training records (their GT and IMU).
    pub train: &'a [TrajectoryRecord],
    /// Test records.
    pub test: &'a [TrajectoryRecord],
}

impl Split<'_> {
    /// The training trajectories' names joined by commas.
    pub fn train_names(&self) -> String {
        self.train
            .iter()
            .map(|r| r.name.as_str())
            .collect::<Vec<_>>()
            .join(",")
    }
}

/// What a method may ask of the command running it: the profile's settings and trained
/// networks (cached by the study, trained fresh by a sweep point).
pub trait MethodContext {
    /// The baselines configuration.
    fn baselines(&self) -> &baselines::BaselinesConfig;
    /// The PiDR-EKF configuration (the profile's `[pidr_ekf]`).
    fn pidr_ekf(&self) -> &pidr::PidrEkfConfig;
    /// A network of `kind` trained on `split.train` (the same one for every call with the
    /// same kind and split).
    ///
    /// # Errors
    /// Training failures.
    fn network(&mut self, kind: pidr::ModelKind, split: &Split) -> Result<Arc<pidr::TrainedModel>>;
    /// The windowed network trained on `split.train` (the same one for every call with the
    /// same split).
    ///
    /// # Errors
    /// Training failures.
    fn window(&mut self, split: &Split) -> Result<Arc<pidr::window::WindowModel>>;
}

/// One result per test record (a failure is that record's failed cell); the outer error is a
/// failure of the whole command (a training that failed).
pub type Cells = Result<Vec<Result<Evaluation>>>;

/// Runs a method on a split: fitted or trained on `split.train`, scored on `split.test`.
pub type RunFn = fn(&mut dyn MethodContext, &Split) -> Cells;

/// What `navigate` hands a method.
#[derive(Debug, Clone, Copy)]
pub struct NavigateInput<'a> {
    /// The method's id.
    pub id: &'a str,
    /// IMU samples from the first GT epoch on.
    pub imu: &'a [ImuSample],
    /// The initial state (the first GT sample, at the first IMU epoch).
    pub initial: &'a PoseSample,
    /// The whole GT file.
    pub gt: &'a [PoseSample],
    /// The `--config` file's text and path.
    pub config: Option<(&'a str, &'a Path)>,
    /// The `--model` directory.
    pub model: Option<&'a Path>,
}

/// Runs a method on one IMU file (`navigate`).
pub type NavigateFn = fn(&NavigateInput) -> Result<Trajectory>;

/// What `pidr-bench train` hands a method's [`TrainFn`]: the command line, checked.
#[derive(Debug, Clone, Copy)]
pub struct TrainRequest<'a> {
    /// The method's id.
    pub method: &'a str,
    /// `--dataset`: a built-in dataset's name, a dataset folder or a `simulate` run folder.
    pub dataset: &'a str,
    /// `--train`: trajectory (or IMU) names; empty for the dataset's primary split.
    pub train: &'a [String],
    /// `--run`: the Monte Carlo run of a built-in dataset.
    pub run: u64,
    /// `--seed`: the training's seed.
    pub seed: u64,
    /// `--config`: the method's configuration file.
    pub config: Option<&'a Path>,
    /// `--out`: the model directory (checked free before the training).
    pub out: &'a Path,
    /// `--force`: replace a model directory `train` wrote before.
    pub force: bool,
}

impl TrainRequest<'_> {
    /// The files the model is made from (the dataset and the config), for the manifest.
    pub fn inputs(&self) -> Vec<&Path> {
        let mut v = vec![Path::new(self.dataset)];
        v.extend(self.config);
        v
    }
}

/// Fits a method on a training set and stores the fit in `request.out`; returns the line
/// `train` prints.
pub type TrainFn = fn(&TrainRequest) -> Result<String>;

/// A built-in method.
#[derive(Debug, Clone, Copy)]
pub struct MethodInfo {
    /// Id: the word on the command line, in profiles, sweep specs and sweep results.
    pub id: &'static str,
    /// Display name: the tables' rows and the figures' legends.
    pub display: &'static str,
    /// Baseline, learned or floor.
    pub kind: Kind,
    /// One line for `--help`.
    pub summary: &'static str,
    /// The profile table holding its settings (`baselines.<id>` is the `[<id>]` table of a
    /// baselines config, which `navigate --config` also reads); `None` without settings.
    pub config_section: Option<&'static str>,
    /// Its colour in every figure.
    pub colour: Rgb,
    /// The paper's row name, where the paper reports it.
    pub paper_row: Option<&'static str>,
    /// Outputs one independent position per epoch (drawn as points, not a line).
    pub pointwise: bool,
    /// Whether it is a filter that reports a covariance (NEES and NIS, and the Monte Carlo
    /// consistency test of `reproduce --only consistency`).
    pub covariance: bool,
    /// The platforms whose study tables run it when a profile names no methods.
    pub platforms: &'static [Platform],
    /// What `train` stores for it.
    pub fit: Fit,
    /// Fits it for `train` and stores the fit (`None` with [`Fit::Nothing`]).
    pub train: Option<TrainFn>,
    /// Runs it on a split.
    pub run: RunFn,
    /// Runs it on one IMU file.
    pub navigate: NavigateFn,
    /// Its `--config` keys with their defaults (a valid config file), given its id.
    pub show_config: fn(&str) -> Result<String>,
}

impl MethodInfo {
    /// Whether the study runs it on `platform` by default.
    pub fn runs_on(&self, platform: Platform) -> bool {
        self.platforms.contains(&platform)
    }
}
