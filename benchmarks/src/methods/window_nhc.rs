//! PiDR-window-NHC (`pidr::window::WindowNhc`): EKF-NHC, with its stops and its non-holonomic
//! constraint as the `ekf-nhc` row runs them, plus what the training runs teach it:
//!
//! - the windowed network's forward speed and its learned variance every update interval (the
//!   network `pidr-window-ekf` trains: the same `[window]` settings, `window.json` and
//!   `window.safetensors`);
//! - where the NHC holds ([`NhcFit`]): a vehicle's IMU ahead of its rear axle moves sideways at
//!   L w_z when it turns, which the plain NHC forbids; L is fitted on the training runs' GT
//!   velocity against their gyro heading (the NHC's sigmas stay EKF-NHC's).
//!
//! The filter is EKF-NHC's, matched to a recording's IMU figures. This file holds its row, the
//! fit and its file (`nhc-fit.json` beside the network), its run on a split with the filter's
//! NEES and NIS, and its `navigate` (`--config` a baselines config: its `[ekf-nhc]` table).
//!
//! # The fit, on each training run (docs/methods.md, `pidr-window-nhc`)
//!
//! | symbol | meaning |
//! |---|---|
//! | psi_k | heading: the first GT yaw plus the integrated body z rate, at the GT epochs |
//! | chi_k | the GT yaw (a reference's course on real logs), unwrapped |
//! | b_z | the gyro z bias: the slope of chi - psi over time, moving epochs (speed >= 0.3 m/s) |
//! | v_lat | GT velocity across the corrected heading psi + a + b_z t |
//! | L | least squares of v_lat on w_z, both high-passed (minus their 5 s moving mean), pooled over the runs; kept only above 3 standard errors |
//!
//! The bias b_z only corrects the heading of the fit; it is not carried to a test run (a
//! MEMS gyro's turn-on bias changes from one power-on to the next: 0.26 to 0.61 deg/s over the
//! four real RC-car training runs, docs/methods.md).

use super::ekf_nhc::ekf_nhc_params;
use super::fit_files::read_fit;
use super::shared::{baseline_config, baselines_config_of, model_of};
use super::window_ekf::train_window_with;
use crate::vocabulary::evaluation::{score, Evaluation, FilterConsistency, NeesAtReference};
use crate::vocabulary::method::{
    Cells, Fit, Kind, MethodContext, MethodInfo, NavigateInput, Split, TrainRequest,
};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use baselines::BaselinesConfig;
use nav::{ImuSample, Navigator, PoseSample, Trajectory};
use pidr::window::{WindowModel, WindowNhc};
use reports::PALETTE;
use sim::datasets::Platform;
use std::sync::Arc;

/// The row of `pidr-window-nhc`.
pub const WINDOW_NHC: MethodInfo = MethodInfo {
    id: names::WINDOW_NHC_ID,
    display: names::WINDOW_NHC,
    kind: Kind::Learned,
    summary: "EKF-NHC with the windowed network's forward speed and its variance (ground vehicles; needs --model of pidr-window-ekf's network)",
    config_section: Some("window"),
    colour: PALETTE[9],
    paper_row: None,
    pointwise: false,
    covariance: true,
    platforms: &[Platform::Robot],
    fit: Fit::Window,
    train: Some(train_window_nhc),
    run: run_window_nhc_split,
    navigate: navigate_window_nhc,
    show_config: window_nhc_config_text,
};

/// Registry entry of `pidr-window-nhc`: the window network of the split (the one
/// `pidr-window-ekf` uses), then the filter on every test record.
///
/// # Errors
/// The training's failure.
pub fn run_window_nhc_split(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    let model = ctx.window(split)?;
    let cfg = *ctx.baselines();
    let runs: Vec<(&[ImuSample], &[PoseSample])> = split
        .train
        .iter()
        .map(|r| (r.imu.as_slice(), r.gt.as_slice()))
        .collect();
    let fit = NhcFit::fit(&runs);
    Ok(split
        .test
        .iter()
        .map(|r| run_window_nhc(&model, &fit, &cfg, r))
        .collect())
}

