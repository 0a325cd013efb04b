//! Linear covariance analysis of an unaided level planar INS along a true path: the 1-sigma
//! position error that the error sources of [`DriftInputs`] produce when they are propagated
//! through the INS error dynamics linearised about the true heading and specific force.
//!
//! Error state (8): heading error dpsi, velocity error dv (north, east), position error dp
//! (north, east), accelerometer bias b_a (body x, y) and yaw-gyro bias b_g, all constant biases
//! drawn once. With R(psi) the body-to-NED rotation of the plane, f_b the body specific force
//! and J = [[0, -1], [1, 0]],
//!
//! ```text
//! dpsi' = b_g + n_g
//! dv'   = R(psi) (b_a + n_a) + J R(psi) f_b dpsi
//! dp'   = dv
//! ```
//!
//! with white noises of densities N_g and N_a. The initial covariance holds the initial
//! velocity error, the accelerometer bias plus the uncompensated tilt (g d0, a body-fixed bias
//! of the horizontal accelerometers) and the gyro bias. Each sample interval is propagated with
//! the second-order Phi and Q_d of [`super::covariance::propagate`], which are exact for the
//! bias -> velocity -> position chain.
//!
//! On a straight path this reproduces the closed-form accelerometer terms of the module's table;
//! on a turning path a body-fixed bias is modulated by the heading and grows as b t / omega
//! instead of b t^2 / 2. Unlike the table's cross-track rows (which assume a navigator that
//! rotates a known speed by its heading), a heading error acts on a strapdown planar INS only
//! through the specific force it mis-resolves, J R f dpsi.

use super::covariance::{check_inputs, check_path, propagate, Sampler};
use super::DriftInputs;
use crate::error::{Error, Result};
use nalgebra::{SMatrix, SVector};
use nav::validate::InvalidParameter;

type Matrix8 = SMatrix<f64, 8, 8>;

/// One epoch of the true path of a level planar vehicle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarPathSample {
    /// Time \[s\].
    pub t: f64,
    /// True heading psi \[rad\].
    pub yaw: f64,
    /// Specific force along body x and y \[m/s^2\].
    pub f_b: [f64; 2],
}

/// The 1-sigma horizontal position error (t relative to the first sample \[s\], sigma \[m\]) of
/// an unaided planar INS with the error magnitudes `inputs` along `path`, at `points` evenly
/// spaced times (see the module documentation).
///
/// # Errors
/// [`Error::InvalidParameter`] for fewer than two path samples or points, times that do not
/// increase, or a negative or non-finite input.
pub fn planar_path_reference(
    inputs: &DriftInputs,
    path: &[PlanarPathSample],
    points: usize,
) -> Result<Vec<(f64, f64)>> {
    let times: Vec<f64> = path.iter().map(|s| s.t).collect();
    check_path(&times, points)?;
    check_inputs(inputs)?;
    if let Some(i) = path
        .iter()
        .position(|s| !(s.yaw.is_finite() && s.f_b.iter().all(|x| x.is_finite())))
    {
        return Err(Error::InvalidParameter(InvalidParameter::new(
            "drift.path",
            format!("sample {i}: yaw {}, f_b {:?}", path[i].yaw, path[i].f_b),
            "a finite heading and specific force",
        )));
    }
    let mut p = Matrix8::zeros();
    let dv0 = inputs.initial_velocity_error * inputs.initial_velocity_error;
    let tilt_bias = inputs.gravity * inputs.tilt;
    let ba = inputs.accel_bias * inputs.accel_bias + tilt_bias * tilt_bias;
    for (i, v) in [(1, dv0), (2, dv0), (5, ba), (6, ba)] {
        p[(i, i)] = v;
    }
    p[(7, 7)] = inputs.gyro_bias * inputs.gyro_bias;
    let mut q = Matrix8::zeros();
    q[(0, 0)] = inputs.gyro_noise_density * inputs.gyro_noise_density;
    q[(1, 1)] = inputs.accel_noise_density * inputs.accel_noise_density;
    q[(2, 2)] = q[(1, 1)];

    let radial = |p: &Matrix8| (p[(3, 3)] + p[(4, 4)]).max(0.0).sqrt();
    let mut curve = Sampler::new(path[0].t, path[path.len() - 1].t - path[0].t, points);
    curve.record(path[0].t, radial(&p));
    for w in path.windows(2) {
        p = propagate(&p, &error_dynamics(&w[0]), &q, w[1].t - w[0].t);
        curve.record(w[1].t, radial(&p));
    }
    Ok(curve.finish())
}

