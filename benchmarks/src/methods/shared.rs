//! What the method families share: the `--model` and `--config` of `navigate` (the model
//! directory a method needs, refusing one fitted for another method; a baselines config), a
//! baseline without fitted parameters on every test record or on one IMU file, and the
//! `--show-config` texts of the baselines and of a method without settings, and a filter's initial
//! sigmas floored at the noise of the GT sample it starts from.

use crate::vocabulary::evaluation::run_navigator;
use crate::vocabulary::method::{Cells, MethodContext, NavigateInput, Split};
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use baselines::{BaselinesConfig, Method};
use nav::Navigator;
use std::path::Path;

/// The `--model` of a method that needs `what` (from `train --method <id>`), or the error
/// that says how to get one.
///
/// # Errors
/// No `--model`.
pub fn model_of<'a>(input: &NavigateInput<'a>, what: &str) -> Result<&'a Path> {
    input.model.with_context(|| {
        format!(
            "--method {m} needs --model MODEL_DIR with {what} by `pidr-bench train --method {m} --dataset DATA --out MODEL_DIR`",
            m = input.id
        )
    })
}

/// Refuses a model directory fitted for another method.
///
/// # Errors
/// `fitted` is not `id`.
pub fn same_method(fitted: &str, id: &str, dir: &Path) -> Result<()> {
    if fitted != id {
        anyhow::bail!("--model {} holds a {fitted} fit, not {id}", dir.display());
    }
    Ok(())
}

/// The baselines config of `navigate --config` (a baselines config: the method's `[<id>]`
/// table), default its defaults.
///
/// # Errors
/// A bad config, naming the file.
pub fn baselines_config_of(input: &NavigateInput) -> Result<BaselinesConfig> {
    let spec = match input.config {
        Some((text, path)) => baselines::BaselinesSpec::from_toml(text)
            .with_context(|| format!("config {}", path.display()))?,
        None => baselines::BaselinesSpec::default(),
    };
    Ok(spec.validate()?)
}

/// A baseline without fitted parameters on every test record.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn baseline_cells(
    ctx: &dyn MethodContext,
    split: &Split,
    method: Method,
    display: &str,
) -> Cells {
    let cfg = *ctx.baselines();
    Ok(split
        .test
        .iter()
        .map(|r| run_baseline(&cfg, method, display, r))
        .collect())
}

/// A baseline without fitted parameters (INS, EKF-NHC without its consistency) on a record,
/// scored at every reference epoch.
///
/// # Errors
/// Navigation or evaluation failures, naming the method and trajectory.
pub fn run_baseline(
    config: &BaselinesConfig,
    method: Method,
    display: &str,
    rec: &crate::vocabulary::record::TrajectoryRecord,
) -> Result<crate::vocabulary::evaluation::Evaluation> {
    let mut nav = config.baseline(method, None)?;
    run_navigator(&mut nav, display, rec)
}

/// `navigate` with a baseline without fitted parameters (INS, EKF-NHC): `--config` a
/// baselines config.
///
/// # Errors
/// A bad config (named), navigation failures.
pub fn navigate_baseline(input: &NavigateInput) -> Result<nav::Trajectory> {
    let config = baselines_config_of(input)?;
    let method: Method = input.id.parse()?;
    let mut nav = config.baseline(method, None)?;
    Ok(nav.navigate_checked(input.imu, input.initial)?)
}

/// `--show-config` of a method without settings.
///
/// # Errors
/// None.
pub fn no_config(id: &str) -> Result<String> {
    Ok(format!("# {id} takes no --config\n"))
}

/// `--show-config` of a baseline: its table of the baselines config, every key at its
/// default.
///
/// # Errors
/// Serialisation failures (none for the built-in defaults).
pub fn baseline_config(id: &str) -> Result<String> {
    let spec = toml::Value::try_from(baselines::BaselinesSpec::default())?;
    let section = spec
        .get(id)
        .cloned()
        .with_context(|| format!("no [{id}] section in the baselines config"))?;
    let mut table = toml::Table::new();
    table.insert(id.to_string(), section);
    Ok(format!(
        "# {id}: every key with its default (a baselines config; other methods' tables may sit beside it)\n{}",
        toml::to_string(&table)?
    ))
}

/// `filter` started no more certain than the record's first GT sample: its initial sigmas
/// at least the GT's noise where the dataset states it (`TrajectoryRecord::gt_noise`).
///
/// # Errors
/// A noise figure that is not finite and >= 0.
pub fn from_reference(
    filter: baselines::ekf::FilterParams,
    rec: &TrajectoryRecord,
) -> Result<baselines::ekf::FilterParams> {
    Ok(match rec.gt_noise {
        Some(n) => {
            let (position, velocity, tilt, yaw) = n.largest();
            filter.with_initial_at_least(position, velocity, tilt, yaw)?
        }
        None => filter,
    })
}
