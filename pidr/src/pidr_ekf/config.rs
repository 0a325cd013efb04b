//! Configuration of the PiDR-EKF: the `[pidr-ekf]` section ([`PidrEkfSpec`]) validated into
//! [`PidrEkfConfig`].
//!
//! ```toml
//! [pidr-ekf]
//! update_rate_hz = 5.0        # optional; default: the GT rate of the training data
//! r_inflation = 1.0           # variance factor on the training-derived R (>= 1)
//! use_position = true         # which PiDR outputs are measurements (at least one)
//! use_velocity = true
//! use_attitude = true
//!
//! [pidr-ekf.r_override]       # optional 1-sigma values used as given (not inflated)
//! position_sigma_m = [0.5, 0.5, 0.2]         # north, east, down
//! velocity_sigma_mps = [0.05, 0.05, 0.02]    # north, east, down
//! attitude_sigma_deg = [1.0, 1.0, 3.0]       # roll, pitch, yaw
//!
//! [pidr-ekf.filter]           # the baselines filter core (baselines::ekf::FilterSpec)
//! mechanization = "flat"
//! ```

use crate::error::{invalid, Error, Result};
use baselines::ekf::{FilterParams, FilterSpec};
use nav::units::DEG;
use serde::{Deserialize, Serialize};

/// Section name used in error messages and field paths.
pub const SECTION: &str = "pidr-ekf";
/// Default inflation of the training-derived measurement variances: none. The time
/// correlation of the network's errors, which a white-noise R ignores, is measured on the
/// training data and applied as its own factor (`noise`, module doc: R times
/// max(1, T_int / dt_u)); until that was measured, this factor was 4 with no source (the
/// paper inflates R "conservatively" without a number). What is left unmodelled is the gap
/// between the network's error on its training data and on a path it never saw: the Monte
/// Carlo consistency test of `reproduce` shows it on the unseen paths (docs/physics.md
/// section 5).
pub const DEFAULT_R_INFLATION: f64 = 1.0;
/// Largest accepted R inflation factor.
pub const MAX_R_INFLATION: f64 = 1e6;
/// Largest accepted update rate \[Hz\] (above every IMU rate in use; a rate above the IMU's
/// updates at every IMU epoch).
pub const MAX_UPDATE_RATE_HZ: f64 = 10_000.0;

/// Per-quantity 1-sigma overrides of R as written in the file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ROverrideSpec {
    /// Position sigma north, east, down \[m\].
    pub position_sigma_m: Option<[f64; 3]>,
    /// Velocity sigma north, east, down [m/s].
    pub velocity_sigma_mps: Option<[f64; 3]>,
    /// Euler-angle sigma roll, pitch, yaw \[deg\].
    pub attitude_sigma_deg: Option<[f64; 3]>,
}

/// The `[pidr-ekf]` section as written in the file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PidrEkfSpec {
    /// Filter core (mechanization, IMU noise, initial uncertainty).
    pub filter: FilterSpec,
    /// Measurement update rate \[Hz\]; unset: the GT rate of the training data.
    pub update_rate_hz: Option<f64>,
    /// Factor on the training-derived measurement variances (>= 1).
    pub r_inflation: f64,
    /// Use the network's position as a measurement.
    pub use_position: bool,
    /// Use the network's velocity as a measurement.
    pub use_velocity: bool,
    /// Use the network's Euler angles as a measurement.
    pub use_attitude: bool,
    /// Per-quantity overrides of R.
    pub r_override: ROverrideSpec,
}

impl Default for PidrEkfSpec {
    fn default() -> Self {
        Self {
            filter: FilterSpec::default(),
            update_rate_hz: None,
            r_inflation: DEFAULT_R_INFLATION,
            use_position: true,
            use_velocity: true,
            use_attitude: true,
            r_override: ROverrideSpec::default(),
        }
    }
}

/// Which PiDR outputs are fused (validated: at least one; built by [`PidrEkfSpec::validate`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct MeasurementBlocks {
    position: bool,
    velocity: bool,
    attitude: bool,
}

