//! The IMU error specification as it appears in configuration files: one table per sensor
//! triad, every field in the unit named by its suffix, every term off by default.
//!
//! ```toml
//! [accel]
//! noise_density_ug_per_sqrt_hz = 120.0
//! bias_instability_mg = 0.03
//! bias_correlation_time_s = 100.0
//! range_g = 16.0
//!
//! [gyro]
//! noise_density_deg_per_s_per_sqrt_hz = 0.007
//! bias_instability_deg_per_h = 10.0
//! bias_correlation_time_s = 100.0
//! range_deg_per_s = 2000.0
//! ```
//!
//! The spec is plain data; [`super::ImuErrorModel::from_spec`] validates it and converts every
//! value to SI once.

use serde::{Deserialize, Serialize};

/// The full IMU error specification: the accelerometer and gyro triads.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ImuErrorSpec {
    /// Accelerometer triad.
    pub accel: AccelErrorSpec,
    /// Gyro triad.
    pub gyro: GyroErrorSpec,
}

/// Accelerometer error terms. A zero (or absent) value switches the term off.
///
/// Random per-run terms (`turn_on_bias_mg`, `scale_factor_ppm`, `misalignment_mrad`) are the
/// standard deviation of a zero-mean normal draw per axis (per matrix element for the
/// misalignment), made once per run from the run's keyed stream.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AccelErrorSpec {
    /// White-noise density N [micro-g/sqrt(Hz)] (= velocity random walk; the Allan deviation
    /// of the output at tau = 1 s). Per-sample sigma N sqrt(rate_hz) for rates, N sqrt(dt) for
    /// increments.
    pub noise_density_ug_per_sqrt_hz: f64,
    /// In-run bias stability B \[mg\]: the floor of the Allan deviation, realised as a first-order
    /// Gauss-Markov process whose Allan maximum equals B (see [`super::process`]).
    pub bias_instability_mg: f64,
    /// Correlation time T of the bias-instability Gauss-Markov process \[s\]. Required (> 0)
    /// when `bias_instability_mg` is non-zero.
    pub bias_correlation_time_s: f64,
    /// Acceleration random walk K [micro-g/sqrt(s)]: the bias is a Wiener process with
    /// standard deviation K sqrt(t) (Allan deviation K sqrt(tau/3)).
    pub random_walk_ug_per_sqrt_s: f64,
    /// Turn-on bias standard deviation per axis \[mg\], drawn once per run.
    pub turn_on_bias_mg: f64,
    /// A fixed turn-on bias per axis \[mg\], added to the drawn one.
    pub turn_on_bias_fixed_mg: Option<[f64; 3]>,
    /// Scale-factor error standard deviation per axis \[ppm\], drawn once per run.
    pub scale_factor_ppm: f64,
    /// Non-orthogonality and misalignment: standard deviation of each of the six off-diagonal
    /// elements of the small-angle sensitivity matrix \[mrad\], drawn once per run.
    pub misalignment_mrad: f64,
    /// Quantization step of the rate output (one LSB) \[mg\].
    pub quantization_mg: f64,
    /// Quantization step of the velocity-increment output (one LSB) [mm/s]; the residual is
    /// carried to the next increment, so the sum of increments stays within half an LSB.
    pub velocity_quantization_mm_per_s: f64,
    /// Measurement range +- \[g\]; the output saturates there. Absent: no saturation.
    pub range_g: Option<f64>,
}

/// Gyro error terms. A zero (or absent) value switches the term off.
///
/// Random per-run terms (`turn_on_bias_deg_per_h`, `scale_factor_ppm`, `misalignment_mrad`,
/// `g_sensitivity_deg_per_h_per_g`) are the standard deviation of a zero-mean normal draw per
/// axis (per matrix element for the matrices), made once per run from the run's keyed stream.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct GyroErrorSpec {
    /// White-noise density N [deg/s/sqrt(Hz)] (= angle random walk N * 60 deg/sqrt(h); the
    /// Allan deviation of the output at tau = 1 s).
    pub noise_density_deg_per_s_per_sqrt_hz: f64,
    /// In-run bias stability B [deg/h]: the floor of the Allan deviation, realised as a
    /// first-order Gauss-Markov process whose Allan maximum equals B.
    pub bias_instability_deg_per_h: f64,
    /// Correlation time T of the bias-instability Gauss-Markov process \[s\].
    pub bias_correlation_time_s: f64,
    /// Rate random walk K [deg/h/sqrt(h)]: the bias is a Wiener process with standard
    /// deviation K sqrt(t).
    pub random_walk_deg_per_h_per_sqrt_h: f64,
    /// Turn-on bias standard deviation per axis [deg/h], drawn once per run.
    pub turn_on_bias_deg_per_h: f64,
    /// A fixed turn-on bias per axis [deg/h], added to the drawn one.
    pub turn_on_bias_fixed_deg_per_h: Option<[f64; 3]>,
    /// Scale-factor error standard deviation per axis \[ppm\], drawn once per run.
    pub scale_factor_ppm: f64,
    /// Non-orthogonality and misalignment: standard deviation of each of the six off-diagonal
    /// elements of the small-angle sensitivity matrix \[mrad\], drawn once per run.
    pub misalignment_mrad: f64,
    /// g-sensitivity: standard deviation of each element of the 3x3 matrix G [deg/h/g]; the gyro
    /// senses G f_ib^b in addition to its rate.
    pub g_sensitivity_deg_per_h_per_g: f64,
    /// Quantization step of the rate output (one LSB) [deg/s].
    pub quantization_deg_per_s: f64,
    /// Quantization step of the angle-increment output (one LSB) [micro-rad], with the residual
    /// carried to the next increment.
    pub angle_quantization_urad: f64,
    /// Measurement range +- [deg/s]; the output saturates there. Absent: no saturation.
    pub range_deg_per_s: Option<f64>,
}
