//! Pluggable measurement models: each one linearises at the nominal state into an innovation
//! y = h(x_nominal) - z (predicted minus measured, so that K y estimates the error estimate
//! minus truth), its Jacobian H with respect to the error state, and the noise covariance R.
//!
//! | model | M | z | H (nonzero blocks) |
//! |---|---|---|---|
//! | [`NonHolonomic`] | 2 | body lateral and vertical velocity = 0 | VEL: rows 2, 3 of C_n^b; ATT: rows 2, 3 of C_n^b [v^n x] |
//! | [`BodyVelocity`] | 3 | body-frame velocity v^b (a learned or sensed velocity) | VEL: C_n^b; ATT: C_n^b [v^n x] |
//! | [`NonHolonomicAt`] | 2 | the NHC at a point the IMU sits at r from (body axes): rows 2, 3 of v^b - w x r = 0 (r = (L, 0, 0): v^b_y - L w_z = 0, v^b_z + L w_y = 0) | as [`NonHolonomic`] (w is the measured rate) |
//! | [`ForwardSpeed`] | 1 | body forward velocity v^b_x (a learned speed beside the NHC) | VEL: row 1 of C_n^b; ATT: row 1 of C_n^b [v^n x] |
//! | [`ZeroVelocity`] | 3 | v^n = 0 | VEL: I |
//! | [`PositionMeasurement`] | 3 | p^n | POS: I |
//! | [`PvaMeasurement`] | 9 | p^n, v^n, Euler angles | POS: I, VEL: I, ATT: attitude map (default [`super::h_eta`]) |
//!
//! NHC derivation: v^b = C_n^b v^n; with C_est = (I + [psi x]) C_true and v_est = v_true + dv,
//! v^b_est = v^b_true + C_n^b dv + C_n^b [v^n x] psi to first order.

use super::attitude::h_eta;
use super::state::{ErrorVector, Nominal, ATT, N, POS, VEL};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use nav::{wrap_angle, Euler, Nav, Vec3};

/// A linearised measurement of dimension `M`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Measurement<const M: usize> {
    /// Innovation y = h(x_nominal) - z.
    pub innovation: SVector<f64, M>,
    /// Jacobian of h with respect to the error state.
    pub h: SMatrix<f64, M, N>,
    /// Measurement noise covariance R.
    pub r: SMatrix<f64, M, M>,
}

impl<const M: usize> Measurement<M> {
    /// This measurement with its Jacobian projected off the error-state direction `n`:
    /// H' = H - (H n) n^T / (n^T n), so that H' n = 0 (the observability-constrained EKF's
    /// measurement Jacobian, Hesch et al. 2014, eq. 30).
    pub fn without_direction(&self, n: &ErrorVector) -> Self {
        let hn = self.h * n;
        Self {
            innovation: self.innovation,
            h: self.h - hn * (n.transpose() / n.norm_squared()),
            r: self.r,
        }
    }
}

/// A measurement model of dimension `M`.
pub trait MeasurementModel<const M: usize> {
    /// Short name for diagnostics.
    fn name(&self) -> &'static str;
    /// Linearises at the nominal state.
    fn linearize(&self, nominal: &Nominal) -> Measurement<M>;
}

/// Non-holonomic constraint: zero lateral and vertical velocity in the body frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonHolonomic {
    /// Lateral sigma [m/s].
    pub lateral_sigma: f64,
    /// Vertical sigma [m/s].
    pub vertical_sigma: f64,
}

impl MeasurementModel<2> for NonHolonomic {
    fn name(&self) -> &'static str {
        "nhc"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<2> {
        let c_n_b = nominal.c_b_n().matrix().transpose();
        let v = nominal.v_n().vector();
        let v_b = c_n_b * v;
        let att = c_n_b * v.cross_matrix();
        let mut h = SMatrix::<f64, 2, N>::zeros();
        for (row, axis) in [(0usize, 1usize), (1, 2)] {
            for j in 0..3 {
                h[(row, VEL + j)] = c_n_b[(axis, j)];
                h[(row, ATT + j)] = att[(axis, j)];
            }
        }
        Measurement {
            innovation: SVector::<f64, 2>::new(v_b.y, v_b.z),
            h,
            r: SMatrix::<f64, 2, 2>::from_diagonal(&SVector::<f64, 2>::new(
                self.lateral_sigma.powi(2),
                self.vertical_sigma.powi(2),
            )),
        }
    }
}

