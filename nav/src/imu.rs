//! IMU sample types: sampled rates and integrated increments, and the compensated increment
//! (coning and sculling corrected) that the strapdown mechanizations consume.

use crate::frames::{Body, Vec3};
use nalgebra::Matrix3;

/// One IMU epoch as sampled rates: specific force f_ib^b [m/s^2] and angular rate
/// omega_ib^b [rad/s], both resolved in the body frame, at time `t` \[s\].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuSample {
    /// Time stamp \[s\].
    pub t: f64,
    /// Specific force [m/s^2].
    pub f_b: Vec3<Body>,
    /// Angular rate [rad/s].
    pub w_b: Vec3<Body>,
}

/// One IMU interval as increments: delta-theta = integral of omega_ib^b \[rad\] and delta-v =
/// integral of f_ib^b [m/s] over (t - dt, t], both in the body frame of each instant (the raw
/// sensor integrals, with no coning or sculling compensation).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuIncrement {
    /// End of the interval \[s\].
    pub t: f64,
    /// Interval length \[s\].
    pub dt: f64,
    /// Integrated angular rate \[rad\].
    pub dtheta: Vec3<Body>,
    /// Integrated specific force [m/s].
    pub dv: Vec3<Body>,
}

/// A body-motion step ready for the mechanization: the attitude change over the interval as a
/// rotation vector `phi` (coning corrected) and the specific-force velocity change resolved in
/// the body frame at the start of the interval (rotation and sculling corrected).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CompensatedIncrement {
    /// End of the interval \[s\].
    pub t: f64,
    /// Interval length \[s\].
    pub dt: f64,
    /// Rotation vector of body(end) relative to body(start) \[rad\].
    pub phi: Vec3<Body>,
    /// Integral of C_{b(start)}^{b(t)} f dt, resolved in body(start) [m/s].
    pub dv: Vec3<Body>,
}

impl CompensatedIncrement {
    /// From raw increments, with the two-sample coning and sculling corrections that use the
    /// previous interval (Savage, *Strapdown Analytics*, 2nd ed., sections 7.1.1 and 7.2.2):
    /// phi = dtheta + dtheta_prev x dtheta / 12 and
    /// dv_rot = J(dtheta) dv + (dtheta_prev x dv + dv_prev x dtheta) / 12, where J is the SO(3)
    /// left Jacobian ([`so3_left_jacobian`]), which makes the rotation compensation exact for a
    /// constant rate (its first-order part is the classical dtheta x dv / 2).
    #[inline]
    pub fn from_increments(previous: Option<&ImuIncrement>, current: &ImuIncrement) -> Self {
        let th = current.dtheta;
        let dv = current.dv;
        let (coning, sculling) = match previous {
            Some(p) => (
                p.dtheta.cross(&th) * (1.0 / 12.0),
                (p.dtheta.cross(&dv) + p.dv.cross(&th)) * (1.0 / 12.0),
            ),
            None => (Vec3::zeros(), Vec3::zeros()),
        };
        Self {
            t: current.t,
            dt: current.dt,
            phi: th + coning,
            dv: rotate_by_jacobian(&th, &dv) + sculling,
        }
    }

    /// From two consecutive rate samples, assuming rates linear in time between them:
    /// dtheta = dt (w0 + w1) / 2, dv = dt (f0 + f1) / 2, phi = dtheta + dt^2 (w0 x w1) / 12 and
    /// dv_rot = J(dtheta) dv + dt^2 (w0 x f1 + f0 x w1) / 12 (exact for constant rates; the
    /// sculling term is the exact first-order term for linear rates).
    #[inline]
    pub fn from_rates(s0: &ImuSample, s1: &ImuSample) -> Self {
        let dt = s1.t - s0.t;
        let th = (s0.w_b + s1.w_b) * (0.5 * dt);
        let dv = (s0.f_b + s1.f_b) * (0.5 * dt);
        let dt2 = dt * dt / 12.0;
        Self {
            t: s1.t,
            dt,
            phi: th + s0.w_b.cross(&s1.w_b) * dt2,
            dv: rotate_by_jacobian(&th, &dv)
                + (s0.w_b.cross(&s1.f_b) + s0.f_b.cross(&s1.w_b)) * dt2,
        }
    }

