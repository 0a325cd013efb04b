//! The generic motion-segment list and the segment primitives the other kinds are built from.
//!
//! ```toml
//! [trajectory]
//! kind = "segments"
//! start_position_m = [0.0, 0.0, 5.0]   # north, east, down
//! start_heading_deg = 30.0
//!
//! [[trajectory.segments]]
//! kind = "speed"          # smooth speed change
//! to_mps = 1.0
//! duration_s = 5.0
//!
//! [[trajectory.segments]]
//! kind = "straight"       # hold: either duration_s or length_m (path length)
//! length_m = 50.0
//!
//! [[trajectory.segments]]
//! kind = "turn"           # angle > 0 turns right; radius_m or rate_deg_per_s
//! angle_deg = 90.0
//! radius_m = 10.0
//!
//! [[trajectory.segments]]
//! kind = "depth"          # dive (change_m > 0) or climb at up to pitch_deg
//! change_m = 10.0
//! pitch_deg = 15.0
//! ramp_s = 4.0
//!
//! [[trajectory.segments]]
//! kind = "stop"           # decelerate over ramp_s, then rest for duration_s
//! duration_s = 5.0
//! ```
//!
//! `pitch` and `roll` segments move those angles smoothly to `to_deg`; channels a segment does
//! not name hold their values, so a turn while pitched is a helix.

use crate::motion::{MotionBuilder, Targets};
use crate::validate::invalid;
use crate::Result;
use nalgebra::Vector3;
use nav::units::DEG;
use nav::validate::{finite, finite3, in_range, non_negative, positive};
use serde::{Deserialize, Serialize};

/// Longest default turn-rate ramp of a turn \[s\].
const DEFAULT_TURN_RAMP_MAX_S: f64 = 3.0;
/// Default ramp of a turn as a fraction of its nominal duration |angle| / rate.
const DEFAULT_TURN_RAMP_FRACTION: f64 = 0.25;
/// Steepest pitch a dive or climb may use \[deg\].
const MAX_DIVE_PITCH_DEG: f64 = 60.0;

fn default_stop_ramp() -> f64 {
    2.0
}

/// A list of motion segments flown one after the other.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SegmentsSpec {
    /// Start position north, east, down from the origin \[m\].
    #[serde(default)]
    pub start_position_m: [f64; 3],
    /// Start heading \[deg\].
    #[serde(default)]
    pub start_heading_deg: f64,
    /// Start speed [m/s].
    #[serde(default)]
    pub start_speed_mps: f64,
    /// Start pitch \[deg\].
    #[serde(default)]
    pub start_pitch_deg: f64,
    /// The segments.
    pub segments: Vec<SegmentSpec>,
}

/// One motion segment (`kind` selects the variant).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum SegmentSpec {
    /// Hold every channel for `duration_s`, or for a path length `length_m` (exactly one).
    Straight {
        /// Duration \[s\].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        duration_s: Option<f64>,
        /// Path length \[m\] (needs a speed > 0).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        length_m: Option<f64>,
    },
    /// Change heading by `angle_deg` (> 0 right) at a turn rate set by `radius_m` (at the
    /// current speed) or `rate_deg_per_s` (exactly one), with a smooth rate rise and fall of
    /// `ramp_s` each and an optional bank.
    Turn {
        /// Heading change \[deg\], positive to the right.
        angle_deg: f64,
        /// Turn radius \[m\].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        radius_m: Option<f64>,
        /// Turn rate magnitude [deg/s].
        #[serde(default, skip_serializing_if = "Option::is_none")]
        rate_deg_per_s: Option<f64>,
        /// Rise and fall time of the turn rate \[s\] (default: a quarter of the nominal turn
        /// time, at most 3 s).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        ramp_s: Option<f64>,
        /// Bank angle magnitude during the turn \[deg\] (into the turn).
        #[serde(default)]
        bank_deg: f64,
    },
    /// Smooth speed change.
    Speed {
        /// Target speed [m/s].
        to_mps: f64,
        /// Duration \[s\].
        duration_s: f64,
    },
    /// Smooth pitch change (climb or dive attitude; the path angle equals the pitch).
    Pitch {
        /// Target pitch \[deg\].
        to_deg: f64,
        /// Duration \[s\].
        duration_s: f64,
    },
    /// Smooth roll change.
    Roll {
        /// Target roll \[deg\].
        to_deg: f64,
        /// Duration \[s\].
        duration_s: f64,
    },
    /// Depth change from level flight: pitch to `pitch_deg` over `ramp_s`, hold until the depth
    /// change is reached, pitch back over `ramp_s` (a smaller pitch for small changes).
    Depth {
        /// Depth change \[m\], positive deeper.
        change_m: f64,
        /// Largest pitch magnitude \[deg\].
        pitch_deg: f64,
        /// Pitch ramp time \[s\].
        ramp_s: f64,
    },
    /// Decelerate to rest (speed and turn rate to zero over `ramp_s`) and rest `duration_s`.
    Stop {
        /// Rest time \[s\].
        duration_s: f64,
        /// Deceleration time \[s\].
        #[serde(default = "default_stop_ramp")]
        ramp_s: f64,
    },
}

