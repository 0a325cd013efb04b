//! Training examples of the windowed network, built once from the training trajectories:
//! labelled windows (data loss) and physics pairs (physics loss).
//!
//! # Legend
//!
//! | symbol | meaning |
//! |---|---|
//! | x_k | features of the window ending at IMU sample k ([`super::features`]) |
//! | v^b_k | GT body-frame velocity at a GT epoch k: C_n^b v^n from the GT pose |
//! | a, b | the two window ends of a physics pair, b - a = round(Delta f_s) samples |
//! | C_i | training attitude C_b^n at sample i: the GT attitude of the last GT epoch at or before a, carried forward by the gyro |
//! | g^n | normal gravity (0, 0, g) in NED at the GT's latitude (Haifa without geodetic GT) |
//! | Delta v^n | sum over the pair's steps of (C_i f_i + C_i+1 f_i+1) dt / 2 + g^n dt |
//!
//! The physics residual of a pair is C_b v^b_b - C_a v^b_a - Delta v^n: the strapdown velocity
//! equation between the two window ends, with the network's velocities (Earth rate and
//! Coriolis terms are below 2e-4 m/s^2 at these speeds and are left out). Pairs sit at
//! seeded random IMU epochs, mostly between GT epochs, where the data loss has no label.

use super::config::WindowConfig;
use super::features::{theta, Increments, Scratch, WindowLayout};
use crate::data::TrajectoryData;
use crate::error::{Error, Result};
use crate::mlp::stream_rng;
use nalgebra::{Matrix3, Rotation3, Vector3};
use nav::ImuSample;
use rand::Rng;
use rayon::prelude::*;

/// Random stream of the physics-pair draws.
const STREAM_PAIRS: u64 = 11;

/// One labelled window.
#[derive(Clone, Debug, PartialEq)]
pub struct Labelled {
    /// Features.
    pub x: Vec<f64>,
    /// GT body-frame velocity [m/s].
    pub v_b: [f64; 3],
    /// Index of its trajectory in the training set.
    pub trajectory: usize,
    /// Time of its GT sample (the window's end) \[s\].
    pub t: f64,
}

/// One physics pair.
#[derive(Clone, Debug, PartialEq)]
pub struct PhysicsPair {
    /// Time of the first window end \[s\].
    pub t_a: f64,
    /// Time of the second window end \[s\].
    pub t_b: f64,
    /// Features of the window ending at a.
    pub x_a: Vec<f64>,
    /// Features of the window ending at b.
    pub x_b: Vec<f64>,
    /// Training attitude C_b^n at a, row-major.
    pub c_a: [f64; 9],
    /// Training attitude C_b^n at b, row-major.
    pub c_b: [f64; 9],
    /// Integrated specific force plus gravity between a and b, NED [m/s].
    pub dv_n: [f64; 3],
}

/// Every example of a training set.
#[derive(Clone, Debug, PartialEq)]
pub struct Examples {
    /// The feature layout (one IMU rate for the whole set).
    pub layout: WindowLayout,
    /// Labelled windows, trajectory by trajectory.
    pub labelled: Vec<Labelled>,
    /// Physics pairs.
    pub pairs: Vec<PhysicsPair>,
}

/// The IMU rate of a trajectory \[Hz\] (mean over the stream).
pub fn rate_of(imu: &[ImuSample], name: &str) -> Result<f64> {
    baselines::morpi::sample_rate(imu).map_err(|e| Error::InvalidData {
        trajectory: name.into(),
        reason: e.to_string(),
    })
}

fn row_major(m: &Matrix3<f64>) -> [f64; 9] {
    std::array::from_fn(|i| m[(i / 3, i % 3)])
}

