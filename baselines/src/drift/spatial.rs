//! Linear covariance analysis of an unaided 3D INS along a true path: the error sources of
//! [`DriftInputs`] propagated through the 15-state error dynamics of the EKF
//! ([`crate::ekf::propagation::system_matrix`]: position, velocity, attitude, accelerometer and
//! gyro biases) linearised about the true pose and specific force, with no measurement update.
//!
//! The initial covariance holds the initial velocity error on three axes, the attitude error
//! `tilt` on three axes, and the accelerometer and gyro biases (constant: no bias random walk).
//! The white noises enter velocity and attitude with the accelerometer and gyro densities.
//! Intervals of about [`STEP_S`] are propagated with the second-order Phi and Q_d of
//! [`super::covariance::propagate`].
//!
//! On a straight path at constant velocity this gives the closed forms of the module's table
//! (accelerometer terms on three axes, tilt and gyro bias through g on two); on a path that
//! turns, a body-fixed gyro bias tilts the platform about an axis that turns with the vehicle,
//! and the g b t^3 / 6 growth is modulated accordingly. The EKF's F omits the dependence of the
//! Earth and transport rates on the errors, so there is no Schuler feedback (the AUV's 6.6 min
//! missions are short against the 84 min period).

use super::covariance::{check_inputs, check_path, propagate, Sampler};
use super::DriftInputs;
use crate::ekf::propagation::system_matrix;
use crate::ekf::{ErrorMatrix, Nominal, ATT, BA, BG, POS, VEL};
use crate::error::{Error, Result};
use crate::ins::MechanizationKind;
use nalgebra::Vector3;
use nav::validate::InvalidParameter;
use nav::{Geodetic, PoseSample};

/// Target length of one propagation interval \[s\] (the path is thinned to about this).
pub const STEP_S: f64 = 0.1;

/// One epoch of the true path of a 3D vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpatialPathSample {
    /// The true pose (with its geodetic position for the full mechanization).
    pub pose: PoseSample,
    /// Specific force in body axes \[m/s^2\].
    pub f_b: Vector3<f64>,
}

