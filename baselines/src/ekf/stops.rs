//! Stop detection for zero-velocity updates: causal windows, and a reference frozen at the
//! start of each stop.
//!
//! A stop **starts** at an epoch whose long window (`window_s`) has a small spread, whose mean
//! rate is within `max_rate_residual_rad_per_s` of the rate expected at rest, and whose mean
//! specific force agrees with the filter's expectation at rest: with u = [0, 0, -g] and the
//! filter's C_b^n and bias estimate, r = mean f - (C_n^b u + b_a) has, to first order,
//! r = -C_n^b [u x] psi - delta b_a + noise, so its covariance is S = J P J^T + (N_a^2 f_s / n) I
//! and the test is r^T S^-1 r below the chi-square(3) quantile of `start_probability`; and the
//! filter's speed estimate is below `max_start_speed_mps` with a 1-sigma velocity uncertainty
//! (the root of the trace of its velocity covariance) below half of it, so that the filter can
//! tell rest from that speed (an IMU alone cannot tell rest from
//! motion at constant velocity, whose windows are as quiet and whose specific force is the
//! same gravity reaction; a vehicle that stops has decelerated first, and the filter has
//! integrated the deceleration into its velocity). Those
//! window means become the stop's reference. The stop **lasts** while the long window keeps a
//! small spread and the short onset window (`onset_window_s`) stays within the onset thresholds
//! of the reference.
//!
//! Why a frozen reference. Testing every epoch against the filter's current expectation fails
//! when a robot pulls away smoothly: each zero-velocity update while the vehicle already
//! accelerates pushes the acceleration into the accelerometer-bias estimate, the expectation
//! follows the measurement, and the updates continue (with an ideal IMU this drove a 0.2 m/s
//! velocity error within 10 s). Against the frozen reference a growing acceleration shows as
//! soon as the short window's mean departs from it.

use super::consistency::{chi_square_quantile, nis};
use super::filter::ErrorStateEkf;
use super::hyperparams::ZuptParams;
use super::state::{ATT, BA, N, VEL};
use crate::error::Result;
use crate::stationary::{causal_window_stats, WindowStats};
use nalgebra::{Matrix3, SMatrix, Vector3};

/// The per-run state of the stop detector.
#[derive(Clone, Debug)]
pub struct StopDetector {
    params: ZuptParams,
    long: Vec<Option<WindowStats>>,
    short: Vec<Option<WindowStats>>,
    start_gate: f64,
    /// Per-axis variance of a long-window mean of the accelerometer white noise [(m/s^2)^2].
    mean_noise_var: f64,
    reference: Option<(Vector3<f64>, Vector3<f64>)>,
}

impl StopDetector {
    /// A detector over `imu` sampled at `fs` \[Hz\], for a filter with accelerometer noise
    /// density `accel_noise_density` [m/s^2/sqrt(Hz)].
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a start probability outside (0, 1).
    pub fn new(
        params: ZuptParams,
        imu: &[nav::ImuSample],
        fs: f64,
        accel_noise_density: f64,
    ) -> Result<Self> {
        let samples = |s: f64| ((s * fs).round() as usize).max(2);
        let n = samples(params.window());
        Ok(Self {
            long: causal_window_stats(imu, n),
            short: causal_window_stats(imu, samples(params.onset_window())),
            start_gate: chi_square_quantile(3.0, params.start_probability())?,
            mean_noise_var: accel_noise_density.powi(2) * fs / n as f64,
            params,
            reference: None,
        })
    }

    /// Whether the long window at epoch `k` is consistent with rest for `ekf`.
    fn starts(&self, long: &WindowStats, ekf: &ErrorStateEkf) -> bool {
        let nominal = ekf.nominal();
        let v_max = self.params.max_start_speed();
        let p_vv = ekf.covariance().fixed_view::<3, 3>(VEL, VEL);
        if nominal.v_n().norm() > v_max || p_vv.trace().sqrt() > 0.5 * v_max {
            return false;
        }
        let (f0, w0) = nominal.rest_measurement();
        if (long.mean_w - w0 - nominal.gyro_bias).norm() > self.params.max_rate_residual() {
            return false;
        }
        let r = long.mean_f - f0 - nominal.accel_bias;
        let c_n_b = nominal.c_b_n().matrix().transpose();
        let u = Vector3::new(0.0, 0.0, -f0.norm());
        let mut j = SMatrix::<f64, 3, N>::zeros();
        j.fixed_view_mut::<3, 3>(0, ATT)
            .copy_from(&(-c_n_b * u.cross_matrix()));
        j.fixed_view_mut::<3, 3>(0, BA)
            .copy_from(&(-Matrix3::identity()));
        let s = j * ekf.covariance() * j.transpose() + Matrix3::identity() * self.mean_noise_var;
        nis(&r, &s, ekf.t()).is_ok_and(|q| q <= self.start_gate)
    }

    /// Whether epoch `k` is at rest for `ekf` (call once per epoch, in order).
    pub fn at_rest(&mut self, k: usize, ekf: &ErrorStateEkf) -> bool {
        let quiet = self.long[k].filter(|st| self.params.spread().check(st).is_ok());
        let Some(long) = quiet else {
            self.reference = None;
            return false;
        };
        let reference = match self.reference {
            Some(r) => r,
            None if self.starts(&long, ekf) => (long.mean_f, long.mean_w),
            None => return false,
        };
        let steady = self.short[k].is_some_and(|s| {
            (s.mean_f - reference.0).norm() <= self.params.onset_accel()
                && (s.mean_w - reference.1).norm() <= self.params.onset_rate()
        });
        self.reference = steady.then_some(reference);
        steady
    }
}
