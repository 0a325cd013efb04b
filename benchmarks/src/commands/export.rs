//! `pidr-bench export`: a trajectory CSV into another format.

use crate::cli::{ExportArgs, ExportFormat};
use anyhow::{Context, Result};

/// Runs `export`.
///
/// # Errors
/// A malformed input file (named with its line), an existing output without `--force` or an
/// output that is the input, or an I/O failure; the output is written atomically.
pub fn run(args: ExportArgs) -> Result<()> {
    crate::output::check_output_file(&args.out, &[&args.input], args.force)?;
    let poses = sim::io::read_poses(&args.input)
        .with_context(|| format!("reading trajectory {}", args.input.display()))?;
    let text = match args.format {
        ExportFormat::Tum => crate::export::to_tum(&poses),
    };
    Ok(sim::io::atomic::write_file(&args.out, text.as_bytes())?)
}
