//! Smooth vehicle motion as four channels over time: speed s(t), heading psi(t), pitch theta(t)
//! and roll phi(t), with analytic first and second derivatives.
//!
//! A [`Motion`] is a sequence of contiguous phases. In every phase each channel either holds or
//! moves from its value at the phase start to a target along the septic smoothstep
//! ([`smoothstep`]); heading is the integral of a turn-rate channel shaped the same way, so a
//! turn's rate rises and falls smoothly. An optional weave ([`Weave`]) adds a periodic heading
//! oscillation with a smooth envelope (snake-like motion). Past the last phase every channel
//! holds its final value (a final turn rate keeps turning).
//!
//! The vehicle flies along its path through the medium: velocity through it
//! `s [cos th cos psi, cos th sin psi, -sin th]` (no side slip, no angle of attack), attitude
//! C_b^n = ZYX(phi, theta, psi). An optional [`Environment`] (drawn per run, see
//! [`crate::environment`]) multiplies the speed channel by its speed variation and adds its
//! water current c^n(t): `v^n = s k (1 + e) u + c^n`. The current changes the velocity over
//! ground, not the attitude, so a vehicle holding its heading across a current crabs.
//! [`BodyMotion`] holds the resulting velocity, acceleration, attitude, body rate relative to
//! NED and its derivative, all analytic.

mod builder;
pub mod smoothstep;

pub use builder::{MotionBuilder, Targets};

use crate::environment::Environment;
use nalgebra::{Matrix3, Vector3};

/// One phase: every channel moves from `.0` to `.1` along the smoothstep over `duration`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Phase {
    /// Start time \[s\].
    pub t0: f64,
    /// Duration \[s\] (> 0).
    pub duration: f64,
    /// Speed at start and end [m/s].
    pub speed: (f64, f64),
    /// Turn rate (heading rate of the base path) at start and end [rad/s].
    pub turn_rate: (f64, f64),
    /// Pitch at start and end \[rad\].
    pub pitch: (f64, f64),
    /// Roll at start and end \[rad\].
    pub roll: (f64, f64),
    /// Base heading at the phase start \[rad\].
    pub heading0: f64,
}

impl Phase {
    /// End time \[s\].
    pub fn t1(&self) -> f64 {
        self.t0 + self.duration
    }
}

/// A periodic heading oscillation `E(t) A sin(2 pi (t - t_start) / period)` whose envelope E
/// rises from 0 to 1 over `ramp` after `t_start` and falls back to 0 over `ramp` before
/// `t_end`, both along the smoothstep.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Weave {
    /// Start of the oscillation \[s\].
    pub t_start: f64,
    /// End of the oscillation \[s\].
    pub t_end: f64,
    /// Envelope rise and fall time \[s\] (at most half of `t_end - t_start`).
    pub ramp: f64,
    /// Heading amplitude A \[rad\].
    pub amplitude: f64,
    /// Period \[s\].
    pub period: f64,
}

impl Weave {
    /// Heading offset and its first two time derivatives at `t`.
    fn eval(&self, t: f64) -> (f64, f64, f64) {
        if t <= self.t_start || t >= self.t_end {
            return (0.0, 0.0, 0.0);
        }
        let (e, e1, e2) = if t < self.t_start + self.ramp {
            let u = (t - self.t_start) / self.ramp;
            (
                smoothstep::value(u),
                smoothstep::first(u) / self.ramp,
                smoothstep::second(u) / (self.ramp * self.ramp),
            )
        } else if t > self.t_end - self.ramp {
            let u = (self.t_end - t) / self.ramp;
            (
                smoothstep::value(u),
                -smoothstep::first(u) / self.ramp,
                smoothstep::second(u) / (self.ramp * self.ramp),
            )
        } else {
            (1.0, 0.0, 0.0)
        };
        let w = 2.0 * std::f64::consts::PI / self.period;
        let (s, c) = (w * (t - self.t_start)).sin_cos();
        let a = self.amplitude;
        (
            a * e * s,
            a * (e1 * s + e * w * c),
            a * (e2 * s + 2.0 * e1 * w * c - e * w * w * s),
        )
    }
}

