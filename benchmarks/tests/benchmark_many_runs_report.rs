//! End to end: `benchmark` of an imported recording of many runs, as a real one is laid out:
//! four missions each recorded by five DOT IMUs (test runs `a_1` to `d_5`: mission letter,
//! underscore, IMU number) and a training mission (`t_1`, `t_2`), exported in the DOT's CSV
//! layout and brought in by `import` (no noise-free truth: scored against the GT). The report
//! turns its per-run tables (runs as rows, grouped by mission), gives a summary per method and
//! metric, lists a failure once per method with the runs it hit, names the dataset in the
//! figure titles, and at 1400 px in headless Chromium (when installed) every table fits the
//! content column.

use std::fmt::Write as _;
use std::fs;
use std::path::Path;

mod common;
use common::{run, TINY_PROFILE};

/// Dataset name given to `import` (the figure titles carry it).
const NAME: &str = "missions";

/// IMUs per mission.
const IMUS: usize = 5;

/// A mission: 2 s at rest, a straight run, two turns and a stop (about 32 s at 100 Hz), its
/// heading and turns set by `k`, recorded by [`IMUS`] DOTs at different places on the body.
fn scenario(k: usize) -> String {
    let mut s = format!(
        r#"
name = "mission-{k}"
seed = {seed}
imu_rate_hz = 100.0
earth_model = "flat"
[trajectory]
kind = "segments"
start_heading_deg = {heading}
[[trajectory.segments]]
kind = "straight"
duration_s = 3.0
[[trajectory.segments]]
kind = "speed"
to_mps = 0.5
duration_s = 3.0
[[trajectory.segments]]
kind = "straight"
duration_s = 8.0
[[trajectory.segments]]
kind = "turn"
angle_deg = {turn}
radius_m = 3.0
[[trajectory.segments]]
kind = "straight"
duration_s = 8.0
[[trajectory.segments]]
kind = "turn"
angle_deg = -60.0
radius_m = 4.0
[[trajectory.segments]]
kind = "stop"
duration_s = 2.0
[ground_truth]
rate_hz = 5.0
"#,
        seed = 40 + k,
        heading = 30.0 + 47.0 * k as f64,
        turn = 60.0 + 15.0 * k as f64,
    );
    for i in 1..=IMUS {
        let y = 0.05 * (i as f64 - 3.0);
        write!(
            s,
            "[[imus]]\nname = \"dot{i}\"\npreset = \"xsens-dot\"\nlever_arm_m = [0.1, {y}, -0.1]\n"
        )
        .unwrap();
    }
    s
}

/// The IMU samples as a DOT CSV export holds them (microsecond counter, forward-left-up axes,
/// deg/s gyro), as in `import_roundtrip`.
fn write_vendor_imu(imu: &[nav::ImuSample], path: &Path) {
    let mut s = String::from("PacketCounter,SampleTimeFine,Acc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z\n");
    let deg = 180.0 / std::f64::consts::PI;
    for (k, m) in imu.iter().enumerate() {
        let counter = ((m.t * 1e6).round() as u64) % (1u64 << 32);
        let (f, w) = (m.f_b, m.w_b);
        writeln!(
            s,
            "{k},{counter},{},{},{},{},{},{}",
            f.x(),
            -f.y(),
            -f.z(),
            w.x() * deg,
            -w.y() * deg,
            -w.z() * deg
        )
        .unwrap();
    }
    fs::write(path, s).unwrap();
}

/// Every table of a Markdown file has the same number of cells in every row.
fn markdown_tables_are_rectangular(text: &str) -> bool {
    let cols = |l: &str| l.matches('|').count() - l.matches("\\|").count();
    let mut tables: Vec<Vec<&str>> = Vec::new();
    let mut in_table = false;
    for l in text.lines() {
        if l.starts_with('|') {
            if !in_table {
                tables.push(Vec::new());
            }
            tables.last_mut().unwrap().push(l);
        }
        in_table = l.starts_with('|');
    }
    !tables.is_empty()
        && tables
            .iter()
            .all(|rows| rows.iter().all(|r| cols(r) == cols(rows[0])))
}

