//! PiDR-EKF: the baselines 15-state error-state EKF propagated with the IMU rate samples and
//! updated with the PiDR network's outputs (p, v, eta) as measurements (the paper's PiDR-EKF
//! subsection).
//!
//! # Filter
//!
//! | item | here |
//! |---|---|
//! | state | [`baselines::ekf`] error state, blocks POS, VEL, ATT (psi, navigation frame), BA, BG; the paper's order p, v, eta, b_g, b_a maps block by block (H has zero bias columns) |
//! | propagation | [`baselines::ekf::ErrorStateEkf::predict`] between consecutive IMU samples |
//! | z | the network's pose at the update epoch: position NED, velocity NED, roll/pitch/yaw |
//! | H | [I 0 0 0 0; 0 I 0 0 0; 0 0 H_eta 0 0], H_eta the paper's map from the attitude misalignment psi to Euler-angle errors ([`baselines::ekf::h_eta`]); rows of unused blocks are dropped ([`measurement`]) |
//! | innovation | predicted minus measured, Euler differences (yaw in particular) wrapped to (-pi, pi] |
//! | R | diagonal, from the network's error on its **training** data (mean square) times the factor max(1, T_int / dt_u) of its time correlation, both measured on the training data, times an inflation factor (default [`config::DEFAULT_R_INFLATION`] = 1), or per-quantity overrides ([`noise`]) |
//! | update rate | `update_rate_hz`, default the GT rate of the training data (5 Hz robot, 1 Hz AUV) |
//! | output | one pose per IMU epoch (the filter estimate after any update at that epoch) |
//!
//! # Not independent: the filter may be over-confident
//!
//! The network computes its outputs from the same IMU samples the filter integrates, so its
//! measurement errors are correlated with the filter's process noise and with each other over
//! time (a smooth network's error changes slowly). The Kalman update assumes white measurement
//! noise independent of the process noise; violating that makes P too small (docs/physics.md
//! section 5). The paper neglects the correlation and compensates by a conservative inflation
//! of R; this module does the same and reports the normalised innovation squared of every update
//! ([`PidrEkfRun`], [`NisSummary`]) so users can see the filter's consistency. Note that NIS
//! alone cannot reveal time-correlated measurement errors (the estimate follows them, so the
//! innovations stay small); only the NEES against truth does (see the crate's
//! `tests/pidr_ekf.rs`).
//!
//! # Use
//!
//! ```no_run
//! use nav::Navigator;
//! use pidr::pidr_ekf::{measurement_noise_from_training, PidrEkf, PidrEkfConfig};
//! # fn get() -> (pidr::TrainedModel, Vec<pidr::TrajectoryData>, Vec<nav::ImuSample>, nav::PoseSample) { unimplemented!() }
//! let (model, training, imu, initial) = get();
//! let noise = measurement_noise_from_training(&model, &training)?;
//! let mut nav = PidrEkf::new(model, PidrEkfConfig::default(), noise)?;
//! let poses = nav.navigate(&imu, &initial)?;
//! println!("{:?}", nav.last_run().map(|r| r.nis_summary()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

pub mod config;
pub mod measurement;
pub mod navigator;
pub mod noise;

pub use config::{MeasurementBlocks, PidrEkfConfig, PidrEkfSpec, ROverride, ROverrideSpec};
pub use measurement::{pva_measurement, update_with_fix, PidrFix};
pub use navigator::{NisSummary, PidrEkf, PidrEkfRun, UpdateRecord};
pub use noise::{measurement_noise_from_training, MeasurementNoise};

use crate::data::GT_EPOCH_TOLERANCE_S;
use crate::error::{Error, Result};
use crate::model::TrainedModel;
use nav::{ImuSample, Trajectory};

/// Navigator name.
pub const NAME: &str = "PiDR-EKF";

/// Where the filter's measurements come from: the trained network, or anything else that maps
/// an IMU stream to one pose per sample (a fake network in tests, a closure).
pub trait MeasurementSource {
    /// One measured pose per IMU sample, with the samples' time stamps.
    ///
    /// # Errors
    /// The source's own errors (invalid stream, inference failure).
    fn measure(&self, imu: &[ImuSample]) -> Result<Trajectory>;
}

impl MeasurementSource for TrainedModel {
    /// Batch inference over the whole stream ([`TrainedModel::predict`]).
    fn measure(&self, imu: &[ImuSample]) -> Result<Trajectory> {
        self.predict(imu)
    }
}

impl<F> MeasurementSource for F
where
    F: Fn(&[ImuSample]) -> Result<Trajectory>,
{
    fn measure(&self, imu: &[ImuSample]) -> Result<Trajectory> {
        self(imu)
    }
}

/// Checks that `measured` has one finite pose per IMU sample at the same time stamps.
pub(crate) fn check_measurements(
    measured: &[nav::PoseSample],
    imu: &[ImuSample],
    what: &str,
) -> Result<()> {
    let bad = |reason: String| Error::InvalidData {
        trajectory: what.to_string(),
        reason,
    };
    if measured.len() != imu.len() {
        return Err(bad(format!(
            "the measurement source returned {} poses for {} IMU samples",
            measured.len(),
            imu.len()
        )));
    }
    for (k, (m, s)) in measured.iter().zip(imu).enumerate() {
        if (m.t - s.t).abs() > GT_EPOCH_TOLERANCE_S {
            return Err(bad(format!(
                "measurement {k} is at t = {} s, its IMU sample at {} s",
                m.t, s.t
            )));
        }
        let finite = m.p_n.is_finite()
            && m.v_n.is_finite()
            && m.c_b_n.matrix().iter().all(|x| x.is_finite());
        if !finite {
            return Err(bad(format!(
                "measurement {k} at t = {} s is not finite",
                m.t
            )));
        }
    }
    Ok(())
}

/// Maps a baselines error into this crate's error: an invalid parameter keeps its field, value
/// and range; a navigation error stays one; anything else is wrapped as a method error of
/// the PiDR-EKF.
pub fn from_baselines(e: baselines::Error) -> Error {
    match e {
        baselines::Error::InvalidParameter(p) => Error::InvalidConfig(p),
        baselines::Error::Nav(n) => Error::Nav(n),
        other => Error::Nav(nav::Error::Method {
            method: NAME.into(),
            source: Box::new(other),
        }),
    }
}
