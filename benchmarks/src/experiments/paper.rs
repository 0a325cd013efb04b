//! The paper's published numbers (`benchmarks/data/paper_tables.toml`, transcribed with the
//! LaTeX label of each table), for the "paper" value beside ours in every cell.

use anyhow::{Context, Result};
use serde::Deserialize;
use std::collections::BTreeMap;

const TABLES: &str = include_str!("../../data/paper_tables.toml");

/// One metric block: method -> values per column.
pub type MetricBlock = BTreeMap<String, Vec<f64>>;

/// A main-results table (robot or AUV).
#[derive(Debug, Clone, Deserialize)]
pub struct MainTable {
    /// LaTeX label in the paper.
    pub label: String,
    /// Caption.
    pub caption: String,
    /// Column names (trajectories, average, improvement).
    pub columns: Vec<String>,
    /// PRMSE \[m\].
    pub prmse_m: MetricBlock,
    /// MATE \[m\].
    pub mate_m: MetricBlock,
    /// FDE \[m\].
    pub fde_m: MetricBlock,
    /// TDE [%].
    pub tde_pct: MetricBlock,
}

impl MainTable {
    /// The block of metric `key` (`prmse_m`, `mate_m`, `fde_m`, `tde_pct`).
    pub fn block(&self, key: &str) -> Option<&MetricBlock> {
        match key {
            "prmse_m" => Some(&self.prmse_m),
            "mate_m" => Some(&self.mate_m),
            "fde_m" => Some(&self.fde_m),
            "tde_pct" => Some(&self.tde_pct),
            _ => None,
        }
    }
    /// The paper's value of `method` in column `column` of metric `key` (NaN cells are None).
    pub fn value(&self, key: &str, method: &str, column: &str) -> Option<f64> {
        let i = self.columns.iter().position(|c| c == column)?;
        let v = *self.block(key)?.get(method)?.get(i)?;
        v.is_finite().then_some(v)
    }
}

/// One cross-validation set.
#[derive(Debug, Clone, Deserialize)]
pub struct CrossvalSet {
    /// Set number.
    pub set: u32,
    /// Training missions.
    pub train: Vec<u32>,
    /// Test missions.
    pub test: Vec<u32>,
    /// PiDR PRMSE per test mission \[m\].
    pub pidr_prmse_m: Vec<f64>,
    /// PiDR-EKF PRMSE per test mission \[m\].
    pub pidr_ekf_prmse_m: Vec<f64>,
    /// Improvement per mission [%].
    pub improvement_pct: Vec<f64>,
    /// Average improvement [%].
    pub average_improvement_pct: f64,
}

/// Training cost printed in the paper.
#[derive(Debug, Clone, Deserialize)]
pub struct TrainingCost {
    /// Training time \[s\].
    pub time_s: f64,
    /// Peak GPU memory \[GB\].
    pub peak_gpu_memory_gb: f64,
}

/// All transcribed tables.
#[derive(Debug, Clone, Deserialize)]
pub struct PaperTables {
    /// Mobile robot.
    pub robot: MainTable,
    /// AUV Set-1.
    pub auv: MainTable,
    /// Cross-validation.
    pub crossval: Vec<CrossvalSet>,
    /// Ablation: label -> MATE \[m\] (plus the `label` key).
    pub ablation: BTreeMap<String, toml::Value>,
    /// Training cost.
    pub training: TrainingCost,
}

impl PaperTables {
    /// The transcribed tables.
    ///
    /// # Errors
    /// Only if the built-in file is malformed (a bug).
    pub fn load() -> Result<Self> {
        toml::from_str(TABLES).context("parsing the built-in paper_tables.toml")
    }
    /// The ablation MATE of a variant label.
    pub fn ablation_mate(&self, label: &str) -> Option<f64> {
        self.ablation.get(label).and_then(|v| v.as_float())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn transcription_parses_and_has_the_printed_cells() {
        let p = PaperTables::load().unwrap();
        assert_eq!(p.robot.value("prmse_m", "2D INS", "Average"), Some(8.1));
        assert_eq!(p.auv.value("fde_m", "PiDR", "T11"), Some(6.9));
        assert_eq!(
            p.robot
                .value("prmse_m", "PiDR-EKF", "Improvement [%] using PiDR-EKF"),
            None
        );
        assert_eq!(p.crossval.len(), 3);
        assert_eq!(p.ablation_mate("Physics-only"), Some(274.5));
        // every row of every block has one value per column
        for t in [&p.robot, &p.auv] {
            for key in ["prmse_m", "mate_m", "fde_m", "tde_pct"] {
                for (m, v) in t.block(key).unwrap() {
                    assert_eq!(v.len(), t.columns.len(), "{} {key} {m}", t.label);
                }
            }
        }
    }
}
