//! Files: exact round trips, the atomic run directory, and every malformed input rejected with
//! an error naming the file and the line.

use sim::io::{
    read_imu, read_increments, read_poses, write_imu, write_increments, write_poses, write_run,
    Manifest,
};
use sim::Error;
use std::path::Path;

fn small_scenario() -> sim::Scenario {
    sim::Scenario::from_toml_str(
        r#"
name = "io-test"
seed = 11
imu_rate_hz = 50.0
earth_model = "full"
[trajectory]
kind = "circle"
radius_m = 4.0
speed_mps = 1.0
duration_s = 12.0
[ground_truth]
rate_hz = 5.0
position_noise_m = [0.1, 0.1, 0.2]
[[imus]]
name = "a"
preset = "xsens-dot"
lever_arm_m = [0.1, 0.0, 0.0]
[[imus]]
name = "b"
"#,
        "<io test>",
    )
    .expect("valid")
}

fn expect_csv_error(
    result: sim::Result<impl std::fmt::Debug>,
    path: &Path,
    line: u64,
    needle: &str,
) {
    match result {
        Err(Error::Csv {
            path: p,
            line: l,
            message,
        }) => {
            assert_eq!(p, path);
            assert_eq!(l, line, "line of: {message}");
            assert!(
                message.contains(needle),
                "'{message}' should mention '{needle}'"
            );
        }
        other => panic!("expected a CSV error about '{needle}', got {other:?}"),
    }
}

#[test]
fn written_files_read_back_bit_for_bit() {
    let s = small_scenario();
    let out = sim::simulate(&s, 0).expect("simulates");
    let dir = tempfile::tempdir().expect("tempdir");
    let p = dir.path().join("truth.csv");
    let truth = out.truth_trajectory();
    write_poses(&p, &truth, true).expect("writes");
    let back = read_poses(&p).expect("reads");
    assert_eq!(back.len(), truth.len());
    for (a, b) in truth.iter().zip(&back) {
        assert_eq!(a.t.to_bits(), b.t.to_bits());
        assert_eq!(a.p_n, b.p_n);
        assert_eq!(a.v_n, b.v_n);
        assert_eq!(a.geodetic, b.geodetic);
        // attitude goes through Euler angles: equal to round-off
        assert!(a.c_b_n.angle_to(&b.c_b_n) < 1e-14);
    }
    let p = dir.path().join("imu.csv");
    write_imu(&p, &out.imus[0].rates).expect("writes");
    assert_eq!(read_imu(&p).expect("reads"), out.imus[0].rates);
    let p = dir.path().join("inc.csv");
    write_increments(&p, &out.imus[0].increments).expect("writes");
    assert_eq!(read_increments(&p).expect("reads"), out.imus[0].increments);
}

#[test]
fn run_directory_holds_every_file_and_a_consistent_manifest() {
    let s = small_scenario();
    let out = sim::simulate(&s, 3).expect("simulates");
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    write_run(&dir, &out, &s, true).expect("writes");
    for f in [
        "truth.csv",
        "gt.csv",
        "imu-a.csv",
        "imu-a-increments.csv",
        "imu-a-ideal.csv",
        "imu-a-ideal-increments.csv",
        "imu-b.csv",
        "scenario.toml",
        "manifest.json",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing");
    }
    let manifest: Manifest =
        serde_json::from_str(&std::fs::read_to_string(dir.join("manifest.json")).expect("reads"))
            .expect("parses");
    assert_eq!((manifest.seed, manifest.run), (11, 3));
    assert_eq!(manifest.crate_version, env!("CARGO_PKG_VERSION"));
    let toml = std::fs::read_to_string(dir.join("scenario.toml")).expect("reads");
    use sha2::Digest;
    let digest: String = sha2::Sha256::digest(toml.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect();
    assert_eq!(manifest.scenario_sha256, digest);
    // the written scenario reproduces the run
    let again = sim::Scenario::load(&dir.join("scenario.toml")).expect("loads");
    assert_eq!(again.to_toml().expect("toml"), toml);
    assert_eq!(sim::simulate(&again, 3).expect("simulates"), out);
    // GT and truth read back with the GT at 5 Hz
    let gt = read_poses(&dir.join("gt.csv")).expect("reads");
    assert_eq!(gt.len(), 61);
    assert!(gt[0].geodetic.is_some());
    // nothing else was left next to the run
    let siblings: Vec<_> = std::fs::read_dir(root.path()).expect("lists").collect();
    assert_eq!(siblings.len(), 1);
}

#[test]
fn run_directory_is_never_written_over_existing_files() {
    let s = small_scenario();
    let out = sim::simulate(&s, 0).expect("simulates");
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    std::fs::create_dir(&dir).expect("creates");
    std::fs::write(dir.join("thesis.tex"), "precious").expect("writes");
    let err = write_run(&dir, &out, &s, false).expect_err("must refuse");
    assert!(matches!(err, Error::InvalidParameter { .. }), "{err:?}");
    assert_eq!(
        std::fs::read_to_string(dir.join("thesis.tex")).expect("kept"),
        "precious"
    );
    assert_eq!(std::fs::read_dir(&dir).expect("lists").count(), 1);
    assert_eq!(std::fs::read_dir(root.path()).expect("lists").count(), 1);
    // an empty directory is filled
    let empty = root.path().join("empty");
    std::fs::create_dir(&empty).expect("creates");
    write_run(&empty, &out, &s, false).expect("writes into an empty directory");
    assert!(empty.join("manifest.json").is_file());
}

#[test]
fn failed_run_write_leaves_no_directory_behind() {
    let s = small_scenario();
    let mut out = sim::simulate(&s, 0).expect("simulates");
    // an IMU name that cannot be a file name makes the write fail after truth.csv
    out.imus[1].name = "no/such/dir".into();
    let root = tempfile::tempdir().expect("tempdir");
    let dir = root.path().join("run");
    let err = write_run(&dir, &out, &s, false).expect_err("must fail");
    assert!(matches!(err, Error::Io { .. }), "{err:?}");
    assert!(!dir.exists());
    assert_eq!(
        std::fs::read_dir(root.path()).expect("lists").count(),
        0,
        "temporary directory left behind"
    );
}

#[test]
fn run_of_another_scenario_is_rejected() {
    let s = small_scenario();
    let out = sim::simulate(&s, 0).expect("simulates");
    let other = s.with_seed(12).expect("valid");
    let root = tempfile::tempdir().expect("tempdir");
    assert!(matches!(
        write_run(&root.path().join("r"), &out, &other, false),
        Err(Error::InvalidParameter { .. })
    ));
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).expect("writes");
    p
}

