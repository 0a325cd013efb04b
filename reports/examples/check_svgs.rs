//! Runs [`reports::svg_check::check_svg`] over every SVG in a folder (a report's `figures/`)
//! and prints the problems; exits 1 if any figure has one.
//!
//! `cargo run -p reports --example check_svgs -- REPORT_DIR/figures`

use std::process::ExitCode;

fn main() -> ExitCode {
    let Some(dir) = std::env::args().nth(1) else {
        eprintln!("usage: check_svgs DIR");
        return ExitCode::from(2);
    };
    let entries = match std::fs::read_dir(&dir) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("{dir}: {e}");
            return ExitCode::from(2);
        }
    };
    let mut paths: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "svg"))
        .collect();
    paths.sort();
    let mut bad = 0;
    for p in &paths {
        match std::fs::read_to_string(p) {
            Ok(svg) => {
                let problems = reports::svg_check::check_svg(&svg);
                if !problems.is_empty() {
                    bad += 1;
                    println!("{}: {problems:?}", p.display());
                }
            }
            Err(e) => {
                bad += 1;
                println!("{}: {e}", p.display());
            }
        }
    }
    println!("{} SVG figures checked, {bad} with problems", paths.len());
    if bad == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
