//! The column map of `pidr-bench import` (`--map MAP.toml`): which columns of a vendor's IMU
//! log and reference log hold what, in which units and axes.
//!
//! ```toml
//! [imu]
//! skip_lines = 0                          # lines before the header (a vendor preamble)
//! time_column = "SampleTimeFine"
//! time_unit = "us"                        # s | ms | us | ns
//! time_wrap = 4294967296                  # optional: counter period in time units (unwrapped)
//! accel_columns = ["Acc_X", "Acc_Y", "Acc_Z"]
//! accel_unit = "m/s^2"                    # m/s^2 | g
//! gyro_columns = ["Gyr_X", "Gyr_Y", "Gyr_Z"]
//! gyro_unit = "deg/s"                     # rad/s | deg/s
//! axes = ["x", "-y", "-z"]                # body forward, right, down as signed sensor axes
//!
//! [reference]
//! time_column = "t_s"
//! time_unit = "s"
//! time_offset_s = 0.0                     # added to reference times (IMU clock = ref + offset)
//! position = "ned"                        # ned (metres) | geodetic (degrees, metres)
//! position_columns = ["north_m", "east_m", "down_m"]   # or latitude, longitude, height
//! velocity_columns = ["vn", "ve", "vd"]   # optional, m/s NED
//! attitude_columns = ["roll", "pitch", "yaw"]  # optional, ZYX Euler of body FRD in NED
//! attitude_unit = "deg"                   # rad | deg
//!
//! [derive]                                # optional (see `derive`)
//! static_s = 2.0
//! yaw_distance_m = 2.0
//! ```
//!
//! Without velocity columns the velocity is differenced from the positions; without attitude
//! columns it is derived (see [`super::derive`]).

use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::path::Path;

/// Standard gravity for a `g` accelerometer unit \[m/s^2\] (CGPM 1901).
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// The `[imu]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuMap {
    /// Lines before the header line.
    #[serde(default)]
    pub skip_lines: usize,
    /// Time column.
    pub time_column: String,
    /// Time unit: `s`, `ms`, `us` or `ns`.
    pub time_unit: String,
    /// Period of a wrapping time counter, in time units (unwrapped when it steps back).
    #[serde(default)]
    pub time_wrap: Option<f64>,
    /// Accelerometer x, y, z columns (sensor axes).
    pub accel_columns: [String; 3],
    /// `m/s^2` or `g`.
    pub accel_unit: String,
    /// Gyro x, y, z columns (sensor axes).
    pub gyro_columns: [String; 3],
    /// `rad/s` or `deg/s`.
    pub gyro_unit: String,
    /// The body's forward, right and down axes as signed sensor axes (`x`, `-y`, ...).
    pub axes: [String; 3],
}

/// The `[reference]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceMap {
    /// Lines before the header line.
    #[serde(default)]
    pub skip_lines: usize,
    /// Time column.
    pub time_column: String,
    /// Time unit.
    pub time_unit: String,
    /// Added to the reference times to put them on the IMU clock \[s\].
    #[serde(default)]
    pub time_offset_s: f64,
    /// `ned` or `geodetic`.
    pub position: String,
    /// North, east, down \[m\], or latitude \[deg\], longitude \[deg\], height \[m\].
    pub position_columns: [String; 3],
    /// Optional NED velocity columns [m/s].
    #[serde(default)]
    pub velocity_columns: Option<[String; 3]>,
    /// Optional roll, pitch, yaw columns (ZYX Euler of the body in NED).
    #[serde(default)]
    pub attitude_columns: Option<[String; 3]>,
    /// `rad` or `deg` (default `rad`).
    #[serde(default)]
    pub attitude_unit: Option<String>,
}

/// A map file.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportMap {
    /// The IMU log.
    pub imu: ImuMap,
    /// The reference log.
    pub reference: ReferenceMap,
    /// How velocity and attitude are derived where the reference lacks them.
    #[serde(default)]
    pub derive: super::derive::DeriveSpec,
}

/// Seconds per unit of `unit` (`s`, `ms`, `us`, `ns`).
///
/// # Errors
/// Another unit, naming `field` and the allowed values.
pub fn time_scale(field: &str, unit: &str) -> Result<f64> {
    Ok(match unit {
        "s" => 1.0,
        "ms" => 1e-3,
        "us" => 1e-6,
        "ns" => 1e-9,
        other => bail!("{field} = '{other}': allowed values are s, ms, us, ns"),
    })
}

/// A signed axis (`x`, `-y`, ...) as (sensor index, sign).
///
/// # Errors
/// Anything else, naming the field.
pub fn signed_axis(field: &str, s: &str) -> Result<(usize, f64)> {
    let (sign, name) = match s.strip_prefix('-') {
        Some(rest) => (-1.0, rest),
        None => (1.0, s.strip_prefix('+').unwrap_or(s)),
    };
    let i = match name {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => bail!("{field}: '{s}': allowed values are x, y, z with an optional sign (-y)"),
    };
    Ok((i, sign))
}

impl ImportMap {
    /// Reads and checks a map file.
    ///
    /// # Errors
    /// A file that does not parse (line and field named), a unit or axis outside the allowed
    /// values, or axes that are not a signed permutation.
    pub fn load(path: &Path) -> Result<Self> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let map: Self =
            toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        map.check()
            .with_context(|| format!("checking {}", path.display()))?;
        Ok(map)
    }

    /// The checks of [`Self::load`].
    ///
    /// # Errors
    /// As [`Self::load`].
    pub fn check(&self) -> Result<()> {
        time_scale("imu.time_unit", &self.imu.time_unit)?;
        time_scale("reference.time_unit", &self.reference.time_unit)?;
        if !["m/s^2", "g"].contains(&self.imu.accel_unit.as_str()) {
            bail!(
                "imu.accel_unit = '{}': allowed values are m/s^2, g",
                self.imu.accel_unit
            );
        }
        if !["rad/s", "deg/s"].contains(&self.imu.gyro_unit.as_str()) {
            bail!(
                "imu.gyro_unit = '{}': allowed values are rad/s, deg/s",
                self.imu.gyro_unit
            );
        }
        let mut seen = [false; 3];
        for a in &self.imu.axes {
            let (i, _) = signed_axis("imu.axes", a)?;
            if seen[i] {
                bail!(
                    "imu.axes = {:?}: each sensor axis must appear once (a signed permutation of x, y, z)",
                    self.imu.axes
                );
            }
            seen[i] = true;
        }
        if !["ned", "geodetic"].contains(&self.reference.position.as_str()) {
            bail!(
                "reference.position = '{}': allowed values are ned, geodetic",
                self.reference.position
            );
        }
        if let Some(u) = &self.reference.attitude_unit {
            if u != "rad" && u != "deg" {
                bail!("reference.attitude_unit = '{u}': allowed values are rad, deg");
            }
        }
        if !self.reference.time_offset_s.is_finite() {
            bail!("reference.time_offset_s must be finite");
        }
        Ok(())
    }
}
