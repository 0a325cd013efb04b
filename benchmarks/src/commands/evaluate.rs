//! `pidr-bench evaluate`: the paper's metrics of an estimate against a truth file, with the
//! literature's final drift and RTE (`--rte-window-s`, default RoNIN's 60 s) beside them.

use crate::cli::EvaluateArgs;
use anyhow::{Context, Result};
use baselines::metrics::{
    evaluate_covered, path_length_denoised, Coverage, ErrorPlane, TrajectoryMetrics,
};
use serde::Serialize;

/// The JSON printed by `evaluate`: every metric of [`crate::registry::METRICS`] under its id
/// (a test checks the keys), with the plane, epochs, path length and coverage.
#[derive(Debug, Serialize)]
pub struct EvaluationReport {
    /// Horizontal (north, east) or 3D errors.
    pub plane: &'static str,
    /// Number of evaluated epochs.
    pub epochs: usize,
    /// Position RMSE \[m\].
    pub prmse_m: f64,
    /// Mean ATE \[m\].
    pub mate_m: f64,
    /// Final distance error \[m\].
    pub fde_m: f64,
    /// PRMSE / D * 100 [%].
    pub tde_pct: f64,
    /// Final drift FDE / D * 100 [%].
    pub drift_pct: f64,
    /// RTE over windows of `rte_window_s` \[m\] (`baselines::metrics::relative_trajectory_error`;
    /// `null` with fewer than two epochs).
    pub rte_m: Option<f64>,
    /// The RTE window \[s\].
    pub rte_window_s: f64,
    /// Ground-truth path length D \[m\], with the reference's noise inflation removed
    /// ([`baselines::metrics::path_length_denoised`]).
    pub path_length_m: f64,
    /// Fraction of the reference epochs scored (1 unless `--allow-partial` scored a partial
    /// estimate).
    pub coverage: f64,
}

impl EvaluationReport {
    /// The value of metric `id` (one of [`crate::registry::METRICS`]).
    pub fn metric(&self, id: &str) -> Option<f64> {
        serde_json::to_value(self).ok()?.get(id)?.as_f64()
    }

    /// From computed metrics.
    pub fn new(m: &TrajectoryMetrics, plane: ErrorPlane) -> Self {
        Self {
            plane: match plane {
                ErrorPlane::Horizontal => "horizontal",
                ErrorPlane::Spatial => "3d",
            },
            epochs: m.series.len(),
            prmse_m: m.prmse,
            mate_m: m.mate,
            fde_m: m.fde,
            tde_pct: m.tde_pct,
            drift_pct: m.drift_pct,
            rte_m: m.rte,
            rte_window_s: m.rte_window_s,
            path_length_m: m.path_length,
            coverage: m.coverage,
        }
    }
}

/// Runs `evaluate`: JSON on the first line of stdout, then a one-line table.
///
/// # Errors
/// A malformed file (named with its line), an estimate that does not span the reference
/// (without `--allow-partial`; the message names the uncovered interval) or no time overlap.
pub fn run(args: EvaluateArgs) -> Result<()> {
    // the metrics look at positions only: velocity and attitude columns are optional
    let est = sim::io::read_positions(&args.estimate)
        .with_context(|| format!("reading estimate {}", args.estimate.display()))?;
    let truth = sim::io::read_poses(&args.truth)
        .with_context(|| format!("reading truth {}", args.truth.display()))?;
    let plane = if args.planar {
        ErrorPlane::Horizontal
    } else {
        ErrorPlane::Spatial
    };
    let coverage = if args.allow_partial {
        Coverage::AllowPartial
    } else {
        Coverage::Full
    };
    let d = path_length_denoised(&truth, plane);
    let m = evaluate_covered(&est, &truth, plane, Some(d), coverage)
        .and_then(|m| m.with_rte_window(args.rte_window_s))
        .with_context(|| {
            format!(
                "evaluating {} against {}",
                args.estimate.display(),
                args.truth.display()
            )
        })?;
    let r = EvaluationReport::new(&m, plane);
    println!("{}", serde_json::to_string(&r)?);
    let covered = if r.coverage < 1.0 {
        format!(", coverage {:.1} %", 100.0 * r.coverage)
    } else {
        String::new()
    };
    let metrics: Vec<String> = crate::registry::METRICS
        .iter()
        .map(|x| format!("{} {:.3} {}", x.name, (x.of_metrics)(&m), x.unit))
        .collect();
    println!(
        "{} | D {:.2} m | {} epochs ({}{covered}) | RTE window {} s",
        metrics.join(" | "),
        r.path_length_m,
        r.epochs,
        r.plane,
        r.rte_window_s
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_json_holds_every_registry_metric_under_its_id() {
        let m = TrajectoryMetrics {
            prmse: 1.0,
            mate: 2.0,
            fde: 3.0,
            tde_pct: 4.0,
            drift_pct: 12.0,
            rte: Some(5.0),
            rte_window_s: 60.0,
            path_length: 25.0,
            series: vec![(0.0, 1.0)],
            errors: vec![(0.0, nav::Vec3::new(1.0, 0.0, 0.0))],
            coverage: 1.0,
        };
        let r = EvaluationReport::new(&m, ErrorPlane::Horizontal);
        for x in &crate::registry::METRICS {
            assert_eq!(r.metric(x.id), Some((x.of_metrics)(&m)), "{}", x.id);
        }
    }
}
