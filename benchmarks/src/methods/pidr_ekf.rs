//! PiDR-EKF: the PiDR network's outputs fused in the 15-state error-state EKF, its
//! measurement noise R from the network's errors on its training runs, its filter matched to a
//! recording's IMU (mechanization, noise densities and turn-on biases: the simulation's, or an
//! imported dataset's figures). Its row, its run on a split (the PiDR network the split's `pidr`
//! row uses), its `navigate` and its configuration text; `train` trains its PiDR network
//! ([`super::networks::train_network`]).

use super::networks::{model_dir, train_network};
use super::shared::from_reference;
use crate::vocabulary::evaluation::{score, Evaluation, FilterConsistency, NeesAtReference};
use crate::vocabulary::method::{
    Cells, Fit, Kind, MethodContext, MethodInfo, NavigateInput, Split,
};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use nav::{ImuSample, Trajectory};
use reports::PALETTE;
use sim::datasets::Platform;

/// The row of `pidr-ekf`.
pub const PIDR_EKF: MethodInfo = MethodInfo {
    id: names::PIDR_EKF_ID,
    display: names::PIDR_EKF,
    kind: Kind::Learned,
    summary: "PiDR outputs fused in the error-state EKF (needs --model of PiDR)",
    config_section: Some("pidr_ekf"),
    colour: PALETTE[2],
    paper_row: Some("PiDR-EKF"),
    pointwise: false,
    covariance: true,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::Network(pidr::ModelKind::Pidr),
    train: Some(train_network),
    run: run_pidr_ekf_split,
    navigate: navigate_pidr_ekf,
    show_config: pidr_ekf_config_text,
};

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
        return Ok(section.with_filter(from_reference(filter, rec)?));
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
    Ok(section.with_filter(from_reference(filter, rec)?))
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
    let source = |imu: &[ImuSample]| model.predict(imu);
    let mut filter = pidr::PidrEkf::new(source, cfg, noise)?;
    let mut nees = NeesAtReference::new(rec);
    let est = filter
        .run_observed(&rec.imu, &rec.initial(), |k, ekf| {
            nees.observe(k, |truth, var| {
                ekf.position_check_against(truth, var)
                    .map_err(pidr::pidr_ekf::from_baselines)
            })
        })
        .with_context(|| format!("PiDR-EKF on {}", rec.name))?;
    let mut e = score(names::PIDR_EKF, rec, &est)?;
    let (nis, dof) = filter
        .last_run()
        .map(|r| (r.updates.iter().map(|u| [u.t, u.nis]).collect(), r.dof))
        .unwrap_or_default();
    e.consistency = Some(FilterConsistency::of(nees, nis, dof)?);
    Ok(e)
}
