//! Learned methods (PiDR, PiDR-EKF, MoRPI-PINN) behind the command line and the experiments:
//! loading a trained model directory and running it on one IMU stream.

use crate::cli::Method;
use crate::experiments::data::TrajectoryRecord;
use crate::experiments::methods::Evaluation;
use anyhow::{bail, Context, Result};
use nav::{ImuSample, PoseSample, Trajectory};
use std::path::Path;

/// Runs a learned method from a model directory written by `pidr-bench train`; `config` is
/// the PiDR-EKF configuration (TOML body) for `pidr-ekf`.
///
/// # Errors
/// A model directory that does not load or holds the other kind of network.
pub fn navigate_with_model(
    method: Method,
    model: &Path,
    config: Option<&str>,
    imu: &[ImuSample],
    initial: &PoseSample,
    _gt: &[PoseSample],
) -> Result<Trajectory> {
    use nav::Navigator;
    let expect = |m: &pidr::TrainedModel, kind: pidr::ModelKind| -> Result<()> {
        if m.kind() != kind {
            bail!(
                "{} holds a {} model, not {}",
                model.display(),
                m.kind().name(),
                kind.name()
            );
        }
        Ok(())
    };
    match method {
        Method::Pidr | Method::MorpiPinn => {
            let kind = if method == Method::Pidr {
                pidr::ModelKind::Pidr
            } else {
                pidr::ModelKind::MorpiPinn
            };
            let mut m = pidr::TrainedModel::load_any(model)
                .with_context(|| format!("loading {}", model.display()))?;
            expect(&m, kind)?;
            // the network maps (t - t0, f, w) to the state; it uses no initial state
            Ok(m.navigate_checked(imu, initial)?)
        }
        Method::PidrEkf => {
            let cfg = pidr::PidrEkfConfig::from_toml_str(config.unwrap_or(""))?;
            let mut f = pidr::PidrEkf::load(model, cfg)
                .with_context(|| format!("loading {}", model.display()))?;
            let est = f.navigate_checked(imu, initial)?;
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
        other => bail!("{other:?} is not a learned method"),
    }
}

/// The PiDR-EKF configuration for one record: the profile's `[pidr_ekf]` section, with the
/// filter's mechanization (flat or full) and IMU noise taken from the recording IMU (the
/// experiment knows them; a user of `navigate` sets them in the config).
///
/// # Errors
/// A section that does not parse or validate (names the field).
pub fn pidr_ekf_config(section: &str, rec: &TrajectoryRecord) -> Result<pidr::PidrEkfConfig> {
    use nav::units::{DEG_PER_H, DEG_PER_S_PER_SQRT_HZ, MICRO_G_PER_SQRT_HZ, MILLI_G};
    let mut spec = pidr::PidrEkfSpec::from_toml(section)?;
    spec.filter.mechanization = if rec.full_earth {
        baselines::ins::MechanizationKind::Full
    } else {
        baselines::ins::MechanizationKind::Flat
    };
    let d = &rec.drift;
    let n = &mut spec.filter.noise;
    n.accel_noise_density_ug_per_sqrt_hz = d.accel_noise_density / MICRO_G_PER_SQRT_HZ;
    n.gyro_noise_density_deg_per_s_per_sqrt_hz = d.gyro_noise_density / DEG_PER_S_PER_SQRT_HZ;
    spec.filter.initial.accel_bias_mg = (d.accel_bias / MILLI_G).max(1e-3);
    spec.filter.initial.gyro_bias_deg_per_h = (d.gyro_bias / DEG_PER_H).max(1e-3);
    Ok(spec.validate()?)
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
    config: &str,
    noise: &Result<pidr::pidr_ekf::MeasurementNoise>,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let cfg = pidr_ekf_config(config, rec)?;
    let noise = match noise {
        Ok(n) => n.clone(),
        Err(e) => anyhow::bail!("PiDR-EKF measurement noise for {}: {e:#}", rec.name),
    };
    use crate::experiments::methods::{
        names, reference_index, score, FilterConsistency, Statistic,
    };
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
