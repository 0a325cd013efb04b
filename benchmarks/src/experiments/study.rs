//! The context of one `reproduce` run: profile, seed, simulated datasets and trained models,
//! each computed once and shared by the parts that need them.

use super::profile::Profile;
use super::results::TrainingRecord;
use crate::data::simulated::load_dataset;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use pidr::{ModelKind, PidrConfig, TrainedModel};
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

/// Shared state of one study run.
pub struct Study {
    /// The profile.
    pub profile: Profile,
    /// Master seed of the trainings (and the `{seed}` of outside methods).
    pub seed: u64,
    /// Monte Carlo run index of every simulated dataset.
    pub run: u64,
    /// Show progress bars.
    pub progress: bool,
    datasets: BTreeMap<String, Arc<BTreeMap<String, TrajectoryRecord>>>,
    models: BTreeMap<String, (Arc<TrainedModel>, TrainingRecord)>,
    windows: BTreeMap<String, (Arc<pidr::window::WindowModel>, TrainingRecord)>,
    /// Working folder of the outside methods (removed with the study) and their trained
    /// model folders by method and training set.
    external_root: Option<std::path::PathBuf>,
    external_models: BTreeMap<String, Result<std::path::PathBuf, String>>,
}

impl Drop for Study {
    fn drop(&mut self) {
        if let Some(root) = &self.external_root {
            let _ = std::fs::remove_dir_all(root);
        }
    }
}

impl Study {
    /// A new study.
    pub fn new(profile: Profile, run: u64, seed: u64, progress: bool) -> Self {
        Self {
            profile,
            seed,
            run,
            progress,
            datasets: BTreeMap::new(),
            models: BTreeMap::new(),
            windows: BTreeMap::new(),
            external_root: None,
            external_models: BTreeMap::new(),
        }
    }

    /// A fresh working folder for one outside-method command.
    ///
    /// # Errors
    /// I/O.
    pub fn external_work(&mut self, what: &str) -> Result<std::path::PathBuf> {
        if self.external_root.is_none() {
            self.external_root = Some(crate::methods::external::work_root()?);
        }
        let root = self.external_root.clone().unwrap_or_default();
        let n = std::fs::read_dir(&root).map_or(0, |d| d.count());
        let dir = root.join(format!(
            "{n:05}-{}",
            what.replace(|c: char| !c.is_ascii_alphanumeric(), "_")
        ));
        std::fs::create_dir_all(&dir)?;
        Ok(dir)
    }

    /// The model folder of outside method `ext` trained on `training` (trained once per
    /// study; a failure is kept and returned again).
    ///
    /// # Errors
    /// The training's failure, with the command's stderr lines.
    pub fn external_model(
        &mut self,
        ext: &crate::methods::external::External,
        training: &[TrajectoryRecord],
    ) -> Result<std::path::PathBuf> {
        let key = format!("{}|{}", ext.id, data_identity(training));
        if let Some(r) = self.external_models.get(&key) {
            return r.clone().map_err(|e| anyhow::anyhow!(e));
        }
        let work = self.external_work(&format!("train-{}", ext.id))?;
        let model = work.join("model");
        let r = ext
            .train(training, self.seed, &work, &model)
            .map(|()| model)
            .map_err(|e| format!("{e:#}"));
        self.external_models.insert(key, r.clone());
        r.map_err(|e| anyhow::anyhow!(e))
    }

    /// The trajectories of built-in dataset `name`, simulated once per study.
    ///
    /// # Errors
    /// Simulation failures.
    pub fn dataset(&mut self, name: &str) -> Result<Arc<BTreeMap<String, TrajectoryRecord>>> {
        if let Some(d) = self.datasets.get(name) {
            return Ok(d.clone());
        }
        let d = Arc::new(load_dataset(name, self.run)?);
        self.datasets.insert(name.to_string(), d.clone());
        Ok(d)
    }

    /// The records `names` of dataset `dataset`.
    ///
    /// # Errors
    /// A name that is not in the dataset.
    pub fn records(&mut self, dataset: &str, names: &[String]) -> Result<Vec<TrajectoryRecord>> {
        let d = self.dataset(dataset)?;
        names
            .iter()
            .map(|n| {
                d.get(n)
                    .cloned()
                    .with_context(|| format!("dataset {dataset} has no trajectory {n}"))
            })
            .collect()
    }

