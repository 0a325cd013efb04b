//! The loss-curve record of a training run: one row per epoch (written as CSV by the CLI), the
//! stop reason and per-step reports.

use crate::loss::LossValues;
use serde::Serialize;

/// Per-epoch record of the loss curve (means over the epoch's steps).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EpochRecord {
    /// Epoch (0-based).
    pub epoch: usize,
    /// Steps taken so far in total.
    pub steps: u64,
    /// Learning rate used in this epoch.
    pub learning_rate: f64,
    /// Mean loss terms.
    pub loss: LossValues,
    /// Mean global gradient norm before clipping.
    pub grad_norm: f64,
    /// Wall time since the start of training \[s\].
    pub elapsed_s: f64,
}

impl EpochRecord {
    /// CSV header matching [`EpochRecord::csv_row`].
    pub const CSV_HEADER: &'static str = "epoch,steps,learning_rate,total,data,physics,\
data_position,data_velocity,data_attitude,physics_position,physics_velocity,physics_attitude,\
physics_non_holonomic,grad_norm,elapsed_s";

    /// One CSV line (no newline).
    pub fn csv_row(&self) -> String {
        let l = &self.loss;
        format!(
            "{},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:.3}",
            self.epoch,
            self.steps,
            self.learning_rate,
            l.total,
            l.data,
            l.physics,
            l.data_position,
            l.data_velocity,
            l.data_attitude,
            l.physics_position,
            l.physics_velocity,
            l.physics_attitude,
            l.physics_non_holonomic,
            self.grad_norm,
            self.elapsed_s
        )
    }
}

/// Why training ended.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum StopReason {
    /// A step's total loss fell below `loss_epsilon` (Algorithm 1's return).
    LossBelowEpsilon {
        /// The step.
        step: u64,
    },
    /// The epoch budget was used up.
    EpochBudget,
}

/// Outcome of [`crate::Trainer::run`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrainingReport {
    /// One row per epoch.
    pub epochs: Vec<EpochRecord>,
    /// Why it stopped.
    pub stop: StopReason,
    /// Optimisation steps taken.
    pub steps: u64,
    /// Wall time \[s\].
    pub elapsed_s: f64,
}

/// Result of one optimisation step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepReport {
    /// Loss values before the update.
    pub loss: LossValues,
    /// Global gradient norm before clipping.
    pub grad_norm: f64,
}

pub(crate) fn add(acc: &mut LossValues, v: &LossValues) {
    acc.total += v.total;
    acc.data += v.data;
    acc.physics += v.physics;
    acc.data_position += v.data_position;
    acc.data_velocity += v.data_velocity;
    acc.data_attitude += v.data_attitude;
    acc.physics_position += v.physics_position;
    acc.physics_velocity += v.physics_velocity;
    acc.physics_attitude += v.physics_attitude;
    acc.physics_non_holonomic += v.physics_non_holonomic;
}

pub(crate) fn scale(v: &LossValues, s: f64) -> LossValues {
    LossValues {
        total: v.total * s,
        data: v.data * s,
        physics: v.physics * s,
        data_position: v.data_position * s,
        data_velocity: v.data_velocity * s,
        data_attitude: v.data_attitude * s,
        physics_position: v.physics_position * s,
        physics_velocity: v.physics_velocity * s,
        physics_attitude: v.physics_attitude * s,
        physics_non_holonomic: v.physics_non_holonomic * s,
    }
}