#[test]
fn a_benchmark_of_many_imported_runs_turns_its_tables_and_fits_the_page() {
    let started = std::time::Instant::now();
    let root = tempfile::tempdir().unwrap();
    let p = |n: &str| root.path().join(n).display().to_string();
    // four test missions (a to d) and a training mission (t), each simulated once with five
    // IMUs, each IMU exported as its own recording
    let mut recordings = Vec::new();
    let (mut train, mut test) = (Vec::new(), Vec::new());
    for (k, mission) in ["a", "b", "c", "d", "t"].iter().enumerate() {
        let spec = root.path().join(format!("{mission}.toml"));
        fs::write(&spec, scenario(k)).unwrap();
        let sim_dir = p(&format!("sim-{mission}"));
        let (ok, err) = run(&[
            "simulate",
            "--scenario",
            &spec.display().to_string(),
            "--out",
            &sim_dir,
        ]);
        assert!(ok, "{err}");
        let imus = if *mission == "t" { 2 } else { IMUS };
        for i in 1..=imus {
            let name = format!("{mission}_{i}");
            let imu =
                sim::io::read_imu(&Path::new(&sim_dir).join(format!("imu-dot{i}.csv"))).unwrap();
            let vendor = root.path().join(format!("{name}.csv"));
            write_vendor_imu(&imu, &vendor);
            recordings.push(format!("{name}={},{sim_dir}/gt.csv", vendor.display()));
            if *mission == "t" {
                train.push(name);
            } else {
                test.push(name);
            }
        }
    }
    let map = Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/xsens-dot.toml");
    let mut args = vec![
        "import".to_string(),
        "--map".into(),
        map.display().to_string(),
        "--platform".into(),
        "robot".into(),
        "--name".into(),
        NAME.into(),
        "--train".into(),
        train.join(","),
        "--test".into(),
        test.join(","),
        "--out".into(),
        p("imported"),
    ];
    for r in &recordings {
        args.push("--recording".into());
        args.push(r.clone());
    }
    let (ok, err) = run(&args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(ok, "{err}");
    assert!(
        !root.path().join("imported/a_1/truth.csv").exists(),
        "an imported run has no noise-free truth"
    );
    fs::write(root.path().join("tiny.toml"), TINY_PROFILE).unwrap();
    let (ok, err) = run(&[
        "benchmark",
        "--dataset",
        &p("imported"),
        "--profile",
        &p("tiny.toml"),
        "--out",
        &p("bench"),
    ]);
    assert!(ok, "{err}");
    let out = root.path().join("bench");
    eprintln!(
        "import and benchmark: {:.0} s",
        started.elapsed().as_secs_f64()
    );

    let md = fs::read_to_string(out.join("tables/benchmark.md")).unwrap();
    assert!(markdown_tables_are_rectangular(&md), "{md}");
    // per metric a summary per method, then the runs as rows grouped by mission
    for needed in [
        "| Method | Mean | Median | Worst | Worst run | Scored | Failed |",
        "| Group | Run | ",
        "| a | a_1 |",
        "|  | a_2 |",
        "| d | d_1 |",
    ] {
        assert!(md.contains(needed), "benchmark.md lacks {needed}:\n{md}");
    }
    for m in ["PRMSE [m]", "MATE [m]", "FDE [m]", "TDE [%]"] {
        assert!(
            md.contains(&format!("{m} per method over the 20 test runs")),
            "no summary of {m}"
        );
        assert!(md.contains(&format!("{m}, per test run")), "no per-run {m}");
    }
    // no table holds one column per run
    assert!(!md.contains("| a_1 | a_2 |"), "{md}");
    // a failure's reason stands once per method and reason, with the runs it hit, never in a
    // cell
    let results: serde_json::Value =
        serde_json::from_str(&fs::read_to_string(out.join("results/study.json")).unwrap()).unwrap();
    let failures = results["parts"][0]["groups"][0]["failures"]
        .as_array()
        .unwrap();
    assert!(
        !failures.is_empty(),
        "MoRPI finds no periodic peaks on these paths: the failures list goes untested"
    );
    assert!(!md.contains("| failed: "), "a cell repeats a reason:\n{md}");
    let mut keys: Vec<(String, String)> = failures
        .iter()
        .map(|f| {
            let cause = f["cause"].as_str().unwrap();
            (
                f["method"].as_str().unwrap().to_string(),
                cause.split(": ").next().unwrap().to_string(),
            )
        })
        .collect();
    keys.sort();
    keys.dedup();
    for (method, reason) in &keys {
        let line = format!("Failed: {method} on ");
        assert_eq!(
            md.matches(&line).count(),
            keys.iter().filter(|(m, _)| m == method).count(),
            "{method}: one note per reason in benchmark.md"
        );
        assert!(md.contains(reason.as_str()), "{reason} is not listed");
    }
    let report = fs::read_to_string(out.join("report.md")).unwrap();
    let could_not_run = report
        .lines()
        .filter(|l| {
            keys.iter()
                .any(|(m, _)| l.starts_with(&format!("- {m} on ")))
        })
        .count();
    assert_eq!(could_not_run, keys.len(), "{report}");
    // figure titles name the dataset, not the platform
    let svg = fs::read_to_string(out.join("figures/benchmark-a-1-trajectory.svg")).unwrap();
    assert!(
        svg.contains(&format!("{NAME} a_1: N-E trajectories")),
        "the title does not name the dataset"
    );
    assert!(!svg.contains("rosbot a_1"));

    // rendered at 1400 px in headless Chromium (when installed), no table is wider than the
    // content column: scripts/screenshot-report.sh exits non-zero naming the widest one
    // PIDR_SCREENSHOTS=DIR keeps the screenshots, and the report's Markdown, in DIR to look at
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scripts/screenshot-report.sh");
    let keep = std::env::var_os("PIDR_SCREENSHOTS").map(std::path::PathBuf::from);
    let shots = keep
        .clone()
        .unwrap_or_else(|| root.path().join("screenshots"));
    if let Some(dir) = &keep {
        fs::create_dir_all(dir).unwrap();
        fs::copy(out.join("report.md"), dir.join("report.md")).unwrap();
        fs::copy(out.join("tables/benchmark.md"), dir.join("benchmark.md")).unwrap();
    }
    let o = std::process::Command::new("bash")
        .arg(&script)
        .arg(&out)
        .arg(&shots)
        .output()
        .unwrap();
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.status.success(), "screenshot check: {text}");
    eprintln!("screenshot check: {}", text.trim());
    eprintln!("whole test: {:.0} s", started.elapsed().as_secs_f64());
}
