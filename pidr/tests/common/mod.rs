//! Small analytic test data: a vehicle on a circle with oscillating depth, roll and pitch, whose
//! truth (p, v, a, eta, eta') and exact IMU (f, w) are closed-form, plus simple IMU errors
//! (constant bias, white noise, a small fixed misalignment), all seeded.
//!
//! Kinematics: p = (R sin(Wt), R (1 - cos(Wt)), A_z sin(w_z t)), yaw = Wt + yaw0,
//! roll = A_r sin(w_r t), pitch = A_p sin(w_p t); f = C^T (a - g e_down), w = E(eta) eta'.
#![allow(dead_code)]

use nav::{Body, Euler, ImuSample, PoseSample, Rotation, Vec3};
use pidr::TrajectoryData;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// The analytic motion.
#[derive(Clone, Copy, Debug)]
pub struct Motion {
    pub radius: f64,
    pub omega: f64,
    pub z_amp: f64,
    pub z_freq: f64,
    pub roll_amp: f64,
    pub roll_freq: f64,
    pub pitch_amp: f64,
    pub pitch_freq: f64,
    pub yaw0: f64,
    pub gravity: f64,
}

/// Truth at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Truth {
    pub p: [f64; 3],
    pub v: [f64; 3],
    pub a: [f64; 3],
    pub eta: [f64; 3],
    pub eta_dot: [f64; 3],
    pub f_b: [f64; 3],
    pub w_b: [f64; 3],
}

impl Motion {
    /// A 20 m circle in 60 s with gentle depth, roll and pitch oscillations.
    pub fn circle() -> Self {
        Self {
            radius: 20.0,
            omega: 2.0 * std::f64::consts::PI / 60.0,
            z_amp: 0.5,
            z_freq: 0.2,
            roll_amp: 0.05,
            roll_freq: 0.5,
            pitch_amp: 0.04,
            pitch_freq: 0.3,
            yaw0: 0.0,
            gravity: pidr::config::default_gravity(),
        }
    }

    pub fn truth(&self, t: f64) -> Truth {
        let (r, w) = (self.radius, self.omega);
        let (s, c) = (w * t).sin_cos();
        let (sz, cz) = (self.z_freq * t).sin_cos();
        let p = [r * s, r * (1.0 - c), self.z_amp * sz];
        let v = [r * w * c, r * w * s, self.z_amp * self.z_freq * cz];
        let a = [
            -r * w * w * s,
            r * w * w * c,
            -self.z_amp * self.z_freq * self.z_freq * sz,
        ];
        let phi = self.roll_amp * (self.roll_freq * t).sin();
        let theta = self.pitch_amp * (self.pitch_freq * t).sin();
        let psi = w * t + self.yaw0;
        let phi_d = self.roll_amp * self.roll_freq * (self.roll_freq * t).cos();
        let theta_d = self.pitch_amp * self.pitch_freq * (self.pitch_freq * t).cos();
        let psi_d = w;
        let c_b_n = Euler::new(phi, theta, psi).to_rotation();
        let spec = Vec3::<nav::Nav>::new(a[0], a[1], a[2] - self.gravity);
        let f_b = c_b_n.inverse() * spec;
        let (sf, cf) = phi.sin_cos();
        let (st, ct) = theta.sin_cos();
        let w_b = [
            phi_d - st * psi_d,
            cf * theta_d + sf * ct * psi_d,
            -sf * theta_d + cf * ct * psi_d,
        ];
        Truth {
            p,
            v,
            a,
            eta: [phi, theta, psi],
            eta_dot: [phi_d, theta_d, psi_d],
            f_b: f_b.to_array(),
            w_b,
        }
    }

    pub fn pose(&self, t: f64) -> PoseSample {
        let tr = self.truth(t);
        PoseSample {
            t,
            p_n: Vec3::new(tr.p[0], tr.p[1], tr.p[2]),
            v_n: Vec3::new(tr.v[0], tr.v[1], tr.v[2]),
            c_b_n: Euler::new(tr.eta[0], tr.eta[1], tr.eta[2]).to_rotation(),
            geodetic: None,
        }
    }
}

