//! The reference's clock offset found from the data (`reference.time_offset_s = "auto"`): the
//! IMU's yaw rate cross-correlated with the reference's course rate.
//!
//! | symbol | meaning |
//! |---|---|
//! | t_j, p_j | reference epochs (its own clock, seconds) and NED positions |
//! | chi_j | course over ground, atan2(v_E, v_N), where the speed exceeds `moving_speed_mps` |
//! | c_j | course rate (chi_{j+1} - chi_{j-1}) / (t_{j+1} - t_{j-1}) (0 where either is slow) |
//! | psi_dot(t) | the IMU's yaw rate about the vertical, (w_y sin phi + w_z cos phi) / cos theta, with the roll phi and pitch theta of the static window and its gyro bias removed |
//! | S | `smooth_s`: both rates are averaged over S before they are compared |
//! | tau | the offset: reference epoch t_j is IMU time t_j + tau |
//! | r(tau) | Pearson correlation of c_j and psi_dot(t_j + tau) over the reference epochs inside the IMU log |
//!
//! r is evaluated on a grid of `step_s` over every offset that keeps at least
//! `min_overlap` of the reference inside the IMU log; the best grid point is refined on a grid
//! of a tenth of the IMU period over one coarse step each side, and a parabola through the best
//! refined point and its neighbours gives the offset to a fraction of the IMU period. The
//! runner-up is the highest local maximum of r at least `exclusion_s` from the peak. The
//! alignment is refused as ambiguous when the peak is below `min_correlation` or the runner-up
//! reaches `max_runner_up` of the peak (a periodic motion whose period the log cannot tell
//! apart): the error names the numbers, and a measured offset can then be given in the map.

use super::kinematics::wrap;
use anyhow::{bail, Result};
use nav::{Nav, Vec3};

/// Settings of the alignment (the map's optional `[align]` table).
#[derive(Debug, Clone, Copy, PartialEq, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AlignSpec {
    /// Coarse grid step of the offset search \[s\].
    #[serde(default = "default_step")]
    pub step_s: f64,
    /// Averaging length of both rates \[s\].
    #[serde(default = "default_smooth")]
    pub smooth_s: f64,
    /// Least fraction of the reference epochs that must lie inside the IMU log.
    #[serde(default = "default_overlap")]
    pub min_overlap: f64,
    /// Least peak correlation.
    #[serde(default = "default_min_correlation")]
    pub min_correlation: f64,
    /// Largest runner-up correlation, as a fraction of the peak.
    #[serde(default = "default_runner_up")]
    pub max_runner_up: f64,
    /// Distance from the peak beyond which a local maximum is a runner-up \[s\].
    #[serde(default = "default_exclusion")]
    pub exclusion_s: f64,
}

fn default_step() -> f64 {
    0.05
}
fn default_smooth() -> f64 {
    0.5
}
fn default_overlap() -> f64 {
    0.9
}
fn default_min_correlation() -> f64 {
    0.5
}
fn default_runner_up() -> f64 {
    0.9
}
fn default_exclusion() -> f64 {
    1.0
}

impl Default for AlignSpec {
    fn default() -> Self {
        Self {
            step_s: default_step(),
            smooth_s: default_smooth(),
            min_overlap: default_overlap(),
            min_correlation: default_min_correlation(),
            max_runner_up: default_runner_up(),
            exclusion_s: default_exclusion(),
        }
    }
}

impl AlignSpec {
    /// Range checks.
    ///
    /// # Errors
    /// A value out of range, naming the field and the range.
    pub fn check(&self) -> Result<()> {
        for (f, v) in [
            ("align.step_s", self.step_s),
            ("align.smooth_s", self.smooth_s),
            ("align.exclusion_s", self.exclusion_s),
        ] {
            if !(v.is_finite() && v > 0.0) {
                bail!("{f} = {v}: allowed values are finite and > 0 s");
            }
        }
        for (f, v) in [
            ("align.min_overlap", self.min_overlap),
            ("align.min_correlation", self.min_correlation),
            ("align.max_runner_up", self.max_runner_up),
        ] {
            if !(v > 0.0 && v <= 1.0) {
                bail!("{f} = {v}: allowed values are in (0, 1]");
            }
        }
        Ok(())
    }
}

/// The offset found and its evidence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Alignment {
    /// The offset tau \[s\] (reference epoch t is IMU time t + tau).
    pub offset_s: f64,
    /// r at the peak.
    pub correlation: f64,
    /// The runner-up's offset \[s\] and correlation (`None` when r has no other maximum).
    pub runner_up: Option<(f64, f64)>,
}

