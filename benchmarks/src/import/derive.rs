//! GT velocity and attitude derived from a reference that gives positions only.
//!
//! | symbol | meaning |
//! |---|---|
//! | p_j, t_j | reference positions (NED) and times on the IMU clock |
//! | v_j | velocity, central differences (p_{j+1} - p_{j-1}) / (t_{j+1} - t_{j-1}) |
//! | chi_j | course over ground atan2(v_E, v_N), defined where \|v_j\| >= `moving_speed_mps` |
//! | phi, theta | roll and pitch of the static window (level of its mean specific force) |
//! | Psi(t) | the yaw rate about the vertical (gyro bias removed) integrated from the first IMU sample |
//! | w_j | weight of epoch j in the initial heading: its horizontal speed |
//!
//! - Velocity: v_j, one-sided at the ends.
//! - Roll and pitch: phi and theta of the static window ([`super::statics`]), constant over
//!   the recording (a level vehicle on a flat road); without a static window, the mean
//!   specific force of the whole log (the mean acceleration of a ground vehicle over a run is
//!   small beside gravity), which the dataset entry says.
//! - Initial heading: the circular mean of chi_j - Psi(t_j) over the moving epochs of the
//!   first `yaw_distance_m` of motion, weighted by w_j:
//!   psi_0 = atan2(sum w_j sin(chi_j - Psi_j), sum w_j cos(chi_j - Psi_j)); until those metres
//!   are covered, yaw(t) = psi_0 + Psi(t). Averaging course minus gyro heading holds on a
//!   platform that turns all the time (a snake gait), where the course of the first metres
//!   alone is not the heading at any one epoch.
//! - Later epochs: yaw_j = chi_j while moving, which assumes no sideslip (the body's forward
//!   axis along the velocity: true of a wheeled vehicle off the limits of grip, not of a
//!   drifting car, a boat in a current or a walking person); while slow, the gyro carries the
//!   heading from the last moving epoch: yaw_j = yaw_m + Psi(t_j) - Psi(t_m).
//!
//! The gyro heading ignores the Earth rate (at most 15 deg/h), so it suits short recordings.

use super::kinematics::{vertical_rate, wrap};
use anyhow::{bail, Result};
use nav::{Euler, ImuSample, PoseSample, Vec3};

/// Settings of the derivation (the map's optional `[derive]` table).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeriveSpec {
    /// Speed above which the platform moves and its course is its heading [m/s].
    #[serde(default = "default_moving_speed")]
    pub moving_speed_mps: f64,
    /// Distance of motion over which the initial heading is averaged \[m\].
    #[serde(default = "default_yaw_distance")]
    pub yaw_distance_m: f64,
}

fn default_moving_speed() -> f64 {
    0.3
}
fn default_yaw_distance() -> f64 {
    10.0
}

impl Default for DeriveSpec {
    fn default() -> Self {
        Self {
            moving_speed_mps: default_moving_speed(),
            yaw_distance_m: default_yaw_distance(),
        }
    }
}

impl DeriveSpec {
    /// Range checks.
    ///
    /// # Errors
    /// A value that is not finite and > 0, naming the field.
    pub fn check(&self) -> Result<()> {
        for (f, v) in [
            ("derive.moving_speed_mps", self.moving_speed_mps),
            ("derive.yaw_distance_m", self.yaw_distance_m),
        ] {
            if !(v.is_finite() && v > 0.0) {
                bail!("{f} = {v}: allowed values are finite and > 0");
            }
        }
        Ok(())
    }
}

/// The first epoch whose speed reaches `moving_speed` (the motion's start), if any.
pub fn motion_start(v: &[Vec3<nav::Nav>], t: &[f64], moving_speed: f64) -> Option<f64> {
    v.iter()
        .position(|v| v.x().hypot(v.y()) >= moving_speed)
        .map(|j| t[j])
}

/// Roll and pitch from a mean specific force at rest f (body FRD; f^b = -C_n^b g):
/// roll = atan2(-f_y, -f_z), pitch = atan2(f_x, sqrt(f_y^2 + f_z^2)).
pub fn level_from(f: [f64; 3]) -> (f64, f64) {
    ((-f[1]).atan2(-f[2]), f[0].atan2(f[1].hypot(f[2])))
}

/// Roll and pitch from the mean specific force of samples ([`level_from`]).
pub fn level_of(imu: &[ImuSample]) -> (f64, f64) {
    let n = imu.len().max(1) as f64;
    let f = imu
        .iter()
        .fold(Vec3::<nav::Body>::new(0.0, 0.0, 0.0), |a, s| a + s.f_b)
        * (1.0 / n);
    level_from(f.to_array())
}

/// The derived attitudes and how the initial heading came out.
#[derive(Debug, Clone, PartialEq)]
pub struct Attitudes {
    /// One attitude per reference epoch.
    pub euler: Vec<Euler>,
    /// psi_0 + Psi at the first reference epoch \[rad\].
    pub initial_yaw: f64,
    /// Moving epochs in the initial heading's circular mean.
    pub heading_epochs: usize,
    /// Mean resultant length of the circular mean (1: every epoch agrees).
    pub heading_agreement: f64,
}

