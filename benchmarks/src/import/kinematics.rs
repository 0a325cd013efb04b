//! Small kinematic helpers the clock alignment and the GT derivation share: an angle wrapped
//! to (-pi, pi], the yaw rate about the vertical from the body rates, velocities by differencing.

use nav::{ImuSample, Vec3};

/// An angle wrapped to (-pi, pi].
pub fn wrap(a: f64) -> f64 {
    let two_pi = 2.0 * std::f64::consts::PI;
    let w = (a + std::f64::consts::PI).rem_euclid(two_pi) - std::f64::consts::PI;
    if w <= -std::f64::consts::PI {
        w + two_pi
    } else {
        w
    }
}

/// The yaw rate about the vertical of every IMU sample: roll, pitch and gyro bias given.
pub fn vertical_rate(imu: &[ImuSample], roll: f64, pitch: f64, bias: [f64; 3]) -> Vec<f64> {
    imu.iter()
        .map(|s| {
            let w = s.w_b.to_array();
            ((w[1] - bias[1]) * roll.sin() + (w[2] - bias[2]) * roll.cos()) / pitch.cos()
        })
        .collect()
}

/// Velocities by differencing.
pub fn velocities(p: &[Vec3<nav::Nav>], t: &[f64]) -> Vec<Vec3<nav::Nav>> {
    let n = p.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            if a == b {
                Vec3::new(0.0, 0.0, 0.0)
            } else {
                (p[b] - p[a]) * (1.0 / (t[b] - t[a]))
            }
        })
        .collect()
}