/// Runs the filter on one record and scores it with the NEES of position against the
/// noise-free truth at the reference epochs and the NIS of its speed updates (1 dof).
///
/// # Errors
/// Filter or evaluation failures, naming the trajectory.
pub fn run_window_nhc(
    model: &Arc<WindowModel>,
    fit: &NhcFit,
    config: &BaselinesConfig,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let mut f = fit.filter(model, ekf_nhc_params(config, rec)?)?;
    let mut nees = NeesAtReference::new(rec);
    let est = f
        .run_observed(&rec.imu, &rec.initial(), |k, ekf| {
            nees.observe(k, |truth, var| {
                ekf.position_check_against(truth, var)
                    .map_err(pidr::pidr_ekf::from_baselines)
            })
        })
        .with_context(|| format!("{} on {}", names::WINDOW_NHC_ID, rec.name))?;
    let mut e = score(names::WINDOW_NHC, rec, &est)?;
    let nis = f
        .last_run()
        .map(|r| {
            r.estimates
                .iter()
                .zip(&r.speed_nis)
                .map(|(e, v)| [e.t, *v])
                .collect()
        })
        .unwrap_or_default();
    e.consistency = Some(FilterConsistency::of(nees, nis, 1)?);
    Ok(e)
}

/// `navigate` with `pidr-window-nhc`: the window network of `--model` (from `train --method
/// pidr-window-ekf` or `pidr-window-nhc`), EKF-NHC configured by `--config` (a baselines
/// config: its `[ekf-nhc]` table; default its defaults).
///
/// # Errors
/// A missing or unreadable `--model`, a bad config, filter failures.
pub fn navigate_window_nhc(input: &NavigateInput) -> Result<Trajectory> {
    let dir = model_of(input, "the windowed network trained")?;
    let config = baselines_config_of(input)?;
    let model = WindowModel::load(dir).with_context(|| format!("loading {}", dir.display()))?;
    // a model from `train --method pidr-window-ekf` has no NHC fit: plain NHC, no bias
    let fit = if dir.join(NHC_FIT_FILE).is_file() {
        NhcFit::load(dir)?
    } else {
        NhcFit::none()
    };
    let mut f = fit.filter(&Arc::new(model), config.ekf_nhc())?;
    Ok(f.navigate_checked(input.imu, input.initial)?)
}

/// `--show-config` of `pidr-window-nhc`: the `[ekf-nhc]` table its filter reads (the network's
/// keys are `pidr-window-ekf`'s, `--show-config pidr-window-ekf`).
///
/// # Errors
/// Serialisation failures (none for the defaults).
pub fn window_nhc_config_text(id: &str) -> Result<String> {
    let text = baseline_config("ekf-nhc")?;
    Ok(format!(
        "# {id}: its filter's keys, EKF-NHC's, with their defaults (`train --config` takes the network's keys of `--show-config pidr-window-ekf`)\n{}",
        text.lines().skip(1).collect::<Vec<_>>().join("\n") + "\n"
    ))
}

/// `train --method pidr-window-nhc`: the windowed network (as `pidr-window-ekf` trains it) and
/// the NHC fit of the same training runs (`nhc-fit.json`).
///
/// # Errors
/// As `train --method pidr-window-ekf`.
pub fn train_window_nhc(request: &TrainRequest) -> Result<String> {
    train_window_with(request, |data, staging| {
        let runs: Vec<(&[ImuSample], &[PoseSample])> = data
            .iter()
            .map(|d| (d.imu.as_slice(), d.gt.as_slice()))
            .collect();
        let fit = NhcFit::fit(&runs);
        sim::io::atomic::write_file(
            &staging.join(NHC_FIT_FILE),
            (serde_json::to_string_pretty(&fit)? + "\n").as_bytes(),
        )?;
        Ok(())
    })
}

/// The file of an [`NhcFit`] in a model directory.
pub const NHC_FIT_FILE: &str = "nhc-fit.json";

/// The format tag of [`NhcFit`].
pub const NHC_FIT_FORMAT: &str = "pidr-bench-nhc-fit-v1";

/// Lowest speed of a moving epoch of the fit [m/s].
const MOVING_SPEED_MPS: f64 = 0.3;
/// Width of the high-pass's moving mean \[s\].
const HIGH_PASS_S: f64 = 5.0;
/// Standard errors a fitted value must stand from zero to be used.
const SIGNIFICANCE: f64 = 3.0;

/// What PiDR-window-NHC fits on its training runs (see the module doc).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NhcFit {
    /// Format tag.
    pub format: String,
    /// L \[m\]: the IMU ahead of the NHC's point (0 where not significant).
    pub lever_arm_m: f64,
    /// Its standard error \[m\] (`null` without turning epochs).
    pub lever_arm_se_m: Option<f64>,
    /// Each training run's gyro z bias of the heading fit [rad/s], for the record (`null`: too
    /// few moving epochs).
    pub run_gyro_z_bias_radps: Vec<Option<f64>>,
}

