//! The validated error model: every [`ImuErrorSpec`] field checked once and converted to SI.

use super::process::GM_ALLAN_PEAK_RATIO;
use super::spec::{AccelErrorSpec, GyroErrorSpec, ImuErrorSpec};
use crate::{Error, Result};
use nav::units::{
    DEG_PER_H, DEG_PER_S, DEG_PER_S_PER_SQRT_HZ, MICRO_G, MICRO_G_PER_SQRT_HZ, MILLI_G,
    STANDARD_GRAVITY,
};
use nav::validate::InvalidParameter;
use nav::{Body, Vec3};

/// One part per million (dimensionless).
pub const PPM: f64 = 1.0e-6;
/// One milliradian in radians.
pub const MILLI_RAD: f64 = 1.0e-3;
/// One microradian in radians.
pub const MICRO_RAD: f64 = 1.0e-6;
/// One millimetre per second in m/s.
pub const MM_PER_S: f64 = 1.0e-3;
/// One deg/h/sqrt(h) (rate random walk) in rad/s/sqrt(s): DEG_PER_H / sqrt(3600 s).
pub const DEG_PER_H_PER_SQRT_H: f64 = DEG_PER_H / 60.0;
/// One deg/h/g (gyro g-sensitivity) in rad/s per m/s^2.
pub const DEG_PER_H_PER_G: f64 = DEG_PER_H / STANDARD_GRAVITY;

/// Largest scale-factor standard deviation accepted \[ppm\]: 10 %, beyond which the first-order
/// model (I + S) stops being a scale-factor *error*.
const MAX_SCALE_FACTOR_PPM: f64 = 1.0e5;
/// Largest misalignment standard deviation accepted \[mrad\]: 0.1 rad, the edge of the
/// small-angle approximation used for the sensitivity matrix.
const MAX_MISALIGNMENT_MRAD: f64 = 100.0;

/// The validated error terms of one sensor triad, in SI units: m/s^2 (accelerometer) or rad/s
/// (gyro) as "unit" below.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriadErrors {
    pub(crate) noise_density: f64,
    pub(crate) bias_instability: f64,
    pub(crate) correlation_time: f64,
    pub(crate) random_walk: f64,
    pub(crate) turn_on_sigma: f64,
    pub(crate) turn_on_fixed: Vec3<Body>,
    pub(crate) scale_factor_sigma: f64,
    pub(crate) misalignment_sigma: f64,
    pub(crate) quantization: f64,
    pub(crate) increment_quantization: f64,
    pub(crate) range: Option<f64>,
}

impl TriadErrors {
    /// White-noise density N [unit/sqrt(Hz) = unit sqrt(s)]; 0 when off.
    pub fn noise_density(&self) -> f64 {
        self.noise_density
    }
    /// Bias instability B, the Allan-deviation floor [unit]; 0 when off.
    pub fn bias_instability(&self) -> f64 {
        self.bias_instability
    }
    /// Standard deviation of the Gauss-Markov process realising B: B / [`GM_ALLAN_PEAK_RATIO`].
    pub fn gauss_markov_sigma(&self) -> f64 {
        self.bias_instability / GM_ALLAN_PEAK_RATIO
    }
    /// Correlation time of the Gauss-Markov process \[s\] (meaningful when B > 0).
    pub fn correlation_time(&self) -> f64 {
        self.correlation_time
    }
    /// Random-walk intensity K [unit/sqrt(s)]; 0 when off.
    pub fn random_walk(&self) -> f64 {
        self.random_walk
    }
    /// Turn-on bias standard deviation per axis [unit].
    pub fn turn_on_sigma(&self) -> f64 {
        self.turn_on_sigma
    }
    /// Fixed turn-on bias [unit], added to the drawn one.
    pub fn turn_on_fixed(&self) -> Vec3<Body> {
        self.turn_on_fixed
    }
    /// Scale-factor standard deviation per axis (dimensionless).
    pub fn scale_factor_sigma(&self) -> f64 {
        self.scale_factor_sigma
    }
    /// Misalignment standard deviation per off-diagonal element \[rad\].
    pub fn misalignment_sigma(&self) -> f64 {
        self.misalignment_sigma
    }
    /// Rate-output LSB [unit]; 0 when off.
    pub fn quantization(&self) -> f64 {
        self.quantization
    }
    /// Increment-output LSB [unit s]; 0 when off.
    pub fn increment_quantization(&self) -> f64 {
        self.increment_quantization
    }
    /// Measurement range +- [unit]; `None` when there is no saturation.
    pub fn range(&self) -> Option<f64> {
        self.range
    }
    /// Whether the sensitivity matrix differs from the identity.
    pub(crate) fn has_matrix(&self) -> bool {
        self.scale_factor_sigma > 0.0 || self.misalignment_sigma > 0.0
    }
}

