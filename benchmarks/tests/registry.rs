//! The method registry is the one list every command reads: every built-in id is accepted by
//! `navigate` (trained first by `train` where the method needs a model) and gives a scored
//! solution, is listed in `navigate --help` with its kind, is a valid sweep method, and is
//! accepted in a profile's `[methods]` (the study's run of every id is in
//! `external_methods.rs`, which lists them all).

use benchmarks::registry::{Fit, BUILTIN};

mod common;
use common::run;

const TINY: &str = "[training]\nmax_epochs = 2\n[network]\nhidden_width = 16\n";

#[test]
fn every_registry_id_navigates_from_the_command_line() {
    let root = tempfile::tempdir().unwrap();
    let p = |n: &str| root.path().join(n).display().to_string();
    common::snake_fit_and_test(root.path());
    std::fs::write(root.path().join("tiny.toml"), TINY).unwrap();
    let imu = format!("{}/imu-dot.csv", p("test"));
    let gt = format!("{}/gt.csv", p("test"));
    let truth = format!("{}/truth.csv", p("test"));
    for m in BUILTIN {
        let model = p(&format!("model-{}", m.id));
        let mut args = vec![
            "navigate".to_string(),
            "--method".into(),
            m.id.into(),
            "--imu".into(),
            imu.clone(),
            "--gt".into(),
            gt.clone(),
            "--out".into(),
            p(&format!("{}.csv", m.id)),
        ];
        if m.fit != Fit::Nothing {
            let (fit, tiny) = (p("fit"), p("tiny.toml"));
            let mut train = vec![
                "train",
                "--method",
                m.id,
                "--dataset",
                &fit,
                "--out",
                &model,
            ];
            if matches!(m.fit, Fit::Network(_)) {
                train.extend(["--config", &tiny]);
            }
            let (ok, err) = run(&train);
            assert!(ok, "train {}: {err}", m.id);
            args.extend(["--model".into(), model.clone()]);
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (ok, err) = run(&args);
        assert!(ok, "navigate {}: {err}", m.id);
        let e = common::evaluate(&[
            "--planar",
            "--estimate",
            &p(&format!("{}.csv", m.id)),
            "--truth",
            &truth,
        ]);
        let prmse = e["prmse_m"].as_f64().unwrap();
        assert!(prmse.is_finite() && prmse >= 0.0, "{}: {prmse}", m.id);
        let (ok, err) = run(&["navigate", "--method", m.id, "--show-config"]);
        assert!(ok, "--show-config {}: {err}", m.id);
    }
    // a --config a method would ignore is refused, naming it
    let cfg = p("tiny.toml");
    for id in ["stay-at-start", "pidr"] {
        let mut args = vec![
            "navigate", "--method", id, "--imu", &imu, "--gt", &gt, "--config", &cfg, "--out",
        ];
        let out = p(&format!("cfg-{id}.csv"));
        args.push(&out);
        let model = p("model-pidr");
        if id == "pidr" {
            args.extend(["--model", &model]);
        }
        let (ok, err) = run(&args);
        assert!(
            !ok && err.contains("takes no --config") && err.contains("tiny.toml"),
            "{id}: {err}"
        );
        assert!(!root.path().join(format!("cfg-{id}.csv")).exists());
    }
    // what a method without a model says, and a method of another command's old name
    let (ok, err) = run(&[
        "navigate",
        "--method",
        "train-mean",
        "--imu",
        &imu,
        "--gt",
        &gt,
        "--out",
        &p("x.csv"),
    ]);
    assert!(!ok && err.contains("train --method train-mean"), "{err}");
    let (ok, err) = run(&[
        "navigate",
        "--method",
        "ins",
        "--imu",
        &imu,
        "--gt",
        &gt,
        "--out",
        &p("y.csv"),
    ]);
    assert!(
        !ok && err.contains("ins-2d") && err.contains("ins-3d"),
        "{err}"
    );
}

#[test]
fn help_lists_every_id_with_its_kind_and_sweeps_accept_every_id() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_pidr-bench"))
        .args(["navigate", "--help"])
        .output()
        .unwrap();
    let help = String::from_utf8(out.stdout).unwrap();
    for m in BUILTIN {
        assert!(
            help.contains(&format!("{}: {}", m.kind.label(), m.summary)),
            "navigate --help lacks {}:\n{help}",
            m.id
        );
    }
    let ids: Vec<String> = BUILTIN.iter().map(|m| format!("\"{}\"", m.id)).collect();
    for base in ["rosbot", "auv"] {
        let spec = format!(
            "name = \"all\"\nbase = \"{base}\"\nmethods = [{}]\nseeds = 1\nmaster_seed = 1\n[grid]\nerror_scale = [1.0]\n",
            ids.join(", ")
        );
        let file: benchmarks::sweep::SweepSpecFile = toml::from_str(&spec).unwrap();
        file.validate(&benchmarks::experiments::sweep::schema(), "all.toml")
            .unwrap_or_else(|e| panic!("{base}: {e:#}"));
    }
}

/// The README's table of methods is the registry's: one row per id with its display name and
/// kind, so the page a newcomer reads cannot drift from the code.
#[test]
fn the_readme_lists_every_registry_method() {
    let readme = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../README.md"),
    )
    .unwrap();
    let rows: Vec<&str> = readme.lines().filter(|l| l.starts_with("| `")).collect();
    for m in BUILTIN {
        let row = format!("| `{}` | {} | {} |", m.id, m.display, m.kind.label());
        assert!(
            rows.iter().any(|r| r.starts_with(&row)),
            "README.md has no row starting {row}"
        );
    }
}

/// Every example sweep spec shipped in `benchmarks/sweeps/` is valid against the study's
/// schema (bases, parameters, method ids), so the README's sweep commands run.
#[test]
fn every_shipped_sweep_spec_validates() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "toml") {
            benchmarks::sweep::SweepSpec::load(&path, &benchmarks::experiments::sweep::schema())
                .unwrap_or_else(|e| panic!("{}: {e:#}", path.display()));
            n += 1;
        }
    }
    assert!(n >= 4, "{n} specs in {}", dir.display());
}

/// `vibration_scale` needs a base whose scenarios vibrate, and says which bases do.
#[test]
fn vibration_scale_on_a_base_without_vibration_names_the_vib_bases() {
    let spec = benchmarks::sweep::SweepSpec::from_toml_str(
        "name = 'v'\nbase = 'rosbot'\nmethods = ['stay-at-start']\nseeds = 1\nmaster_seed = 1\n[grid]\nvibration_scale = [2.0]\n",
        "v.toml",
        &benchmarks::experiments::sweep::schema(),
    )
    .unwrap();
    let plan = spec.plan().unwrap();
    let err = benchmarks::experiments::sweep::run_records("rosbot", &plan[0])
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("vibration_scale") && err.contains("rosbot-vib"),
        "{err}"
    );
    let spec = benchmarks::sweep::SweepSpec::from_toml_str(
        "name = 'v'\nbase = 'rosbot-vib'\nmethods = ['stay-at-start']\nseeds = 1\nmaster_seed = 1\n[grid]\nvibration_scale = [0.0]\n",
        "v.toml",
        &benchmarks::experiments::sweep::schema(),
    )
    .unwrap();
    let plan = spec.plan().unwrap();
    assert!(benchmarks::experiments::sweep::run_records("rosbot-vib", &plan[0]).is_ok());
}
