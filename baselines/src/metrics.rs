//! The paper's trajectory metrics (section IV-B), exactly as defined there.
//!
//! With p_hat(t_i) the estimate and p(t_i) the ground truth at epoch t_i, i = 1..N:
//!
//! | metric | definition |
//! |---|---|
//! | ATE_i | norm(p_hat(t_i) - p(t_i)) |
//! | PRMSE | sqrt(mean_i ATE_i^2) |
//! | MATE | mean_i ATE_i |
//! | FDE | ATE at the last epoch |
//! | TDE [%] | PRMSE / D * 100, D = ground-truth path length |
//!
//! The norm is horizontal (north, east) for the ground robot and 3D for the AUV
//! ([`ErrorPlane`]); D is measured in the same plane. Pass D explicitly when the ground truth
//! is noisy: the polyline through noisy samples is longer than the path (each step of length
//! s gains about 2 sigma^2 / s per axis pair; for 5 Hz GT of a 0.13 m/s robot with 2 cm noise
//! the polyline is 80 % too long). With `None`, D is the polyline through `truth`, which is
//! right for noise-free truth.
//!
//! **Epochs.** A dense solution (one pose per IMU epoch) is evaluated at the ground-truth epochs
//! that fall inside its time span, the estimate being linearly interpolated to each GT time
//! ([`evaluate_at_truth_epochs`]). A sparse solution (MoRPI has a position only at its segment
//! ends) is evaluated at its own epochs against linearly interpolated truth
//! ([`evaluate_at_estimate_epochs`]). Linear interpolation of a 100-120 Hz solution to 1-5 Hz GT
//! epochs adds an error of order a dt^2 / 8, far below a millimetre.
//!
//! **TDE.** We compute TDE by its definition. The paper's TDE column is not always PRMSE / D:
//! its PiDR row for R5 gives PRMSE 0.3 m with TDE 18 % (D would be 1.7 m on a 38 m leg), and its
//! AUV 3D-INS and PiDR rows imply different D for the same test set (about 285 m and 700 m).
//! Compare our TDE with the paper's only beside this note.

use crate::error::{Error, Result};
use nav::{Nav, PoseSample, Vec3};

/// Which position components enter the error norm and the path length.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorPlane {
    /// North and east only (ground robot).
    Horizontal,
    /// North, east and down (AUV).
    Spatial,
}

impl ErrorPlane {
    /// The norm of a position difference in this plane \[m\].
    pub fn norm(&self, d: &Vec3<Nav>) -> f64 {
        match self {
            ErrorPlane::Horizontal => d.x().hypot(d.y()),
            ErrorPlane::Spatial => d.norm(),
        }
    }
}

/// The paper's metrics of one trajectory, with the per-epoch error series for plots.
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryMetrics {
    /// Position root-mean-square error \[m\].
    pub prmse: f64,
    /// Mean absolute trajectory error \[m\].
    pub mate: f64,
    /// Final distance error (ATE at the last epoch) \[m\].
    pub fde: f64,
    /// Total distance error PRMSE / D * 100 [%] (by definition; see the module doc).
    pub tde_percent: f64,
    /// Ground-truth path length D \[m\].
    pub path_length: f64,
    /// (t_i \[s\], ATE_i \[m\]) at every evaluated epoch.
    pub series: Vec<(f64, f64)>,
}

/// Length of the polyline through the trajectory's positions in `plane` \[m\].
pub fn polyline_length(truth: &[PoseSample], plane: ErrorPlane) -> f64 {
    truth
        .windows(2)
        .map(|w| plane.norm(&(w[1].p_n - w[0].p_n)))
        .sum()
}

/// Relative time tolerance for an epoch to count as inside a series' span (round-off of time
/// stamps built as k * dt).
const TIME_EPS: f64 = 1e-9;

fn tolerance(t: f64) -> f64 {
    TIME_EPS * t.abs().max(1.0)
}

/// Checks that a series is non-empty, finite in time and strictly increasing.
fn check_series(what: &str, traj: &[PoseSample]) -> Result<()> {
    if traj.is_empty() {
        return Err(Error::TimeSeries {
            what: what.into(),
            reason: "empty".into(),
        });
    }
    for (i, w) in traj.windows(2).enumerate() {
        if w[1].t.is_nan() || w[1].t <= w[0].t {
            return Err(Error::TimeSeries {
                what: what.into(),
                reason: format!(
                    "time not strictly increasing at sample {}: {} s after {} s",
                    i + 1,
                    w[1].t,
                    w[0].t
                ),
            });
        }
    }
    Ok(())
}