/// The four channels and their derivatives at one instant.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MotionState {
    /// Time \[s\].
    pub t: f64,
    /// Speed s [m/s] and ds/dt [m/s^2].
    pub speed: f64,
    /// ds/dt [m/s^2].
    pub speed_dot: f64,
    /// d2s/dt2 [m/s^3].
    pub speed_ddot: f64,
    /// Heading psi \[rad\] (continuous, not wrapped).
    pub heading: f64,
    /// dpsi/dt [rad/s].
    pub heading_dot: f64,
    /// d2psi/dt2 [rad/s^2].
    pub heading_ddot: f64,
    /// Pitch theta \[rad\].
    pub pitch: f64,
    /// dtheta/dt [rad/s].
    pub pitch_dot: f64,
    /// d2theta/dt2 [rad/s^2].
    pub pitch_ddot: f64,
    /// Roll phi \[rad\].
    pub roll: f64,
    /// dphi/dt [rad/s].
    pub roll_dot: f64,
    /// d2phi/dt2 [rad/s^2].
    pub roll_ddot: f64,
}

/// Translational and rotational motion of the body reference point at one instant, without
/// position (raw nalgebra types; frames in the names: `_n` NED, `_b` body).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyMotion {
    /// Time \[s\].
    pub t: f64,
    /// Velocity v^n [m/s].
    pub v_n: Vector3<f64>,
    /// dv^n/dt [m/s^2].
    pub a_n: Vector3<f64>,
    /// d2v^n/dt2 (jerk) [m/s^3].
    pub j_n: Vector3<f64>,
    /// Attitude C_b^n.
    pub c_b_n: Matrix3<f64>,
    /// Body rate relative to NED, omega_nb^b [rad/s].
    pub omega_nb_b: Vector3<f64>,
    /// d omega_nb^b / dt [rad/s^2].
    pub omega_dot_nb_b: Vector3<f64>,
}

#[inline]
fn sin_cos(x: f64) -> (f64, f64) {
    // exact shortcut for the common level, unrolled case
    if x == 0.0 {
        (0.0, 1.0)
    } else {
        x.sin_cos()
    }
}

impl MotionState {
    /// The unit direction of travel u = (cos pitch cos heading, cos pitch sin heading,
    /// -sin pitch) and the sines and cosines it is made of.
    #[inline]
    fn direction(&self) -> (Vector3<f64>, (f64, f64), (f64, f64)) {
        let (sp, cp) = sin_cos(self.heading);
        let (st, ct) = sin_cos(self.pitch);
        (Vector3::new(ct * cp, ct * sp, -st), (sp, cp), (st, ct))
    }

