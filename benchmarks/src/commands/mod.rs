//! One function per subcommand; [`run`] dispatches.

pub mod benchmark;
pub mod evaluate;
pub mod export;
pub mod import;
pub mod navigate;
pub mod report;
pub mod reproduce;
pub mod simulate;
pub mod sweep_cmd;
pub mod sweep_report;
pub mod train;

use crate::cli::{Cli, Command};
use anyhow::Result;

/// Runs one parsed command line.
///
/// # Errors
/// Whatever the command reports, with context naming the file or field at fault.
pub fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Simulate(a) => simulate::run(a),
        Command::Export(a) => export::run(a),
        Command::Navigate(a) => navigate::run(a),
        Command::Evaluate(a) => evaluate::run(a),
        Command::Reproduce(a) => reproduce::run(a),
        Command::Report(a) => report::run(a),
        Command::Sweep(a) => sweep_cmd::run(a),
        Command::Train(a) => train::run(a),
        Command::Merge(a) => sweep_cmd::merge(a),
        Command::Benchmark(a) => benchmark::run(a),
        Command::Import(a) => import::run(a),
    }
}
