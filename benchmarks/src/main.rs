//! `pidr-bench`: the command line of the suite. Parsing lives in `benchmarks::cli`, the work
//! in `benchmarks::commands`.

use clap::Parser;
use mimalloc::MiMalloc;

#[global_allocator]
static GLOBAL: MiMalloc = MiMalloc;

fn main() -> std::process::ExitCode {
    let cli = benchmarks::cli::Cli::parse();
    match benchmarks::commands::run(cli) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {}", benchmarks::errors::error_text(&e));
            std::process::ExitCode::FAILURE
        }
    }
}
