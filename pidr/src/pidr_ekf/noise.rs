//! The measurement noise R of the PiDR outputs, calibrated on training data.
//!
//! For every component of z = (p_N, p_E, p_D, v_N, v_E, v_D, roll, pitch, yaw) the calibration
//! takes the network's error e = output - GT at every GT epoch of every training trajectory
//! (angle errors wrapped to (-pi, pi]) and stores its mean and its mean square. R is diagonal
//! with R_ii = inflation * mean(e_i^2): the mean square (variance plus squared mean) rather than
//! the variance, because the filter assumes zero-mean measurement noise and a network bias must
//! then count as noise. A per-quantity override from the config replaces the training value and
//! is used as given (not inflated). Every R_ii is finally floored at [`MIN_SIGMA`]^2 so that R
//! stays positive definite where the network is exact on its training data (e.g. the zero
//! vertical outputs of a planar network on planar GT).
//!
//! The GT is itself noisy, so the training error includes the GT noise (conservative).
//!
//! **Time correlation.** A network's errors at neighbouring epochs are nearly the same (its
//! output is a smooth function of its inputs), while the Kalman update treats each
//! measurement's error as independent of the last: fused at every GT epoch, a persistent error
//! would be averaged as if it were white noise, and P would shrink far below the real error.
//! The calibration therefore also measures, per component, the integrated autocorrelation time
//! T_int of the training error at the GT interval dt, pooled over the training trajectories
//! ([`baselines::ekf::autocorrelation`]), and R_ii is multiplied by max(1, T_int / dt_u) for updates
//! every dt_u: the equivalent white noise of an average of correlated errors.

use super::config::PidrEkfConfig;
use super::MeasurementSource;
use crate::data::TrajectoryData;
use crate::error::{Error, Result};
use baselines::ekf::autocorrelation::integrated_correlation;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// File written beside a checkpoint by [`MeasurementNoise::save`].
pub const NOISE_FILE: &str = "pidr_ekf_noise.json";
/// Format tag of [`NOISE_FILE`].
pub const NOISE_FORMAT: &str = "pidr-ekf-noise-v1";
/// Floor of every measurement sigma: position \[m\] 1 mm, velocity [m/s] 0.1 mm/s, angle \[rad\]
/// 10 micro-rad (far below any GT noise in the datasets, so the floor only guards definiteness).
pub const MIN_SIGMA: [f64; 9] = [1e-3, 1e-3, 1e-3, 1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5];
/// Names of the nine components of z, for reports.
pub const COMPONENTS: [&str; 9] = [
    "p_north", "p_east", "p_down", "v_north", "v_east", "v_down", "roll", "pitch", "yaw",
];

/// The network's error statistics on its training data, per component of z (SI units).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MeasurementNoise {
    /// Format tag ([`NOISE_FORMAT`]).
    pub format: String,
    /// Mean error (output - GT) per component [m, m/s, rad].
    pub mean: [f64; 9],
    /// Mean squared error per component [m^2, (m/s)^2, rad^2].
    pub mean_square: [f64; 9],
    /// Median GT interval of the training data \[s\] (the default update interval); `None` when
    /// no training trajectory has two GT samples.
    pub gt_interval_s: Option<f64>,
    /// Number of GT epochs the statistics come from.
    pub samples: usize,
    /// Integrated autocorrelation time of each component's error on the training data \[s\]
    /// (module doc); absent in files written before it was measured (no factor then).
    #[serde(default)]
    pub correlation_time_s: Option<[f64; 9]>,
}

impl MeasurementNoise {
    /// Statistics from known per-component sigmas (zero mean), e.g. for a measurement source
    /// whose noise is known, or when every quantity is overridden in the config.
    pub fn from_sigmas(sigma: [f64; 9], gt_interval_s: Option<f64>) -> Self {
        Self {
            format: NOISE_FORMAT.into(),
            mean: [0.0; 9],
            mean_square: sigma.map(|s| s * s),
            gt_interval_s,
            samples: 0,
            correlation_time_s: None,
        }
    }

    /// Error standard deviation about the mean per component (sqrt(mean square - mean^2)).
    pub fn std(&self) -> [f64; 9] {
        std::array::from_fn(|i| (self.mean_square[i] - self.mean[i].powi(2)).max(0.0).sqrt())
    }

    /// The diagonal of R for `config` and updates every `update_interval_s`: inflation times
    /// the mean square times the correlation factor max(1, T_int / dt_u) (module doc), or the
    /// override squared, floored at [`MIN_SIGMA`] squared.
    pub fn r_diagonal(&self, config: &PidrEkfConfig, update_interval_s: f64) -> [f64; 9] {
        let over = config.r_override().sigmas();
        std::array::from_fn(|i| {
            let v = match over[i] {
                Some(s) => s * s,
                None => {
                    config.r_inflation()
                        * self.mean_square[i]
                        * self.correlation_factor(i, update_interval_s)
                }
            };
            v.max(MIN_SIGMA[i] * MIN_SIGMA[i])
        })
    }

    /// max(1, T_int / dt_u) of component `i` for updates every `update_interval_s` (1 without
    /// a measured correlation time).
    pub fn correlation_factor(&self, i: usize, update_interval_s: f64) -> f64 {
        match self.correlation_time_s {
            Some(c) if update_interval_s > 0.0 => {
                baselines::ekf::autocorrelation::correlation_factor(c[i], update_interval_s)
            }
            _ => 1.0,
        }
    }