/// Linear interpolation of the position at time `t`; `None` outside the series' time span
/// (a tolerance of 1e-9 relative covers round-off at the ends). `traj` must be time-ordered.
pub fn interpolate_position(traj: &[PoseSample], t: f64) -> Option<Vec3<Nav>> {
    let first = traj.first()?;
    let last = traj.last()?;
    let eps = tolerance(t);
    if t < first.t - eps || t > last.t + eps {
        return None;
    }
    let t = t.clamp(first.t, last.t);
    // first index with time > t
    let hi = traj.partition_point(|p| p.t <= t);
    if hi == 0 {
        return Some(first.p_n);
    }
    if hi == traj.len() {
        return Some(last.p_n);
    }
    let (a, b) = (&traj[hi - 1], &traj[hi]);
    let s = (t - a.t) / (b.t - a.t);
    Some(a.p_n + (b.p_n - a.p_n) * s)
}

/// The metrics from an error series and a path length.
///
/// # Errors
/// [`Error::TimeSeries`] for an empty series; [`Error::InvalidParameter`] for a path length that
/// is not positive and finite.
pub fn metrics_from_errors(series: Vec<(f64, f64)>, path_length: f64) -> Result<TrajectoryMetrics> {
    let Some(&(_, fde)) = series.last() else {
        return Err(Error::TimeSeries {
            what: "error series".into(),
            reason: "no epoch to evaluate (the estimate and the truth do not overlap)".into(),
        });
    };
    if !(path_length.is_finite() && path_length > 0.0) {
        return Err(Error::InvalidParameter {
            field: "path_length".into(),
            value: path_length.to_string(),
            allowed: "a finite value > 0 (the truth must move)".into(),
        });
    }
    let n = series.len() as f64;
    let mate = series.iter().map(|e| e.1).sum::<f64>() / n;
    let prmse = (series.iter().map(|e| e.1 * e.1).sum::<f64>() / n).sqrt();
    Ok(TrajectoryMetrics {
        prmse,
        mate,
        fde,
        tde_percent: prmse / path_length * 100.0,
        path_length,
        series,
    })
}

/// Evaluates a dense estimate at the ground-truth epochs inside its time span (the estimate is
/// linearly interpolated to each GT time). D is `path_length`, or with `None` the polyline
/// length of all of `truth` (see the module doc on noisy truth).
///
/// # Errors
/// [`Error::TimeSeries`] for empty or unordered series or no overlap; [`Error::NonFinite`] for
/// a non-finite error.
pub fn evaluate_at_truth_epochs(
    estimate: &[PoseSample],
    truth: &[PoseSample],
    plane: ErrorPlane,
    path_length: Option<f64>,
) -> Result<TrajectoryMetrics> {
    check_series("estimate", estimate)?;
    check_series("truth", truth)?;
    let mut series = Vec::with_capacity(truth.len());
    for gt in truth {
        if let Some(p) = interpolate_position(estimate, gt.t) {
            series.push((gt.t, finite(plane.norm(&(p - gt.p_n)), gt.t)?));
        }
    }
    let d = path_length.unwrap_or_else(|| polyline_length(truth, plane));
    metrics_from_errors(series, d)
}

/// Evaluates an estimate at its own epochs against linearly interpolated truth (for sparse
/// solutions such as MoRPI's segment ends). Epochs outside the truth's span are skipped. D as
/// in [`evaluate_at_truth_epochs`].
///
/// # Errors
/// As [`evaluate_at_truth_epochs`].
pub fn evaluate_at_estimate_epochs(
    estimate: &[PoseSample],
    truth: &[PoseSample],
    plane: ErrorPlane,
    path_length: Option<f64>,
) -> Result<TrajectoryMetrics> {
    check_series("estimate", estimate)?;
    check_series("truth", truth)?;
    let mut series = Vec::with_capacity(estimate.len());
    for est in estimate {
        if let Some(p) = interpolate_position(truth, est.t) {
            series.push((est.t, finite(plane.norm(&(est.p_n - p)), est.t)?));
        }
    }
    let d = path_length.unwrap_or_else(|| polyline_length(truth, plane));
    metrics_from_errors(series, d)
}

