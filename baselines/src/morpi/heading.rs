//! MoRPI's heading: the gyro-integrated attitude (DCM from the initial attitude, body rates
//! only, no Earth rate) and the two ways of turning it into one heading per segment.

use super::hyperparams::HeadingMode;
use nav::{wrap_angle, Body, CompensatedIncrement, Euler, ImuSample, Nav, Rotation};

/// The attitude at every IMU epoch, integrated from `c0` with the exact-for-constant-rate
/// rotation-vector update of [`CompensatedIncrement::from_rates`].
pub fn integrate_attitude(imu: &[ImuSample], c0: Rotation<Body, Nav>) -> Vec<Rotation<Body, Nav>> {
    let mut out = Vec::with_capacity(imu.len());
    let mut c = c0;
    out.push(c);
    for w in imu.windows(2) {
        let inc = CompensatedIncrement::from_rates(&w[0], &w[1]);
        c = c.rotated_in_source(inc.phi.vector()).renormalized();
        out.push(c);
    }
    out
}

/// Heading (yaw) of each attitude \[rad\], wrapped to (-pi, pi].
pub fn yaw_series(attitude: &[Rotation<Body, Nav>]) -> Vec<f64> {
    attitude
        .iter()
        .map(|c| Euler::from_rotation(c).yaw)
        .collect()
}

/// Circular mean of angles \[rad\]: atan2(mean sin, mean cos).
pub fn circular_mean(angles: &[f64]) -> f64 {
    let (s, c) = angles
        .iter()
        .fold((0.0, 0.0), |(s, c), a| (s + a.sin(), c + a.cos()));
    s.atan2(c)
}

/// Forms one heading per segment from the yaw series and the segment bounds (inclusive sample
/// indices), starting from `initial_yaw`.
pub struct SegmentHeading {
    mode: HeadingMode,
    route: f64,
    accumulated: f64,
}

impl SegmentHeading {
    /// A heading former in `mode`, with the route heading starting at `initial_yaw`.
    pub fn new(mode: HeadingMode, initial_yaw: f64) -> Self {
        Self {
            mode,
            route: initial_yaw,
            accumulated: 0.0,
        }
    }

    /// The heading of the segment spanning samples `start..=end` of `yaw`.
    ///
    /// Straight-route prior: the route keeps its heading; the gyro heading change of each
    /// segment (end minus start, wrapped) accumulates, and once its magnitude exceeds the turn
    /// threshold the route turns by the accumulated change and the accumulator resets.
    pub fn next(&mut self, yaw: &[f64], start: usize, end: usize) -> f64 {
        match self.mode {
            HeadingMode::CircularMean => circular_mean(&yaw[start..=end]),
            HeadingMode::StraightRoute { turn_threshold } => {
                self.accumulated += wrap_angle(yaw[end] - yaw[start]);
                if self.accumulated.abs() > turn_threshold {
                    self.route = wrap_angle(self.route + self.accumulated);
                    self.accumulated = 0.0;
                }
                self.route
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::units::DEG;
    use nav::Vec3;
    use std::f64::consts::PI;

    #[test]
    fn circular_mean_handles_the_wrap() {
        let m = circular_mean(&[PI - 0.1, -PI + 0.1]);
        assert!((wrap_angle(m - PI)).abs() < 1e-12);
        assert!((circular_mean(&[0.1, 0.3]) - 0.2).abs() < 1e-3);
    }

    #[test]
    fn integrated_yaw_follows_a_constant_rate() {
        let imu: Vec<_> = (0..101)
            .map(|k| ImuSample {
                t: k as f64 * 0.01,
                f_b: Vec3::zeros(),
                w_b: Vec3::new(0.0, 0.0, 0.5),
            })
            .collect();
        let yaw = yaw_series(&integrate_attitude(&imu, Rotation::identity()));
        assert!((yaw[100] - 0.5).abs() < 1e-12);
    }

    #[test]
    fn straight_route_ignores_swings_and_follows_turns() {
        let mode = HeadingMode::StraightRoute {
            turn_threshold: 45.0 * DEG,
        };
        let mut h = SegmentHeading::new(mode, 0.3);
        // a swinging segment that returns to its start: route unchanged
        let yaw = [0.3, 0.6, 0.0, 0.3];
        assert_eq!(h.next(&yaw, 0, 3), 0.3);
        // a 30-degree change: below threshold, still straight
        let yaw2 = [0.3, 0.3 + 30.0 * DEG];
        assert_eq!(h.next(&yaw2, 0, 1), 0.3);
        // another 30 degrees: accumulated 60 > 45, the route turns by 60 degrees
        let yaw3 = [0.0, 30.0 * DEG];
        assert!((h.next(&yaw3, 0, 1) - (0.3 + 60.0 * DEG)).abs() < 1e-12);
    }
}
