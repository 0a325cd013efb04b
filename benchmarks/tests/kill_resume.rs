//! Killed runs: `reproduce` and `sweep --resume` killed with SIGKILL at points spread over the
//! run, and started again with the same arguments each time, finish with the same results as
//! an uninterrupted run (wall-time fields aside) and leave no temporary file behind.
//!
//! The kill points are found from the child's own progress lines on stderr (`running part`,
//! `training`, `storing part`, `writing the report`), optionally after a delay, so that they
//! land inside a part, inside a training and inside the report writing; for the sweep they are
//! found from the number of finished-run files on disk.

use std::fs;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

mod common;
use common::TINY_PROFILE as TINY;

fn bin() -> Command {
    Command::new(env!("CARGO_BIN_EXE_pidr-bench"))
}

/// Runs the command to the end; panics with its stderr on failure.
fn run_to_end(args: &[&str]) {
    let out = bin().args(args).output().expect("runs the binary");
    assert!(
        out.status.success(),
        "{args:?} failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Where to kill a run: after the `nth` stderr line containing `line`, plus `delay`.
struct KillPoint {
    line: &'static str,
    nth: usize,
    delay: Duration,
}

/// Runs the command and SIGKILLs it at `point`; returns whether the kill happened (false when
/// the run finished first).
fn run_and_kill(args: &[&str], point: &KillPoint) -> bool {
    let mut child = bin()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawns the binary");
    let stderr = child.stderr.take().expect("piped stderr");
    let mut seen = 0;
    for line in BufReader::new(stderr).lines() {
        let line = line.expect("reads stderr");
        if line.contains(point.line) {
            seen += 1;
            if seen == point.nth {
                std::thread::sleep(point.delay);
                // Child::kill sends SIGKILL on Unix: no handler, no clean-up
                let killed = child.kill().is_ok();
                let status = child.wait().expect("waits");
                return killed && !status.success();
            }
        }
    }
    child.wait().expect("waits");
    false
}

/// Every file below `dir` (relative paths).
fn files(dir: &Path) -> Vec<String> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p.clone());
            }
            out.push(p.strip_prefix(dir).unwrap().display().to_string());
        }
    }
    out.sort();
    out
}

fn assert_no_temporary_files(dir: &Path) {
    let left: Vec<String> = files(dir)
        .into_iter()
        .filter(|f| {
            let name = Path::new(f).file_name().unwrap().to_string_lossy();
            name.starts_with('.')
        })
        .collect();
    assert!(left.is_empty(), "temporary files left: {left:?}");
}

/// The study results with every wall-time field removed.
fn without_wall_times(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.remove("wall_s");
            m.remove("ms_per_step");
            for x in m.values_mut() {
                without_wall_times(x);
            }
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(without_wall_times),
        _ => {}
    }
}

