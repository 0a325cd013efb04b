//! A navigation solution that cannot be physical: non-finite values, or a speed beyond what the
//! IMU's specific force could have produced from the initial state. This catches blow-ups
//! (a diverged filter, a corrupted network), never drift: the bound is deliberately loose.
//!
//! | symbol | meaning |
//! |---|---|
//! | `f_b` | measured specific force \[m/s^2\] |
//! | `g_max` | the largest gravity on or near the Earth, [`G_MAX_MPS2`] |
//! | `v_0` | initial velocity \[m/s\] |
//! | `S(t)` | the speed bound at time t \[m/s\] |
//!
//! The velocity obeys dv/dt = C_b^n f_b + g + (Coriolis and transport-rate terms, below
//! 2 * 7.3e-5 * |v| + |v|^2 / R, negligible against the margins), so
//! |v(t)| <= |v_0| + integral over [t_0, t] of (|f_b| + g_max) dt. The check allows twice that
//! plus [`SPEED_MARGIN_MPS`], so that methods that do not start from `v_0` exactly (a learned
//! map from time and IMU sample to a pose) pass as long as they do not blow up.

use crate::imu::ImuSample;
use crate::pose::PoseSample;
use crate::{Error, Result};

/// An upper bound on gravity near the Earth's surface \[m/s^2\] (normal gravity is 9.78 at the
/// equator and 9.83 at the poles; a kilometre of depth or height changes it by 0.3 %).
pub const G_MAX_MPS2: f64 = 9.9;
/// The allowance added to the speed bound \[m/s\].
pub const SPEED_MARGIN_MPS: f64 = 10.0;

/// Checks `solution` against the IMU stream it was computed from.
///
/// # Errors
/// [`Error::Implausible`] naming the first pose with a non-finite value or a speed beyond the
/// bound of the module doc, with its index and time.
pub fn check_solution(
    imu: &[ImuSample],
    initial: &PoseSample,
    solution: &[PoseSample],
) -> Result<()> {
    // cumulative integral of (|f_b| + g_max) over the IMU epochs (rectangle rule, each sample
    // held over the interval that follows it: the bound is loose by a factor of 2 anyway)
    let mut t = Vec::with_capacity(imu.len());
    let mut reach = Vec::with_capacity(imu.len());
    let mut acc = 0.0;
    for (k, s) in imu.iter().enumerate() {
        if k > 0 {
            let dt = s.t - imu[k - 1].t;
            acc += (imu[k - 1].f_b.norm() + G_MAX_MPS2) * dt.max(0.0);
        }
        t.push(s.t);
        reach.push(acc);
    }
    let v0 = initial.v_n.norm();
    for (i, p) in solution.iter().enumerate() {
        let finite = p.t.is_finite()
            && p.p_n.is_finite()
            && p.v_n.is_finite()
            && p.c_b_n.matrix().iter().all(|c| c.is_finite())
            && p.geodetic
                .is_none_or(|g| g.lat.is_finite() && g.lon.is_finite() && g.height.is_finite());
        if !finite {
            return Err(Error::Implausible {
                index: i,
                t: p.t,
                what: "a non-finite position, velocity or attitude".into(),
            });
        }
        // the bound at the last IMU epoch at or before p.t (or the next one, if p.t precedes
        // the stream by round-off)
        let k = t.partition_point(|&ti| ti <= p.t).max(1) - 1;
        let bound = 2.0 * (v0 + reach.get(k).copied().unwrap_or(acc)) + SPEED_MARGIN_MPS;
        let speed = p.v_n.norm();
        if speed > bound {
            return Err(Error::Implausible {
                index: i,
                t: p.t,
                what: format!(
                    "speed {speed:.4e} m/s, beyond the {bound:.1} m/s the IMU's specific force \
                     could produce from the initial state (a blow-up, not drift)"
                ),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::{Body, Nav, Rotation, Vec3};

    fn level(t: f64) -> ImuSample {
        ImuSample {
            t,
            f_b: Vec3::<Body>::new(0.0, 0.0, -9.8),
            w_b: Vec3::zeros(),
        }
    }

    fn pose(t: f64, v_north: f64) -> PoseSample {
        PoseSample {
            t,
            p_n: Vec3::<Nav>::zeros(),
            v_n: Vec3::new(v_north, 0.0, 0.0),
            c_b_n: Rotation::identity(),
            geodetic: None,
        }
    }

    #[test]
    fn drift_passes_and_a_blow_up_is_named_by_epoch() {
        let imu: Vec<ImuSample> = (0..101).map(|k| level(0.01 * k as f64)).collect();
        let start = pose(0.0, 1.0);
        // after 1 s the bound is 2 (1 + 19.7) + 10 = 51.4 m/s
        let drifting: Vec<PoseSample> = imu.iter().map(|s| pose(s.t, 1.0 + 40.0 * s.t)).collect();
        check_solution(&imu, &start, &drifting).unwrap();
        let mut blown = drifting.clone();
        blown[60].v_n = Vec3::new(0.0, 0.0, -6.6e34);
        let err = check_solution(&imu, &start, &blown)
            .unwrap_err()
            .to_string();
        assert!(err.contains("epoch 60") && err.contains("t = 0.6"), "{err}");
    }

    #[test]
    fn a_non_finite_pose_is_refused() {
        let imu: Vec<ImuSample> = (0..3).map(|k| level(k as f64)).collect();
        let mut sol: Vec<PoseSample> = imu.iter().map(|s| pose(s.t, 0.0)).collect();
        sol[2].p_n = Vec3::new(f64::NAN, 0.0, 0.0);
        let err = check_solution(&imu, &sol[0], &sol).unwrap_err().to_string();
        assert!(
            err.contains("epoch 2") && err.contains("non-finite"),
            "{err}"
        );
    }
}