const IMU_HEADER: &str = "t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps";

#[test]
fn reader_accepts_reordered_and_extra_columns_of_a_real_recording() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(
        dir.path(),
        "rec.csv",
        "w_z_radps,t_s,temp_c,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps\n0.3,0.0,25.1,1,2,3,0.1,0.2\n0.6,0.01,25.1,4,5,6,0.4,0.5\n",
    );
    let imu = read_imu(&p).expect("reads");
    assert_eq!(imu.len(), 2);
    assert_eq!(imu[1].t, 0.01);
    assert_eq!(imu[1].f_b.to_array(), [4.0, 5.0, 6.0]);
    assert_eq!(imu[1].w_b.to_array(), [0.4, 0.5, 0.6]);
}

#[test]
fn reader_rejects_an_empty_file() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(dir.path(), "empty.csv", "");
    expect_csv_error(read_imu(&p), &p, 1, "empty file");
}

#[test]
fn reader_rejects_a_header_without_data() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(dir.path(), "header.csv", &format!("{IMU_HEADER}\n"));
    expect_csv_error(read_imu(&p), &p, 1, "no data rows");
}

#[test]
fn reader_rejects_a_missing_column() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(
        dir.path(),
        "missing.csv",
        "t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps\n0,1,2,3,4,5\n",
    );
    expect_csv_error(read_imu(&p), &p, 1, "missing column `w_z_radps`");
}

#[test]
fn reader_rejects_nan_and_infinity() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(
        dir.path(),
        "nan.csv",
        &format!("{IMU_HEADER}\n0,1,2,3,4,5,6\n0.01,1,NaN,3,4,5,6\n"),
    );
    expect_csv_error(read_imu(&p), &p, 3, "column `f_y_mps2`: non-finite");
    let p = write(
        dir.path(),
        "inf.csv",
        &format!("{IMU_HEADER}\n0,1,2,3,4,5,inf\n"),
    );
    expect_csv_error(read_imu(&p), &p, 2, "column `w_z_radps`: non-finite");
}

#[test]
fn reader_rejects_a_field_that_is_not_a_number() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(
        dir.path(),
        "text.csv",
        &format!("{IMU_HEADER}\n0,1,2,3,4,5,6\n0.01,1,2,x3,4,5,6\n"),
    );
    expect_csv_error(read_imu(&p), &p, 3, "not a number: 'x3'");
}

#[test]
fn reader_rejects_non_monotonic_time() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(
        dir.path(),
        "time.csv",
        &format!("{IMU_HEADER}\n0,1,2,3,4,5,6\n0.02,1,2,3,4,5,6\n0.02,1,2,3,4,5,6\n"),
    );
    expect_csv_error(read_imu(&p), &p, 4, "not strictly increasing");
}

#[test]
fn reader_rejects_a_wrong_number_of_fields() {
    let dir = tempfile::tempdir().expect("tempdir");
    let p = write(
        dir.path(),
        "fields.csv",
        &format!("{IMU_HEADER}\n0,1,2,3,4,5,6\n0.01,1,2,3,4,5\n"),
    );
    expect_csv_error(read_imu(&p), &p, 3, "wrong number of fields: 6");
}

#[test]
fn pose_reader_rejects_bad_files_and_reads_geodetic_columns_only_when_complete() {
    let dir = tempfile::tempdir().expect("tempdir");
    let header =
        "t_s,north_m,east_m,down_m,v_north_mps,v_east_mps,v_down_mps,roll_rad,pitch_rad,yaw_rad";
    let p = write(
        dir.path(),
        "gt.csv",
        &format!("{header},lat_rad\n0,1,2,3,0,0,0,0,0,0.5,0.57\n"),
    );
    let poses = read_poses(&p).expect("reads");
    assert!(
        poses[0].geodetic.is_none(),
        "an incomplete geodetic group is ignored"
    );
    assert!((poses[0].euler().yaw - 0.5).abs() < 1e-15);
    let p = write(dir.path(), "gt2.csv", "t_s,north_m\n0,1\n");
    expect_csv_error(read_poses(&p), &p, 1, "missing column `east_m`");
    let p = write(dir.path(), "inc.csv", "t_s,dt_s,dv_x_mps,dv_y_mps,dv_z_mps,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad\n0.01,0,0,0,0,0,0,0\n");
    expect_csv_error(read_increments(&p), &p, 2, "dt_s");
}

#[test]
fn reader_names_a_missing_file() {
    let p = Path::new("/nonexistent/dir/imu.csv");
    expect_csv_error(read_imu(p), p, 0, "cannot open");
}
