//! The SO(3) exponential map and left Jacobian, with series forms for the small angles of one
//! IMU step.
//!
//! A strapdown step rotates by a few milliradians (0.01 rad at 100 Hz and 1 rad/s) and the
//! Earth-plus-transport rotation of the navigation frame per step is below 1e-6 rad. For such
//! angles the trigonometric coefficients of the exponential map and of the Jacobian are
//! evaluated by their Taylor series, truncated where the first omitted term is below 1e-17
//! relative (|a| < [`SERIES_MAX_ANGLE`]), so the result equals the closed form to round-off;
//! larger angles use the closed form (nalgebra's `from_scaled_axis` for the exponential map).
//! The tests compare both forms on either side of the switch.

use nalgebra::{Quaternion, UnitQuaternion, Vector3};

/// Largest angle \[rad\] for which the series forms are used (the first omitted term of each
/// series is below 1e-17 relative there).
pub const SERIES_MAX_ANGLE: f64 = 0.05;

const SERIES_MAX_ANGLE_SQ: f64 = SERIES_MAX_ANGLE * SERIES_MAX_ANGLE;

/// The unit quaternion of the rotation vector `phi`: exp([phi x]) as a quaternion
/// `(cos(a/2), sin(a/2) phi / a)` with `a = |phi|`.
#[inline]
pub fn exp_quaternion(phi: &Vector3<f64>) -> UnitQuaternion<f64> {
    let a2 = phi.norm_squared();
    if a2 >= SERIES_MAX_ANGLE_SQ {
        return UnitQuaternion::from_scaled_axis(*phi);
    }
    // cos(a/2) = sum (-1)^n (a/2)^(2n) / (2n)!, sin(a/2)/a = sum (-1)^n (a/2)^(2n) / (2 (2n+1)!)
    // (constant reciprocals are multiplications: a division by 12.0 would not be folded)
    let x = a2 * 0.25;
    let w = 1.0
        - x * (1.0 / 2.0)
            * (1.0 - x * (1.0 / 12.0) * (1.0 - x * (1.0 / 30.0) * (1.0 - x * (1.0 / 56.0))));
    let s = 0.5
        * (1.0
            - x * (1.0 / 6.0)
                * (1.0 - x * (1.0 / 20.0) * (1.0 - x * (1.0 / 42.0) * (1.0 - x * (1.0 / 72.0)))));
    // |(w, s phi)| = 1 to round-off: the truncation error is far below one ulp
    UnitQuaternion::new_unchecked(Quaternion::new(w, s * phi.x, s * phi.y, s * phi.z))
}

/// The coefficients `(c1, c2)` of the left Jacobian J(phi) = I + c1 [phi x] + c2 [phi x]^2,
/// `c1 = (1 - cos a) / a^2`, `c2 = (a - sin a) / a^3`, for `a2 = |phi|^2`.
#[inline]
pub fn left_jacobian_coefficients(a2: f64) -> (f64, f64) {
    if a2 < SERIES_MAX_ANGLE_SQ {
        // c1 = sum (-1)^n a^(2n) / (2n+2)!, c2 = sum (-1)^n a^(2n) / (2n+3)!
        let c1 =
            0.5 * (1.0 - a2 * (1.0 / 12.0) * (1.0 - a2 * (1.0 / 30.0) * (1.0 - a2 * (1.0 / 56.0))));
        let c2 = (1.0 - a2 * (1.0 / 20.0) * (1.0 - a2 * (1.0 / 42.0) * (1.0 - a2 * (1.0 / 72.0))))
            * (1.0 / 6.0);
        (c1, c2)
    } else {
        let a = a2.sqrt();
        ((1.0 - a.cos()) / a2, (a - a.sin()) / (a2 * a))
    }
}

/// J(phi) v without forming the matrix: `v + c1 phi x v + c2 phi x (phi x v)`.
#[inline]
pub fn left_jacobian_apply(phi: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
    let (c1, c2) = left_jacobian_coefficients(phi.norm_squared());
    let pv = phi.cross(v);
    v + pv * c1 + phi.cross(&pv) * c2
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closed_jacobian(phi: &Vector3<f64>, v: &Vector3<f64>) -> Vector3<f64> {
        let a = phi.norm();
        let k = phi.cross_matrix();
        (nalgebra::Matrix3::identity()
            + k * ((1.0 - a.cos()) / (a * a))
            + k * k * ((a - a.sin()) / (a * a * a)))
            * v
    }

    /// Angles on both sides of the series switch, down to 1e-6 rad (below that the closed
    /// form itself loses digits to cancellation, so it is no reference).
    fn angles() -> Vec<f64> {
        vec![
            1e-6, 1e-4, 1e-3, 0.01, 0.03, 0.049_999, 0.050_001, 0.2, 1.0, 3.0,
        ]
    }

    #[test]
    fn exponential_matches_nalgebra_to_round_off() {
        let dir = Vector3::new(0.3, -0.5, 0.81).normalize();
        for a in angles() {
            let phi = dir * a;
            let q = exp_quaternion(&phi);
            let r = UnitQuaternion::from_scaled_axis(phi);
            let d = (q.into_inner().coords - r.into_inner().coords).amax();
            assert!(d < 4e-16, "angle {a}: quaternions differ by {d:e}");
            assert!(
                (q.into_inner().norm() - 1.0).abs() < 4e-16,
                "angle {a}: not unit"
            );
        }
        assert_eq!(
            exp_quaternion(&Vector3::zeros()),
            UnitQuaternion::identity()
        );
    }

    #[test]
    fn jacobian_series_matches_closed_form() {
        let dir = Vector3::new(-0.7, 0.2, 0.4).normalize();
        let v = Vector3::new(0.11, -0.03, 9.81);
        for a in angles().into_iter().filter(|a| *a >= 1e-3) {
            let phi = dir * a;
            let d = (left_jacobian_apply(&phi, &v) - closed_jacobian(&phi, &v)).amax();
            // the closed form's cancellation error grows as eps / a^2 for small a
            assert!(d < 1e-15 * v.norm() / (a * a).min(1.0), "angle {a}: {d:e}");
        }
    }

    #[test]
    fn jacobian_integrates_the_rotating_frame() {
        // T J(w T) v = integral_0^T exp(t [w x]) v dt, checked by Simpson's rule
        let w = Vector3::new(0.4, -1.1, 0.7);
        let v = Vector3::new(1.0, 2.0, -0.5);
        let t = 0.02;
        let n = 200;
        let h = t / n as f64;
        let mut sum = Vector3::zeros();
        for i in 0..=n {
            let weight = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            sum += exp_quaternion(&(w * (i as f64 * h))) * v * weight;
        }
        let simpson = sum * (h / 3.0);
        let d = (left_jacobian_apply(&(w * t), &v) * t - simpson).amax();
        assert!(d < 1e-15, "{d:e}");
    }
}