fn study(dir: &Path) -> serde_json::Value {
    let text = fs::read_to_string(dir.join("results/study.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
    without_wall_times(&mut v);
    v
}

#[test]
fn reproduce_killed_at_any_point_resumes_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("tiny.toml");
    fs::write(&profile, TINY).unwrap();
    let profile = profile.display().to_string();
    let args = |out: &Path| -> Vec<String> {
        [
            "reproduce",
            "--profile",
            &profile,
            "--out",
            &out.display().to_string(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect()
    };
    let reference: PathBuf = dir.path().join("reference");
    let a = args(&reference);
    run_to_end(&a.iter().map(String::as_str).collect::<Vec<_>>());

    let ms = Duration::from_millis;
    let points = [
        // while simulating the first dataset
        KillPoint {
            line: "running part rosbot",
            nth: 1,
            delay: ms(0),
        },
        // inside the first training
        KillPoint {
            line: "training ",
            nth: 1,
            delay: ms(0),
        },
        // while the first part is being stored
        KillPoint {
            line: "storing part rosbot",
            nth: 1,
            delay: ms(0),
        },
        // inside a training of a later part
        KillPoint {
            line: "training ",
            nth: 3,
            delay: ms(0),
        },
        // between two parts, then inside the cross-validation
        KillPoint {
            line: "running part crossval",
            nth: 1,
            delay: ms(300),
        },
        // during the report writing: at its start and part-way
        KillPoint {
            line: "writing the report",
            nth: 1,
            delay: ms(0),
        },
        KillPoint {
            line: "writing the report",
            nth: 1,
            delay: ms(150),
        },
    ];
    let out = dir.path().join("killed");
    let a = args(&out);
    let a: Vec<&str> = a.iter().map(String::as_str).collect();
    let mut kills = 0;
    for p in &points {
        if run_and_kill(&a, p) {
            kills += 1;
        }
        // a user's file dropped into the report directory survives every restart
        fs::write(out.join("notes.txt"), "mine").unwrap();
    }
    assert!(kills >= 5, "only {kills} of {} kills landed", points.len());
    run_to_end(&a);
    assert_eq!(study(&out), study(&reference), "resumed study differs");
    assert_no_temporary_files(&out);
    assert_eq!(fs::read_to_string(out.join("notes.txt")).unwrap(), "mine");
    let mut ours = files(&out);
    ours.retain(|f| f != "notes.txt");
    assert_eq!(ours, files(&reference), "the killed run's files differ");
}

const SWEEP: &str = r#"
name = "kill-test"
base = "rosbot"
methods = ["ins-2d", "pidr"]
seeds = 2
master_seed = 3
[grid]
error_scale = [1.0, 2.0]
"#;

/// Runs the sweep and SIGKILLs it once `runs/` holds `finished` run files (plus `delay`).
fn sweep_and_kill(args: &[&str], out: &Path, finished: usize, delay: Duration) -> bool {
    let mut child = bin()
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .expect("spawns the binary");
    let start = Instant::now();
    loop {
        if let Ok(Some(_)) = child.try_wait() {
            return false;
        }
        let n = fs::read_dir(out.join("runs"))
            .map(|r| {
                r.filter(|e| {
                    e.as_ref()
                        .is_ok_and(|e| e.file_name().to_string_lossy().ends_with(".json"))
                })
                .count()
            })
            .unwrap_or(0);
        if n >= finished {
            std::thread::sleep(delay);
            let killed = child.kill().is_ok();
            let status = child.wait().expect("waits");
            return killed && !status.success();
        }
        assert!(start.elapsed() < Duration::from_secs(600), "sweep hangs");
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn sweep_killed_at_any_point_resumes_to_the_uninterrupted_result() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("s.toml");
    fs::write(&spec, SWEEP).unwrap();
    let profile = dir.path().join("tiny.toml");
    fs::write(&profile, TINY).unwrap();
    let (spec, profile) = (spec.display().to_string(), profile.display().to_string());
    let args = |out: &Path, resume: bool| -> Vec<String> {
        let mut a: Vec<String> = [
            "sweep",
            "--spec",
            &spec,
            "--profile",
            &profile,
            "--threads",
            "1",
            "--out",
            &out.display().to_string(),
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        if resume {
            a.push("--resume".into());
        }
        a
    };
    let reference = dir.path().join("reference");
    let a = args(&reference, false);
    run_to_end(&a.iter().map(String::as_str).collect::<Vec<_>>());

    let out = dir.path().join("killed");
    let ms = Duration::from_millis;
    // (finished runs before the kill, delay): at the start, inside runs, between runs, and
    // after the last run while the results and figures are written
    let points = [
        (0, ms(0)),
        (0, ms(200)),
        (1, ms(0)),
        (2, ms(50)),
        (3, ms(0)),
        (4, ms(0)),
    ];
    let mut kills = 0;
    for (i, (finished, delay)) in points.into_iter().enumerate() {
        let a = args(&out, i > 0);
        let a: Vec<&str> = a.iter().map(String::as_str).collect();
        if sweep_and_kill(&a, &out, finished, delay) {
            kills += 1;
        }
    }
    assert!(kills >= 5, "only {kills} of {} kills landed", points.len());
    let a = args(&out, true);
    run_to_end(&a.iter().map(String::as_str).collect::<Vec<_>>());
    for f in ["results.csv", "summary.csv"] {
        assert_eq!(
            fs::read(out.join(f)).unwrap(),
            fs::read(reference.join(f)).unwrap(),
            "{f} differs after the kills"
        );
    }
    assert_no_temporary_files(&out);
}
