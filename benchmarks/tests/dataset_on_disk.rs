//! A built-in dataset written to disk (`simulate --dataset`) is the data the study simulates:
//! one run folder per trajectory with that trajectory's IMU, a `dataset.toml` naming splits,
//! IMUs and rates, and the GT and IMU samples of the study's records; `train` reads the folder.

use benchmarks::dataset_dir::DatasetFile;

mod common;
use common::run;

#[test]
fn a_written_dataset_holds_the_studys_records_and_trains() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("reruns");
    let out_s = out.display().to_string();
    let (ok, err) = run(&[
        "simulate",
        "--dataset",
        "rosbot-reruns",
        "--run",
        "2",
        "--out",
        &out_s,
    ]);
    assert!(ok, "{err}");
    let file = DatasetFile::read(&out).unwrap();
    assert_eq!(
        (file.name.as_str(), file.platform.as_str(), file.run),
        ("rosbot-reruns", "robot", 2)
    );
    assert_eq!(file.names(), ["R1", "R2", "R3", "R4", "R5", "R6"]);
    assert_eq!(file.splits[0].train, ["R1", "R4"]);
    let records = benchmarks::data::simulated::load_dataset("rosbot-reruns", 2).unwrap();
    for t in &file.trajectories {
        let dir = out.join(&t.dir);
        let imus: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.starts_with("imu-"))
            .collect();
        assert_eq!(imus.len(), 2, "{}: {imus:?}", t.name);
        let rec = &records[&t.name];
        assert_eq!(
            (t.scenario.as_str(), t.imu.as_str()),
            (rec.scenario.as_str(), rec.imu_name.as_str())
        );
        let gt = sim::io::read_poses(&dir.join("gt.csv")).unwrap();
        let imu = sim::io::read_imu(&out.join(&t.imu_file)).unwrap();
        assert_eq!((gt.len(), imu.len()), (rec.gt.len(), rec.imu.len()));
        for (a, b) in gt.iter().zip(&rec.gt) {
            assert!((a.p_n - b.p_n).norm() < 1e-9 && (a.t - b.t).abs() < 1e-12);
        }
        for (a, b) in imu.iter().zip(&rec.imu).step_by(101) {
            assert!((a.f_b - b.f_b).norm() < 1e-9 && (a.w_b - b.w_b).norm() < 1e-12);
        }
    }
    // a second write is refused; a typo names the datasets
    let (ok, err) = run(&["simulate", "--dataset", "rosbot-reruns", "--out", &out_s]);
    assert!(!ok && err.contains("--force"), "{err}");
    let (ok, err) = run(&[
        "simulate",
        "--dataset",
        "rosbot-rerun",
        "--out",
        &format!("{out_s}-2"),
    ]);
    assert!(!ok && err.contains("rosbot-reruns, auv"), "{err}");
    assert!(!root.path().join("reruns-2").exists());
    // train reads the folder: the primary split's training set, or --train names
    let cfg = root.path().join("tiny.toml");
    std::fs::write(
        &cfg,
        "[training]\nmax_epochs = 1\n[network]\nhidden_width = 8\n",
    )
    .unwrap();
    let model = root.path().join("model").display().to_string();
    let cfg_s = cfg.display().to_string();
    let (ok, err) = run(&[
        "train",
        "--method",
        "pidr",
        "--dataset",
        &out_s,
        "--config",
        &cfg_s,
        "--out",
        &model,
    ]);
    assert!(ok, "{err}");
    let (ok, err) = run(&[
        "train",
        "--method",
        "pidr",
        "--dataset",
        &out_s,
        "--train",
        "R9",
        "--config",
        &cfg_s,
        "--out",
        &format!("{model}-2"),
    ]);
    assert!(
        !ok && err.contains("no trajectory R9") && err.contains("R1, R2"),
        "{err}"
    );
}

