//! `pidr-bench sweep` and `pidr-bench merge`: parse the arguments, run the study's sweep
//! ([`crate::experiments::sweep`]) on the generic engine ([`crate::sweep`]), print the
//! outcome, draw the curves ([`crate::experiments::sweep_render`]).

use crate::cli::{MergeArgs, SweepArgs};
use crate::experiments::profile::Profile;
use crate::experiments::study::hex;
use crate::experiments::sweep::{run_point, schema_with};
use crate::experiments::sweep_render::write_figures;
use crate::sweep::{self, SweepOptions, SweepSpecFile};
use anyhow::Result;
use sha2::{Digest, Sha256};

/// Runs `sweep`.
///
/// # Errors
/// A bad spec (names the file and field), a bad option, or failed runs (listed).
pub fn run(args: SweepArgs) -> Result<()> {
    let file = SweepSpecFile::read(&args.spec)?;
    let profile = Profile::load(&args.profile)?;
    let spec = file.validate(&schema_with(&profile), &args.spec.display().to_string())?;
    let context = format!(
        "profile-sha256={}",
        hex(&Sha256::digest(profile.text.as_bytes()))
    );
    let options = SweepOptions {
        threads: args.threads,
        resume: args.resume,
        shard: args.shard.as_deref().map(str::parse).transpose()?,
        context,
        ..Default::default()
    };
    let base = spec.base().to_string();
    let outcome = sweep::run_sweep(&spec, &args.out, &options, |run| {
        run_point(&base, &profile, run)
    })?;
    eprintln!(
        "sweep {}: {} runs planned, {} computed, {} reused, {:.1} s ({:.2} runs/min)",
        spec.name(),
        outcome.planned,
        outcome.computed,
        outcome.skipped,
        outcome.elapsed.as_secs_f64(),
        outcome.computed as f64 / outcome.elapsed.as_secs_f64().max(1e-9) * 60.0
    );
    if let Some(results) = &outcome.results {
        write_figures(
            &results.summary(),
            spec.grid().iter().map(|a| a.name.clone()).collect(),
            &args.out,
        )?;
    }
    Ok(())
}

/// Runs `merge`.
///
/// # Errors
/// Shards of different sweeps, missing or duplicate runs (named).
pub fn merge(args: MergeArgs) -> Result<()> {
    let outcome = sweep::merge(&args.shards, &args.out)?;
    eprintln!(
        "merged {} shards, {} runs into {}",
        outcome.shards,
        outcome.runs,
        args.out.display()
    );
    Ok(())
}