    /// Velocity, acceleration, attitude and body rates of this state.
    pub fn body_motion(&self) -> BodyMotion {
        let (u, (sp, cp), (st, ct)) = self.direction();
        let (sr, cr) = sin_cos(self.roll);
        let s = self.speed;
        let u_theta = Vector3::new(-st * cp, -st * sp, -ct);
        let u_psi = Vector3::new(-ct * sp, ct * cp, 0.0);
        let (p1, y1) = (self.pitch_dot, self.heading_dot);
        let v_n = u * s;
        // u' and u'' along the path (u_thth = -u, u_thpsi, u_psipsi the second partials)
        let u_dot = u_theta * p1 + u_psi * y1;
        let u_theta_psi = Vector3::new(st * sp, -st * cp, 0.0);
        let u_psi_psi = Vector3::new(-ct * cp, -ct * sp, 0.0);
        let u_ddot = u_theta * self.pitch_ddot + u_psi * self.heading_ddot - u * (p1 * p1)
            + u_theta_psi * (2.0 * p1 * y1)
            + u_psi_psi * (y1 * y1);
        let a_n = u * self.speed_dot + u_dot * s;
        let j_n = u * self.speed_ddot + u_dot * (2.0 * self.speed_dot) + u_ddot * s;
        let c_b_n = Matrix3::new(
            ct * cp,
            sr * st * cp - cr * sp,
            cr * st * cp + sr * sp,
            ct * sp,
            sr * st * sp + cr * cp,
            cr * st * sp - sr * cp,
            -st,
            sr * ct,
            cr * ct,
        );
        let r1 = self.roll_dot;
        let (r2, p2, y2) = (self.roll_ddot, self.pitch_ddot, self.heading_ddot);
        let omega_nb_b = Vector3::new(
            r1 - y1 * st,
            p1 * cr + y1 * sr * ct,
            -p1 * sr + y1 * cr * ct,
        );
        let omega_dot_nb_b = Vector3::new(
            r2 - y2 * st - y1 * ct * p1,
            p2 * cr - p1 * sr * r1 + y2 * sr * ct + y1 * cr * r1 * ct - y1 * sr * st * p1,
            -p2 * sr - p1 * cr * r1 + y2 * cr * ct - y1 * sr * r1 * ct - y1 * cr * st * p1,
        );
        BodyMotion {
            t: self.t,
            v_n,
            a_n,
            j_n,
            c_b_n,
            omega_nb_b,
            omega_dot_nb_b,
        }
    }
}

/// A smooth motion: phases, an optional weave, the start position and the natural end time.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    phases: Vec<Phase>,
    weaves: Vec<Weave>,
    start_position_n: Vector3<f64>,
    breakpoints: Vec<f64>,
    environment: Environment,
}

impl Motion {
    /// The phases (contiguous from t = 0).
    pub fn phases(&self) -> &[Phase] {
        &self.phases
    }
    /// The weaves.
    pub fn weaves(&self) -> &[Weave] {
        &self.weaves
    }
    /// Start position, north/east/down from the local origin \[m\].
    pub fn start_position_n(&self) -> Vector3<f64> {
        self.start_position_n
    }
    /// End of the last phase \[s\]; past it every channel holds.
    pub fn natural_duration(&self) -> f64 {
        self.phases.last().map_or(0.0, Phase::t1)
    }
    /// Sorted times where some channel changes its piece (the derivatives of order four and
    /// above may jump there); quadrature intervals are split at these times.
    pub fn breakpoints(&self) -> &[f64] {
        &self.breakpoints
    }

    /// The environment this motion is flown in (still water by default).
    pub fn environment(&self) -> &Environment {
        &self.environment
    }

    /// This motion flown in `environment` (replacing any earlier one). The environment's
    /// processes are smooth everywhere, so the breakpoints do not change.
    pub fn with_environment(mut self, environment: Environment) -> Self {
        self.environment = environment;
        self
    }

    /// This motion with a heading weave added (see [`Weave`]).
    pub fn with_weave(
        mut self,
        t_start: f64,
        t_end: f64,
        ramp: f64,
        amplitude: f64,
        period: f64,
    ) -> Self {
        self.weaves.push(Weave {
            t_start,
            t_end,
            ramp,
            amplitude,
            period,
        });
        self.breakpoints = breakpoints(&self.phases, &self.weaves);
        self
    }

