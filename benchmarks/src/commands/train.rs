//! `pidr-bench train`: fits one method on a training set and stores the fit in `--out` for
//! `navigate --model`. What is fitted, and its files, belong to the method
//! (`crate::methods`: a network's checkpoint, a MoRPI gain, a floor's training GT, the windowed
//! network); this command checks the arguments, refuses a bad `--out` before any training, and
//! prints the method's summary line.

use crate::cli::TrainArgs;
use crate::output::Reuse;
use crate::registry::TrainRequest;
use anyhow::{Context, Result};

/// Runs `train`.
///
/// # Errors
/// A method without a fit, a bad dataset, config or trajectory name (named), a bad `--out`, or
/// a training failure (a NaN loss names the step).
pub fn run(args: TrainArgs) -> Result<()> {
    let info = crate::registry::builtin(&args.method)?;
    let train = info
        .train
        .with_context(|| format!("{} has nothing to train", args.method))?;
    let request = TrainRequest {
        method: &args.method,
        dataset: &args.dataset,
        train: &args.train,
        run: args.run,
        seed: args.seed,
        config: args.config.as_deref(),
        out: &args.out,
        force: args.force,
    };
    // refuse a bad --out before the training, not after it
    crate::output::check_dir(
        &args.out,
        "train",
        Reuse::Replace { force: args.force },
        &request.inputs(),
    )?;
    eprintln!("{}", train(&request)?);
    Ok(())
}
