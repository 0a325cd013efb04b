//! The tensor column layout of both networks and their normalisation: the one place where
//! navigation quantities (f64, SI) become network rows (normalised, f32) and back.
//!
//! | kind | input u | output y |
//! |---|---|---|
//! | [`ModelKind::Pidr`] | t, f_x, f_y, f_z, w_x, w_y, w_z | N, E, D, v_N, v_E, v_D, roll, pitch, yaw |
//! | [`ModelKind::MorpiPinn`] | t, f_x, f_y, w_z | N, E, yaw, v_N, v_E |
//!
//! `t` is the time since the trajectory's first IMU sample \[s\]; f [m/s^2] and w [rad/s] are the
//! IMU's body-frame specific force and angular rate; positions are metres from the local origin,
//! Euler angles ZYX \[rad\]. Every column is normalised as (x - mean) / std with statistics of the
//! training set only (angles after unwrapping each GT series), std floored at the `MIN_STD_*`
//! constants so constant columns (depth of a ground robot) stay finite.
//!
//! The physics residuals are divided by [`ResidualScales`] so that the position (m/s), velocity
//! (m/s^2) and attitude (1/s) residuals enter the loss as dimensionless numbers of comparable
//! size: RMS training velocity, RMS deviation of the specific force from its mean, RMS angular
//! rate (each floored).

use crate::data::TrajectoryData;
use crate::error::{Error, Result};
use candle_core::{DType, Device, Tensor};
use nav::{Euler, ImuSample, PoseSample, Vec3};
use serde::{Deserialize, Serialize};

/// Floor of the time-column std \[s\].
pub const MIN_STD_TIME_S: f64 = 1.0;
/// Floor of a specific-force column std [m/s^2] (about 0.1 mg).
pub const MIN_STD_SPECIFIC_FORCE: f64 = 1e-3;
/// Floor of an angular-rate column std [rad/s] (about 20 deg/h).
pub const MIN_STD_ANGULAR_RATE: f64 = 1e-4;
/// Floor of a position column std \[m\].
pub const MIN_STD_POSITION_M: f64 = 1e-2;
/// Floor of a velocity column std [m/s].
pub const MIN_STD_VELOCITY: f64 = 1e-3;
/// Floor of an Euler-angle column std \[rad\].
pub const MIN_STD_ANGLE: f64 = 1e-3;
/// Floor of the velocity residual scale [m/s].
pub const MIN_SCALE_VELOCITY: f64 = 1e-2;
/// Floor of the acceleration residual scale [m/s^2] (about 1 mg).
pub const MIN_SCALE_ACCELERATION: f64 = 1e-2;
/// Floor of the angular-rate residual scale [rad/s].
pub const MIN_SCALE_ANGULAR_RATE: f64 = 1e-3;

/// Which network: the paper's 3D PiDR or the planar MoRPI-PINN re-derivation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ModelKind {
    /// PiDR: 7 inputs, 9 outputs, full 3D strapdown residuals (flat earth).
    Pidr,
    /// MoRPI-PINN, re-derived here from its description (its internals are not public): the
    /// planar counterpart with 4 inputs, 5 outputs and planar INS residuals.
    MorpiPinn,
}

/// Physical quantity of an output column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Quantity {
    /// Position \[m\].
    Position,
    /// Velocity [m/s].
    Velocity,
    /// Euler angle \[rad\] (differences are wrapped).
    Angle,
}

/// Column indices of the PiDR output.
pub mod pidr_out {
    /// North, east, down position.
    pub const P: usize = 0;
    /// North, east, down velocity.
    pub const V: usize = 3;
    /// Roll, pitch, yaw.
    pub const ETA: usize = 6;
}

/// Column indices of the MoRPI-PINN output.
pub mod morpi_out {
    /// North position.
    pub const NORTH: usize = 0;
    /// East position.
    pub const EAST: usize = 1;
    /// Yaw.
    pub const YAW: usize = 2;
    /// North velocity.
    pub const V_NORTH: usize = 3;
    /// East velocity.
    pub const V_EAST: usize = 4;
}

/// Column index of time in every input row.
pub const TIME_COLUMN: usize = 0;

