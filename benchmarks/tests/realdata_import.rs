//! Real recordings (reads `../shared/realdata`, the developers' copy of two public Movella DOT
//! datasets; a user's clone has no `../shared`, and these tests then say why they skip).
//!
//! - The RC car's raw DOT exports (`morpinet/raw`, mission g, DOTs 4 and 5, one RTK log) import
//!   with the shipped DOT map edited only in `axes`, the reference columns and
//!   `time_offset_s = "auto"`; the offset, roll, pitch, initial yaw and noise densities agree
//!   with the facts of `realdata/README.md` (and the issue's circular-mean heading).
//! - The passenger car's raw drives (`wid-car/raw`, geodetic reference on the DOT clock, a
//!   glitch packet in trial09) import and agree with `wid-car/train/facts.json`.
//! - Leave-one-run-out benchmarks over the RC car's four training runs and the car's three
//!   drives (the tiny test profile): every method has a number on every fold.

use std::path::{Path, PathBuf};

mod common;
use common::{run, TINY_PROFILE};

/// `../shared/realdata`, or why the test skips.
fn realdata() -> Option<PathBuf> {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../shared/realdata");
    if p.join("README.md").is_file() {
        Some(p)
    } else {
        eprintln!(
            "skipped: {} is absent (the developers' real recordings are not part of a clone)",
            p.display()
        );
        None
    }
}

/// The shipped DOT map with only `axes`, the reference columns and the offset edited.
fn dot_map(axes: &str, reference: &[(&str, &str)]) -> String {
    let shipped =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/xsens-dot.toml"))
            .unwrap();
    let mut m = shipped.replace(r#"axes = ["x", "-y", "-z"]"#, axes);
    for (from, to) in reference {
        m = m.replace(from, to);
    }
    assert_ne!(m, shipped);
    m
}

fn dataset(dir: &Path) -> toml::Table {
    toml::from_str(&std::fs::read_to_string(dir.join("dataset.toml")).unwrap()).unwrap()
}

fn entry<'a>(d: &'a toml::Table, name: &str) -> &'a toml::Table {
    d["trajectories"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| t.as_table().unwrap())
        .find(|t| t["name"].as_str() == Some(name))
        .unwrap()
}

fn f(t: &toml::Table, table: &str, key: &str) -> f64 {
    let v = &t[table][key];
    v.as_float()
        .or_else(|| v.as_integer().map(|i| i as f64))
        .unwrap()
}

fn wrap_deg(a: f64) -> f64 {
    (a + 180.0).rem_euclid(360.0) - 180.0
}

