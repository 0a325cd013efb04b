//! The windowed network fused in the EKF (`pidr-window-ekf`, `pidr::window`): body velocity
//! and its variance from 2 s of IMU, fused with the NHC in the error-state EKF. Its row, its run
//! on a split (the network trained on the split's training records by the command's context;
//! the filter set up per record as PiDR-EKF's), scoring with the filter's NEES and NIS, its
//! training for `train` (`window.json`, `window.safetensors`, the loss curve) and its
//! `navigate`.

use super::fit_files::store_dir;
use super::pidr_ekf::pidr_ekf_config;
use crate::data::training::training_data;
use crate::vocabulary::evaluation::{score, Evaluation, FilterConsistency, NeesAtReference};
use crate::vocabulary::method::{
    Cells, Fit, Kind, MethodContext, MethodInfo, NavigateInput, Split, TrainRequest,
};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use baselines::ekf::NonHolonomic;
use nav::Trajectory;
use pidr::window::{WindowEkf, WindowModel};
use reports::PALETTE;
use sim::datasets::Platform;
use std::sync::Arc;

/// The row of `pidr-window-ekf`.
pub const WINDOW_EKF: MethodInfo = MethodInfo {
    id: names::WINDOW_EKF_ID,
    display: names::WINDOW_EKF,
    kind: Kind::Learned,
    summary: "windowed network (body velocity and its variance from 2 s of IMU) fused in the error-state EKF (needs --model)",
    config_section: Some("window"),
    colour: PALETTE[8],
    paper_row: None,
    pointwise: false,
    covariance: true,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::Window,
    train: Some(train_window),
    run: run_window_ekf_split,
    navigate: navigate_window_ekf,
    show_config: window_config_text,
};

/// The NHC of the window filter (used when `[window] use_nhc`): the sigmas of the profile's
/// EKF-NHC.
pub fn nhc_of(baselines: &baselines::BaselinesConfig) -> NonHolonomic {
    NonHolonomic {
        lateral_sigma: baselines.ekf_nhc().nhc().lateral_sigma(),
        vertical_sigma: baselines.ekf_nhc().nhc().vertical_sigma(),
    }
}

/// Registry entry of `pidr-window-ekf`: the window network of the split (trained on
/// `split.train`), then the filter on every test record with the PiDR-EKF filter settings of
/// the profile (mechanization and IMU noise per record, as PiDR-EKF).
///
/// # Errors
/// The training's failure.
pub fn run_window_ekf_split(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    let model = ctx.window(split)?;
    let section = *ctx.pidr_ekf();
    let nhc = nhc_of(ctx.baselines());
    Ok(split
        .test
        .iter()
        .map(|r| run_window_ekf(&model, &section, nhc, r))
        .collect())
}

/// Runs the window filter on one record and scores it with the NEES of position against the
/// noise-free truth at the reference epochs and the NIS of its velocity updates.
///
/// # Errors
/// Filter or evaluation failures, naming the trajectory.
pub fn run_window_ekf(
    model: &Arc<WindowModel>,
    section: &pidr::PidrEkfConfig,
    nhc: NonHolonomic,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let filter = pidr_ekf_config(section, rec)?.filter();
    let mut f = WindowEkf::new(model.clone(), filter, nhc).with_current(rec.current);
    let mut nees = NeesAtReference::new(rec);
    let est = f
        .run_observed(&rec.imu, &rec.initial(), |k, ekf| {
            nees.observe(k, |truth, var| {
                ekf.position_check_against(truth, var)
                    .map_err(pidr::pidr_ekf::from_baselines)
            })
        })
        .with_context(|| format!("{} on {}", names::WINDOW_EKF_ID, rec.name))?;
    let mut e = score(names::WINDOW_EKF, rec, &est)?;
    let nis = f
        .last_run()
        .map(|r| {
            r.estimates
                .iter()
                .zip(&r.nis)
                .map(|(e, v)| [e.t, *v])
                .collect()
        })
        .unwrap_or_default();
    e.consistency = Some(FilterConsistency::of(nees, nis, 3)?);
    Ok(e)
}

