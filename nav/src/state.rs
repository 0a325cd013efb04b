//! Navigation states of the three mechanization levels.

use crate::earth::{EarthPoint, Geodetic, LocalFrame};
use crate::euler::Euler;
use crate::frames::{Body, Nav, Rotation, Vec3};
use crate::pose::PoseSample;

/// State of the full (ellipsoidal Earth) mechanization.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FullState {
    /// Time \[s\].
    pub t: f64,
    /// Geodetic position.
    pub pos: Geodetic,
    /// Velocity NED [m/s].
    pub v_n: Vec3<Nav>,
    /// Attitude C_b^n.
    pub c_b_n: Rotation<Body, Nav>,
    /// The Earth quantities of `pos` left by the last step (see [`EarthCache`]).
    pub(crate) earth: EarthCache,
}

/// The Earth quantities of the point a full-mechanization step ended at (latitude sine and
/// cosine, radii of curvature and the reciprocals of the rate equations, an [`EarthPoint`]),
/// carried to the next step so that it need not evaluate them again.
///
/// It is never part of a state's identity: it compares equal to any other cache. It is used
/// only while its latitude and height are bit for bit the state's (code that moves `pos`
/// makes the next step evaluate afresh), and at most [`EarthCache::MAX_AGE`] steps in a row,
/// so the round-off of the per-step updates cannot build up.
#[derive(Clone, Copy, Debug)]
pub struct EarthCache {
    // an empty cache holds a NaN latitude, which matches no state
    point: EarthPoint,
    age: u32,
}

impl Default for EarthCache {
    fn default() -> Self {
        Self {
            point: EarthPoint::at(&Geodetic::new(f64::NAN, 0.0, 0.0)),
            age: 0,
        }
    }
}

impl EarthCache {
    /// Steps after which the point is evaluated afresh. A step's update adds a nearly
    /// constant increment to large numbers (R_N near 6.4e6 m, sin lat), so its rounding is
    /// biased, about half an ulp per step in the same direction: 1024 steps reach 7e-14 of
    /// R_N and 7e-13 m/s^2 of gravity, 64 steps stay near 5e-15 of either, for one fresh
    /// evaluation (about 30 ns) per 64 steps.
    pub const MAX_AGE: u32 = 64;

    /// The cached point of `pos`, or a fresh evaluation.
    #[inline]
    pub(crate) fn take(&mut self, pos: &Geodetic) -> EarthPoint {
        let p = self.point;
        if p.latitude().value() == pos.lat && p.height() == pos.height && self.age < Self::MAX_AGE {
            self.age += 1;
            p
        } else {
            self.age = 0;
            EarthPoint::at(pos)
        }
    }

    /// Keeps `point` for the next step.
    #[inline]
    pub(crate) fn keep(&mut self, point: EarthPoint) {
        self.point = point;
    }
}

impl PartialEq for EarthCache {
    fn eq(&self, _other: &Self) -> bool {
        true
    }
}

impl FullState {
    /// A state at time `t` \[s\] with position, velocity and attitude.
    pub fn new(t: f64, pos: Geodetic, v_n: Vec3<Nav>, c_b_n: Rotation<Body, Nav>) -> Self {
        Self {
            t,
            pos,
            v_n,
            c_b_n,
            earth: EarthCache::default(),
        }
    }
    /// The state as a pose, with north/east/down taken in `frame`.
    pub fn to_pose(&self, frame: &LocalFrame) -> PoseSample {
        PoseSample {
            t: self.t,
            p_n: frame.to_ned(&self.pos),
            v_n: self.v_n,
            c_b_n: self.c_b_n,
            geodetic: Some(self.pos),
        }
    }
    /// The state of a pose; its geodetic position is used when present, else it is derived
    /// from the north/east/down offset in `frame`.
    pub fn from_pose(pose: &PoseSample, frame: &LocalFrame) -> Self {
        Self::new(
            pose.t,
            pose.geodetic
                .unwrap_or_else(|| frame.to_geodetic(&pose.p_n)),
            pose.v_n,
            pose.c_b_n,
        )
    }
}

/// State of the local-level flat-Earth mechanization: position in a fixed NED frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalState {
    /// Time \[s\].
    pub t: f64,
    /// Position NED from the origin \[m\].
    pub p_n: Vec3<Nav>,
    /// Velocity NED [m/s].
    pub v_n: Vec3<Nav>,
    /// Attitude C_b^n.
    pub c_b_n: Rotation<Body, Nav>,
}

impl LocalState {
    /// The state as a pose.
    pub fn to_pose(&self) -> PoseSample {
        PoseSample {
            t: self.t,
            p_n: self.p_n,
            v_n: self.v_n,
            c_b_n: self.c_b_n,
            geodetic: None,
        }
    }
    /// The state of a pose.
    pub fn from_pose(pose: &PoseSample) -> Self {
        Self {
            t: pose.t,
            p_n: pose.p_n,
            v_n: pose.v_n,
            c_b_n: pose.c_b_n,
        }
    }
}

/// State of the planar mechanization: heading and horizontal position and velocity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlanarState {
    /// Time \[s\].
    pub t: f64,
    /// North position \[m\].
    pub north: f64,
    /// East position \[m\].
    pub east: f64,
    /// North velocity [m/s].
    pub v_north: f64,
    /// East velocity [m/s].
    pub v_east: f64,
    /// Heading \[rad\], not wrapped (continuous).
    pub yaw: f64,
}

impl PlanarState {
    /// The state as a level pose at zero depth and zero vertical velocity.
    pub fn to_pose(&self) -> PoseSample {
        PoseSample {
            t: self.t,
            p_n: Vec3::new(self.north, self.east, 0.0),
            v_n: Vec3::new(self.v_north, self.v_east, 0.0),
            c_b_n: Euler::new(0.0, 0.0, self.yaw).to_rotation(),
            geodetic: None,
        }
    }
    /// The planar part of a pose (depth, vertical velocity, roll and pitch are dropped).
    pub fn from_pose(pose: &PoseSample) -> Self {
        Self {
            t: pose.t,
            north: pose.p_n.x(),
            east: pose.p_n.y(),
            v_north: pose.v_n.x(),
            v_east: pose.v_n.y(),
            yaw: pose.euler().yaw,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn earth_cache_evaluates_afresh_after_max_age_cached_steps() {
        // the docs of `EarthCache::MAX_AGE` and of `strapdown::full` say 64
        assert_eq!(EarthCache::MAX_AGE, 64);
        let pos = Geodetic::new(0.5725, 0.6109, 10.0);
        let mut cache = EarthCache::default();
        let mut fresh_steps = Vec::new();
        for step in 0..3 * (EarthCache::MAX_AGE + 1) {
            let point = cache.take(&pos);
            if cache.age == 0 {
                fresh_steps.push(step);
            }
            cache.keep(point);
        }
        // the first step (an empty cache), then one after every MAX_AGE cached steps
        let period = EarthCache::MAX_AGE + 1;
        assert_eq!(fresh_steps, vec![0, period, 2 * period]);
    }
}
