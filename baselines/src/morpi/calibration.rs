//! MoRPI gain calibration on training trajectories only: per trajectory
//! k_i = D_i / sum_j (max s - min s)_j^(1/4), with D_i the horizontal ground-truth path length;
//! the gain is the plain mean k = mean_i k_i (the reference code's rule; docs/physics.md section 4).
//!
//! One gain is right only while speed, period and amplitude of the motion keep the relation of
//! the training data: the quarter-root law maps a signal range to a stride length, and a run
//! with the same range but a different speed-to-period ratio gets the same length per segment.
//!
//! Each training run is segmented with the guard of its own sensor noise
//! ([`super::noise`]): [`TrainingRun::noise_density`], the dataset's figure for the run's IMU.

use super::algorithm::segments;
use super::hyperparams::MorpiParams;
use crate::error::{Error, Result};
use crate::metrics::{polyline_length, ErrorPlane};
use nav::{ImuSample, PoseSample};

/// One training run of the calibration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrainingRun<'a> {
    /// The IMU stream.
    pub imu: &'a [ImuSample],
    /// The ground-truth path length D_i \[m\].
    pub path_length_m: f64,
    /// The sensor's white-noise density of the segmented axis [unit/sqrt(Hz)] (`None`:
    /// unknown; see [`super::segments`]).
    pub noise_density: Option<f64>,
}

/// A fitted MoRPI gain with the per-trajectory values it averages.
#[derive(Clone, Debug, PartialEq)]
pub struct MorpiCalibration {
    /// The gain k (mean of `per_trajectory`).
    pub gain: f64,
    /// k_i of each training trajectory.
    pub per_trajectory: Vec<f64>,
}

impl MorpiCalibration {
    /// Fits the gain on `training` pairs of (IMU stream, ground truth of the same run), all
    /// recorded with a sensor of white-noise density `noise_density` (`None`: unknown); D_i is
    /// the horizontal polyline length of the ground truth, so pass noise-free or smoothed truth
    /// (noisy samples lengthen the polyline, see [`crate::metrics`]), or use
    /// [`Self::fit_with_lengths`].
    ///
    /// # Errors
    /// As [`Self::fit_with_lengths`].
    pub fn fit(
        params: &MorpiParams,
        training: &[(&[ImuSample], &[PoseSample])],
        noise_density: Option<f64>,
    ) -> Result<Self> {
        let runs: Vec<TrainingRun> = training
            .iter()
            .map(|(imu, gt)| TrainingRun {
                imu,
                path_length_m: polyline_length(gt, ErrorPlane::Horizontal),
                noise_density,
            })
            .collect();
        Self::fit_with_lengths(params, &runs)
    }

    /// Fits the gain on `training` runs (IMU stream, ground-truth path length D_i, sensor
    /// noise).
    ///
    /// # Errors
    /// [`Error::InsufficientData`] for no trajectories; [`Error::Calibration`] naming the
    /// trajectory whose path length or quarter-root sum is zero, or that has no peak above the
    /// guard; invalid IMU input.
    pub fn fit_with_lengths(params: &MorpiParams, training: &[TrainingRun]) -> Result<Self> {
        if training.is_empty() {
            return Err(Error::InsufficientData {
                what: "MoRPI calibration (training trajectories)".into(),
                needed: 1,
                got: 0,
            });
        }
        let mut per_trajectory = Vec::with_capacity(training.len());
        for (index, run) in training.iter().enumerate() {
            let d = run.path_length_m;
            let sum: f64 = segments(params, run.imu, run.noise_density)
                .map_err(|e| Error::Calibration {
                    index,
                    reason: e.to_string(),
                })?
                .iter()
                .map(|s| s.quarter_root)
                .sum();
            if !(d > 0.0 && d.is_finite()) {
                return Err(Error::Calibration {
                    index,
                    reason: format!("ground-truth path length is {d} m"),
                });
            }
            if !(sum > 0.0 && sum.is_finite()) {
                return Err(Error::Calibration {
                    index,
                    reason: format!("sum of segment quarter roots is {sum} (flat signal)"),
                });
            }
            per_trajectory.push(d / sum);
        }
        let gain = per_trajectory.iter().sum::<f64>() / per_trajectory.len() as f64;
        Ok(Self {
            gain,
            per_trajectory,
        })
    }
}
