//! Training of the windowed network: a Gaussian negative log-likelihood on the labelled
//! windows plus the strapdown physics loss on the pairs, AdamW, global-norm clipping, seeded.
//!
//! # Loss
//!
//! | term | formula (per row, averaged) |
//! |---|---|
//! | data, L_d | 1/2 sum_c ((y_c - mu_c)^2 e^(-s_c) + s_c), y = (v^b - m) / sd the normalised GT velocity, mu and s the network's mean and log-variance (s clamped to [-12, 8]) |
//! | physics, L_p | \|C_b v_b - C_a v_a - Delta v^n\|^2 / sigma_p^2, v = m + sd mu in m/s ([`super::examples`]) |
//! | total | lambda_d L_d + lambda_p L_p |
//!
//! A step's loss and gradient come from the host pass of `window::step` (register-tiled
//! products, hand-written backward pass, two fixed halves of the batch side by side); the
//! update is AdamW on the host (`window::adamw`, candle-nn's arithmetic).
//!
//! After the fit, the learned variances are calibrated on held-out windows (the last
//! `validation_fraction` of every training trajectory, not fitted): they are multiplied by
//! the mean of (y - mu)^2 e^(-s) there, so that on data the fit did not see they match the
//! errors on average (an NLL fit alone makes them as small as the training errors). The same
//! held-out windows, time-contiguous per trajectory, give the correlation time of each
//! component's normalised error ([`baselines::ekf::autocorrelation`]): the filters fuse the estimates
//! every `update_interval_s` and multiply their variance by max(1, T_int / dt_u), since the
//! windows overlap and a network's error persists from one window to the next.
//!
//! With `cross_fit`, the calibration's errors come instead from each training trajectory left
//! out of a fit on the others (one network per trajectory, its normalisation its own), and the
//! model is then fitted on all of them with nothing held out: the errors of a network on a
//! run it never saw, which a held-out tail of seen runs understates on unseen paths.
//!
//! Everything random (initial weights, batch order, physics pairs) comes from ChaCha8 streams
//! of the configuration's seed, and the products do not depend on the number of threads, so
//! one seed gives the same weights bit for bit on one thread or many.

use super::adamw::{clip, norm, HostAdamW};
use super::config::WindowConfig;
use super::examples::{build, Examples};
use super::model::{WindowModel, WindowNorm};
use super::step::{loss_and_gradient, Objective, TrainingSet, Workspace};
use crate::data::TrajectoryData;
use crate::error::{CandleContext, Error, Result};
use crate::mlp::{stream_rng, InferenceWeights, MlpShape};
use candle_core::{Device, Tensor};
use candle_nn::ParamsAdamW;
use rand::seq::SliceRandom;
use rand_chacha::ChaCha8Rng;

/// Outputs per row: mean (3) and log-variance (3) of the normalised body velocity.
pub const OUTPUT_DIM: usize = 6;
/// Clamp of the log-variance output.
pub const LOG_VARIANCE_RANGE: (f64, f64) = (-12.0, 8.0);
/// Global gradient norm cap.
pub const GRAD_CLIP_NORM: f64 = 1.0;
/// Random stream of the initial weights.
const STREAM_INIT: u64 = 21;
/// Random stream of the batch order.
const STREAM_BATCH: u64 = 22;

/// Mean losses of one epoch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowEpoch {
    /// Epoch (0-based).
    pub epoch: usize,
    /// Weighted total.
    pub total: f64,
    /// Data loss (Gaussian NLL, normalised units).
    pub data: f64,
    /// Physics loss.
    pub physics: f64,
}

/// What a training did.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowTraining {
    /// One row per epoch.
    pub epochs: Vec<WindowEpoch>,
    /// Optimisation steps.
    pub steps: u64,
    /// Labelled windows.
    pub labelled: usize,
    /// Physics pairs.
    pub pairs: usize,
    /// Held-out labelled windows (variance calibration).
    pub validation: usize,
    /// Factor on the learned variances per component: the mean normalised squared error on
    /// the held-out windows (1 without them).
    pub variance_scale: [f64; 3],
    /// Integrated autocorrelation time of each component's normalised error on the held-out
    /// windows \[s\] (0 without them).
    pub correlation_time_s: [f64; 3],
}