/// The course rate c_j at every reference epoch (see the module doc), averaged over S.
fn course_rate(t: &[f64], p: &[Vec3<Nav>], moving_speed: f64, smooth: f64) -> Vec<f64> {
    let n = t.len();
    let v = super::kinematics::velocities(p, t);
    let chi: Vec<Option<f64>> = v
        .iter()
        .map(|v| (v.x().hypot(v.y()) >= moving_speed).then(|| v.y().atan2(v.x())))
        .collect();
    let raw: Vec<f64> = (0..n)
        .map(|j| {
            if j == 0 || j + 1 == n {
                return 0.0;
            }
            match (chi[j - 1], chi[j + 1]) {
                (Some(a), Some(b)) => wrap(b - a) / (t[j + 1] - t[j - 1]),
                _ => 0.0,
            }
        })
        .collect();
    // centred moving average over S
    (0..n)
        .map(|j| {
            let (a, b) = (
                t.partition_point(|&x| x < t[j] - 0.5 * smooth),
                t.partition_point(|&x| x <= t[j] + 0.5 * smooth),
            );
            raw[a..b].iter().sum::<f64>() / (b - a).max(1) as f64
        })
        .collect()
}

/// Running integral of a rate at the IMU epochs (trapezoid), for window means.
struct Integral<'a> {
    t: &'a [f64],
    c: Vec<f64>,
}

impl<'a> Integral<'a> {
    fn new(t: &'a [f64], rate: &[f64]) -> Self {
        let mut c = Vec::with_capacity(t.len());
        let mut acc = 0.0;
        for k in 0..t.len() {
            if k > 0 {
                acc += 0.5 * (rate[k] + rate[k - 1]) * (t[k] - t[k - 1]);
            }
            c.push(acc);
        }
        Self { t, c }
    }
    fn at(&self, x: f64) -> f64 {
        let n = self.t.len();
        let x = x.clamp(self.t[0], self.t[n - 1]);
        let hi = self.t.partition_point(|&s| s <= x).clamp(1, n - 1);
        let (a, b) = (hi - 1, hi);
        let s = (x - self.t[a]) / (self.t[b] - self.t[a]);
        self.c[a] + (self.c[b] - self.c[a]) * s
    }
    /// Mean over [x - h, x + h].
    fn mean(&self, x: f64, h: f64) -> f64 {
        (self.at(x + h) - self.at(x - h)) / (2.0 * h)
    }
}

/// Pearson correlation of `a` and `b` (0 for a constant series).
fn pearson(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len() as f64;
    if a.len() < 3 {
        return 0.0;
    }
    let (ma, mb) = (a.iter().sum::<f64>() / n, b.iter().sum::<f64>() / n);
    let (mut sab, mut saa, mut sbb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        sab += (x - ma) * (y - mb);
        saa += (x - ma) * (x - ma);
        sbb += (y - mb) * (y - mb);
    }
    if saa <= 0.0 || sbb <= 0.0 {
        0.0
    } else {
        sab / (saa * sbb).sqrt()
    }
}

