//! The `PiDR-EKF` navigator: batch inference of the measurement source over the IMU stream,
//! then the error-state EKF over the same stream with an update at every update epoch, and the
//! NIS record of the run.

use super::config::PidrEkfConfig;
use super::measurement::update_with_fix;
use super::noise::MeasurementNoise;
use super::{check_measurements, from_baselines, MeasurementSource, NAME};
use crate::data::{TrajectoryData, GT_EPOCH_TOLERANCE_S};
use crate::error::{invalid, Result};
use crate::model::TrainedModel;
use baselines::ekf::{chi_square_interval, chi_square_quantile, ErrorStateEkf};
use nav::{ImuSample, Navigator, PoseSample, Trajectory};
use std::path::Path;

/// Probability of the NIS intervals in [`NisSummary`].
pub const NIS_PROBABILITY: f64 = 0.95;

/// One measurement update.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdateRecord {
    /// Time \[s\].
    pub t: f64,
    /// Normalised innovation squared y^T S^-1 y.
    pub nis: f64,
}

/// NIS statistics of one run. For a consistent filter with white measurement noise, every NIS
/// is chi-square with `dof` degrees of freedom and the NIS sequence is white, so `count` times
/// the mean is chi-square with `count * dof` degrees of freedom.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NisSummary {
    /// Measurement dimension (3, 6 or 9).
    pub dof: usize,
    /// Number of updates.
    pub count: usize,
    /// Mean NIS (`dof` for a consistent filter).
    pub mean: f64,
    /// Two-sided [`NIS_PROBABILITY`] interval of the mean under consistency.
    pub mean_interval: (f64, f64),
    /// Fraction of updates whose NIS exceeds the [`NIS_PROBABILITY`] quantile of chi-square
    /// (`dof`) (1 - [`NIS_PROBABILITY`] for a consistent filter).
    pub fraction_above: f64,
}

impl NisSummary {
    /// Whether the mean NIS lies inside its interval.
    pub fn mean_is_consistent(&self) -> bool {
        self.mean >= self.mean_interval.0 && self.mean <= self.mean_interval.1
    }
}

/// What the filter did on one run.
#[derive(Clone, Debug, PartialEq)]
pub struct PidrEkfRun {
    /// Every update, in time order.
    pub updates: Vec<UpdateRecord>,
    /// Measurement dimension.
    pub dof: usize,
    /// The R diagonal used (p, v, eta) [SI^2].
    pub r_diagonal: [f64; 9],
    /// Update interval \[s\].
    pub update_interval_s: f64,
}

impl PidrEkfRun {
    /// NIS statistics; `None` without updates.
    ///
    /// # Errors
    /// [`Error::InvalidConfig`](crate::Error::InvalidConfig) from the chi-square quantiles (not expected for dof >= 1).
    pub fn nis_summary(&self) -> Result<Option<NisSummary>> {
        let count = self.updates.len();
        if count == 0 {
            return Ok(None);
        }
        let dof = self.dof as f64;
        let (lo, hi) =
            chi_square_interval(dof * count as f64, NIS_PROBABILITY).map_err(from_baselines)?;
        let q = chi_square_quantile(dof, NIS_PROBABILITY).map_err(from_baselines)?;
        let sum: f64 = self.updates.iter().map(|u| u.nis).sum();
        let above = self.updates.iter().filter(|u| u.nis > q).count();
        Ok(Some(NisSummary {
            dof: self.dof,
            count,
            mean: sum / count as f64,
            mean_interval: (lo / count as f64, hi / count as f64),
            fraction_above: above as f64 / count as f64,
        }))
    }
}

/// The PiDR-EKF navigator over a measurement source (by default the trained network).
#[derive(Clone, Debug)]
pub struct PidrEkf<S = TrainedModel> {
    source: S,
    config: PidrEkfConfig,
    noise: MeasurementNoise,
    r_diagonal: [f64; 9],
    update_interval_s: f64,
    last: Option<PidrEkfRun>,
}

impl PidrEkf<TrainedModel> {
    /// The navigator of a trained model with R calibrated on `training`
    /// ([`super::measurement_noise_from_training`]).
    ///
    /// # Errors
    /// As [`super::measurement_noise_from_training`] and [`PidrEkf::new`].
    pub fn from_training(
        model: TrainedModel,
        config: PidrEkfConfig,
        training: &[TrajectoryData],
    ) -> Result<Self> {
        let noise = super::measurement_noise_from_training(&model, training)?;
        Self::new(model, config, noise)
    }

    /// The navigator of the checkpoint in `dir`: the model ([`TrainedModel::load_any`]) and the
    /// measurement noise saved beside it ([`MeasurementNoise::load`]).
    ///
    /// # Errors
    /// As [`TrainedModel::load_any`], [`MeasurementNoise::load`] and [`PidrEkf::new`].
    pub fn load(dir: &Path, config: PidrEkfConfig) -> Result<Self> {
        let model = TrainedModel::load_any(dir)?;
        let noise = MeasurementNoise::load(dir)?;
        Self::new(model, config, noise)
    }
}

