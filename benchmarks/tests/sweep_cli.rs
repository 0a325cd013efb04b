//! The study sweep on real runs (2D INS on the simulated robot dataset): the same bytes on 1
//! and 2 threads, sharded-and-merged equal to unsharded, and bad specs named.

use benchmarks::cli::{MergeArgs, SweepArgs};
use benchmarks::commands::sweep_cmd;
use std::fs;
use std::path::{Path, PathBuf};

const SPEC: &str = r#"
name = "cli-test"
base = "rosbot"
methods = ["ins-2d"]
seeds = 2
master_seed = 5
[grid]
error_scale = [2.0]
"#;

fn args(spec: &Path, out: PathBuf, threads: usize, shard: Option<&str>) -> SweepArgs {
    SweepArgs {
        spec: spec.to_path_buf(),
        out,
        resume: false,
        shard: shard.map(String::from),
        threads: Some(threads),
        profile: "quick".into(),
    }
}

#[test]
fn study_sweep_is_thread_and_shard_independent() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("s.toml");
    fs::write(&spec, SPEC).unwrap();
    let one = dir.path().join("one");
    let two = dir.path().join("two");
    sweep_cmd::run(args(&spec, one.clone(), 1, None)).unwrap();
    sweep_cmd::run(args(&spec, two.clone(), 2, None)).unwrap();
    let read = |p: &Path| fs::read(p).unwrap();
    assert_eq!(
        read(&one.join("results.csv")),
        read(&two.join("results.csv"))
    );
    assert_eq!(
        read(&one.join("summary.csv")),
        read(&two.join("summary.csv"))
    );
    let text = String::from_utf8(read(&one.join("results.csv"))).unwrap();
    assert!(text.lines().count() > 2, "no result rows:\n{text}");

    let s1 = dir.path().join("s1");
    let s2 = dir.path().join("s2");
    sweep_cmd::run(args(&spec, s1.clone(), 1, Some("1/2"))).unwrap();
    sweep_cmd::run(args(&spec, s2.clone(), 1, Some("2/2"))).unwrap();
    let merged = dir.path().join("merged");
    sweep_cmd::merge(MergeArgs {
        out: merged.clone(),
        shards: vec![s1, s2],
    })
    .unwrap();
    assert_eq!(
        read(&one.join("results.csv")),
        read(&merged.join("results.csv"))
    );
}

#[test]
fn bad_study_sweep_spec_names_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("bad.toml");
    fs::write(&spec, SPEC.replace("error_scale", "errr_scale")).unwrap();
    let e = sweep_cmd::run(args(&spec, dir.path().join("o"), 1, None)).unwrap_err();
    let msg = format!("{e:#}");
    assert!(
        msg.contains("errr_scale") && msg.contains("bad.toml"),
        "{msg}"
    );
    fs::write(&spec, SPEC.replace("\"ins-2d\"", "\"magic\"")).unwrap();
    let msg = format!(
        "{:#}",
        sweep_cmd::run(args(&spec, dir.path().join("o2"), 1, None)).unwrap_err()
    );
    assert!(msg.contains("magic"), "{msg}");
}

/// A finished sweep renders as a report (`report --results SWEEP_DIR`): summary tables per
/// metric with every method, the curves, and the sweep's runs copied under `results/`, so the
/// report re-renders to the same summary. A sweep over the current on the AUV keeps the 3D INS
/// where it is (its error is the IMU's) and moves the motion-prior floor.
#[test]
fn a_sweep_renders_as_a_report_that_renders_again() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("s.toml");
    fs::write(
        &spec,
        "name = \"current\"\nbase = \"auv\"\nmethods = [\"ins-3d\", \"motion-prior\"]\nseeds = 1\nmaster_seed = 3\ncommon_random_numbers = true\n[grid]\ncurrent_mps = [0.0, 0.4]\n",
    )
    .unwrap();
    let sw = dir.path().join("sweep");
    sweep_cmd::run(args(&spec, sw.clone(), 2, None)).unwrap();
    let report = dir.path().join("report");
    let report_args = |results: PathBuf, out: PathBuf| benchmarks::cli::ReportArgs {
        results,
        out,
        force: false,
    };
    benchmarks::commands::report::run(report_args(sw.clone(), report.clone())).unwrap();
    let md = fs::read_to_string(report.join("report.md")).unwrap();
    for needed in [
        "prmse_m",
        "current_mps=0.4",
        "motion-prior",
        "ins-3d",
        "figures/prmse_m-vs-current_mps",
    ] {
        assert!(md.contains(needed), "report.md lacks {needed}");
    }
    assert!(report.join("figures/prmse_m-vs-current_mps.svg").is_file());
    assert!(report.join("results/sweep.json").is_file());
    let again = dir.path().join("again");
    benchmarks::commands::report::run(report_args(report.clone(), again.clone())).unwrap();
    assert_eq!(
        fs::read(report.join("summary.csv")).unwrap(),
        fs::read(again.join("summary.csv")).unwrap()
    );
    // the physics of the sweep: the INS does not see the current, the motion prior drifts with it
    let summary = fs::read_to_string(sw.join("summary.csv")).unwrap();
    let mean = |method: &str, c: &str| -> f64 {
        let line = summary
            .lines()
            .find(|l| l.contains(&format!(",{c},{method},prmse_m,")))
            .unwrap_or_else(|| panic!("no {method} at {c}:\n{summary}"));
        line.split(',').nth(6).unwrap().parse().unwrap()
    };
    assert!((mean("ins-3d", "0.4") / mean("ins-3d", "0") - 1.0).abs() < 1e-3);
    assert!(mean("motion-prior", "0.4") > 2.0 * mean("motion-prior", "0"));
}

/// A profile's outside method is a sweep method like any other: its rows are in the summary.
#[test]
fn an_outside_method_runs_in_a_sweep() {
    let dir = tempfile::tempdir().unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/external/gyro_dr.py");
    let script = script.display().to_string();
    let profile = dir.path().join("p.toml");
    fs::write(
        &profile,
        format!(
            "name = \"p\"\ndescription = \"d\"\n[[external]]\nid = \"gyro-dr\"\n\
             train = [\"python3\", \"{script}\", \"train\", \"--list\", \"{{train_list}}\", \"--model\", \"{{model_dir}}\"]\n\
             navigate = [\"python3\", \"{script}\", \"navigate\", \"--imu\", \"{{imu}}\", \"--gt0\", \"{{gt}}\", \"--model\", \"{{model_dir}}\", \"--out\", \"{{out}}\"]\n"
        ),
    )
    .unwrap();
    let spec = dir.path().join("s.toml");
    fs::write(
        &spec,
        "name = \"ext\"\nbase = \"rosbot\"\nmethods = [\"gyro-dr\", \"motion-prior\"]\nseeds = 1\nmaster_seed = 2\n[grid]\nerror_scale = [1.0]\n",
    )
    .unwrap();
    let out = dir.path().join("sweep");
    let mut a = args(&spec, out.clone(), 1, None);
    a.profile = profile.display().to_string();
    sweep_cmd::run(a).unwrap();
    let summary = fs::read_to_string(out.join("summary.csv")).unwrap();
    assert!(summary.contains(",gyro-dr,prmse_m,"), "{summary}");
    assert!(
        summary.contains(",gyro-dr,failed_trajectories,1,0,0,"),
        "{summary}"
    );
}
