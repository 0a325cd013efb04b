//! Floors: the trivial predictors every method must beat before its number means anything.
//!
//! | floor | what it predicts at test epoch t (tau = t - t_0, time since the run's start) |
//! |---|---|
//! | [`StayAtStart`] | the first GT pose, held: p(t) = p_0 |
//! | [`TrainMean`] | the mean over the training runs of their GT position at the same tau: the best a map from t alone can do in mean square |
//! | [`MotionPrior`] | dead reckoning with the gyro-integrated attitude C_b^n(t) from the first GT attitude and a constant forward body velocity [s, 0, 0] (non-holonomic: no lateral or vertical body velocity), s the mean GT speed of the training runs |
//!
//! A learned method that does not beat [`TrainMean`] has learned the mean of its training runs
//! and nothing else; one that does not beat [`MotionPrior`] has not recovered more than one
//! number (a speed) from the data. All three output one pose per IMU epoch and are scored like
//! every other method.

use crate::error::{Error, Result};
use crate::morpi::heading::integrate_attitude;
use nav::{ImuSample, Nav, Navigator, PoseSample, Trajectory, Vec3};

/// The first GT pose, held at every IMU epoch (zero velocity).
#[derive(Clone, Copy, Debug, Default)]
pub struct StayAtStart;

impl Navigator for StayAtStart {
    fn name(&self) -> &str {
        "stay-at-start"
    }

    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        nav::navigator::validate_imu(imu)?;
        Ok(imu
            .iter()
            .map(|s| PoseSample {
                t: s.t,
                v_n: Vec3::zeros(),
                ..*initial
            })
            .collect())
    }
}

/// At each epoch, the mean over the training runs of their GT position at the same time since
/// start (linearly interpolated; a run shorter than tau holds its last position).
#[derive(Clone, Debug)]
pub struct TrainMean {
    /// Each training run's GT as (tau \[s\], position).
    runs: Vec<Vec<(f64, Vec3<Nav>)>>,
}

fn check_runs(what: &str, runs: &[&[PoseSample]]) -> Result<()> {
    if runs.is_empty() || runs.iter().any(|r| r.is_empty()) {
        return Err(Error::InsufficientData {
            what: format!("{what} (training runs with GT)"),
            needed: 1,
            got: runs.iter().filter(|r| !r.is_empty()).count(),
        });
    }
    Ok(())
}

impl TrainMean {
    /// From the GT of the training runs.
    ///
    /// # Errors
    /// [`Error::InsufficientData`] without a non-empty training run.
    pub fn fit(training_gt: &[&[PoseSample]]) -> Result<Self> {
        check_runs("train-mean", training_gt)?;
        Ok(Self {
            runs: training_gt
                .iter()
                .map(|r| r.iter().map(|p| (p.t - r[0].t, p.p_n)).collect())
                .collect(),
        })
    }

    /// The mean training position at time since start `tau` \[s\].
    pub fn position_at(&self, tau: f64) -> Vec3<Nav> {
        let mut sum = Vec3::zeros();
        for run in &self.runs {
            let k = run.partition_point(|(t, _)| *t <= tau);
            let p = if k == 0 {
                run[0].1
            } else if k == run.len() {
                run[run.len() - 1].1
            } else {
                let ((ta, pa), (tb, pb)) = (run[k - 1], run[k]);
                pa + (pb - pa) * ((tau - ta) / (tb - ta))
            };
            sum += p;
        }
        sum * (1.0 / self.runs.len() as f64)
    }
}

impl Navigator for TrainMean {
    fn name(&self) -> &str {
        "train-mean"
    }

    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        nav::navigator::validate_imu(imu)?;
        let t0 = imu[0].t;
        let mut out: Trajectory = imu
            .iter()
            .map(|s| PoseSample {
                t: s.t,
                p_n: self.position_at(s.t - t0),
                geodetic: None,
                ..*initial
            })
            .collect();
        // velocity by central differences of the predicted positions
        for k in 0..out.len() {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(out.len() - 1));
            let dt = out[b].t - out[a].t;
            out[k].v_n = if dt > 0.0 {
                (out[b].p_n - out[a].p_n) * (1.0 / dt)
            } else {
                Vec3::zeros()
            };
        }
        Ok(out)
    }
}

/// Gyro-integrated attitude times one constant forward speed.
#[derive(Clone, Copy, Debug)]
pub struct MotionPrior {
    speed_mps: f64,
}

impl MotionPrior {
    /// The speed: the mean GT speed |v| over every GT sample of the training runs.
    ///
    /// # Errors
    /// [`Error::InsufficientData`] without a non-empty training run.
    pub fn fit(training_gt: &[&[PoseSample]]) -> Result<Self> {
        check_runs("motion-prior", training_gt)?;
        let (sum, n) = training_gt
            .iter()
            .flat_map(|r| r.iter())
            .fold((0.0, 0usize), |(s, n), p| (s + p.v_n.norm(), n + 1));
        Ok(Self {
            speed_mps: sum / n as f64,
        })
    }

