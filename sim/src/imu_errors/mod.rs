//! IMU error model: from an ideal IMU signal to what a real sensor outputs.
//!
//! For each triad (accelerometer: x = f_ib^b [m/s^2]; gyro: x = omega_ib^b [rad/s]) the
//! measured rate sample is
//!
//! ```text
//! y = Q( S( C x [+ G f for the gyro] + b_turn_on + b_gm(t) + b_rw(t) + n ) )
//! ```
//!
//! | term | model | spec fields (accel / gyro) | stream |
//! |---|---|---|---|
//! | white noise n | density N; sigma N sqrt(rate_hz) per sample | `noise_density_ug_per_sqrt_hz` / `noise_density_deg_per_s_per_sqrt_hz` | `*WhiteNoise` |
//! | bias instability b_gm | first-order Gauss-Markov, sigma = B / 0.6174, correlation time T | `bias_instability_mg` / `bias_instability_deg_per_h`, `bias_correlation_time_s` | `*BiasInstability` |
//! | random walk b_rw | Wiener process K W(t) | `random_walk_ug_per_sqrt_s` / `random_walk_deg_per_h_per_sqrt_h` | `*RandomWalk` |
//! | turn-on bias | N(0, sigma^2) per axis per run, plus a fixed value | `turn_on_bias_mg`, `turn_on_bias_fixed_mg` / `..._deg_per_h` | `*TurnOnBias` |
//! | scale factor, misalignment C | (I + diag(s)) (I + Gamma), drawn per run | `scale_factor_ppm`, `misalignment_mrad` | `ScaleFactor`, `Misalignment` |
//! | g-sensitivity G | 3x3, drawn per run (gyro only) | `g_sensitivity_deg_per_h_per_g` | `GSensitivity` |
//! | saturation S | clip to +-range per axis | `range_g` / `range_deg_per_s` | - |
//! | quantization Q | round to the LSB | `quantization_mg` / `quantization_deg_per_s` | - |
//!
//! Bias instability mapping: a datasheet "in-run bias stability" B is the floor of the Allan
//! deviation. A Gauss-Markov process of standard deviation sigma and correlation time T has
//! its Allan maximum 0.6174 sigma at tau = 1.893 T ([`process::GM_ALLAN_PEAK_RATIO`]), so the
//! model uses sigma = B / 0.6174: the simulated Allan curve touches B at tau = 1.89 T. (A
//! flicker floor of coefficient B would read 0.664 B; this model has no flicker noise.)
//!
//! Increments (`corrupt_increments`) apply the same model to the integrals over each interval:
//! white noise N sqrt(dt), the exact integral of the Gauss-Markov and random-walk processes
//! (drawn jointly with their end values: the end values are the rate samples' values, drawn
//! from the term's stream in the same order, and the rest of each integral from the term's
//! `*Integral` stream, so the rates and the increments of one IMU are one sensor), b dt for the turn-on bias, C and G applied to the
//! ideal increments, saturation at +-range dt, and quantization to the increment LSB with the
//! residual carried to the next interval (so the summed output stays within half an LSB of the
//! summed input). Saturation of increments is therefore on the interval mean rate.
//!
//! Randomness: every term has its own keyed stream ([`crate::rng::Term`]), taken from the
//! caller's key with the term replaced. The ideal input is never modified.

mod constants;
mod describe;
mod model;
pub mod process;
mod realise;
mod spec;
mod switches;

pub use constants::RunConstants;
pub use model::{
    TriadErrors, DEG_PER_H_PER_G, DEG_PER_H_PER_SQRT_H, MICRO_RAD, MILLI_RAD, MM_PER_S, PPM,
};
pub use realise::{ErrorRealisation, StochasticSeries};
pub use spec::{AccelErrorSpec, GyroErrorSpec, ImuErrorSpec};
pub use switches::{ErrorTerm, Triad};

use crate::rng::StreamKey;
use crate::validate::invalid;
use crate::Result;
use nav::{Body, ImuIncrement, ImuSample, Vec3};

/// The validated IMU error model, in SI units. Built from an [`ImuErrorSpec`] by
/// [`ImuErrorModel::from_spec`]; [`ImuErrorModel::ideal`] is the error-free sensor.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImuErrorModel {
    accel: TriadErrors,
    gyro: TriadErrors,
    /// Standard deviation of each g-sensitivity matrix element [rad/s per m/s^2].
    g_sensitivity_sigma: f64,
}

impl ImuErrorModel {
    /// Validates `spec` and converts it to SI. Error messages name the field as
    /// `field_prefix.accel.<field>` (or without the prefix when it is empty).
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the field, the value and the allowed range for a
    /// negative or non-finite value, a zero correlation time with a non-zero bias instability,
    /// a scale factor above 1e5 ppm, a misalignment above 100 mrad or a non-positive range.
    pub fn from_spec(spec: &ImuErrorSpec, field_prefix: &str) -> Result<Self> {
        let (accel, gyro, g_sensitivity_sigma) = model::from_spec(spec, field_prefix)?;
        Ok(Self {
            accel,
            gyro,
            g_sensitivity_sigma,
        })
    }

    /// The error-free IMU: `corrupt_*` returns its input unchanged.
    pub fn ideal() -> Self {
        Self::default()
    }

    /// The accelerometer terms (SI).
    pub fn accel(&self) -> &TriadErrors {
        &self.accel
    }

    /// The gyro terms (SI).
    pub fn gyro(&self) -> &TriadErrors {
        &self.gyro
    }

    /// Standard deviation of each gyro g-sensitivity element [rad/s per m/s^2].
    pub fn g_sensitivity_sigma(&self) -> f64 {
        self.g_sensitivity_sigma
    }

