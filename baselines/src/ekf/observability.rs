//! The observability constraint on the heading: the one unobservable direction of an EKF whose
//! updates are body-frame velocities or the NHC, and the transition that keeps it unobserved
//! (the module doc of [`super`], "The observability constraint").
//!
//! # Legend
//!
//! | symbol | meaning |
//! |---|---|
//! | n(v) | the yaw direction of the error state at velocity v: psi = e_D, velocity error = e_D x v |
//! | v_ref | the velocity at the last linearisation (the last prediction's end, before updates) [m/s] |
//! | v_end | the velocity at the end of the step [m/s] |
//! | A | Phi - I of the step, as blocks ([`BlockMatrix`]) |

use super::blocks::BlockMatrix;
use super::state::{ErrorVector, ATT, VEL};
use nalgebra::Vector3;

/// The yaw direction of the error state at velocity `v` [m/s]: a rotation of the whole
/// solution by a small angle about the navigation frame's vertical e_D moves psi by e_D and
/// the velocity by e_D x v (and the position by e_D x p, a translation away from any other
/// point, which is unobservable too and is left out). Nothing the IMU and a body-frame
/// velocity or NHC measure changes along it.
pub(crate) fn yaw_direction(v: &Vector3<f64>) -> ErrorVector {
    let mut n = ErrorVector::zeros();
    n[VEL] = -v[1];
    n[VEL + 1] = v[0];
    n[ATT + 2] = 1.0;
    n
}

/// Makes the step's transition carry the yaw direction at the last linearisation (velocity
/// `v_ref`) onto the yaw direction at the step's end (`v_end`): the observability-constrained
/// EKF's transition (Hesch et al. 2014, eq. 25, for the one unobservable direction that is
/// not a translation). The velocity rows' yaw column becomes what maps e_D x v_ref to
/// e_D x v_end through (I + A_vv), and the attitude rows' yaw column what keeps e_D fixed.
/// Position rows are left: the difference is a translation. With no update between two steps
/// v_ref is the step's start and the change is the discretisation's residue only.
pub(crate) fn constrain_yaw(a: &mut BlockMatrix, v_ref: &Vector3<f64>, v_end: &Vector3<f64>) {
    let n0 = yaw_direction(v_ref).fixed_rows::<3>(VEL).into_owned();
    let n1 = yaw_direction(v_end).fixed_rows::<3>(VEL).into_owned();
    let carried = a.block(VEL, VEL).map_or(n0, |a_vv| n0 + a_vv * n0);
    a.set_block_column(VEL, ATT, 2, &(n1 - carried));
    if a.block(ATT, ATT).is_some() {
        a.set_block_column(ATT, ATT, 2, &Vector3::zeros());
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ekf::measurement::{Measurement, MeasurementModel, ZeroVelocity};
    use crate::ekf::propagation::{system_blocks, transition_blocks};
    use crate::ekf::state::{ErrorMatrix, Nominal, N};
    use nalgebra::Matrix3;
    use nav::{Euler, Geodetic, PoseSample, Vec3};

    fn moving_nominal(kind: crate::ins::MechanizationKind) -> Nominal {
        let pose = PoseSample {
            t: 0.0,
            p_n: Vec3::new(3.0, -2.0, 0.5),
            v_n: Vec3::new(0.8, -0.5, 0.1),
            c_b_n: Euler::new(0.1, -0.05, 1.2).to_rotation(),
            geodetic: None,
        };
        Nominal::new(kind, &pose, 0.0, Geodetic::haifa())
    }

    #[test]
    fn yaw_direction_is_unobservable_to_body_frame_velocities_only() {
        use crate::ekf::measurement::{BodyVelocity, ForwardSpeed, NonHolonomic, NonHolonomicAt};
        let n = moving_nominal(crate::ins::MechanizationKind::Flat);
        let dir = yaw_direction(&n.v_n().vector());
        let nhc = NonHolonomic {
            lateral_sigma: 0.01,
            vertical_sigma: 0.01,
        };
        let at = NonHolonomicAt {
            nhc,
            imu_from_point_m: [0.1, -0.02, 0.05],
            w_b: [0.01, -0.02, 0.4],
        };
        let body = BodyVelocity {
            v_b: Vector3::new(0.9, 0.05, 0.0),
            r: Matrix3::identity() * 1e-4,
        };
        let speed = ForwardSpeed {
            v_x: 0.9,
            variance: 1e-4,
        };
        fn blind<const M: usize>(m: &Measurement<M>, dir: &ErrorVector) {
            let (hn, norm) = ((m.h * dir).norm(), m.h.norm());
            assert!(hn < 1e-12 * norm, "|H n| = {hn} against |H| = {norm}");
        }
        blind(&nhc.linearize(&n), &dir);
        blind(&at.linearize(&n), &dir);
        blind(&body.linearize(&n), &dir);
        blind(&speed.linearize(&n), &dir);
        // a velocity in the navigation frame (here a zero-velocity update) does see it
        let m = ZeroVelocity { sigma: 0.01 }.linearize(&n);
        assert!((m.h * dir).norm() > 0.5);
    }

    #[test]
    fn the_constrained_transition_carries_the_yaw_direction_onto_the_step_end() {
        use crate::ins::MechanizationKind;
        for kind in [MechanizationKind::Flat, MechanizationKind::Full] {
            let n = moving_nominal(kind);
            let f_n = Vector3::new(0.3, -0.2, -9.8);
            let mut a = transition_blocks(&system_blocks(&n, &f_n), 0.01, 2);
            // an update moved the velocity by (0.05, 0.02, 0) before this step
            let v_ref = n.v_n().vector() - Vector3::new(0.05, 0.02, 0.0);
            let v_end = n.v_n().vector() + (f_n + Vector3::new(0.0, 0.0, 9.8)) * 0.01;
            let plain = ErrorMatrix::identity() + a.to_dense();
            constrain_yaw(&mut a, &v_ref, &v_end);
            let phi = ErrorMatrix::identity() + a.to_dense();
            let carried = phi * yaw_direction(&v_ref);
            let want = yaw_direction(&v_end);
            for i in VEL..ATT + 3 {
                assert!((carried[i] - want[i]).abs() < 1e-12, "{kind:?} row {i}");
            }
            // only the yaw columns of the velocity and attitude rows changed
            let diff = phi - plain;
            for ((i, j), d) in diff.iter().enumerate().map(|(k, d)| ((k % N, k / N), d)) {
                if *d != 0.0 {
                    assert!(
                        j == ATT + 2 && (VEL..ATT + 3).contains(&i),
                        "{kind:?} ({i}, {j})"
                    );
                }
            }
        }
    }
}