/// The losses of one optimisation step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WindowStepLoss {
    /// Global step (0-based).
    pub step: u64,
    /// Epoch it belongs to (0-based).
    pub epoch: usize,
    /// Labelled windows in the batch (the batch size but for an epoch's last batch).
    pub rows: usize,
    /// Physics pairs in the batch.
    pub pairs: usize,
    /// Weighted total.
    pub total: f64,
    /// Data loss.
    pub data: f64,
    /// Physics loss (0 without pairs).
    pub physics: f64,
}

/// The normalised examples on the host (the f32 cast of the inputs happens here).
fn training_set(ex: &Examples, norm: &WindowNorm) -> TrainingSet {
    let rows = |xs: &mut dyn Iterator<Item = &Vec<f64>>| -> Vec<f32> {
        xs.flat_map(|x| norm.normalise(x)).collect()
    };
    let flat = |f: &dyn Fn(&super::examples::PhysicsPair) -> &[f64]| -> Vec<f32> {
        ex.pairs
            .iter()
            .flat_map(|p| f(p).iter().map(|v| *v as f32))
            .collect()
    };
    TrainingSet {
        d: ex.layout.input_dim(),
        x: rows(&mut ex.labelled.iter().map(|l| &l.x)),
        y: ex
            .labelled
            .iter()
            .flat_map(|l| (0..3).map(|c| ((l.v_b[c] - norm.v_mean[c]) / norm.v_std[c]) as f32))
            .collect(),
        xa: rows(&mut ex.pairs.iter().map(|p| &p.x_a)),
        xb: rows(&mut ex.pairs.iter().map(|p| &p.x_b)),
        ca: flat(&|q| &q.c_a),
        cb: flat(&|q| &q.c_b),
        dv: flat(&|q| &q.dv_n),
        v_mean: norm.v_mean.map(|x| x as f32),
        v_std: norm.v_std.map(|x| x as f32),
    }
}

/// The network's shape for a layout of `input_dim` features.
pub fn shape_of(config: &WindowConfig, input_dim: usize) -> MlpShape {
    MlpShape {
        input_dim,
        hidden_width: config.hidden_width(),
        hidden_layers: config.hidden_layers(),
        output_dim: OUTPUT_DIM,
    }
}

/// A training in progress, one optimisation step at a time ([`train_window`] runs it for the
/// configured epochs; benchmarks time single steps).
pub struct WindowTrainer {
    config: WindowConfig,
    examples: Examples,
    norm: WindowNorm,
    set: TrainingSet,
    shape: MlpShape,
    params: Vec<f32>,
    grad: Vec<f32>,
    optimizer: HostAdamW,
    workspace: Workspace,
    rng: ChaCha8Rng,
    validation: Vec<usize>,
    order: Vec<u32>,
    pair_order: Vec<u32>,
    pair_batch: Vec<u32>,
    n_pairs: usize,
    use_physics: bool,
    epoch: usize,
    batch: usize,
    step: u64,
    sums: (f64, f64, f64),
    epochs: Vec<WindowEpoch>,
}

impl WindowTrainer {
    /// Builds the examples of `training`, the normalisation and the seeded initial weights.
    ///
    /// # Errors
    /// As [`build`]; [`Error::InvalidData`] when no labelled window is left for the fit.
    pub fn new(config: &WindowConfig, training: &[TrajectoryData]) -> Result<Self> {
        let examples = build(config, training)?;
        let norm = WindowNorm::fit(&examples)?;
        let set = training_set(&examples, &norm);
        let shape = shape_of(config, examples.layout.input_dim());
        let mut init_rng = stream_rng(config.seed(), STREAM_INIT);
        let params: Vec<f32> = {
            // MlpShape::init_params draws from its own stream of the seed; a distinct seed keeps
            // this network's weights apart from PiDR's at the same training seed
            use rand::Rng;
            let seed: u64 = init_rng.random();
            shape.init_params(seed).iter().map(|v| *v as f32).collect()
        };
        let optimizer = HostAdamW::new(
            shape.n_params(),
            ParamsAdamW {
                lr: config.learning_rate(),
                weight_decay: config.weight_decay(),
                ..ParamsAdamW::default()
            },
        );
        let validation = held_out(&examples, config.validation_fraction());
        let n_labelled = examples.labelled.len();
        let order: Vec<u32> = (0..n_labelled as u32)
            .filter(|i| !validation.contains(&(*i as usize)))
            .collect();
        if order.is_empty() {
            return Err(Error::InvalidData {
                trajectory: "training set".into(),
                reason: "no labelled window is left for the fit after the held-out part".into(),
            });
        }
        let n_pairs = examples.pairs.len();
        Ok(Self {
            config: config.clone(),
            grad: vec![0.0; shape.n_params()],
            use_physics: n_pairs > 0 && config.physics_weight() > 0.0,
            pair_order: (0..n_pairs as u32).collect(),
            pair_batch: Vec::new(),
            n_pairs,
            examples,
            norm,
            set,
            shape,
            params,
            optimizer,
            workspace: Workspace::default(),
            rng: stream_rng(config.seed(), STREAM_BATCH),
            validation,
            order,
            epoch: 0,
            batch: 0,
            step: 0,
            sums: (0.0, 0.0, 0.0),
            epochs: Vec::new(),
        })
    }