/// Roll, pitch and the yaw at every reference epoch, as the module doc says; `level` is the
/// roll and pitch to use, `imu` has its gyro bias removed.
///
/// # Errors
/// A reference that never moves faster than `moving_speed_mps`.
pub fn attitudes(
    spec: &DeriveSpec,
    level: (f64, f64),
    imu: &[ImuSample],
    p: &[Vec3<nav::Nav>],
    v: &[Vec3<nav::Nav>],
    t: &[f64],
) -> Result<Attitudes> {
    let (roll, pitch) = level;
    let rate = vertical_rate(imu, roll, pitch, [0.0; 3]);
    let mut psi = Vec::with_capacity(imu.len());
    let mut acc = 0.0;
    for k in 0..imu.len() {
        if k > 0 {
            acc += 0.5 * (rate[k] + rate[k - 1]) * (imu[k].t - imu[k - 1].t);
        }
        psi.push(acc);
    }
    let psi_at = |time: f64| -> f64 {
        let n = imu.len();
        let hi = imu.partition_point(|s| s.t <= time).clamp(1, n - 1);
        let (a, b) = (hi - 1, hi);
        let s = ((time - imu[a].t) / (imu[b].t - imu[a].t)).clamp(0.0, 1.0);
        psi[a] + (psi[b] - psi[a]) * s
    };
    let speed: Vec<f64> = v.iter().map(|v| v.x().hypot(v.y())).collect();
    let moving = |j: usize| speed[j] >= spec.moving_speed_mps;
    let Some(first) = (0..t.len()).find(|&j| moving(j)) else {
        bail!(
            "the reference never moves faster than derive.moving_speed_mps = {} m/s: no course to take the heading from",
            spec.moving_speed_mps
        );
    };
    // the moving epochs of the first yaw_distance_m of motion
    let mut travelled = 0.0;
    let mut end = first;
    let (mut s, mut c, mut w_sum, mut used) = (0.0, 0.0, 0.0, 0);
    for j in first..t.len() {
        if j > first {
            let d = p[j] - p[j - 1];
            travelled += d.x().hypot(d.y());
        }
        if moving(j) {
            let chi = v[j].y().atan2(v[j].x());
            let d = chi - psi_at(t[j]);
            s += speed[j] * d.sin();
            c += speed[j] * d.cos();
            w_sum += speed[j];
            used += 1;
        }
        end = j;
        if travelled >= spec.yaw_distance_m {
            break;
        }
    }
    let psi0 = s.atan2(c);
    let agreement = if w_sum > 0.0 { s.hypot(c) / w_sum } else { 0.0 };
    let mut euler = Vec::with_capacity(t.len());
    let mut last: Option<(f64, f64)> = None; // (yaw, Psi) at the last moving epoch
    for j in 0..t.len() {
        let psi_j = psi_at(t[j]);
        let yaw = if j <= end {
            psi0 + psi_j
        } else if moving(j) {
            v[j].y().atan2(v[j].x())
        } else {
            match last {
                Some((y, ps)) => y + psi_j - ps,
                None => psi0 + psi_j,
            }
        };
        if j == end || (j > end && moving(j)) {
            last = Some((yaw, psi_j));
        }
        euler.push(Euler::new(roll, pitch, wrap(yaw)));
    }
    Ok(Attitudes {
        initial_yaw: euler[0].yaw,
        euler,
        heading_epochs: used,
        heading_agreement: agreement,
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::import::kinematics::velocities;

    /// A platform that weaves about a mean heading of 40 deg at 1 m/s (yaw = 40 deg + 30 deg
    /// sin(2 t)): the course of its first metres is not its heading at any one epoch, the
    /// circular mean of course minus gyro heading is.
    #[test]
    fn a_weaving_platform_gets_its_initial_heading_from_the_circular_mean() {
        let fs = 100.0;
        let yaw = |t: f64| 40f64.to_radians() + 30f64.to_radians() * (2.0 * t).sin();
        let yaw_rate = |t: f64| 60f64.to_radians() * (2.0 * t).cos();
        let imu: Vec<ImuSample> = (0..2000)
            .map(|k| {
                let t = k as f64 / fs;
                ImuSample {
                    t,
                    f_b: Vec3::new(0.0, 0.0, -9.8),
                    w_b: Vec3::new(0.0, 0.0, yaw_rate(t)),
                }
            })
            .collect();
        let (mut n, mut e) = (0.0, 0.0);
        let (mut t_ref, mut p) = (Vec::new(), Vec::new());
        for k in 0..2000 {
            let t = k as f64 / fs;
            if k % 10 == 0 {
                t_ref.push(t);
                p.push(Vec3::<nav::Nav>::new(n, e, 0.0));
            }
            n += yaw(t).cos() / fs;
            e += yaw(t).sin() / fs;
        }
        let v = velocities(&p, &t_ref);
        let a = attitudes(&DeriveSpec::default(), (0.0, 0.0), &imu, &p, &v, &t_ref).unwrap();
        let err = wrap(a.initial_yaw - yaw(0.0)).to_degrees();
        assert!(err.abs() < 1.0, "initial yaw off by {err} deg");
        // the old rule (course of the first 2 m) would be off by about the weave's amplitude
        let j = p.iter().position(|q| q.x().hypot(q.y()) >= 2.0).unwrap();
        let course = p[j].y().atan2(p[j].x());
        assert!(wrap(course - yaw(0.0)).to_degrees().abs() > 5.0);
    }
}
