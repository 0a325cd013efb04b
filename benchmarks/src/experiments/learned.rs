//! Learned methods (PiDR, PiDR-EKF, MoRPI-PINN) behind the command line and the experiments:
//! loading a trained model directory and running it on one IMU stream.

use crate::experiments::data::TrajectoryRecord;
use crate::experiments::methods::{names, run_model, Evaluation};
use crate::registry::{Cells, Fit, MethodContext, NavigateInput, Split};
use anyhow::{bail, Context, Result};
use nav::{ImuSample, Trajectory};
use std::path::Path;

/// Loads a model directory and checks it holds a network of `kind`.
fn load_network(model: &Path, kind: pidr::ModelKind) -> Result<pidr::TrainedModel> {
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
fn model_dir<'a>(input: &NavigateInput<'a>) -> Result<&'a Path> {
    input.model.with_context(|| {
        format!(
            "--method {} needs --model MODEL_DIR (from `pidr-bench train --method {}`)",
            input.id,
            if input.id == crate::registry::names::PIDR_EKF_ID {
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
    let kind = match crate::registry::builtin(input.id)?.fit {
        Fit::Network(k) => k,
        _ => bail!("{} is not a network", input.id),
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

/// `navigate` with PiDR-EKF: the PiDR network of `--model` fused in the error-state EKF, the
/// `--config` a PiDR-EKF configuration; prints the filter's NIS verdict on stderr.
///
/// # Errors
/// A missing or wrong `--model`, a bad config, filter failures.
pub fn navigate_pidr_ekf(input: &NavigateInput) -> Result<Trajectory> {
    use nav::Navigator;
    let model = model_dir(input)?;
    let cfg = match input.config {
        Some((text, path)) => pidr::PidrEkfConfig::from_toml_str(text)
            .with_context(|| format!("config {}", path.display()))?,
        None => pidr::PidrEkfConfig::from_toml_str("")?,
    };
    let mut f =
        pidr::PidrEkf::load(model, cfg).with_context(|| format!("loading {}", model.display()))?;
    let est = f.navigate_checked(input.imu, input.initial)?;
    if let Some(Ok(Some(nis))) = f.last_run().map(|r| r.nis_summary()) {
        let s = baselines::ekf::ConsistencySummary {
            dof: nis.dof,
            count: nis.count,
            mean: nis.mean,
            interval: nis.mean_interval,
        };
        eprintln!(
            "PiDR-EKF NIS: mean {:.3} over {} updates of {} dof (95 % interval of a consistent filter {:.3} to {:.3}): {}",
            nis.mean, nis.count, nis.dof, nis.mean_interval.0, nis.mean_interval.1, s.verdict()
        );
    }
    Ok(est)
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

/// `--show-config` of PiDR-EKF: every key with its default.
///
/// # Errors
/// Serialisation failures (none for the defaults).
pub fn pidr_ekf_config_text(id: &str) -> Result<String> {
    Ok(format!(
        "# {id}: every key with its default\n{}",
        toml::to_string(&pidr::PidrEkfSpec::default())?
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

/// Registry entry of `pidr-ekf`: the PiDR network of the split (the one `pidr` uses), its
/// measurement noise from the training records, then every test record.
///
/// # Errors
/// The training's failure.
pub fn run_pidr_ekf_split(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    let model = ctx.network(pidr::ModelKind::Pidr, split)?;
    let noise = pidr_ekf_noise(&model, split.train);
    let section = *ctx.pidr_ekf();
    Ok(split
        .test
        .iter()
        .map(|r| run_pidr_ekf(&model, &section, &noise, r))
        .collect())
}

/// The PiDR-EKF configuration for one record: the profile's validated `[pidr_ekf]` section, with the
/// filter's mechanization (flat or full) and the recording IMU's noise densities and turn-on
/// bias sigmas, in SI as the simulation knows them ([`baselines::ekf::FilterParams::with_imu`];
/// a user of `navigate` sets them in the config). The turn-on sigmas are floored at 1e-3 mg and
/// 1e-3 deg/h (an ideal IMU still gets a positive-definite initial covariance).
///
/// # Errors
/// An IMU without white noise (names the field).
pub fn pidr_ekf_config(
    section: &pidr::PidrEkfConfig,
    rec: &TrajectoryRecord,
) -> Result<pidr::PidrEkfConfig> {
    use nav::units::{DEG_PER_H, MILLI_G};
    let mechanization = if rec.full_earth {
        baselines::ins::MechanizationKind::Full
    } else {
        baselines::ins::MechanizationKind::Flat
    };
    let d = &rec.drift;
    if let Some(f) = &rec.imu_figures {
        // a recording's own figures (imported): what they do not give stays configured
        let filter = f.match_filter(section.filter().with_mechanization(mechanization))?;
        return Ok(section.with_filter(filter));
    }
    let filter = section
        .filter()
        .with_mechanization(mechanization)
        .with_imu(&baselines::ekf::ImuFigures {
            accel_noise_density: d.accel_noise_density,
            gyro_noise_density: d.gyro_noise_density,
            accel_turn_on_bias: d.accel_bias.max(1e-3 * MILLI_G),
            gyro_turn_on_bias: d.gyro_bias.max(1e-3 * DEG_PER_H),
        })?;
    Ok(section.with_filter(filter))
}

/// The PiDR-EKF measurement noise R of a trained model: the network's error statistics on
/// its training records (compute it once per model, not per test trajectory: it runs the
/// network over every training sample).
///
/// # Errors
/// Malformed training records or a failure of the network.
pub fn pidr_ekf_noise(
    model: &pidr::TrainedModel,
    train: &[TrajectoryRecord],
) -> Result<pidr::pidr_ekf::MeasurementNoise> {
    let data = train
        .iter()
        .map(|r| r.training_data())
        .collect::<Result<Vec<_>>>()?;
    let source = |imu: &[ImuSample]| model.predict(imu);
    Ok(pidr::pidr_ekf::measurement_noise_from_training(
        &source, &data,
    )?)
}

/// Runs PiDR-EKF (the trained PiDR model's outputs fused in the error-state EKF) on a test
/// record with the measurement noise `noise` (from [`pidr_ekf_noise`]; an error there is
/// reported for this record).
///
/// # Errors
/// The noise's error, filter or evaluation failures, naming the trajectory.
pub fn run_pidr_ekf(
    model: &pidr::TrainedModel,
    config: &pidr::PidrEkfConfig,
    noise: &Result<pidr::pidr_ekf::MeasurementNoise>,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let cfg = pidr_ekf_config(config, rec)?;
    let noise = match noise {
        Ok(n) => n.clone(),
        Err(e) => anyhow::bail!("PiDR-EKF measurement noise for {}: {e:#}", rec.name),
    };
    use crate::experiments::methods::{reference_index, score, FilterConsistency, Statistic};
    let source = |imu: &[ImuSample]| model.predict(imu);
    let mut filter = pidr::PidrEkf::new(source, cfg, noise)?;
    let index = reference_index(&rec.imu, &rec.truth_at_gt);
    let mut nees = Vec::new();
    let est = filter
        .run_observed(&rec.imu, &rec.initial(), |k, ekf| {
            if let Some(j) = index[k] {
                let v = ekf
                    .nees_position(&rec.truth_at_gt[j])
                    .map_err(pidr::pidr_ekf::from_baselines)?;
                nees.push(v);
            }
            Ok(())
        })
        .with_context(|| format!("PiDR-EKF on {}", rec.name))?;
    let mut e = score(names::PIDR_EKF, rec, &est)?;
    let nis = filter
        .last_run()
        .map(|r| (r.updates.iter().map(|u| u.nis).collect::<Vec<_>>(), r.dof))
        .unwrap_or_default();
    e.consistency = Some(FilterConsistency {
        nees_position: Statistic::of(&nees, 3)?,
        nis: Statistic::of(&nis.0, nis.1.max(1))?,
    });
    Ok(e)
}