/// MoRPI from the command line: the gain fitted on one snake run (`train --method morpi-a`)
/// navigates another (`navigate --model`), and scores far below standing still (on the
/// snake's 43 m, mostly straight path stay-at-start scores about L / sqrt 3 = 25 m).
#[test]
fn morpi_is_fitted_and_navigates_from_the_command_line() {
    let root = tempfile::tempdir().unwrap();
    let p = |n: &str| root.path().join(n).display().to_string();
    common::snake_fit_and_test(root.path());
    let (ok, err) = run(&[
        "train",
        "--method",
        "morpi-a",
        "--dataset",
        &p("fit"),
        "--out",
        &p("model"),
    ]);
    assert!(ok, "{err}");
    let fit: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(root.path().join("model/morpi.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(fit["method"], "morpi-a");
    assert!(fit["gain"].as_f64().unwrap() > 0.0);
    let imu = format!("{}/imu-dot.csv", p("test"));
    let gt = format!("{}/gt.csv", p("test"));
    let (ok, err) = run(&[
        "navigate",
        "--method",
        "morpi-a",
        "--imu",
        &imu,
        "--gt",
        &gt,
        "--model",
        &p("model"),
        "--out",
        &p("est.csv"),
    ]);
    assert!(ok, "{err}");
    let truth = format!("{}/truth.csv", p("test"));
    let m = common::evaluate(&["--planar", "--estimate", &p("est.csv"), "--truth", &truth]);
    let prmse = m["prmse_m"].as_f64().unwrap();
    assert!(
        prmse < 25.0 / 3.0,
        "MoRPI-A PRMSE {prmse} m on the held-out snake run"
    );
    // the wrong variant's model and no model are refused, naming the way out
    let (ok, err) = run(&[
        "navigate",
        "--method",
        "morpi-g",
        "--imu",
        &imu,
        "--gt",
        &gt,
        "--model",
        &p("model"),
        "--out",
        &p("est2.csv"),
    ]);
    assert!(!ok && err.contains("morpi-a fit"), "{err}");
    let (ok, err) = run(&[
        "navigate",
        "--method",
        "morpi-g",
        "--imu",
        &imu,
        "--gt",
        &gt,
        "--out",
        &p("est3.csv"),
    ]);
    assert!(!ok && err.contains("train --method morpi-g"), "{err}");
    assert!(!root.path().join("est2.csv").exists() && !root.path().join("est3.csv").exists());
}

/// The 2D INS run by the command line on an exported trajectory (`simulate --dataset`,
/// `navigate`, `evaluate` against the noise-free truth at the GT epochs, the study's reference)
/// gives the report's cell to every printed digit (2 decimals).
#[test]
fn the_ins_on_an_exported_trajectory_reproduces_the_report_cell() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("rosbot");
    let d_s = d.display().to_string();
    let (ok, err) = run(&[
        "simulate",
        "--dataset",
        "rosbot",
        "--run",
        "1",
        "--out",
        &d_s,
    ]);
    assert!(ok, "{err}");
    let file = DatasetFile::read(&d).unwrap();
    let t = file.trajectory("R2").unwrap();
    let dir = d.join(&t.dir);
    // the reference of the study's cells: the noise-free truth at the GT epochs
    let truth = sim::io::read_poses(&dir.join("truth.csv")).unwrap();
    let gt = sim::io::read_poses(&dir.join("gt.csv")).unwrap();
    let at_gt = benchmarks::vocabulary::record::truth_at_epochs(&truth, &gt);
    let reference = root.path().join("truth-at-gt.csv");
    sim::io::write_poses(&reference, &at_gt, false).unwrap();
    let est = root.path().join("ins.csv").display().to_string();
    let (ok, err) = run(&[
        "navigate",
        "--method",
        "ins-2d",
        "--imu",
        &d.join(&t.imu_file).display().to_string(),
        "--gt",
        &dir.join("gt.csv").display().to_string(),
        "--out",
        &est,
    ]);
    assert!(ok, "{err}");
    let reference = reference.display().to_string();
    let cli = common::evaluate(&["--planar", "--estimate", &est, "--truth", &reference]);
    // the report's cell, computed as `reproduce` computes it
    let records = benchmarks::data::simulated::load_dataset("rosbot", 1).unwrap();
    let cell = benchmarks::methods::shared::run_baseline(
        &baselines::BaselinesConfig::default(),
        baselines::Method::Ins2d,
        "2D INS",
        &records["R2"],
    )
    .unwrap();
    for (key, ours) in [
        ("prmse_m", cell.prmse_m),
        ("mate_m", cell.mate_m),
        ("fde_m", cell.fde_m),
    ] {
        let exported = cli[key].as_f64().unwrap();
        assert_eq!(
            format!("{exported:.2}"),
            format!("{ours:.2}"),
            "{key}: {exported} vs {ours}"
        );
    }
}

/// `benchmark` on an exported dataset: the floors beside the chosen methods, the same numbers
/// as `reproduce` computes on the same data, a verdict, a re-renderable report; an unknown
/// method is named with the list, and nothing is written.
#[test]
fn benchmark_scores_a_dataset_folder_beside_the_floors() {
    let root = tempfile::tempdir().unwrap();
    let p = |n: &str| root.path().join(n).display().to_string();
    let (ok, err) = run(&["simulate", "--dataset", "rosbot", "--out", &p("ds")]);
    assert!(ok, "{err}");
    let (ok, err) = run(&[
        "benchmark",
        "--dataset",
        &p("ds"),
        "--methods",
        "ins-2d,ekf-nhc",
        "--out",
        &p("bench"),
    ]);
    assert!(ok, "{err}");
    let md = std::fs::read_to_string(root.path().join("bench/tables/benchmark.md")).unwrap();
    for needed in [
        "stay-at-start (floor)",
        "train-mean (floor)",
        "motion-prior (floor)",
        "2D INS",
        "EKF-NHC",
    ] {
        assert!(md.contains(needed), "benchmark.md lacks {needed}:\n{md}");
    }
    assert!(
        !md.contains("| PiDR") && !md.contains("paper") && !md.contains("Improvement"),
        "{md}"
    );
    let records = benchmarks::data::simulated::load_dataset("rosbot", 1).unwrap();
    let ins = benchmarks::methods::shared::run_baseline(
        &baselines::BaselinesConfig::default(),
        baselines::Method::Ins2d,
        "2D INS",
        &records["R3"],
    )
    .unwrap();
    let row = md.lines().find(|l| l.starts_with("| 2D INS")).unwrap();
    assert!(
        row.contains(&format!("{:.2}", ins.prmse_m)),
        "{row} lacks {:.2}",
        ins.prmse_m
    );
    assert!(root.path().join("bench/tables/verdict.md").is_file());
    let (ok, err) = run(&["report", "--results", &p("bench"), "--out", &p("again")]);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read(root.path().join("bench/tables/benchmark.csv")).unwrap(),
        std::fs::read(root.path().join("again/tables/benchmark.csv")).unwrap()
    );
    let (ok, err) = run(&[
        "benchmark",
        "--dataset",
        &p("ds"),
        "--methods",
        "ins-2d,pdir",
        "--out",
        &p("bad"),
    ]);
    assert!(
        !ok && err.contains("unknown method 'pdir'") && err.contains("pidr-ekf"),
        "{err}"
    );
    assert!(!root.path().join("bad").exists());
}