    /// As [`Self::from_rates`] but for a level planar vehicle: only f_x, f_y and w_z are used
    /// (the other axes are set to zero before compensation), as a 2D INS does.
    pub fn planar_from_rates(s0: &ImuSample, s1: &ImuSample) -> Self {
        let planar = |s: &ImuSample| ImuSample {
            t: s.t,
            f_b: Vec3::new(s.f_b.x(), s.f_b.y(), 0.0),
            w_b: Vec3::new(0.0, 0.0, s.w_b.z()),
        };
        Self::from_rates(&planar(s0), &planar(s1))
    }

    /// As [`Self::from_increments`] but keeping only the planar axes (dv_x, dv_y, dtheta_z).
    pub fn planar_from_increments(previous: Option<&ImuIncrement>, current: &ImuIncrement) -> Self {
        let planar = |i: &ImuIncrement| ImuIncrement {
            t: i.t,
            dt: i.dt,
            dtheta: Vec3::new(0.0, 0.0, i.dtheta.z()),
            dv: Vec3::new(i.dv.x(), i.dv.y(), 0.0),
        };
        Self::from_increments(previous.map(planar).as_ref(), &planar(current))
    }
}

/// The SO(3) left Jacobian J(phi) = sum_n [phi x]^n / (n + 1)!
/// = I + (1 - cos a) / a^2 [phi x] + (a - sin a) / a^3 [phi x]^2 with a = |phi|, so that
/// integral_0^T exp(t [w x]) dt = T J(w T).
pub fn so3_left_jacobian(phi: &Vec3<Body>) -> Matrix3<f64> {
    let p = phi.vector();
    let k = p.cross_matrix();
    let (c1, c2) = crate::so3::left_jacobian_coefficients(p.norm_squared());
    Matrix3::identity() + k * c1 + k * k * c2
}

#[inline]
fn rotate_by_jacobian(th: &Vec3<Body>, dv: &Vec3<Body>) -> Vec3<Body> {
    Vec3::from_vector(crate::so3::left_jacobian_apply(&th.vector(), &dv.vector()))
}

/// Increments from rate samples by the trapezoidal rule (one increment per consecutive pair;
/// the result has `samples.len() - 1` entries). Useful to feed rate data to increment-based code.
pub fn increments_from_rates(samples: &[ImuSample]) -> Vec<ImuIncrement> {
    samples
        .windows(2)
        .map(|w| {
            let dt = w[1].t - w[0].t;
            ImuIncrement {
                t: w[1].t,
                dt,
                dtheta: (w[0].w_b + w[1].w_b) * (0.5 * dt),
                dv: (w[0].f_b + w[1].f_b) * (0.5 * dt),
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constant_rates_give_exact_rotation_vector() {
        let s0 = ImuSample {
            t: 0.0,
            f_b: Vec3::new(1.0, 0.0, 0.0),
            w_b: Vec3::new(0.0, 0.0, 0.5),
        };
        let s1 = ImuSample { t: 0.1, ..s0 };
        let c = CompensatedIncrement::from_rates(&s0, &s1);
        assert!((c.phi.z() - 0.05).abs() < 1e-15);
        // dv in the start frame for constant f along x while rotating at w about z:
        // integral of R_z(w t) f dt = [sin(wT)/w, (1 - cos(wT))/w, 0]
        let (w, t) = (0.5f64, 0.1f64);
        let exact = Vec3::<Body>::new((w * t).sin() / w, (1.0 - (w * t).cos()) / w, 0.0);
        assert!((c.dv - exact).norm() < 1e-14);
    }

    #[test]
    fn planar_increment_ignores_other_axes() {
        let s0 = ImuSample {
            t: 0.0,
            f_b: Vec3::new(0.1, 0.2, -9.8),
            w_b: Vec3::new(0.3, -0.2, 0.1),
        };
        let s1 = ImuSample { t: 0.01, ..s0 };
        let c = CompensatedIncrement::planar_from_rates(&s0, &s1);
        assert_eq!(c.phi.x(), 0.0);
        assert_eq!(c.dv.z(), 0.0);
    }
}
