//! The paper's point networks (`pidr`): PiDR and the MoRPI-PINN re-derivation, each mapping
//! (t - t0, f, w) to the state. Their rows, their run on a split (the network trained on the
//! split's training records by the command's context), their training for `train` (the
//! checkpoint, the loss curve and PiDR-EKF's measurement noise) and their `navigate`.

use super::fit_files::store_dir_with;
use crate::data::training::training_data;
use crate::vocabulary::evaluation::{score, Evaluation};
use crate::vocabulary::method::{
    Cells, Fit, Kind, MethodContext, MethodInfo, NavigateInput, Split, TrainRequest,
};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use nav::Trajectory;
use pidr::{ModelKind, PidrConfig};
use reports::PALETTE;
use sim::datasets::Platform;
use std::io::IsTerminal;
use std::path::Path;

/// The row of `morpi-pinn`.
pub const MORPI_PINN: MethodInfo = MethodInfo {
    id: "morpi-pinn",
    display: names::MORPI_PINN,
    kind: Kind::Learned,
    summary: "MoRPI-PINN network (re-derivation; needs --model)",
    config_section: Some("morpi_pinn"),
    colour: PALETTE[3],
    paper_row: Some("MoRPI-PINN"),
    pointwise: true,
    covariance: false,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::Network(ModelKind::MorpiPinn),
    train: Some(train_network),
    run: run_morpi_pinn,
    navigate: navigate_network,
    show_config: network_config,
};

/// The row of `pidr`.
pub const PIDR: MethodInfo = MethodInfo {
    id: "pidr",
    display: names::PIDR,
    kind: Kind::Learned,
    summary: "PiDR network (needs --model)",
    config_section: Some("pidr"),
    colour: PALETTE[1],
    paper_row: Some("PiDR"),
    pointwise: true,
    covariance: false,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::Network(ModelKind::Pidr),
    train: Some(train_network),
    run: run_pidr,
    navigate: navigate_network,
    show_config: network_config,
};

/// Loads a model directory and checks it holds a network of `kind`.
pub fn load_network(model: &Path, kind: pidr::ModelKind) -> Result<pidr::TrainedModel> {
    let m = pidr::TrainedModel::load_any(model)
        .with_context(|| format!("loading {}", model.display()))?;
    if m.kind() != kind {
        bail!(
            "{} holds a {} model, not {}",
            model.display(),
            m.kind().name(),
            kind.name()
        );
    }
    Ok(m)
}

/// The `--model` of a learned method, or the error that says how to get one.
pub fn model_dir<'a>(input: &NavigateInput<'a>) -> Result<&'a Path> {
    input.model.with_context(|| {
        format!(
            "--method {} needs --model MODEL_DIR (from `pidr-bench train --method {}`)",
            input.id,
            if input.id == names::PIDR_EKF_ID {
                "pidr"
            } else {
                input.id
            }
        )
    })
}

/// `navigate` with PiDR or MoRPI-PINN: the network of `--model` on the IMU stream (it maps
/// (t - t0, f, w) to the state and uses no initial state).
///
/// # Errors
/// A missing `--model`, one that does not load or holds the other kind of network.
pub fn navigate_network(input: &NavigateInput) -> Result<Trajectory> {
    use nav::Navigator;
    let kind = match input.id {
        id if id == PIDR.id => pidr::ModelKind::Pidr,
        id if id == MORPI_PINN.id => pidr::ModelKind::MorpiPinn,
        id => bail!("{id} is not a network"),
    };
    if let Some((_, path)) = input.config {
        bail!(
            "--method {} takes no --config ({} given): the model directory holds the network and its settings",
            input.id,
            path.display()
        );
    }
    let mut m = load_network(model_dir(input)?, kind)?;
    Ok(m.navigate_checked(input.imu, input.initial)?)
}