/// Finds the offset of a reference (epochs `t` on its own clock, NED positions `p`) against an
/// IMU log with yaw rate `yaw_rate` about the vertical at the IMU epochs `imu_t`.
///
/// # Errors
/// A reference too short or never moving, no offset range with `min_overlap`, or an ambiguous
/// peak (the numbers named).
pub fn find_offset(
    spec: &AlignSpec,
    moving_speed: f64,
    imu_t: &[f64],
    yaw_rate: &[f64],
    t: &[f64],
    p: &[Vec3<Nav>],
) -> Result<Alignment> {
    if t.len() < 10 || imu_t.len() < 10 {
        bail!(
            "too few epochs to align ({} reference, {} IMU)",
            t.len(),
            imu_t.len()
        );
    }
    let c = course_rate(t, p, moving_speed, spec.smooth_s);
    if c.iter().all(|&x| x == 0.0) {
        bail!("the reference never turns faster than its noise while moving above {moving_speed} m/s: no course rate to align on");
    }
    let integral = Integral::new(imu_t, yaw_rate);
    let h = 0.5 * spec.smooth_s;
    let (i0, i1) = (imu_t[0], imu_t[imu_t.len() - 1]);
    let (r0, r1) = (t[0], t[t.len() - 1]);
    // offsets keeping min_overlap of the reference's span inside the IMU log
    let span = r1 - r0;
    let slack = (1.0 - spec.min_overlap) * span;
    let (lo, hi) = (i0 - r0 - slack, i1 - r1 + slack);
    if lo > hi {
        bail!(
            "the reference ({span:.1} s) is longer than the IMU log ({:.1} s) allows with align.min_overlap = {}",
            i1 - i0,
            spec.min_overlap
        );
    }
    let r_at = |tau: f64| -> f64 {
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for (j, &tj) in t.iter().enumerate() {
            let x = tj + tau;
            if x - h >= i0 && x + h <= i1 {
                a.push(c[j]);
                b.push(integral.mean(x, h));
            }
        }
        if (a.len() as f64) < spec.min_overlap * t.len() as f64 - 1.0 {
            return f64::NEG_INFINITY;
        }
        pearson(&a, &b)
    };
    let steps = ((hi - lo) / spec.step_s).floor() as usize + 1;
    let grid: Vec<(f64, f64)> = (0..steps)
        .map(|k| {
            let tau = lo + k as f64 * spec.step_s;
            (tau, r_at(tau))
        })
        .collect();
    let Some(&(best_tau, _)) = grid.iter().max_by(|a, b| a.1.total_cmp(&b.1)) else {
        bail!("no offset to try");
    };
    // refine at a tenth of the IMU period
    let period = (i1 - i0) / (imu_t.len() - 1) as f64;
    let fine = 0.1 * period;
    let n_fine = (spec.step_s / fine).ceil() as i64;
    let refined: Vec<(f64, f64)> = (-n_fine..=n_fine)
        .map(|k| {
            let tau = best_tau + k as f64 * fine;
            (tau, r_at(tau))
        })
        .collect();
    let (k, &(tau_k, r_k)) = refined
        .iter()
        .enumerate()
        .max_by(|a, b| a.1 .1.total_cmp(&b.1 .1))
        .unwrap_or((0, &(best_tau, f64::NEG_INFINITY)));
    let mut offset = tau_k;
    if k > 0 && k + 1 < refined.len() {
        let (ym, y0, yp) = (refined[k - 1].1, r_k, refined[k + 1].1);
        let d = ym - 2.0 * y0 + yp;
        if d < 0.0 {
            offset += (0.5 * (ym - yp) / d).clamp(-1.0, 1.0) * fine;
        }
    }
    let correlation = r_k;
    let runner_up = grid
        .iter()
        .enumerate()
        .filter(|(i, (tau, r))| {
            (tau - offset).abs() >= spec.exclusion_s
                && r.is_finite()
                && (*i == 0 || grid[i - 1].1 <= *r)
                && (*i + 1 == grid.len() || grid[i + 1].1 <= *r)
        })
        .map(|(_, &x)| x)
        .max_by(|a, b| a.1.total_cmp(&b.1));
    // a NaN correlation (a constant series) is refused too
    if correlation.is_nan() || correlation < spec.min_correlation {
        bail!(
            "ambiguous time alignment: the best correlation of the IMU yaw rate with the reference's course rate is {correlation:.3} at offset {offset:.3} s, below align.min_correlation = {} (is the reference of this recording, and are imu.axes right?)",
            spec.min_correlation
        );
    }
    if let Some((tau2, r2)) = runner_up {
        if r2 >= spec.max_runner_up * correlation {
            bail!(
                "ambiguous time alignment: correlation {correlation:.3} at offset {offset:.3} s, runner-up {r2:.3} at {tau2:.3} s (at least align.max_runner_up = {} of the peak): give reference.time_offset_s in seconds",
                spec.max_runner_up
            );
        }
    }
    Ok(Alignment {
        offset_s: offset,
        correlation,
        runner_up,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A platform at 1 m/s whose yaw rate is a chirp; the reference is the same motion at
    /// 10 Hz on a clock `lag` behind the IMU's.
    #[test]
    fn a_known_offset_is_found_to_a_fraction_of_the_imu_period() {
        let lag = 12.3456;
        let rate = |t: f64| 0.4 * (0.3 * t + 0.02 * t * t).sin();
        let fs = 100.0;
        let imu_t: Vec<f64> = (0..6000).map(|k| k as f64 / fs).collect();
        let yaw: Vec<f64> = imu_t
            .iter()
            .map(|&t| if t > 10.0 { rate(t - 10.0) } else { 0.0 })
            .collect();
        // integrate the path at the IMU rate, sample it at 10 Hz from IMU time 10 s on
        let (mut psi, mut n, mut e) = (0.0, 0.0, 0.0);
        let mut path = Vec::new();
        for (k, &ti) in imu_t.iter().enumerate() {
            // the position at ti, before the step from ti to the next sample
            if k % 10 == 0 && (10.0..=50.0).contains(&ti) {
                path.push((ti - lag, Vec3::<Nav>::new(n, e, 0.0)));
            }
            if ti > 10.0 {
                // the heading over [ti, ti + 1/fs] is that at its midpoint
                psi += yaw[k] / fs;
                n += psi.cos() / fs;
                e += psi.sin() / fs;
            }
        }
        let t: Vec<f64> = path.iter().map(|x| x.0).collect();
        let p: Vec<Vec3<Nav>> = path.iter().map(|x| x.1).collect();
        let a = find_offset(&AlignSpec::default(), 0.2, &imu_t, &yaw, &t, &p).unwrap();
        assert!((a.offset_s - lag).abs() < 0.5 / fs, "{a:?}");
        assert!(a.correlation > 0.9, "{a:?}");
    }

    #[test]
    fn a_reference_that_never_turns_is_refused() {
        let imu_t: Vec<f64> = (0..3000).map(|k| k as f64 / 100.0).collect();
        let yaw = vec![0.0; imu_t.len()];
        let t: Vec<f64> = (0..100).map(|k| k as f64 * 0.1).collect();
        let p: Vec<Vec3<Nav>> = t.iter().map(|&x| Vec3::new(x, 0.0, 0.0)).collect();
        let e = find_offset(&AlignSpec::default(), 0.2, &imu_t, &yaw, &t, &p).unwrap_err();
        assert!(e.to_string().contains("never turns"), "{e}");
    }
}
