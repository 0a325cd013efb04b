//! Closed-form shapes: static, circle, rectangle, and the snake weave over a base shape.
//!
//! Circles and rectangles start at rest (`start_still_s`), accelerate over `ramp_s`, fly their
//! shape until the time budget ends, decelerate over `ramp_s` and rest for the remaining time
//! (at least `end_still_s`). The circle accelerates with its turn rate growing in proportion to
//! the speed, so the path is the same circle from the first centimetre; the final deceleration
//! does the same. Rectangle corners are smooth turns of nominal radius `corner_radius_m`
//! (turn rate = speed / radius, with smooth rate ramps); the straights are shortened by the
//! corner set-back computed from the actual turn, so every lap closes exactly on the
//! rectangle's sides.

use super::segments::{add_stop, add_turn, integrate01};
use super::TrajectorySpec;
use crate::motion::{smoothstep, Motion, MotionBuilder, Targets};
use crate::validate::invalid;
use crate::Result;
use nalgebra::Vector3;
use nav::units::DEG;
use nav::validate::{finite, finite3, in_range, non_negative, positive};
use serde::{Deserialize, Serialize};

fn default_still() -> f64 {
    2.0
}
fn default_ramp() -> f64 {
    3.0
}

/// Turning direction seen from above (north up, east right).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// Clockwise: turning right, heading increasing.
    #[default]
    Cw,
    /// Counter-clockwise: turning left.
    Ccw,
}

impl Direction {
    fn sign(self) -> f64 {
        match self {
            Self::Cw => 1.0,
            Self::Ccw => -1.0,
        }
    }
}

/// At rest for `duration_s`, with a fixed attitude.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StaticSpec {
    /// Duration \[s\].
    pub duration_s: f64,
    /// Position north, east, down \[m\].
    #[serde(default)]
    pub position_m: [f64; 3],
    /// Heading \[deg\].
    #[serde(default)]
    pub heading_deg: f64,
    /// Pitch \[deg\].
    #[serde(default)]
    pub pitch_deg: f64,
    /// Roll \[deg\].
    #[serde(default)]
    pub roll_deg: f64,
}

impl StaticSpec {
    /// Builds the motion.
    ///
    /// # Errors
    /// A negative duration or an angle out of range.
    pub fn build(&self, field: &str) -> Result<Motion> {
        let f = |n: &str| format!("{field}.{n}");
        let d = non_negative(&f("duration_s"), self.duration_s)?;
        let p = finite3(&f("position_m"), self.position_m)?;
        let mut b = MotionBuilder::new(
            Vector3::from(p),
            finite(&f("heading_deg"), self.heading_deg)? * DEG,
            0.0,
            in_range(&f("pitch_deg"), self.pitch_deg, -80.0, 80.0)? * DEG,
            in_range(&f("roll_deg"), self.roll_deg, -180.0, 180.0)? * DEG,
        );
        b.hold(d);
        Ok(b.build())
    }
}

/// A circle of `radius_m` at `speed_mps`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CircleSpec {
    /// Radius \[m\].
    pub radius_m: f64,
    /// Cruise speed [m/s].
    pub speed_mps: f64,
    /// Turning direction.
    #[serde(default)]
    pub direction: Direction,
    /// Heading at the start \[deg\].
    #[serde(default)]
    pub start_heading_deg: f64,
    /// Total duration including rest and ramps \[s\].
    pub duration_s: f64,
    /// Start position north, east, down \[m\].
    #[serde(default)]
    pub start_position_m: [f64; 3],
    /// Rest before moving \[s\].
    #[serde(default = "default_still")]
    pub start_still_s: f64,
    /// Rest at the end \[s\].
    #[serde(default = "default_still")]
    pub end_still_s: f64,
    /// Acceleration and deceleration time \[s\].
    #[serde(default = "default_ramp")]
    pub ramp_s: f64,
}