/// `--show-config` of PiDR and MoRPI-PINN: none (the model directory holds the network and
/// its settings).
///
/// # Errors
/// None.
pub fn network_config(id: &str) -> Result<String> {
    Ok(format!(
        "# {id} takes no --config: the model directory from `pidr-bench train --method {id}` holds the network and its settings\n"
    ))
}

/// Registry entry of `pidr`.
///
/// # Errors
/// The training's failure.
pub fn run_pidr(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    network_cells(ctx, split, pidr::ModelKind::Pidr, names::PIDR)
}

/// Registry entry of `morpi-pinn`.
///
/// # Errors
/// The training's failure.
pub fn run_morpi_pinn(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    network_cells(ctx, split, pidr::ModelKind::MorpiPinn, names::MORPI_PINN)
}

fn network_cells(
    ctx: &mut dyn MethodContext,
    split: &Split,
    kind: pidr::ModelKind,
    display: &str,
) -> Cells {
    let model = ctx.network(kind, split)?;
    Ok(split
        .test
        .iter()
        .map(|r| run_model(&model, display, r))
        .collect())
}

/// Runs a trained network on a record and scores it.
///
/// # Errors
/// Inference or evaluation failures.
pub fn run_model(
    model: &pidr::TrainedModel,
    display: &str,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let est = model
        .predict(&rec.imu)
        .with_context(|| format!("{display} on {}", rec.name))?;
    score(display, rec, &est)
}

/// `train --method pidr|morpi-pinn|pidr-ekf`: the network (PiDR for `pidr-ekf`) with the
/// `--config` (a PiDR configuration, default the paper's) seeded by `--seed`, a progress bar
/// on a terminal, the checkpoint, `loss_curve.csv` and, for PiDR, the PiDR-EKF measurement
/// noise from the training runs.
///
/// # Errors
/// A bad dataset or config (named), a training failure (a NaN loss names the step), I/O.
pub fn train_network(request: &TrainRequest) -> Result<String> {
    let kind = match request.method {
        id if id == MORPI_PINN.id => ModelKind::MorpiPinn,
        _ => ModelKind::Pidr,
    };
    let config = match request.config {
        Some(p) => PidrConfig::from_toml_str(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )
        .with_context(|| format!("config {}", p.display()))?,
        None => PidrConfig::paper(),
    }
    .with_seed(request.seed);
    let data = training_data(request.dataset, request.train, request.run)?;
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(config.training().max_epochs() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "[{bar:30}] epoch {pos}/{len} {elapsed_precise} eta {eta} {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let mut curve = String::from(pidr::EpochRecord::CSV_HEADER);
    curve.push('\n');
    let (model, report) = pidr::train(&config, kind, &data, |e| {
        bar.set_position(e.epoch as u64 + 1);
        bar.set_message(format!(
            "loss {:.3e} (data {:.2e}, phys {:.2e}) lr {:.0e}",
            e.loss.total, e.loss.data, e.loss.physics, e.learning_rate
        ));
        curve.push_str(&e.csv_row());
        curve.push('\n');
    })?;
    bar.finish_and_clear();
    let mut details = serde_json::Map::new();
    details.insert("method".into(), kind.name().into());
    details.insert("seed".into(), request.seed.into());
    store_dir_with(request, details, |staging| {
        model
            .save(staging)
            .with_context(|| format!("saving the model into {}", request.out.display()))?;
        sim::io::atomic::write_file(&staging.join("loss_curve.csv"), curve.as_bytes())?;
        if kind == ModelKind::Pidr {
            pidr::pidr_ekf::measurement_noise_from_training(&model, &data)?.save(staging)?;
        }
        Ok(())
    })?;
    Ok(format!(
        "trained {} on {} trajectories: {} steps in {:.1} s ({:.2} ms/step), stop: {:?}; model in {}",
        kind.name(),
        data.len(),
        report.steps,
        report.elapsed_s,
        1e3 * report.elapsed_s / report.steps.max(1) as f64,
        report.stop,
        request.out.display()
    ))
}
