//! A trained windowed network: normalisation, weights, inference at chosen IMU epochs, and
//! its checkpoint (`window.safetensors` with the flat parameters, `window.json` with the
//! configuration, the feature layout's rate, the normalisation and the weights' SHA-256).

use super::config::{WindowConfig, WindowSpec};
use super::examples::Examples;
use super::features::{Increments, Scratch, WindowLayout};
use super::train::shape_of;
use crate::error::{CandleContext, Error, Result};
use crate::mlp::InferenceWeights;
use candle_core::{Device, Tensor};
use nav::ImuSample;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

/// Weights file of a window checkpoint.
pub const WEIGHTS_FILE: &str = "window.safetensors";
/// Metadata file of a window checkpoint.
pub const META_FILE: &str = "window.json";
/// Format tag of the metadata.
pub const FORMAT: &str = "pidr-bench window network v1";
/// Floor of a feature's standard deviation in the normalisation.
const FEATURE_STD_FLOOR: f64 = 1e-6;
/// Floor of a velocity component's standard deviation in the normalisation [m/s].
const VELOCITY_STD_FLOOR_MPS: f64 = 0.01;

/// Input and output normalisation, fitted on the labelled training windows.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WindowNorm {
    /// Feature means.
    pub x_mean: Vec<f64>,
    /// Feature standard deviations (floored at 1e-6).
    pub x_std: Vec<f64>,
    /// Body-velocity means [m/s].
    pub v_mean: [f64; 3],
    /// Body-velocity standard deviations [m/s] (floored at 0.01 m/s).
    pub v_std: [f64; 3],
}

impl WindowNorm {
    /// Fits the normalisation on the labelled windows of `ex`.
    ///
    /// # Errors
    /// [`Error::InvalidData`] without labelled windows.
    pub fn fit(ex: &Examples) -> Result<Self> {
        let n = ex.labelled.len();
        if n == 0 {
            return Err(Error::InvalidData {
                trajectory: "training set".into(),
                reason: "no labelled windows".into(),
            });
        }
        let d = ex.layout.input_dim();
        let mut x_mean = vec![0.0; d];
        let mut x_sq = vec![0.0; d];
        let mut v_mean = [0.0; 3];
        let mut v_sq = [0.0; 3];
        for l in &ex.labelled {
            for (j, x) in l.x.iter().enumerate() {
                x_mean[j] += x;
                x_sq[j] += x * x;
            }
            for c in 0..3 {
                v_mean[c] += l.v_b[c];
                v_sq[c] += l.v_b[c] * l.v_b[c];
            }
        }
        let nf = n as f64;
        let std =
            |s: f64, sq: f64, floor: f64| ((sq / nf - (s / nf).powi(2)).max(0.0)).sqrt().max(floor);
        let x_std = (0..d)
            .map(|j| std(x_mean[j], x_sq[j], FEATURE_STD_FLOOR))
            .collect();
        let v_std = std::array::from_fn(|c| std(v_mean[c], v_sq[c], VELOCITY_STD_FLOOR_MPS));
        Ok(Self {
            x_mean: x_mean.iter().map(|s| s / nf).collect(),
            x_std,
            v_mean: v_mean.map(|s| s / nf),
            v_std,
        })
    }

    /// One feature row, normalised, as f32.
    pub fn normalise<'a>(&'a self, x: &'a [f64]) -> impl Iterator<Item = f32> + 'a {
        x.iter()
            .zip(self.x_mean.iter().zip(&self.x_std))
            .map(|(v, (m, s))| ((v - m) / s) as f32)
    }
}

/// The network's estimate at one IMU epoch.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityEstimate {
    /// IMU sample index (the window's last sample).
    pub index: usize,
    /// Time \[s\].
    pub t: f64,
    /// Body-frame velocity [m/s].
    pub v_b: [f64; 3],
    /// Its variance per component [m^2/s^2].
    pub variance: [f64; 3],
}

/// A trained windowed network.
#[derive(Clone, Debug)]
pub struct WindowModel {
    config: WindowConfig,
    layout: WindowLayout,
    norm: WindowNorm,
    weights: InferenceWeights,
    variance_scale: [f64; 3],
    correlation_time_s: [f64; 3],
}

#[derive(Serialize, Deserialize)]
struct Meta {
    format: String,
    config: WindowSpec,
    seed: u64,
    rate_hz: f64,
    normalisation: WindowNorm,
    variance_scale: [f64; 3],
    /// Absent in checkpoints written before it was measured: 0 (no correlation factor).
    #[serde(default)]
    correlation_time_s: [f64; 3],
    weights_sha256: String,
}

