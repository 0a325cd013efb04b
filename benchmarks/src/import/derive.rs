//! GT velocity and attitude derived from a reference that gives positions only.
//!
//! | symbol | meaning |
//! |---|---|
//! | p_k, t_k | reference positions (NED) and times |
//! | f^b | mean specific force over the static window at the start (body FRD) |
//! | Psi(t) | the z-gyro integrated from the first IMU sample (trapezoid) |
//!
//! - Velocity: central differences (p_{k+1} - p_{k-1}) / (t_{k+1} - t_{k-1}), one-sided at the
//!   ends.
//! - Roll and pitch: from f^b at rest (f^b = -C_n^b g): roll = atan2(-f_y, -f_z),
//!   pitch = atan2(f_x, sqrt(f_y^2 + f_z^2)); constant over the recording (a level vehicle).
//! - Yaw: the course over ground of the first `yaw_distance_m` of motion, psi_0 =
//!   atan2(dE, dN), taken as the heading half-way along (no sideslip, no turn in those metres),
//!   then yaw(t) = psi_0 + Psi(t) - Psi(t_half): the gyro carries the heading from there. It
//!   drifts with the gyro's z bias (and ignores the Earth rate), so it suits short recordings.

use anyhow::{bail, Result};
use nav::{Euler, ImuSample, PoseSample, Vec3};

/// Settings of the derivation (the map's optional `[derive]` table).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeriveSpec {
    /// Length of the static window at the start \[s\].
    #[serde(default = "default_static")]
    pub static_s: f64,
    /// Distance over which the initial course is measured \[m\].
    #[serde(default = "default_yaw_distance")]
    pub yaw_distance_m: f64,
}

fn default_static() -> f64 {
    2.0
}
fn default_yaw_distance() -> f64 {
    2.0
}

impl Default for DeriveSpec {
    fn default() -> Self {
        Self {
            static_s: default_static(),
            yaw_distance_m: default_yaw_distance(),
        }
    }
}

/// Velocities by differencing.
pub fn velocities(p: &[Vec3<nav::Nav>], t: &[f64]) -> Vec<Vec3<nav::Nav>> {
    let n = p.len();
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            if a == b {
                Vec3::new(0.0, 0.0, 0.0)
            } else {
                (p[b] - p[a]) * (1.0 / (t[b] - t[a]))
            }
        })
        .collect()
}

/// Roll, pitch and the yaw at every reference epoch, as [`DeriveSpec`] describes.
///
/// # Errors
/// No IMU samples in the static window, or a reference that never moves `yaw_distance_m`.
pub fn attitudes(
    spec: &DeriveSpec,
    imu: &[ImuSample],
    p: &[Vec3<nav::Nav>],
    t: &[f64],
) -> Result<Vec<Euler>> {
    let t0 = imu.first().map_or(0.0, |s| s.t);
    let window: Vec<&ImuSample> = imu.iter().filter(|s| s.t <= t0 + spec.static_s).collect();
    if window.is_empty() {
        bail!(
            "no IMU sample in the first {} s (derive.static_s) to level from",
            spec.static_s
        );
    }
    let f = window
        .iter()
        .fold(Vec3::new(0.0, 0.0, 0.0), |a, s| a + s.f_b)
        * (1.0 / window.len() as f64);
    let roll = (-f.y()).atan2(-f.z());
    let pitch = f.x().atan2(f.y().hypot(f.z()));
    // the integrated z-gyro at every IMU sample
    let mut psi = Vec::with_capacity(imu.len());
    let mut acc = 0.0;
    for (k, s) in imu.iter().enumerate() {
        if k > 0 {
            acc += 0.5 * (s.w_b.z() + imu[k - 1].w_b.z()) * (s.t - imu[k - 1].t);
        }
        psi.push(acc);
    }
    let psi_at = |time: f64| -> f64 {
        let i = imu.partition_point(|s| s.t < time).min(imu.len() - 1);
        psi[i]
    };
    let Some(end) = p.iter().position(|q| {
        let d = *q - p[0];
        d.x().hypot(d.y()) >= spec.yaw_distance_m
    }) else {
        bail!(
            "the reference never moves {} m horizontally (derive.yaw_distance_m): no initial course",
            spec.yaw_distance_m
        );
    };
    let d = p[end] - p[0];
    let psi0 = d.y().atan2(d.x());
    // the time half-way along the first metres
    let half = p
        .iter()
        .position(|q| {
            let e = *q - p[0];
            e.x().hypot(e.y()) >= 0.5 * spec.yaw_distance_m
        })
        .unwrap_or(end);
    let psi_half = psi_at(t[half]);
    Ok(t.iter()
        .map(|&tk| Euler::new(roll, pitch, psi0 + psi_at(tk) - psi_half))
        .collect())
}

/// Poses from positions, velocities and attitudes.
pub fn poses(
    t: &[f64],
    p: &[Vec3<nav::Nav>],
    v: &[Vec3<nav::Nav>],
    e: &[Euler],
    geodetic: Option<&[nav::Geodetic]>,
) -> Vec<PoseSample> {
    (0..t.len())
        .map(|k| PoseSample {
            t: t[k],
            p_n: p[k],
            v_n: v[k],
            c_b_n: e[k].to_rotation(),
            geodetic: geodetic.map(|g| g[k]),
        })
        .collect()
}
