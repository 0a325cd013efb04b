//! `pidr-bench evaluate`: the paper's metrics of an estimate against a truth file.

use crate::cli::EvaluateArgs;
use anyhow::{Context, Result};
use baselines::metrics::{evaluate_at_truth_epochs, ErrorPlane, TrajectoryMetrics};
use serde::Serialize;

/// The JSON printed by `evaluate`.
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
    /// Ground-truth path length D \[m\].
    pub path_length_m: f64,
}

impl EvaluationReport {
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
            tde_pct: m.tde_percent,
            path_length_m: m.path_length,
        }
    }
}

/// Runs `evaluate`: JSON on the first line of stdout, then a one-line table.
///
/// # Errors
/// A malformed file (named with its line) or no time overlap between the two files.
pub fn run(args: EvaluateArgs) -> Result<()> {
    let est = sim::io::read_poses(&args.estimate)
        .with_context(|| format!("reading estimate {}", args.estimate.display()))?;
    let truth = sim::io::read_poses(&args.truth)
        .with_context(|| format!("reading truth {}", args.truth.display()))?;
    let plane = if args.planar {
        ErrorPlane::Horizontal
    } else {
        ErrorPlane::Spatial
    };
    let m = evaluate_at_truth_epochs(&est, &truth, plane, None).with_context(|| {
        format!(
            "evaluating {} against {}",
            args.estimate.display(),
            args.truth.display()
        )
    })?;
    let r = EvaluationReport::new(&m, plane);
    println!("{}", serde_json::to_string(&r)?);
    println!(
        "PRMSE {:.3} m | MATE {:.3} m | FDE {:.3} m | TDE {:.2} % | D {:.2} m | {} epochs ({})",
        r.prmse_m, r.mate_m, r.fde_m, r.tde_pct, r.path_length_m, r.epochs, r.plane
    );
    Ok(())
}