/// Joins a prefix and a field name into a dotted path.
pub(crate) fn join(prefix: &str, field: &str) -> String {
    if prefix.is_empty() {
        field.to_string()
    } else {
        format!("{prefix}.{field}")
    }
}

/// A checker that names every field under a common prefix.
struct Checker<'a> {
    prefix: &'a str,
}

impl Checker<'_> {
    fn fail(&self, field: &str, value: impl std::fmt::Display, allowed: &str) -> Error {
        InvalidParameter::new(join(self.prefix, field), value, allowed).into()
    }
    /// A finite value >= 0 (0 switches the term off), at most `max`.
    fn non_negative(&self, field: &str, v: f64, max: f64) -> Result<f64> {
        if v.is_finite() && v >= 0.0 && v <= max {
            Ok(v)
        } else if max.is_finite() {
            Err(self.fail(field, v, &format!("finite, in [0, {max}] (0 = off)")))
        } else {
            Err(self.fail(field, v, "finite and >= 0 (0 = off)"))
        }
    }
    fn range(&self, field: &str, v: Option<f64>) -> Result<Option<f64>> {
        match v {
            Some(r) if !(r.is_finite() && r > 0.0) => Err(self.fail(
                field,
                r,
                "finite and > 0 (omit the field for no saturation)",
            )),
            other => Ok(other),
        }
    }
    fn fixed(&self, field: &str, v: Option<[f64; 3]>) -> Result<[f64; 3]> {
        let v = v.unwrap_or([0.0; 3]);
        for (i, x) in v.iter().enumerate() {
            if !x.is_finite() {
                return Err(self.fail(&format!("{field}[{i}]"), x, "finite"));
            }
        }
        Ok(v)
    }
    /// The correlation time: required finite and > 0 when the bias instability is on.
    fn correlation_time(&self, field: &str, t: f64, bi_field: &str, bi: f64) -> Result<f64> {
        if !(t.is_finite() && t >= 0.0) {
            return Err(self.fail(field, t, "finite and > 0 s"));
        }
        if bi > 0.0 && t <= 0.0 {
            return Err(self.fail(
                field,
                t,
                &format!("> 0 s (finite) when {} > 0", join(self.prefix, bi_field)),
            ));
        }
        Ok(t)
    }
}

/// Validates and converts the accelerometer spec; fields are named under `prefix`.
pub(crate) fn accel_from_spec(s: &AccelErrorSpec, prefix: &str) -> Result<TriadErrors> {
    let c = Checker { prefix };
    let inf = f64::INFINITY;
    let bi = c.non_negative("bias_instability_mg", s.bias_instability_mg, inf)?;
    let fixed = c.fixed("turn_on_bias_fixed_mg", s.turn_on_bias_fixed_mg)?;
    Ok(TriadErrors {
        noise_density: c.non_negative(
            "noise_density_ug_per_sqrt_hz",
            s.noise_density_ug_per_sqrt_hz,
            inf,
        )? * MICRO_G_PER_SQRT_HZ,
        bias_instability: bi * MILLI_G,
        correlation_time: c.correlation_time(
            "bias_correlation_time_s",
            s.bias_correlation_time_s,
            "bias_instability_mg",
            bi,
        )?,
        random_walk: c.non_negative(
            "random_walk_ug_per_sqrt_s",
            s.random_walk_ug_per_sqrt_s,
            inf,
        )? * MICRO_G,
        turn_on_sigma: c.non_negative("turn_on_bias_mg", s.turn_on_bias_mg, inf)? * MILLI_G,
        turn_on_fixed: Vec3::new(fixed[0], fixed[1], fixed[2]) * MILLI_G,
        scale_factor_sigma: c.non_negative(
            "scale_factor_ppm",
            s.scale_factor_ppm,
            MAX_SCALE_FACTOR_PPM,
        )? * PPM,
        misalignment_sigma: c.non_negative(
            "misalignment_mrad",
            s.misalignment_mrad,
            MAX_MISALIGNMENT_MRAD,
        )? * MILLI_RAD,
        quantization: c.non_negative("quantization_mg", s.quantization_mg, inf)? * MILLI_G,
        increment_quantization: c.non_negative(
            "velocity_quantization_mm_per_s",
            s.velocity_quantization_mm_per_s,
            inf,
        )? * MM_PER_S,
        range: c.range("range_g", s.range_g)?.map(|r| r * STANDARD_GRAVITY),
    })
}

