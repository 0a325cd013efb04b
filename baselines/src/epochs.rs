//! A reference at its own times put onto the IMU's epochs, for what needs it there (training
//! pairs, NEES at reference epochs, the initial state at the first IMU sample).
//!
//! | symbol | meaning |
//! |---|---|
//! | t_j | reference epochs (on the IMU clock) |
//! | t_k | IMU epochs |
//! | k(j) | the IMU epoch of fix j: the nearest, but for the first fix the first IMU epoch at or after t_0 and for the last the last at or before t_end, so that every k(j) lies inside the reference's span |
//!
//! Fix j becomes the reference interpolated at t_{k(j)}: position, velocity and geodetic
//! position linearly between the two fixes around it, attitude by the quaternion slerp. A fix
//! within [`SAME_EPOCH_S`] of an IMU epoch is kept as it is (simulated GT is on the IMU's
//! epochs and passes through unchanged). Two fixes on one IMU epoch (a reference faster than
//! the IMU) keep the first. The shift is at most half an IMU period (4.2 ms at 120 Hz); over it
//! the linear interpolant of a 10 Hz reference differs from the motion by about a t_s dt / 2
//! (0.2 mm at 1 m/s^2), far below a real reference's noise.

use crate::error::{Error, Result};
use nav::{Geodetic, PoseSample, Rotation, Trajectory};

/// A fix this close to an IMU epoch is on it \[s\].
pub const SAME_EPOCH_S: f64 = 1e-6;

/// A reference on IMU epochs.
#[derive(Clone, Debug, PartialEq)]
pub struct OnImuEpochs {
    /// The IMU epochs of the first and last fix (indices into the IMU stream).
    pub first: usize,
    /// See `first`.
    pub last: usize,
    /// The fixes at their IMU epochs.
    pub reference: Trajectory,
    /// Fixes that shared an IMU epoch with the one before (dropped).
    pub merged: usize,
}