    /// Checks the format tag and that every statistic is finite (mean squares >= 0, the GT
    /// interval > 0).
    ///
    /// # Errors
    /// [`Error::InvalidData`] naming the component.
    pub fn check(&self) -> Result<()> {
        let bad = |reason: String| Error::InvalidData {
            trajectory: "PiDR-EKF measurement noise".into(),
            reason,
        };
        if self.format != NOISE_FORMAT {
            return Err(bad(format!(
                "format is {} but this version reads {NOISE_FORMAT}",
                self.format
            )));
        }
        for ((name, &m), &s) in COMPONENTS.iter().zip(&self.mean).zip(&self.mean_square) {
            if !(m.is_finite() && s.is_finite() && s >= 0.0) {
                return Err(bad(format!(
                    "{name}: mean {m}, mean square {s} (need finite, mean square >= 0)"
                )));
            }
        }
        if let Some(dt) = self.gt_interval_s {
            if !(dt.is_finite() && dt > 0.0) {
                return Err(bad(format!("gt_interval_s = {dt} (need > 0)")));
            }
        }
        if let Some(c) = self.correlation_time_s {
            for (name, v) in COMPONENTS.iter().zip(c) {
                if !(v.is_finite() && v >= 0.0) {
                    return Err(bad(format!(
                        "{name}: correlation time {v} s (need finite, >= 0)"
                    )));
                }
            }
        }
        Ok(())
    }

    /// Writes [`NOISE_FILE`] into `dir` (created if missing), e.g. the checkpoint directory.
    ///
    /// # Errors
    /// [`Error::Io`], [`Error::Json`].
    pub fn save(&self, dir: &Path) -> Result<()> {
        std::fs::create_dir_all(dir).map_err(|source| Error::Io {
            path: dir.to_path_buf(),
            source,
        })?;
        let path = dir.join(NOISE_FILE);
        let text = serde_json::to_string_pretty(self).map_err(|source| Error::Json {
            path: path.clone(),
            source,
        })?;
        std::fs::write(&path, text).map_err(|source| Error::Io { path, source })
    }

    /// Reads [`NOISE_FILE`] from `dir` and checks it.
    ///
    /// # Errors
    /// [`Error::Io`], [`Error::Json`], and as [`MeasurementNoise::check`].
    pub fn load(dir: &Path) -> Result<Self> {
        let path = dir.join(NOISE_FILE);
        let text = std::fs::read_to_string(&path).map_err(|source| Error::Io {
            path: path.clone(),
            source,
        })?;
        let noise: Self =
            serde_json::from_str(&text).map_err(|source| Error::Json { path, source })?;
        noise.check()?;
        Ok(noise)
    }
}

/// The measurement-noise statistics of `source` (a trained model, or any other source) on
/// training data: its error against the GT at every GT epoch (see the module doc).
///
/// # Errors
/// [`Error::InvalidData`] for a malformed trajectory, a source that returns the wrong number
/// of poses, non-finite outputs, or no GT sample at all; errors of the source.
pub fn measurement_noise_from_training<S: MeasurementSource + ?Sized>(
    source: &S,
    training: &[TrajectoryData],
) -> Result<MeasurementNoise> {
    let mut sum = [0.0; 9];
    let mut sum_sq = [0.0; 9];
    let mut n = 0usize;
    let mut intervals = Vec::new();
    let mut series: Vec<Vec<[f64; 9]>> = Vec::new();
    for data in training {
        let idx = data.gt_imu_indices()?;
        if idx.is_empty() {
            continue;
        }
        let out = source.measure(&data.imu)?;
        super::check_measurements(&out, &data.imu, &data.name)?;
        let mut errors = Vec::with_capacity(idx.len());
        for (g, &k) in data.gt.iter().zip(&idx) {
            let e = error_components(&out[k], g);
            errors.push(e);
            for ((s, q), x) in sum.iter_mut().zip(&mut sum_sq).zip(e) {
                *s += x;
                *q += x * x;
            }
            n += 1;
        }
        intervals.extend(data.gt.windows(2).map(|w| w[1].t - w[0].t));
        series.push(errors);
    }
    if n == 0 {
        return Err(Error::InvalidData {
            trajectory: format!("{} training trajectories", training.len()),
            reason: "no ground-truth sample to calibrate the PiDR-EKF measurement noise".into(),
        });
    }
    intervals.sort_by(f64::total_cmp);
    let mean = sum.map(|s| s / n as f64);
    let gt_interval_s = intervals.get(intervals.len() / 2).copied();
    let noise = MeasurementNoise {
        format: NOISE_FORMAT.into(),
        mean,
        mean_square: sum_sq.map(|s| s / n as f64),
        gt_interval_s,
        samples: n,
        correlation_time_s: gt_interval_s
            .map(|dt| std::array::from_fn(|i| dt * integrated_correlation(&series, i, mean[i]))),
    };
    noise.check()?;
    Ok(noise)
}

/// The nine error components of `out` against `gt`: position, velocity, wrapped Euler angles.
pub fn error_components(out: &nav::PoseSample, gt: &nav::PoseSample) -> [f64; 9] {
    let dp = (out.p_n - gt.p_n).vector();
    let dv = (out.v_n - gt.v_n).vector();
    let de = out.euler().wrapped_difference(&gt.euler());
    [dp.x, dp.y, dp.z, dv.x, dv.y, dv.z, de[0], de[1], de[2]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_correlation_factor_counts_independent_updates() {
        let mut n = MeasurementNoise::from_sigmas([1.0; 9], Some(0.2));
        assert_eq!(n.correlation_factor(0, 0.2), 1.0);
        n.correlation_time_s = Some([4.0; 9]);
        assert_eq!(n.correlation_factor(0, 0.2), 20.0);
        // updates sparser than the correlation time are independent
        assert_eq!(n.correlation_factor(0, 10.0), 1.0);
        n.correlation_time_s = Some([f64::NAN; 9]);
        assert!(n.check().is_err());
    }
}