/// A body-frame velocity measurement with an arbitrary covariance (a DVL, or a network's
/// velocity with its learned variance). The NHC is its lateral and vertical rows with z = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyVelocity {
    /// Measured velocity in the body frame [m/s].
    pub v_b: Vector3<f64>,
    /// Covariance [m^2/s^2].
    pub r: Matrix3<f64>,
}

impl MeasurementModel<3> for BodyVelocity {
    fn name(&self) -> &'static str {
        "body-velocity"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<3> {
        let c_n_b = nominal.c_b_n().matrix().transpose();
        let v = nominal.v_n().vector();
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, VEL).copy_from(&c_n_b);
        h.fixed_view_mut::<3, 3>(0, ATT)
            .copy_from(&(c_n_b * v.cross_matrix()));
        Measurement {
            innovation: c_n_b * v - self.v_b,
            h,
            r: self.r,
        }
    }
}

/// The non-holonomic constraint at a point the IMU sits at r from (the body reference point
/// of a robot whose IMU is mounted off it, the rear axle of a car whose IMU sits ahead of it):
/// that point moves with v^b - w x r, whose lateral and vertical components are zero. The
/// rate w is the measured one (its error enters through the gyro bias, second order here).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NonHolonomicAt {
    /// The NHC's sigmas.
    pub nhc: NonHolonomic,
    /// r \[m\]: the IMU's position relative to the constrained point, body (IMU) axes.
    pub imu_from_point_m: [f64; 3],
    /// The body rate at the epoch [rad/s].
    pub w_b: [f64; 3],
}

impl MeasurementModel<2> for NonHolonomicAt {
    fn name(&self) -> &'static str {
        "nhc-at"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<2> {
        let mut m = self.nhc.linearize(nominal);
        let w_x_r = Vector3::from(self.w_b).cross(&Vector3::from(self.imu_from_point_m));
        m.innovation[0] -= w_x_r.y;
        m.innovation[1] -= w_x_r.z;
        m
    }
}

/// The body-frame forward velocity v^b_x alone: a speed measurement (a learned speed) for a
/// filter whose NHC already holds the lateral and vertical components. Row 1 of
/// [`BodyVelocity`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardSpeed {
    /// Measured forward velocity [m/s].
    pub v_x: f64,
    /// Its variance [m^2/s^2].
    pub variance: f64,
}

impl MeasurementModel<1> for ForwardSpeed {
    fn name(&self) -> &'static str {
        "forward-speed"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<1> {
        let c_n_b = nominal.c_b_n().matrix().transpose();
        let v = nominal.v_n().vector();
        let att = c_n_b * v.cross_matrix();
        let mut h = SMatrix::<f64, 1, N>::zeros();
        h.fixed_view_mut::<1, 3>(0, VEL).copy_from(&c_n_b.row(0));
        h.fixed_view_mut::<1, 3>(0, ATT).copy_from(&att.row(0));
        Measurement {
            innovation: SVector::<f64, 1>::new(c_n_b.row(0).dot(&v.transpose()) - self.v_x),
            h,
            r: SMatrix::<f64, 1, 1>::new(self.variance),
        }
    }
}

/// Zero-velocity update: the navigation-frame velocity is zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZeroVelocity {
    /// Sigma per axis [m/s].
    pub sigma: f64,
}

impl MeasurementModel<3> for ZeroVelocity {
    fn name(&self) -> &'static str {
        "zupt"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<3> {
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, VEL)
            .copy_from(&Matrix3::identity());
        Measurement {
            innovation: nominal.v_n().vector(),
            h,
            r: Matrix3::identity() * self.sigma.powi(2),
        }
    }
}