/// The continuous error-dynamics matrix F at one path sample.
fn error_dynamics(s: &PlanarPathSample) -> Matrix8 {
    let (sy, cy) = s.yaw.sin_cos();
    // R(psi) f_b, the specific force in NED
    let f_n = SVector::<f64, 2>::new(cy * s.f_b[0] - sy * s.f_b[1], sy * s.f_b[0] + cy * s.f_b[1]);
    let mut f = Matrix8::zeros();
    f[(0, 7)] = 1.0;
    // dv' = R b_a + J R f dpsi, J R f = (-f_e, f_n)
    f[(1, 0)] = -f_n.y;
    f[(2, 0)] = f_n.x;
    f[(1, 5)] = cy;
    f[(1, 6)] = -sy;
    f[(2, 5)] = sy;
    f[(2, 6)] = cy;
    f[(3, 1)] = 1.0;
    f[(4, 2)] = 1.0;
    f
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(
        duration: f64,
        rate_hz: f64,
        sample: impl Fn(f64) -> (f64, [f64; 2]),
    ) -> Vec<PlanarPathSample> {
        let n = (duration * rate_hz).round() as usize;
        (0..=n)
            .map(|k| {
                let t = k as f64 / rate_hz;
                let (yaw, f_b) = sample(t);
                PlanarPathSample { t, yaw, f_b }
            })
            .collect()
    }

    fn inputs() -> DriftInputs {
        DriftInputs {
            gravity: 9.8,
            ..DriftInputs::default()
        }
    }

    fn final_sigma(r: &[(f64, f64)]) -> f64 {
        r.last().expect("points").1
    }

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * b.abs()
    }

    #[test]
    fn a_straight_path_reproduces_the_closed_form_accelerometer_terms() {
        // constant velocity on a fixed heading: f_b = 0, the table's planar accel rows
        let i = DriftInputs {
            accel_noise_density: 2e-3,
            accel_bias: 5e-3,
            initial_velocity_error: 0.02,
            ..inputs()
        };
        let t = 300.0;
        let r = planar_path_reference(&i, &path(t, 50.0, |_| (0.7, [0.0, 0.0])), 11).unwrap();
        assert_eq!(r.len(), 11);
        let closed = DriftReference::new(
            &DriftInputs { speed: 0.0, ..i },
            super::super::DriftModel::Planar,
            t,
            11,
        )
        .unwrap();
        for ((tp, sp), (tc, sc)) in r.iter().zip(&closed.total_radial) {
            assert!((tp - tc).abs() < 1e-9);
            assert!(close(*sp, *sc, 1e-3) || *sc == 0.0, "t {tp}: {sp} vs {sc}");
        }
    }

    use super::super::DriftReference;

    #[test]
    fn a_gyro_bias_acts_through_the_mis_resolved_acceleration() {
        // from rest with constant acceleration a along the heading: the heading error b_g t
        // mis-resolves a into a cross-track a b_g t, so the error is a b_g t^3 / 6
        let (a, bg) = (0.2, 1e-4);
        let i = DriftInputs {
            gyro_bias: bg,
            ..inputs()
        };
        let t = 120.0;
        let r = planar_path_reference(&i, &path(t, 100.0, |_| (-1.1, [a, 0.0])), 2).unwrap();
        assert!(
            close(final_sigma(&r), a * bg * t.powi(3) / 6.0, 1e-3),
            "{r:?}"
        );
        // at constant velocity the same bias does nothing to a strapdown planar INS
        let r = planar_path_reference(&i, &path(t, 100.0, |_| (-1.1, [0.0, 0.0])), 2).unwrap();
        assert!(final_sigma(&r) < 1e-12);
    }

    #[test]
    fn a_circle_modulates_a_body_fixed_accelerometer_bias() {
        // heading w t, centripetal f_y = v w: the error from a bias b of random direction is
        // b |M(t)|_F with M = int int R(w u) du ds, |M|_F^2 = 2 ((1 - cos wt)^2 / w^2 +
        // (t - sin(wt) / w)^2) / w^2: it grows as sqrt(2) b t / w, not b t^2 / 2
        let (b, w, v) = (5e-3, 0.25, 0.13);
        let i = DriftInputs {
            accel_bias: b,
            ..inputs()
        };
        let t = 300.0;
        let r = planar_path_reference(&i, &path(t, 100.0, |t| (w * t, [0.0, v * w])), 31).unwrap();
        for &(tk, sk) in &r[1..] {
            let (s, c) = (w * tk).sin_cos();
            let m2 = 2.0 * ((1.0 - c).powi(2) / (w * w) + (tk - s / w).powi(2)) / (w * w);
            assert!(
                close(sk, b * m2.sqrt(), 1e-3),
                "t {tk}: {sk} vs {}",
                b * m2.sqrt()
            );
        }
        let straight = b * t * t / 2.0 * 2f64.sqrt();
        assert!(final_sigma(&r) < straight / 20.0);
    }

    #[test]
    fn bad_paths_are_rejected() {
        let p = path(1.0, 10.0, |_| (0.0, [0.0, 0.0]));
        assert!(planar_path_reference(&inputs(), &p[..1], 10).is_err());
        assert!(planar_path_reference(&inputs(), &p, 1).is_err());
        let mut back = p.clone();
        back[3].t = back[2].t;
        assert!(planar_path_reference(&inputs(), &back, 10).is_err());
        let mut nan = p.clone();
        nan[0].yaw = f64::NAN;
        assert!(planar_path_reference(&inputs(), &nan, 10).is_err());
        let neg = DriftInputs {
            accel_noise_density: -1.0,
            ..inputs()
        };
        assert!(planar_path_reference(&neg, &p, 10).is_err());
    }
}