/// Validates and converts the gyro spec; returns the triad and the g-sensitivity sigma
/// [rad/s per m/s^2].
pub(crate) fn gyro_from_spec(s: &GyroErrorSpec, prefix: &str) -> Result<(TriadErrors, f64)> {
    let c = Checker { prefix };
    let inf = f64::INFINITY;
    let bi = c.non_negative(
        "bias_instability_deg_per_h",
        s.bias_instability_deg_per_h,
        inf,
    )?;
    let fixed = c.fixed(
        "turn_on_bias_fixed_deg_per_h",
        s.turn_on_bias_fixed_deg_per_h,
    )?;
    let triad = TriadErrors {
        noise_density: c.non_negative(
            "noise_density_deg_per_s_per_sqrt_hz",
            s.noise_density_deg_per_s_per_sqrt_hz,
            inf,
        )? * DEG_PER_S_PER_SQRT_HZ,
        bias_instability: bi * DEG_PER_H,
        correlation_time: c.correlation_time(
            "bias_correlation_time_s",
            s.bias_correlation_time_s,
            "bias_instability_deg_per_h",
            bi,
        )?,
        random_walk: c.non_negative(
            "random_walk_deg_per_h_per_sqrt_h",
            s.random_walk_deg_per_h_per_sqrt_h,
            inf,
        )? * DEG_PER_H_PER_SQRT_H,
        turn_on_sigma: c.non_negative("turn_on_bias_deg_per_h", s.turn_on_bias_deg_per_h, inf)?
            * DEG_PER_H,
        turn_on_fixed: Vec3::new(fixed[0], fixed[1], fixed[2]) * DEG_PER_H,
        scale_factor_sigma: c.non_negative(
            "scale_factor_ppm",
            s.scale_factor_ppm,
            MAX_SCALE_FACTOR_PPM,
        )? * PPM,
        misalignment_sigma: c.non_negative(
            "misalignment_mrad",
            s.misalignment_mrad,
            MAX_MISALIGNMENT_MRAD,
        )? * MILLI_RAD,
        quantization: c.non_negative("quantization_deg_per_s", s.quantization_deg_per_s, inf)?
            * DEG_PER_S,
        increment_quantization: c.non_negative(
            "angle_quantization_urad",
            s.angle_quantization_urad,
            inf,
        )? * MICRO_RAD,
        range: c
            .range("range_deg_per_s", s.range_deg_per_s)?
            .map(|r| r * DEG_PER_S),
    };
    let g_sens = c.non_negative(
        "g_sensitivity_deg_per_h_per_g",
        s.g_sensitivity_deg_per_h_per_g,
        inf,
    )? * DEG_PER_H_PER_G;
    Ok((triad, g_sens))
}

/// Validates a whole spec; fields are named `prefix.accel.*` and `prefix.gyro.*`.
pub(crate) fn from_spec(
    spec: &ImuErrorSpec,
    prefix: &str,
) -> Result<(TriadErrors, TriadErrors, f64)> {
    let accel = accel_from_spec(&spec.accel, &join(prefix, "accel"))?;
    let (gyro, g_sens) = gyro_from_spec(&spec.gyro, &join(prefix, "gyro"))?;
    Ok((accel, gyro, g_sens))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rate_random_walk_unit_converts_to_si() {
        // 1 deg/h/sqrt(h) = (pi/180/3600 rad/s) / sqrt(3600 s).
        let expected = std::f64::consts::PI / 180.0 / 3600.0 / 3600f64.sqrt();
        assert!((DEG_PER_H_PER_SQRT_H - expected).abs() < 1e-20);
    }

    #[test]
    fn g_sensitivity_unit_converts_to_si() {
        let expected = std::f64::consts::PI / 180.0 / 3600.0 / 9.806_65;
        assert!((DEG_PER_H_PER_G - expected).abs() < 1e-20);
    }
}
