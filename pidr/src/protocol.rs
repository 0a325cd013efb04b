//! The three ways training and test data can relate, as named things. The experiments crate
//! decides which trajectories go where; this module checks that the split is what its name says,
//! trains on the training list and runs the model on the test list.
//!
//! | protocol | training set | test input | what it measures |
//! |---|---|---|---|
//! | [`Protocol::PaperSameMotion`] | trajectories with GT | the same motions recorded by other IMUs (other noise, other mounting) | the paper's setting: a network that has seen the motion |
//! | [`Protocol::UnseenPath`] | trajectories with GT | motions (path or timing) not in the training set | dead reckoning on new motion |
//! | [`Protocol::Aided`] | training trajectories plus sparse GT of the test trajectories themselves | the test IMU streams | aided navigation with sparse fixes, NOT dead reckoning |
//!
//! docs/physics.md section 6: repeating training paths in the test set inflates accuracy about 3x,
//! and a map from (t, f, w) to position carries position only through t.

use crate::config::PidrConfig;
use crate::data::TrajectoryData;
use crate::error::{Error, Result};
use crate::layout::ModelKind;
use crate::model::TrainedModel;
use crate::train::{train, EpochRecord, TrainingReport};
use nav::Trajectory;

/// Two GT series show the same motion when their positions at common GT epochs differ by at
/// most this RMS \[m\] (well above GT noise and lever arms of the simulated datasets, far below
/// the spacing of different paths).
pub const SAME_MOTION_RMS_M: f64 = 1.0;
/// ... and when at least this fraction of the test GT epochs have a training GT epoch at the
/// same time.
pub const SAME_MOTION_MIN_OVERLAP: f64 = 0.5;

/// How training and test data relate.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Protocol {
    /// The paper's protocol: train and test on the same motion from different IMUs.
    PaperSameMotion,
    /// Test trajectories whose path or timing the network never saw.
    UnseenPath,
    /// Aided navigation: the network is also fitted to the test trajectories' own GT, thinned
    /// to one fix per `gt_interval_s`. Not dead reckoning; report it separately.
    Aided {
        /// Interval between the GT fixes of a test trajectory used in training \[s\].
        gt_interval_s: f64,
    },
}

impl Protocol {
    /// Name for tables.
    pub fn name(&self) -> &'static str {
        match self {
            Self::PaperSameMotion => "paper (same motion, other IMU)",
            Self::UnseenPath => "unseen path",
            Self::Aided { .. } => "aided (sparse GT of the test run; not dead reckoning)",
        }
    }
}

/// A checked split: what is trained on and what is run.
#[derive(Clone, Debug)]
pub struct ProtocolPlan {
    protocol: Protocol,
    training: Vec<TrajectoryData>,
    test: Vec<TrajectoryData>,
}

/// The outcome of [`ProtocolPlan::run`].
#[derive(Clone, Debug)]
pub struct ProtocolOutcome {
    /// The trained network.
    pub model: TrainedModel,
    /// Its loss curve.
    pub report: TrainingReport,
    /// (test trajectory name, network solution at every IMU epoch).
    pub predictions: Vec<(String, Trajectory)>,
}

/// RMS position difference of `a` against `b` at common GT epochs, and the fraction of `a`'s
/// epochs that have a partner.
fn motion_distance(a: &TrajectoryData, b: &TrajectoryData) -> (f64, f64) {
    let (mut ss, mut n, mut j) = (0.0, 0usize, 0usize);
    for g in &a.gt {
        while j < b.gt.len() && b.gt[j].t < g.t - crate::data::GT_EPOCH_TOLERANCE_S {
            j += 1;
        }
        if j < b.gt.len() && (b.gt[j].t - g.t).abs() <= crate::data::GT_EPOCH_TOLERANCE_S {
            let d = g.p_n - b.gt[j].p_n;
            ss += d.dot(&d);
            n += 1;
        }
    }
    if n == 0 {
        return (f64::INFINITY, 0.0);
    }
    ((ss / n as f64).sqrt(), n as f64 / a.gt.len().max(1) as f64)
}

fn same_motion_partner<'a>(
    test: &TrajectoryData,
    training: &'a [TrajectoryData],
) -> Option<&'a TrajectoryData> {
    training.iter().find(|tr| {
        let (rms, overlap) = motion_distance(test, tr);
        rms <= SAME_MOTION_RMS_M && overlap >= SAME_MOTION_MIN_OVERLAP
    })
}