impl ModelKind {
    /// Name used in tables and figures.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Pidr => "PiDR",
            Self::MorpiPinn => "MoRPI-PINN (re-derivation)",
        }
    }
    /// Number of input columns.
    pub fn input_dim(&self) -> usize {
        match self {
            Self::Pidr => 7,
            Self::MorpiPinn => 4,
        }
    }
    /// Number of output columns.
    pub fn output_dim(&self) -> usize {
        match self {
            Self::Pidr => 9,
            Self::MorpiPinn => 5,
        }
    }
    /// Number of IMU columns the physics residual reads per collocation row.
    pub fn imu_dim(&self) -> usize {
        self.input_dim() - 1
    }
    /// Quantity of every output column.
    pub fn output_quantities(&self) -> &'static [Quantity] {
        use Quantity::*;
        match self {
            Self::Pidr => &[
                Position, Position, Position, Velocity, Velocity, Velocity, Angle, Angle, Angle,
            ],
            Self::MorpiPinn => &[Position, Position, Angle, Velocity, Velocity],
        }
    }
    /// The input row of one IMU sample at time `t_rel` since the trajectory start (f64, SI).
    pub fn input_row(&self, t_rel: f64, s: &ImuSample) -> Vec<f64> {
        let (f, w) = (s.f_b, s.w_b);
        match self {
            Self::Pidr => vec![t_rel, f.x(), f.y(), f.z(), w.x(), w.y(), w.z()],
            Self::MorpiPinn => vec![t_rel, f.x(), f.y(), w.z()],
        }
    }
    /// The IMU columns (input row without time) read by the physics residual.
    pub fn imu_row(&self, s: &ImuSample) -> Vec<f64> {
        let mut r = self.input_row(0.0, s);
        r.remove(TIME_COLUMN);
        r
    }
    /// Output rows of a GT series (flat, row-major), angles unwrapped along the series.
    pub fn output_rows(&self, gt: &[PoseSample]) -> Vec<f64> {
        let mut out = Vec::with_capacity(gt.len() * self.output_dim());
        let mut prev: Option<[f64; 3]> = None;
        for g in gt {
            let e = g.euler();
            let mut a = [e.roll, e.pitch, e.yaw];
            if let Some(p) = prev {
                a[0] = p[0] + nav::wrap_angle(a[0] - p[0]);
                a[2] = p[2] + nav::wrap_angle(a[2] - p[2]);
            }
            prev = Some(a);
            let (p, v) = (g.p_n, g.v_n);
            match self {
                Self::Pidr => out.extend_from_slice(&[
                    p.x(),
                    p.y(),
                    p.z(),
                    v.x(),
                    v.y(),
                    v.z(),
                    a[0],
                    a[1],
                    a[2],
                ]),
                Self::MorpiPinn => out.extend_from_slice(&[p.x(), p.y(), a[2], v.x(), v.y()]),
            }
        }
        out
    }
    /// The pose of one (de-normalised, f64) output row at time `t`.
    pub fn pose_from_output(&self, t: f64, y: &[f64]) -> PoseSample {
        match self {
            Self::Pidr => PoseSample {
                t,
                p_n: Vec3::new(y[0], y[1], y[2]),
                v_n: Vec3::new(y[3], y[4], y[5]),
                c_b_n: Euler::new(y[6], y[7], y[8]).to_rotation(),
                geodetic: None,
            },
            Self::MorpiPinn => PoseSample {
                t,
                p_n: Vec3::new(y[morpi_out::NORTH], y[morpi_out::EAST], 0.0),
                v_n: Vec3::new(y[morpi_out::V_NORTH], y[morpi_out::V_EAST], 0.0),
                c_b_n: Euler::new(0.0, 0.0, y[morpi_out::YAW]).to_rotation(),
                geodetic: None,
            },
        }
    }
    fn input_floors(&self) -> Vec<f64> {
        let (a, w) = (MIN_STD_SPECIFIC_FORCE, MIN_STD_ANGULAR_RATE);
        match self {
            Self::Pidr => vec![MIN_STD_TIME_S, a, a, a, w, w, w],
            Self::MorpiPinn => vec![MIN_STD_TIME_S, a, a, w],
        }
    }
    fn is_gyro_input(&self, col: usize) -> bool {
        match self {
            Self::Pidr => col >= 4,
            Self::MorpiPinn => col == 3,
        }
    }
}

/// Scales dividing the physics residuals (stored with the model).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ResidualScales {
    /// Divides the position residual dp/dt - v [m/s].
    pub velocity_m_per_s: f64,
    /// Divides the velocity residual dv/dt - (C f + g) [m/s^2].
    pub acceleration_m_per_s2: f64,
    /// Divides the attitude residual [rad/s].
    pub angular_rate_rad_per_s: f64,
}

/// Column statistics of a training set, stored with the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normalisation {
    /// The network these statistics belong to.
    pub kind: ModelKind,
    /// Mean of every input column.
    pub input_mean: Vec<f64>,
    /// Std of every input column (floored).
    pub input_std: Vec<f64>,
    /// Mean of every output column.
    pub output_mean: Vec<f64>,
    /// Std of every output column (floored).
    pub output_std: Vec<f64>,
    /// Physics residual scales.
    pub residual_scales: ResidualScales,
    /// Input columns the network does not see (held at zero after normalisation; see
    /// [`crate::InputSet`]).
    #[serde(default)]
    pub masked_inputs: Vec<usize>,
}

