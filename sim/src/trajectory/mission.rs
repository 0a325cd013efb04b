//! The 3D AUV mission: a list of legs, each optionally preceded by a turn, flown at a cruise
//! speed with depth changes made by pitching down (dive) or up (climb).
//!
//! ```toml
//! [trajectory]
//! kind = "mission"
//! start_position_m = [0.0, 0.0, 5.0]   # start at 5 m depth
//! start_heading_deg = 45.0
//! speed_mps = 0.8
//! turn_radius_m = 15.0
//!
//! [[trajectory.legs]]
//! length_m = 80.0
//! depth_m = 20.0        # dive to 20 m during this leg
//!
//! [[trajectory.legs]]
//! turn_deg = 120.0      # turn right by 120 degrees before the leg
//! length_m = 60.0
//! speed_mps = 0.9       # speed up at the start of the leg
//! ```
//!
//! Within a leg the order is: turn, speed change, depth change, straight remainder. A leg's
//! `length_m` is the horizontal distance from the end of its turn to the end of the leg; it
//! must cover the speed change and the depth change.

use super::segments::{add_depth_change, add_turn};
use crate::motion::{Motion, MotionBuilder, Targets};
use crate::validate::invalid;
use crate::Result;
use nalgebra::Vector3;
use nav::units::DEG;
use nav::validate::{finite, finite3, in_range, non_negative, positive};
use serde::{Deserialize, Serialize};

fn default_turn_radius() -> f64 {
    20.0
}
fn default_max_pitch() -> f64 {
    10.0
}
fn default_pitch_ramp() -> f64 {
    5.0
}
fn default_speed_ramp() -> f64 {
    10.0
}

/// An AUV mission.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MissionSpec {
    /// Start position north, east, down \[m\] (down = depth below the origin).
    #[serde(default)]
    pub start_position_m: [f64; 3],
    /// Start heading \[deg\].
    #[serde(default)]
    pub start_heading_deg: f64,
    /// Cruise speed at the start [m/s].
    pub speed_mps: f64,
    /// Rest before accelerating to the cruise speed \[s\]; 0 starts already at cruise speed.
    #[serde(default)]
    pub start_still_s: f64,
    /// Turn radius of every turn \[m\].
    #[serde(default = "default_turn_radius")]
    pub turn_radius_m: f64,
    /// Largest pitch magnitude of dives and climbs \[deg\].
    #[serde(default = "default_max_pitch")]
    pub max_pitch_deg: f64,
    /// Pitch ramp time of dives and climbs \[s\].
    #[serde(default = "default_pitch_ramp")]
    pub pitch_ramp_s: f64,
    /// Duration of speed changes \[s\].
    #[serde(default = "default_speed_ramp")]
    pub speed_ramp_s: f64,
    /// The legs.
    pub legs: Vec<LegSpec>,
}

/// One leg of a mission.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LegSpec {
    /// Heading change before the leg \[deg\], positive to the right.
    #[serde(default)]
    pub turn_deg: f64,
    /// Horizontal length of the leg after its turn \[m\].
    pub length_m: f64,
    /// Depth at the end of the leg \[m\] (default: unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub depth_m: Option<f64>,
    /// Cruise speed of the leg [m/s] (default: unchanged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speed_mps: Option<f64>,
}

impl MissionSpec {
    /// Builds the motion.
    ///
    /// # Errors
    /// A bad value, or a leg too short for its speed and depth changes.
    pub fn build(&self, field: &str) -> Result<Motion> {
        let f = |n: &str| format!("{field}.{n}");
        let p = finite3(&f("start_position_m"), self.start_position_m)?;
        let heading = finite(&f("start_heading_deg"), self.start_heading_deg)? * DEG;
        let v0 = positive(&f("speed_mps"), self.speed_mps)?;
        let still = non_negative(&f("start_still_s"), self.start_still_s)?;
        let radius = positive(&f("turn_radius_m"), self.turn_radius_m)?;
        let pitch = in_range(&f("max_pitch_deg"), self.max_pitch_deg, 0.1, 60.0)? * DEG;
        let pitch_ramp = positive(&f("pitch_ramp_s"), self.pitch_ramp_s)?;
        let speed_ramp = positive(&f("speed_ramp_s"), self.speed_ramp_s)?;
        let mut b = MotionBuilder::new(
            Vector3::from(p),
            heading,
            if still > 0.0 { 0.0 } else { v0 },
            0.0,
            0.0,
        );
        if still > 0.0 {
            b.hold(still);
            b.ramp(
                speed_ramp,
                Targets {
                    speed: Some(v0),
                    ..Targets::default()
                },
            );
        }
        let mut depth = p[2];
        for (i, leg) in self.legs.iter().enumerate() {
            let lf = |n: &str| format!("{field}.legs[{i}].{n}");
            let turn = finite(&lf("turn_deg"), leg.turn_deg)? * DEG;
            let length = positive(&lf("length_m"), leg.length_m)?;
            let rate = b.speed() / radius;
            add_turn(&mut b, turn, rate, None, 0.0, &lf("turn_deg"))?;
            let mut used = 0.0;
            if let Some(v) = leg.speed_mps {
                let v = positive(&lf("speed_mps"), v)?;
                if v != b.speed() {
                    used += 0.5 * (b.speed() + v) * speed_ramp;
                    b.ramp(
                        speed_ramp,
                        Targets {
                            speed: Some(v),
                            ..Targets::default()
                        },
                    );
                }
            }
            if let Some(z) = leg.depth_m {
                let z = finite(&lf("depth_m"), z)?;
                used += add_depth_change(&mut b, z - depth, pitch, pitch_ramp, &lf("depth_m"))?;
                depth = z;
            }
            let rest = length - used;
            if rest < 0.0 {
                return Err(invalid(
                    &lf("length_m"),
                    length,
                    &format!("at least {used:.3} m (the leg's speed and depth changes)"),
                ));
            }
            b.hold(rest / b.speed());
        }
        Ok(b.build())
    }
}
