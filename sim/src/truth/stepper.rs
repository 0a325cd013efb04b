//! Sequential integration of the truth: position by Gauss-Lobatto quadrature of the analytic
//! velocity, and the integrals of the reference-point specific force and angular rate over each
//! interval by the same rule.
//!
//! The 4-point Gauss-Lobatto-Legendre rule (nodes 0, (5 -+ sqrt 5)/10, 1; weights 1/12, 5/12,
//! 5/12, 1/12) is exact for polynomials of degree 5 and shares its end nodes with the
//! neighbouring intervals and with the rate samples, so an interval costs three new motion
//! evaluations. Its error on an interval of length h is h^7 f^(6) / 1 512 000; at h = 1/100 s
//! and the fastest built-in motion (snake, 2.5 rad/s) that is below 1e-18 of the signal.
//! Intervals are split at the motion's breakpoints, where derivatives of order four and above
//! may jump, so every quadrature sees a smooth integrand.
//!
//! Full model: latitude and longitude are integrated from `lat' = v_N / (R_M + h)` and
//! `lon' = v_E / ((R_N + h) cos lat)`, height from `h' = -v_D`. The rates at interior nodes use
//! a second-order Taylor prediction of the node position (error ~ jerk * h^3 / 6 ~ 1e-9 m, which
//! changes R_M + h by a relative 1e-16), so the integration error per step is at round-off
//! level (1e-16 rad). Earth terms at interior nodes are interpolated linearly between the two
//! ends, exact to ~(h^2 / 8) * d2/dt2 of the terms, below 1e-15 of their value.

use crate::earth_model::{EarthModel, EarthTerms};
use crate::ideal::{sensor_node, Env, SensorNode};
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

/// Position state: NED metres (flat model) or latitude, longitude \[rad\] and height \[m\] (full).
/// The full-model variant carries the Earth terms at its position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Pos {
    Flat(Vector3<f64>),
    Full {
        lat: f64,
        lon: f64,
        h: f64,
        terms: EarthTerms,
    },
}

impl Pos {
    /// A full-model position with its Earth terms.
    pub fn full(lat: f64, lon: f64, h: f64) -> Self {
        Pos::Full {
            lat,
            lon,
            h,
            terms: EarthTerms::at(lat, h),
        }
    }
}

/// The truth at one instant with everything the sensors need.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Node {
    pub bm: BodyMotion,
    pub pos: Pos,
    pub sensor: SensorNode,
}

impl Node {
    fn env(&self, flat_gravity: f64) -> Env<'_> {
        match &self.pos {
            Pos::Full { terms, .. } => Env::Full(terms),
            Pos::Flat(_) => Env::Flat(flat_gravity),
        }
    }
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
    cur: Node,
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
        let mut cur = Node {
            bm,
            pos,
            sensor: SensorNode::zeros(),
        };
        if sensors != Sensors::Off {
            cur.sensor = sensor_node(&bm, cur.env(gravity), lever);
        }
        let next_bp = motion
            .breakpoints()
            .partition_point(|b| *b <= t + SPLIT_EPS);
        Self {
            motion,
            gravity,
            hint,
            next_bp,
            cur,
            sensors,
            lever,
        }
    }

    /// The truth at the current time.
    pub fn current(&self) -> &Node {
        &self.cur
    }

    /// Advances to `t1` (> current time), adding the integral of the sensor node over the
    /// interval to `acc` (with [`Sensors::SamplesAndIntegrals`]).
    pub fn advance(&mut self, t1: f64, acc: &mut SensorNode) {
        let bps = self.motion.breakpoints();
        while self.next_bp < bps.len() && bps[self.next_bp] < t1 - SPLIT_EPS {
            let b = bps[self.next_bp];
            if b > self.cur.bm.t + SPLIT_EPS {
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
        let a = self.cur.bm.t;
        let h = b - a;
        let (t1, t2) = (a + NODES[0] * h, a + NODES[1] * h);
        // the interior nodes need the whole body motion only for the sensor integrals; the
        // position quadrature needs their velocity
        let interior = (self.sensors == Sensors::SamplesAndIntegrals).then(|| {
            (
                self.motion.body_motion(t1, &mut self.hint),
                self.motion.body_motion(t2, &mut self.hint),
            )
        });
        let (v1, v2) = match &interior {
            Some((bm1, bm2)) => (bm1.v_n, bm2.v_n),
            None => (
                self.motion.velocity_n(t1, &mut self.hint),
                self.motion.velocity_n(t2, &mut self.hint),
            ),
        };
        let bmb = self.motion.body_motion(b, &mut self.hint);
        let bma = &self.cur.bm;
        let pos = match self.cur.pos {
            Pos::Flat(p) => {
                let dp = (bma.v_n + bmb.v_n) * W_END + (v1 + v2) * W_MID;
                Pos::Flat(p + dp * h)
            }
            Pos::Full {
                lat,
                lon,
                h: ht,
                terms: e,
            } => {
                let rates = |t: f64, v_n: &Vector3<f64>| {
                    let d = t - a;
                    let dn = bma.v_n.x * d + 0.5 * bma.a_n.x * d * d;
                    let dd = bma.v_n.z * d + 0.5 * bma.a_n.z * d * d;
                    let hj = ht - dd;
                    let dlat = dn * e.k_m;
                    let k_m = 1.0 / (e.rm + e.drm * dlat + hj);
                    let k_n = 1.0 / (e.rn + e.drn * dlat + hj);
                    let cos = e.cos_lat - e.sin_lat * dlat;
                    (v_n.x * k_m, v_n.y * k_n / cos)
                };
                let (la, oa) = (bma.v_n.x * e.k_m, bma.v_n.y * e.k_n / e.cos_lat);
                let (l1, o1) = rates(t1, &v1);
                let (l2, o2) = rates(t2, &v2);
                let (lb, ob) = rates(b, &bmb.v_n);
                let lat_b = lat + h * ((la + lb) * W_END + (l1 + l2) * W_MID);
                let lon_b = lon + h * ((oa + ob) * W_END + (o1 + o2) * W_MID);
                let vd = (bma.v_n.z + bmb.v_n.z) * W_END + (v1.z + v2.z) * W_MID;
                Pos::full(lat_b, lon_b, ht - h * vd)
            }
        };
        let mut next = Node {
            bm: bmb,
            pos,
            sensor: SensorNode::zeros(),
        };
        if self.sensors != Sensors::Off {
            next.sensor = sensor_node(&bmb, next.env(self.gravity), self.lever);
        }
        if let Some((bm1, bm2)) = &interior {
            let (s1, s2) = match (&self.cur.pos, &next.pos) {
                (Pos::Full { terms: ea, .. }, Pos::Full { terms: eb, .. }) => {
                    let e1 = EarthTerms::lerp(ea, eb, NODES[0]);
                    let e2 = EarthTerms::lerp(ea, eb, NODES[1]);
                    (
                        sensor_node(bm1, Env::Full(&e1), self.lever),
                        sensor_node(bm2, Env::Full(&e2), self.lever),
                    )
                }
                _ => (
                    sensor_node(bm1, Env::Flat(self.gravity), self.lever),
                    sensor_node(bm2, Env::Flat(self.gravity), self.lever),
                ),
            };
            acc.add_scaled(&self.cur.sensor, W_END * h);
            acc.add_scaled(&s1, W_MID * h);
            acc.add_scaled(&s2, W_MID * h);
            acc.add_scaled(&next.sensor, W_END * h);
        }
        self.cur = next;
    }
}
