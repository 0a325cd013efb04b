//! The metrics: ids (the keys of result files and sweep rows), names, units and how each is
//! read from an [`Evaluation`] and from [`TrajectoryMetrics`]. `evaluate`, the study's tables,
//! sweep rows and figures all read this table.
//!
//! | id | name | unit | definition |
//! |---|---|---|---|
//! | `prmse_m` | PRMSE | m | root mean square of the position error over the GT epochs |
//! | `mate_m` | MATE | m | mean of the absolute trajectory error over the GT epochs |
//! | `fde_m` | FDE | m | position error at the last GT epoch |
//! | `tde_pct` | TDE | % | PRMSE / D * 100, D the GT path length |
//! | `drift_pct` | Drift | % | FDE / D * 100: the final drift per distance travelled |
//! | `rte_m` | RTE | m | RMS over windows of 60 s (RoNIN's) of the drift inside the window (start aligned); a run shorter than the window: its drift scaled to 60 s |
//!
//! Drift and RTE are the inertial-odometry literature's figures (RoNIN, TLIO), defined in
//! `baselines::metrics` (`relative_trajectory_error`). A value missing from a stored evaluation
//! (results written before the metric existed, an RTE of one epoch) reads as NaN.

use crate::vocabulary::evaluation::Evaluation;
use anyhow::{bail, Result};
use baselines::metrics::TrajectoryMetrics;

/// One metric.
#[derive(Debug, Clone, Copy)]
pub struct Metric {
    /// Id: the key in result files and sweep rows.
    pub id: &'static str,
    /// Name in tables and figure axes.
    pub name: &'static str,
    /// Unit symbol.
    pub unit: &'static str,
    /// Decimals printed in the study's tables.
    pub decimals: usize,
    /// Its value in a stored evaluation.
    pub of: fn(&Evaluation) -> f64,
    /// Its value in freshly computed metrics.
    pub of_metrics: fn(&TrajectoryMetrics) -> f64,
}

impl Metric {
    /// `"PRMSE [m]"`.
    pub fn label(&self) -> String {
        format!("{} [{}]", self.name, self.unit)
    }
}

/// Every metric, in table order.
pub const METRICS: [Metric; 6] = [
    Metric {
        id: "prmse_m",
        name: "PRMSE",
        unit: "m",
        decimals: 2,
        of: |e| e.prmse_m,
        of_metrics: |m| m.prmse,
    },
    Metric {
        id: "mate_m",
        name: "MATE",
        unit: "m",
        decimals: 2,
        of: |e| e.mate_m,
        of_metrics: |m| m.mate,
    },
    Metric {
        id: "fde_m",
        name: "FDE",
        unit: "m",
        decimals: 2,
        of: |e| e.fde_m,
        of_metrics: |m| m.fde,
    },
    Metric {
        id: "tde_pct",
        name: "TDE",
        unit: "%",
        decimals: 1,
        of: |e| e.tde_pct,
        of_metrics: |m| m.tde_pct,
    },
    Metric {
        id: "drift_pct",
        name: "Drift",
        unit: "%",
        decimals: 1,
        // results written before the field existed: the same FDE / D from their stored fields
        of: |e| e.drift_pct.unwrap_or(100.0 * e.fde_m / e.path_length_m),
        of_metrics: |m| m.drift_pct,
    },
    Metric {
        id: "rte_m",
        name: "RTE",
        unit: "m",
        decimals: 2,
        of: |e| e.rte_m.unwrap_or(f64::NAN),
        of_metrics: |m| m.rte.unwrap_or(f64::NAN),
    },
];

/// The metric `id`.
///
/// # Errors
/// An unknown id; the message lists the ids.
pub fn metric(id: &str) -> Result<&'static Metric> {
    match METRICS.iter().find(|m| m.id == id) {
        Some(m) => Ok(m),
        None => bail!(
            "unknown metric '{id}'; metrics: {}",
            METRICS.iter().map(|m| m.id).collect::<Vec<_>>().join(", ")
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unknown_metric_is_an_error_not_tde() {
        let e = metric("rmse").unwrap_err().to_string();
        assert!(e.contains("prmse_m") && e.contains("tde_pct"), "{e}");
        assert_eq!(
            metric("tde_pct").map(|m| m.label()).ok(),
            Some("TDE [%]".into())
        );
    }

    #[test]
    fn each_metric_reads_its_own_field() {
        let e = Evaluation {
            method: "x".into(),
            trajectory: "y".into(),
            prmse_m: 1.0,
            mate_m: 2.0,
            fde_m: 3.0,
            tde_pct: 4.0,
            drift_pct: Some(6.0),
            rte_m: Some(7.0),
            rte_window_s: Some(60.0),
            path_length_m: 5.0,
            epochs: 1,
            ate: Vec::new(),
            track: Vec::new(),
            consistency: None,
        };
        let got: Vec<f64> = METRICS.iter().map(|m| (m.of)(&e)).collect();
        assert_eq!(got, [1.0, 2.0, 3.0, 4.0, 6.0, 7.0]);
        // a stored evaluation from before the literature's metrics: drift from its own FDE and
        // D (3 / 5 = 60 %), RTE NaN (its series is not stored), not 0
        let old = Evaluation {
            drift_pct: None,
            rte_m: None,
            ..e
        };
        assert_eq!((METRICS[4].of)(&old), 60.0);
        assert!((METRICS[5].of)(&old).is_nan());
    }
}
