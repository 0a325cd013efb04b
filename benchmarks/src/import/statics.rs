//! The static window of an IMU log: where the platform stands still (an idling engine counts
//! as still), the gyro bias measured there, and the white-noise densities read from its Allan
//! deviation.
//!
//! | symbol | meaning |
//! |---|---|
//! | B | block length `block_s`; the log is cut into blocks of B |
//! | fbar_k, wbar_k | mean specific force and angular rate of block k (body FRD) |
//! | b_g | the gyro bias: mean angular rate over the static window |
//! | sigma_A(tau) | overlapping Allan deviation at cluster time tau |
//! | N | white-noise density, N = sigma_A(tau) sqrt(tau) on the -1/2 slope |
//!
//! A stretch of blocks is quiet while every block mean stays within `accel_tolerance_mps2` and
//! `gyro_tolerance_deg_per_s` of the stretch's first block: the block means average out the
//! vibration of an idling engine (0.1-0.5 m/s^2, 0.3-0.6 deg/s of a car at idle) but follow
//! any acceleration or turn of the platform. The static window is the longest quiet stretch of
//! at least `min_s` that ends before the motion starts (the first reference epoch faster than
//! `derive.moving_speed_mps`, when it is known), else the first quiet stretch of the log.
//!
//! The gyro bias b_g includes the Earth rate's projection (at most 15 deg/h), below the
//! in-run stability of a consumer MEMS gyro such as the Xsens DOT (10 deg/h) but not below a
//! tactical one's: set `imu.calibrate_gyro = false` for such an IMU. N is read at tau =
//! min(`noise_tau_s`, window / 4), where white noise dominates a MEMS curve (docs/physics.md
//! section 2 gives the DOT's curve); an idling engine's vibration raises it above the
//! datasheet, and that raised figure is what a filter fed with this log should use.

use anyhow::{bail, Result};
use nav::ImuSample;

/// Settings of the static window (the map's optional `[statics]` table).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticSpec {
    /// Block length \[s\].
    #[serde(default = "default_block")]
    pub block_s: f64,
    /// Largest change of a block's mean specific force in a quiet stretch [m/s^2].
    #[serde(default = "default_accel_tol")]
    pub accel_tolerance_mps2: f64,
    /// Largest change of a block's mean angular rate in a quiet stretch [deg/s].
    #[serde(default = "default_gyro_tol")]
    pub gyro_tolerance_deg_per_s: f64,
    /// Shortest static window \[s\].
    #[serde(default = "default_min")]
    pub min_s: f64,
    /// Cluster time at which the white-noise density is read \[s\].
    #[serde(default = "default_tau")]
    pub noise_tau_s: f64,
}

fn default_block() -> f64 {
    0.5
}
fn default_accel_tol() -> f64 {
    0.15
}
fn default_gyro_tol() -> f64 {
    0.5
}
fn default_min() -> f64 {
    2.0
}
fn default_tau() -> f64 {
    1.0
}

impl Default for StaticSpec {
    fn default() -> Self {
        Self {
            block_s: default_block(),
            accel_tolerance_mps2: default_accel_tol(),
            gyro_tolerance_deg_per_s: default_gyro_tol(),
            min_s: default_min(),
            noise_tau_s: default_tau(),
        }
    }
}

impl StaticSpec {
    /// Range checks.
    ///
    /// # Errors
    /// A value that is not finite and > 0, naming the field.
    pub fn check(&self) -> Result<()> {
        for (f, v) in [
            ("statics.block_s", self.block_s),
            ("statics.accel_tolerance_mps2", self.accel_tolerance_mps2),
            (
                "statics.gyro_tolerance_deg_per_s",
                self.gyro_tolerance_deg_per_s,
            ),
            ("statics.min_s", self.min_s),
            ("statics.noise_tau_s", self.noise_tau_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                bail!("{f} = {v}: allowed values are finite and > 0");
            }
        }
        if self.min_s < 2.0 * self.block_s {
            bail!(
                "statics.min_s = {} must be at least two blocks (2 x statics.block_s = {})",
                self.min_s,
                2.0 * self.block_s
            );
        }
        Ok(())
    }
}

/// A static window: IMU sample range and its measurements.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticWindow {
    /// First sample.
    pub start: usize,
    /// One past the last sample.
    pub end: usize,
    /// Start and end time \[s\].
    pub t_s: [f64; 2],
    /// Mean specific force (body FRD) [m/s^2].
    pub f_mean: [f64; 3],
    /// Mean angular rate (the gyro bias b_g, body FRD) \[rad/s\].
    pub w_mean: [f64; 3],
    /// Accelerometer white-noise density per axis [m/s^2/sqrt(Hz)].
    pub accel_noise_density: [f64; 3],
    /// Gyro white-noise density per axis [rad/s/sqrt(Hz)].
    pub gyro_noise_density: [f64; 3],
}

