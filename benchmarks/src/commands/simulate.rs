//! `pidr-bench simulate`: one scenario into truth, IMU and GT files, or a whole built-in
//! dataset into one such folder per trajectory plus `dataset.toml`.

use crate::cli::SimulateArgs;
use crate::output::{OutputDir, Reuse, MANIFEST_FILE};
use anyhow::{Context, Result};
use sim::Scenario;
use std::path::Path;

/// Loads a scenario from a TOML path or a built-in name.
///
/// # Errors
/// A file that does not parse or validate (the message names the field), or an unknown
/// built-in name (the message lists the available ones).
pub fn load_scenario(arg: &str) -> Result<Scenario> {
    let path = Path::new(arg);
    if path.extension().is_some_and(|e| e == "toml") || path.is_file() {
        Scenario::load(path).with_context(|| format!("loading scenario {}", path.display()))
    } else {
        Ok(sim::datasets::scenario(arg)?)
    }
}

/// The text printed by `simulate --list`.
pub fn listing() -> String {
    let mut s = String::from("built-in scenarios:\n");
    for n in sim::datasets::names() {
        s.push_str(&format!("  {n}\n"));
    }
    s.push_str("built-in datasets:\n");
    for n in sim::datasets::dataset_names() {
        let d = sim::datasets::dataset(n)
            .map(|d| d.description)
            .unwrap_or_default();
        s.push_str(&format!("  {n}: {d}\n"));
    }
    s.push_str("IMU presets:\n");
    for n in sim::presets::names() {
        s.push_str(&format!("  {n}\n"));
    }
    s
}

/// Runs `simulate`.
///
/// # Errors
/// Bad scenario, an output directory that is not ours (see [`crate::output`]), I/O failure;
/// nothing partial is left on failure.
pub fn run(args: SimulateArgs) -> Result<()> {
    if args.list {
        print!("{}", listing());
        return Ok(());
    }
    if let (Some(name), Some(out)) = (args.dataset.as_deref(), args.out.as_deref()) {
        let run = args.run.unwrap_or(1);
        return write_dataset(name, run, args.seed, out, args.force, args.ideal);
    }
    let (Some(name), Some(out)) = (args.scenario.as_deref(), args.out.as_deref()) else {
        anyhow::bail!("--scenario (or --dataset) and --out are required (or use --list)");
    };
    let mut scenario = load_scenario(name)?;
    if let Some(seed) = args.seed {
        scenario = scenario.with_seed(seed)?;
    }
    let run = args.run.unwrap_or(0);
    let output = sim::simulate(&scenario, run)
        .with_context(|| format!("simulating scenario {} (run {run})", scenario.name()))?;
    let scenario_file = Path::new(name);
    let dir = OutputDir::claim(
        out,
        "simulate",
        Reuse::Replace { force: args.force },
        &[scenario_file],
    )?;
    let staging = dir.staging()?.to_path_buf();
    sim::io::write_run(&staging, &output, &scenario, args.ideal)
        .with_context(|| format!("writing {}", out.display()))?;
    // the run's own manifest (seed, scenario hash, ...) becomes the directory's manifest
    let manifest_path = staging.join(MANIFEST_FILE);
    let details = match serde_json::from_str(&std::fs::read_to_string(&manifest_path)?)? {
        serde_json::Value::Object(m) => m,
        _ => anyhow::bail!("{}: not a JSON object", manifest_path.display()),
    };
    dir.commit(details)?;
    eprintln!(
        "simulated {} (seed {}, run {run}, {} IMU(s), {} epochs) into {}",
        scenario.name(),
        scenario.seed(),
        output.imus.len(),
        output.truth.len(),
        out.display()
    );
    Ok(())
}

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
/// simulation or I/O failure; nothing partial is left on failure.
fn write_dataset(
    name: &str,
    run: u64,
    seed: Option<u64>,
    out: &Path,
    force: bool,
    ideal: bool,
) -> Result<()> {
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
    eprintln!(
        "wrote dataset {} (run {run}{seed_arg}, {} trajectories) into {}",
        ds.name,
        ds.trajectories.len(),
        out.display()
    );
    Ok(())
}
