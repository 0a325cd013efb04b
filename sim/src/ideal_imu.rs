//! The ideal (error-free) IMU: the exact truth-to-IMU sensor model (specific force and angular
//! rate of the body reference point, the lever-arm transfer to a mounted IMU, the mounting
//! rotation) and [`IdealImu`], the signals it gives. [`crate::truth`] evaluates the model along
//! the truth; this module depends on the motion and the Earth model only.
//!
//! Notation (Groves): `f_ib_b` specific force, `omega_ib_b` inertial angular rate, both resolved
//! in the body frame; `c_b_n` = C_b^n; `omega_nb_b` the body rate relative to NED.
//!
//! | model | f_ib^b | omega_ib^b |
//! |---|---|---|
//! | flat | C_n^b (a^n - g^n) | omega_nb^b |
//! | full | C_n^b (a^n + (2 omega_ie^n + omega_en^n) x v^n - g^n(lat, h)) | omega_nb^b + C_n^b (omega_ie^n + omega_en^n) |
//!
//! with `a^n = dv^n/dt`. An IMU at lever arm `r` (body frame) senses, in body axes,
//! `f_ib^b + K r` with `K = [alpha x] + [omega_ib x]^2 - C_n^b M^n C_b^n`: the angular-
//! acceleration term, the centripetal term and (full model only) the difference of normal
//! gravity and centrifugal acceleration between the two points, `M^n` from
//! [`crate::earth_model`]. It is then resolved in the IMU's axes by the mounting rotation
//! C_b^imu. The IMU rate is the body's `omega_ib` resolved in IMU axes.

use crate::earth_model::EarthTerms;
use crate::motion::BodyMotion;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use nav::{Body, Imu, ImuIncrement, ImuSample, Rotation, Vec3};

/// Where and how an IMU is mounted on the body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mounting {
    /// Lever arm from the body reference point to the IMU, body axes \[m\].
    pub lever_arm_b: Vec3<Body>,
    /// Rotation from IMU axes to body axes, C_imu^b.
    pub c_imu_b: Rotation<Imu, Body>,
}

impl Default for Mounting {
    fn default() -> Self {
        Self::at_reference()
    }
}

impl Mounting {
    /// An IMU at the reference point with its axes along the body axes.
    pub fn at_reference() -> Self {
        Self {
            lever_arm_b: Vec3::zeros(),
            c_imu_b: Rotation::identity(),
        }
    }
    /// From a lever arm \[m\] and mounting Euler angles (roll, pitch, yaw of the IMU axes relative
    /// to the body axes, ZYX convention) \[rad\].
    pub fn new(lever_arm_b: Vec3<Body>, roll: f64, pitch: f64, yaw: f64) -> Self {
        Self {
            lever_arm_b,
            c_imu_b: Rotation::from_quaternion(UnitQuaternion::from_euler_angles(roll, pitch, yaw)),
        }
    }
    /// The lever arm and C_b^imu as raw matrices for the inner loops (`None` for an identity
    /// rotation, which is skipped).
    pub(crate) fn raw(&self) -> RawMounting {
        let identity = self.c_imu_b.quaternion() == UnitQuaternion::identity();
        RawMounting {
            lever: self.lever_arm_b.vector(),
            c_b_imu: (!identity).then(|| self.c_imu_b.matrix().transpose()),
        }
    }
}

/// The ideal (error-free) output of one IMU: rate samples at every epoch t_0..t_N and
/// increments over every interval (t_{k-1}, t_k], both in the IMU's own axes (tagged `Body`:
/// for a navigator the IMU case is the body).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct IdealImu {
    /// Sampled specific force and angular rate (N + 1 samples).
    pub rates: Vec<ImuSample>,
    /// Integrated specific force and angular rate (N increments).
    pub increments: Vec<ImuIncrement>,
}

/// A mounting prepared for the inner loops.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RawMounting {
    lever: Vector3<f64>,
    c_b_imu: Option<Matrix3<f64>>,
}

/// Specific force and angular rate of the reference point and the lever-arm matrix K.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SensorNode {
    pub f_b: Vector3<f64>,
    pub w_b: Vector3<f64>,
    pub k: Matrix3<f64>,
}

impl SensorNode {
    pub fn zeros() -> Self {
        Self {
            f_b: Vector3::zeros(),
            w_b: Vector3::zeros(),
            k: Matrix3::zeros(),
        }
    }
    /// `self += weight * other`.
    #[inline]
    pub fn add_scaled(&mut self, other: &Self, weight: f64) {
        self.f_b += other.f_b * weight;
        self.w_b += other.w_b * weight;
        self.k += other.k * weight;
    }
}

/// The Earth environment of one sensor node.
#[derive(Clone, Copy, Debug)]
pub(crate) enum Env<'a> {
    /// Flat model with this gravity magnitude [m/s^2].
    Flat(f64),
    /// Full model with these Earth terms.
    Full(&'a EarthTerms),
}

/// The reference-point sensor node of one body-motion instant; `lever` switches the
/// computation of K on.
#[inline]
pub(crate) fn sensor_node(bm: &BodyMotion, env: Env<'_>, lever: bool) -> SensorNode {
    let c_n_b = bm.c_b_n.transpose();
    match env {
        Env::Full(e) => {
            let omega_en = e.transport_rate(&bm.v_n);
            let omega_in = e.omega_ie_n + omega_en;
            let f_n = bm.a_n + (e.omega_ie_n * 2.0 + omega_en).cross(&bm.v_n)
                - Vector3::new(0.0, 0.0, e.gamma);
            let omega_in_b = c_n_b * omega_in;
            let w_b = bm.omega_nb_b + omega_in_b;
            let k = if lever {
                let alpha = bm.omega_dot_nb_b - bm.omega_nb_b.cross(&omega_in_b)
                    + c_n_b * e.omega_in_dot(&bm.v_n, &bm.a_n);
                let wx = w_b.cross_matrix();
                alpha.cross_matrix() + wx * wx - c_n_b * e.gravity_gradient() * bm.c_b_n
            } else {
                Matrix3::zeros()
            };
            SensorNode {
                f_b: c_n_b * f_n,
                w_b,
                k,
            }
        }
        Env::Flat(g) => {
            let f_n = bm.a_n - Vector3::new(0.0, 0.0, g);
            let w_b = bm.omega_nb_b;
            let k = if lever {
                let wx = w_b.cross_matrix();
                bm.omega_dot_nb_b.cross_matrix() + wx * wx
            } else {
                Matrix3::zeros()
            };
            SensorNode {
                f_b: c_n_b * f_n,
                w_b,
                k,
            }
        }
    }
}

/// Maps a reference-point node (or its integral over an interval) to an IMU: returns the
/// specific force and angular rate (or their integrals) in IMU axes.
#[inline]
pub(crate) fn to_imu(node: &SensorNode, mount: &RawMounting) -> (Vector3<f64>, Vector3<f64>) {
    let f = node.f_b + node.k * mount.lever;
    match &mount.c_b_imu {
        None => (f, node.w_b),
        Some(c) => (c * f, c * node.w_b),
    }
}