impl StaticWindow {
    /// Length \[s\].
    pub fn duration(&self) -> f64 {
        self.t_s[1] - self.t_s[0]
    }
    /// Roll and pitch from the mean specific force at rest
    /// ([`super::derive::level_from`]) \[rad\].
    pub fn level(&self) -> (f64, f64) {
        super::derive::level_from(self.f_mean)
    }
}

/// Quiet stretches of blocks as sample ranges (start, end), in time order.
fn quiet_stretches(spec: &StaticSpec, imu: &[ImuSample]) -> Vec<(usize, usize)> {
    let t0 = imu.first().map_or(0.0, |s| s.t);
    // block k covers samples [bounds[k], bounds[k + 1])
    let mut bounds = vec![0usize];
    let mut next = t0 + spec.block_s;
    for (i, s) in imu.iter().enumerate() {
        if s.t >= next {
            bounds.push(i);
            next = s.t + spec.block_s;
        }
    }
    bounds.push(imu.len());
    let means: Vec<([f64; 3], [f64; 3])> = bounds
        .windows(2)
        .map(|b| {
            let n = (b[1] - b[0]).max(1) as f64;
            let mut f = [0.0; 3];
            let mut w = [0.0; 3];
            for s in &imu[b[0]..b[1]] {
                let (sf, sw) = (s.f_b.to_array(), s.w_b.to_array());
                for a in 0..3 {
                    f[a] += sf[a] / n;
                    w[a] += sw[a] / n;
                }
            }
            (f, w)
        })
        .collect();
    let gyro_tol = spec.gyro_tolerance_deg_per_s.to_radians();
    let near = |a: &([f64; 3], [f64; 3]), b: &([f64; 3], [f64; 3])| {
        (0..3).all(|i| (a.0[i] - b.0[i]).abs() <= spec.accel_tolerance_mps2)
            && (0..3).all(|i| (a.1[i] - b.1[i]).abs() <= gyro_tol)
    };
    let mut out = Vec::new();
    let mut k = 0;
    // the last block may be short: it is not used as an anchor
    let full = means.len().saturating_sub(1).max(1);
    while k < full {
        let mut j = k + 1;
        while j < means.len() && near(&means[k], &means[j]) {
            j += 1;
        }
        out.push((bounds[k], bounds[j]));
        k = j;
    }
    out
}

/// The white-noise density of a rate signal: sigma_A(tau) sqrt(tau), the median over chunks
/// of [`CHUNK_TAUS`] tau (one chunk for a shorter signal), so that a bump in a long static
/// window (someone touching the platform) does not raise it.
fn noise_density(signal: &[f64], dt: f64, tau: f64) -> f64 {
    let one = |x: &[f64]| -> f64 {
        let m = ((tau / dt).round() as usize).clamp(1, (x.len() / 2).max(1));
        match sim::allan::overlapping_adev(x, dt, &[m], 0.95) {
            Ok(p) if !p.is_empty() => p[0].adev * (m as f64 * dt).sqrt(),
            _ => 0.0,
        }
    };
    let chunk = ((CHUNK_TAUS * tau / dt).round() as usize).max(4);
    if signal.len() < 2 * chunk {
        return one(signal);
    }
    let mut v: Vec<f64> = signal.chunks_exact(chunk).map(one).collect();
    baselines::robust::median(&mut v)
}

/// Length of the chunks of the white-noise estimate, in cluster times (10 tau: an Allan estimate at
/// tau with about 15 equivalent degrees of freedom, 18 % standard error, per chunk).
pub const CHUNK_TAUS: f64 = 10.0;

/// The static window of `imu` (see the module doc): the longest quiet stretch of at least
/// `min_s` ending before `motion_start_s` (when given), else the first quiet stretch of the
/// log; `None` when there is none.
pub fn find(
    spec: &StaticSpec,
    imu: &[ImuSample],
    motion_start_s: Option<f64>,
) -> Option<StaticWindow> {
    if imu.len() < 8 {
        return None;
    }
    let long: Vec<(usize, usize)> = quiet_stretches(spec, imu)
        .into_iter()
        .filter(|&(a, b)| imu[b - 1].t - imu[a].t >= spec.min_s - 1e-9)
        .collect();
    let (a, b) = match motion_start_s {
        Some(t) => long
            .iter()
            // a stretch may run a block into the motion (the onset is found at reference epochs)
            .filter(|&&(a, _)| imu[a].t < t)
            .map(|&(a, b)| {
                let cut = imu[a..b].partition_point(|s| s.t < t) + a;
                (a, cut.max(a + 2).min(b))
            })
            .filter(|&(a, b)| imu[b - 1].t - imu[a].t >= spec.min_s - 1e-9)
            .max_by(|x, y| {
                (imu[x.1 - 1].t - imu[x.0].t).total_cmp(&(imu[y.1 - 1].t - imu[y.0].t))
            })?,
        None => *long.first()?,
    };
    Some(measure(spec, imu, a, b))
}