fn io(path: &Path, source: std::io::Error) -> Error {
    Error::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl WindowModel {
    /// Assembles a model from its parts (the trainer's output).
    pub fn from_parts(
        config: WindowConfig,
        layout: WindowLayout,
        norm: WindowNorm,
        weights: InferenceWeights,
        variance_scale: [f64; 3],
    ) -> Self {
        Self {
            config,
            layout,
            norm,
            weights,
            variance_scale,
            correlation_time_s: [0.0; 3],
        }
    }

    /// The model with the correlation time of its calibrated error per component \[s\]
    /// ([`super::train`]; 0: not measured).
    pub fn with_correlation_time_s(mut self, correlation_time_s: [f64; 3]) -> Self {
        self.correlation_time_s = correlation_time_s;
        self
    }

    /// The calibration factor on the learned variances ([`super::train`]).
    pub fn variance_scale(&self) -> [f64; 3] {
        self.variance_scale
    }

    /// The correlation time of the calibrated error per component \[s\] (0: not measured).
    pub fn correlation_time_s(&self) -> [f64; 3] {
        self.correlation_time_s
    }

    /// The factor on the estimates' variances when a filter fuses them every
    /// `update_interval_s` of the configuration: max(1, T_int / dt_u) per component
    /// ([`baselines::ekf::autocorrelation::correlation_factor`]); 1 with the configuration's
    /// `correlation_factor` off.
    pub fn correlation_factor(&self) -> [f64; 3] {
        if !self.config.correlation_factor() {
            return [1.0; 3];
        }
        let dt_u = self.config.update_interval_s();
        self.correlation_time_s
            .map(|t| baselines::ekf::autocorrelation::correlation_factor(t, dt_u))
    }

    /// The configuration it was trained with.
    pub fn config(&self) -> &WindowConfig {
        &self.config
    }
    /// The feature layout.
    pub fn layout(&self) -> &WindowLayout {
        &self.layout
    }
    /// The normalisation.
    pub fn normalisation(&self) -> &WindowNorm {
        &self.norm
    }

    /// The estimates at the IMU samples `ends` (each the last sample of a full window).
    ///
    /// # Errors
    /// [`Error::InvalidData`] for an IMU stream at another rate than the training data (more
    /// than 1 %) or an end without a full window; candle errors.
    pub fn predict_at(&self, imu: &[ImuSample], ends: &[usize]) -> Result<Vec<VelocityEstimate>> {
        if ends.is_empty() {
            return Ok(Vec::new());
        }
        let rate = super::examples::rate_of(imu, "IMU stream")?;
        if (rate / self.layout.rate_hz() - 1.0).abs() > 0.01 {
            return Err(Error::InvalidData {
                trajectory: "IMU stream".into(),
                reason: format!(
                    "IMU rate {rate:.3} Hz, the window network was trained at {:.3} Hz",
                    self.layout.rate_hz()
                ),
            });
        }
        // the rotation increments of the stretch the windows cover, computed once
        let first = ends
            .iter()
            .min()
            .map_or(0, |&k| (k + 1).saturating_sub(self.layout.samples()));
        let last = ends.iter().max().map_or(0, |&k| k + 1);
        let inc = Increments::of(imu, first..last);
        let features: Vec<Vec<f64>> = {
            use rayon::prelude::*;
            ends.par_iter()
                .map_init(Scratch::default, |scratch, &k| {
                    self.layout.features_with(imu, k, &inc, scratch)
                })
                .collect::<Result<_>>()?
        };
        let mut rows = Vec::with_capacity(ends.len() * self.layout.input_dim());
        for x in &features {
            rows.extend(self.norm.normalise(x));
        }
        let out = self
            .weights
            .forward_rows(&rows, ends.len())
            .ctx("window inference")?;
        let (lo, hi) = super::train::LOG_VARIANCE_RANGE;
        Ok(ends
            .iter()
            .zip(out.chunks_exact(super::train::OUTPUT_DIM))
            .map(|(&k, o)| {
                let n = &self.norm;
                VelocityEstimate {
                    index: k,
                    t: imu[k].t,
                    v_b: std::array::from_fn(|c| n.v_mean[c] + n.v_std[c] * f64::from(o[c])),
                    variance: std::array::from_fn(|c| {
                        self.variance_scale[c]
                            * n.v_std[c].powi(2)
                            * f64::from(o[3 + c]).clamp(lo, hi).exp()
                    }),
                }
            })
            .collect())
    }

    /// Writes the checkpoint into `dir` (created if missing).
    ///
    /// # Errors
    /// [`Error::Io`], [`Error::Json`], candle errors.
    pub fn save(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, e))?;
        let flat = Tensor::from_vec(
            self.weights.flat().to_vec(),
            self.weights.flat().len(),
            &Device::Cpu,
        )
        .ctx("checkpoint")?;
        let bytes = safetensors::serialize([("params".to_string(), flat)], None).map_err(|e| {
            io(
                dir,
                std::io::Error::other(format!("serialising {WEIGHTS_FILE}: {e}")),
            )
        })?;
        let path = dir.join(WEIGHTS_FILE);
        std::fs::write(&path, &bytes).map_err(|e| io(&path, e))?;
        let meta = Meta {
            format: FORMAT.into(),
            config: self.config.spec().clone(),
            seed: self.config.seed(),
            rate_hz: self.layout.rate_hz(),
            normalisation: self.norm.clone(),
            variance_scale: self.variance_scale,
            correlation_time_s: self.correlation_time_s,
            weights_sha256: sha256_hex(&bytes),
        };
        let path = dir.join(META_FILE);
        let text = serde_json::to_string_pretty(&meta).map_err(|source| Error::Json {
            path: path.clone(),
            source,
        })?;
        std::fs::write(&path, text).map_err(|e| io(&path, e))
    }

    /// Whether `dir` holds a window checkpoint.
    pub fn is_checkpoint(dir: &Path) -> bool {
        dir.join(META_FILE).is_file()
    }

    /// Loads the checkpoint in `dir`.
    ///
    /// # Errors
    /// [`Error::Io`], [`Error::Json`]; [`Error::CheckpointMismatch`] for another format, a
    /// weights file whose SHA-256 or size does not match, or an invalid configuration.
    pub fn load(dir: &Path) -> Result<Self> {
        let path = dir.join(META_FILE);
        if !path.is_file() {
            return Err(Error::CheckpointMismatch {
                path: dir.to_path_buf(),
                reason: format!(
                    "it has no {META_FILE}: not a window network (`pidr-bench train --method pidr-window-ekf` writes one)"
                ),
            });
        }
        let text = std::fs::read_to_string(&path).map_err(|e| io(&path, e))?;
        let meta: Meta = serde_json::from_str(&text).map_err(|source| Error::Json {
            path: path.clone(),
            source,
        })?;
        let bad = |reason: String| Error::CheckpointMismatch {
            path: dir.to_path_buf(),
            reason,
        };
        if meta.format != FORMAT {
            return Err(bad(format!(
                "format is {:?}, expected {FORMAT:?}",
                meta.format
            )));
        }
        let config = meta.config.check()?.with_seed(meta.seed);
        let layout = WindowLayout::new(&config, meta.rate_hz)?;
        let shape = shape_of(&config, layout.input_dim());
        if meta.normalisation.x_mean.len() != shape.input_dim
            || meta.normalisation.x_std.len() != shape.input_dim
        {
            return Err(bad(format!(
                "the normalisation has {} features, the layout {}",
                meta.normalisation.x_mean.len(),
                shape.input_dim
            )));
        }
        let wpath = dir.join(WEIGHTS_FILE);
        let bytes = std::fs::read(&wpath).map_err(|e| io(&wpath, e))?;
        if sha256_hex(&bytes) != meta.weights_sha256 {
            return Err(bad(format!(
                "{WEIGHTS_FILE} does not match the SHA-256 in {META_FILE}"
            )));
        }
        let stored = candle_core::safetensors::load_buffer(&bytes, &Device::Cpu)
            .map_err(|e| bad(format!("{WEIGHTS_FILE} is not readable: {e}")))?;
        let params = stored
            .get("params")
            .ok_or_else(|| bad(format!("{WEIGHTS_FILE} has no tensor `params`")))?;
        if params.dims() != [shape.n_params()] {
            return Err(bad(format!(
                "`params` has shape {:?}, the network needs {}",
                params.dims(),
                shape.n_params()
            )));
        }
        let weights = InferenceWeights::from_params(shape, params).ctx("checkpoint")?;
        let (lo, hi) = super::train::VARIANCE_SCALE_RANGE;
        if !meta.variance_scale.iter().all(|v| *v >= lo && *v <= hi) {
            return Err(bad(format!(
                "variance_scale = {:?} is outside [{lo}, {hi}]",
                meta.variance_scale
            )));
        }
        if !meta
            .correlation_time_s
            .iter()
            .all(|t| t.is_finite() && *t >= 0.0)
        {
            return Err(bad(format!(
                "correlation_time_s = {:?}: need finite values >= 0",
                meta.correlation_time_s
            )));
        }
        Ok(Self::from_parts(
            config,
            layout,
            meta.normalisation,
            weights,
            meta.variance_scale,
        )
        .with_correlation_time_s(meta.correlation_time_s))
    }
}