/// The 1-sigma 3D position error (t relative to the first sample \[s\], sigma \[m\]) of an
/// unaided INS of mechanization `kind` with the error magnitudes `inputs` along `path`, at
/// `points` evenly spaced times (see the module documentation). `origin` is the local origin
/// for poses without a geodetic position.
///
/// # Errors
/// [`Error::InvalidParameter`] for fewer than two path samples or points, times that do not
/// increase, non-finite samples, or a negative or non-finite input.
pub fn spatial_path_reference(
    inputs: &DriftInputs,
    path: &[SpatialPathSample],
    kind: MechanizationKind,
    origin: Geodetic,
    points: usize,
) -> Result<Vec<(f64, f64)>> {
    let times: Vec<f64> = path.iter().map(|s| s.pose.t).collect();
    check_path(&times, points)?;
    check_inputs(inputs)?;
    if let Some(i) = path.iter().position(|s| {
        !(s.pose.t.is_finite() && s.pose.v_n.is_finite() && s.f_b.iter().all(|x| x.is_finite()))
    }) {
        return Err(Error::InvalidParameter(InvalidParameter::new(
            "drift.path",
            format!("sample {i} is not finite"),
            "finite times, velocities and specific forces",
        )));
    }
    let t0 = path[0].pose.t;
    let span = path[path.len() - 1].pose.t - t0;
    let stride = ((STEP_S * (path.len() - 1) as f64 / span).round() as usize).max(1);
    let mut thinned: Vec<&SpatialPathSample> = path.iter().step_by(stride).collect();
    if thinned.last().map(|s| s.pose.t) != Some(path[path.len() - 1].pose.t) {
        thinned.push(&path[path.len() - 1]);
    }

    let mut p = ErrorMatrix::zeros();
    let tilt = inputs.tilt * inputs.tilt;
    for k in 0..3 {
        p[(VEL + k, VEL + k)] = inputs.initial_velocity_error.powi(2);
        p[(ATT + k, ATT + k)] = tilt;
        p[(BA + k, BA + k)] = inputs.accel_bias.powi(2);
        p[(BG + k, BG + k)] = inputs.gyro_bias.powi(2);
    }
    let mut q = ErrorMatrix::zeros();
    for k in 0..3 {
        q[(VEL + k, VEL + k)] = inputs.accel_noise_density.powi(2);
        q[(ATT + k, ATT + k)] = inputs.gyro_noise_density.powi(2);
    }
    let radial = |p: &ErrorMatrix| {
        (0..3)
            .map(|k| p[(POS + k, POS + k)])
            .sum::<f64>()
            .max(0.0)
            .sqrt()
    };
    let mut curve = Sampler::new(t0, span, points);
    curve.record(t0, radial(&p));
    for w in thinned.windows(2) {
        let (a, b) = (w[0], w[1]);
        let nominal = Nominal::new(kind, &a.pose, a.pose.t, origin);
        let f_n = a.pose.c_b_n.matrix() * a.f_b;
        p = propagate(&p, &system_matrix(&nominal, &f_n), &q, b.pose.t - a.pose.t);
        curve.record(b.pose.t, radial(&p));
    }
    Ok(curve.finish())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::drift::{DriftModel, DriftReference};
    use nav::{Euler, Vec3};

    fn straight(duration: f64, rate_hz: f64, yaw: f64, speed: f64) -> Vec<SpatialPathSample> {
        let n = (duration * rate_hz).round() as usize;
        let c = Euler::new(0.0, 0.0, yaw).to_rotation();
        (0..=n)
            .map(|k| {
                let t = k as f64 / rate_hz;
                SpatialPathSample {
                    pose: PoseSample {
                        t,
                        p_n: Vec3::new(speed * t * yaw.cos(), speed * t * yaw.sin(), 0.0),
                        v_n: Vec3::new(speed * yaw.cos(), speed * yaw.sin(), 0.0),
                        c_b_n: c,
                        geodetic: None,
                    },
                    // level and unaccelerated: the accelerometers sense -g along body z
                    f_b: Vector3::new(0.0, 0.0, -9.8),
                }
            })
            .collect()
    }

    #[test]
    fn a_straight_path_reproduces_the_spatial_closed_forms() {
        let i = DriftInputs {
            accel_noise_density: 1e-3,
            accel_bias: 2e-3,
            gyro_noise_density: 1e-4,
            gyro_bias: 5e-6,
            tilt: 1e-3,
            initial_velocity_error: 0.01,
            speed: 0.0,
            gravity: 9.8,
        };
        let t = 300.0;
        let r = spatial_path_reference(
            &i,
            &straight(t, 100.0, 0.4, 1.5),
            MechanizationKind::Flat,
            Geodetic::haifa(),
            7,
        )
        .unwrap();
        let closed = DriftReference::new(&i, DriftModel::Spatial, t, 7).unwrap();
        assert_eq!(r.len(), 7);
        for ((tp, sp), (tc, sc)) in r.iter().zip(&closed.total_radial).skip(1) {
            assert!((tp - tc).abs() < 1e-9);
            // 0.1 s steps of a second-order Phi: the t^3 gyro term is off by O(h / t)
            assert!((sp - sc).abs() < 2e-3 * sc, "t {tp}: {sp} vs {sc}");
        }
    }

    #[test]
    fn turning_modulates_the_gyro_bias_tilt_error() {
        // a level turn at 0.1 rad/s (specific force: centripetal plus -g): the tilt from a
        // body-fixed gyro bias turns with the vehicle, so the g b t^3 / 6 growth collapses
        let (w, v, t): (f64, f64, f64) = (0.1, 1.5, 300.0);
        let n = (t * 50.0) as usize;
        let path: Vec<SpatialPathSample> = (0..=n)
            .map(|k| {
                let tk = k as f64 / 50.0;
                let yaw = w * tk;
                SpatialPathSample {
                    pose: PoseSample {
                        t: tk,
                        p_n: Vec3::zeros(),
                        v_n: Vec3::new(v * yaw.cos(), v * yaw.sin(), 0.0),
                        c_b_n: Euler::new(0.0, 0.0, yaw).to_rotation(),
                        geodetic: None,
                    },
                    f_b: Vector3::new(0.0, v * w, -9.8),
                }
            })
            .collect();
        let i = DriftInputs {
            gyro_bias: 5e-6,
            gravity: 9.8,
            ..DriftInputs::default()
        };
        let turning =
            spatial_path_reference(&i, &path, MechanizationKind::Flat, Geodetic::haifa(), 2)
                .unwrap();
        let straight_line = 9.8 * 5e-6 * t.powi(3) / 6.0 * 2f64.sqrt();
        let last = turning.last().unwrap().1;
        assert!(
            last < straight_line / 5.0,
            "{last} vs straight {straight_line}"
        );
        assert!(last > 0.0);
    }

    #[test]
    fn bad_paths_are_rejected() {
        let p = straight(1.0, 10.0, 0.0, 1.0);
        let i = DriftInputs::default();
        let run = |p: &[SpatialPathSample], points| {
            spatial_path_reference(&i, p, MechanizationKind::Flat, Geodetic::haifa(), points)
        };
        assert!(run(&p[..1], 10).is_err());
        assert!(run(&p, 1).is_err());
        let mut back = p.clone();
        back[4].pose.t = back[3].pose.t;
        assert!(run(&back, 10).is_err());
        let mut nan = p.clone();
        nan[2].f_b.x = f64::NAN;
        assert!(run(&nan, 10).is_err());
    }
}