/// The reference interpolated at `t` between samples `a` and `b` (t_a <= t <= t_b).
pub fn interpolate(a: &PoseSample, b: &PoseSample, t: f64) -> PoseSample {
    let span = b.t - a.t;
    let s = if span > 0.0 {
        ((t - a.t) / span).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let lerp = |x: f64, y: f64| x + (y - x) * s;
    let q = a
        .c_b_n
        .quaternion()
        .try_slerp(&b.c_b_n.quaternion(), s, 1e-12)
        .unwrap_or_else(|| a.c_b_n.quaternion());
    PoseSample {
        t,
        p_n: a.p_n + (b.p_n - a.p_n) * s,
        v_n: a.v_n + (b.v_n - a.v_n) * s,
        c_b_n: Rotation::from_quaternion(q),
        geodetic: match (a.geodetic, b.geodetic) {
            (Some(g), Some(h)) => Some(Geodetic::new(
                lerp(g.lat, h.lat),
                lerp(g.lon, h.lon),
                lerp(g.height, h.height),
            )),
            _ => None,
        },
    }
}

/// The reference `reference` (time-ordered, on the IMU clock) on the IMU epochs `imu_t`
/// (see the module doc).
///
/// # Errors
/// [`Error::TimeSeries`] for an empty or unordered series, or a reference with no IMU epoch
/// inside its span.
pub fn on_imu_epochs(imu_t: &[f64], reference: &[PoseSample]) -> Result<OnImuEpochs> {
    let bad = |reason: String| Error::TimeSeries {
        what: "reference".into(),
        reason,
    };
    if imu_t.is_empty() || reference.is_empty() {
        return Err(bad("no IMU epoch or no reference fix".into()));
    }
    if let Some(j) = (1..reference.len()).find(|&j| reference[j].t <= reference[j - 1].t) {
        return Err(bad(format!(
            "time does not increase at fix {j} (t = {} s after {} s)",
            reference[j].t,
            reference[j - 1].t
        )));
    }
    let n = reference.len();
    let (t0, t1) = (reference[0].t, reference[n - 1].t);
    let lo = imu_t.partition_point(|&t| t < t0 - SAME_EPOCH_S);
    let hi = imu_t.partition_point(|&t| t <= t1 + SAME_EPOCH_S);
    if lo >= hi {
        return Err(bad(format!(
            "no IMU epoch inside the reference's span {t0}..{t1} s (IMU {}..{} s)",
            imu_t[0],
            imu_t[imu_t.len() - 1]
        )));
    }
    let mut out: Vec<PoseSample> = Vec::with_capacity(n);
    let mut epochs: Vec<usize> = Vec::with_capacity(n);
    let mut merged = 0;
    for (j, fix) in reference.iter().enumerate() {
        // the nearest IMU epoch inside [lo, hi)
        let i = imu_t[lo..hi].partition_point(|&t| t < fix.t) + lo;
        let k = if i >= hi {
            hi - 1
        } else if i > lo && (fix.t - imu_t[i - 1]) <= (imu_t[i] - fix.t) {
            i - 1
        } else {
            i
        };
        if epochs.last() == Some(&k) {
            merged += 1;
            continue;
        }
        let tk = imu_t[k];
        let sample = if (tk - fix.t).abs() <= SAME_EPOCH_S {
            *fix
        } else if tk < fix.t {
            interpolate(&reference[j.saturating_sub(1)], fix, tk)
        } else {
            interpolate(fix, &reference[(j + 1).min(n - 1)], tk)
        };
        epochs.push(k);
        out.push(sample);
    }
    Ok(OnImuEpochs {
        first: epochs[0],
        last: epochs[epochs.len() - 1],
        reference: out,
        merged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::{Euler, Vec3};

    fn fix(t: f64) -> PoseSample {
        PoseSample {
            t,
            p_n: Vec3::new(2.0 * t, -t, 0.5),
            v_n: Vec3::new(2.0, -1.0, 0.0),
            c_b_n: Euler::new(0.0, 0.0, 0.1 * t).to_rotation(),
            geodetic: None,
        }
    }

    #[test]
    fn fixes_off_the_epochs_move_to_the_nearest_epoch_inside_the_span() {
        let imu: Vec<f64> = (0..1000).map(|k| k as f64 / 100.0).collect();
        let reference: Vec<PoseSample> = (0..20).map(|j| fix(0.123 + 0.2 * j as f64)).collect();
        let r = on_imu_epochs(&imu, &reference).unwrap();
        assert_eq!(
            r.first, 13,
            "the first fix at 0.123 s goes to 0.13 s, not 0.12 s"
        );
        assert_eq!(r.reference.len(), 20);
        for g in &r.reference {
            let k = (g.t * 100.0).round();
            assert!((g.t - k / 100.0).abs() < 1e-12);
            // a linear motion is interpolated exactly
            assert!((g.p_n - fix(g.t).p_n).norm() < 1e-12);
            assert!((g.euler().yaw - 0.1 * g.t).abs() < 1e-12);
        }
        // the last fix at 3.923 s goes to 3.92 s, inside the span
        assert_eq!(r.last, 392);
    }

    #[test]
    fn fixes_on_the_epochs_pass_through_unchanged() {
        let imu: Vec<f64> = (0..100).map(|k| k as f64 * 0.01).collect();
        let reference: Vec<PoseSample> = (0..10).map(|j| fix(imu[10 * j])).collect();
        let r = on_imu_epochs(&imu, &reference).unwrap();
        assert_eq!(r.reference, reference);
        assert_eq!((r.first, r.last, r.merged), (0, 90, 0));
    }

    #[test]
    fn a_reference_faster_than_the_imu_keeps_one_fix_per_epoch() {
        let imu: Vec<f64> = (0..10).map(|k| k as f64 * 0.1).collect();
        let reference: Vec<PoseSample> = (0..40).map(|j| fix(0.0201 * j as f64)).collect();
        let r = on_imu_epochs(&imu, &reference).unwrap();
        assert_eq!(r.reference.len() + r.merged, 40);
        assert!(r.reference.windows(2).all(|w| w[1].t > w[0].t));
    }

    #[test]
    fn a_reference_outside_the_log_is_refused() {
        let imu: Vec<f64> = (0..10).map(|k| k as f64 * 0.1).collect();
        let e = on_imu_epochs(&imu, &[fix(5.0), fix(6.0)]).unwrap_err();
        assert!(e.to_string().contains("no IMU epoch inside"), "{e}");
    }
}
