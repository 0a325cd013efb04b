//! Euler angles in the aerospace ZYX convention (yaw, then pitch, then roll).
//!
//! C_b^n = R_z(yaw) R_y(pitch) R_x(roll). The paper prints the transpose of this matrix (C_n^b)
//! as "C_b^n"; this crate uses the usual convention and tests it: with yaw = +90 degrees the body
//! x axis points east.

use crate::frames::{Body, Nav, Rotation};
use nalgebra::UnitQuaternion;
use std::f64::consts::PI;

/// Roll, pitch, yaw \[rad\] (ZYX convention, body FRD relative to NED).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Euler {
    /// Rotation about body x \[rad\].
    pub roll: f64,
    /// Rotation about the intermediate y axis \[rad\], in [-pi/2, pi/2].
    pub pitch: f64,
    /// Heading from north towards east \[rad\].
    pub yaw: f64,
}

impl Euler {
    /// Euler angles from roll, pitch, yaw \[rad\].
    pub fn new(roll: f64, pitch: f64, yaw: f64) -> Self {
        Self { roll, pitch, yaw }
    }
    /// The body-to-navigation rotation C_b^n.
    pub fn to_rotation(&self) -> Rotation<Body, Nav> {
        Rotation::from_quaternion(UnitQuaternion::from_euler_angles(
            self.roll, self.pitch, self.yaw,
        ))
    }
    /// Euler angles of a body-to-navigation rotation (yaw in (-pi, pi]).
    pub fn from_rotation(c_b_n: &Rotation<Body, Nav>) -> Self {
        let (roll, pitch, yaw) = c_b_n.quaternion().euler_angles();
        Self { roll, pitch, yaw }
    }
    /// As an array `[roll, pitch, yaw]`.
    pub fn to_array(&self) -> [f64; 3] {
        [self.roll, self.pitch, self.yaw]
    }
    /// Component-wise difference with every angle wrapped to (-pi, pi].
    pub fn wrapped_difference(&self, other: &Self) -> [f64; 3] {
        [
            wrap_angle(self.roll - other.roll),
            wrap_angle(self.pitch - other.pitch),
            wrap_angle(self.yaw - other.yaw),
        ]
    }
}

/// Wraps an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frames::Vec3;
    use crate::units::DEG;
    use proptest::prelude::*;

    #[test]
    fn yaw_plus_90_deg_points_body_x_east() {
        let c_b_n = Euler::new(0.0, 0.0, 90.0 * DEG).to_rotation();
        let x_n = c_b_n * Vec3::<Body>::new(1.0, 0.0, 0.0);
        assert!((x_n.vector() - nalgebra::Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn positive_pitch_raises_the_nose() {
        let c_b_n = Euler::new(0.0, 10.0 * DEG, 0.0).to_rotation();
        let x_n = c_b_n * Vec3::<Body>::new(1.0, 0.0, 0.0);
        assert!(
            x_n.z() < 0.0,
            "nose up means body x has a negative down component"
        );
    }

    #[test]
    fn positive_roll_lowers_the_right_wing() {
        let c_b_n = Euler::new(10.0 * DEG, 0.0, 0.0).to_rotation();
        let y_n = c_b_n * Vec3::<Body>::new(0.0, 1.0, 0.0);
        assert!(y_n.z() > 0.0);
    }

    #[test]
    fn matrix_is_transpose_of_paper_equation() {
        let (r, p, y): (f64, f64, f64) = (0.3, -0.2, 1.1);
        let (sr, cr, sp, cp, sy, cy) = (r.sin(), r.cos(), p.sin(), p.cos(), y.sin(), y.cos());
        // the paper's eq. (DCM_Euler), which is C_n^b
        let paper = nalgebra::Matrix3::new(
            cp * cy,
            cp * sy,
            -sp,
            sr * sp * cy - cr * sy,
            sr * sp * sy + cr * cy,
            sr * cp,
            cr * sp * cy + sr * sy,
            cr * sp * sy - sr * cy,
            cr * cp,
        );
        let c_b_n = Euler::new(r, p, y).to_rotation().matrix();
        assert!((c_b_n.transpose() - paper).norm() < 1e-12);
    }

    proptest! {
        #[test]
        fn euler_round_trip(r in -3.1..3.1f64, p in -1.5..1.5f64, y in -3.1..3.1f64) {
            let e = Euler::new(r, p, y);
            let back = Euler::from_rotation(&e.to_rotation());
            let d = back.wrapped_difference(&e);
            prop_assert!(d.iter().all(|x| x.abs() < 1e-9));
        }

        #[test]
        fn wrap_angle_lands_in_range(a in -100.0..100.0f64) {
            let w = wrap_angle(a);
            prop_assert!(w > -PI - 1e-12 && w <= PI + 1e-12);
            prop_assert!(((a - w) / (2.0 * PI)).fract().abs() < 1e-9
                || (1.0 - ((a - w) / (2.0 * PI)).fract().abs()) < 1e-9);
        }
    }
}
