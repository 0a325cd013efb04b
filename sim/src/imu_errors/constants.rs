//! Per-run constant errors: turn-on biases, sensitivity matrices (scale factor, non-orthogonality
//! and misalignment) and the gyro g-sensitivity matrix, drawn once per run.
//!
//! Each quantity comes from its own keyed stream and every stream draws a fixed number of
//! normals whatever the spec says (a term that is off multiplies its draws by zero), so
//! switching one term off, or switching the accelerometer part of a shared stream off, leaves
//! every other draw unchanged.
//!
//! | stream | draws (in order) |
//! |---|---|
//! | `AccelTurnOnBias`, `GyroTurnOnBias` | 3 (x, y, z) |
//! | `ScaleFactor` | 6 (accel x, y, z, gyro x, y, z) |
//! | `Misalignment` | 12 (accel then gyro; off-diagonal elements (0,1) (0,2) (1,0) (1,2) (2,0) (2,1)) |
//! | `GSensitivity` | 9 (row-major) |
//!
//! The sensitivity matrix of a triad is C = (I + diag(s)) (I + Gamma), where s holds the scale
//! factor errors and Gamma the six off-diagonal small angles (a general small-angle matrix: its
//! symmetric part is non-orthogonality, its skew part a misalignment of the whole triad).

use super::model::TriadErrors;
use super::process::normal3;
use crate::rng::{StreamKey, Term};
use nalgebra::Matrix3;
use nav::{Body, Vec3};
use rand::Rng;
use rand_distr::StandardNormal;

/// The per-run constant errors of one IMU (SI units).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConstants {
    /// Accelerometer turn-on bias [m/s^2] (drawn plus fixed).
    pub accel_bias: Vec3<Body>,
    /// Gyro turn-on bias [rad/s] (drawn plus fixed).
    pub gyro_bias: Vec3<Body>,
    /// Accelerometer sensitivity matrix C_a (identity when scale factor and misalignment are off).
    pub accel_matrix: Matrix3<f64>,
    /// Gyro sensitivity matrix C_g.
    pub gyro_matrix: Matrix3<f64>,
    /// Gyro g-sensitivity matrix G [rad/s per m/s^2]: the gyro senses G f_ib^b.
    pub g_sensitivity: Matrix3<f64>,
}

const OFF_DIAGONAL: [(usize, usize); 6] = [(0, 1), (0, 2), (1, 0), (1, 2), (2, 0), (2, 1)];

fn sensitivity_matrix(scale: Vec3<Body>, angles: &[f64; 6], t: &TriadErrors) -> Matrix3<f64> {
    let s = scale * t.scale_factor_sigma;
    let diag = Matrix3::from_diagonal(&(s.vector() + nalgebra::Vector3::repeat(1.0)));
    let mut gamma = Matrix3::identity();
    for (&(i, j), a) in OFF_DIAGONAL.iter().zip(angles) {
        gamma[(i, j)] = a * t.misalignment_sigma;
    }
    diag * gamma
}

fn normals<const N: usize>(key: StreamKey, term: Term) -> [f64; N] {
    let mut rng = key.with_term(term).rng();
    std::array::from_fn(|_| rng.sample(StandardNormal))
}

/// Draws the run constants of an IMU with triads `accel`, `gyro` and g-sensitivity sigma
/// `g_sens` from the streams of `key` (its `term` field is ignored).
pub(crate) fn draw(
    accel: &TriadErrors,
    gyro: &TriadErrors,
    g_sens: f64,
    key: StreamKey,
) -> RunConstants {
    let accel_bias = normal3(&mut key.with_term(Term::AccelTurnOnBias).rng()) * accel.turn_on_sigma
        + accel.turn_on_fixed;
    let gyro_bias = normal3(&mut key.with_term(Term::GyroTurnOnBias).rng()) * gyro.turn_on_sigma
        + gyro.turn_on_fixed;
    let sf: [f64; 6] = normals(key, Term::ScaleFactor);
    let mis: [f64; 12] = normals(key, Term::Misalignment);
    let gs: [f64; 9] = normals(key, Term::GSensitivity);
    let (mis_a, mis_g) = mis.split_at(6);
    let to6 = |s: &[f64]| -> [f64; 6] { std::array::from_fn(|i| s[i]) };
    RunConstants {
        accel_bias,
        gyro_bias,
        accel_matrix: sensitivity_matrix(Vec3::new(sf[0], sf[1], sf[2]), &to6(mis_a), accel),
        gyro_matrix: sensitivity_matrix(Vec3::new(sf[3], sf[4], sf[5]), &to6(mis_g), gyro),
        g_sensitivity: Matrix3::from_row_slice(&gs) * g_sens,
    }
}
