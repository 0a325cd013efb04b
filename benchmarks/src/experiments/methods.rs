//! Running every method of the study on one trajectory and scoring it with the paper's
//! metrics against the noise-free truth at the GT epochs.

use super::data::TrajectoryRecord;
use anyhow::{Context, Result};
use baselines::metrics::{
    evaluate_at_estimate_epochs, evaluate_at_truth_epochs, TrajectoryMetrics,
};
use baselines::morpi::MorpiCalibration;
use baselines::{Baseline, BaselinesConfig, Method};
use nav::{Navigator, PoseSample};
use serde::{Deserialize, Serialize};

/// Most points kept per plotted series (tracks and ATE curves are thinned to this).
pub const MAX_PLOT_POINTS: usize = 1500;

/// Display names of the methods, as in the paper's tables.
pub mod names {
    /// Planar INS.
    pub const INS_2D: &str = "2D INS";
    /// 3D INS.
    pub const INS_3D: &str = "3D INS";
    /// MoRPI, accelerometer variant.
    pub const MORPI_A: &str = "MoRPI-A";
    /// MoRPI, gyro variant.
    pub const MORPI_G: &str = "MoRPI-G";
    /// Aided EKF baseline (NHC + ZUPT).
    pub const EKF_NHC: &str = "EKF-NHC";
    /// MoRPI-PINN (re-derivation).
    pub const MORPI_PINN: &str = "MoRPI-PINN";
    /// PiDR.
    pub const PIDR: &str = "PiDR";
    /// PiDR-EKF.
    pub const PIDR_EKF: &str = "PiDR-EKF";
    /// Closed-form physical reference.
    pub const INS_REFERENCE: &str = "unaided-INS reference";
}

/// The score of one method on one trajectory, with thinned series for figures.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Evaluation {
    /// Method display name.
    pub method: String,
    /// Trajectory name.
    pub trajectory: String,
    /// PRMSE \[m\].
    pub prmse_m: f64,
    /// MATE \[m\].
    pub mate_m: f64,
    /// FDE \[m\].
    pub fde_m: f64,
    /// TDE = PRMSE / D * 100 [%].
    pub tde_pct: f64,
    /// D \[m\].
    pub path_length_m: f64,
    /// Evaluated epochs.
    pub epochs: usize,
    /// (t \[s\], ATE \[m\]), thinned.
    pub ate: Vec<[f64; 2]>,
    /// (t \[s\], north, east, down \[m\]) of the estimate, thinned.
    pub track: Vec<[f64; 4]>,
}

impl Evaluation {
    /// From metrics and the estimate.
    pub fn new(
        method: &str,
        trajectory: &str,
        m: &TrajectoryMetrics,
        estimate: &[PoseSample],
    ) -> Self {
        Self {
            method: method.into(),
            trajectory: trajectory.into(),
            prmse_m: m.prmse,
            mate_m: m.mate,
            fde_m: m.fde,
            tde_pct: m.tde_percent,
            path_length_m: m.path_length,
            epochs: m.series.len(),
            ate: thin(&m.series).into_iter().map(|(t, e)| [t, e]).collect(),
            track: track_of(estimate),
        }
    }
}

/// Every `k`-th element so that at most [`MAX_PLOT_POINTS`] remain (the last one is kept).
pub fn thin<T: Copy>(v: &[T]) -> Vec<T> {
    if v.len() <= MAX_PLOT_POINTS {
        return v.to_vec();
    }
    let k = v.len().div_ceil(MAX_PLOT_POINTS);
    let mut out: Vec<T> = v.iter().step_by(k).copied().collect();
    if !(v.len() - 1).is_multiple_of(k) {
        out.push(v[v.len() - 1]);
    }
    out
}

/// The thinned (t, n, e, d) track of a trajectory.
pub fn track_of(poses: &[PoseSample]) -> Vec<[f64; 4]> {
    thin(poses)
        .iter()
        .map(|p| [p.t, p.p_n.x(), p.p_n.y(), p.p_n.z()])
        .collect()
}

/// Scores a dense estimate (one pose per IMU epoch) at the truth's GT epochs.
///
/// # Errors
/// No overlap or non-finite errors.
pub fn score(method: &str, rec: &TrajectoryRecord, estimate: &[PoseSample]) -> Result<Evaluation> {
    let m = evaluate_at_truth_epochs(
        estimate,
        &rec.truth_at_gt,
        rec.plane,
        Some(rec.path_length_m),
    )
    .with_context(|| format!("evaluating {method} on {}", rec.name))?;
    Ok(Evaluation::new(method, &rec.name, &m, estimate))
}

/// Fits the MoRPI gain of `method` on training records (noise-free path lengths, as
/// [`MorpiCalibration::fit_with_lengths`] asks).
///
/// # Errors
/// Calibration failures (no peaks, zero length).
pub fn calibrate_morpi(
    config: &BaselinesConfig,
    method: Method,
    training: &[&TrajectoryRecord],
) -> Result<MorpiCalibration> {
    let params = config
        .morpi_params(method)
        .with_context(|| format!("{method} is not a MoRPI method"))?;
    let pairs: Vec<(&[nav::ImuSample], f64)> = training
        .iter()
        .map(|r| (r.imu.as_slice(), r.path_length_m))
        .collect();
    Ok(MorpiCalibration::fit_with_lengths(&params, &pairs)?)
}

/// Runs a baseline on a record and scores it (MoRPI at its own segment-end epochs).
///
/// # Errors
/// Navigation or evaluation failures, naming the method and trajectory.
pub fn run_baseline(
    config: &BaselinesConfig,
    method: Method,
    display: &str,
    morpi_gain: Option<f64>,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let mut nav: Baseline = config.baseline(method, morpi_gain)?;
    let est = nav
        .navigate_checked(&rec.imu, &rec.initial())
        .with_context(|| format!("{display} on {}", rec.name))?;
    match &nav {
        Baseline::Morpi(m) => {
            let sparse = m.segment_end_poses();
            let metrics =
                evaluate_at_estimate_epochs(sparse, &rec.truth, rec.plane, Some(rec.path_length_m))
                    .with_context(|| format!("evaluating {display} on {}", rec.name))?;
            Ok(Evaluation::new(display, &rec.name, &metrics, &est))
        }
        _ => score(display, rec, &est),
    }
}

/// Runs a trained network on a record and scores it.
///
/// # Errors
/// Inference or evaluation failures.
pub fn run_model(
    model: &pidr::TrainedModel,
    display: &str,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let est = model
        .predict(&rec.imu)
        .map_err(anyhow::Error::from)
        .and_then(|est| {
            nav::plausibility::check_solution(&rec.imu, &rec.initial(), &est)?;
            Ok(est)
        })
        .with_context(|| format!("{display} on {}", rec.name))?;
    score(display, rec, &est)
}