    /// Trains (or reuses) a network of `kind` with `config` on `training`; the cache key is
    /// the kind, each training trajectory's name, scenario, IMU and GT count, and the
    /// configuration.
    ///
    /// # Errors
    /// Training failures (NaN loss, bad data), naming the label.
    pub fn train(
        &mut self,
        label: &str,
        kind: ModelKind,
        config: &PidrConfig,
        training: &[TrajectoryRecord],
    ) -> Result<(Arc<TrainedModel>, TrainingRecord)> {
        let config = config.clone().with_seed(self.seed);
        let config_text = config.to_toml_string()?;
        let key = {
            let mut h = Sha256::new();
            h.update(format!(
                "{kind:?}|{}|{config_text}",
                data_identity(training)
            ));
            hex(&h.finalize())
        };
        if let Some((m, r)) = self.models.get(&key) {
            return Ok((m.clone(), r.clone()));
        }
        let data = training_data(training)?;
        let bar = self.bar(label, config.training().max_epochs() as u64);
        if !self.progress {
            eprintln!("training {label} ...");
        }
        let start = Instant::now();
        let (model, report) = pidr::train(&config, kind, &data, |e| {
            bar.set_position(e.epoch as u64 + 1);
            bar.set_message(format!(
                "loss {:.3e} (data {:.2e}, phys {:.2e}) lr {:.0e}",
                e.loss.total, e.loss.data, e.loss.physics, e.learning_rate
            ));
        })
        .with_context(|| format!("training {label}"))?;
        bar.finish_and_clear();
        let wall = start.elapsed().as_secs_f64();
        let record = TrainingRecord::new(
            label,
            report.steps,
            wall,
            format!("{:?}", report.stop),
            report
                .epochs
                .iter()
                .map(|e| [e.epoch as f64, e.loss.total, e.loss.data, e.loss.physics])
                .collect(),
        );
        if !self.progress {
            eprintln!(
                "trained {label}: {} steps in {wall:.1} s ({:.1} ms/step)",
                record.steps, record.ms_per_step
            );
        }
        let model = Arc::new(model);
        self.models.insert(key, (model.clone(), record.clone()));
        Ok((model, record))
    }

    /// Trains (or reuses) the windowed network of the profile's `[window]` section on
    /// `training`, seeded by the study's seed; the cache key is each training trajectory's
    /// name, scenario, IMU and GT count.
    ///
    /// # Errors
    /// Training failures, naming the label.
    pub fn train_window(
        &mut self,
        label: &str,
        training: &[TrajectoryRecord],
    ) -> Result<(Arc<pidr::window::WindowModel>, TrainingRecord)> {
        let config = self.profile.window.clone().with_seed(self.seed);
        let key = data_identity(training);
        if let Some((m, r)) = self.windows.get(&key) {
            return Ok((m.clone(), r.clone()));
        }
        let data = training_data(training)?;
        let bar = self.bar(label, config.epochs() as u64);
        if !self.progress {
            eprintln!("training {label} ...");
        }
        let start = Instant::now();
        let (model, report) = pidr::window::train_window(&config, &data, |e| {
            bar.set_position(e.epoch as u64 + 1);
            bar.set_message(format!(
                "loss {:.3e} (data {:.2e}, phys {:.2e})",
                e.total, e.data, e.physics
            ));
        })
        .with_context(|| format!("training {label}"))?;
        bar.finish_and_clear();
        let wall = start.elapsed().as_secs_f64();
        let record = TrainingRecord::new(
            label,
            report.steps,
            wall,
            "MaxEpochs".into(),
            report
                .epochs
                .iter()
                .map(|e| [e.epoch as f64, e.total, e.data, e.physics])
                .collect(),
        );
        if !self.progress {
            eprintln!(
                "trained {label}: {} steps in {wall:.1} s ({} labelled windows, {} physics pairs, variances calibrated on {} windows: scale {:.3?}, correlation time {:.2?} s)",
                record.steps, report.labelled, report.pairs, report.validation, report.variance_scale, report.correlation_time_s
            );
        }
        let model = Arc::new(model);
        self.windows.insert(key, (model.clone(), record.clone()));
        Ok((model, record))
    }

    fn bar(&self, label: &str, len: u64) -> ProgressBar {
        if !self.progress {
            return ProgressBar::hidden();
        }
        let bar = ProgressBar::new(len);
        bar.set_style(
            ProgressStyle::with_template(
                "{prefix:>28} [{bar:25}] epoch {pos}/{len} {elapsed_precise} eta {eta} {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> "),
        );
        bar.set_prefix(label.to_string());
        bar
    }
}

/// The identity of a training set: every record's name, scenario, IMU and GT count (a
/// trajectory name such as T1 is not unique across dataset variants).
fn data_identity(training: &[TrajectoryRecord]) -> String {
    training
        .iter()
        .map(|r| format!("{}@{}/{}#{}", r.name, r.scenario, r.imu_name, r.gt.len()))
        .collect::<Vec<_>>()
        .join(",")
}

/// The records as training data of the networks.
fn training_data(training: &[TrajectoryRecord]) -> Result<Vec<pidr::TrajectoryData>> {
    training.iter().map(|r| r.training_data()).collect()
}

/// Lower-case hex of bytes.
pub fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}