    /// Optimisation steps per epoch.
    pub fn steps_per_epoch(&self) -> usize {
        self.order.len().div_ceil(self.config.batch_size())
    }

    /// The epochs completed so far.
    pub fn epochs(&self) -> &[WindowEpoch] {
        &self.epochs
    }

    /// One optimisation step on the next batch (a new epoch reshuffles the order first; the
    /// last batch of an epoch records its mean losses in [`WindowTrainer::epochs`]).
    ///
    /// # Errors
    /// [`Error::NonFiniteLoss`] / [`Error::NonFiniteGradient`] when the optimisation
    /// diverges.
    pub fn step(&mut self) -> Result<WindowStepLoss> {
        if self.batch == 0 {
            self.order.shuffle(&mut self.rng);
            self.pair_order.shuffle(&mut self.rng);
            self.sums = (0.0, 0.0, 0.0);
        }
        let bs = self.config.batch_size();
        let (i, epoch, step) = (self.batch, self.epoch, self.step);
        let rows = &self.order[i * bs..((i + 1) * bs).min(self.order.len())];
        let n_rows = rows.len();
        self.pair_batch.clear();
        if self.use_physics {
            let pair_order = &self.pair_order;
            let n = self.n_pairs;
            self.pair_batch
                .extend((0..rows.len()).map(|j| pair_order[(i * bs + j) % n]));
        }
        let objective = Objective {
            data_weight: self.config.data_weight(),
            physics_weight: self.config.physics_weight(),
            physics_scale_mps: self.config.physics_scale_mps(),
        };
        let loss = loss_and_gradient(
            &self.shape,
            &self.params,
            &self.set,
            (rows, &self.pair_batch),
            &objective,
            &mut self.workspace,
            &mut self.grad,
        )?;
        if !loss.total.is_finite() {
            return Err(Error::NonFiniteLoss {
                step,
                epoch,
                term: "total",
                value: loss.total,
            });
        }
        let norm_g = norm(&self.grad);
        if !norm_g.is_finite() {
            return Err(Error::NonFiniteGradient {
                step,
                epoch,
                parameter: "global norm".into(),
            });
        }
        clip(&mut self.grad, norm_g, GRAD_CLIP_NORM);
        self.optimizer.step(&mut self.params, &self.grad);
        self.step += 1;
        self.sums.0 += loss.total;
        self.sums.1 += loss.data;
        self.sums.2 += loss.physics;
        self.batch += 1;
        if self.batch == self.steps_per_epoch() {
            let n = self.batch as f64;
            self.epochs.push(WindowEpoch {
                epoch,
                total: self.sums.0 / n,
                data: self.sums.1 / n,
                physics: self.sums.2 / n,
            });
            self.batch = 0;
            self.epoch += 1;
        }
        Ok(WindowStepLoss {
            step,
            epoch,
            rows: n_rows,
            pairs: self.pair_batch.len(),
            total: loss.total,
            data: loss.data,
            physics: loss.physics,
        })
    }

    /// Calibrates the learned variances on the held-out windows and returns the model.
    ///
    /// # Errors
    /// Candle errors.
    pub fn finish(self) -> Result<(WindowModel, WindowTraining)> {
        let weights = self.inference_weights()?;
        let mut residuals = Residuals::default();
        residuals
            .add(&weights, &self.set, &self.examples, &self.validation)
            .ctx("variance calibration")?;
        self.finish_with(weights, residuals.calibration())
    }

