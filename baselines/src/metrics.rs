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
//! Beside them, two figures of the inertial-odometry literature, so that a table can be read
//! against RoNIN-, TLIO- and AI-IMU-style papers (not the PiDR paper's):
//!
//! | metric | definition |
//! |---|---|
//! | Drift [%] | FDE / D * 100: the final position error per distance travelled |
//! | RTE | relative trajectory error over windows of Delta seconds ([`relative_trajectory_error`]) |
//!
//! Drift is not TDE: TDE divides the RMS error over the whole run by D, Drift the error at the
//! end. Neither is KITTI's t_rel (AI-IMU's figure: the mean relative translation error over
//! sub-paths of 100-800 m, in % of their length), which needs sub-paths of hundreds of metres.
//!
//! The norm is horizontal (north, east) for the ground robot and 3D for the AUV
//! ([`ErrorPlane`]); D is measured in the same plane. Pass D explicitly when the ground truth
//! is noisy: the polyline through noisy samples is longer than the path (each step of length
//! s gains about 2 sigma^2 / s per axis pair; for 5 Hz GT of a 0.13 m/s robot with 2 cm noise
//! the polyline is 80 % too long). With `None`, D is the polyline through `truth`, which is
//! right for noise-free truth.
//!
//! **Epochs and coverage.** A dense solution (one pose per IMU epoch) is evaluated at *every*
//! reference epoch, the estimate being linearly interpolated to each reference time
//! ([`evaluate_at_truth_epochs`]); every method is so scored at the same epochs. An estimate
//! must span the reference: its first epoch at most one reference period after the reference's
//! first, its last at most one period before the reference's last (reference epochs in that
//! end margin take the estimate's end value). Anything shorter is an [`Error::Uncovered`] naming
//! the interval it leaves out: a truncated estimate would otherwise be scored on its first
//! seconds only and top every table. [`evaluate_covered`] with [`Coverage::AllowPartial`]
//! scores what is covered and reports the fraction in [`TrajectoryMetrics::coverage`]. A sparse solution (MoRPI has a position only at its segment
//! ends) is evaluated at its own epochs against linearly interpolated truth
//! ([`evaluate_at_estimate_epochs`]). Linear interpolation of a 100-120 Hz solution to 1-5 Hz GT
//! epochs adds an error of order a dt^2 / 8, far below a millimetre.
//!
//! **TDE.** We compute TDE by its definition. The paper's TDE column is not always PRMSE / D:
//! its PiDR row for R5 gives PRMSE 0.3 m with TDE 18 % (D would be 1.7 m on a 38 m leg), and its
//! AUV 3D-INS and PiDR rows imply different D for the same test set (about 285 m and 700 m).
//! Compare our TDE with the paper's only beside this note.

use crate::error::{Error, Result};
use nav::validate::InvalidParameter;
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

    /// The component of a position difference in this plane (down zeroed for
    /// [`ErrorPlane::Horizontal`]).
    pub fn project(&self, d: &Vec3<Nav>) -> Vec3<Nav> {
        match self {
            ErrorPlane::Horizontal => Vec3::new(d.x(), d.y(), 0.0),
            ErrorPlane::Spatial => *d,
        }
    }
}

/// RoNIN's window of the relative trajectory error: one minute \[s\].
pub const RTE_WINDOW_S: f64 = 60.0;

