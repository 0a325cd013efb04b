//! `pidr-bench simulate`: one scenario into truth, IMU and GT files, or a whole built-in
//! dataset into one such folder per trajectory plus `dataset.toml`.

use crate::cli::SimulateArgs;
use crate::data::dataset_folder::write_dataset;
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
        eprintln!(
            "{}",
            write_dataset(name, run, args.seed, out, args.force, args.ideal)?
        );
        return Ok(());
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
