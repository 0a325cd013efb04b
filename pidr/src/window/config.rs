//! `[window]` (TOML) -> validated [`WindowConfig`] of the windowed network and its filter.
//!
//! ```toml
//! window_s = 2.0
//! blocks = 10
//! max_frequency_hz = 20.0
//! hidden_width = 128
//! hidden_layers = 2
//! epochs = 60
//! batch_size = 256
//! learning_rate = 0.001
//! weight_decay = 0.00001
//! data_weight = 3.0
//! physics_weight = 2.0
//! physics_stride_s = 0.5
//! physics_scale_mps = 0.05
//! pairs_per_label = 1.0
//! update_interval_s = 1.0
//! r_inflation = 1.0
//! correlation_factor = true
//! current_state = true
//! observability_constrained = true
//! use_nhc = false
//! validation_fraction = 0.2
//! cross_fit = false
//! ```
//!
//! | key | meaning | allowed |
//! |---|---|---|
//! | `window_s` | window length T_w \[s\] | (0, 10] |
//! | `blocks` | sub-blocks of the window whose mean f and w are inputs | 1..=50, at most the samples of a window |
//! | `max_frequency_hz` | highest spectral bin of the accelerometer input \[Hz\] | > 0 |
//! | `hidden_width`, `hidden_layers` | MLP size (ReLU) | 1..=1024, 1..=8 |
//! | `epochs`, `batch_size` | passes over the labelled windows; windows per step | >= 1 |
//! | `learning_rate`, `weight_decay` | AdamW | > 0, >= 0 |
//! | `data_weight`, `physics_weight` | lambda_d, lambda_p of the loss (PiDR uses 3 and 2) | >= 0, not both 0 |
//! | `physics_stride_s` | Delta of a physics pair: windows ending at t and t + Delta \[s\] | (0, 10] |
//! | `physics_scale_mps` | sigma_p dividing the physics residual [m/s] | > 0 |
//! | `pairs_per_label` | physics pairs drawn per labelled window | [0, 20] |
//! | `update_interval_s` | filter update interval \[s\] | > 0 |
//! | `r_inflation` | factor on the learned variances in the filter | >= 1 |
//! | `correlation_factor` | also multiply them by max(1, T_int / update_interval_s), T_int the correlation time of the held-out errors ([`super::train`]) | bool |
//! | `current_state` | carry the water current as states of the filter where the data documents its prior ([`baselines::ekf::current`]: the AUV) | bool |
//! | `observability_constrained` | keep the filter's updates (body velocity, NHC) from learning the absolute heading they cannot observe: the observability-constrained EKF ([`baselines::ekf::ErrorStateEkf`]; with water-current states only the 15-state transition is constrained) | bool |
//! | `use_nhc` | also apply the non-holonomic constraint at every update (ground robots) | bool |
//! | `validation_fraction` | the last part of every training trajectory's labelled windows, held out of the fit to calibrate the learned variances (0: no calibration) | [0, 0.5] |
//! | `cross_fit` | calibrate instead on each training trajectory left out of a fit on the others (one more training per trajectory; the model is then fitted on all of them, nothing held out); needs two or more | bool |

use crate::error::{invalid, Error, Result};
use nav::validate::{non_negative, positive};
use serde::{Deserialize, Serialize};

/// The `[window]` table as written (every key optional, defaults above).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WindowSpec {
    /// Window length \[s\].
    pub window_s: f64,
    /// Sub-blocks of the window.
    pub blocks: usize,
    /// Highest spectral bin \[Hz\].
    pub max_frequency_hz: f64,
    /// Neurons per hidden layer.
    pub hidden_width: usize,
    /// Hidden layers.
    pub hidden_layers: usize,
    /// Epochs.
    pub epochs: usize,
    /// Mini-batch size.
    pub batch_size: usize,
    /// AdamW learning rate.
    pub learning_rate: f64,
    /// AdamW weight decay.
    pub weight_decay: f64,
    /// Weight of the data loss.
    pub data_weight: f64,
    /// Weight of the physics loss.
    pub physics_weight: f64,
    /// Stride of a physics pair \[s\].
    pub physics_stride_s: f64,
    /// Scale of the physics residual [m/s].
    pub physics_scale_mps: f64,
    /// Physics pairs per labelled window.
    pub pairs_per_label: f64,
    /// Filter update interval \[s\].
    pub update_interval_s: f64,
    /// Inflation of the learned variances in the filter.
    pub r_inflation: f64,
    /// The correlation factor on the learned variances in the filter.
    pub correlation_factor: bool,
    /// Water-current states in the filter where the data documents the current's prior.
    pub current_state: bool,
    /// The observability constraint on the filter's heading.
    pub observability_constrained: bool,
    /// Non-holonomic constraint beside the learned velocity.
    pub use_nhc: bool,
    /// Held-out fraction of each training trajectory's labelled windows.
    pub validation_fraction: f64,
    /// Calibration on left-out training trajectories instead of held-out tails.
    pub cross_fit: bool,
}