/// `navigate` with `pidr-window-ekf`: the window network of `--model`, the filter configured by
/// `--config` (a PiDR-EKF configuration: mechanization, IMU noise, initial sigmas; default its
/// defaults), NHC sigmas of the default EKF-NHC when the model asks for the NHC.
///
/// # Errors
/// A missing or unreadable `--model`, a bad config, filter failures.
pub fn navigate_window_ekf(input: &NavigateInput) -> Result<Trajectory> {
    use nav::Navigator;
    let dir = input.model.with_context(|| {
        format!(
            "--method {} needs --model MODEL_DIR (from `pidr-bench train --method {}`)",
            input.id, input.id
        )
    })?;
    let cfg = match input.config {
        Some((text, path)) => pidr::PidrEkfConfig::from_toml_str(text)
            .with_context(|| format!("config {}", path.display()))?,
        None => pidr::PidrEkfConfig::from_toml_str("")?,
    };
    let model = WindowModel::load(dir).with_context(|| format!("loading {}", dir.display()))?;
    let nhc = nhc_of(&baselines::BaselinesConfig::default());
    let mut f = WindowEkf::new(Arc::new(model), cfg.filter(), nhc);
    Ok(f.navigate_checked(input.imu, input.initial)?)
}

/// `--show-config` of `pidr-window-ekf`: the `[window]` keys of `train --config` with their
/// defaults (the filter of `navigate` takes a PiDR-EKF configuration).
///
/// # Errors
/// Serialisation failures (none for the defaults).
pub fn window_config_text(id: &str) -> Result<String> {
    Ok(format!(
        "# {id}: the network's keys of `train --config` and of a profile's [window], with their defaults (`navigate --config` takes the filter's keys of `--show-config pidr-ekf`)\n{}",
        toml::to_string(&pidr::window::WindowSpec::default())?
    ))
}

/// `train --method pidr-window-ekf`: the windowed network with the `[window]` keys of
/// `--config` (default their defaults), seeded by `--seed`; writes the checkpoint and
/// `loss_curve.csv` (epoch, total, data, physics).
pub fn train_window(args: &TrainRequest) -> Result<String> {
    train_window_with(args, |_, _| Ok(()))
}

/// [`train_window`], with `extra` writing more files from the training data into the model's
/// staging folder (a fit of a filter that uses the network).
///
/// # Errors
/// As [`train_window`], and `extra`'s.
pub fn train_window_with(
    args: &TrainRequest,
    extra: impl FnOnce(&[pidr::TrajectoryData], &std::path::Path) -> Result<()>,
) -> Result<String> {
    let config = match args.config {
        Some(p) => pidr::window::WindowSpec::from_toml_str(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )
        .with_context(|| format!("config {}", p.display()))?,
        None => pidr::window::WindowConfig::default(),
    }
    .with_seed(args.seed);
    let data = &training_data(args.dataset, args.train, args.run)?;
    let mut curve = String::from("epoch,total,data,physics\n");
    let (model, report) = pidr::window::train_window(&config, data, |e| {
        curve.push_str(&format!(
            "{},{},{},{}\n",
            e.epoch, e.total, e.data, e.physics
        ));
    })?;
    store_dir(args, |staging| {
        model
            .save(staging)
            .with_context(|| format!("saving the model into {}", args.out.display()))?;
        sim::io::atomic::write_file(&staging.join("loss_curve.csv"), curve.as_bytes())?;
        extra(data, staging)
    })?;
    Ok(format!(
        "trained {} on {} trajectories ({} labelled windows, {} physics pairs, {} steps); model in {}",
        args.method,
        data.len(),
        report.labelled,
        report.pairs,
        report.steps,
        args.out.display()
    ))
}