#[test]
fn realdata_dot_exports_import_with_the_shipped_map_and_auto_offset() {
    let Some(rd) = realdata() else { return };
    let root = tempfile::tempdir().unwrap();
    let map = dot_map(
        r#"axes = ["-x", "y", "-z"]"#,
        &[
            (r#"time_column = "t_s""#, r#"time_column = "time_s""#),
            ("time_offset_s = 0.0", r#"time_offset_s = "auto""#),
            (
                "velocity_columns = [\"v_north_mps\", \"v_east_mps\", \"v_down_mps\"]\n",
                "",
            ),
            (
                "attitude_columns = [\"roll_rad\", \"pitch_rad\", \"yaw_rad\"]\n",
                "",
            ),
        ],
    );
    std::fs::write(root.path().join("map.toml"), map).unwrap();
    let raw = rd.join("morpinet/raw");
    let rec = |dot: &str| {
        format!(
            "g_{dot}={},{}",
            raw.join(format!("raw_imu_g_{dot}.csv")).display(),
            raw.join("rtk_g.csv").display()
        )
    };
    let out = root.path().join("g");
    let (ok, err) = run(&[
        "import",
        "--map",
        &root.path().join("map.toml").display().to_string(),
        "--recording",
        &rec("4"),
        "--recording",
        &rec("5"),
        "--platform",
        "robot",
        "--out",
        &out.display().to_string(),
    ]);
    assert!(ok, "{err}");
    let d = dataset(&out);
    // README: raw packet 9156 (76.3 s) is RTK time 0, the IMU lagging 0.1-0.2 s in mission g;
    // roll/pitch at rest DOT 4 -1.0/4.5 deg, DOT 5 8.6/-2.4 deg; DOT 4's white noise
    // 100-160 ug/sqrt(Hz) and 0.005-0.006 deg/s/sqrt(Hz) (one 20 s stretch)
    for (name, roll, pitch) in [("g_4", -1.0, 4.5), ("g_5", 8.6, -2.4)] {
        let e = entry(&d, name);
        let start = f(e, "import", "reference_start_s");
        assert!(
            (start - 76.3).abs() < 0.4,
            "{name}: reference starts at {start} s"
        );
        assert_eq!(e["import"]["time_offset_source"].as_str(), Some("auto"));
        assert!(f(e, "import", "time_offset_correlation") > 0.8);
        let r2 = f(e, "import", "time_offset_runner_up_correlation");
        assert!(
            r2 < 0.8 * f(e, "import", "time_offset_correlation"),
            "{name}: runner-up {r2}"
        );
        assert_eq!(f(e, "import", "zero_packets_dropped"), 1.0);
        assert!(
            (f(e, "import", "roll_deg") - roll).abs() < 0.5,
            "{name}: roll"
        );
        assert!(
            (f(e, "import", "pitch_deg") - pitch).abs() < 0.5,
            "{name}: pitch"
        );
        let w = e["import"]["static_window_s"].as_array().unwrap();
        assert!(
            w[1].as_float().unwrap() > 70.0,
            "{name}: static window {w:?}"
        );
    }
    // the circular mean of (RTK course minus integrated gyro yaw) over the first metres: 68.1
    // deg on g_4 (measured for the issue); DOT 5 sits on the same plate
    let yaw = f(entry(&d, "g_4"), "import", "initial_yaw_deg");
    assert!(wrap_deg(yaw - 68.1).abs() < 2.0, "g_4 initial yaw {yaw}");
    let g4 = entry(&d, "g_4");
    let na = f(g4, "imu_figures", "accel_noise_density_ug_per_rthz");
    let ng = f(g4, "imu_figures", "gyro_noise_density_deg_per_s_per_rthz");
    assert!(
        (70.0..210.0).contains(&na),
        "g_4 accelerometer noise {na} ug/sqrt(Hz)"
    );
    assert!(
        (0.0025..0.012).contains(&ng),
        "g_4 gyro noise {ng} deg/s/sqrt(Hz)"
    );
}

#[test]
fn realdata_car_drives_import_with_their_glitch_packet_dropped() {
    let Some(rd) = realdata() else { return };
    let root = tempfile::tempdir().unwrap();
    let map = dot_map(
        r#"axes = ["y", "x", "-z"]"#,
        &[
            (r#"time_column = "t_s""#, r#"time_column = "t_dot_s""#),
            (r#"position = "ned""#, r#"position = "geodetic""#),
            (
                r#"position_columns = ["north_m", "east_m", "down_m"]"#,
                r#"position_columns = ["lat_deg", "lon_deg", "height_m"]"#,
            ),
            (
                "velocity_columns = [\"v_north_mps\", \"v_east_mps\", \"v_down_mps\"]\n",
                "",
            ),
            (
                "attitude_columns = [\"roll_rad\", \"pitch_rad\", \"yaw_rad\"]\n",
                "",
            ),
        ],
    );
    std::fs::write(root.path().join("map.toml"), map).unwrap();
    let facts: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(rd.join("wid-car/train/facts.json")).unwrap(),
    )
    .unwrap();
    let mut args: Vec<String> = vec![
        "import".into(),
        "--map".into(),
        root.path().join("map.toml").display().to_string(),
    ];
    for t in ["trial02", "trial08", "trial09"] {
        let dir = rd.join("wid-car/raw").join(t);
        args.push("--recording".into());
        args.push(format!(
            "{t}={},{}",
            dir.join("CAR.csv").display(),
            dir.join("reference.csv").display()
        ));
    }
    let out = root.path().join("car");
    args.extend([
        "--platform".into(),
        "robot".into(),
        "--out".into(),
        out.display().to_string(),
    ]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, err) = run(&refs);
    assert!(ok, "{err}");
    let d = dataset(&out);
    for t in ["trial02", "trial08", "trial09"] {
        let e = entry(&d, t);
        let x = &facts[t];
        let yaw = f(e, "import", "initial_yaw_deg");
        let want = x["initial_yaw_deg"].as_f64().unwrap();
        assert!(
            wrap_deg(yaw - want).abs() < 2.0,
            "{t}: initial yaw {yaw}, facts {want}"
        );
        for (key, fact) in [("roll_deg", "roll0_deg"), ("pitch_deg", "pitch0_deg")] {
            let got = f(e, "import", key);
            let want = x[fact].as_f64().unwrap();
            assert!((got - want).abs() < 0.5, "{t}: {key} {got}, facts {want}");
        }
        // parked with the engine idling at the start: a static window of at least 8 s
        let w = e["import"]["static_window_s"].as_array().unwrap();
        let len = w[1].as_float().unwrap() - w[0].as_float().unwrap();
        assert!(len >= 8.0, "{t}: static window {w:?}");
        assert_eq!(e["earth_model"].as_str(), Some("full"));
    }
    // trial09: one packet of NaN/Infinity values with a repeated SampleTimeFine
    let e = entry(&d, "trial09");
    assert_eq!(
        f(e, "import", "bad_packets_dropped") + f(e, "import", "time_glitch_packets_dropped"),
        1.0
    );
    // three recordings: a leave-one-out split each
    let splits = d["splits"].as_array().unwrap();
    assert_eq!(splits.len(), 4);
}

/// The map of pidr-bench's own CSV schema (the training runs of `realdata/*/train`), as shipped.
const SCHEMA_MAP: &str = include_str!("../maps/truth-schema.toml");

/// Every built-in method that is not a floor (the floors always run).
const ALL_METHODS: &str =
    "ins-2d,ins-3d,morpi-a,morpi-g,ekf-nhc,morpi-pinn,pidr,pidr-ekf,pidr-window-ekf";

/// Imports the training runs `names` of `realdata/<set>/train` and benchmarks every
/// leave-one-out split with the tiny profile; every method has a number on every fold but those
/// of `cannot`, each with the reason it must fail for.
fn leave_one_out(set: &str, names: &[&str], cannot: &[(&str, &str)]) {
    let Some(rd) = realdata() else { return };
    let root = tempfile::tempdir().unwrap();
    let p = |n: &str| root.path().join(n).display().to_string();
    std::fs::write(root.path().join("map.toml"), SCHEMA_MAP).unwrap();
    std::fs::write(root.path().join("tiny.toml"), TINY_PROFILE).unwrap();
    let mut args: Vec<String> = vec!["import".into(), "--map".into(), p("map.toml")];
    for n in names {
        let dir = rd.join(set).join("train");
        args.push("--recording".into());
        args.push(format!(
            "{n}={},{}",
            dir.join(format!("{n}.imu.csv")).display(),
            dir.join(format!("{n}.gt.csv")).display()
        ));
    }
    args.extend([
        "--platform".into(),
        "robot".into(),
        "--out".into(),
        p("data"),
    ]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, err) = run(&refs);
    assert!(ok, "{err}");
    for n in names {
        let split = format!("loo-{n}");
        let out = p(&split);
        let (ok, err) = run(&[
            "benchmark",
            "--dataset",
            &p("data"),
            "--split",
            &split,
            "--profile",
            &p("tiny.toml"),
            "--methods",
            ALL_METHODS,
            "--out",
            &out,
        ]);
        assert!(ok, "{split}: {err}");
        let study: serde_json::Value = serde_json::from_str(
            &std::fs::read_to_string(root.path().join(&split).join("results/study.json")).unwrap(),
        )
        .unwrap();
        let group = &study["parts"][0]["groups"][0];
        for f in group["failures"].as_array().unwrap() {
            let (m, why) = (f["method"].as_str().unwrap(), f.to_string());
            assert!(
                cannot
                    .iter()
                    .any(|(c, reason)| *c == m && why.contains(reason)),
                "{set} {split}: {m} failed: {why}"
            );
        }
        let scored: Vec<&str> = group["evaluations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| e["method"].as_str().unwrap())
            .collect();
        for id in [
            "2D INS",
            "3D INS",
            "MoRPI-A",
            "MoRPI-G",
            "EKF-NHC",
            "MoRPI-PINN",
            "PiDR",
            "PiDR-EKF",
            "PiDR-window-EKF",
            "stay-at-start",
            "train-mean",
            "motion-prior",
        ] {
            if cannot.iter().all(|(c, _)| *c != id) {
                assert!(
                    scored.contains(&id),
                    "{set} {split}: no number for {id}: {scored:?}"
                );
            }
        }
    }
}

#[test]
fn realdata_rc_car_training_runs_leave_one_out_every_method_scored() {
    leave_one_out("morpinet", &["a", "j", "k", "n"], &[]);
}

#[test]
fn realdata_car_drives_leave_one_out_every_method_scored() {
    // a car does not weave: its yaw rate has no strides for MoRPI-G's reference rules
    leave_one_out(
        "wid-car",
        &["trial02", "trial08", "trial09"],
        &[("MoRPI-G", "no periodic peaks in w_z")],
    );
}
