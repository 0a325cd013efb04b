//! Trajectory export formats for external evaluation tools.

use nav::PoseSample;
use std::fmt::Write;

/// Formats poses in the TUM RGB-D trajectory format, one line per pose:
/// `timestamp tx ty tz qx qy qz qw`, with (tx, ty, tz) = (north, east, down) \[m\] from the local
/// origin and q the unit quaternion of C_b^n (body-to-NED). Tools such as `evo` read it; its APE
/// RMSE without alignment equals our PRMSE.
pub fn to_tum(poses: &[PoseSample]) -> String {
    let mut out = String::with_capacity(poses.len() * 96);
    for p in poses {
        let q = p.c_b_n.quaternion();
        let c = q.coords; // [i, j, k, w]
        let _ = writeln!(
            out,
            "{} {} {} {} {} {} {} {}",
            p.t,
            p.p_n.x(),
            p.p_n.y(),
            p.p_n.z(),
            c[0],
            c[1],
            c[2],
            c[3]
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::{Euler, Vec3};

    #[test]
    fn tum_line_has_eight_fields_and_unit_quaternion() {
        let pose = PoseSample {
            t: 1.5,
            p_n: Vec3::new(1.0, 2.0, 3.0),
            v_n: Vec3::zeros(),
            c_b_n: Euler::new(0.0, 0.0, std::f64::consts::FRAC_PI_2).to_rotation(),
            geodetic: None,
        };
        let s = to_tum(&[pose]);
        let f: Vec<f64> = s.split_whitespace().map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 8);
        assert_eq!(&f[..4], &[1.5, 1.0, 2.0, 3.0]);
        // yaw +90 deg about down (z): q = (0, 0, sin 45, cos 45)
        assert!((f[6] - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
        assert!((f[7] - std::f64::consts::FRAC_1_SQRT_2).abs() < 1e-12);
    }
}