/// The relative trajectory error (RTE) of an error series over windows of `window_s` seconds
/// \[m\]; `None` for fewer than two epochs.
///
/// Definition (RoNIN: S. Herath, H. Yan and Y. Furukawa, "RoNIN: Robust Neural Inertial
/// Navigation in the Wild", ICRA 2020, the evaluation section's metric definitions, in words
/// there, and `compute_ate_rte` of its released code): with e_i = p_hat(t_i) - p(t_i) the
/// position error at epoch i in the evaluation plane, and for each epoch i the first epoch
/// j(i) with t_j >= t_i + Delta,
///
/// RTE = sqrt( mean_i norm(e_j(i) - e_i)^2 )
///
/// over every i that has such a j: the RMS over windows starting at every epoch of the drift
/// accumulated inside the window, the window's start aligned (an error carried into the window
/// does not count). On evenly spaced epochs every window is exactly Delta long.
///
/// **A run shorter than Delta** (t_N - t_1 < Delta, no whole window) is scaled as RoNIN does:
/// the drift over the whole run, scaled to the window, norm(e_N - e_1) Delta / (t_N - t_1).
/// RoNIN scales by (samples per Delta) / N instead of Delta / (t_N - t_1): the same up to one
/// sample period in the duration (0.2 % for a 46 s run at 10 Hz).
///
/// **Norm.** The Euclidean norm of the plane, as our ATE. RoNIN's released code averages the
/// squared error over the axes too (`np.mean(err ** 2)`), so its ATE and RTE are ours divided
/// by sqrt(2) on the horizontal plane (sqrt(3) in 3D): divide before comparing with its tables.
pub fn relative_trajectory_error(errors: &[(f64, Vec3<Nav>)], window_s: f64) -> Option<f64> {
    let (first, last) = (errors.first()?, errors.last()?);
    if errors.len() < 2 {
        return None;
    }
    let duration = last.0 - first.0;
    if duration < window_s - tolerance(window_s) {
        return Some((last.1 - first.1).norm() * window_s / duration);
    }
    let (mut sum, mut count, mut j) = (0.0, 0usize, 0usize);
    for (i, (t, e)) in errors.iter().enumerate() {
        let end = t + window_s;
        j = j.max(i + 1);
        while j < errors.len() && errors[j].0 < end - tolerance(end) {
            j += 1;
        }
        let Some(&(_, e_end)) = errors.get(j) else {
            break;
        };
        let drift = e_end - *e;
        sum += drift.dot(&drift);
        count += 1;
    }
    Some((sum / count as f64).sqrt())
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
    pub tde_pct: f64,
    /// Final drift FDE / D * 100 [%] (see the module doc).
    pub drift_pct: f64,
    /// Relative trajectory error over windows of [`Self::rte_window_s`] \[m\]
    /// ([`relative_trajectory_error`]); `None` with fewer than two evaluated epochs.
    pub rte: Option<f64>,
    /// The RTE window Delta \[s\] ([`RTE_WINDOW_S`] unless [`Self::with_rte_window`] set another).
    pub rte_window_s: f64,
    /// Ground-truth path length D \[m\].
    pub path_length: f64,
    /// (t_i \[s\], ATE_i \[m\]) at every evaluated epoch.
    pub series: Vec<(f64, f64)>,
    /// (t_i \[s\], e_i \[m\]): the error vectors in the evaluation plane
    /// ([`ErrorPlane::project`]) at the same epochs.
    pub errors: Vec<(f64, Vec3<Nav>)>,
    /// Fraction of the reference epochs that were evaluated (1 unless
    /// [`Coverage::AllowPartial`] scored a partial estimate).
    pub coverage: f64,
}

impl TrajectoryMetrics {
    /// The same metrics with the RTE over windows of `window_s` seconds.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a window that is not finite and positive.
    pub fn with_rte_window(mut self, window_s: f64) -> Result<Self> {
        let window_s = nav::validate::positive("rte_window_s", window_s)?;
        self.rte = relative_trajectory_error(&self.errors, window_s);
        self.rte_window_s = window_s;
        Ok(self)
    }
}

/// What to do with an estimate that does not span the reference.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Coverage {
    /// Refuse it ([`Error::Uncovered`]).
    Full,
    /// Score the reference epochs it covers and report the fraction.
    AllowPartial,
}

/// Length of the polyline through the trajectory's positions in `plane` \[m\].
pub fn polyline_length(truth: &[PoseSample], plane: ErrorPlane) -> f64 {
    truth
        .windows(2)
        .map(|w| plane.norm(&(w[1].p_n - w[0].p_n)))
        .sum()
}

