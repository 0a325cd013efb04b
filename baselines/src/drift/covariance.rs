//! What the two path references share: the checks of a path and of the inputs, the
//! propagation of a covariance over one interval, and the sampling of the 1-sigma curve at
//! evenly spaced times.

use super::DriftInputs;
use crate::error::{Error, Result};
use nalgebra::SMatrix;
use nav::validate::{self, InvalidParameter};

/// At least two path samples and two output points, and strictly increasing times.
pub(super) fn check_path(times: &[f64], points: usize) -> Result<()> {
    if times.len() < 2 || points < 2 {
        return Err(Error::InvalidParameter(InvalidParameter::new(
            "drift.path",
            format!("{} samples, {points} points", times.len()),
            "at least two samples and two points",
        )));
    }
    if let Some(i) = times
        .windows(2)
        .position(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
    {
        return Err(Error::InvalidParameter(InvalidParameter::new(
            "drift.path.t",
            format!("sample {}: t = {} after {}", i + 1, times[i + 1], times[i]),
            "strictly increasing times",
        )));
    }
    Ok(())
}

/// The error magnitudes must be finite; their signs do not matter (they enter squared).
pub(super) fn check_inputs(inputs: &DriftInputs) -> Result<()> {
    for (name, v) in [
        ("drift.accel_noise_density", inputs.accel_noise_density),
        ("drift.accel_bias", inputs.accel_bias.abs()),
        ("drift.gyro_noise_density", inputs.gyro_noise_density),
        ("drift.gyro_bias", inputs.gyro_bias.abs()),
        ("drift.tilt", inputs.tilt.abs()),
        (
            "drift.initial_velocity_error",
            inputs.initial_velocity_error.abs(),
        ),
        ("drift.gravity", inputs.gravity.abs()),
    ] {
        validate::non_negative(name, v)?;
    }
    Ok(())
}

/// P over an interval `h` with the continuous system matrix `f` and noise covariance `q`:
/// Phi P Phi^T + Q_d with Phi = I + F h + (F h)^2 / 2 and
/// Q_d = Q h + (F Q + Q F^T) h^2 / 2 + F Q F^T h^3 / 3.
pub(super) fn propagate<const N: usize>(
    p: &SMatrix<f64, N, N>,
    f: &SMatrix<f64, N, N>,
    q: &SMatrix<f64, N, N>,
    h: f64,
) -> SMatrix<f64, N, N> {
    let fh = f * h;
    let phi = SMatrix::<f64, N, N>::identity() + fh + fh * fh * 0.5;
    let fq = f * q;
    let q_d =
        q * h + (fq + fq.transpose()) * (0.5 * h * h) + fq * f.transpose() * (h * h * h / 3.0);
    phi * p * phi.transpose() + q_d
}

/// The 1-sigma curve at `points` evenly spaced times over [t0, t0 + span]: each is recorded
/// from the first propagated epoch at or past it.
pub(super) struct Sampler {
    t0: f64,
    span: f64,
    points: usize,
    out: Vec<(f64, f64)>,
}

impl Sampler {
    pub(super) fn new(t0: f64, span: f64, points: usize) -> Self {
        Self {
            t0,
            span,
            points,
            out: Vec::with_capacity(points),
        }
    }

    /// Records `sigma` at epoch `t` for every output time it reaches.
    pub(super) fn record(&mut self, t: f64, sigma: f64) {
        while self.out.len() < self.points
            && t - self.t0 >= self.span * self.out.len() as f64 / (self.points - 1) as f64 - 1e-9
        {
            self.out.push((t - self.t0, sigma));
        }
    }

    /// (t relative to t0 \[s\], sigma \[m\]).
    pub(super) fn finish(self) -> Vec<(f64, f64)> {
        self.out
    }
}