fn finite(x: f64, t: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::NonFinite {
            what: "position error".into(),
            t,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::Rotation;

    fn pose(t: f64, n: f64, e: f64, d: f64) -> PoseSample {
        PoseSample {
            t,
            p_n: Vec3::new(n, e, d),
            v_n: Vec3::zeros(),
            c_b_n: Rotation::identity(),
            geodetic: None,
        }
    }

    /// Hand-computed: truth along north at 1 m/s for 4 s (D = 4 m); estimate offset east by
    /// 0, 1, 2, 2, 3 m and down by 5 m.
    fn hand_case() -> (Vec<PoseSample>, Vec<PoseSample>) {
        let truth: Vec<_> = (0..5).map(|k| pose(k as f64, k as f64, 0.0, 0.0)).collect();
        let offsets = [0.0, 1.0, 2.0, 2.0, 3.0];
        let est: Vec<_> = (0..5)
            .map(|k| pose(k as f64, k as f64, offsets[k], 5.0))
            .collect();
        (est, truth)
    }

    #[test]
    fn horizontal_metrics_match_hand_values() {
        let (est, truth) = hand_case();
        let m = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap();
        // ATE = 0, 1, 2, 2, 3: mean 8/5, mean square 18/5
        assert!((m.mate - 1.6).abs() < 1e-12);
        assert!((m.prmse - 3.6f64.sqrt()).abs() < 1e-12);
        assert!((m.fde - 3.0).abs() < 1e-12);
        assert!((m.path_length - 4.0).abs() < 1e-12);
        assert!((m.tde_percent - 3.6f64.sqrt() / 4.0 * 100.0).abs() < 1e-10);
        assert_eq!(m.series.len(), 5);
        assert_eq!(m.series[2], (2.0, 2.0));
    }

    #[test]
    fn spatial_metrics_include_the_vertical_error() {
        let (est, truth) = hand_case();
        let m = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Spatial, None).unwrap();
        // ATE_0 = 5, ATE_4 = sqrt(9 + 25)
        assert!((m.series[0].1 - 5.0).abs() < 1e-12);
        assert!((m.fde - 34f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn interpolation_is_linear_and_bounded() {
        let traj = vec![pose(0.0, 0.0, 0.0, 0.0), pose(2.0, 4.0, -2.0, 0.0)];
        let p = interpolate_position(&traj, 0.5).unwrap();
        assert!((p - Vec3::new(1.0, -0.5, 0.0)).norm() < 1e-12);
        assert_eq!(interpolate_position(&traj, 2.0).unwrap().x(), 4.0);
        assert!(interpolate_position(&traj, 2.1).is_none());
        assert!(interpolate_position(&traj, -0.1).is_none());
        // round-off just past the end still counts as the end
        assert!(interpolate_position(&traj, 2.0 + 1e-12).is_some());
    }

    #[test]
    fn dense_estimate_is_interpolated_to_sparse_truth_epochs() {
        // estimate at 10 Hz, exactly 1 m east of the truth; truth at 1 Hz on a straight line
        let est: Vec<_> = (0..=30)
            .map(|k| pose(k as f64 * 0.1, k as f64 * 0.1, 1.0, 0.0))
            .collect();
        let truth: Vec<_> = (0..=3)
            .map(|k| pose(k as f64, k as f64, 0.0, 0.0))
            .collect();
        let m = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap();
        assert_eq!(m.series.len(), 4);
        assert!(m.series.iter().all(|e| (e.1 - 1.0).abs() < 1e-12));
    }

    #[test]
    fn sparse_estimate_is_evaluated_at_its_own_epochs() {
        let truth: Vec<_> = (0..=4)
            .map(|k| pose(k as f64, k as f64, 0.0, 0.0))
            .collect();
        // two segment ends at 1.5 s and 3.5 s, each 0.5 m behind along north
        let est = vec![pose(1.5, 1.0, 0.0, 0.0), pose(3.5, 3.0, 0.0, 0.0)];
        let m = evaluate_at_estimate_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap();
        assert_eq!(m.series, vec![(1.5, 0.5), (3.5, 0.5)]);
        assert!((m.path_length - 4.0).abs() < 1e-12);
    }

    #[test]
    fn non_overlapping_series_are_an_error() {
        let truth = vec![pose(10.0, 0.0, 0.0, 0.0), pose(11.0, 1.0, 0.0, 0.0)];
        let est = vec![pose(0.0, 0.0, 0.0, 0.0), pose(1.0, 1.0, 0.0, 0.0)];
        let err = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap_err();
        assert!(err.to_string().contains("overlap"), "{err}");
    }

    #[test]
    fn unordered_truth_is_an_error() {
        let truth = vec![pose(1.0, 0.0, 0.0, 0.0), pose(1.0, 1.0, 0.0, 0.0)];
        let err =
            evaluate_at_truth_epochs(&truth, &truth, ErrorPlane::Horizontal, None).unwrap_err();
        assert!(matches!(err, Error::TimeSeries { .. }), "{err}");
    }

    #[test]
    fn stationary_truth_has_no_tde() {
        let truth = vec![pose(0.0, 0.0, 0.0, 0.0), pose(1.0, 0.0, 0.0, 0.0)];
        let err =
            evaluate_at_truth_epochs(&truth, &truth, ErrorPlane::Horizontal, None).unwrap_err();
        assert!(err.to_string().contains("path_length"), "{err}");
    }
}