/// Builds the examples of `training` (every GT epoch with a full window before it is
/// labelled; `pairs_per_label` pairs per label are drawn per trajectory). The windows'
/// features are computed side by side (each on its own, so the result does not depend on the
/// number of threads) from rotation increments computed once per trajectory.
///
/// # Errors
/// [`Error::InvalidData`] for trajectories at different IMU rates (more than 1 %), without a
/// single full window, or malformed; [`Error::InvalidConfig`] for a window that does not fit
/// the rate.
pub fn build(config: &WindowConfig, training: &[TrajectoryData]) -> Result<Examples> {
    let first = training.first().ok_or_else(|| Error::InvalidData {
        trajectory: "training set".into(),
        reason: "no training trajectories".into(),
    })?;
    let rate = rate_of(&first.imu, &first.name)?;
    let layout = WindowLayout::new(config, rate)?;
    let stride = ((config.physics_stride_s() * rate).round() as usize).max(1);
    let mut labelled = Vec::new();
    let mut pairs = Vec::new();
    for (n, tr) in training.iter().enumerate() {
        let r = rate_of(&tr.imu, &tr.name)?;
        if (r / rate - 1.0).abs() > 0.01 {
            return Err(Error::InvalidData {
                trajectory: tr.name.clone(),
                reason: format!(
                    "IMU rate {r:.3} Hz differs from the first training trajectory's {rate:.3} Hz"
                ),
            });
        }
        let gt_idx = tr.gt_imu_indices()?;
        let inc = Increments::of(&tr.imu, 0..tr.imu.len());
        let features =
            |k: usize, scratch: &mut Scratch| layout.features_with(&tr.imu, k, &inc, scratch);
        let ends: Vec<(usize, &nav::PoseSample)> = tr
            .gt
            .iter()
            .zip(&gt_idx)
            .filter(|(_, &k)| k >= layout.first_end())
            .map(|(g, &k)| (k, g))
            .collect();
        let mine: Vec<Labelled> = ends
            .par_iter()
            .map_init(Scratch::default, |scratch, &(k, g)| {
                let v_b = g.c_b_n.matrix().transpose() * g.v_n.vector();
                Ok(Labelled {
                    x: features(k, scratch)?,
                    v_b: [v_b.x, v_b.y, v_b.z],
                    trajectory: n,
                    t: g.t,
                })
            })
            .collect::<Result<_>>()?;
        let labels = mine.len();
        labelled.extend(mine);
        if labels == 0 {
            return Err(Error::InvalidData {
                trajectory: tr.name.clone(),
                reason: format!(
                    "no GT epoch has a full window of {} s before it",
                    config.window_s()
                ),
            });
        }
        let lo = layout.first_end().max(gt_idx[0]);
        if tr.imu.len() <= lo + stride {
            continue;
        }
        let gravity = gravity_n(tr);
        let count = (config.pairs_per_label() * labels as f64).round() as usize;
        let mut rng = stream_rng(config.seed(), STREAM_PAIRS + ((n as u64) << 8));
        let draws: Vec<(usize, usize)> = (0..count)
            .map(|_| {
                let a = rng.random_range(lo..tr.imu.len() - stride);
                (a, gt_idx.partition_point(|&k| k <= a) - 1)
            })
            .collect();
        // the training attitude is carried forward by exp(+[theta_i x])
        let forward: Vec<Matrix3<f64>> = (0..tr.imu.len() - 1)
            .into_par_iter()
            .map(|i| Rotation3::new(theta(&tr.imu, i)).into_inner())
            .collect();
        let mine: Vec<PhysicsPair> = draws
            .par_iter()
            .map_init(Scratch::default, |scratch, &(a, anchor)| {
                let (c_a, c_b, dv) = carry(
                    tr,
                    &forward,
                    (a, a + stride),
                    (gt_idx[anchor], &tr.gt[anchor]),
                    gravity,
                );
                Ok(PhysicsPair {
                    t_a: tr.imu[a].t,
                    t_b: tr.imu[a + stride].t,
                    x_a: features(a, scratch)?,
                    x_b: features(a + stride, scratch)?,
                    c_a: row_major(&c_a),
                    c_b: row_major(&c_b),
                    dv_n: [dv.x, dv.y, dv.z],
                })
            })
            .collect::<Result<_>>()?;
        pairs.extend(mine);
    }
    Ok(Examples {
        layout,
        labelled,
        pairs,
    })
}

/// g^n of a trajectory (normal gravity at the first GT sample's latitude and height).
fn gravity_n(tr: &TrajectoryData) -> Vector3<f64> {
    let geo = tr
        .gt
        .first()
        .and_then(|g| g.geodetic)
        .unwrap_or_else(nav::Geodetic::haifa);
    Vector3::new(0.0, 0.0, nav::earth::normal_gravity(geo.lat, geo.height))
}

/// The training attitude at a and at b and the velocity change between them: the GT
/// attitude at sample k0 carried forward by the increments `forward` (exp(+[theta_i x])).
fn carry(
    tr: &TrajectoryData,
    forward: &[Matrix3<f64>],
    (a, b): (usize, usize),
    (k0, gt0): (usize, &nav::PoseSample),
    gravity: Vector3<f64>,
) -> (Matrix3<f64>, Matrix3<f64>, Vector3<f64>) {
    let imu = &tr.imu;
    let mut c = gt0.c_b_n.matrix();
    for m in &forward[k0..a] {
        // the product as first written (`c * R`), so the attitudes keep their bits
        #[allow(clippy::assign_op_pattern)]
        {
            c = c * *m;
        }
    }
    let c_a = c;
    let mut dv = Vector3::zeros();
    for i in a..b {
        let dt = imu[i + 1].t - imu[i].t;
        let next = c * forward[i];
        dv += 0.5 * (c * imu[i].f_b.vector() + next * imu[i + 1].f_b.vector()) * dt + gravity * dt;
        c = next;
    }
    (c_a, c, dv)
}