/// Length of a possibly noisy reference in `plane` \[m\], with the noise's inflation removed.
///
/// The rule: estimate the white position noise sigma per axis from the second differences of
/// the reference (for white noise they have variance 6 sigma^2; the median absolute deviation
/// makes the estimate robust to the motion's own curvature and to outliers), take the largest
/// axis value, and measure the polyline through the reference decimated so that consecutive
/// kept points are at least 20 sigma apart (the last point is always kept). A step of length s
/// between noisy points is too long by about sigma^2 / s per axis pair, so 20 sigma steps keep
/// the inflation near 0.25 %; the chords cut the path's curves by s^2 / (24 R^2) relative, below
/// 1 % for any radius above 1.3 s. Noise-free truth (sigma = 0) keeps every point and gives the
/// plain polyline.
pub fn path_length_denoised(truth: &[PoseSample], plane: ErrorPlane) -> f64 {
    let sigma = position_noise_sigma(truth, plane);
    let min_step = 20.0 * sigma;
    if truth.len() < 2 || min_step == 0.0 {
        return polyline_length(truth, plane);
    }
    let mut length = 0.0;
    let mut kept = truth[0].p_n;
    for (i, p) in truth.iter().enumerate().skip(1) {
        let step = plane.norm(&(p.p_n - kept));
        if step >= min_step || i == truth.len() - 1 {
            length += step;
            kept = p.p_n;
        }
    }
    length
}