/// IMU errors of one sensor.
#[derive(Clone, Copy, Debug)]
pub struct ImuErrors {
    pub accel_bias: [f64; 3],
    pub gyro_bias: [f64; 3],
    pub accel_noise: f64,
    pub gyro_noise: f64,
    /// Small rotation of the sensor axes about x, y, z \[rad\].
    pub misalignment: [f64; 3],
    pub seed: u64,
}

impl ImuErrors {
    pub fn none() -> Self {
        Self {
            accel_bias: [0.0; 3],
            gyro_bias: [0.0; 3],
            accel_noise: 0.0,
            gyro_noise: 0.0,
            misalignment: [0.0; 3],
            seed: 0,
        }
    }

    /// A consumer-grade MEMS sensor after a rough calibration: about 2 mg and 0.02 deg/s of
    /// residual bias, noise of a DOT-class sensor at 50 Hz, 0.3 deg of misalignment.
    pub fn mems(seed: u64, sign: f64) -> Self {
        let deg = std::f64::consts::PI / 180.0;
        Self {
            accel_bias: [0.02 * sign, -0.015 * sign, 0.01],
            gyro_bias: [0.02 * deg * sign, -0.015 * deg, 0.02 * deg * sign],
            accel_noise: 0.012,
            gyro_noise: 1e-3,
            misalignment: [0.3 * deg * sign, -0.2 * deg, 0.3 * deg],
            seed,
        }
    }
}

/// IMU stream and sparse GT of `motion` over `duration` s at `rate_hz`, GT every `gt_every`
/// samples.
pub fn trajectory(
    name: &str,
    motion: &Motion,
    duration: f64,
    rate_hz: f64,
    gt_every: usize,
    errors: &ImuErrors,
) -> TrajectoryData {
    let n = (duration * rate_hz).round() as usize + 1;
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(errors.seed);
    let mis: Rotation<Body, Body> =
        Rotation::from_rotation_vector(nalgebra::Vector3::from(errors.misalignment));
    let mut imu = Vec::with_capacity(n);
    let mut gt = Vec::new();
    for i in 0..n {
        let t = i as f64 / rate_hz;
        let tr = motion.truth(t);
        let f = mis * Vec3::<Body>::new(tr.f_b[0], tr.f_b[1], tr.f_b[2]);
        let w = mis * Vec3::<Body>::new(tr.w_b[0], tr.w_b[1], tr.w_b[2]);
        let mut nz = |s: f64| -> f64 {
            let z: f64 = StandardNormal.sample(&mut rng);
            s * z
        };
        let f = f + Vec3::new(
            errors.accel_bias[0] + nz(errors.accel_noise),
            errors.accel_bias[1] + nz(errors.accel_noise),
            errors.accel_bias[2] + nz(errors.accel_noise),
        );
        let w = w + Vec3::new(
            errors.gyro_bias[0] + nz(errors.gyro_noise),
            errors.gyro_bias[1] + nz(errors.gyro_noise),
            errors.gyro_bias[2] + nz(errors.gyro_noise),
        );
        imu.push(ImuSample { t, f_b: f, w_b: w });
        if i % gt_every == 0 {
            gt.push(motion.pose(t));
        }
    }
    TrajectoryData::new(name, imu, gt).expect("analytic data is valid")
}

/// Horizontal-and-vertical position RMS error of `est` against `motion` \[m\].
pub fn position_rmse(est: &[PoseSample], motion: &Motion) -> f64 {
    let ss: f64 = est
        .iter()
        .map(|p| {
            let d = p.p_n - motion.pose(p.t).p_n;
            d.dot(&d)
        })
        .sum();
    (ss / est.len() as f64).sqrt()
}
