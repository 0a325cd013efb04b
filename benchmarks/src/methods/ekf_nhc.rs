//! EKF-NHC (`baselines::ekf`): the 15-state error-state EKF with non-holonomic and
//! zero-velocity updates, matched to a recording's own IMU figures where its dataset gives
//! them, and scored with its consistency (position NEES against the noise-free truth at every
//! reference epoch, NIS of its NHC updates). The NHC's sigmas are fitted on the split's
//! training runs (`baselines::ekf::nhc_fit`: covariance matching of the NHC innovations, with
//! the violation's correlation time); without training runs they are the config's. `--config`
//! is a baselines config (its `[ekf-nhc]` table).

use super::shared::{baseline_config, from_reference, navigate_baseline};
use crate::vocabulary::evaluation::{score, Evaluation, FilterConsistency, NeesAtReference};
use crate::vocabulary::method::{Cells, Fit, Kind, MethodContext, MethodInfo, Split};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use baselines::BaselinesConfig;
use reports::PALETTE;
use sim::datasets::Platform;

/// The row of `ekf-nhc`.
pub const EKF_NHC: MethodInfo = MethodInfo {
    id: "ekf-nhc",
    display: names::EKF_NHC,
    kind: Kind::Baseline,
    summary: "error-state EKF with non-holonomic and zero-velocity updates",
    config_section: Some("baselines.ekf-nhc"),
    colour: PALETTE[11],
    paper_row: None,
    pointwise: false,
    covariance: true,
    platforms: &[Platform::Robot],
    fit: Fit::Nothing,
    train: None,
    run: run_ekf_nhc_split,
    navigate: navigate_baseline,
    show_config: baseline_config,
};

/// The EKF-NHC parameters for a record: the config's, with a recording's own IMU figures (an
/// imported log's `[trajectories.imu_figures]`) replacing the configured noise and bias, and
/// (with `nhc.use_lever_arm`) the NHC held at the body reference point of the record's lever
/// arm.
///
/// # Errors
/// Figures the filter cannot take (named).
pub fn ekf_nhc_params(
    config: &BaselinesConfig,
    rec: &TrajectoryRecord,
) -> Result<baselines::ekf::EkfNhcParams> {
    let p = config.ekf_nhc();
    let filter = match &rec.imu_figures {
        Some(f) => f.match_filter(p.filter())?,
        None => p.filter(),
    };
    let p = p.with_filter(from_reference(filter, rec)?);
    Ok(if p.nhc().use_lever_arm() {
        p.with_nhc_lever_arm(rec.imu_lever_arm_m)?
    } else {
        p
    })
}

/// The NHC noise fitted on the split's training records (with the parameters of the first),
/// or `None` without training records or NHC updates, or with `nhc.fit_on_training` off.
///
/// # Errors
/// A training record the filter cannot navigate (named).
pub fn fit_nhc(
    config: &BaselinesConfig,
    split: &Split,
) -> Result<Option<baselines::ekf::NhcNoiseFit>> {
    let train = split.train;
    let Some(first) = train.first() else {
        return Ok(None);
    };
    if !config.ekf_nhc().nhc().fit_on_training() {
        return Ok(None);
    }
    let initial: Vec<_> = train.iter().map(TrajectoryRecord::initial).collect();
    let runs: Vec<_> = train
        .iter()
        .zip(&initial)
        .map(|(r, i)| (r.imu.as_slice(), i))
        .collect();
    let (_, fit) = baselines::ekf::fit_nhc_noise(&ekf_nhc_params(config, first)?, &runs)
        .with_context(|| {
            format!(
                "{}: fitting the NHC noise on {}",
                names::EKF_NHC,
                split.train_names()
            )
        })?;
    Ok(fit)
}

/// Runs EKF-NHC on a record, with the NHC sigmas of `fit` where given, scores it, and
/// measures its consistency: position NEES against the noise-free truth at every reference
/// epoch, NIS of its NHC updates.
///
/// # Errors
/// Navigation or evaluation failures, naming the trajectory.
pub fn run_ekf_nhc(
    config: &BaselinesConfig,
    rec: &TrajectoryRecord,
    fit: Option<&baselines::ekf::NhcNoiseFit>,
) -> Result<Evaluation> {
    let mut params = ekf_nhc_params(config, rec)?;
    if let Some(f) = fit {
        params = params.with_nhc_sigmas(f.sigma_mps[0], f.sigma_mps[1])?;
    }
    let mut filter = baselines::ekf::EkfNhc::new(params);
    let mut nees = NeesAtReference::new(rec);
    let est = filter
        .run_observed(&rec.imu, &rec.initial(), |k, ekf| {
            nees.observe(k, |truth, var| ekf.position_check_against(truth, var))
        })
        .with_context(|| format!("{} on {}", names::EKF_NHC, rec.name))?;
    let mut e = score(names::EKF_NHC, rec, &est)?;
    let nis = filter
        .nhc_innovations()
        .iter()
        .map(|u| [u.t, u.nis])
        .collect();
    e.consistency = Some(FilterConsistency::of(nees, nis, 2)?);
    Ok(e)
}

/// Registry entry of `ekf-nhc` (with its consistency).
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_ekf_nhc_split(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    let cfg = *ctx.baselines();
    let fit = fit_nhc(&cfg, split)?;
    Ok(split
        .test
        .iter()
        .map(|r| run_ekf_nhc(&cfg, r, fit.as_ref()))
        .collect())
}
