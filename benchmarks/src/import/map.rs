//! The column map of `pidr-bench import` (`--map MAP.toml`): which columns of a vendor's IMU
//! log and reference log hold what, in which units and axes, how the two clocks are aligned,
//! and which IMU figures the filters use.
//!
//! ```toml
//! [imu]
//! skip_lines = 0                          # optional: the header is found by the column names
//! time_column = "SampleTimeFine"
//! time_unit = "us"                        # s | ms | us | ns
//! time_wrap = 4294967296                  # optional: counter period in time units (unwrapped)
//! packet_column = "PacketCounter"         # optional: lost packets found from its gaps
//! packet_wrap = 65536                     # optional: the packet counter's period
//! max_gap_s = 1.0                         # optional: a longer gap in the log is an error
//! accel_columns = ["Acc_X", "Acc_Y", "Acc_Z"]
//! accel_unit = "m/s^2"                    # m/s^2 | g
//! gyro_columns = ["Gyr_X", "Gyr_Y", "Gyr_Z"]
//! gyro_unit = "deg/s"                     # rad/s | deg/s
//! axes = ["x", "-y", "-z"]                # body forward, right, down as signed sensor axes
//! preset = "xsens-dot"                    # optional: IMU figures (built-in name or .toml path)
//! calibrate_gyro = true                   # optional: remove the static window's gyro bias
//!
//! [reference]
//! time_column = "t_s"
//! time_unit = "s"
//! time_offset_s = 0.0                     # seconds added to reference times, or "auto"
//! position = "ned"                        # ned (metres) | geodetic (degrees, metres)
//! position_columns = ["north_m", "east_m", "down_m"]   # or latitude, longitude, height
//! velocity_columns = ["vn", "ve", "vd"]   # optional, m/s NED
//! attitude_columns = ["roll", "pitch", "yaw"]  # optional, ZYX Euler of body FRD in NED
//! attitude_unit = "deg"                   # rad | deg
//!
//! [derive]                                # optional (see `derive`)
//! [align]                                 # optional (see `align`), for time_offset_s = "auto"
//! [statics]                               # optional (see `statics`): the static window
//! ```
//!
//! Without velocity columns the velocity is differenced from the positions; without attitude
//! columns it is derived (see [`super::derive`]).

use anyhow::{bail, Context, Result};
use serde::Deserialize;
use std::path::{Path, PathBuf};

/// Standard gravity for a `g` accelerometer unit \[m/s^2\] (CGPM 1901).
pub const STANDARD_GRAVITY: f64 = 9.806_65;

/// The `[imu]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImuMap {
    /// Lines to pass over before the header is searched (the header is found by the column
    /// names, so a vendor preamble needs no count).
    #[serde(default)]
    pub skip_lines: usize,
    /// Time column.
    pub time_column: String,
    /// Time unit: `s`, `ms`, `us` or `ns`.
    pub time_unit: String,
    /// Period of a wrapping time counter, in time units (unwrapped when it steps back).
    #[serde(default)]
    pub time_wrap: Option<f64>,
    /// Packet counter column: its gaps are lost packets (counted and reported).
    #[serde(default)]
    pub packet_column: Option<String>,
    /// Period of a wrapping packet counter.
    #[serde(default)]
    pub packet_wrap: Option<f64>,
    /// The longest gap in the IMU log that is accepted \[s\] (lost packets); default 1 s.
    #[serde(default = "default_max_gap")]
    pub max_gap_s: f64,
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
    /// IMU figures: a built-in preset name or a preset `.toml` (relative to the map's folder).
    #[serde(default)]
    pub preset: Option<String>,
    /// Remove the gyro bias measured over the static window from every sample (default true;
    /// nothing is removed when the log has no static window).
    #[serde(default = "default_true")]
    pub calibrate_gyro: bool,
}

fn default_max_gap() -> f64 {
    1.0
}
fn default_true() -> bool {
    true
}

/// The reference's clock offset: seconds, or found from the data.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TimeOffset {
    /// Added to the reference times \[s\].
    Seconds(f64),
    /// Found by cross-correlating the IMU's yaw rate with the reference's course rate
    /// ([`super::align`]).
    Auto,
}

impl<'de> Deserialize<'de> for TimeOffset {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Raw {
            Number(f64),
            Text(String),
        }
        match Raw::deserialize(d)? {
            Raw::Number(x) => Ok(Self::Seconds(x)),
            Raw::Text(s) => TimeOffset::parse(&s).map_err(serde::de::Error::custom),
        }
    }
}

impl Default for TimeOffset {
    fn default() -> Self {
        Self::Seconds(0.0)
    }
}

impl TimeOffset {
    /// `auto` or a number of seconds.
    ///
    /// # Errors
    /// Anything else, naming the allowed values.
    pub fn parse(s: &str) -> Result<Self, String> {
        if s == "auto" {
            return Ok(Self::Auto);
        }
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Self::Seconds(x)),
            _ => Err(format!(
                "time_offset_s = '{s}': allowed values are a finite number of seconds or \"auto\""
            )),
        }
    }
}

/// The `[reference]` table.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceMap {
    /// Lines to pass over before the header is searched.
    #[serde(default)]
    pub skip_lines: usize,
    /// Time column.
    pub time_column: String,
    /// Time unit.
    pub time_unit: String,
    /// Added to the reference times to put them on the IMU clock \[s\], or `"auto"`.
    #[serde(default)]
    pub time_offset_s: TimeOffset,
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
    /// The reference's position noise, one sigma per axis \[m\] (a datasheet figure: about
    /// 0.01-0.02 for RTK fixed, 0.1 for the RTK of the DOT recordings, meters for a GNSS
    /// fix); written into `dataset.toml` for the filters' initial sigma and NEES.
    #[serde(default)]
    pub position_sigma_m: Option<f64>,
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
    /// The automatic time alignment.
    #[serde(default)]
    pub align: super::align::AlignSpec,
    /// The static window.
    #[serde(default)]
    pub statics: super::statics::StaticSpec,
    /// The folder of the map file (presets are found relative to it).
    #[serde(skip)]
    pub folder: PathBuf,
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