    /// The channel values at `t`; `hint` is the phase index to start the search from (keep it
    /// between calls for sequential evaluation, start with 0).
    pub fn state(&self, t: f64, hint: &mut usize) -> MotionState {
        let n = self.phases.len();
        let mut i = (*hint).min(n.saturating_sub(1));
        while i + 1 < n && t >= self.phases[i + 1].t0 {
            i += 1;
        }
        while i > 0 && t < self.phases[i].t0 {
            i -= 1;
        }
        *hint = i;
        let p = &self.phases[i];
        let tau = t - p.t0;
        let mut st = if tau >= p.duration {
            // past the end of the last phase: hold the final values
            let heading = p.heading0
                + p.turn_rate.0 * p.duration
                + (p.turn_rate.1 - p.turn_rate.0) * 0.5 * p.duration
                + p.turn_rate.1 * (tau - p.duration);
            MotionState {
                t,
                speed: p.speed.1,
                heading,
                heading_dot: p.turn_rate.1,
                pitch: p.pitch.1,
                roll: p.roll.1,
                ..MotionState::default()
            }
        } else if p.speed.0 == p.speed.1
            && p.turn_rate.0 == p.turn_rate.1
            && p.pitch.0 == p.pitch.1
            && p.roll.0 == p.roll.1
        {
            // a hold (the common case): constant channels, heading at a constant rate
            MotionState {
                t,
                speed: p.speed.0,
                heading: p.heading0 + p.turn_rate.0 * tau,
                heading_dot: p.turn_rate.0,
                pitch: p.pitch.0,
                roll: p.roll.0,
                ..MotionState::default()
            }
        } else {
            let inv = 1.0 / p.duration;
            let u = tau * inv;
            let (s0, s1, s2) = (
                smoothstep::value(u),
                smoothstep::first(u) * inv,
                smoothstep::second(u) * inv * inv,
            );
            let ch = |(a, b): (f64, f64)| {
                let d = b - a;
                (a + d * s0, d * s1, d * s2)
            };
            let (speed, speed_dot, speed_ddot) = ch(p.speed);
            let (rate, rate_dot, _) = ch(p.turn_rate);
            let (pitch, pitch_dot, pitch_ddot) = ch(p.pitch);
            let (roll, roll_dot, roll_ddot) = ch(p.roll);
            let (ra, rb) = p.turn_rate;
            let heading = p.heading0 + ra * tau + (rb - ra) * p.duration * smoothstep::integral(u);
            MotionState {
                t,
                speed,
                speed_dot,
                speed_ddot,
                heading,
                heading_dot: rate,
                heading_ddot: rate_dot,
                pitch,
                pitch_dot,
                pitch_ddot,
                roll,
                roll_dot,
                roll_ddot,
            }
        };
        for w in &self.weaves {
            let (h, h1, h2) = w.eval(t);
            st.heading += h;
            st.heading_dot += h1;
            st.heading_ddot += h2;
        }
        if let Some(sv) = &self.environment.speed {
            // (s m)' = s' m + s m', (s m)'' = s'' m + 2 s' m' + s m''
            let [m0, m1, m2] = sv.eval(t);
            let (s0, s1, s2) = (st.speed, st.speed_dot, st.speed_ddot);
            st.speed = s0 * m0;
            st.speed_dot = s1 * m0 + s0 * m1;
            st.speed_ddot = s2 * m0 + 2.0 * s1 * m1 + s0 * m2;
        }
        st
    }

    /// The body motion at `t` (see [`Self::state`] for `hint`), the current included.
    pub fn body_motion(&self, t: f64, hint: &mut usize) -> BodyMotion {
        let mut bm = self.state(t, hint).body_motion();
        if let Some(c) = &self.environment.current {
            let [c0, c1, c2] = c.eval(t);
            bm.v_n += c0;
            bm.a_n += c1;
            bm.j_n += c2;
        }
        bm
    }
}

