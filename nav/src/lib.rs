//! Shared vocabulary of pidr-bench: frames, rotations, the WGS-84 Earth model, IMU sample types,
//! the strapdown equations at three fidelity levels and the trait every navigator implements.
//!
//! This crate has no I/O, no random numbers and no neural networks; every other crate of the
//! workspace depends on it and it depends on none of ours.
//!
//! # Frames primer
//!
//! | frame | marker | axes |
//! |---|---|---|
//! | body | [`Body`] | x forward, y right, z down (FRD), fixed to the vehicle reference point |
//! | IMU case | [`Imu`] | the sensor's own axes; related to the body by a mounting rotation |
//! | navigation | [`Nav`] | local-level north, east, down (NED) |
//! | Earth-centred Earth-fixed | [`Ecef`] | x through (0 N, 0 E), z through the north pole |
//!
//! Every physical 3-vector at a public API carries its frame as a type parameter
//! ([`Vec3<F>`]), and attitude is a [`Rotation<From, To>`]. Only `Rotation<A, B> * Vec3<A>`
//! compiles; applying a body-to-navigation rotation to a navigation vector is a type error:
//!
//! ```compile_fail
//! use nav::{Body, Nav, Rotation, Vec3};
//! let c_b_n: Rotation<Body, Nav> = Rotation::identity();
//! let v_n: Vec3<Nav> = Vec3::new(1.0, 0.0, 0.0);
//! let _wrong = c_b_n * v_n; // a Nav vector cannot be rotated "from body"
//! ```
//!
//! Units are SI everywhere (m, m/s, m/s^2, rad, rad/s, s); see [`units`] for the named
//! conversion constants used at the edges (config files and reports).
//!
//! # Notation (Groves)
//!
//! `c_b_n` is the DCM/rotation from body to navigation frame (C_b^n), `f_ib_b` the specific
//! force of the body w.r.t. inertial space resolved in the body frame, `omega_ib_b` the
//! angular rate sensed by the gyros, `omega_ie_n` the Earth rate and `omega_en_n` the transport
//! rate resolved in the navigation frame.

pub mod earth;
pub mod error;
pub mod euler;
pub mod frames;
pub mod imu;
pub mod navigator;
pub mod plausibility;
pub mod pose;
pub mod rates;
pub mod so3;
pub mod state;
pub mod strapdown;
pub mod units;
pub mod validate;

pub use earth::{Geodetic, LocalFrame};
pub use error::{Error, Result};
pub use euler::{wrap_angle, Euler};
pub use frames::{Body, Ecef, Frame, Imu, Nav, Rotation, Vec3};
pub use imu::{
    increments_from_rates, so3_left_jacobian, CompensatedIncrement, ImuIncrement, ImuSample,
};
pub use navigator::Navigator;
pub use pose::{PoseSample, Trajectory};
pub use rates::{increments_third_order, RateIntegrator};
