//! `pidr-bench benchmark`: the methods on a dataset folder (simulated by `simulate --dataset`,
//! or a recording in the same layout): the learned ones trained and MoRPI fitted on the
//! split's training trajectories, all scored on its test trajectories beside the floors, into
//! the same kind of tables, figures and report as `reproduce`.

use crate::cli::BenchmarkArgs;
use crate::data::disk::records_from_dir;
use crate::dataset_dir::DatasetFile;
use crate::experiments::parts;
use crate::experiments::profile::Profile;
use crate::experiments::render;
use crate::experiments::results::{StudyResults, RESULTS_VERSION};
use crate::experiments::study::{hex, Study};
use crate::output::{OutputDir, Reuse};
use anyhow::{Context, Result};
use sha2::{Digest, Sha256};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

/// The methods whose filter is matched to the recording IMU's noise densities and bias sigmas
/// (`methods::pidr_ekf::pidr_ekf_config`): they cannot run without them.
const NEEDS_IMU_FIGURES: [&str; 2] = [
    crate::registry::names::PIDR_EKF_ID,
    crate::registry::names::WINDOW_EKF_ID,
];

/// One error before any training when a method that needs the IMU's figures would run on a
/// recording that has none (an imported log with no static window and no `imu.preset`).
///
/// # Errors
/// That case, naming the recordings, the methods and the map key.
fn check_imu_figures(
    dataset: &Path,
    profile: &Profile,
    methods: &[String],
    platform: sim::datasets::Platform,
    train: &[crate::vocabulary::record::TrajectoryRecord],
    test: &[crate::vocabulary::record::TrajectoryRecord],
) -> Result<()> {
    let ids: Vec<String> = if methods.is_empty() {
        profile.methods(platform).to_vec()
    } else {
        methods.to_vec()
    };
    let needing: Vec<&str> = NEEDS_IMU_FIGURES
        .iter()
        .copied()
        .filter(|id| ids.iter().any(|m| m == id))
        .collect();
    let missing: Vec<&str> = train
        .iter()
        .chain(test)
        .filter(|r| r.drift.accel_noise_density <= 0.0 || r.drift.gyro_noise_density <= 0.0)
        .map(|r| r.name.as_str())
        .collect();
    if needing.is_empty() || missing.is_empty() {
        return Ok(());
    }
    anyhow::bail!(
        "{}: the recording(s) {} have no IMU noise figures, which {} need: import them again with `preset = \"<name or file>\"` in the map's [imu] table (built-in presets: {}), or from a log with a static window; or leave those methods out with --methods",
        dataset.join(crate::dataset_dir::DATASET_FILE).display(),
        missing.join(", "),
        needing.join(", "),
        sim::presets::names().join(", ")
    )
}

/// Runs `benchmark`.
///
/// # Errors
/// A folder without `dataset.toml`, an unknown split, trajectory or method (each named with the
/// allowed values), an output directory that is not ours, training or I/O failures; nothing
/// partial is left.
pub fn run(args: BenchmarkArgs) -> Result<()> {
    let file = DatasetFile::read(&args.dataset)?;
    let platform = file.platform()?;
    let split = match &args.split {
        Some(name) => file
            .splits
            .iter()
            .find(|s| &s.name == name)
            .with_context(|| {
                format!(
                    "{}: no split {name}; splits: {}",
                    args.dataset.display(),
                    file.splits
                        .iter()
                        .map(|s| s.name.as_str())
                        .collect::<Vec<_>>()
                        .join(", ")
                )
            })?,
        None => file
            .splits
            .first()
            .with_context(|| format!("{}: dataset.toml has no split", args.dataset.display()))?,
    };
    let profile = Profile::load(&args.profile)?;
    let profile_path = Path::new(&args.profile);
    // refuse a bad --out (or method list) before any training
    crate::output::check_dir(
        &args.out,
        "benchmark",
        Reuse::Replace { force: args.force },
        &[&args.dataset, profile_path],
    )?;
    let train = records_from_dir(&args.dataset, &file, &split.train)?;
    let test = records_from_dir(&args.dataset, &file, &split.test)?;
    check_imu_figures(
        &args.dataset,
        &profile,
        &args.methods,
        platform,
        &train,
        &test,
    )?;
    let start = Instant::now();
    let mut study = Study::new(
        profile.clone(),
        file.run,
        args.seed,
        std::io::stderr().is_terminal(),
    );
    let part = parts::benchmark(
        &mut study,
        &file.name,
        platform,
        &split.name,
        &train,
        &test,
        &args.methods,
    )?;
    let results = StudyResults {
        version: RESULTS_VERSION,
        crate_version: env!("CARGO_PKG_VERSION").into(),
        profile: profile.name.clone(),
        profile_description: profile.description.clone(),
        profile_sha256: hex(&Sha256::digest(profile.text.as_bytes())),
        seed: args.seed,
        run: Some(file.run),
        parts: vec![part],
        wall_s: start.elapsed().as_secs_f64(),
    };
    let out = OutputDir::claim(
        &args.out,
        "benchmark",
        Reuse::Replace { force: args.force },
        &[&args.dataset, profile_path],
    )?;
    let staging = out.staging()?.to_path_buf();
    sim::io::atomic::write_file(
        &staging.join("results").join("study.json"),
        serde_json::to_string(&results)?.as_bytes(),
    )?;
    render::write_benchmark_report(&results, &staging)?;
    let mut details = serde_json::Map::new();
    details.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
    details.insert("dataset".into(), args.dataset.display().to_string().into());
    details.insert("split".into(), split.name.clone().into());
    details.insert("profile".into(), profile.name.clone().into());
    details.insert("seed".into(), args.seed.into());
    out.commit(details)?;
    eprintln!(
        "benchmark of {} written to {} ({:.0} s)",
        file.name,
        args.out.join("index.html").display(),
        results.wall_s
    );
    Ok(())
}