impl Default for WindowSpec {
    fn default() -> Self {
        Self {
            window_s: 2.0,
            blocks: 10,
            max_frequency_hz: 20.0,
            hidden_width: 128,
            hidden_layers: 2,
            epochs: 60,
            batch_size: 256,
            learning_rate: 1e-3,
            weight_decay: 1e-5,
            data_weight: 3.0,
            physics_weight: 2.0,
            physics_stride_s: 0.5,
            physics_scale_mps: 0.05,
            pairs_per_label: 1.0,
            update_interval_s: 1.0,
            r_inflation: 1.0,
            correlation_factor: true,
            current_state: true,
            observability_constrained: true,
            use_nhc: false,
            validation_fraction: 0.2,
            cross_fit: false,
        }
    }
}

/// A validated window configuration (SI values; build it with [`WindowSpec::check`] or
/// [`WindowConfig::default`], change it with the `with_*` methods).
#[derive(Clone, Debug, PartialEq)]
pub struct WindowConfig {
    spec: WindowSpec,
    seed: u64,
}

impl Default for WindowConfig {
    fn default() -> Self {
        Self {
            spec: WindowSpec::default(),
            seed: 1,
        }
    }
}

impl WindowSpec {
    /// Parses a `[window]` table's text.
    ///
    /// # Errors
    /// [`Error::ConfigParse`] naming the line and the unknown or mistyped key; as
    /// [`WindowSpec::check`].
    pub fn from_toml_str(text: &str) -> Result<WindowConfig> {
        let spec: WindowSpec = toml::from_str(text).map_err(|e| Error::ConfigParse {
            what: "window",
            message: e.to_string(),
        })?;
        spec.check()
    }

    /// Checks every key (names are `window.<key>`).
    ///
    /// # Errors
    /// [`Error::InvalidConfig`] naming the first bad key, its value and the allowed range.
    pub fn check(&self) -> Result<WindowConfig> {
        let s = self;
        let in_range = |field: &str, v: f64, lo: f64, hi: f64, allowed: &str| {
            if v.is_finite() && v > lo && v <= hi {
                Ok(())
            } else {
                Err(invalid(field, v, allowed))
            }
        };
        let count = |field: &str, v: usize, lo: usize, hi: usize| {
            if (lo..=hi).contains(&v) {
                Ok(())
            } else {
                Err(invalid(field, v, &format!("{lo} to {hi}")))
            }
        };
        in_range("window.window_s", s.window_s, 0.0, 10.0, "(0, 10] s")?;
        count("window.blocks", s.blocks, 1, 50)?;
        positive("window.max_frequency_hz", s.max_frequency_hz)?;
        count("window.hidden_width", s.hidden_width, 1, 1024)?;
        count("window.hidden_layers", s.hidden_layers, 1, 8)?;
        count("window.epochs", s.epochs, 1, 100_000)?;
        count("window.batch_size", s.batch_size, 1, 1 << 20)?;
        positive("window.learning_rate", s.learning_rate)?;
        non_negative("window.weight_decay", s.weight_decay)?;
        non_negative("window.data_weight", s.data_weight)?;
        non_negative("window.physics_weight", s.physics_weight)?;
        if s.data_weight == 0.0 && s.physics_weight == 0.0 {
            return Err(invalid(
                "window.data_weight",
                0,
                "a positive weight on the data or the physics loss",
            ));
        }
        in_range(
            "window.physics_stride_s",
            s.physics_stride_s,
            0.0,
            10.0,
            "(0, 10] s",
        )?;
        positive("window.physics_scale_mps", s.physics_scale_mps)?;
        if !(s.pairs_per_label.is_finite() && (0.0..=20.0).contains(&s.pairs_per_label)) {
            return Err(invalid(
                "window.pairs_per_label",
                s.pairs_per_label,
                "[0, 20]",
            ));
        }
        positive("window.update_interval_s", s.update_interval_s)?;
        if !(s.r_inflation.is_finite() && s.r_inflation >= 1.0) {
            return Err(invalid("window.r_inflation", s.r_inflation, ">= 1"));
        }
        if !(s.validation_fraction.is_finite() && (0.0..=0.5).contains(&s.validation_fraction)) {
            return Err(invalid(
                "window.validation_fraction",
                s.validation_fraction,
                "[0, 0.5]",
            ));
        }
        Ok(WindowConfig {
            spec: s.clone(),
            seed: 1,
        })
    }
}

