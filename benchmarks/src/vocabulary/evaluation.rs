//! The score of one method on one trajectory: the paper's metrics against the noise-free
//! truth at the GT epochs, thinned series for the figures, and a filter's NEES and NIS. Every
//! method is scored by [`score`], so none is scored unchecked.

use super::record::TrajectoryRecord;
use anyhow::{Context, Result};
use baselines::metrics::{evaluate_at_truth_epochs, TrajectoryMetrics};
use nav::PoseSample;
use serde::{Deserialize, Serialize};

/// Most points kept per plotted series (tracks and ATE curves are thinned to this).
pub const MAX_PLOT_POINTS: usize = 1500;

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
    /// Final drift FDE / D * 100 [%] (`baselines::metrics`); absent in results written before
    /// it existed.
    #[serde(default)]
    pub drift_pct: Option<f64>,
    /// RTE over windows of `rte_window_s` \[m\] (`baselines::metrics::relative_trajectory_error`);
    /// absent with fewer than two epochs and in results written before it existed.
    #[serde(default)]
    pub rte_m: Option<f64>,
    /// The RTE window \[s\] (RoNIN's 60 s, `baselines::metrics::RTE_WINDOW_S`).
    #[serde(default)]
    pub rte_window_s: Option<f64>,
    /// D \[m\].
    pub path_length_m: f64,
    /// Evaluated epochs.
    pub epochs: usize,
    /// (t \[s\], ATE \[m\]), thinned.
    pub ate: Vec<[f64; 2]>,
    /// (t \[s\], north, east, down \[m\]) of the estimate, thinned.
    pub track: Vec<[f64; 4]>,
    /// For filters: NEES against the truth and NIS of their updates.
    #[serde(default)]
    pub consistency: Option<FilterConsistency>,
}

/// A filter's NEES or NIS along one run, described by its mean: one run's values are
/// correlated in time (the errors of neighbouring epochs are nearly the same), so no
/// chi-square interval applies to them; the Monte Carlo test over independent runs
/// (`experiments::consistency`) is the one with a probability attached.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Statistic {
    /// Degrees of freedom of one value.
    pub dof: usize,
    /// Number of values.
    pub count: usize,
    /// Mean (about dof for a consistent filter).
    pub mean: f64,
}

impl Statistic {
    /// From values of `dof` degrees of freedom; `None` without values.
    ///
    /// # Errors
    /// A non-finite value.
    pub fn of(values: &[f64], dof: usize) -> Result<Option<Self>> {
        if values.is_empty() {
            return Ok(None);
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            anyhow::bail!("a consistency statistic is not finite ({v})");
        }
        Ok(Some(Self {
            dof,
            count: values.len(),
            mean: values.iter().sum::<f64>() / values.len() as f64,
        }))
    }

    /// `mean / dof`: about 1 for a consistent filter, above 1 when its covariance is too
    /// small.
    pub fn factor(&self) -> f64 {
        self.mean / self.dof.max(1) as f64
    }
}

/// The consistency of one filter run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FilterConsistency {
    /// Position NEES (3 dof) against the noise-free truth at every reference epoch.
    pub nees_position: Option<Statistic>,
    /// NIS of the filter's updates (NHC: 2 dof; PiDR-EKF: its measurement dimension).
    pub nis: Option<Statistic>,
    /// (t \[s\], NIS) of every update, for the Monte Carlo test; not stored.
    #[serde(skip)]
    pub nis_series: Vec<[f64; 2]>,
    /// The position error, its covariance and their NEES at every reference epoch, for the
    /// Monte Carlo test (its ANEES and the share common to all runs); not stored.
    #[serde(skip)]
    pub position_checks: Vec<PositionAt>,
}

/// A filter's position error and the covariance it is judged by, at one reference epoch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionAt {
    /// Time \[s\].
    pub t: f64,
    /// The error and its covariance.
    pub check: baselines::ekf::PositionCheck,
}

impl FilterConsistency {
    /// From the position NEES at the reference epochs and the NIS of the updates (`nis_dof`
    /// degrees of freedom each), both as (t, value).
    ///
    /// # Errors
    /// A non-finite value.
    pub fn of(nees: NeesAtReference, nis: Vec<[f64; 2]>, nis_dof: usize) -> Result<Self> {
        let values = |s: &[[f64; 2]]| s.iter().map(|p| p[1]).collect::<Vec<_>>();
        let checks = nees.checks;
        let nees: Vec<f64> = checks.iter().map(|c| c.check.nees).collect();
        Ok(Self {
            nees_position: Statistic::of(&nees, 3)?,
            nis: Statistic::of(&values(&nis), nis_dof.max(1))?,
            nis_series: nis,
            position_checks: checks,
        })
    }