    /// The same model with the turn-on biases replaced by fixed values (SI: m/s^2 and rad/s),
    /// no longer drawn per run. Useful for studies of a known residual bias.
    pub fn with_turn_on_bias(mut self, accel: Vec3<Body>, gyro: Vec3<Body>) -> Self {
        self.accel.turn_on_sigma = 0.0;
        self.accel.turn_on_fixed = accel;
        self.gyro.turn_on_sigma = 0.0;
        self.gyro.turn_on_fixed = gyro;
        self
    }

    /// Whether every term is off (the output equals the input).
    pub fn is_ideal(&self) -> bool {
        *self == Self::ideal()
    }

    /// The per-run constants (turn-on biases and matrices) this model draws for `key`; the
    /// same values `corrupt_rates` and `corrupt_increments` use for that key.
    pub fn run_constants(&self, key: StreamKey) -> RunConstants {
        constants::draw(&self.accel, &self.gyro, self.g_sensitivity_sigma, key)
    }

    /// Corrupts ideal rate samples taken at output rate `rate_hz` (which sets the white-noise
    /// bandwidth: sigma = N sqrt(rate_hz)); the processes are propagated over the actual time
    /// differences of the samples. Returns a new vector; `ideal` is not modified.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] when `rate_hz` is not finite and > 0, or a sample has a
    /// non-finite value or a time that does not increase strictly.
    pub fn corrupt_rates(
        &self,
        ideal: &[ImuSample],
        rate_hz: f64,
        key: StreamKey,
    ) -> Result<Vec<ImuSample>> {
        check_rate(rate_hz)?;
        check_samples(ideal)?;
        Ok(realise::corrupt_rates(self, ideal, rate_hz, key))
    }

    /// Corrupts ideal increments (raw integrals over each interval, see [`ImuIncrement`]).
    /// `rate_hz` is the nominal output rate (validated; the model itself uses each interval's
    /// own `dt`). Returns a new vector; `ideal` is not modified.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] when `rate_hz` is not finite and > 0, or an increment has
    /// a non-finite value or a `dt` that is not finite and > 0.
    pub fn corrupt_increments(
        &self,
        ideal: &[ImuIncrement],
        rate_hz: f64,
        key: StreamKey,
    ) -> Result<Vec<ImuIncrement>> {
        check_rate(rate_hz)?;
        check_increments(ideal)?;
        Ok(realise::corrupt_increments(self, ideal, key))
    }

    /// The stochastic parts of the rate errors (white noise, bias instability, random walk) at
    /// sample times `times`, and the run constants, exactly as `corrupt_rates` adds them for
    /// `key`: the truth of every error state, for consistency checks and reports.
    ///
    /// # Errors
    /// As [`Self::corrupt_rates`].
    pub fn realise_rates(
        &self,
        times: &[f64],
        rate_hz: f64,
        key: StreamKey,
    ) -> Result<ErrorRealisation> {
        check_rate(rate_hz)?;
        check_times(times)?;
        Ok(realise::realise_rates(self, times, rate_hz, key))
    }

    /// As [`Self::realise_rates`] for increments of lengths `dts`: each entry is the integral
    /// of that error over its interval, exactly as `corrupt_increments` adds it.
    ///
    /// # Errors
    /// When a `dt` is not finite and > 0.
    pub fn realise_increments(&self, dts: &[f64], key: StreamKey) -> Result<ErrorRealisation> {
        for (k, dt) in dts.iter().enumerate() {
            check_dt(k, *dt)?;
        }
        Ok(realise::realise_increments(self, dts, key))
    }
}

fn check_rate(rate_hz: f64) -> Result<()> {
    if rate_hz.is_finite() && rate_hz > 0.0 {
        Ok(())
    } else {
        Err(invalid("rate_hz", rate_hz, "finite and > 0 Hz"))
    }
}

fn check_times(times: &[f64]) -> Result<()> {
    for (k, t) in times.iter().enumerate() {
        if !t.is_finite() {
            return Err(invalid(&format!("imu[{k}].t"), t, "finite"));
        }
        if k > 0 && *t <= times[k - 1] {
            return Err(invalid(
                &format!("imu[{k}].t"),
                t,
                &format!("strictly greater than imu[{}].t = {}", k - 1, times[k - 1]),
            ));
        }
    }
    Ok(())
}

fn check_samples(samples: &[ImuSample]) -> Result<()> {
    for (k, s) in samples.iter().enumerate() {
        if !s.f_b.is_finite() {
            return Err(invalid(
                &format!("imu[{k}].f_b"),
                format!("{:?}", s.f_b),
                "finite",
            ));
        }
        if !s.w_b.is_finite() {
            return Err(invalid(
                &format!("imu[{k}].w_b"),
                format!("{:?}", s.w_b),
                "finite",
            ));
        }
    }
    let times: Vec<f64> = samples.iter().map(|s| s.t).collect();
    check_times(&times)
}

fn check_dt(k: usize, dt: f64) -> Result<()> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(invalid(&format!("imu[{k}].dt"), dt, "finite and > 0 s"))
    }
}

fn check_increments(incs: &[ImuIncrement]) -> Result<()> {
    for (k, i) in incs.iter().enumerate() {
        check_dt(k, i.dt)?;
        if !i.t.is_finite() {
            return Err(invalid(&format!("imu[{k}].t"), i.t, "finite"));
        }
        if !i.dtheta.is_finite() {
            return Err(invalid(
                &format!("imu[{k}].dtheta"),
                format!("{:?}", i.dtheta),
                "finite",
            ));
        }
        if !i.dv.is_finite() {
            return Err(invalid(
                &format!("imu[{k}].dv"),
                format!("{:?}", i.dv),
                "finite",
            ));
        }
    }
    Ok(())
}
