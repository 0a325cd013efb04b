//! The `ekf-nhc` navigator: the error-state EKF aided by the non-holonomic constraint and by
//! zero-velocity updates at detected stops, for ground robots.
//!
//! At every IMU epoch the filter predicts. At a detected stop ([`super::stops`]: causal
//! windows, a small spread, means that match what the filter expects at rest when the stop
//! begins, and no departure from them since) it applies a zero-velocity update behind a NIS
//! gate (an IMU cannot tell rest from smooth
//! constant-velocity motion, and the gate rejects a ZUPT that the filter's own velocity
//! estimate contradicts). Otherwise, and after a rejected ZUPT, it applies the NHC every
//! `nhc.interval_s`.

use super::filter::ErrorStateEkf;
use super::hyperparams::EkfNhcParams;
use super::measurement::{MeasurementModel, NonHolonomic, NonHolonomicAt, ZeroVelocity};
use super::second_order::{body_velocity_hessians, with_second_order};
use super::stops::StopDetector;
use crate::error::Result;
use crate::morpi::sample_rate;
use nav::{ImuSample, Navigator, PoseSample, Trajectory};

/// Counts of what the filter did on the last run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct EkfRunStats {
    /// Epochs flagged as stops by the detector.
    pub stop_epochs: usize,
    /// Applied NHC updates.
    pub nhc_updates: usize,
    /// Applied zero-velocity updates.
    pub zupt_updates: usize,
    /// Zero-velocity updates rejected by the NIS gate.
    pub zupt_rejected: usize,
}

/// One NHC update: its innovation and the part of its covariance the state predicts.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NhcInnovation {
    /// Time \[s\].
    pub t: f64,
    /// Innovation y (predicted minus measured: the estimate's lateral and vertical body
    /// velocity at the constrained point, less the second-order terms' mean when the NHC
    /// carries them) [m/s].
    pub y: [f64; 2],
    /// The diagonal of S - R before the update [m^2/s^2]: H P H^T, plus the second-order
    /// terms' covariance when the NHC carries them (S = H P H^T + that + R).
    pub hph: [f64; 2],
    /// Its NIS y^T S^-1 y (2 degrees of freedom).
    pub nis: f64,
}

/// The NHC + ZUPT aided error-state EKF navigator.
#[derive(Clone, Debug)]
pub struct EkfNhc {
    params: EkfNhcParams,
    stats: EkfRunStats,
    nhc_innovations: Vec<NhcInnovation>,
}

impl EkfNhc {
    /// Navigator name.
    pub const NAME: &'static str = "ekf-nhc";

    /// A navigator with validated parameters.
    pub fn new(params: EkfNhcParams) -> Self {
        Self {
            params,
            stats: EkfRunStats::default(),
            nhc_innovations: Vec::new(),
        }
    }

    /// The parameters.
    pub fn params(&self) -> &EkfNhcParams {
        &self.params
    }

    /// What the filter did on the last run.
    pub fn stats(&self) -> &EkfRunStats {
        &self.stats
    }