impl NhcFit {
    /// No fit: the plain NHC at the configured sigma, no bias.
    pub fn none() -> Self {
        Self {
            format: NHC_FIT_FORMAT.into(),
            lever_arm_m: 0.0,
            lever_arm_se_m: None,
            run_gyro_z_bias_radps: Vec::new(),
        }
    }

    /// Fits L on `runs` (IMU, GT on the IMU's epochs).
    pub fn fit(runs: &[(&[ImuSample], &[PoseSample])]) -> Self {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        let mut biases = Vec::new();
        for (imu, gt) in runs {
            match Self::run_series(imu, gt) {
                Some((b, x, y)) => {
                    biases.push(Some(b));
                    xs.extend(x);
                    ys.extend(y);
                }
                None => biases.push(None),
            }
        }
        let sxx: f64 = xs.iter().map(|x| x * x).sum();
        let (mut lever, mut se) = (0.0, None);
        if sxx > 0.0 && xs.len() > 2 {
            let l = xs.iter().zip(&ys).map(|(x, y)| x * y).sum::<f64>() / sxx;
            let rss: f64 = xs.iter().zip(&ys).map(|(x, y)| (y - l * x).powi(2)).sum();
            let s = (rss / (xs.len() - 1) as f64 / sxx).sqrt();
            se = Some(s);
            if l.abs() > SIGNIFICANCE * s {
                lever = l;
            }
        }
        Self {
            format: NHC_FIT_FORMAT.into(),
            lever_arm_m: lever,
            lever_arm_se_m: se,
            run_gyro_z_bias_radps: biases,
        }
    }

    /// One run's gyro z bias and its high-passed (w_z, v_lat) at the moving GT epochs; `None`
    /// with fewer than 10 moving epochs.
    fn run_series(imu: &[ImuSample], gt: &[PoseSample]) -> Option<(f64, Vec<f64>, Vec<f64>)> {
        if imu.len() < 2 || gt.len() < 10 {
            return None;
        }
        // heading by the integrated z rate (trapezoids) from the first GT yaw, at every IMU
        // epoch
        let mut psi = Vec::with_capacity(imu.len());
        psi.push(gt[0].euler().yaw);
        for k in 1..imu.len() {
            let w = 0.5 * (imu[k - 1].w_b.z() + imu[k].w_b.z());
            psi.push(psi[k - 1] + w * (imu[k].t - imu[k - 1].t));
        }
        let at = |t: f64| imu.partition_point(|s| s.t < t - 1e-9).min(imu.len() - 1);
        let mut chi = Vec::with_capacity(gt.len());
        for g in gt {
            let y = g.euler().yaw;
            chi.push(match chi.last() {
                Some(&prev) => prev + nav::wrap_angle(y - prev),
                None => y,
            });
        }
        let moving: Vec<usize> = (0..gt.len())
            .filter(|&j| gt[j].v_n.x().hypot(gt[j].v_n.y()) >= MOVING_SPEED_MPS)
            .collect();
        if moving.len() < 10 {
            return None;
        }
        // chi - psi = a + b t over the moving epochs
        let ts: Vec<f64> = moving.iter().map(|&j| gt[j].t).collect();
        let ds: Vec<f64> = moving.iter().map(|&j| chi[j] - psi[at(gt[j].t)]).collect();
        let n = ts.len() as f64;
        let (mt, md) = (ts.iter().sum::<f64>() / n, ds.iter().sum::<f64>() / n);
        let stt: f64 = ts.iter().map(|t| (t - mt).powi(2)).sum();
        if stt <= 0.0 {
            return None;
        }
        let b = ts
            .iter()
            .zip(&ds)
            .map(|(t, d)| (t - mt) * (d - md))
            .sum::<f64>()
            / stt;
        let a = md - b * mt;
        let mut wz = Vec::with_capacity(gt.len());
        let mut lat = Vec::with_capacity(gt.len());
        for g in gt {
            let k = at(g.t);
            let h = psi[k] + a + b * g.t;
            lat.push(-h.sin() * g.v_n.x() + h.cos() * g.v_n.y());
            // the z rate with its bias (-b) taken off
            wz.push(imu[k].w_b.z() + b);
        }
        let dt = (gt[gt.len() - 1].t - gt[0].t) / (gt.len() - 1) as f64;
        let half = ((HIGH_PASS_S / dt / 2.0).round() as usize).max(1);
        let hp = |x: &[f64]| -> Vec<f64> {
            (0..x.len())
                .map(|i| {
                    let (lo, hi) = (i.saturating_sub(half), (i + half + 1).min(x.len()));
                    x[i] - x[lo..hi].iter().sum::<f64>() / (hi - lo) as f64
                })
                .collect()
        };
        let (hx, hy) = (hp(&wz), hp(&lat));
        Some((
            -b,
            moving.iter().map(|&j| hx[j]).collect(),
            moving.iter().map(|&j| hy[j]).collect(),
        ))
    }

