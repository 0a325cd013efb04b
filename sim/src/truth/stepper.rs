//! Sequential integration of the truth: position by two-point Hermite quadrature of the
//! analytic velocity, and the integrals of the reference-point specific force and angular rate
//! over each interval by Gauss-Lobatto quadrature.
//!
//! Position: the quintic Hermite rule on an interval of length h,
//! `h/2 (f_a + f_b) + h^2/10 (f'_a - f'_b) + h^3/120 (f''_a + f''_b)`, is exact for
//! polynomials of degree 5, with error h^7 f^(6) / 100 800. It needs the integrand and its
//! first two derivatives at the interval ends only, where the truth is evaluated anyway
//! (flat model: velocity, acceleration and jerk; full model: the geodetic rates and their
//! derivatives, see the `geodetic` module), so the position costs no motion evaluation
//! inside the interval. On the built-in with the fastest motion (snake: 0.8 m/s, 35 deg
//! weave of period 3.5 s, |v^(6)| up to 240 m/s^7; h = 1/120 s) the error is below 1e-17 m
//! per step. The full model's rates at
//! the end use a third-order Taylor prediction of the end position (error about
//! snap * h^4 / 24 < 1e-11 m, which changes R_M + h by parts in 1e18).
//!
//! Sensor integrals: the 4-point Gauss-Lobatto-Legendre rule (nodes 0, (5 -+ sqrt 5)/10, 1;
//! weights 1/12, 5/12, 5/12, 1/12) is exact for polynomials of degree 5 and shares its end
//! nodes with the neighbouring intervals and with the rate samples, so an interval costs two
//! interior sensor evaluations; error as for the position rule (h^7 f^(6) / 1 512 000).
//! Earth terms at interior nodes are interpolated linearly between the two ends, exact to
//! ~(h^2 / 8) * d2/dt2 of the terms, below 1e-15 of their value.
//!
//! Intervals are split at the motion's breakpoints, where derivatives of order four and above
//! may jump, so every quadrature sees a smooth integrand.

use super::geodetic::{rate_jet, Geo};
use crate::earth_model::{EarthModel, EarthTerms};
use crate::ideal_imu::{sensor_node, Env, SensorNode};
use crate::motion::{BodyMotion, Motion};
use nalgebra::Vector3;

const SQRT5: f64 = 2.236_067_977_499_79;
/// Interior nodes of the 4-point Lobatto rule on [0, 1].
const NODES: [f64; 2] = [(5.0 - SQRT5) / 10.0, (5.0 + SQRT5) / 10.0];
/// End and interior weights of the 4-point Lobatto rule on [0, 1].
const W_END: f64 = 1.0 / 12.0;
const W_MID: f64 = 5.0 / 12.0;
/// Breakpoints closer than this to an interval end are not split off \[s\].
const SPLIT_EPS: f64 = 1e-9;

/// Position state: NED metres (flat model) or the geodetic position (full).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Pos {
    Flat(Vector3<f64>),
    Full(Geo),
}

/// The quintic Hermite rule: the integral over an interval of length `h` of a function with
/// value, first and second derivative `fa` at its start and `fb` at its end.
#[inline]
fn hermite(h: f64, fa: &[Vector3<f64>; 3], fb: &[Vector3<f64>; 3]) -> Vector3<f64> {
    ((fa[0] + fb[0]) * 0.5 + ((fa[1] - fb[1]) * 0.1 + (fa[2] + fb[2]) * (h * (1.0 / 120.0))) * h)
        * h
}

/// The truth at one instant with everything the sensors need.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub bm: BodyMotion,
    pub pos: Pos,
    pub sensor: SensorNode,
}

/// Which sensor quantities a stepper evaluates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Sensors {
    /// None: kinematics only.
    Off,
    /// At the interval ends only: the rate samples.
    Samples,
    /// At every quadrature node: the rate samples and their integrals over each interval.
    SamplesAndIntegrals,
}

pub(crate) struct Stepper<'a> {
    motion: &'a Motion,
    gravity: f64,
    hint: usize,
    next_bp: usize,
    /// The current node and the one the next step writes (swapped by each step, so that a
    /// step writes its node in place instead of copying it).
    nodes: [Node; 2],
    cur: usize,
    sensors: Sensors,
    lever: bool,
}

impl<'a> Stepper<'a> {
    /// Starts at time `t` at position `pos` (whose variant must match `model`). `sensors`
    /// says which sensor nodes are evaluated, `lever` switches on the lever-arm matrices.
    pub fn new(
        motion: &'a Motion,
        model: EarthModel,
        t: f64,
        pos: Pos,
        sensors: Sensors,
        lever: bool,
    ) -> Self {
        let gravity = match model {
            EarthModel::Flat { gravity } => gravity,
            EarthModel::Full => 0.0,
        };
        let mut hint = 0;
        let bm = motion.body_motion(t, &mut hint);
        let mut node = Node {
            bm,
            pos,
            sensor: SensorNode::zeros(),
        };
        if sensors != Sensors::Off {
            node.sensor = sensor_node(&bm, env(&terms_of(&pos), gravity), lever);
        }
        let next_bp = motion
            .breakpoints()
            .partition_point(|b| *b <= t + SPLIT_EPS);
        Self {
            motion,
            gravity,
            hint,
            next_bp,
            nodes: [node; 2],
            cur: 0,
            sensors,
            lever,
        }
    }

    /// The truth at the current time.
    pub fn current(&self) -> &Node {
        &self.nodes[self.cur]
    }