fn need_gt(set: &[TrajectoryData], role: &str) -> Result<()> {
    for t in set {
        t.validate()?;
        if t.gt.is_empty() {
            return Err(Error::InvalidData {
                trajectory: t.name.clone(),
                reason: format!("{role} trajectories need ground truth"),
            });
        }
    }
    Ok(())
}

impl ProtocolPlan {
    /// The paper's protocol. Every test trajectory must repeat the motion of a training
    /// trajectory (GT positions within [`SAME_MOTION_RMS_M`] at common epochs).
    ///
    /// # Errors
    /// [`Error::InvalidData`] for a test trajectory without GT or without a same-motion partner.
    pub fn paper_same_motion(
        training: Vec<TrajectoryData>,
        test: Vec<TrajectoryData>,
    ) -> Result<Self> {
        need_gt(&training, "training")?;
        need_gt(&test, "test")?;
        for t in &test {
            if same_motion_partner(t, &training).is_none() {
                return Err(Error::InvalidData {
                    trajectory: t.name.clone(),
                    reason: "the paper protocol needs its motion in the training set".into(),
                });
            }
        }
        Ok(Self {
            protocol: Protocol::PaperSameMotion,
            training,
            test,
        })
    }

    /// The unseen-path protocol. No test trajectory may repeat a training motion.
    ///
    /// # Errors
    /// [`Error::InvalidData`] naming a test trajectory that repeats a training motion.
    pub fn unseen_path(training: Vec<TrajectoryData>, test: Vec<TrajectoryData>) -> Result<Self> {
        need_gt(&training, "training")?;
        for t in &test {
            t.validate()?;
            if let Some(p) = same_motion_partner(t, &training) {
                return Err(Error::InvalidData {
                    trajectory: t.name.clone(),
                    reason: format!(
                        "repeats the motion of training trajectory `{}`; use the paper protocol",
                        p.name
                    ),
                });
            }
        }
        Ok(Self {
            protocol: Protocol::UnseenPath,
            training,
            test,
        })
    }

    /// The aided mode: the training set is `training` plus every test trajectory with its GT
    /// thinned to one fix per `gt_interval_s`.
    ///
    /// # Errors
    /// [`Error::InvalidConfig`] for a non-positive interval; [`Error::InvalidData`] for test
    /// trajectories without GT.
    pub fn aided(
        training: Vec<TrajectoryData>,
        test: Vec<TrajectoryData>,
        gt_interval_s: f64,
    ) -> Result<Self> {
        if !(gt_interval_s.is_finite() && gt_interval_s > 0.0) {
            return Err(crate::error::invalid(
                "aided.gt_interval_s",
                gt_interval_s,
                "(0, inf)",
            ));
        }
        need_gt(&test, "test")?;
        let mut all = training;
        all.extend(test.iter().map(|t| {
            let mut thin = t.with_gt_every(gt_interval_s);
            thin.name = format!("{} (aiding fixes)", t.name);
            thin
        }));
        need_gt(&all, "training")?;
        Ok(Self {
            protocol: Protocol::Aided { gt_interval_s },
            training: all,
            test,
        })
    }

    /// The protocol.
    pub fn protocol(&self) -> Protocol {
        self.protocol
    }
    /// What the network is trained on.
    pub fn training_set(&self) -> &[TrajectoryData] {
        &self.training
    }
    /// What the network is run on (with GT for evaluation; inference reads only the IMU).
    pub fn test_set(&self) -> &[TrajectoryData] {
        &self.test
    }

    /// Trains on the training set and runs the model on every test IMU stream.
    ///
    /// # Errors
    /// As [`crate::train::train`] and [`TrainedModel::predict`].
    pub fn run(
        &self,
        config: &PidrConfig,
        kind: ModelKind,
        progress: impl FnMut(&EpochRecord),
    ) -> Result<ProtocolOutcome> {
        let (model, report) = train(config, kind, &self.training, progress)?;
        let predictions = self
            .test
            .iter()
            .map(|t| Ok((t.name.clone(), model.predict(&t.imu)?)))
            .collect::<Result<_>>()?;
        Ok(ProtocolOutcome {
            model,
            report,
            predictions,
        })
    }
}