    /// (t \[s\], position NEES) at every reference epoch.
    pub fn nees_series(&self) -> Vec<[f64; 2]> {
        self.position_checks
            .iter()
            .map(|c| [c.t, c.check.nees])
            .collect()
    }
}

/// Collects a filter's position NEES against the noise-free truth at the reference epochs
/// of a record (against the GT with its noise added to P where the record is scored against
/// its GT: an imported recording), epoch by epoch as the filter runs (call
/// [`NeesAtReference::observe`] from the filter's observer).
pub struct NeesAtReference<'a> {
    rec: &'a TrajectoryRecord,
    index: Vec<Option<usize>>,
    /// The reference's position variances [m^2] (zero for a noise-free truth).
    reference_var: [f64; 3],
    /// The checks so far, one per reference epoch reached.
    checks: Vec<PositionAt>,
}

impl<'a> NeesAtReference<'a> {
    /// For the reference epochs of `rec`.
    pub fn new(rec: &'a TrajectoryRecord) -> Self {
        Self {
            rec,
            index: reference_index(&rec.imu, &rec.truth_at_gt),
            reference_var: match (rec.scored_against_gt, rec.gt_noise) {
                (true, Some(n)) => n.position_m.map(|s| s * s),
                _ => [0.0; 3],
            },
            checks: Vec::new(),
        }
    }

    /// At IMU epoch `k`: when it is a reference epoch, `check(reference, variances)` is kept
    /// (the reference pose and its position variances, to be added to P;
    /// [`baselines::ekf::ErrorStateEkf::position_check_against`]).
    ///
    /// # Errors
    /// The error of `check`.
    pub fn observe<E>(
        &mut self,
        k: usize,
        check: impl FnOnce(
            &PoseSample,
            [f64; 3],
        ) -> std::result::Result<baselines::ekf::PositionCheck, E>,
    ) -> std::result::Result<(), E> {
        if let Some(j) = self.index.get(k).copied().flatten() {
            let truth = &self.rec.truth_at_gt[j];
            self.checks.push(PositionAt {
                t: truth.t,
                check: check(truth, self.reference_var)?,
            });
        }
        Ok(())
    }
}

/// For each IMU epoch, the index of the reference epoch at the same time, if any.
pub fn reference_index(imu: &[nav::ImuSample], reference: &[PoseSample]) -> Vec<Option<usize>> {
    let mut out = vec![None; imu.len()];
    for (j, r) in reference.iter().enumerate() {
        let k = imu.partition_point(|s| s.t < r.t - 1e-9 * r.t.abs().max(1.0));
        if k < imu.len() && (imu[k].t - r.t).abs() <= 1e-9 * r.t.abs().max(1.0) {
            out[k] = Some(j);
        }
    }
    out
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
            tde_pct: m.tde_pct,
            drift_pct: Some(m.drift_pct),
            rte_m: m.rte,
            rte_window_s: Some(m.rte_window_s),
            path_length_m: m.path_length,
            epochs: m.series.len(),
            ate: thin(&m.series).into_iter().map(|(t, e)| [t, e]).collect(),
            track: track_of(estimate),
            consistency: None,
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

/// Checks a dense estimate (one pose per IMU epoch of `rec`) for blow-ups
/// ([`nav::plausibility::check_solution`]) and scores it at every reference epoch: every
/// method of the study and the sweeps is scored here, so none is scored unchecked.
///
/// # Errors
/// A blown-up estimate (naming the epoch), no overlap or non-finite errors.
pub fn score(method: &str, rec: &TrajectoryRecord, estimate: &[PoseSample]) -> Result<Evaluation> {
    nav::plausibility::check_solution(&rec.imu, &rec.initial(), estimate)
        .with_context(|| format!("{method} on {}", rec.name))?;
    let m = evaluate_at_truth_epochs(
        estimate,
        &rec.truth_at_gt,
        rec.plane,
        Some(rec.path_length_m),
    )
    .with_context(|| format!("evaluating {method} on {}", rec.name))?;
    Ok(Evaluation::new(method, &rec.name, &m, estimate))
}

/// Runs any navigator on a record (blow-up checked) and scores it.
///
/// # Errors
/// Navigation or evaluation failures, naming the method and trajectory.
pub fn run_navigator(
    nav: &mut dyn nav::Navigator,
    display: &str,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let est = nav
        .navigate(&rec.imu, &rec.initial())
        .with_context(|| format!("{display} on {}", rec.name))?;
    score(display, rec, &est)
}