    /// Advances to `t1` (> current time), adding the integral of the sensor node over the
    /// interval to `acc` (with [`Sensors::SamplesAndIntegrals`]).
    pub fn advance(&mut self, t1: f64, acc: &mut SensorNode) {
        let bps = self.motion.breakpoints();
        while self.next_bp < bps.len() && bps[self.next_bp] < t1 - SPLIT_EPS {
            let b = bps[self.next_bp];
            if b > self.current().bm.t + SPLIT_EPS {
                self.step(b, acc);
            }
            self.next_bp += 1;
        }
        self.step(t1, acc);
        while self.next_bp < bps.len() && bps[self.next_bp] <= t1 + SPLIT_EPS {
            self.next_bp += 1;
        }
    }

    fn step(&mut self, b: f64, acc: &mut SensorNode) {
        let [n0, n1] = &mut self.nodes;
        let (cur, next) = if self.cur == 0 { (n0, n1) } else { (n1, n0) };
        let h = b - cur.bm.t;
        next.bm = self.motion.body_motion(b, &mut self.hint);
        let (bma, bmb) = (&cur.bm, &next.bm);
        next.pos = match &cur.pos {
            Pos::Flat(p) => {
                let fa = [bma.v_n, bma.a_n, bma.j_n];
                Pos::Flat(p + hermite(h, &fa, &[bmb.v_n, bmb.a_n, bmb.j_n]))
            }
            Pos::Full(g) => {
                let ra = rate_jet(&g.point, bma);
                let guess = (ra[0] + (ra[1] * 0.5 + ra[2] * (h * (1.0 / 6.0))) * h) * h;
                let rb = rate_jet(&g.point.moved(guess.x, guess.z), bmb);
                Pos::Full(g.moved(&hermite(h, &ra, &rb)))
            }
        };
        if self.sensors != Sensors::Off {
            // the end's Earth terms serve its sample and the interval's integral
            let terms = terms_of(&next.pos);
            let env_b = env(&terms, self.gravity);
            next.sensor = sensor_node(bmb, env_b, self.lever);
            if self.sensors == Sensors::SamplesAndIntegrals {
                let (motion, hint) = (self.motion, &mut self.hint);
                integrate_sensors(motion, hint, cur, next, env_b, self.lever, acc);
            }
        }
        self.cur = 1 - self.cur;
    }
}

/// The Earth terms at a full-model position (`None` on the flat model).
#[inline]
fn terms_of(pos: &Pos) -> Option<EarthTerms> {
    match pos {
        Pos::Full(g) => Some(EarthTerms::of(&g.point)),
        Pos::Flat(_) => None,
    }
}

/// The sensor environment of Earth terms from [`terms_of`].
#[inline]
fn env(terms: &Option<EarthTerms>, gravity: f64) -> Env<'_> {
    match terms {
        Some(e) => Env::Full(e),
        None => Env::Flat(gravity),
    }
}

/// Adds the Lobatto integral of the sensor node over the interval from node `a` to node `b`
/// (whose environment is `env_b`) to `acc`.
fn integrate_sensors(
    motion: &Motion,
    hint: &mut usize,
    a: &Node,
    b: &Node,
    env_b: Env<'_>,
    lever: bool,
    acc: &mut SensorNode,
) {
    let (ta, h) = (a.bm.t, b.bm.t - a.bm.t);
    let bm1 = motion.body_motion(ta + NODES[0] * h, hint);
    let bm2 = motion.body_motion(ta + NODES[1] * h, hint);
    let (s1, s2) = match (terms_of(&a.pos), env_b) {
        (Some(ea), Env::Full(eb)) => {
            let e1 = EarthTerms::lerp(&ea, eb, NODES[0]);
            let e2 = EarthTerms::lerp(&ea, eb, NODES[1]);
            (
                sensor_node(&bm1, Env::Full(&e1), lever),
                sensor_node(&bm2, Env::Full(&e2), lever),
            )
        }
        // flat model (a full-model end implies a full-model start)
        _ => (
            sensor_node(&bm1, env_b, lever),
            sensor_node(&bm2, env_b, lever),
        ),
    };
    acc.add_scaled(&a.sensor, W_END * h);
    acc.add_scaled(&s1, W_MID * h);
    acc.add_scaled(&s2, W_MID * h);
    acc.add_scaled(&b.sensor, W_END * h);
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The rule integrates polynomials up to degree 5 exactly, and t^6 on [0, 1] with its
    /// error constant 6! / 100 800 (the rule overestimates).
    #[test]
    fn hermite_rule_is_exact_to_degree_five_with_its_error_constant() {
        let h = 0.37;
        for n in 0..=6i32 {
            // f = t^n on [0, h] and its first two derivatives at both ends
            let d = |t: f64, k: i32| -> f64 {
                let c: f64 = (0..k).map(|i| (n - i) as f64).product();
                if n < k {
                    0.0
                } else {
                    c * t.powi(n - k)
                }
            };
            let jet = |t: f64| [0, 1, 2].map(|k| Vector3::new(d(t, k), 0.0, 0.0));
            let got = hermite(h, &jet(0.0), &jet(h)).x;
            let exact = h.powi(n + 1) / (n + 1) as f64;
            let expected_error = if n == 6 {
                720.0 * h.powi(7) / 100_800.0
            } else {
                0.0
            };
            assert!(
                (got - exact - expected_error).abs() < 1e-16,
                "t^{n}: {got} vs {exact}"
            );
        }
    }
}
