//! `pidr-bench reproduce`: the paper's study end to end (`pidr-bench report` re-renders its
//! report from the stored results, `super::report`).
//!
//! Each finished part is stored atomically as `results/part-<name>.json` (with the profile hash
//! seed and run); a run interrupted part-way (even by SIGKILL) and started again with the same
//! profile, seed and run reuses the stored parts and computes only the missing ones. The report is
//! rendered into a staging folder and moved into place at the end behind an incomplete manifest
//! (see [`crate::output`]), so a run killed while writing it is finished by the next run.

use crate::cli::{Part, ReproduceArgs};
use crate::experiments::profile::Profile;
use crate::experiments::results::{PartResults, StudyResults, RESULTS_VERSION};
use crate::experiments::study::{hex, Study};
use crate::experiments::{parts, render};
use crate::output::{OutputDir, Reuse};
use anyhow::{Context, Result};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::io::IsTerminal;
use std::path::Path;
use std::time::Instant;

/// Parts in the order they run.
pub const ALL_PARTS: [Part; 6] = [
    Part::Rosbot,
    Part::Auv,
    Part::Crossval,
    Part::Ablation,
    Part::Protocols,
    Part::Consistency,
];

fn part_name(p: Part) -> &'static str {
    match p {
        Part::Rosbot => "rosbot",
        Part::Auv => "auv",
        Part::Crossval => "crossval",
        Part::Ablation => "ablation",
        Part::Protocols => "protocols",
        Part::Consistency => "consistency",
    }
}

/// A stored part with what produced it.
#[derive(Serialize, Deserialize)]
struct StoredPart {
    profile_sha256: String,
    seed: u64,
    /// Absent in parts stored before `--run` existed (when `--seed` was both).
    #[serde(default)]
    run: Option<u64>,
    crate_version: String,
    part: PartResults,
}

/// The manifest of a report directory.
#[derive(Serialize)]
struct Manifest<'a> {
    crate_version: &'a str,
    profile: &'a str,
    profile_sha256: &'a str,
    seed: u64,
    run: u64,
    parts: Vec<(&'a str, f64, bool)>,
    wall_s: f64,
    threads: usize,
}

/// Runs `reproduce`.
///
/// # Errors
/// A bad profile (names the field), a simulation or training failure, or an I/O failure.
pub fn run(args: ReproduceArgs) -> Result<()> {
    if let Some(n) = args.threads {
        anyhow::ensure!(n >= 1, "--threads must be at least 1");
        let _ = rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build_global();
    }
    let profile = Profile::load(&args.profile)?;
    let profile_sha = hex(&Sha256::digest(profile.text.as_bytes()));
    let wanted: Vec<Part> = if args.only.is_empty() {
        ALL_PARTS.to_vec()
    } else {
        ALL_PARTS
            .into_iter()
            .filter(|p| args.only.contains(p))
            .collect()
    };
    let profile_path = Path::new(&args.profile);
    let mut out = OutputDir::claim(&args.out, "reproduce", Reuse::Continue, &[profile_path])?;
    let results_dir = args.out.join("results");
    let start = Instant::now();
    let progress = std::io::stderr().is_terminal();
    eprintln!(
        "Monte Carlo run {} of every dataset (each scenario's own master seed); trainings seeded with {}",
        args.run, args.seed
    );
    let mut study = Study::new(profile.clone(), args.run, args.seed, progress);
    let mut done = Vec::new();
    let mut timing = Vec::new();
    for p in wanted {
        let name = part_name(p);
        let rel = format!("results/part-{name}.json");
        let path = results_dir.join(format!("part-{name}.json"));
        if let Some(stored) = load_stored(&path, &profile_sha, args.seed, args.run) {
            eprintln!("reusing stored results of part {name} ({})", path.display());
            timing.push((name, stored.wall_s, true));
            done.push(stored);
            continue;
        }
        eprintln!("running part {name} ...");
        let part = match p {
            Part::Rosbot => parts::rosbot(&mut study),
            Part::Auv => parts::auv(&mut study),
            Part::Crossval => parts::crossval(&mut study),
            Part::Ablation => parts::ablation(&mut study),
            Part::Protocols => parts::protocols(&mut study),
            Part::Consistency => parts::consistency(&mut study),
        }
        .with_context(|| format!("part {name}"))?;
        let stored = StoredPart {
            profile_sha256: profile_sha.clone(),
            seed: args.seed,
            run: Some(args.run),
            crate_version: env!("CARGO_PKG_VERSION").into(),
            part,
        };
        eprintln!("storing part {name}");
        out.write_in_place(&rel, serde_json::to_string(&stored)?.as_bytes())?;
        eprintln!("part {name} done in {:.1} s", stored.part.wall_s);
        timing.push((name, stored.part.wall_s, false));
        done.push(stored.part);
    }
    let wall = start.elapsed().as_secs_f64();
    let results = StudyResults {
        version: RESULTS_VERSION,
        crate_version: env!("CARGO_PKG_VERSION").into(),
        profile: profile.name.clone(),
        profile_description: profile.description.clone(),
        profile_sha256: profile_sha.clone(),
        seed: args.seed,
        run: Some(args.run),
        parts: done,
        wall_s: wall,
    };
    let staging = out.staging()?.to_path_buf();
    sim::io::atomic::write_file(
        &staging.join("results").join("study.json"),
        serde_json::to_string(&results)?.as_bytes(),
    )?;
    sim::io::atomic::write_file(
        &staging.join("results").join("profile.toml"),
        profile.text.as_bytes(),
    )?;
    let manifest = Manifest {
        crate_version: env!("CARGO_PKG_VERSION"),
        profile: &profile.name,
        profile_sha256: &profile_sha,
        seed: args.seed,
        run: args.run,
        parts: timing,
        wall_s: wall,
        threads: rayon::current_num_threads(),
    };
    eprintln!("writing the report");
    render::write_report(&results, &staging)?;
    out.commit(details_of(&manifest)?)?;
    eprintln!(
        "report written to {} ({:.0} s)",
        args.out.join("index.html").display(),
        wall
    );
    Ok(())
}

fn load_stored(path: &Path, profile_sha: &str, seed: u64, run: u64) -> Option<PartResults> {
    let text = std::fs::read_to_string(path).ok()?;
    let s: StoredPart = serde_json::from_str(&text).ok()?;
    (s.profile_sha256 == profile_sha
        && s.seed == seed
        && s.run.unwrap_or(s.seed) == run
        && s.crate_version == env!("CARGO_PKG_VERSION"))
    .then_some(s.part)
}

/// A serialisable record as the command-specific fields of a manifest.
fn details_of<T: Serialize>(value: &T) -> Result<serde_json::Map<String, serde_json::Value>> {
    match serde_json::to_value(value)? {
        serde_json::Value::Object(m) => Ok(m),
        _ => anyhow::bail!("a manifest record must be a JSON object"),
    }
}