fn mean_std(rows: &[f64], dim: usize, col: usize) -> (f64, f64) {
    let n = (rows.len() / dim) as f64;
    let mean = rows.iter().skip(col).step_by(dim).sum::<f64>() / n;
    let var = rows
        .iter()
        .skip(col)
        .step_by(dim)
        .map(|x| (x - mean) * (x - mean))
        .sum::<f64>()
        / n;
    (mean, var.sqrt())
}

impl Normalisation {
    /// Statistics of the IMU streams and ground truth of `training` (only).
    ///
    /// # Errors
    /// [`Error::InvalidData`] if the set has no IMU samples or fewer than two GT samples in all.
    pub fn fit(kind: ModelKind, training: &[TrajectoryData]) -> Result<Self> {
        let din = kind.input_dim();
        let dout = kind.output_dim();
        let mut inputs = Vec::new();
        let mut outputs = Vec::new();
        for tr in training {
            let t0 = tr.imu.first().map_or(0.0, |s| s.t);
            for s in &tr.imu {
                inputs.extend(kind.input_row(s.t - t0, s));
            }
            outputs.extend(kind.output_rows(&tr.gt));
        }
        let names = || {
            training
                .iter()
                .map(|t| t.name.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        };
        if inputs.is_empty() || outputs.len() < 2 * dout {
            return Err(Error::InvalidData {
                trajectory: names(),
                reason: "the training set needs IMU samples and at least two GT samples".into(),
            });
        }
        let floors = kind.input_floors();
        let (mut input_mean, mut input_std) = (Vec::new(), Vec::new());
        let (mut accel_ss, mut accel_n, mut gyro_ss, mut gyro_n) = (0.0, 0.0, 0.0, 0.0);
        for (c, floor) in floors.iter().enumerate() {
            let (m, s) = mean_std(&inputs, din, c);
            input_mean.push(m);
            input_std.push(s.max(*floor));
            if c == TIME_COLUMN {
                continue;
            }
            if kind.is_gyro_input(c) {
                let rms2 = inputs
                    .iter()
                    .skip(c)
                    .step_by(din)
                    .map(|x| x * x)
                    .sum::<f64>();
                gyro_ss += rms2;
                gyro_n += (inputs.len() / din) as f64;
            } else {
                accel_ss += s * s * (inputs.len() / din) as f64;
                accel_n += (inputs.len() / din) as f64;
            }
        }
        let (mut output_mean, mut output_std) = (Vec::new(), Vec::new());
        let (mut vel_ss, mut vel_n) = (0.0, 0.0);
        for (c, q) in kind.output_quantities().iter().enumerate() {
            let (m, s) = mean_std(&outputs, dout, c);
            let floor = match q {
                Quantity::Position => MIN_STD_POSITION_M,
                Quantity::Velocity => {
                    vel_ss += outputs
                        .iter()
                        .skip(c)
                        .step_by(dout)
                        .map(|x| x * x)
                        .sum::<f64>();
                    vel_n += (outputs.len() / dout) as f64;
                    MIN_STD_VELOCITY
                }
                Quantity::Angle => MIN_STD_ANGLE,
            };
            output_mean.push(m);
            output_std.push(s.max(floor));
        }
        Ok(Self {
            masked_inputs: Vec::new(),
            kind,
            input_mean,
            input_std,
            output_mean,
            output_std,
            residual_scales: ResidualScales {
                velocity_m_per_s: (vel_ss / vel_n).sqrt().max(MIN_SCALE_VELOCITY),
                acceleration_m_per_s2: (accel_ss / accel_n).sqrt().max(MIN_SCALE_ACCELERATION),
                angular_rate_rad_per_s: (gyro_ss / gyro_n).sqrt().max(MIN_SCALE_ANGULAR_RATE),
            },
        })
    }

    /// These statistics for a network that sees only `inputs`.
    pub fn with_inputs(mut self, inputs: crate::InputSet) -> Self {
        self.masked_inputs = inputs.masked_columns(self.kind.input_dim());
        self
    }

    /// d(t_normalised)/dt [1/s]: the factor the time tangent starts with (0 when the network
    /// does not see time: its output then does not depend on it).
    pub fn time_scale(&self) -> f64 {
        if self.masked_inputs.contains(&TIME_COLUMN) {
            0.0
        } else {
            1.0 / self.input_std[TIME_COLUMN]
        }
    }

    /// Normalises input rows in place (flat, row-major); masked columns become 0.
    pub fn normalise_inputs(&self, rows: &mut [f64]) {
        let d = self.input_mean.len();
        for (i, x) in rows.iter_mut().enumerate() {
            let c = i % d;
            *x = if self.masked_inputs.contains(&c) {
                0.0
            } else {
                (*x - self.input_mean[c]) / self.input_std[c]
            };
        }
    }

    /// Normalises output rows in place (flat, row-major).
    pub fn normalise_outputs(&self, rows: &mut [f64]) {
        let d = self.output_mean.len();
        for (i, x) in rows.iter_mut().enumerate() {
            let c = i % d;
            *x = (*x - self.output_mean[c]) / self.output_std[c];
        }
    }

    /// De-normalises output rows of the network (flat, row-major) to SI f64.
    pub fn denormalise_outputs(&self, rows: &[f64]) -> Vec<f64> {
        let d = self.output_mean.len();
        rows.iter()
            .enumerate()
            .map(|(i, &y)| y * self.output_std[i % d] + self.output_mean[i % d])
            .collect()
    }

    /// Output std as a (1, out) tensor: y = y_n * std + mean, dy/dt = dy_n/dt * std.
    ///
    /// # Errors
    /// Candle errors only.
    pub fn output_std_tensor(&self, dtype: DType, device: &Device) -> candle_core::Result<Tensor> {
        to_network(&self.output_std, (1, self.output_std.len()), dtype, device)
    }

    /// Output mean as a (1, out) tensor.
    ///
    /// # Errors
    /// Candle errors only.
    pub fn output_mean_tensor(&self, dtype: DType, device: &Device) -> candle_core::Result<Tensor> {
        to_network(
            &self.output_mean,
            (1, self.output_mean.len()),
            dtype,
            device,
        )
    }

    /// Checks that the statistics have the shape of `kind` and are finite and positive.
    ///
    /// # Errors
    /// A description of the first inconsistency.
    pub fn check(&self) -> std::result::Result<(), String> {
        let k = self.kind;
        if self.input_mean.len() != k.input_dim() || self.input_std.len() != k.input_dim() {
            return Err(format!(
                "input statistics do not have {} columns",
                k.input_dim()
            ));
        }
        if self.output_mean.len() != k.output_dim() || self.output_std.len() != k.output_dim() {
            return Err(format!(
                "output statistics do not have {} columns",
                k.output_dim()
            ));
        }
        if let Some(c) = self.masked_inputs.iter().find(|c| **c >= k.input_dim()) {
            return Err(format!(
                "masked input column {c} is not below {}",
                k.input_dim()
            ));
        }
        let s = &self.residual_scales;
        let all = self.input_std.iter().chain(&self.output_std).chain([
            &s.velocity_m_per_s,
            &s.acceleration_m_per_s2,
            &s.angular_rate_rad_per_s,
        ]);
        if !all.clone().all(|x| x.is_finite() && *x > 0.0)
            || !self
                .input_mean
                .iter()
                .chain(&self.output_mean)
                .all(|x| x.is_finite())
        {
            return Err("statistics are not finite and positive".into());
        }
        Ok(())
    }
}

/// The cast from navigation numbers (f64) to network numbers: builds a tensor of `dtype`
/// (f32 in training and inference; f64 only in gradient checks) from f64 values.
///
/// # Errors
/// Candle errors (shape mismatch, unsupported dtype).
pub fn to_network<S: Into<candle_core::Shape>>(
    values: &[f64],
    shape: S,
    dtype: DType,
    device: &Device,
) -> candle_core::Result<Tensor> {
    match dtype {
        DType::F32 => {
            let v: Vec<f32> = values.iter().map(|&x| x as f32).collect();
            Tensor::from_vec(v, shape, device)
        }
        DType::F64 => Tensor::from_vec(values.to_vec(), shape, device),
        other => Err(candle_core::Error::UnsupportedDTypeForOp(
            other,
            "pidr network",
        )),
    }
}

/// The cast back: a network tensor as f64 values (row-major).
///
/// # Errors
/// Candle errors.
pub fn from_network(t: &Tensor) -> candle_core::Result<Vec<f64>> {
    t.flatten_all()?.to_dtype(DType::F64)?.to_vec1::<f64>()
}

/// The cast of one row to network numbers (f32), for single-row inference.
pub fn to_network_row(values: &[f64]) -> Vec<f32> {
    values.iter().map(|&x| x as f32).collect()
}

/// The cast of one network row back to f64.
pub fn from_network_row(values: &[f32]) -> Vec<f64> {
    values.iter().map(|&x| f64::from(x)).collect()
}