impl CircleSpec {
    /// Builds the motion.
    ///
    /// # Errors
    /// A bad value, or a duration shorter than the rests and ramps.
    pub fn build(&self, field: &str) -> Result<Motion> {
        let f = |n: &str| format!("{field}.{n}");
        let r = positive(&f("radius_m"), self.radius_m)?;
        let v = positive(&f("speed_mps"), self.speed_mps)?;
        let d = positive(&f("duration_s"), self.duration_s)?;
        let s0 = non_negative(&f("start_still_s"), self.start_still_s)?;
        let s1 = non_negative(&f("end_still_s"), self.end_still_s)?;
        let ramp = positive(&f("ramp_s"), self.ramp_s)?;
        let cruise = d - s0 - s1 - 2.0 * ramp;
        if cruise < 0.0 {
            return Err(invalid(
                &f("duration_s"),
                d,
                &format!(
                    "at least start_still_s + end_still_s + 2 ramp_s = {} s",
                    d - cruise
                ),
            ));
        }
        let p = finite3(&f("start_position_m"), self.start_position_m)?;
        let heading = finite(&f("start_heading_deg"), self.start_heading_deg)? * DEG;
        let mut b = MotionBuilder::new(Vector3::from(p), heading, 0.0, 0.0, 0.0);
        let rate = self.direction.sign() * v / r;
        b.hold(s0);
        b.ramp(
            ramp,
            Targets {
                speed: Some(v),
                turn_rate: Some(rate),
                ..Targets::default()
            },
        );
        b.hold(cruise);
        add_stop(&mut b, s1, ramp);
        Ok(b.build())
    }
}

/// A rectangle with sides `length_m` (along the start heading) and `width_m`, flown at
/// `speed_mps` with smooth corners.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RectangleSpec {
    /// Length of the first side and the third \[m\].
    pub length_m: f64,
    /// Length of the second side and the fourth \[m\].
    pub width_m: f64,
    /// Cruise speed [m/s].
    pub speed_mps: f64,
    /// Nominal corner radius \[m\] (turn rate = speed / radius).
    pub corner_radius_m: f64,
    /// Rise and fall time of the corner turn rate \[s\] (default: a quarter of the corner's
    /// nominal duration, at most 3 s).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corner_ramp_s: Option<f64>,
    /// Turning direction.
    #[serde(default)]
    pub direction: Direction,
    /// Heading of the first side \[deg\].
    #[serde(default)]
    pub start_heading_deg: f64,
    /// Total duration including rest and ramps \[s\].
    pub duration_s: f64,
    /// Start position north, east, down \[m\] (the start of the first side's straight).
    #[serde(default)]
    pub start_position_m: [f64; 3],
    /// Rest before moving \[s\].
    #[serde(default = "default_still")]
    pub start_still_s: f64,
    /// Rest at the end (at least) \[s\].
    #[serde(default = "default_still")]
    pub end_still_s: f64,
    /// Acceleration and deceleration time \[s\].
    #[serde(default = "default_ramp")]
    pub ramp_s: f64,
}

/// Forward displacement of a 90-degree turn measured along the entry heading, from its
/// start to the tangents' intersection (the set-back), by quadrature of the turn's heading.
fn corner_setback(rate: f64, ramp: f64, hold: f64, speed: f64) -> f64 {
    let angle_at = |tau: f64| -> f64 {
        if tau <= ramp {
            rate * ramp * smoothstep::integral(tau / ramp)
        } else if tau <= ramp + hold {
            rate * (0.5 * ramp + (tau - ramp))
        } else {
            let u = (tau - ramp - hold) / ramp;
            rate * (0.5 * ramp + hold) + rate * ramp * (u - smoothstep::integral(u))
        }
    };
    let total = 2.0 * ramp + hold;
    let lateral = speed * total * integrate01(|u| angle_at(u * total).sin());
    // for a symmetric 90-degree turn the set-back along the entry equals the lateral
    // displacement (distance from the exit point back to the intersection)
    lateral
}