/// Sorted, deduplicated piece boundaries of phases and weaves (> 0).
fn breakpoints(phases: &[Phase], weaves: &[Weave]) -> Vec<f64> {
    let mut b: Vec<f64> = phases.iter().map(Phase::t1).collect();
    for w in weaves {
        b.extend([w.t_start, w.t_start + w.ramp, w.t_end - w.ramp, w.t_end]);
    }
    b.retain(|t| *t > 0.0);
    b.sort_by(f64::total_cmp);
    b.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample_motion() -> Motion {
        let mut b = MotionBuilder::new(Vector3::zeros(), 0.3, 0.0, 0.0, 0.0);
        b.hold(1.0);
        b.ramp(
            2.0,
            Targets {
                speed: Some(1.0),
                turn_rate: Some(0.2),
                pitch: Some(-0.1),
                roll: Some(0.05),
            },
        );
        b.ramp(
            3.0,
            Targets {
                speed: Some(0.7),
                turn_rate: Some(-0.3),
                pitch: Some(0.2),
                roll: Some(-0.1),
            },
        );
        b.weave(1.5, 5.5, 1.0, 0.4, 1.3);
        b.build()
    }

    /// Central differences with h = 1e-5 s on channels whose third derivatives are O(10):
    /// truncation ~1e-9, round-off ~1e-16 / 1e-5 = 1e-11.
    const FD_STEP: f64 = 1e-5;
    const FD_TOL: f64 = 1e-7;

    #[test]
    fn body_motion_derivatives_match_finite_differences() {
        let m = sample_motion();
        let mut hint = 0;
        for i in 1..60 {
            let t = i as f64 * 0.1 + 0.013;
            let c = m.body_motion(t, &mut hint);
            let p = m.body_motion(t + FD_STEP, &mut hint);
            let q = m.body_motion(t - FD_STEP, &mut hint);
            let a_fd = (p.v_n - q.v_n) / (2.0 * FD_STEP);
            assert!((a_fd - c.a_n).norm() < FD_TOL, "a_n at {t}");
            let j_fd = (p.a_n - q.a_n) / (2.0 * FD_STEP);
            assert!((j_fd - c.j_n).norm() < FD_TOL, "j_n at {t}");
            let al_fd = (p.omega_nb_b - q.omega_nb_b) / (2.0 * FD_STEP);
            assert!((al_fd - c.omega_dot_nb_b).norm() < FD_TOL, "alpha at {t}");
            // C' = C [omega x]
            let cdot = (p.c_b_n - q.c_b_n) / (2.0 * FD_STEP);
            let expected = c.c_b_n * c.omega_nb_b.cross_matrix();
            assert!((cdot - expected).norm() < FD_TOL, "C' at {t}");
            assert!((c.c_b_n * c.c_b_n.transpose() - Matrix3::identity()).norm() < 1e-14);
        }
    }

    #[test]
    fn attitude_matches_nav_euler_convention() {
        let st = MotionState {
            heading: 1.1,
            pitch: -0.2,
            roll: 0.3,
            ..MotionState::default()
        };
        let c = st.body_motion().c_b_n;
        let nav = nav::Euler::new(0.3, -0.2, 1.1).to_rotation().matrix();
        assert!((c - nav).norm() < 1e-14);
    }

    #[test]
    fn channels_hold_after_the_last_phase() {
        let m = sample_motion();
        let mut hint = 0;
        let end = m.natural_duration();
        let a = m.state(end + 10.0, &mut hint);
        assert_eq!(a.speed, 0.7);
        assert_eq!(a.heading_dot, -0.3);
        assert_eq!(a.pitch, 0.2);
        let b = m.state(end, &mut hint);
        assert!((a.heading - (b.heading - 3.0)).abs() < 1e-12);
    }

    #[test]
    fn channels_are_continuous_across_phase_boundaries() {
        let m = sample_motion();
        let mut hint = 0;
        for &t in m.breakpoints() {
            let lo = m.state(t - 1e-9, &mut hint);
            let hi = m.state(t + 1e-9, &mut hint);
            assert!((lo.heading - hi.heading).abs() < 1e-8);
            assert!((lo.heading_dot - hi.heading_dot).abs() < 1e-7);
            assert!((lo.speed_dot - hi.speed_dot).abs() < 1e-7);
            assert!((lo.pitch_ddot - hi.pitch_ddot).abs() < 1e-6);
        }
    }
}