    /// The filter of `model` with EKF-NHC `params` and this fit's lever arm (the NHC's sigmas
    /// stay configured).
    ///
    /// # Errors
    /// A fit the filter cannot take (non-finite values).
    pub fn filter(
        &self,
        model: &Arc<WindowModel>,
        params: baselines::ekf::EkfNhcParams,
    ) -> Result<WindowNhc> {
        let sigma = params.nhc().lateral_sigma();
        Ok(WindowNhc::new(
            model.clone(),
            params.with_nhc_fit(self.lever_arm_m, sigma)?,
        ))
    }

    /// Reads `dir/nhc-fit.json`.
    ///
    /// # Errors
    /// A missing, unreadable or malformed file, or another format, naming the file.
    pub fn load(dir: &std::path::Path) -> Result<Self> {
        let (path, fit): (_, Self) = read_fit(dir, NHC_FIT_FILE, "an NHC fit", "pidr-window-nhc")?;
        if fit.format != NHC_FIT_FORMAT {
            anyhow::bail!(
                "{}: format '{}': expected {NHC_FIT_FORMAT}",
                path.display(),
                fit.format
            );
        }
        Ok(fit)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::{Euler, Vec3};

    /// A car whose rear axle weaves (yaw rate 0.6 sin 2t) at 1.5 m/s, its IMU `l` metres ahead
    /// of the axle and its gyro biased by `bias`: the IMU moves sideways at l w_z.
    fn weaving(l: f64, bias: f64) -> (Vec<ImuSample>, Vec<PoseSample>) {
        let (rate, speed) = (100.0, 1.5);
        let mut p = [0.0f64, 0.0];
        let (mut imu, mut gt) = (Vec::new(), Vec::new());
        for k in 0..6000 {
            let t = k as f64 / rate;
            let w = 0.6 * (2.0 * t).sin();
            let psi = 0.3 + 0.3 * (1.0 - (2.0 * t).cos());
            let (c, s) = (psi.cos(), psi.sin());
            // IMU velocity: forward speed along the heading, l w across it
            let v = [speed * c - l * w * s, speed * s + l * w * c];
            imu.push(ImuSample {
                t,
                f_b: Vec3::new(0.0, 0.0, -9.81),
                w_b: Vec3::new(0.0, 0.0, w + bias),
            });
            if k % 10 == 0 {
                gt.push(PoseSample {
                    t,
                    p_n: Vec3::new(p[0], p[1], 0.0),
                    v_n: Vec3::new(v[0], v[1], 0.0),
                    c_b_n: Euler::new(0.0, 0.0, psi).to_rotation(),
                    geodetic: None,
                });
            }
            p = [p[0] + v[0] / rate, p[1] + v[1] / rate];
        }
        (imu, gt)
    }

    #[test]
    fn the_fit_finds_the_lever_arm_and_the_bias_of_a_weaving_car() {
        let runs = [weaving(0.25, 0.005), weaving(0.25, -0.003)];
        let refs: Vec<(&[ImuSample], &[PoseSample])> = runs
            .iter()
            .map(|(i, g)| (i.as_slice(), g.as_slice()))
            .collect();
        let fit = NhcFit::fit(&refs);
        assert!((fit.lever_arm_m - 0.25).abs() < 0.01, "{fit:?}");
        let b: Vec<f64> = fit
            .run_gyro_z_bias_radps
            .iter()
            .flatten()
            .copied()
            .collect();
        assert!(
            (b[0] - 0.005).abs() < 2e-4 && (b[1] + 0.003).abs() < 2e-4,
            "{b:?}"
        );
        // a car with its IMU on the axle: no lever arm to find
        let (i, g) = weaving(0.0, 0.002);
        let none = NhcFit::fit(&[(i.as_slice(), g.as_slice())]);
        assert_eq!(none.lever_arm_m, 0.0, "{none:?}");
    }
}