/// A robust estimate of the white position noise of a reference \[m\] (the largest over the
/// axes of `plane`): the median absolute deviation of the second differences, scaled to a
/// standard deviation (/ 0.6745) and divided by sqrt(6).
pub fn position_noise_sigma(truth: &[PoseSample], plane: ErrorPlane) -> f64 {
    if truth.len() < 4 {
        return 0.0;
    }
    let axes = match plane {
        ErrorPlane::Horizontal => 2,
        ErrorPlane::Spatial => 3,
    };
    (0..axes)
        .map(|a| {
            let d2: Vec<f64> = truth
                .windows(3)
                .map(|w| {
                    w[2].p_n.to_array()[a] - 2.0 * w[1].p_n.to_array()[a] + w[0].p_n.to_array()[a]
                })
                .collect();
            crate::robust::mad_sigma(d2) / 6f64.sqrt()
        })
        .fold(0.0, f64::max)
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

/// The metrics from a series of error vectors (t_i, e_i) in `plane` and a path length; the
/// RTE over [`RTE_WINDOW_S`].
///
/// # Errors
/// [`Error::TimeSeries`] for an empty series; [`Error::InvalidParameter`] for a path length that
/// is not positive and finite; [`Error::NonFinite`] for a non-finite error.
pub fn metrics_from_errors(
    errors: Vec<(f64, Vec3<Nav>)>,
    plane: ErrorPlane,
    path_length: f64,
) -> Result<TrajectoryMetrics> {
    let errors: Vec<(f64, Vec3<Nav>)> = errors
        .into_iter()
        .map(|(t, e)| (t, plane.project(&e)))
        .collect();
    let series = errors
        .iter()
        .map(|(t, e)| Ok((*t, finite(plane.norm(e), *t)?)))
        .collect::<Result<Vec<(f64, f64)>>>()?;
    let Some(&(_, fde)) = series.last() else {
        return Err(Error::TimeSeries {
            what: "error series".into(),
            reason: "no epoch to evaluate (the estimate and the truth do not overlap)".into(),
        });
    };
    if !(path_length.is_finite() && path_length > 0.0) {
        return Err(Error::InvalidParameter(InvalidParameter::new(
            "path_length",
            path_length,
            "a finite value > 0 (the truth must move)",
        )));
    }
    let n = series.len() as f64;
    let mate = series.iter().map(|e| e.1).sum::<f64>() / n;
    let prmse = (series.iter().map(|e| e.1 * e.1).sum::<f64>() / n).sqrt();
    Ok(TrajectoryMetrics {
        prmse,
        mate,
        fde,
        tde_pct: prmse / path_length * 100.0,
        drift_pct: fde / path_length * 100.0,
        rte: relative_trajectory_error(&errors, RTE_WINDOW_S),
        rte_window_s: RTE_WINDOW_S,
        path_length,
        series,
        errors,
        coverage: 1.0,
    })
}

/// Evaluates a dense estimate at every reference epoch (see the module doc on coverage); D is
/// `path_length`, or with `None` the polyline length of all of `truth` (see the module doc on
/// noisy truth).
///
/// # Errors
/// [`Error::Uncovered`] for an estimate that does not span the reference; [`Error::TimeSeries`]
/// for empty or unordered series; [`Error::NonFinite`] for a non-finite error.
pub fn evaluate_at_truth_epochs(
    estimate: &[PoseSample],
    truth: &[PoseSample],
    plane: ErrorPlane,
    path_length: Option<f64>,
) -> Result<TrajectoryMetrics> {
    evaluate_covered(estimate, truth, plane, path_length, Coverage::Full)
}

/// The reference period: the median interval between reference epochs \[s\].
fn reference_period(truth: &[PoseSample]) -> f64 {
    let mut dt: Vec<f64> = truth.windows(2).map(|w| w[1].t - w[0].t).collect();
    crate::robust::median(&mut dt)
}

/// [`evaluate_at_truth_epochs`] with a choice of what to do with a partial estimate.
///
/// # Errors
/// As [`evaluate_at_truth_epochs`]; with [`Coverage::AllowPartial`], an estimate that covers no
/// reference epoch at all is an [`Error::TimeSeries`].
pub fn evaluate_covered(
    estimate: &[PoseSample],
    truth: &[PoseSample],
    plane: ErrorPlane,
    path_length: Option<f64>,
    coverage: Coverage,
) -> Result<TrajectoryMetrics> {
    check_series("estimate", estimate)?;
    check_series("truth", truth)?;
    let (e0, e1) = (estimate[0].t, estimate[estimate.len() - 1].t);
    let (r0, r1) = (truth[0].t, truth[truth.len() - 1].t);
    let margin = reference_period(truth) + tolerance(r1);
    let spans = e0 <= r0 + margin && e1 >= r1 - margin;
    if !spans && coverage == Coverage::Full {
        let (from, to) = if e0 > r0 + margin { (r0, e0) } else { (e1, r1) };
        return Err(Error::Uncovered {
            estimate_from_s: e0,
            estimate_to_s: e1,
            reference_from_s: r0,
            reference_to_s: r1,
            gap_from_s: from,
            gap_to_s: to,
        });
    }
    let mut errors = Vec::with_capacity(truth.len());
    for gt in truth {
        let p = if spans {
            // reference epochs in the end margin take the estimate's end value
            interpolate_position(estimate, gt.t.clamp(e0, e1))
        } else {
            interpolate_position(estimate, gt.t)
        };
        if let Some(p) = p {
            errors.push((gt.t, p - gt.p_n));
        }
    }
    let scored = errors.len() as f64 / truth.len() as f64;
    let d = path_length.unwrap_or_else(|| polyline_length(truth, plane));
    let mut m = metrics_from_errors(errors, plane, d)?;
    m.coverage = scored;
    Ok(m)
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
    let mut errors = Vec::with_capacity(estimate.len());
    for est in estimate {
        if let Some(p) = interpolate_position(truth, est.t) {
            errors.push((est.t, est.p_n - p));
        }
    }
    let d = path_length.unwrap_or_else(|| polyline_length(truth, plane));
    metrics_from_errors(errors, plane, d)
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
        assert!((m.tde_pct - 3.6f64.sqrt() / 4.0 * 100.0).abs() < 1e-10);
        assert_eq!(m.series.len(), 5);
        assert_eq!(m.series[2], (2.0, 2.0));
    }

    #[test]
    fn drift_is_the_final_error_per_distance() {
        let (est, truth) = hand_case();
        let m = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap();
        // FDE 3 m over D 4 m
        assert!((m.drift_pct - 75.0).abs() < 1e-12);
    }

    fn errs(e: &[(f64, f64)]) -> Vec<(f64, Vec3<Nav>)> {
        e.iter()
            .enumerate()
            .map(|(k, &(n, east))| (k as f64, Vec3::new(n, east, 0.0)))
            .collect()
    }

    #[test]
    fn rte_is_the_rms_of_the_drift_over_each_window() {
        // 1 s epochs, errors (0,0) (1,0) (1,1) (3,1) (3,3); windows of 2 s: (0,2) drift (1,1),
        // (1,3) drift (2,1), (2,4) drift (2,2): squares 2, 5, 8, mean 5
        let e = errs(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (3.0, 1.0), (3.0, 3.0)]);
        let rte = relative_trajectory_error(&e, 2.0).unwrap();
        assert!((rte - 5f64.sqrt()).abs() < 1e-12, "{rte}");
        // a window of the whole run: the one drift (3,3)
        let rte = relative_trajectory_error(&e, 4.0).unwrap();
        assert!((rte - 18f64.sqrt()).abs() < 1e-12, "{rte}");
        // a window between epochs ends at the next epoch: 1.5 s -> the 2 s windows
        let rte = relative_trajectory_error(&e, 1.5).unwrap();
        assert!((rte - 5f64.sqrt()).abs() < 1e-12, "{rte}");
        // a constant error (an initial offset carried along) has no relative error
        let c = errs(&[(2.0, -1.0); 5]);
        assert_eq!(relative_trajectory_error(&c, 2.0), Some(0.0));
        assert_eq!(relative_trajectory_error(&e[..1], 2.0), None);
    }

    #[test]
    fn rte_of_a_run_shorter_than_the_window_is_scaled_to_the_window() {
        // 4 s run, 10 s window: drift (3,3) over 4 s, scaled by 10 / 4
        let e = errs(&[(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (3.0, 1.0), (3.0, 3.0)]);
        let rte = relative_trajectory_error(&e, 10.0).unwrap();
        assert!((rte - 18f64.sqrt() * 2.5).abs() < 1e-12, "{rte}");
    }

    #[test]
    fn rte_in_the_metrics_uses_the_plane_and_the_window_setting() {
        // the hand case: horizontal errors (east) 0, 1, 2, 2, 3 and 5 m down; the 4 s run is
        // shorter than RoNIN's 60 s: drift 3 m east over 4 s, scaled by 60 / 4 = 45 m
        let (est, truth) = hand_case();
        let m = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap();
        assert_eq!(m.rte_window_s, RTE_WINDOW_S);
        assert!((m.rte.unwrap() - 45.0).abs() < 1e-12);
        assert_eq!(m.errors[4].1.z(), 0.0);
        // 1 s windows: drifts 1, 1, 0, 1: mean square 3/4 (the constant 5 m down is aligned
        // away in 3D too)
        let m = m.with_rte_window(1.0).unwrap();
        assert!((m.rte.unwrap() - 0.75f64.sqrt()).abs() < 1e-12);
        let s = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Spatial, None)
            .unwrap()
            .with_rte_window(1.0)
            .unwrap();
        assert!((s.rte.unwrap() - 0.75f64.sqrt()).abs() < 1e-12);
        let err = s.with_rte_window(0.0).unwrap_err().to_string();
        assert!(err.contains("rte_window_s"), "{err}");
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
    fn a_truncated_estimate_is_refused_naming_the_uncovered_interval() {
        // truth at 1 Hz over 0..=10 s; the estimate stops at 2.5 s
        let truth: Vec<_> = (0..=10)
            .map(|k| pose(k as f64, k as f64, 0.0, 0.0))
            .collect();
        let est: Vec<_> = (0..=25)
            .map(|k| pose(k as f64 * 0.1, k as f64 * 0.1, 0.0, 0.0))
            .collect();
        let err = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap_err();
        assert!(matches!(err, Error::Uncovered { .. }), "{err}");
        assert!(err.to_string().contains("2.5 s to 10 s"), "{err}");
        let one_row = &est[..1];
        assert!(evaluate_at_truth_epochs(one_row, &truth, ErrorPlane::Horizontal, None).is_err());
        // partial scoring is explicit and says how much it covered
        let m = evaluate_covered(
            &est,
            &truth,
            ErrorPlane::Horizontal,
            None,
            Coverage::AllowPartial,
        )
        .unwrap();
        assert_eq!(m.series.len(), 3);
        assert!((m.coverage - 3.0 / 11.0).abs() < 1e-12);
    }

    #[test]
    fn an_estimate_within_one_reference_period_of_the_ends_is_scored_everywhere() {
        let truth: Vec<_> = (0..=4)
            .map(|k| pose(k as f64, k as f64, 0.0, 0.0))
            .collect();
        // starts 0.5 s late, ends 0.5 s early: every epoch scored, the ends held
        let est: Vec<_> = (5..=35)
            .map(|k| pose(k as f64 * 0.1, k as f64 * 0.1, 0.0, 0.0))
            .collect();
        let m = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap();
        assert_eq!(m.series.len(), 5);
        assert_eq!(m.coverage, 1.0);
        assert!((m.series[0].1 - 0.5).abs() < 1e-12 && (m.fde - 0.5).abs() < 1e-12);
    }

    #[test]
    fn non_overlapping_series_are_an_error() {
        let truth = vec![pose(10.0, 0.0, 0.0, 0.0), pose(11.0, 1.0, 0.0, 0.0)];
        let est = vec![pose(0.0, 0.0, 0.0, 0.0), pose(1.0, 1.0, 0.0, 0.0)];
        let err = evaluate_at_truth_epochs(&est, &truth, ErrorPlane::Horizontal, None).unwrap_err();
        assert!(err.to_string().contains("does not span"), "{err}");
        let err = evaluate_covered(
            &est,
            &truth,
            ErrorPlane::Horizontal,
            None,
            Coverage::AllowPartial,
        )
        .unwrap_err();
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
    fn noisy_gt_and_truth_give_path_lengths_within_two_percent() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        // the robot's case: a 5 Hz GT of a circle of radius 1.2 m at 0.13 m/s for 300 s with
        // 2 cm noise per axis (the plain polyline is about 80 % too long)
        let noise = Normal::new(0.0, 0.02).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let (r, v) = (1.2, 0.13);
        let truth: Vec<_> = (0..=1500)
            .map(|k| {
                let t = k as f64 * 0.2;
                let a = v * t / r;
                pose(t, r * a.sin(), r * (1.0 - a.cos()), 0.0)
            })
            .collect();
        let noisy: Vec<_> = truth
            .iter()
            .map(|p| {
                let mut q = *p;
                q.p_n = p.p_n + Vec3::new(noise.sample(&mut rng), noise.sample(&mut rng), 0.0);
                q
            })
            .collect();
        let d_true = polyline_length(&truth, ErrorPlane::Horizontal);
        assert!((d_true - 39.0).abs() < 0.01, "{d_true}");
        let plain = polyline_length(&noisy, ErrorPlane::Horizontal);
        assert!(
            plain > 1.5 * d_true,
            "the plain polyline is inflated: {plain}"
        );
        let sigma = position_noise_sigma(&noisy, ErrorPlane::Horizontal);
        assert!((sigma / 0.02 - 1.0).abs() < 0.1, "noise estimate {sigma}");
        let d = path_length_denoised(&noisy, ErrorPlane::Horizontal);
        assert!((d / d_true - 1.0).abs() < 0.02, "{d} vs {d_true}");
        // noise-free truth keeps every point
        assert_eq!(path_length_denoised(&truth, ErrorPlane::Horizontal), d_true);
    }

    #[test]
    fn stationary_truth_has_no_tde() {
        let truth = vec![pose(0.0, 0.0, 0.0, 0.0), pose(1.0, 0.0, 0.0, 0.0)];
        let err =
            evaluate_at_truth_epochs(&truth, &truth, ErrorPlane::Horizontal, None).unwrap_err();
        assert!(err.to_string().contains("path_length"), "{err}");
    }
}