    /// The NIS of every NHC update of the last run (2 degrees of freedom each), in order.
    pub fn nhc_nis(&self) -> impl ExactSizeIterator<Item = f64> + '_ {
        self.nhc_innovations.iter().map(|u| u.nis)
    }

    /// The innovations of the NHC updates of the last run (time, innovation, predicted
    /// variance, NIS), in order ([`super::nhc_fit`]).
    pub fn nhc_innovations(&self) -> &[NhcInnovation] {
        &self.nhc_innovations
    }

    /// Runs the filter, calling `observe(k, &filter)` after epoch `k` (0 = the initial state),
    /// e.g. to record covariances or NEES against truth.
    ///
    /// # Errors
    /// Invalid IMU input, a covariance that stops being positive definite, a non-finite state,
    /// or an error returned by `observe`.
    pub fn run_observed(
        &mut self,
        imu: &[ImuSample],
        initial: &PoseSample,
        observe: impl FnMut(usize, &ErrorStateEkf) -> Result<()>,
    ) -> Result<Trajectory> {
        self.run_aided(imu, initial, |_, _| Ok(()), observe)
    }

    /// [`EkfNhc::run_observed`] with more updates: `aid(k, &mut filter)` runs at every epoch
    /// `k >= 1` after the epoch's ZUPT or NHC update and before `observe`, and may apply any
    /// measurement (a learned speed, say); the ZUPT and NHC stay as configured.
    ///
    /// # Errors
    /// As [`EkfNhc::run_observed`], and errors of `aid`.
    pub fn run_aided(
        &mut self,
        imu: &[ImuSample],
        initial: &PoseSample,
        mut aid: impl FnMut(usize, &mut ErrorStateEkf) -> Result<()>,
        mut observe: impl FnMut(usize, &ErrorStateEkf) -> Result<()>,
    ) -> Result<Trajectory> {
        nav::navigator::validate_imu(imu)?;
        self.stats = EkfRunStats::default();
        self.nhc_innovations.clear();
        let mut ekf = ErrorStateEkf::new(self.params.filter(), initial, imu[0].t);
        let mut out = Vec::with_capacity(imu.len());
        out.push(ekf.pose());
        observe(0, &ekf)?;
        if imu.len() < 2 {
            return Ok(out);
        }
        let fs = sample_rate(imu)?;
        let nhc_every = ((self.params.nhc().interval() * fs).round() as usize).max(1);
        let nhc = NonHolonomic {
            lateral_sigma: self.params.nhc().lateral_sigma(),
            vertical_sigma: self.params.nhc().vertical_sigma(),
        };
        let mut zupt = match self.params.zupt() {
            Some(z) => {
                let gate = z
                    .gate_probability()
                    .map(ErrorStateEkf::gate::<3>)
                    .transpose()?;
                let detector =
                    StopDetector::new(z, imu, fs, self.params.filter().accel_noise_density())?;
                Some((ZeroVelocity { sigma: z.sigma() }, detector, gate))
            }
            None => None,
        };
        for k in 1..imu.len() {
            ekf.predict(&imu[k - 1], &imu[k])?;
            let mut zupt_applied = false;
            if let Some((model, detector, gate)) = &mut zupt {
                if detector.at_rest(k, &ekf) {
                    self.stats.stop_epochs += 1;
                    zupt_applied = ekf.update(model, *gate)?.accepted;
                    if zupt_applied {
                        self.stats.zupt_updates += 1;
                    } else {
                        self.stats.zupt_rejected += 1;
                    }
                }
            }
            if !zupt_applied && k % nhc_every == 0 {
                let lever = self.params.nhc_imu_from_point_m();
                let m = if lever == [0.0; 3] {
                    nhc.linearize(ekf.nominal())
                } else {
                    let w = imu[k].w_b;
                    NonHolonomicAt {
                        nhc,
                        imu_from_point_m: lever,
                        w_b: [w.x(), w.y(), w.z()],
                    }
                    .linearize(ekf.nominal())
                };
                let r_nhc = m.r.diagonal();
                let m = if self.params.nhc().second_order() {
                    let q = body_velocity_hessians(ekf.nominal(), [1, 2]);
                    with_second_order(&m, &q, ekf.covariance())
                } else {
                    m
                };
                // what the innovation's variance has besides the NHC's own noise (with the
                // second-order terms, their covariance too)
                let hph =
                    (m.h * ekf.covariance() * m.h.transpose()).diagonal() + m.r.diagonal() - r_nhc;
                let outcome = ekf.update_with(&m, None)?;
                self.nhc_innovations.push(NhcInnovation {
                    t: imu[k].t,
                    y: [m.innovation[0], m.innovation[1]],
                    hph: [hph[0], hph[1]],
                    nis: outcome.nis,
                });
                self.stats.nhc_updates += 1;
            }
            aid(k, &mut ekf)?;
            out.push(ekf.pose());
            observe(k, &ekf)?;
        }
        Ok(out)
    }
}

impl Navigator for EkfNhc {
    fn name(&self) -> &str {
        Self::NAME
    }

    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        self.run_observed(imu, initial, |_, _| Ok(()))
            .map_err(|e| e.into_nav(Self::NAME))
    }
}