impl SegmentsSpec {
    /// Builds the motion; errors name `field.segments[i].name`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a bad value or a segment that cannot be flown.
    pub fn build(&self, field: &str) -> Result<crate::motion::Motion> {
        let p = finite3(&format!("{field}.start_position_m"), self.start_position_m)?;
        let heading = finite(
            &format!("{field}.start_heading_deg"),
            self.start_heading_deg,
        )?;
        let speed = non_negative(&format!("{field}.start_speed_mps"), self.start_speed_mps)?;
        let pitch = in_range(
            &format!("{field}.start_pitch_deg"),
            self.start_pitch_deg,
            -80.0,
            80.0,
        )?;
        let mut b = MotionBuilder::new(Vector3::from(p), heading * DEG, speed, pitch * DEG, 0.0);
        for (i, seg) in self.segments.iter().enumerate() {
            add_segment(&mut b, seg, &format!("{field}.segments[{i}]"))?;
        }
        Ok(b.build())
    }
}

/// Appends one segment.
pub(crate) fn add_segment(b: &mut MotionBuilder, seg: &SegmentSpec, field: &str) -> Result<()> {
    let f = |name: &str| format!("{field}.{name}");
    match seg {
        SegmentSpec::Straight {
            duration_s,
            length_m,
        } => {
            let d = match (duration_s, length_m) {
                (Some(d), None) => non_negative(&f("duration_s"), *d)?,
                (None, Some(l)) => {
                    let l = non_negative(&f("length_m"), *l)?;
                    if b.speed() <= 0.0 {
                        return Err(invalid(
                            &f("length_m"),
                            l,
                            "a length only while moving (speed > 0); use duration_s",
                        ));
                    }
                    l / b.speed()
                }
                _ => {
                    return Err(invalid(
                        field,
                        "straight",
                        "exactly one of duration_s, length_m",
                    ));
                }
            };
            b.hold(d);
        }
        SegmentSpec::Turn {
            angle_deg,
            radius_m,
            rate_deg_per_s,
            ramp_s,
            bank_deg,
        } => {
            let angle = finite(&f("angle_deg"), *angle_deg)? * DEG;
            let rate = match (radius_m, rate_deg_per_s) {
                (Some(r), None) => {
                    let r = positive(&f("radius_m"), *r)?;
                    if b.speed() <= 0.0 {
                        return Err(invalid(
                            &f("radius_m"),
                            r,
                            "a radius only while moving (speed > 0); use rate_deg_per_s",
                        ));
                    }
                    b.speed() / r
                }
                (None, Some(w)) => positive(&f("rate_deg_per_s"), *w)? * DEG,
                _ => {
                    return Err(invalid(
                        field,
                        "turn",
                        "exactly one of radius_m, rate_deg_per_s",
                    ))
                }
            };
            let ramp = match ramp_s {
                Some(r) => Some(positive(&f("ramp_s"), *r)?),
                None => None,
            };
            let bank = in_range(&f("bank_deg"), *bank_deg, 0.0, 80.0)? * DEG;
            add_turn(b, angle, rate, ramp, bank, &f("ramp_s"))?;
        }
        SegmentSpec::Speed { to_mps, duration_s } => {
            let v = non_negative(&f("to_mps"), *to_mps)?;
            let d = positive(&f("duration_s"), *duration_s)?;
            b.ramp(
                d,
                Targets {
                    speed: Some(v),
                    ..Targets::default()
                },
            );
        }
        SegmentSpec::Pitch { to_deg, duration_s } => {
            let p = in_range(&f("to_deg"), *to_deg, -80.0, 80.0)? * DEG;
            let d = positive(&f("duration_s"), *duration_s)?;
            b.ramp(
                d,
                Targets {
                    pitch: Some(p),
                    ..Targets::default()
                },
            );
        }
        SegmentSpec::Roll { to_deg, duration_s } => {
            let r = in_range(&f("to_deg"), *to_deg, -80.0, 80.0)? * DEG;
            let d = positive(&f("duration_s"), *duration_s)?;
            b.ramp(
                d,
                Targets {
                    roll: Some(r),
                    ..Targets::default()
                },
            );
        }
        SegmentSpec::Depth {
            change_m,
            pitch_deg,
            ramp_s,
        } => {
            let dz = finite(&f("change_m"), *change_m)?;
            let p = in_range(&f("pitch_deg"), *pitch_deg, 1e-3, MAX_DIVE_PITCH_DEG)? * DEG;
            let r = positive(&f("ramp_s"), *ramp_s)?;
            add_depth_change(b, dz, p, r, field)?;
        }
        SegmentSpec::Stop { duration_s, ramp_s } => {
            let d = non_negative(&f("duration_s"), *duration_s)?;
            let r = positive(&f("ramp_s"), *ramp_s)?;
            add_stop(b, d, r);
        }
    }
    Ok(())
}