impl MeasurementBlocks {
    /// All three blocks, as in the paper.
    pub const ALL: Self = Self {
        position: true,
        velocity: true,
        attitude: true,
    };

    /// Position (rows 0..3 of z).
    pub fn position(&self) -> bool {
        self.position
    }
    /// Velocity (rows 3..6 of z).
    pub fn velocity(&self) -> bool {
        self.velocity
    }
    /// Euler angles (rows 6..9 of z).
    pub fn attitude(&self) -> bool {
        self.attitude
    }

    /// The rows of the full 9-element z = (p, v, eta) that are used, in order.
    pub fn rows(&self) -> Vec<usize> {
        let mut rows = Vec::with_capacity(9);
        for (on, start) in [(self.position, 0), (self.velocity, 3), (self.attitude, 6)] {
            if on {
                rows.extend(start..start + 3);
            }
        }
        rows
    }
}

/// Validated per-quantity 1-sigma overrides of R, SI units; built by
/// [`PidrEkfSpec::validate`] or `Default` (no override).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ROverride {
    position: Option<[f64; 3]>,
    velocity: Option<[f64; 3]>,
    attitude: Option<[f64; 3]>,
}

impl ROverride {
    /// Position sigma NED \[m\].
    pub fn position(&self) -> Option<[f64; 3]> {
        self.position
    }
    /// Velocity sigma NED [m/s].
    pub fn velocity(&self) -> Option<[f64; 3]> {
        self.velocity
    }
    /// Euler-angle sigma roll, pitch, yaw \[rad\].
    pub fn attitude(&self) -> Option<[f64; 3]> {
        self.attitude
    }

    /// The override of the 9-element z as sigmas (None where the training value is used).
    pub fn sigmas(&self) -> [Option<f64>; 9] {
        let mut out = [None; 9];
        for (block, start) in [(self.position, 0), (self.velocity, 3), (self.attitude, 6)] {
            if let Some(s) = block {
                for (o, x) in out[start..start + 3].iter_mut().zip(s) {
                    *o = Some(x);
                }
            }
        }
        out
    }
}

/// Validated PiDR-EKF configuration, SI units; built by [`PidrEkfSpec::validate`] or
/// `Default`, then changed only through [`PidrEkfConfig::with_filter`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PidrEkfConfig {
    filter: FilterParams,
    update_rate_hz: Option<f64>,
    r_inflation: f64,
    blocks: MeasurementBlocks,
    r_override: ROverride,
}

impl Default for PidrEkfConfig {
    fn default() -> Self {
        PidrEkfSpec::default()
            .validate()
            .unwrap_or_else(|_| unreachable!("the default [pidr-ekf] section is valid"))
    }
}

impl PidrEkfConfig {
    /// Filter core.
    pub fn filter(&self) -> FilterParams {
        self.filter
    }
    /// Update rate \[Hz\]; `None`: the GT rate of the training data.
    pub fn update_rate_hz(&self) -> Option<f64> {
        self.update_rate_hz
    }
    /// Factor on the training-derived measurement variances.
    pub fn r_inflation(&self) -> f64 {
        self.r_inflation
    }
    /// Which outputs are fused.
    pub fn blocks(&self) -> MeasurementBlocks {
        self.blocks
    }
    /// Per-quantity overrides of R (used as given, not inflated).
    pub fn r_override(&self) -> ROverride {
        self.r_override
    }

    /// This configuration with another filter core (validated already: its own `with_*`
    /// methods check what they change).
    pub fn with_filter(mut self, filter: FilterParams) -> Self {
        self.filter = filter;
        self
    }

    /// Parses and validates the body of a `[pidr-ekf]` section.
    ///
    /// # Errors
    /// As [`PidrEkfSpec::from_toml`] and [`PidrEkfSpec::validate`].
    pub fn from_toml_str(text: &str) -> Result<Self> {
        PidrEkfSpec::from_toml(text)?.validate()
    }
}