    /// The current weights for inference.
    fn inference_weights(&self) -> Result<InferenceWeights> {
        let params = Tensor::from_vec(self.params.clone(), self.shape.n_params(), &Device::Cpu)
            .ctx("parameters")?;
        InferenceWeights::from_params(self.shape, &params).ctx("weights")
    }

    /// The model of `weights` (this trainer's) with `calibration` (see
    /// [`WindowTrainer::finish`]).
    fn finish_with(
        self,
        weights: InferenceWeights,
        calibration: Calibration,
    ) -> Result<(WindowModel, WindowTraining)> {
        let Calibration {
            variance_scale,
            correlation_time_s,
        } = calibration;
        let report = WindowTraining {
            epochs: self.epochs,
            steps: self.step,
            labelled: self.examples.labelled.len() - self.validation.len(),
            pairs: self.n_pairs,
            validation: self.validation.len(),
            variance_scale,
            correlation_time_s,
        };
        Ok((
            WindowModel::from_parts(
                self.config,
                self.examples.layout,
                self.norm,
                weights,
                variance_scale,
            )
            .with_correlation_time_s(correlation_time_s),
            report,
        ))
    }
}

/// Trains the windowed network on `training`, calling `progress` after every epoch.
///
/// # Errors
/// As [`WindowTrainer::new`], [`WindowTrainer::step`] and [`WindowTrainer::finish`].
pub fn train_window(
    config: &WindowConfig,
    training: &[TrajectoryData],
    progress: impl FnMut(&WindowEpoch),
) -> Result<(WindowModel, WindowTraining)> {
    if config.cross_fit() {
        return train_cross_fitted(config, training, progress);
    }
    fit(config, training, progress)?.finish()
}

/// A trainer on `training` run for the configured epochs.
fn fit(
    config: &WindowConfig,
    training: &[TrajectoryData],
    mut progress: impl FnMut(&WindowEpoch),
) -> Result<WindowTrainer> {
    let mut trainer = WindowTrainer::new(config, training)?;
    for _ in 0..config.epochs() {
        for _ in 0..trainer.steps_per_epoch() {
            trainer.step()?;
        }
        if let Some(row) = trainer.epochs().last() {
            progress(row);
        }
    }
    Ok(trainer)
}

/// The cross-fitted training (module doc): one fit per left-out trajectory, then the model on
/// all of them with the left-out errors' calibration.
fn train_cross_fitted(
    config: &WindowConfig,
    training: &[TrajectoryData],
    progress: impl FnMut(&WindowEpoch),
) -> Result<(WindowModel, WindowTraining)> {
    if training.len() < 2 {
        return Err(Error::InvalidData {
            trajectory: format!("{} training trajectory", training.len()),
            reason:
                "window.cross_fit needs two or more training trajectories (one left out per fit)"
                    .into(),
        });
    }
    let inner = config.without_validation();
    let mut residuals = Residuals::default();
    for (i, left_out) in training.iter().enumerate() {
        let rest: Vec<TrajectoryData> = training
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i)
            .map(|(_, t)| t.clone())
            .collect();
        let trainer = fit(&inner, &rest, |_| {})?;
        let ex = build(&inner, std::slice::from_ref(left_out))?;
        let set = training_set(&ex, &trainer.norm);
        let all: Vec<usize> = (0..ex.labelled.len()).collect();
        residuals
            .add(&trainer.inference_weights()?, &set, &ex, &all)
            .ctx("cross-fitted calibration")?;
    }
    let trainer = fit(&inner, training, progress)?;
    let validation = residuals.count();
    let weights = trainer.inference_weights()?;
    let (model, mut report) = trainer.finish_with(weights, residuals.calibration())?;
    report.validation = validation;
    Ok((model, report))
}

/// Range of the variance calibration factor.
pub const VARIANCE_SCALE_RANGE: (f64, f64) = (1e-2, 1e4);

