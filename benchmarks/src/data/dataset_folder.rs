//! A built-in dataset written as a dataset folder (`simulate --dataset`): one run folder per
//! trajectory with that trajectory's IMU only, and `dataset.toml` (platform, splits, IMU names,
//! lever arms and mountings, rates, run, seeds), claimed and committed through `crate::output`.

use crate::output::{OutputDir, Reuse};
use anyhow::{Context, Result};
use sim::Scenario;
use std::path::Path;

/// A folder name for trajectory `name` (letters, digits, `-`, `_`, `.`; others become `_`).
fn folder_of(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || "-_.".contains(c) {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// Writes built-in dataset `name`, Monte Carlo run `run` of every scenario (the data
/// `reproduce --run run` uses), into `out`; `seed` replaces every scenario's master seed.
///
/// # Errors
/// An unknown dataset (the message lists them), an output directory that is not ours, a
/// simulation or I/O failure; nothing partial is left on failure. Returns the line to print.
pub fn write_dataset(
    name: &str,
    run: u64,
    seed: Option<u64>,
    out: &Path,
    force: bool,
    ideal: bool,
) -> Result<String> {
    let ds = sim::datasets::dataset(name)?;
    let dir = OutputDir::claim(out, "simulate", Reuse::Replace { force }, &[])?;
    let staging = dir.staging()?.to_path_buf();
    let mut entries = Vec::new();
    let mut cache: std::collections::BTreeMap<String, (Scenario, sim::SimulationOutput)> =
        Default::default();
    for t in &ds.trajectories {
        if !cache.contains_key(&t.scenario) {
            let mut scenario = sim::datasets::scenario(&t.scenario)?;
            if let Some(s) = seed {
                scenario = scenario.with_seed(s)?;
            }
            let output = sim::simulate(&scenario, run)
                .with_context(|| format!("simulating scenario {} (run {run})", t.scenario))?;
            cache.insert(t.scenario.clone(), (scenario, output));
        }
        let (scenario, output) = &cache[&t.scenario];
        let index = scenario
            .imu_index(&t.imu)
            .with_context(|| format!("scenario {} has no IMU {}", t.scenario, t.imu))?;
        let mut one = output.clone();
        one.imus = vec![output.imus[index].clone()];
        let folder = folder_of(&t.name);
        sim::io::write_run(&staging.join(&folder), &one, scenario, ideal)
            .with_context(|| format!("writing trajectory {} into {}", t.name, out.display()))?;
        let cfg = &scenario.imus()[index];
        let spec = &scenario.resolved_spec().imus[index];
        entries.push(crate::dataset_dir::TrajectoryEntry {
            name: t.name.clone(),
            dir: folder.clone(),
            scenario: t.scenario.clone(),
            scenario_seed: scenario.seed(),
            imu: t.imu.clone(),
            imu_file: format!("{folder}/imu-{}.csv", cfg.name),
            lever_arm_m: spec.lever_arm_m,
            mounting_deg: spec.mounting_deg,
            imu_rate_hz: scenario.imu_rate_hz(),
            gt_rate_hz: scenario.ground_truth().rate_hz,
            duration_s: scenario.duration_s(),
            earth_model: if scenario.earth_model().is_full() {
                "full"
            } else {
                "flat"
            }
            .into(),
            imu_figures: None,
            import: None,
            reference_sigma_m: None,
            current: None,
        });
    }
    let file = crate::dataset_dir::DatasetFile {
        name: ds.name.clone(),
        platform: match ds.platform {
            sim::datasets::Platform::Robot => "robot",
            sim::datasets::Platform::Auv => "auv",
        }
        .into(),
        description: ds.description.clone(),
        run,
        trajectories: entries,
        splits: ds
            .splits
            .iter()
            .map(|s| crate::dataset_dir::SplitEntry {
                name: s.name.clone(),
                train: s.train.clone(),
                test: s.test.clone(),
            })
            .collect(),
    };
    let seed_arg = seed.map_or_else(String::new, |s| format!(" --seed {s}"));
    let text = format!(
        "# Built-in dataset {} written by `pidr-bench simulate --dataset {} --run {run}{seed_arg}`.\n{}",
        ds.name,
        ds.name,
        toml::to_string(&file).context("serialising dataset.toml")?
    );
    sim::io::atomic::write_file(
        &staging.join(crate::dataset_dir::DATASET_FILE),
        text.as_bytes(),
    )?;
    let mut details = serde_json::Map::new();
    details.insert("dataset".into(), ds.name.clone().into());
    details.insert("run".into(), run.into());
    if let Some(s) = seed {
        details.insert("seed".into(), s.into());
    }
    dir.commit(details)?;
    Ok(format!(
        "wrote dataset {} (run {run}{seed_arg}, {} trajectories) into {}",
        ds.name,
        ds.trajectories.len(),
        out.display()
    ))
}