/// The measurements over samples `a..b`.
fn measure(spec: &StaticSpec, imu: &[ImuSample], a: usize, b: usize) -> StaticWindow {
    let w = &imu[a..b];
    let n = w.len() as f64;
    let mut f_mean = [0.0; 3];
    let mut w_mean = [0.0; 3];
    for s in w {
        let (sf, sw) = (s.f_b.to_array(), s.w_b.to_array());
        for i in 0..3 {
            f_mean[i] += sf[i] / n;
            w_mean[i] += sw[i] / n;
        }
    }
    let duration = w[w.len() - 1].t - w[0].t;
    let dt = duration / (n - 1.0).max(1.0);
    let tau = spec.noise_tau_s.min(duration / 4.0);
    let mut accel_noise_density = [0.0; 3];
    let mut gyro_noise_density = [0.0; 3];
    for i in 0..3 {
        let f: Vec<f64> = w.iter().map(|s| s.f_b.to_array()[i]).collect();
        let g: Vec<f64> = w.iter().map(|s| s.w_b.to_array()[i]).collect();
        accel_noise_density[i] = noise_density(&f, dt, tau);
        gyro_noise_density[i] = noise_density(&g, dt, tau);
    }
    StaticWindow {
        start: a,
        end: b,
        t_s: [w[0].t, w[w.len() - 1].t],
        f_mean,
        w_mean,
        accel_noise_density,
        gyro_noise_density,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::Vec3;
    use rand::SeedableRng;
    use rand_distr::{Distribution, Normal};

    /// 20 s at rest with white noise of known density at 100 Hz, then 10 s of turning.
    fn log(accel_density: f64, gyro_density: f64) -> Vec<ImuSample> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let fs = 100.0;
        let na = Normal::new(0.0, accel_density * f64::sqrt(fs)).unwrap();
        let ng = Normal::new(0.0, gyro_density * f64::sqrt(fs)).unwrap();
        (0..3000)
            .map(|k| {
                let t = k as f64 / fs;
                let turn = if t >= 20.0 {
                    0.5 * (t - 20.0).sin()
                } else {
                    0.0
                };
                ImuSample {
                    t,
                    f_b: Vec3::new(
                        na.sample(&mut rng),
                        na.sample(&mut rng),
                        -9.8 + na.sample(&mut rng),
                    ),
                    w_b: Vec3::new(
                        ng.sample(&mut rng) + 0.01,
                        ng.sample(&mut rng),
                        turn + ng.sample(&mut rng),
                    ),
                }
            })
            .collect()
    }

    #[test]
    fn the_static_window_is_found_with_its_bias_and_noise_densities() {
        let (na, ng) = (1.2e-3, 1.2e-4);
        let imu = log(na, ng);
        let w = find(&StaticSpec::default(), &imu, None).unwrap();
        assert!(
            w.t_s[0] < 0.01 && (w.t_s[1] - 20.0).abs() < 0.6,
            "{:?}",
            w.t_s
        );
        assert!((w.w_mean[0] - 0.01).abs() < 1e-4, "{:?}", w.w_mean);
        for i in 0..3 {
            // 20 s at tau = 1 s: about 10 % standard error on one axis
            assert!(
                (w.accel_noise_density[i] / na - 1.0).abs() < 0.3,
                "{:?}",
                w.accel_noise_density
            );
            assert!(
                (w.gyro_noise_density[i] / ng - 1.0).abs() < 0.3,
                "{:?}",
                w.gyro_noise_density
            );
        }
        let (roll, pitch) = w.level();
        assert!(roll.abs() < 1e-3 && pitch.abs() < 1e-3);
    }

    #[test]
    fn a_log_in_motion_throughout_has_no_static_window() {
        let imu: Vec<ImuSample> = (0..3000)
            .map(|k| {
                let t = k as f64 / 100.0;
                ImuSample {
                    t,
                    f_b: Vec3::new(0.0, (2.0 * t).sin(), -9.8),
                    w_b: Vec3::new(0.0, 0.0, (2.0 * t).cos()),
                }
            })
            .collect();
        assert_eq!(find(&StaticSpec::default(), &imu, None), None);
    }

    #[test]
    fn the_window_ends_where_the_motion_starts() {
        let imu = log(1e-3, 1e-4);
        let w = find(&StaticSpec::default(), &imu, Some(12.0)).unwrap();
        assert!((w.t_s[1] - 12.0).abs() < 0.02, "{:?}", w.t_s);
    }
}
