//! Files: CSV writers and readers with unit-carrying headers, the atomic run directory, and
//! the atomic writer every crate above `nav` uses ([`atomic`]).
//!
//! | file | columns |
//! |---|---|
//! | `truth.csv`, `gt.csv` | `t_s,north_m,east_m,down_m,v_north_mps,v_east_mps,v_down_mps,roll_rad,pitch_rad,yaw_rad` (+ `lat_rad,lon_rad,height_m` with the full Earth model) |
//! | `imu-<name>.csv` (`-ideal` for the error-free signal) | `t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps` (IMU axes) |
//! | `imu-<name>-increments.csv` (`-ideal-increments`) | `t_s,dt_s,dv_x_mps,dv_y_mps,dv_z_mps,dtheta_x_rad,dtheta_y_rad,dtheta_z_rad` (interval (t - dt, t]) |
//! | `scenario.toml` | the resolved scenario |
//! | `manifest.json` | seed, run, SHA-256 of `scenario.toml`, crate version, file list |
//!
//! Floats are printed with the shortest representation that reads back to the same `f64`
//! (exactly round-trip). Euler angles are ZYX (yaw, pitch, roll) of C_b^n. The readers accept
//! files of this schema from any source (a real recording): columns may come in any order and
//! extra columns are ignored; errors name the file and the line.

pub mod atomic;
mod read;
mod run;
mod write;

pub use read::{read_imu, read_increments, read_poses, read_positions};
pub use run::{write_run, Manifest};
pub use write::{write_imu, write_increments, write_poses};

/// Header of pose files (truth, GT) without geodetic columns.
pub const POSE_COLUMNS: [&str; 10] = [
    "t_s",
    "north_m",
    "east_m",
    "down_m",
    "v_north_mps",
    "v_east_mps",
    "v_down_mps",
    "roll_rad",
    "pitch_rad",
    "yaw_rad",
];
/// The extra geodetic columns of pose files (full Earth model).
pub const GEODETIC_COLUMNS: [&str; 3] = ["lat_rad", "lon_rad", "height_m"];
/// Header of IMU rate files.
pub const IMU_COLUMNS: [&str; 7] = [
    "t_s",
    "f_x_mps2",
    "f_y_mps2",
    "f_z_mps2",
    "w_x_radps",
    "w_y_radps",
    "w_z_radps",
];
/// Header of IMU increment files.
pub const INCREMENT_COLUMNS: [&str; 8] = [
    "t_s",
    "dt_s",
    "dv_x_mps",
    "dv_y_mps",
    "dv_z_mps",
    "dtheta_x_rad",
    "dtheta_y_rad",
    "dtheta_z_rad",
];
