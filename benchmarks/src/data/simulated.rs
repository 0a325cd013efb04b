//! Dataset preparation: simulate each scenario of a built-in dataset once and cut it into the
//! paper's trajectories (one IMU of one scenario each), with sparse noisy GT for training and
//! initialisation and the noise-free truth at the GT epochs for evaluation.

use crate::vocabulary::record::{plane_of, truth_at_epochs, GtNoise, TrajectoryRecord};
use anyhow::{Context, Result};
use baselines::metrics::{polyline_length, ErrorPlane};
use rayon::prelude::*;
use sim::{Scenario, SimulationOutput};
use std::collections::BTreeMap;

/// Cuts one simulated scenario into the records of the named IMUs.
///
/// # Errors
/// An IMU name that is not in the scenario.
pub fn records_of(
    out: &SimulationOutput,
    scenario: &Scenario,
    plane: ErrorPlane,
    wanted: &[(String, String)],
) -> Result<Vec<TrajectoryRecord>> {
    let full_earth = scenario.earth_model().is_full();
    let truth = out.truth_trajectory();
    let truth_at_gt = truth_at_epochs(&truth, &out.gt);
    let d = polyline_length(&truth, plane);
    wanted
        .iter()
        .map(|(traj, imu_name)| {
            let imu = out
                .imus
                .iter()
                .find(|i| &i.name == imu_name)
                .with_context(|| format!("scenario {} has no IMU {imu_name}", out.scenario))?;
            let cfg = scenario
                .imus()
                .iter()
                .find(|i| &i.name == imu_name)
                .with_context(|| format!("scenario {} has no IMU {imu_name}", out.scenario))?;
            let duration = truth.last().map_or(0.0, |p| p.t) - truth.first().map_or(0.0, |p| p.t);
            Ok(TrajectoryRecord {
                name: traj.clone(),
                scenario: out.scenario.clone(),
                imu_name: imu_name.clone(),
                imu: imu.rates.clone(),
                gt: out.gt.clone(),
                truth_at_gt: truth_at_gt.clone(),
                truth: truth.clone(),
                path_length_m: d,
                plane,
                full_earth,
                drift: drift_inputs(&cfg.model, scenario, d, duration),
                imu_figures: None,
                gt_noise: Some(GtNoise::of_scenario(scenario.ground_truth())),
                imu_lever_arm_m: crate::vocabulary::record::lever_arm_in_imu_axes(&cfg.mounting),
                current: crate::vocabulary::record::current_prior_of(scenario),
                scored_against_gt: false,
            })
        })
        .collect()
}

/// Simulates every scenario of built-in dataset `name` (Monte Carlo run `run`) in parallel and
/// returns its trajectories by name.
///
/// # Errors
/// An unknown dataset or a simulation failure.
pub fn load_dataset(name: &str, run: u64) -> Result<BTreeMap<String, TrajectoryRecord>> {
    load_trajectories(name, run, None)
}

/// [`load_dataset`] restricted to the trajectories `only` (all of them for `None`): only
/// their scenarios are simulated.
///
/// # Errors
/// An unknown dataset or trajectory, or a simulation failure.
pub fn load_trajectories(
    name: &str,
    run: u64,
    only: Option<&[String]>,
) -> Result<BTreeMap<String, TrajectoryRecord>> {
    let ds = sim::datasets::dataset(name)?;
    if let Some(only) = only {
        if let Some(n) = only.iter().find(|n| ds.trajectory(n).is_none()) {
            anyhow::bail!("dataset {name} has no trajectory {n}");
        }
    }
    let mut by_scenario: BTreeMap<String, Vec<(String, String)>> = BTreeMap::new();
    for t in ds
        .trajectories
        .iter()
        .filter(|t| only.is_none_or(|o| o.contains(&t.name)))
    {
        by_scenario
            .entry(t.scenario.clone())
            .or_default()
            .push((t.name.clone(), t.imu.clone()));
    }
    let plane = plane_of(name);
    let lists: Vec<(String, Vec<(String, String)>)> = by_scenario.into_iter().collect();
    let records = lists
        .par_iter()
        .map(|(scen, wanted)| {
            let scenario = sim::datasets::scenario(scen)?;
            simulate_records(&scenario, run, plane, wanted)
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(records
        .into_iter()
        .flatten()
        .map(|r| (r.name.clone(), r))
        .collect())
}

/// Simulates one scenario and cuts it into records.
///
/// # Errors
/// A simulation failure or an unknown IMU name.
pub fn simulate_records(
    scenario: &Scenario,
    run: u64,
    plane: ErrorPlane,
    wanted: &[(String, String)],
) -> Result<Vec<TrajectoryRecord>> {
    // the experiments navigate on rate samples only
    let out = sim::simulate_streams(scenario, run, sim::ImuStreams::Rates)
        .with_context(|| format!("simulating {} (run {run})", scenario.name()))?;
    records_of(&out, scenario, plane, wanted)
}

/// The closed-form drift inputs of an IMU error model: white-noise densities, the one-axis
/// bias (root-sum-square of the Gauss-Markov in-run sigma and the turn-on bias, drawn or
/// fixed), the GT initialisation errors, and the mean speed over the path.
pub fn drift_inputs(
    model: &sim::imu_errors::ImuErrorModel,
    scenario: &Scenario,
    path_length: f64,
    duration: f64,
) -> baselines::drift::DriftInputs {
    let bias = |t: &sim::imu_errors::TriadErrors| {
        let fixed = t.turn_on_fixed().norm() / 3f64.sqrt();
        (t.gauss_markov_sigma().powi(2) + t.turn_on_sigma().powi(2) + fixed * fixed).sqrt()
    };
    let gt = scenario.ground_truth();
    baselines::drift::DriftInputs {
        accel_noise_density: model.accel().noise_density(),
        accel_bias: bias(model.accel()),
        gyro_noise_density: model.gyro().noise_density(),
        gyro_bias: bias(model.gyro()),
        tilt: gt.attitude_sigma_rad[0],
        initial_velocity_error: gt.velocity_sigma_mps[0],
        speed: if duration > 0.0 {
            path_length / duration
        } else {
            0.0
        },
        gravity: nav::earth::normal_gravity(scenario.origin().lat, scenario.origin().height),
    }
}
