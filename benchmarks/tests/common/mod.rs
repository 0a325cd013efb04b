//! Helpers shared by the command-line tests (each test file is its own crate and uses a part).
#![allow(dead_code)]

use std::path::Path;
use std::process::Command;

/// A profile for tests: the quick profile's settings with 16-wide networks trained for two
/// epochs (the windowed network too).
pub const TINY_PROFILE: &str = r#"
name = "tiny"
description = "test profile: 16-wide networks, two epochs"
[pidr.training]
max_epochs = 2
[pidr.network]
hidden_width = 16
[morpi_pinn.training]
max_epochs = 2
[morpi_pinn.network]
hidden_width = 16
[window]
epochs = 2
hidden_width = 16
[consistency]
runs = 3
"#;

/// Runs `pidr-bench` with `args`: whether it succeeded, and its stderr.
pub fn run(args: &[&str]) -> (bool, String) {
    output(Command::new(env!("CARGO_BIN_EXE_pidr-bench")).args(args))
}

/// As [`run`], in the working directory `cwd`.
pub fn run_in(args: &[&str], cwd: &Path) -> (bool, String) {
    output(
        Command::new(env!("CARGO_BIN_EXE_pidr-bench"))
            .args(args)
            .current_dir(cwd),
    )
}

fn output(cmd: &mut Command) -> (bool, String) {
    let out = cmd.output().expect("runs the binary");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// Runs `pidr-bench evaluate` with `args` (after the subcommand) and returns the JSON of its
/// first stdout line; panics with its stderr when it fails.
pub fn evaluate(args: &[&str]) -> serde_json::Value {
    let out = Command::new(env!("CARGO_BIN_EXE_pidr-bench"))
        .arg("evaluate")
        .args(args)
        .output()
        .expect("runs the binary");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).expect("UTF-8 output");
    serde_json::from_str(text.lines().next().expect("a JSON line")).expect("JSON")
}

/// Simulates the built-in `snake` scenario twice under `root`: master seed 2 into `fit/`
/// (to fit or train on) and master seed 3 into `test/` (held out).
pub fn snake_fit_and_test(root: &Path) {
    for (seed, dir) in [("2", "fit"), ("3", "test")] {
        let out = root.join(dir).display().to_string();
        let (ok, err) = run(&[
            "simulate",
            "--scenario",
            "snake",
            "--seed",
            seed,
            "--out",
            &out,
        ]);
        assert!(ok, "{err}");
    }
}
