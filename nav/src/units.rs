//! Named unit conversions. Non-SI units appear only at the edges (config files, reports) and are
//! converted once, through these constants.

/// Standard gravity used by datasheets for "g" and "mg" [m/s^2].
pub const STANDARD_GRAVITY: f64 = 9.806_65;
/// One degree in radians.
pub const DEG: f64 = std::f64::consts::PI / 180.0;
/// One hour in seconds.
pub const HOUR: f64 = 3600.0;
/// One milli-g in m/s^2.
pub const MILLI_G: f64 = 1.0e-3 * STANDARD_GRAVITY;
/// One micro-g in m/s^2.
pub const MICRO_G: f64 = 1.0e-6 * STANDARD_GRAVITY;
/// One degree per hour in rad/s.
pub const DEG_PER_H: f64 = DEG / HOUR;
/// One degree per second in rad/s.
pub const DEG_PER_S: f64 = DEG;
/// One deg/s/sqrt(Hz) (gyro noise density) in rad/s/sqrt(Hz) = rad/sqrt(s).
pub const DEG_PER_S_PER_SQRT_HZ: f64 = DEG;
/// One deg/sqrt(h) (angle random walk) in rad/sqrt(s).
pub const DEG_PER_SQRT_H: f64 = DEG / 60.0;
/// One micro-g/sqrt(Hz) (accelerometer noise density) in m/s^2/sqrt(Hz) = m/s/sqrt(s).
pub const MICRO_G_PER_SQRT_HZ: f64 = MICRO_G;
/// One m/s/sqrt(h) (velocity random walk) in m/s/sqrt(s).
pub const MPS_PER_SQRT_H: f64 = 1.0 / 60.0;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xsens_dot_noise_densities_convert_to_reference_values() {
        // docs/physics.md section 2: 120 micro-g/sqrt(Hz) = 1.18e-3 m/s^2/sqrt(Hz), VRW about
        // 0.071 m/s/sqrt(h); 0.007 deg/s/sqrt(Hz) = 1.22e-4 rad/s/sqrt(Hz), ARW about 0.42 deg/sqrt(h).
        let accel = 120.0 * MICRO_G_PER_SQRT_HZ;
        assert!((accel - 1.1768e-3).abs() < 1e-6);
        assert!((accel / MPS_PER_SQRT_H - 0.0706).abs() < 1e-3);
        let gyro = 0.007 * DEG_PER_S_PER_SQRT_HZ;
        assert!((gyro - 1.2217e-4).abs() < 1e-7);
        assert!((gyro / DEG_PER_SQRT_H - 0.42).abs() < 1e-9);
    }

    #[test]
    fn bias_units_convert_to_reference_values() {
        assert!((0.03 * MILLI_G - 2.942e-4).abs() < 1e-7);
        assert!((10.0 * DEG_PER_H - 4.848e-5).abs() < 1e-8);
    }
}
