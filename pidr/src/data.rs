//! Training and test data: one IMU stream with sparse ground truth at some of its epochs.

use crate::error::{Error, Result};
use nav::{ImuSample, PoseSample};

/// Ground truth must sit on an IMU epoch: the nearest IMU time stamp may differ from the GT time
/// stamp by at most this \[s\] (rounding of time stamps written to text; real-time offsets are
/// the data provider's job).
pub const GT_EPOCH_TOLERANCE_S: f64 = 1e-6;

/// One trajectory: an IMU stream and sparse ground truth (a subset of the IMU epochs).
#[derive(Clone, Debug, PartialEq)]
pub struct TrajectoryData {
    /// Name used in errors and reports.
    pub name: String,
    /// IMU samples (rates), strictly increasing in time.
    pub imu: Vec<ImuSample>,
    /// Ground-truth poses at IMU epochs, strictly increasing in time (may be empty for
    /// physics-only training or pure inference).
    pub gt: Vec<PoseSample>,
}

impl TrajectoryData {
    /// Builds and validates a trajectory.
    ///
    /// # Errors
    /// As [`TrajectoryData::validate`].
    pub fn new(name: impl Into<String>, imu: Vec<ImuSample>, gt: Vec<PoseSample>) -> Result<Self> {
        let data = Self {
            name: name.into(),
            imu,
            gt,
        };
        data.validate()?;
        Ok(data)
    }

    /// Checks the IMU stream (non-empty, finite, strictly increasing), the GT (finite, strictly
    /// increasing) and that every GT time is an IMU epoch.
    ///
    /// # Errors
    /// [`Error::InvalidData`] naming the trajectory and the first bad sample.
    pub fn validate(&self) -> Result<()> {
        self.gt_imu_indices().map(|_| ())
    }

    /// For every GT sample, the index of the IMU sample at the same epoch.
    ///
    /// # Errors
    /// [`Error::InvalidData`] as in [`TrajectoryData::validate`].
    pub fn gt_imu_indices(&self) -> Result<Vec<usize>> {
        let bad = |reason: String| Error::InvalidData {
            trajectory: self.name.clone(),
            reason,
        };
        nav::navigator::validate_imu(&self.imu).map_err(|e| bad(e.to_string()))?;
        let mut out = Vec::with_capacity(self.gt.len());
        let mut j = 0usize;
        for (i, g) in self.gt.iter().enumerate() {
            let finite = g.t.is_finite()
                && g.p_n.is_finite()
                && g.v_n.is_finite()
                && g.c_b_n.matrix().iter().all(|x| x.is_finite());
            if !finite {
                return Err(bad(format!("ground truth sample {i} is not finite")));
            }
            if i > 0 && g.t <= self.gt[i - 1].t {
                return Err(bad(format!(
                    "ground truth time is not increasing at sample {i}: t = {} s after {} s",
                    g.t,
                    self.gt[i - 1].t
                )));
            }
            while j + 1 < self.imu.len() && self.imu[j + 1].t <= g.t {
                j += 1;
            }
            let nearest = if j + 1 < self.imu.len()
                && (self.imu[j + 1].t - g.t).abs() < (g.t - self.imu[j].t).abs()
            {
                j + 1
            } else {
                j
            };
            if (self.imu[nearest].t - g.t).abs() > GT_EPOCH_TOLERANCE_S {
                return Err(bad(format!(
                    "ground truth sample {i} at t = {} s is not at an IMU epoch (nearest {} s)",
                    g.t, self.imu[nearest].t
                )));
            }
            out.push(nearest);
        }
        Ok(out)
    }

    /// Duration of the IMU stream \[s\].
    pub fn duration(&self) -> f64 {
        match (self.imu.first(), self.imu.last()) {
            (Some(a), Some(b)) => b.t - a.t,
            _ => 0.0,
        }
    }

    /// A copy whose ground truth is thinned to at most one sample per `interval_s` (the first GT
    /// sample is kept). Used by the aided protocol to give a network sparse fixes of a test run.
    pub fn with_gt_every(&self, interval_s: f64) -> Self {
        let mut gt = Vec::new();
        let mut next = f64::NEG_INFINITY;
        for g in &self.gt {
            if g.t >= next - GT_EPOCH_TOLERANCE_S {
                gt.push(*g);
                next = g.t + interval_s;
            }
        }
        Self {
            name: self.name.clone(),
            imu: self.imu.clone(),
            gt,
        }
    }

    /// A copy without ground truth (what inference gets).
    pub fn without_gt(&self) -> Self {
        Self {
            name: self.name.clone(),
            imu: self.imu.clone(),
            gt: Vec::new(),
        }
    }
}
