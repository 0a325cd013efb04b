//! Building a [`Motion`] phase by phase.

use super::{Motion, Phase, Weave};
use crate::environment::Environment;
use nalgebra::Vector3;

/// Targets of a smooth transition; `None` keeps a channel at its current value.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Targets {
    /// Speed [m/s].
    pub speed: Option<f64>,
    /// Turn rate [rad/s] (positive turns right, i.e. clockwise seen from above).
    pub turn_rate: Option<f64>,
    /// Pitch \[rad\] (positive nose up, i.e. climbing).
    pub pitch: Option<f64>,
    /// Roll \[rad\] (positive right wing down).
    pub roll: Option<f64>,
}

/// Appends phases to a motion. Callers validate their inputs (durations > 0, finite values);
/// zero-length holds are skipped.
#[derive(Clone, Debug)]
pub struct MotionBuilder {
    phases: Vec<Phase>,
    weaves: Vec<Weave>,
    start: Vector3<f64>,
    t: f64,
    speed: f64,
    turn_rate: f64,
    pitch: f64,
    roll: f64,
    heading: f64,
}

impl MotionBuilder {
    /// Starts at `start` (NED metres from the origin) with the given heading \[rad\], speed
    /// [m/s], pitch and roll \[rad\] and no turn rate.
    pub fn new(start: Vector3<f64>, heading: f64, speed: f64, pitch: f64, roll: f64) -> Self {
        Self {
            phases: Vec::new(),
            weaves: Vec::new(),
            start,
            t: 0.0,
            speed,
            turn_rate: 0.0,
            pitch,
            roll,
            heading,
        }
    }
    /// Current time (end of the last phase) \[s\].
    pub fn time(&self) -> f64 {
        self.t
    }
    /// Current speed [m/s].
    pub fn speed(&self) -> f64 {
        self.speed
    }
    /// Current turn rate [rad/s].
    pub fn turn_rate(&self) -> f64 {
        self.turn_rate
    }
    /// Current pitch \[rad\].
    pub fn pitch(&self) -> f64 {
        self.pitch
    }
    /// Current roll \[rad\].
    pub fn roll(&self) -> f64 {
        self.roll
    }
    /// Current base heading \[rad\].
    pub fn heading(&self) -> f64 {
        self.heading
    }

    /// Holds every channel for `duration` \[s\] (a constant turn rate keeps turning).
    pub fn hold(&mut self, duration: f64) {
        self.ramp(duration, Targets::default());
    }

    /// Moves the channels named in `targets` to their targets along the smoothstep over
    /// `duration` \[s\]; the others hold. A non-positive duration adds nothing.
    pub fn ramp(&mut self, duration: f64, targets: Targets) {
        if duration <= 0.0 || !duration.is_finite() {
            return;
        }
        let speed = targets.speed.unwrap_or(self.speed);
        let turn_rate = targets.turn_rate.unwrap_or(self.turn_rate);
        let pitch = targets.pitch.unwrap_or(self.pitch);
        let roll = targets.roll.unwrap_or(self.roll);
        self.phases.push(Phase {
            t0: self.t,
            duration,
            speed: (self.speed, speed),
            turn_rate: (self.turn_rate, turn_rate),
            pitch: (self.pitch, pitch),
            roll: (self.roll, roll),
            heading0: self.heading,
        });
        self.heading += (self.turn_rate + turn_rate) * 0.5 * duration;
        self.t += duration;
        self.speed = speed;
        self.turn_rate = turn_rate;
        self.pitch = pitch;
        self.roll = roll;
    }

    /// Adds a heading weave (see [`Weave`]) from `t_start` to `t_end` \[s\] with envelope ramp
    /// `ramp` \[s\], amplitude \[rad\] and period \[s\].
    pub fn weave(&mut self, t_start: f64, t_end: f64, ramp: f64, amplitude: f64, period: f64) {
        self.weaves.push(Weave {
            t_start,
            t_end,
            ramp,
            amplitude,
            period,
        });
    }

    /// The finished motion. Without any phase it is a single hold of zero length (the start
    /// state held forever).
    pub fn build(self) -> Motion {
        let mut phases = self.phases;
        if phases.is_empty() {
            // a tiny hold keeps the evaluation uniform; holding forever is the defined
            // behaviour past the last phase
            phases.push(Phase {
                t0: 0.0,
                duration: f64::MIN_POSITIVE,
                speed: (self.speed, self.speed),
                turn_rate: (0.0, 0.0),
                pitch: (self.pitch, self.pitch),
                roll: (self.roll, self.roll),
                heading0: self.heading,
            });
        }
        let breakpoints = super::breakpoints(&phases, &self.weaves);
        Motion {
            phases,
            weaves: self.weaves,
            start_position_n: self.start,
            breakpoints,
            environment: Environment::default(),
        }
    }
}