fn sigmas(field: &str, v: Option<[f64; 3]>, scale: f64) -> Result<Option<[f64; 3]>> {
    let Some(s) = v else { return Ok(None) };
    for (i, x) in s.iter().enumerate() {
        if !(x.is_finite() && *x > 0.0) {
            return Err(invalid(
                &format!("{SECTION}.r_override.{field}[{i}]"),
                x,
                "a finite sigma > 0",
            ));
        }
    }
    Ok(Some(s.map(|x| x * scale)))
}

impl PidrEkfSpec {
    /// Parses the body of a `[pidr-ekf]` section.
    ///
    /// # Errors
    /// [`Error::ConfigParse`] for syntax errors and unknown or mistyped fields (the message
    /// names the field).
    pub fn from_toml(text: &str) -> Result<Self> {
        toml::from_str(text).map_err(|e| Error::ConfigParse {
            what: "PiDR-EKF",
            message: format!("[{SECTION}]: {e}"),
        })
    }

    /// Validates every field.
    ///
    /// # Errors
    /// [`Error::InvalidConfig`] naming the field (`pidr-ekf.r_inflation`,
    /// `pidr-ekf.filter.noise.bias_correlation_time_s`, ...), the value and the allowed range.
    pub fn validate(&self) -> Result<PidrEkfConfig> {
        let filter = self
            .filter
            .validate(&format!("{SECTION}.filter"))
            .map_err(super::from_baselines)?;
        let update_rate_hz = match self.update_rate_hz {
            None => None,
            Some(r) if r.is_finite() && r > 0.0 && r <= MAX_UPDATE_RATE_HZ => Some(r),
            Some(r) => {
                return Err(invalid(
                    &format!("{SECTION}.update_rate_hz"),
                    r,
                    &format!("(0, {MAX_UPDATE_RATE_HZ}] Hz, or unset for the GT rate"),
                ))
            }
        };
        let k = self.r_inflation;
        if !(k.is_finite() && (1.0..=MAX_R_INFLATION).contains(&k)) {
            return Err(invalid(
                &format!("{SECTION}.r_inflation"),
                k,
                &format!("[1, {MAX_R_INFLATION}] (a variance factor; < 1 is not conservative)"),
            ));
        }
        let blocks = MeasurementBlocks {
            position: self.use_position,
            velocity: self.use_velocity,
            attitude: self.use_attitude,
        };
        if blocks.rows().is_empty() {
            return Err(invalid(
                &format!("{SECTION}.use_position/use_velocity/use_attitude"),
                "all false",
                "at least one measurement block",
            ));
        }
        let o = &self.r_override;
        Ok(PidrEkfConfig {
            filter,
            update_rate_hz,
            r_inflation: k,
            blocks,
            r_override: ROverride {
                position: sigmas("position_sigma_m", o.position_sigma_m, 1.0)?,
                velocity: sigmas("velocity_sigma_mps", o.velocity_sigma_mps, 1.0)?,
                attitude: sigmas("attitude_sigma_deg", o.attitude_sigma_deg, DEG)?,
            },
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn documented_defaults_are_the_codes() {
        // the R row of the table in `pidr_ekf`'s module doc says "= 1"; this module's TOML
        // block shows r_inflation = 1.0 and all three measurement blocks on
        assert_eq!(DEFAULT_R_INFLATION, 1.0);
        let d = PidrEkfSpec::default();
        assert_eq!(d.r_inflation, DEFAULT_R_INFLATION);
        assert!(d.use_position && d.use_velocity && d.use_attitude);
        assert_eq!(d.update_rate_hz, None);
    }

    #[test]
    fn with_filter_is_what_the_getter_returns_and_keeps_the_rest() {
        use baselines::ins::MechanizationKind;
        let d = PidrEkfConfig::default();
        let filter = d.filter().with_mechanization(MechanizationKind::Flat);
        let c = d.with_filter(filter);
        assert_eq!(c.filter(), filter);
        assert_eq!(c.filter().mechanization(), MechanizationKind::Flat);
        assert_eq!(
            (c.r_inflation(), c.blocks(), c.update_rate_hz()),
            (d.r_inflation(), d.blocks(), d.update_rate_hz())
        );
        assert_eq!(c.blocks(), MeasurementBlocks::ALL);
    }
}