/// The determinant of a signed permutation (+1 for a rotation, -1 for a mirror image).
fn determinant(axes: &[(usize, f64); 3]) -> f64 {
    let mut m = [[0.0; 3]; 3];
    for (row, &(i, s)) in axes.iter().enumerate() {
        m[row][i] = s;
    }
    m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
        - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
        + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
}

impl ImuMap {
    /// The axes as (sensor index, sign) for body forward, right, down.
    ///
    /// # Errors
    /// An axis name outside x, y, z with an optional sign.
    pub fn signed_axes(&self) -> Result<[(usize, f64); 3]> {
        Ok([
            signed_axis("imu.axes", &self.axes[0])?,
            signed_axis("imu.axes", &self.axes[1])?,
            signed_axis("imu.axes", &self.axes[2])?,
        ])
    }
}

impl ImportMap {
    /// Reads and checks a map file.
    ///
    /// # Errors
    /// A file that does not parse (line and field named), a unit or axis outside the allowed
    /// values, or axes that are not a rotation.
    pub fn load(path: &Path) -> Result<Self> {
        let text =
            std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
        let mut map: Self =
            toml::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
        map.folder = path.parent().map(Path::to_path_buf).unwrap_or_default();
        map.check()
            .with_context(|| format!("checking {}", path.display()))?;
        Ok(map)
    }

    /// The preset named by `imu.preset`, found as a built-in name, a path relative to the map's
    /// folder, or a path as given.
    ///
    /// # Errors
    /// A preset that does not load (named, with the built-in names).
    pub fn preset(&self) -> Result<Option<sim::presets::Preset>> {
        let Some(name) = &self.imu.preset else {
            return Ok(None);
        };
        let beside = self.folder.join(name);
        let name = if !sim::presets::names().contains(&name.as_str()) && beside.is_file() {
            beside.display().to_string()
        } else {
            name.clone()
        };
        Ok(Some(
            sim::presets::load(&name).with_context(|| format!("imu.preset = '{name}'"))?,
        ))
    }

    /// The checks of [`Self::load`].
    ///
    /// # Errors
    /// As [`Self::load`].
    pub fn check(&self) -> Result<()> {
        time_scale("imu.time_unit", &self.imu.time_unit)?;
        time_scale("reference.time_unit", &self.reference.time_unit)?;
        if let Some(v) = self.reference.position_sigma_m {
            if !(v.is_finite() && v > 0.0 && v <= 1000.0) {
                bail!("reference.position_sigma_m = {v}: must be a number of metres in (0, 1000]");
            }
        }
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
        let axes = self.imu.signed_axes()?;
        let mut seen = [false; 3];
        for &(i, _) in &axes {
            if seen[i] {
                bail!(
                    "imu.axes = {:?}: each sensor axis must appear once (a signed permutation of x, y, z)",
                    self.imu.axes
                );
            }
            seen[i] = true;
        }
        if determinant(&axes) < 0.0 {
            bail!(
                "imu.axes = {:?}: a mirror image (determinant -1), not a rotation: flip the sign of one axis",
                self.imu.axes
            );
        }
        if !(self.imu.max_gap_s.is_finite() && self.imu.max_gap_s > 0.0) {
            bail!(
                "imu.max_gap_s = {}: allowed values are finite and > 0 s",
                self.imu.max_gap_s
            );
        }
        for (field, w) in [
            ("imu.time_wrap", self.imu.time_wrap),
            ("imu.packet_wrap", self.imu.packet_wrap),
        ] {
            if let Some(w) = w {
                if !(w.is_finite() && w > 0.0) {
                    bail!("{field} = {w}: allowed values are finite and > 0");
                }
            }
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
        if let TimeOffset::Seconds(x) = self.reference.time_offset_s {
            if !x.is_finite() {
                bail!("reference.time_offset_s must be finite or \"auto\"");
            }
        }
        self.derive.check()?;
        self.align.check()?;
        self.statics.check()?;
        self.preset()?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axes(a: [&str; 3]) -> [(usize, f64); 3] {
        [
            signed_axis("a", a[0]).unwrap(),
            signed_axis("a", a[1]).unwrap(),
            signed_axis("a", a[2]).unwrap(),
        ]
    }

    #[test]
    fn determinant_tells_a_rotation_from_a_mirror_image() {
        assert_eq!(determinant(&axes(["x", "y", "z"])), 1.0);
        assert_eq!(determinant(&axes(["x", "-y", "-z"])), 1.0);
        assert_eq!(determinant(&axes(["-x", "y", "-z"])), 1.0);
        assert_eq!(determinant(&axes(["y", "x", "-z"])), 1.0);
        assert_eq!(determinant(&axes(["x", "y", "-z"])), -1.0);
        assert_eq!(determinant(&axes(["y", "x", "z"])), -1.0);
    }

    #[test]
    fn time_offset_takes_seconds_or_auto_and_names_the_allowed_values() {
        assert_eq!(TimeOffset::parse("auto"), Ok(TimeOffset::Auto));
        assert_eq!(TimeOffset::parse("-0.5"), Ok(TimeOffset::Seconds(-0.5)));
        let e = TimeOffset::parse("soon").unwrap_err();
        assert!(e.contains("auto") && e.contains("soon"), "{e}");
    }
}