/// A position fix in the local NED frame with an arbitrary covariance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionMeasurement {
    /// Measured position NED \[m\].
    pub p_n: Vec3<Nav>,
    /// Covariance [m^2].
    pub r: Matrix3<f64>,
}

impl MeasurementModel<3> for PositionMeasurement {
    fn name(&self) -> &'static str {
        "position"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<3> {
        let mut h = SMatrix::<f64, 3, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, POS)
            .copy_from(&Matrix3::identity());
        Measurement {
            innovation: (nominal.pose().p_n - self.p_n).vector(),
            h,
            r: self.r,
        }
    }
}

/// A position, velocity and Euler-attitude measurement (the PiDR-EKF's z), with an arbitrary
/// 9x9 covariance and a slot for the attitude mapping matrix.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PvaMeasurement {
    /// Measured position NED \[m\].
    pub p_n: Vec3<Nav>,
    /// Measured velocity NED [m/s].
    pub v_n: Vec3<Nav>,
    /// Measured roll, pitch, yaw \[rad\].
    pub euler: Euler,
    /// Covariance of (p, v, eta) \[SI\].
    pub r: SMatrix<f64, 9, 9>,
    /// Map from the attitude error psi to Euler-angle errors; `None` uses
    /// [`super::h_eta`] at the nominal attitude.
    pub attitude_map: Option<Matrix3<f64>>,
}

