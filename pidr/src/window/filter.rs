//! `pidr-window-ekf`: the 15-state error-state EKF of [`baselines::ekf`] propagated with every
//! IMU sample and updated, every `update_interval_s`, with the windowed network's body-frame
//! velocity and its learned variance ([`baselines::ekf::BodyVelocity`], R = r_inflation
//! diag(k_c sigma_c^2), k_c = max(1, T_int,c / update_interval_s) the correlation factor the
//! training measured, [`WindowModel::correlation_factor`]); optionally with the
//! non-holonomic constraint at the same epochs. Where the data documents a water current
//! (`with_current`, `[window] current_state`), the filter carries it as states
//! ([`baselines::ekf::current`]): the network's velocity, like the NHC, is then a velocity
//! through the water. Neither a body-frame velocity nor the NHC observes the absolute heading,
//! and the filter is kept from learning it (`[window] observability_constrained`,
//! [`baselines::ekf::ErrorStateEkf`]).
//!
//! Before the first full window (the first `window_s` of the run) the filter only predicts.
//! The network reads the same IMU samples the filter integrates, and consecutive windows
//! overlap when the update interval is shorter than the window, so its errors are correlated
//! in time: the factor k_c widens R to the equivalent white noise of that correlation, and the
//! NEES against truth (not the NIS) shows whether the filter stays consistent (docs/physics.md
//! section 5).

use super::model::{VelocityEstimate, WindowModel};
use crate::error::Result;
use baselines::ekf::{
    BodyVelocity, CurrentEkf, CurrentPrior, ErrorStateEkf, FilterParams, NonHolonomic,
};
use nalgebra::{Matrix3, Vector3};
use nav::{ImuSample, Navigator, PoseSample, Trajectory};
use std::sync::Arc;

/// Navigator name.
pub const NAME: &str = "pidr-window-ekf";

/// What the filter did on the last run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WindowRun {
    /// The network's estimates used, in time order.
    pub estimates: Vec<VelocityEstimate>,
    /// NIS of every velocity update (3 degrees of freedom each): `nis[i]` is the update by
    /// `estimates[i]` (at its time `t`).
    pub nis: Vec<f64>,
}

/// The windowed network fused in the error-state EKF.
#[derive(Clone, Debug)]
pub struct WindowEkf {
    model: Arc<WindowModel>,
    filter: FilterParams,
    nhc: Option<NonHolonomic>,
    current: Option<CurrentPrior>,
    last: Option<WindowRun>,
}

impl WindowEkf {
    /// A navigator of `model` with the filter parameters `filter` (mechanization and the IMU's
    /// noise figures set by the caller) and, when the model's configuration asks for it, the
    /// non-holonomic constraint `nhc`.
    pub fn new(model: Arc<WindowModel>, filter: FilterParams, nhc: NonHolonomic) -> Self {
        let nhc = model.config().use_nhc().then_some(nhc);
        let constrained = model.config().observability_constrained();
        Self {
            model,
            filter: filter.with_observability_constraint(constrained),
            nhc,
            current: None,
            last: None,
        }
    }

    /// The filter with water-current states of prior `prior` ([`baselines::ekf::current`]),
    /// when the model's configuration asks for them (`current_state`); `None`: still water.
    pub fn with_current(mut self, prior: Option<CurrentPrior>) -> Self {
        self.current = prior.filter(|_| self.model.config().current_state());
        self
    }

    /// What the filter did on the last run.
    pub fn last_run(&self) -> Option<&WindowRun> {
        self.last.as_ref()
    }

    /// The IMU samples the filter updates at: one per `update_interval_s` from the first
    /// full window on.
    pub fn update_epochs(&self, imu: &[ImuSample]) -> Vec<usize> {
        update_epochs(&self.model, imu)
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
        let estimates = self.model.predict_at(imu, &self.update_epochs(imu))?;
        let inflation = self.model.config().r_inflation();
        let correlation = self.model.correlation_factor();
        let mut ekf = CurrentEkf::new(self.filter, initial, imu[0].t, self.current)
            .map_err(super::super::pidr_ekf::from_baselines)?;
        let mut out = Vec::with_capacity(imu.len());
        out.push(ekf.ekf().pose());
        observe(0, ekf.ekf())?;
        let mut run = WindowRun {
            estimates: estimates.clone(),
            nis: Vec::with_capacity(estimates.len()),
        };
        let mut next = estimates.iter().peekable();
        for k in 1..imu.len() {
            ekf.predict(&imu[k - 1], &imu[k])
                .map_err(super::super::pidr_ekf::from_baselines)?;
            if let Some(e) = next.next_if(|e| e.index == k) {
                let z = BodyVelocity {
                    v_b: Vector3::from(e.v_b),
                    r: Matrix3::from_diagonal(&Vector3::from(std::array::from_fn(|c| {
                        e.variance[c] * inflation * correlation[c]
                    }))),
                };
                let outcome = ekf
                    .update_through_water(&z, None)
                    .map_err(super::super::pidr_ekf::from_baselines)?;
                run.nis.push(outcome.nis);
                if let Some(nhc) = &self.nhc {
                    ekf.update_through_water(nhc, None)
                        .map_err(super::super::pidr_ekf::from_baselines)?;
                }
            }
            out.push(ekf.ekf().pose());
            observe(k, ekf.ekf())?;
        }
        self.last = Some(run);
        Ok(out)
    }
}

impl Navigator for WindowEkf {
    fn name(&self) -> &str {
        NAME
    }

    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        self.run_observed(imu, initial, |_, _| Ok(()))
            .map_err(|e| e.into_nav(NAME))
    }
}

/// The IMU samples a filter of `model` updates at: one per `update_interval_s` from the first
/// full window on.
pub(crate) fn update_epochs(model: &WindowModel, imu: &[ImuSample]) -> Vec<usize> {
    let first = model.layout().first_end();
    let interval = model.config().update_interval_s();
    let mut out = Vec::new();
    let Some(start) = imu.get(first) else {
        return out;
    };
    let mut next = start.t;
    for (k, s) in imu.iter().enumerate().skip(first) {
        if s.t >= next - crate::data::GT_EPOCH_TOLERANCE_S {
            out.push(k);
            next += interval;
            if next <= s.t {
                next = s.t + interval;
            }
        }
    }
    out
}