    /// The constant forward speed in use \[m/s\].
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }
}

impl Navigator for MotionPrior {
    fn name(&self) -> &str {
        "motion-prior"
    }

    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        nav::navigator::validate_imu(imu)?;
        let attitude = integrate_attitude(imu, initial.c_b_n);
        let forward = nav::Vec3::<nav::Body>::new(self.speed_mps, 0.0, 0.0);
        let mut p = initial.p_n;
        let mut out = Vec::with_capacity(imu.len());
        for (k, s) in imu.iter().enumerate() {
            let v = attitude[k] * forward;
            if k > 0 {
                // trapezoid of the body-forward velocity resolved in NED
                let dt = s.t - imu[k - 1].t;
                p += (attitude[k - 1] * forward + v) * (0.5 * dt);
            }
            out.push(PoseSample {
                t: s.t,
                p_n: p,
                v_n: v,
                c_b_n: attitude[k],
                geodetic: None,
            });
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::{Body, Euler, Rotation};

    fn pose(t: f64, n: f64, e: f64, v: f64) -> PoseSample {
        PoseSample {
            t,
            p_n: Vec3::new(n, e, 0.0),
            v_n: Vec3::new(v, 0.0, 0.0),
            c_b_n: Rotation::identity(),
            geodetic: None,
        }
    }

    fn level(t: f64, w_z: f64) -> ImuSample {
        ImuSample {
            t,
            f_b: Vec3::<Body>::new(0.0, 0.0, -9.81),
            w_b: Vec3::new(0.0, 0.0, w_z),
        }
    }

    #[test]
    fn train_mean_of_two_straight_runs_is_their_midline() {
        // run a: north at 1 m/s from (0, 0), starting at t = 5 s; run b: north at 3 m/s from
        // (0, 2), starting at t = 0, 10 s long; the mean at tau is (2 tau, 1) while both run
        let a: Vec<_> = (0..=20)
            .map(|k| pose(5.0 + k as f64 * 0.5, k as f64 * 0.5, 0.0, 1.0))
            .collect();
        let b: Vec<_> = (0..=20)
            .map(|k| pose(k as f64 * 0.5, 1.5 * k as f64, 2.0, 3.0))
            .collect();
        let mut floor = TrainMean::fit(&[&a, &b]).unwrap();
        let imu: Vec<_> = (0..=80)
            .map(|k| level(100.0 + k as f64 * 0.125, 0.0))
            .collect();
        let out = floor.navigate(&imu, &pose(100.0, 0.0, 0.0, 0.0)).unwrap();
        for p in &out {
            let tau = p.t - 100.0;
            assert!(
                (p.p_n - Vec3::new(2.0 * tau, 1.0, 0.0)).norm() < 1e-12,
                "tau {tau}"
            );
            assert!((p.v_n.x() - 2.0).abs() < 1e-9);
        }
        // a run that has ended holds its last position
        assert!((floor.position_at(12.0) - Vec3::new(20.0, 1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn stay_at_start_holds_the_first_pose() {
        let imu: Vec<_> = (0..10).map(|k| level(k as f64, 0.3)).collect();
        let start = pose(0.0, 4.0, -2.0, 1.5);
        let out = StayAtStart.navigate(&imu, &start).unwrap();
        assert_eq!(out.len(), 10);
        assert!(out
            .iter()
            .all(|p| p.p_n == start.p_n && p.v_n.norm() == 0.0));
    }

    #[test]
    fn motion_prior_on_a_circle_closes_the_circle() {
        // constant yaw rate w at speed s: a circle of radius s / w, back at the start after
        // one period
        let (s, w) = (0.5, 0.2);
        let train = [pose(0.0, 0.0, 0.0, s), pose(1.0, s, 0.0, s)];
        let mut prior = MotionPrior::fit(&[&train]).unwrap();
        assert!((prior.speed_mps() - s).abs() < 1e-12);
        let period = 2.0 * std::f64::consts::PI / w;
        let n = 20_000;
        let imu: Vec<_> = (0..=n)
            .map(|k| level(period * k as f64 / n as f64, w))
            .collect();
        let mut start = pose(0.0, 0.0, 0.0, s);
        start.c_b_n = Euler::new(0.0, 0.0, 0.0).to_rotation();
        let out = prior.navigate(&imu, &start).unwrap();
        let quarter = &out[n / 4];
        // after a quarter turn from north, turning right (positive yaw): (r, r)
        let r = s / w;
        assert!(
            (quarter.p_n - Vec3::new(r, r, 0.0)).norm() < 1e-4,
            "{:?}",
            quarter.p_n
        );
        assert!(out[n].p_n.norm() < 1e-4, "{:?}", out[n].p_n);
        assert!(out.iter().all(|p| (p.v_n.norm() - s).abs() < 1e-9));
    }
}