impl MeasurementModel<9> for PvaMeasurement {
    fn name(&self) -> &'static str {
        "pva"
    }

    fn linearize(&self, nominal: &Nominal) -> Measurement<9> {
        let pose = nominal.pose();
        let eta = pose.euler();
        let map = self.attitude_map.unwrap_or_else(|| h_eta(&eta));
        let mut h = SMatrix::<f64, 9, N>::zeros();
        h.fixed_view_mut::<3, 3>(0, POS)
            .copy_from(&Matrix3::identity());
        h.fixed_view_mut::<3, 3>(3, VEL)
            .copy_from(&Matrix3::identity());
        h.fixed_view_mut::<3, 3>(6, ATT).copy_from(&map);
        let dp = (pose.p_n - self.p_n).vector();
        let dv = (pose.v_n - self.v_n).vector();
        let mut y = SVector::<f64, 9>::zeros();
        y.fixed_rows_mut::<3>(0).copy_from(&dp);
        y.fixed_rows_mut::<3>(3).copy_from(&dv);
        y[6] = wrap_angle(eta.roll - self.euler.roll);
        y[7] = wrap_angle(eta.pitch - self.euler.pitch);
        y[8] = wrap_angle(eta.yaw - self.euler.yaw);
        Measurement {
            innovation: y,
            h,
            r: self.r,
        }
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::ekf::state::ErrorVector;
    use crate::ins::MechanizationKind;
    use nav::{Geodetic, PoseSample};

    /// Forward differences of h with a 1e-6 step: second-order terms of size |v| |psi|^2 stay
    /// below 1e-6 relative.
    const JACOBIAN_TOL: f64 = 1e-5;

    /// A moving, tilted and turned nominal state for the measurement tests.
    pub(crate) fn nominal() -> Nominal {
        let pose = PoseSample {
            t: 0.0,
            p_n: Vec3::new(3.0, 4.0, 0.0),
            v_n: Vec3::new(1.2, -0.7, 0.1),
            c_b_n: Euler::new(0.05, -0.03, 0.8).to_rotation(),
            geodetic: None,
        };
        Nominal::new(MechanizationKind::Flat, &pose, 0.0, Geodetic::haifa())
    }

    /// Checks H against finite differences: perturbing the nominal by +dx (estimate minus truth
    /// grows by dx) must change the innovation by H dx.
    fn check_jacobian<const M: usize>(model: &impl MeasurementModel<M>) {
        let base = nominal();
        let m0 = model.linearize(&base);
        let step = 1e-6;
        for j in 0..N {
            let mut dx = ErrorVector::zeros();
            dx[j] = step;
            let mut moved = base;
            moved.correct(&(-dx));
            let m1 = model.linearize(&moved);
            let numeric = (m1.innovation - m0.innovation) / step;
            let analytic = m0.h.column(j);
            let err = (numeric - analytic).norm();
            assert!(err < JACOBIAN_TOL, "{} column {j}: {err}", model.name());
        }
    }

    #[test]
    fn nhc_jacobian_matches_finite_differences() {
        check_jacobian(&NonHolonomic {
            lateral_sigma: 0.1,
            vertical_sigma: 0.1,
        });
    }

    #[test]
    fn body_velocity_jacobian_matches_finite_differences_and_contains_the_nhc() {
        let m = BodyVelocity {
            v_b: Vector3::new(1.0, 0.1, -0.05),
            r: Matrix3::identity(),
        };
        check_jacobian(&m);
        let nhc = NonHolonomic {
            lateral_sigma: 1.0,
            vertical_sigma: 1.0,
        }
        .linearize(&nominal());
        let zero = BodyVelocity {
            v_b: Vector3::zeros(),
            r: Matrix3::identity(),
        }
        .linearize(&nominal());
        for (row, axis) in [(0, 1), (1, 2)] {
            assert_eq!(nhc.innovation[row], zero.innovation[axis]);
            assert_eq!(nhc.h.row(row), zero.h.row(axis));
        }
    }

    #[test]
    fn forward_speed_jacobian_matches_finite_differences_and_is_the_first_body_row() {
        let m = ForwardSpeed {
            v_x: 0.9,
            variance: 0.04,
        };
        check_jacobian(&m);
        let full = BodyVelocity {
            v_b: Vector3::new(0.9, 0.0, 0.0),
            r: Matrix3::identity(),
        }
        .linearize(&nominal());
        let one = m.linearize(&nominal());
        assert!((one.innovation[0] - full.innovation[0]).abs() < 1e-15);
        assert_eq!(one.h.row(0), full.h.row(0));
        assert_eq!(one.r[(0, 0)], 0.04);
    }

    #[test]
    fn the_nhc_at_a_lever_arm_shifts_the_innovation_by_the_rotation_velocity() {
        let nhc = NonHolonomic {
            lateral_sigma: 0.1,
            vertical_sigma: 0.1,
        };
        let at = NonHolonomicAt {
            nhc,
            imu_from_point_m: [0.3, 0.0, 0.0],
            w_b: [0.0, 0.2, 0.5],
        };
        check_jacobian(&at);
        let (a, b) = (at.linearize(&nominal()), nhc.linearize(&nominal()));
        assert!((a.innovation[0] - (b.innovation[0] - 0.15)).abs() < 1e-15);
        assert!((a.innovation[1] - (b.innovation[1] + 0.06)).abs() < 1e-15);
        // a body turning at w_z with its rear axle still: the IMU L ahead moves sideways at
        // L w_z, which the constraint at the axle accepts (zero innovation)
        assert_eq!(a.h, b.h);
        // an IMU to the side and above: rolling at w_x moves it sideways by -w_x r_z and
        // vertically by w_x r_y
        let side = NonHolonomicAt {
            nhc,
            imu_from_point_m: [0.0, 0.12, -0.10],
            w_b: [0.4, 0.0, 0.0],
        };
        let a = side.linearize(&nominal());
        assert!((a.innovation[0] - (b.innovation[0] - 0.04)).abs() < 1e-15);
        assert!((a.innovation[1] - (b.innovation[1] - 0.048)).abs() < 1e-15);
    }

    #[test]
    fn pva_jacobian_matches_finite_differences() {
        let m = PvaMeasurement {
            p_n: Vec3::zeros(),
            v_n: Vec3::zeros(),
            euler: Euler::default(),
            r: SMatrix::<f64, 9, 9>::identity(),
            attitude_map: None,
        };
        check_jacobian(&m);
    }

    #[test]
    fn zupt_and_position_jacobians_match_finite_differences() {
        check_jacobian(&ZeroVelocity { sigma: 0.01 });
        check_jacobian(&PositionMeasurement {
            p_n: Vec3::zeros(),
            r: Matrix3::identity(),
        });
    }
}
