//! Outside methods and every registry id in `reproduce`: the shipped Python example (standard library only) is
//! trained and run by the study and appears in its tables like a built-in method; a command
//! that fails and one that hangs become failed cells carrying their stderr or the timeout; a
//! profile with an unknown placeholder is refused, naming it. Needs `python3` on the PATH.

use std::path::Path;
use std::process::Command;

/// The outside methods of the test profile (appended to `common::TINY_PROFILE`).
const EXTERNALS: &str = r#"
[[external]]
id = "gyro-dr"
name = "gyro DR (Python)"
train = ["python3", "examples/external/gyro_dr.py", "train", "--list", "{train_list}", "--model", "{model_dir}"]
navigate = ["python3", "examples/external/gyro_dr.py", "navigate", "--imu", "{imu}", "--gt0", "{gt}", "--model", "{model_dir}", "--out", "{out}"]

[[external]]
id = "crasher"
navigate = ["python3", "-c", "import sys; sys.stderr.write('boom: no model for {name}\\n'); sys.exit(3)"]

[[external]]
id = "sleeper"
navigate = ["python3", "-c", "import time; time.sleep(60)"]
timeout_s = 1.0
"#;

mod common;
use common::run_in as run;

#[test]
fn outside_methods_run_in_the_study_and_failures_become_failed_cells() {
    let python = Command::new("python3").arg("--version").output();
    assert!(
        python.is_ok_and(|o| o.status.success()),
        "python3 is needed to run the outside-method example (.ci/run installs it)"
    );
    let repo = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("tiny.toml");
    // every built-in id of the registry and the three outside methods, named in `[methods]`
    let ids: Vec<String> = benchmarks::registry::builtin_ids()
        .into_iter()
        .chain(["gyro-dr", "crasher", "sleeper"])
        .map(|i| format!("'{i}'"))
        .collect();
    std::fs::write(
        &profile,
        format!(
            "{}{EXTERNALS}\n[methods]\nrobot = [{}]\n",
            common::TINY_PROFILE,
            ids.join(", ")
        ),
    )
    .unwrap();
    let out = dir.path().join("report");
    let (ok, err) = run(
        &[
            "reproduce",
            "--only",
            "rosbot",
            "--profile",
            &profile.display().to_string(),
            "--out",
            &out.display().to_string(),
        ],
        &repo,
    );
    assert!(ok, "{err}");
    let md = std::fs::read_to_string(out.join("tables/rosbot.md")).unwrap();
    let row = md
        .lines()
        .find(|l| l.starts_with("| gyro DR (Python)"))
        .unwrap_or_else(|| panic!("no row of the outside method:\n{md}"));
    // a number in every trajectory cell (the row is scored, not failed)
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    for c in &cells[2..6] {
        assert!(c.parse::<f64>().is_ok(), "cell '{c}' in {row}");
    }
    // every registry method has its row (the robot table runs all of them, ins-3d included)
    for m in benchmarks::registry::BUILTIN {
        assert!(
            md.lines()
                .any(|l| l.starts_with(&format!("| {}", m.display))),
            "no row of {} in:\n{md}",
            m.display
        );
    }
    let crash = md.lines().find(|l| l.starts_with("| crasher")).unwrap();
    assert!(crash.contains("failed"), "{crash}");
    let sleep = md.lines().find(|l| l.starts_with("| sleeper")).unwrap();
    assert!(sleep.contains("failed"), "{sleep}");
    let report = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(
        report.contains("boom: no model for R2"),
        "the crasher's stderr is in the notes"
    );
    assert!(
        report.contains("timed out after 1 s"),
        "the sleeper's timeout is in the notes"
    );
    // the motion-prior floor and this Python version of it agree to a few per cent
    let floor = md
        .lines()
        .find(|l| l.starts_with("| motion-prior (floor)"))
        .unwrap();
    let avg = |l: &str| -> f64 { l.split('|').map(str::trim).nth(6).unwrap().parse().unwrap() };
    let (a, b) = (avg(row), avg(floor));
    assert!(
        (a / b - 1.0).abs() < 0.2,
        "gyro DR {a} m against the motion prior {b} m"
    );

    let bad = dir.path().join("bad.toml");
    std::fs::write(
        &bad,
        format!("{}{EXTERNALS}", common::TINY_PROFILE).replace("{out}", "{output}"),
    )
    .unwrap();
    let (ok, err) = run(
        &[
            "reproduce",
            "--profile",
            &bad.display().to_string(),
            "--out",
            &dir.path().join("x").display().to_string(),
        ],
        &repo,
    );
    assert!(
        !ok && err.contains("{output}") && err.contains("{model_dir}"),
        "{err}"
    );
}