/// The held-out labelled windows: the last `fraction` of every trajectory's (time-contiguous;
/// the first held-out window shares up to one window length of IMU samples with the last
/// fitted one).
fn held_out(ex: &Examples, fraction: f64) -> Vec<usize> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < ex.labelled.len() {
        let n = ex.labelled[start].trajectory;
        let end = start
            + ex.labelled[start..]
                .iter()
                .take_while(|l| l.trajectory == n)
                .count();
        let k = ((end - start) as f64 * fraction).round() as usize;
        out.extend(end - k..end);
        start = end;
    }
    out
}

/// What the held-out windows say of the learned variances.
struct Calibration {
    /// Per component, the mean of (y - mu)^2 e^(-s), clamped to [`VARIANCE_SCALE_RANGE`]:
    /// the factor that makes the learned variances match the errors on data the fit did not
    /// see (1 without held-out windows).
    variance_scale: [f64; 3],
    /// Per component, the integrated autocorrelation time of the normalised error
    /// (y - mu) e^(-s/2), each trajectory's held-out windows a series, times their median
    /// spacing \[s\] (0 without held-out windows).
    correlation_time_s: [f64; 3],
}

/// The normalised errors (y - mu) e^(-s/2) a calibration is computed from: one series per
/// trajectory, in time order, and the spacing of consecutive windows.
#[derive(Default)]
struct Residuals {
    series: Vec<Vec<[f64; 3]>>,
    spacing: Vec<f64>,
}

impl Residuals {
    /// Adds the errors of `weights` on the labelled windows `indices` of `ex` (grouped by
    /// trajectory and in time order, as [`held_out`] gives), normalised as in `set`.
    fn add(
        &mut self,
        weights: &InferenceWeights,
        set: &TrainingSet,
        ex: &Examples,
        indices: &[usize],
    ) -> candle_core::Result<()> {
        if indices.is_empty() {
            return Ok(());
        }
        let d = set.d;
        let rows: Vec<f32> = indices
            .iter()
            .flat_map(|&i| set.x[i * d..(i + 1) * d].iter().copied())
            .collect();
        let out = weights.forward_rows(&rows, indices.len())?;
        let (lo, hi) = LOG_VARIANCE_RANGE;
        let mut last: Option<&super::examples::Labelled> = None;
        for (o, &i) in out.chunks_exact(OUTPUT_DIM).zip(indices) {
            let z: [f64; 3] = std::array::from_fn(|c| {
                let err = f64::from(set.y[3 * i + c]) - f64::from(o[c]);
                err * (-0.5 * f64::from(o[3 + c]).clamp(lo, hi)).exp()
            });
            let here = &ex.labelled[i];
            match (last, self.series.last_mut()) {
                (Some(prev), Some(s)) if prev.trajectory == here.trajectory => {
                    self.spacing.push(here.t - prev.t);
                    s.push(z);
                }
                _ => self.series.push(vec![z]),
            }
            last = Some(here);
        }
        Ok(())
    }

    /// Windows added.
    fn count(&self) -> usize {
        self.series.iter().map(Vec::len).sum()
    }

    /// Per component, the mean of z^2 clamped to [`VARIANCE_SCALE_RANGE`], and the integrated
    /// autocorrelation time of z (centred on its mean: a bias counts in the scale) times the
    /// median spacing; 1 and 0 without errors.
    fn calibration(&self) -> Calibration {
        let n = self.count();
        if n == 0 {
            return Calibration {
                variance_scale: [1.0; 3],
                correlation_time_s: [0.0; 3],
            };
        }
        let n = n as f64;
        let mut sum = [0.0f64; 3];
        for z in self.series.iter().flatten() {
            for (acc, z) in sum.iter_mut().zip(z) {
                *acc += z * z;
            }
        }
        let mut spacing = self.spacing.clone();
        spacing.sort_by(f64::total_cmp);
        let dt = spacing.get(spacing.len() / 2).copied().unwrap_or(0.0);
        let mean: [f64; 3] =
            std::array::from_fn(|c| self.series.iter().flatten().map(|z| z[c]).sum::<f64>() / n);
        Calibration {
            variance_scale: sum
                .map(|s| (s / n).clamp(VARIANCE_SCALE_RANGE.0, VARIANCE_SCALE_RANGE.1)),
            correlation_time_s: std::array::from_fn(|c| {
                dt * baselines::ekf::autocorrelation::integrated_correlation(
                    &self.series,
                    c,
                    mean[c],
                )
            }),
        }
    }
}