/// A turn by `angle` \[rad\] at rate magnitude `rate` [rad/s]: the rate rises over `ramp`
/// (default: a quarter of |angle| / rate, at most 3 s), holds, and falls over `ramp`; the
/// heading change is exactly `angle`. Errors name `ramp_field` when the ramps do not fit.
pub(crate) fn add_turn(
    b: &mut MotionBuilder,
    angle: f64,
    rate: f64,
    ramp: Option<f64>,
    bank: f64,
    ramp_field: &str,
) -> Result<()> {
    if angle == 0.0 {
        return Ok(());
    }
    let nominal = angle.abs() / rate;
    let ramp = ramp.unwrap_or((DEFAULT_TURN_RAMP_FRACTION * nominal).min(DEFAULT_TURN_RAMP_MAX_S));
    let hold = nominal - ramp;
    if hold < 0.0 {
        return Err(invalid(
            ramp_field,
            ramp,
            &format!("a ramp <= |angle| / rate = {nominal} s"),
        ));
    }
    let sign = angle.signum();
    let roll0 = b.roll();
    b.ramp(
        ramp,
        Targets {
            turn_rate: Some(sign * rate),
            roll: Some(roll0 + sign * bank),
            ..Targets::default()
        },
    );
    b.hold(hold);
    b.ramp(
        ramp,
        Targets {
            turn_rate: Some(0.0),
            roll: Some(roll0),
            ..Targets::default()
        },
    );
    Ok(())
}

/// Decelerates to rest (speed and turn rate together, so the path curvature stays constant)
/// over `ramp` \[s\] when moving, then rests for `duration` \[s\].
pub(crate) fn add_stop(b: &mut MotionBuilder, duration: f64, ramp: f64) {
    if b.speed() != 0.0 || b.turn_rate() != 0.0 {
        b.ramp(
            ramp,
            Targets {
                speed: Some(0.0),
                turn_rate: Some(0.0),
                ..Targets::default()
            },
        );
    }
    b.hold(duration);
}

/// Integral over [0, 1] of a smooth function by 5-point Gauss-Legendre on 32 panels (exact to
/// round-off for the smoothstep-shaped integrands used here).
pub(crate) fn integrate01(f: impl Fn(f64) -> f64) -> f64 {
    const X: [f64; 5] = [
        -0.906_179_845_938_664,
        -0.538_469_310_105_683,
        0.0,
        0.538_469_310_105_683,
        0.906_179_845_938_664,
    ];
    const W: [f64; 5] = [
        0.236_926_885_056_189,
        0.478_628_670_499_366,
        0.568_888_888_888_889,
        0.478_628_670_499_366,
        0.236_926_885_056_189,
    ];
    let panels = 32;
    let h = 1.0 / panels as f64;
    let mut sum = 0.0;
    for p in 0..panels {
        let mid = (p as f64 + 0.5) * h;
        for (x, w) in X.iter().zip(W) {
            sum += w * f(mid + 0.5 * h * x);
        }
    }
    sum * 0.5 * h
}

/// A depth change of `dz` \[m\] (> 0 deeper) from level flight at the current speed, at pitch
/// magnitude up to `pitch` \[rad\] with ramps of `ramp` \[s\]. Returns the horizontal distance it
/// covers \[m\].
pub(crate) fn add_depth_change(
    b: &mut MotionBuilder,
    dz: f64,
    pitch: f64,
    ramp: f64,
    field: &str,
) -> Result<f64> {
    if dz == 0.0 {
        return Ok(0.0);
    }
    let s = b.speed();
    if s <= 0.0 || b.turn_rate() != 0.0 || b.pitch() != 0.0 {
        return Err(invalid(
            field,
            "depth",
            "a depth change from level, straight flight at speed > 0",
        ));
    }
    let smooth = crate::motion::smoothstep::value;
    // vertical and horizontal distance of one ramp between 0 and pitch p
    let ramp_dz = |p: f64| s * ramp * integrate01(|u| (p * smooth(u)).sin());
    let ramp_dx = |p: f64| s * ramp * integrate01(|u| (p * smooth(u)).cos());
    let target = dz.abs();
    let (p, hold) = if 2.0 * ramp_dz(pitch) <= target {
        (pitch, (target - 2.0 * ramp_dz(pitch)) / (s * pitch.sin()))
    } else {
        // small change: no hold, bisect the pitch so the two ramps cover it
        let (mut lo, mut hi) = (0.0, pitch);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if 2.0 * ramp_dz(mid) < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        (0.5 * (lo + hi), 0.0)
    };
    let signed = if dz > 0.0 { -p } else { p };
    b.ramp(
        ramp,
        Targets {
            pitch: Some(signed),
            ..Targets::default()
        },
    );
    b.hold(hold);
    b.ramp(
        ramp,
        Targets {
            pitch: Some(0.0),
            ..Targets::default()
        },
    );
    Ok(2.0 * ramp_dx(p) + s * p.cos() * hold)
}