impl WindowConfig {
    /// The keys as written (for checkpoints and `--show-config`).
    pub fn spec(&self) -> &WindowSpec {
        &self.spec
    }
    /// Training seed (init, batch order, physics pairs).
    pub fn seed(&self) -> u64 {
        self.seed
    }
    /// The same configuration with training seed `seed`.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }
    /// The same configuration with `epochs` epochs.
    ///
    /// # Errors
    /// [`Error::InvalidConfig`] for 0.
    pub fn with_epochs(mut self, epochs: usize) -> Result<Self> {
        self.spec.epochs = epochs;
        let checked = self.spec.check()?;
        Ok(checked.with_seed(self.seed))
    }
    /// The configuration of a cross-fitted calibration's fits: nothing held out.
    pub(crate) fn without_validation(&self) -> Self {
        let mut c = self.clone();
        c.spec.validation_fraction = 0.0;
        c
    }
    /// Window length \[s\].
    pub fn window_s(&self) -> f64 {
        self.spec.window_s
    }
    /// Sub-blocks per window.
    pub fn blocks(&self) -> usize {
        self.spec.blocks
    }
    /// Highest spectral bin \[Hz\].
    pub fn max_frequency_hz(&self) -> f64 {
        self.spec.max_frequency_hz
    }
    /// Neurons per hidden layer.
    pub fn hidden_width(&self) -> usize {
        self.spec.hidden_width
    }
    /// Hidden layers.
    pub fn hidden_layers(&self) -> usize {
        self.spec.hidden_layers
    }
    /// Epochs.
    pub fn epochs(&self) -> usize {
        self.spec.epochs
    }
    /// Mini-batch size.
    pub fn batch_size(&self) -> usize {
        self.spec.batch_size
    }
    /// AdamW learning rate.
    pub fn learning_rate(&self) -> f64 {
        self.spec.learning_rate
    }
    /// AdamW weight decay.
    pub fn weight_decay(&self) -> f64 {
        self.spec.weight_decay
    }
    /// Weight of the data loss.
    pub fn data_weight(&self) -> f64 {
        self.spec.data_weight
    }
    /// Weight of the physics loss.
    pub fn physics_weight(&self) -> f64 {
        self.spec.physics_weight
    }
    /// Stride of a physics pair \[s\].
    pub fn physics_stride_s(&self) -> f64 {
        self.spec.physics_stride_s
    }
    /// Scale of the physics residual [m/s].
    pub fn physics_scale_mps(&self) -> f64 {
        self.spec.physics_scale_mps
    }
    /// Physics pairs per labelled window.
    pub fn pairs_per_label(&self) -> f64 {
        self.spec.pairs_per_label
    }
    /// Filter update interval \[s\].
    pub fn update_interval_s(&self) -> f64 {
        self.spec.update_interval_s
    }
    /// Inflation of the learned variances.
    pub fn r_inflation(&self) -> f64 {
        self.spec.r_inflation
    }
    /// Whether the filters apply the correlation factor to the learned variances.
    pub fn correlation_factor(&self) -> bool {
        self.spec.correlation_factor
    }
    /// Whether the filter carries the water current as states where the data documents its
    /// prior.
    pub fn current_state(&self) -> bool {
        self.spec.current_state
    }
    /// Whether the filter keeps its updates from observing the absolute heading.
    pub fn observability_constrained(&self) -> bool {
        self.spec.observability_constrained
    }
    /// Held-out fraction of each training trajectory's labelled windows.
    pub fn validation_fraction(&self) -> f64 {
        self.spec.validation_fraction
    }
    /// Whether the variances are calibrated on left-out training trajectories.
    pub fn cross_fit(&self) -> bool {
        self.spec.cross_fit
    }
    /// Whether the filter also applies the non-holonomic constraint.
    pub fn use_nhc(&self) -> bool {
        self.spec.use_nhc
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_doc_block_is_the_default() {
        let doc = include_str!("config.rs");
        let block: String = doc
            .lines()
            .skip_while(|l| !l.starts_with("//! ```toml"))
            .skip(1)
            .take_while(|l| !l.starts_with("//! ```"))
            .map(|l| format!("{}\n", l.trim_start_matches("//!").trim()))
            .collect();
        let spec: WindowSpec = toml::from_str(&block).unwrap();
        assert_eq!(spec, WindowSpec::default());
        assert_eq!(
            WindowSpec::default().check().unwrap(),
            WindowConfig::default()
        );
    }

    #[test]
    fn bad_values_name_the_key() {
        let e = WindowSpec::from_toml_str("window_s = 0.0").unwrap_err();
        assert!(e.to_string().contains("window.window_s"), "{e}");
        let e = WindowSpec::from_toml_str("windw_s = 1.0").unwrap_err();
        assert!(e.to_string().contains("windw_s"), "{e}");
        let e = WindowSpec::from_toml_str("data_weight = 0.0\nphysics_weight = 0.0").unwrap_err();
        assert!(e.to_string().contains("window.data_weight"), "{e}");
        let e = WindowConfig::default().with_epochs(0).unwrap_err();
        assert!(e.to_string().contains("window.epochs"), "{e}");
        assert_eq!(WindowConfig::default().with_epochs(7).unwrap().epochs(), 7);
    }
}
