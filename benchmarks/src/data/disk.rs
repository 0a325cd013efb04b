//! Trajectory records from a dataset folder on disk (`dataset.toml`, see
//! [`crate::dataset_dir`]): simulated data written by `simulate --dataset`, or a recording
//! brought into the same layout. A folder with `truth.csv` is scored against its noise-free
//! truth at the GT epochs (as `reproduce` scores); one without it (a real recording) against its
//! GT, with the path length from the GT with its noise inflation removed.
//!
//! A GT at its own times (a real reference is never on the IMU's epochs) is put onto the IMU's
//! epochs ([`baselines::epochs::on_imu_epochs`]) for everything that needs it there (training
//! pairs, the initial state, NEES); the IMU stream is cut to start at the first fix's epoch
//! (every method starts from the first GT sample at the first IMU sample) and, where it runs on
//! more than one GT interval past the last fix, to end at the last fix's epoch. Simulated GT is
//! on the IMU's epochs and spans the run: nothing changes for it. A recording whose entry gives
//! IMU figures (`[trajectories.imu_figures]`) has its drift inputs and filters matched to them.

use super::simulated::drift_inputs;
use crate::dataset_dir::DatasetFile;
use crate::vocabulary::record::{plane_of_platform, truth_at_epochs, GtNoise, TrajectoryRecord};
use anyhow::{Context, Result};
use baselines::metrics::{path_length_denoised, polyline_length};
use std::path::Path;

/// The IMU cut to the GT's span and the GT on the IMU's epochs (see the module doc).
///
/// # Errors
/// A GT with no IMU epoch inside its span, or one that does not increase.
pub fn on_imu_epochs(
    imu: &[nav::ImuSample],
    reference: &[nav::PoseSample],
) -> Result<(Vec<nav::ImuSample>, nav::Trajectory)> {
    let imu_t: Vec<f64> = imu.iter().map(|s| s.t).collect();
    let on = baselines::epochs::on_imu_epochs(&imu_t, reference)?;
    let n = reference.len();
    let interval = if n > 1 {
        (reference[n - 1].t - reference[0].t) / (n - 1) as f64
    } else {
        0.0
    };
    let tail = imu_t[imu_t.len() - 1] - reference[n - 1].t;
    let last = if tail > interval {
        on.last
    } else {
        imu.len() - 1
    };
    Ok((imu[on.first..=last].to_vec(), on.reference))
}

/// The drift inputs of a recording whose dataset entry gives its IMU figures: the densities and
/// bias sigmas, no initialisation errors, the mean speed, standard gravity (or the normal
/// gravity at the first fix's latitude).
fn figures_drift(
    f: &baselines::ekf::ImuFigures,
    gt: &[nav::PoseSample],
    path_length: f64,
    duration: f64,
) -> baselines::drift::DriftInputs {
    baselines::drift::DriftInputs {
        accel_noise_density: f.accel_noise_density,
        accel_bias: f.accel_turn_on_bias,
        gyro_noise_density: f.gyro_noise_density,
        gyro_bias: f.gyro_turn_on_bias,
        tilt: 0.0,
        initial_velocity_error: 0.0,
        speed: if duration > 0.0 {
            path_length / duration
        } else {
            0.0
        },
        gravity: gt
            .first()
            .and_then(|g| g.geodetic)
            .map_or(nav::units::STANDARD_GRAVITY, |g| {
                nav::earth::normal_gravity(g.lat, g.height)
            }),
    }
}

/// The records `names` of the dataset folder `dir`.
///
/// # Errors
/// A name that is not in `dataset.toml` (the message lists them), a file that does not read.
pub fn records_from_dir(
    dir: &Path,
    file: &DatasetFile,
    names: &[String],
) -> Result<Vec<TrajectoryRecord>> {
    let platform = file.platform()?;
    let plane = plane_of_platform(platform);
    names
        .iter()
        .map(|n| {
            let t = file.trajectory(n).with_context(|| {
                format!(
                    "{}: no trajectory {n}; available: {}",
                    dir.join(crate::dataset_dir::DATASET_FILE).display(),
                    file.names().join(", ")
                )
            })?;
            let run = dir.join(&t.dir);
            let read = |f: &str| {
                let p = run.join(f);
                sim::io::read_poses(&p).with_context(|| format!("reading {}", p.display()))
            };
            let reference = read("gt.csv")?;
            let imu_path = dir.join(&t.imu_file);
            let imu_all = sim::io::read_imu(&imu_path)
                .with_context(|| format!("reading {}", imu_path.display()))?;
            let (imu, gt) = on_imu_epochs(&imu_all, &reference).with_context(|| {
                format!(
                    "{}: the GT against {}",
                    run.join("gt.csv").display(),
                    imu_path.display()
                )
            })?;
            let noise_free = run.join("truth.csv").is_file();
            let (truth, truth_at_gt, d) = if noise_free {
                let truth = read("truth.csv")?;
                let at = truth_at_epochs(&truth, &gt);
                let d = polyline_length(&truth, plane);
                (truth, at, d)
            } else {
                (
                    gt.clone(),
                    gt.clone(),
                    path_length_denoised(&reference, plane),
                )
            };
            let duration = truth.last().map_or(0.0, |p| p.t) - truth.first().map_or(0.0, |p| p.t);
            // the error magnitudes of the closed-form drift reference, where the run says them
            let scenario = sim::Scenario::load(&run.join("scenario.toml")).ok();
            let imu_figures = t.imu_figures.clone();
            let drift = match (&scenario, &imu_figures) {
                (Some(s), _) => s
                    .imus()
                    .iter()
                    .find(|i| i.name == t.imu)
                    .map(|cfg| drift_inputs(&cfg.model, s, d, duration)),
                (None, Some(f)) => Some(figures_drift(&f.to_si(0.0), &gt, d, duration)),
                (None, None) => None,
            };
            Ok(TrajectoryRecord {
                name: t.name.clone(),
                scenario: format!("{}:{}", dir.display(), t.scenario),
                imu_name: t.imu.clone(),
                imu,
                gt,
                truth_at_gt,
                truth,
                path_length_m: d,
                plane,
                full_earth: t.earth_model == "full",
                drift: drift.unwrap_or_default(),
                imu_figures,
                gt_noise: match (&scenario, t.reference_sigma_m) {
                    (Some(s), _) => Some(GtNoise::of_scenario(s.ground_truth())),
                    (None, Some(sigma)) => Some(GtNoise::position_only(sigma)),
                    (None, None) => None,
                },
                imu_lever_arm_m: {
                    let [r, p, y] = t.mounting_deg.map(|a| a * nav::units::DEG);
                    let arm = nav::Vec3::from_vector(t.lever_arm_m.into());
                    crate::vocabulary::record::lever_arm_in_imu_axes(
                        &sim::ideal_imu::Mounting::new(arm, r, p, y),
                    )
                },
                current: match (&scenario, &t.current) {
                    (Some(s), _) => crate::vocabulary::record::current_prior_of(s),
                    (None, Some(c)) => Some(crate::vocabulary::record::current_prior(c)),
                    (None, None) => None,
                },
                scored_against_gt: !noise_free,
            })
        })
        .collect()
}
