//! `import` with the shipped Xsens DOT map, on a recording the simulator writes in the DOT's
//! CSV layout (microsecond counter that wraps, forward-left-up sensor axes, deg/s gyro) and a
//! reference on another clock: the imported files navigate to the same solution as the native
//! ones; and a reference with positions only gets a derived velocity and attitude close to the
//! truth.

use std::fmt::Write as _;
use std::path::Path;

mod common;
use common::run;

/// 3 s at rest, then a straight run at heading 30 deg, turns and a stop; 100 Hz (whole
/// microseconds), noise-free 5 Hz GT.
const SCENARIO: &str = r#"
name = "dot-roundtrip"
seed = 11
imu_rate_hz = 100.0
earth_model = "flat"
[trajectory]
kind = "segments"
start_heading_deg = 30.0
[[trajectory.segments]]
kind = "straight"
duration_s = 3.0
[[trajectory.segments]]
kind = "speed"
to_mps = 0.5
duration_s = 3.0
[[trajectory.segments]]
kind = "straight"
duration_s = 10.0
[[trajectory.segments]]
kind = "turn"
angle_deg = 90.0
radius_m = 3.0
[[trajectory.segments]]
kind = "straight"
duration_s = 10.0
[[trajectory.segments]]
kind = "turn"
angle_deg = -60.0
radius_m = 4.0
[[trajectory.segments]]
kind = "stop"
duration_s = 2.0
[ground_truth]
rate_hz = 5.0
[[imus]]
name = "dot"
preset = "xsens-dot"
"#;

/// The IMU clock's offset from the simulation's \[s\]: the counter starts 30 s before it wraps.
const CLOCK_S: f64 = 4294.967296 - 30.0;
/// The reference's clock is this far behind the IMU's \[s\].
const REFERENCE_LAG_S: f64 = 0.25;