impl RectangleSpec {
    /// Builds the motion.
    ///
    /// # Errors
    /// A bad value, sides shorter than two corner set-backs, or a duration shorter than the
    /// rests and ramps.
    pub fn build(&self, field: &str) -> Result<Motion> {
        let f = |n: &str| format!("{field}.{n}");
        let len = positive(&f("length_m"), self.length_m)?;
        let wid = positive(&f("width_m"), self.width_m)?;
        let v = positive(&f("speed_mps"), self.speed_mps)?;
        let rc = positive(&f("corner_radius_m"), self.corner_radius_m)?;
        let d = positive(&f("duration_s"), self.duration_s)?;
        let s0 = non_negative(&f("start_still_s"), self.start_still_s)?;
        let s1 = non_negative(&f("end_still_s"), self.end_still_s)?;
        let ramp = positive(&f("ramp_s"), self.ramp_s)?;
        let p = finite3(&f("start_position_m"), self.start_position_m)?;
        let heading = finite(&f("start_heading_deg"), self.start_heading_deg)? * DEG;
        let rate = v / rc;
        let quarter = std::f64::consts::FRAC_PI_2;
        let nominal = quarter / rate;
        let cramp = match self.corner_ramp_s {
            Some(c) => positive(&f("corner_ramp_s"), c)?,
            None => (0.25 * nominal).min(3.0),
        };
        if cramp > nominal {
            return Err(invalid(
                &f("corner_ramp_s"),
                cramp,
                &format!("at most {nominal} s"),
            ));
        }
        let setback = corner_setback(rate, cramp, nominal - cramp, v);
        let sides = [len - 2.0 * setback, wid - 2.0 * setback];
        if sides[0] < v * ramp || sides[1] < 0.0 {
            return Err(invalid(
                &f("corner_radius_m"),
                rc,
                &format!(
                    "a corner set-back ({setback:.3} m) that leaves the sides room: length >= 2 set-back + speed * ramp_s, width >= 2 set-back"
                ),
            ));
        }
        let t_decel = d - s1 - ramp;
        if t_decel < s0 + ramp {
            return Err(invalid(
                &f("duration_s"),
                d,
                &format!(
                    "at least start_still_s + end_still_s + 2 ramp_s = {} s",
                    s0 + s1 + 2.0 * ramp
                ),
            ));
        }
        let mut b = MotionBuilder::new(Vector3::from(p), heading, 0.0, 0.0, 0.0);
        b.hold(s0);
        b.ramp(
            ramp,
            Targets {
                speed: Some(v),
                ..Targets::default()
            },
        );
        // the acceleration covered v * ramp / 2 of the first straight
        let mut straight = sides[0] / v - 0.5 * ramp;
        let mut side = 0;
        let angle = self.direction.sign() * quarter;
        let turn_duration = nominal + cramp;
        loop {
            let left = t_decel - b.time();
            if straight >= left {
                b.hold(left.max(0.0));
                break;
            }
            if straight + turn_duration > left {
                // no time for the next corner: come to rest just before it
                b.hold((straight - 0.5 * ramp).max(0.0));
                break;
            }
            b.hold(straight);
            add_turn(&mut b, angle, rate, Some(cramp), 0.0, &f("corner_ramp_s"))?;
            side = 1 - side;
            straight = sides[side] / v;
        }
        add_stop(&mut b, 0.0, ramp);
        b.hold((d - b.time()).max(0.0));
        Ok(b.build())
    }
}

/// A heading weave over a base trajectory: `amplitude_deg * sin(2 pi (t - start_s) /
/// period_s)` added to the base heading between `start_s` and `end_s`, with an envelope that
/// rises and falls over `ramp_s`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SnakeSpec {
    /// Weave period \[s\].
    pub period_s: f64,
    /// Heading amplitude \[deg\].
    pub amplitude_deg: f64,
    /// Start of the weave \[s\] (default 0).
    #[serde(default)]
    pub start_s: f64,
    /// End of the weave \[s\] (default: the base's natural duration).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_s: Option<f64>,
    /// Envelope rise and fall time \[s\] (default: one period).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ramp_s: Option<f64>,
    /// The base trajectory (any kind but `snake`).
    pub base: Box<TrajectorySpec>,
}

impl SnakeSpec {
    /// Builds the motion.
    ///
    /// # Errors
    /// A bad value, a nested snake, or a weave window shorter than its two ramps.
    pub fn build(&self, field: &str) -> Result<Motion> {
        let f = |n: &str| format!("{field}.{n}");
        if matches!(*self.base, TrajectorySpec::Snake(_)) {
            return Err(invalid(&f("base.kind"), "snake", "any kind but snake"));
        }
        let base = self.base.build(&f("base"))?;
        let period = positive(&f("period_s"), self.period_s)?;
        let amp = in_range(&f("amplitude_deg"), self.amplitude_deg, 0.0, 90.0)? * DEG;
        let start = non_negative(&f("start_s"), self.start_s)?;
        let end = match self.end_s {
            Some(e) => positive(&f("end_s"), e)?,
            None => base.natural_duration(),
        };
        let ramp = match self.ramp_s {
            Some(r) => positive(&f("ramp_s"), r)?,
            None => period,
        };
        if end - start < 2.0 * ramp {
            return Err(invalid(
                &f("end_s"),
                end,
                &format!("at least start_s + 2 ramp_s = {} s", start + 2.0 * ramp),
            ));
        }
        Ok(base.with_weave(start, end, ramp, amp, period))
    }
}
