//! The pose sample: the common currency of truth, sparse ground truth and navigation
//! solutions, and the trajectory made of them.

use crate::earth::Geodetic;
use crate::euler::Euler;
use crate::frames::{Body, Nav, Rotation, Vec3};

/// A pose and velocity at time `t`: the common currency of truth, sparse ground truth and
/// navigation solutions. Position is north/east/down \[m\] from the dataset's local origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PoseSample {
    /// Time \[s\].
    pub t: f64,
    /// Position north, east, down from the local origin \[m\].
    pub p_n: Vec3<Nav>,
    /// Velocity north, east, down [m/s].
    pub v_n: Vec3<Nav>,
    /// Attitude C_b^n.
    pub c_b_n: Rotation<Body, Nav>,
    /// Geodetic position, when the full Earth model is in use.
    pub geodetic: Option<Geodetic>,
}

impl PoseSample {
    /// Euler angles of the attitude.
    pub fn euler(&self) -> Euler {
        Euler::from_rotation(&self.c_b_n)
    }
}

/// A time-ordered sequence of poses.
pub type Trajectory = Vec<PoseSample>;