/// The IMU samples as a DOT CSV export would hold them.
fn write_vendor_imu(imu: &[nav::ImuSample], path: &Path) {
    let mut s = String::from("PacketCounter,SampleTimeFine,Acc_X,Acc_Y,Acc_Z,Gyr_X,Gyr_Y,Gyr_Z\n");
    let deg = 180.0 / std::f64::consts::PI;
    for (k, m) in imu.iter().enumerate() {
        let counter = (((m.t + CLOCK_S) * 1e6).round() as u64) % (1u64 << 32);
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
    std::fs::write(path, s).unwrap();
}

fn navigate(imu: &str, gt: &str, out: &str) -> Vec<nav::PoseSample> {
    let (ok, err) = run(&[
        "navigate", "--method", "ins-2d", "--imu", imu, "--gt", gt, "--out", out,
    ]);
    assert!(ok, "{err}");
    sim::io::read_poses(Path::new(out)).unwrap()
}

#[test]
fn a_dot_export_imports_to_the_native_solution_and_positions_only_get_an_attitude() {
    let root = tempfile::tempdir().unwrap();
    let p = |n: &str| root.path().join(n).display().to_string();
    std::fs::write(root.path().join("s.toml"), SCENARIO).unwrap();
    let (ok, err) = run(&["simulate", "--scenario", &p("s.toml"), "--out", &p("run")]);
    assert!(ok, "{err}");
    let imu = sim::io::read_imu(&root.path().join("run/imu-dot.csv")).unwrap();
    let gt = sim::io::read_poses(&root.path().join("run/gt.csv")).unwrap();
    write_vendor_imu(&imu, &root.path().join("dot.csv"));
    let shifted: Vec<nav::PoseSample> = gt
        .iter()
        .map(|g| nav::PoseSample {
            t: g.t + CLOCK_S - REFERENCE_LAG_S,
            ..*g
        })
        .collect();
    sim::io::write_poses(&root.path().join("ref.csv"), &shifted, false).unwrap();
    let shipped =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("maps/xsens-dot.toml"))
            .unwrap();
    // the conversion alone: the static window's gyro bias is not removed here (that it is by
    // default is checked at the end)
    let map = shipped
        .replace(
            "time_offset_s = 0.0",
            &format!("time_offset_s = {REFERENCE_LAG_S}"),
        )
        .replace("calibrate_gyro = true", "calibrate_gyro = false");
    assert_ne!(map, shipped);
    std::fs::write(root.path().join("map.toml"), &map).unwrap();
    let rec = format!("R={},{}", p("dot.csv"), p("ref.csv"));
    let (ok, err) = run(&[
        "import",
        "--map",
        &p("map.toml"),
        "--recording",
        &rec,
        "--platform",
        "robot",
        "--out",
        &p("imp"),
    ]);
    assert!(ok, "{err}");
    let native = navigate(&p("run/imu-dot.csv"), &p("run/gt.csv"), &p("native.csv"));
    let imported = navigate(
        &p("imp/R/imu-imu.csv"),
        &p("imp/R/gt.csv"),
        &p("imported.csv"),
    );
    assert_eq!(native.len(), imported.len());
    let worst = native
        .iter()
        .zip(&imported)
        .map(|(a, b)| (a.p_n - b.p_n).norm() + (a.t - b.t).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-6, "imported solution differs by {worst} m");
    // the imported folder is a dataset: benchmark reads it
    let (ok, err) = run(&[
        "benchmark",
        "--dataset",
        &p("imp"),
        "--methods",
        "ins-2d",
        "--out",
        &p("bench"),
    ]);
    assert!(ok, "{err}");

    // positions only: velocity differenced, roll and pitch levelled from the first 2 s at
    // rest, yaw from the first 2 m and the gyro
    let positions_only = map
        .replace(
            "velocity_columns = [\"v_north_mps\", \"v_east_mps\", \"v_down_mps\"]\n",
            "",
        )
        .replace(
            "attitude_columns = [\"roll_rad\", \"pitch_rad\", \"yaw_rad\"]\n",
            "",
        );
    std::fs::write(root.path().join("map2.toml"), positions_only).unwrap();
    let (ok, err) = run(&[
        "import",
        "--map",
        &p("map2.toml"),
        "--recording",
        &rec,
        "--platform",
        "robot",
        "--out",
        &p("imp2"),
    ]);
    assert!(ok, "{err}");
    let derived = sim::io::read_poses(&root.path().join("imp2/R/gt.csv")).unwrap();
    assert_eq!(derived.len(), gt.len());
    for (d, g) in derived.iter().zip(&gt) {
        let (ed, eg) = (d.euler(), g.euler());
        let wrap = |a: f64| {
            (a + std::f64::consts::PI).rem_euclid(2.0 * std::f64::consts::PI) - std::f64::consts::PI
        };
        assert!(
            (ed.roll - eg.roll).abs().to_degrees() < 1.0,
            "roll at {}",
            g.t
        );
        assert!(
            (ed.pitch - eg.pitch).abs().to_degrees() < 1.0,
            "pitch at {}",
            g.t
        );
        assert!(
            wrap(ed.yaw - eg.yaw).abs().to_degrees() < 3.0,
            "yaw at {}: {} vs {}",
            g.t,
            ed.yaw,
            eg.yaw
        );
        assert!((d.v_n - g.v_n).norm() < 0.06, "velocity at {}", g.t);
    }
    // a unit outside the allowed values is named
    std::fs::write(
        root.path().join("bad.toml"),
        map.replace("gyro_unit = \"deg/s\"", "gyro_unit = \"dps\""),
    )
    .unwrap();
    let (ok, err) = run(&[
        "import",
        "--map",
        &p("bad.toml"),
        "--recording",
        &rec,
        "--platform",
        "robot",
        "--out",
        &p("imp3"),
    ]);
    assert!(
        !ok && err.contains("gyro_unit") && err.contains("rad/s, deg/s"),
        "{err}"
    );
    assert!(!root.path().join("imp3").exists());

    // the shipped map removes the gyro bias of the 3 s at rest and says so in dataset.toml;
    // the simulated DOT's white noise is read back from that window
    let calibrated = shipped.replace(
        "time_offset_s = 0.0",
        &format!("time_offset_s = {REFERENCE_LAG_S}"),
    );
    std::fs::write(root.path().join("map4.toml"), calibrated).unwrap();
    let (ok, err) = run(&[
        "import",
        "--map",
        &p("map4.toml"),
        "--recording",
        &rec,
        "--platform",
        "robot",
        "--out",
        &p("imp4"),
    ]);
    assert!(ok, "{err}");
    let d: toml::Table =
        toml::from_str(&std::fs::read_to_string(root.path().join("imp4/dataset.toml")).unwrap())
            .unwrap();
    let t = d["trajectories"][0].as_table().unwrap();
    let w = t["import"]["static_window_s"].as_array().unwrap();
    assert!(w[1].as_float().unwrap() > 2.0, "static window {w:?}");
    assert_eq!(
        t["import"]["gyro_bias_removed_deg_per_s"]
            .as_array()
            .unwrap()
            .len(),
        3
    );
    // 3 s at tau = 0.75 s: a few degrees of freedom, so a factor of 2 either way
    let na = t["imu_figures"]["accel_noise_density_ug_per_rthz"]
        .as_float()
        .unwrap();
    assert!(
        (60.0..240.0).contains(&na),
        "accelerometer noise {na} ug/sqrt(Hz), preset 120"
    );
}
