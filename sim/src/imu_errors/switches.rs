//! Switching error terms on and off, and scaling a spec for IMU-grade sweeps.

use super::spec::{AccelErrorSpec, GyroErrorSpec, ImuErrorSpec};
use crate::validate::invalid;
use crate::Result;

/// One error term of the model (for ablations: [`ImuErrorSpec::without`], [`ImuErrorSpec::only`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum ErrorTerm {
    /// White noise (noise density).
    WhiteNoise,
    /// Bias instability (Gauss-Markov).
    BiasInstability,
    /// Random walk of the bias.
    RandomWalk,
    /// Turn-on bias (drawn and fixed).
    TurnOnBias,
    /// Scale-factor error.
    ScaleFactor,
    /// Non-orthogonality and misalignment.
    Misalignment,
    /// Gyro g-sensitivity (ignored for the accelerometer).
    GSensitivity,
    /// Quantization of rates and increments.
    Quantization,
    /// Saturation at the measurement range.
    Saturation,
}

impl ErrorTerm {
    /// Every term.
    pub const ALL: [ErrorTerm; 9] = [
        ErrorTerm::WhiteNoise,
        ErrorTerm::BiasInstability,
        ErrorTerm::RandomWalk,
        ErrorTerm::TurnOnBias,
        ErrorTerm::ScaleFactor,
        ErrorTerm::Misalignment,
        ErrorTerm::GSensitivity,
        ErrorTerm::Quantization,
        ErrorTerm::Saturation,
    ];
}

/// Which sensor triad(s) an operation applies to.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Triad {
    /// The accelerometers.
    Accel,
    /// The gyros.
    Gyro,
    /// Both.
    Both,
}

impl Triad {
    fn accel(self) -> bool {
        matches!(self, Triad::Accel | Triad::Both)
    }
    fn gyro(self) -> bool {
        matches!(self, Triad::Gyro | Triad::Both)
    }
}

fn accel_off(a: &mut AccelErrorSpec, term: ErrorTerm) {
    match term {
        ErrorTerm::WhiteNoise => a.noise_density_ug_per_sqrt_hz = 0.0,
        ErrorTerm::BiasInstability => a.bias_instability_mg = 0.0,
        ErrorTerm::RandomWalk => a.random_walk_ug_per_sqrt_s = 0.0,
        ErrorTerm::TurnOnBias => {
            a.turn_on_bias_mg = 0.0;
            a.turn_on_bias_fixed_mg = None;
        }
        ErrorTerm::ScaleFactor => a.scale_factor_ppm = 0.0,
        ErrorTerm::Misalignment => a.misalignment_mrad = 0.0,
        ErrorTerm::GSensitivity => {}
        ErrorTerm::Quantization => {
            a.quantization_mg = 0.0;
            a.velocity_quantization_mm_per_s = 0.0;
        }
        ErrorTerm::Saturation => a.range_g = None,
    }
}

fn gyro_off(g: &mut GyroErrorSpec, term: ErrorTerm) {
    match term {
        ErrorTerm::WhiteNoise => g.noise_density_deg_per_s_per_sqrt_hz = 0.0,
        ErrorTerm::BiasInstability => g.bias_instability_deg_per_h = 0.0,
        ErrorTerm::RandomWalk => g.random_walk_deg_per_h_per_sqrt_h = 0.0,
        ErrorTerm::TurnOnBias => {
            g.turn_on_bias_deg_per_h = 0.0;
            g.turn_on_bias_fixed_deg_per_h = None;
        }
        ErrorTerm::ScaleFactor => g.scale_factor_ppm = 0.0,
        ErrorTerm::Misalignment => g.misalignment_mrad = 0.0,
        ErrorTerm::GSensitivity => g.g_sensitivity_deg_per_h_per_g = 0.0,
        ErrorTerm::Quantization => {
            g.quantization_deg_per_s = 0.0;
            g.angle_quantization_urad = 0.0;
        }
        ErrorTerm::Saturation => g.range_deg_per_s = None,
    }
}

impl ImuErrorSpec {
    /// The same spec with `term` switched off on `triad`. Every other term, and every random
    /// draw of the other terms, is unchanged.
    pub fn without(&self, triad: Triad, term: ErrorTerm) -> Self {
        let mut s = self.clone();
        if triad.accel() {
            accel_off(&mut s.accel, term);
        }
        if triad.gyro() {
            gyro_off(&mut s.gyro, term);
        }
        s
    }

    /// The same spec keeping only `terms` on `triad` (the other triad is switched off
    /// entirely unless `triad` is [`Triad::Both`]).
    pub fn only(&self, triad: Triad, terms: &[ErrorTerm]) -> Self {
        let mut s = self.clone();
        for term in ErrorTerm::ALL {
            if !(terms.contains(&term)) {
                s = s.without(triad, term);
            }
        }
        match triad {
            Triad::Accel => s.gyro = GyroErrorSpec::default(),
            Triad::Gyro => s.accel = AccelErrorSpec::default(),
            Triad::Both => {}
        }
        s
    }

    /// The spec with every error magnitude multiplied by `error_scale` (the sweeps' IMU grade,
    /// e.g. x0.25 to x4): noise densities, bias instabilities, random walks, turn-on biases
    /// (drawn sigma and fixed value), scale factor, misalignment and g-sensitivity. Correlation
    /// times, quantization steps and ranges are properties of the sensor design and stay. (A
    /// scenario IMU's `noise_scale` is another factor: the white-noise densities only.)
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] (field `error_scale`) when the factor is not finite and
    /// >= 0.
    pub fn with_error_scale(&self, error_scale: f64) -> Result<Self> {
        if !(error_scale.is_finite() && error_scale >= 0.0) {
            return Err(invalid("error_scale", error_scale, "finite and >= 0"));
        }
        let k = error_scale;
        let mut s = self.clone();
        let a = &mut s.accel;
        a.noise_density_ug_per_sqrt_hz *= k;
        a.bias_instability_mg *= k;
        a.random_walk_ug_per_sqrt_s *= k;
        a.turn_on_bias_mg *= k;
        a.turn_on_bias_fixed_mg = a.turn_on_bias_fixed_mg.map(|v| v.map(|x| x * k));
        a.scale_factor_ppm *= k;
        a.misalignment_mrad *= k;
        let g = &mut s.gyro;
        g.noise_density_deg_per_s_per_sqrt_hz *= k;
        g.bias_instability_deg_per_h *= k;
        g.random_walk_deg_per_h_per_sqrt_h *= k;
        g.turn_on_bias_deg_per_h *= k;
        g.turn_on_bias_fixed_deg_per_h = g.turn_on_bias_fixed_deg_per_h.map(|v| v.map(|x| x * k));
        g.scale_factor_ppm *= k;
        g.misalignment_mrad *= k;
        g.g_sensitivity_deg_per_h_per_g *= k;
        Ok(s)
    }
}