impl<S: MeasurementSource> PidrEkf<S> {
    /// A navigator over `source` with the validated `config` and the training statistics
    /// `noise`.
    ///
    /// # Errors
    /// [`Error::InvalidData`](crate::Error::InvalidData) for non-finite statistics; [`Error::InvalidConfig`](crate::Error::InvalidConfig) for
    /// `pidr-ekf.update_rate_hz` when it is unset and `noise` has no GT interval.
    pub fn new(source: S, config: PidrEkfConfig, noise: MeasurementNoise) -> Result<Self> {
        noise.check()?;
        let update_interval_s = match (config.update_rate_hz(), noise.gt_interval_s) {
            (Some(rate), _) => 1.0 / rate,
            (None, Some(dt)) => dt,
            (None, None) => {
                return Err(invalid(
                    "pidr-ekf.update_rate_hz",
                    "unset",
                    "a rate in Hz when the training data have no GT rate",
                ))
            }
        };
        Ok(Self {
            r_diagonal: noise.r_diagonal(&config, update_interval_s),
            source,
            config,
            noise,
            update_interval_s,
            last: None,
        })
    }

    /// The measurement source.
    pub fn source(&self) -> &S {
        &self.source
    }
    /// The configuration.
    pub fn config(&self) -> &PidrEkfConfig {
        &self.config
    }
    /// The training statistics.
    pub fn noise(&self) -> &MeasurementNoise {
        &self.noise
    }
    /// The R diagonal in use (p, v, eta) [SI^2].
    pub fn r_diagonal(&self) -> [f64; 9] {
        self.r_diagonal
    }
    /// The update interval \[s\].
    pub fn update_interval_s(&self) -> f64 {
        self.update_interval_s
    }
    /// What the filter did on the last run.
    pub fn last_run(&self) -> Option<&PidrEkfRun> {
        self.last.as_ref()
    }

    /// Measures with the source, then filters ([`PidrEkf::filter_measurements`]).
    ///
    /// # Errors
    /// Errors of the source, and as [`PidrEkf::filter_measurements`].
    pub fn run_observed(
        &mut self,
        imu: &[ImuSample],
        initial: &PoseSample,
        observe: impl FnMut(usize, &ErrorStateEkf) -> Result<()>,
    ) -> Result<Trajectory> {
        nav::navigator::validate_imu(imu)?;
        let measured = self.source.measure(imu)?;
        self.filter_measurements(imu, initial, &measured, observe)
    }

    /// Runs the filter from `initial` (taken at `imu[0].t`) with `measured` (one pose per IMU
    /// sample; only those at update epochs are used), calling `observe(k, &filter)` after epoch
    /// `k` (0 = the initial state). The first update is one interval after the start; an
    /// update epoch is the first IMU epoch at or after the scheduled time.
    ///
    /// # Errors
    /// Invalid IMU input; [`Error::InvalidData`](crate::Error::InvalidData) for measurements that do not match the IMU
    /// epochs or are not finite; a filter failure (non-finite state, covariance not positive
    /// definite) as [`Error::Nav`](crate::Error::Nav) wrapping the baselines error with its time; errors of
    /// `observe`.
    pub fn filter_measurements(
        &mut self,
        imu: &[ImuSample],
        initial: &PoseSample,
        measured: &[PoseSample],
        mut observe: impl FnMut(usize, &ErrorStateEkf) -> Result<()>,
    ) -> Result<Trajectory> {
        nav::navigator::validate_imu(imu)?;
        check_measurements(measured, imu, "PiDR-EKF measurements")?;
        let mut ekf = ErrorStateEkf::new(self.config.filter(), initial, imu[0].t);
        let mut out = Vec::with_capacity(imu.len());
        out.push(ekf.pose());
        observe(0, &ekf)?;
        let mut run = PidrEkfRun {
            updates: Vec::new(),
            dof: self.config.blocks().rows().len(),
            r_diagonal: self.r_diagonal,
            update_interval_s: self.update_interval_s,
        };
        let dt = self.update_interval_s;
        let mut next = imu[0].t + dt;
        for k in 1..imu.len() {
            ekf.predict(&imu[k - 1], &imu[k]).map_err(from_baselines)?;
            let t = imu[k].t;
            if t >= next - GT_EPOCH_TOLERANCE_S {
                let (outcome, _) = update_with_fix(
                    &mut ekf,
                    &measured[k],
                    &self.r_diagonal,
                    self.config.blocks(),
                )
                .map_err(from_baselines)?;
                run.updates.push(UpdateRecord {
                    t,
                    nis: outcome.nis,
                });
                next += dt;
                if next < t + GT_EPOCH_TOLERANCE_S {
                    // the interval is shorter than the IMU step: update at every epoch
                    next = t + dt;
                }
            }
            out.push(ekf.pose());
            observe(k, &ekf)?;
        }
        self.last = Some(run);
        Ok(out)
    }
}

impl<S: MeasurementSource> Navigator for PidrEkf<S> {
    fn name(&self) -> &str {
        NAME
    }

    /// Batch inference of the source over `imu`, then the filter from `initial`; one pose per
    /// IMU epoch. The run's NIS record is kept ([`PidrEkf::last_run`]).
    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        self.run_observed(imu, initial, |_, _| Ok(()))
            .map_err(|e| e.into_nav(NAME))
    }
}
