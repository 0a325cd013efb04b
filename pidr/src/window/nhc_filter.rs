//! `pidr-window-nhc`: EKF-NHC (`baselines::ekf::EkfNhc`: the 15-state error-state EKF with its
//! zero-velocity updates at detected stops and its non-holonomic constraint at its own rate)
//! with one more measurement, every `update_interval_s` from the first full window on: the
//! windowed network's forward speed v^b_x with its learned variance
//! ([`baselines::ekf::ForwardSpeed`], R = r_inflation k_x sigma_x^2, k_x the correlation
//! factor of [`super::WindowModel::correlation_factor`]), through a chi-square gate
//! ([`SPEED_GATE_PROBABILITY`]).
//!
//! The NHC already holds the lateral and vertical body velocity at a tight sigma, so only the
//! forward component of the network's output is fused: the network's lateral and vertical
//! outputs would count the same information twice. What EKF-NHC lacks is the along-track speed
//! (its only speed information is the accelerometer's integral, reset at stops), which is what
//! a ground vehicle's vibration and motion carry and the network learns. Where the network is
//! unsure (a large learned variance) the filter stays EKF-NHC.

use super::filter::update_epochs;
use super::model::{VelocityEstimate, WindowModel};
use crate::error::Result;
use baselines::ekf::{EkfNhc, EkfNhcParams, ErrorStateEkf, ForwardSpeed};
use nav::{ImuSample, Navigator, PoseSample, Trajectory};
use std::sync::Arc;

/// Navigator name.
pub const NAME: &str = "pidr-window-nhc";

/// The chi-square gate of a speed update (1 dof): an innovation beyond its 99 % quantile
/// (NIS > 6.63) is not applied. A network asked about speeds outside its few training runs
/// (a faster drive than any it saw) answers with a confident wrong value; the filter's own
/// speed, from the accelerometer between stops, then disagrees beyond what the two variances
/// allow, and the gate keeps EKF-NHC's estimate.
pub const SPEED_GATE_PROBABILITY: f64 = 0.99;

/// What the filter did on the last run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WindowNhcRun {
    /// The network's estimates used, in time order.
    pub estimates: Vec<VelocityEstimate>,
    /// NIS of every speed update (1 degree of freedom each), rejected ones included:
    /// `speed_nis[i]` is the update by `estimates[i]` (at its time `t`).
    pub speed_nis: Vec<f64>,
    /// Speed updates the gate rejected.
    pub speed_rejected: usize,
    /// NIS of every NHC update (2 degrees of freedom each).
    pub nhc_nis: Vec<f64>,
}

/// EKF-NHC with the windowed network's forward speed.
#[derive(Clone, Debug)]
pub struct WindowNhc {
    model: Arc<WindowModel>,
    params: EkfNhcParams,
    last: Option<WindowNhcRun>,
}

impl WindowNhc {
    /// A navigator of `model` on EKF-NHC with `params` (its filter matched to the recording's
    /// IMU by the caller).
    pub fn new(model: Arc<WindowModel>, params: EkfNhcParams) -> Self {
        Self {
            model,
            params,
            last: None,
        }
    }

    /// What the filter did on the last run.
    pub fn last_run(&self) -> Option<&WindowNhcRun> {
        self.last.as_ref()
    }

    /// Runs the filter from `initial` (at `imu[0].t`), calling `observe(k, &filter)` after
    /// epoch `k` (0 = the initial state).
    ///
    /// # Errors
    /// Invalid IMU input, the network's errors, a filter failure (non-finite state, a
    /// covariance without a Cholesky factor), errors of `observe`.
    pub fn run_observed(
        &mut self,
        imu: &[ImuSample],
        initial: &PoseSample,
        mut observe: impl FnMut(usize, &ErrorStateEkf) -> Result<()>,
    ) -> Result<Trajectory> {
        nav::navigator::validate_imu(imu)?;
        let estimates = self
            .model
            .predict_at(imu, &update_epochs(&self.model, imu))?;
        let inflation = self.model.config().r_inflation();
        let correlation = self.model.correlation_factor()[0];
        let mut filter = EkfNhc::new(self.params);

        let mut speed_nis = Vec::with_capacity(estimates.len());
        let mut rejected = 0;
        let gate = ErrorStateEkf::gate::<1>(SPEED_GATE_PROBABILITY)
            .map_err(super::super::pidr_ekf::from_baselines)?;
        let mut failure = None;
        let mut next = estimates.iter().peekable();
        let out = filter.run_aided(
            imu,
            initial,
            |k, ekf| {
                if let Some(e) = next.next_if(|e| e.index == k) {
                    let z = ForwardSpeed {
                        v_x: e.v_b[0],
                        variance: e.variance[0] * inflation * correlation,
                    };
                    let outcome = ekf.update(&z, Some(gate))?;
                    speed_nis.push(outcome.nis);
                    rejected += usize::from(!outcome.accepted);
                }
                Ok(())
            },
            |k, ekf| {
                if failure.is_none() {
                    if let Err(e) = observe(k, ekf) {
                        failure = Some(e);
                    }
                }
                Ok(())
            },
        );
        if let Some(e) = failure {
            return Err(e);
        }
        let out = out.map_err(super::super::pidr_ekf::from_baselines)?;
        self.last = Some(WindowNhcRun {
            estimates,
            speed_nis,
            speed_rejected: rejected,
            nhc_nis: filter.nhc_nis().collect(),
        });
        Ok(out)
    }
}

impl Navigator for WindowNhc {
    fn name(&self) -> &str {
        NAME
    }

    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        self.run_observed(imu, initial, |_, _| Ok(()))
            .map_err(|e| e.into_nav(NAME))
    }
}
