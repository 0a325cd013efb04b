//! Truth generation: the kinematics of the body reference point at any time, one pass at the
//! IMU rate that produces the truth and the ideal IMU signals of every mounted IMU (the sensor
//! model of [`crate::ideal_imu`] evaluated along the truth), and the truth of a mounted IMU's
//! own point ([`imu_point_pose`]).
//!
//! Position is the integral of the analytic velocity (flat model: NED metres; full model:
//! geodetic latitude, longitude and height from their rate equations), computed by Hermite
//! quadrature split at the motion's breakpoints (see the `stepper` module). In the
//! full model the north/east/down columns are the `nav::LocalFrame` conversion of the geodetic
//! truth (so they include the curvature of the ellipsoid; they are not the integral of v^n).

mod geodetic;
mod stepper;

use crate::earth_model::{EarthModel, EarthTerms};
use crate::ideal_imu::{to_imu, IdealImu, Mounting, SensorNode};
use crate::motion::Motion;
use crate::validate::invalid;
use crate::Result;
use geodetic::Geo;
use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use nav::{
    Body, Euler, Geodetic, ImuIncrement, ImuSample, LocalFrame, Nav, PoseSample, Rotation, Vec3,
};
use std::sync::OnceLock;
use stepper::{Node, Pos, Sensors, Stepper};

/// Longest integration step of the random-access evaluation \[s\].
const RANDOM_ACCESS_STEP: f64 = 0.01;
/// Spacing of the stored checkpoints of the random-access evaluation \[s\].
const CHECKPOINT_SPACING: f64 = 1.0;

/// The full kinematic truth of the body reference point at one instant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Time \[s\].
    pub t: f64,
    /// Position north/east/down from the local origin \[m\].
    pub p_n: Vec3<Nav>,
    /// Geodetic position (full Earth model only).
    pub geodetic: Option<Geodetic>,
    /// Velocity v^n [m/s].
    pub v_n: Vec3<Nav>,
    /// Acceleration dv^n/dt [m/s^2] (the NED components' time derivative).
    pub a_n: Vec3<Nav>,
    /// Attitude C_b^n.
    pub c_b_n: Rotation<Body, Nav>,
    /// Body rate relative to NED, omega_nb^b [rad/s].
    pub omega_nb_b: Vec3<Body>,
    /// d omega_nb^b / dt [rad/s^2].
    pub omega_dot_nb_b: Vec3<Body>,
}

impl Kinematics {
    /// The pose (position, velocity, attitude; geodetic when present).
    pub fn pose(&self) -> PoseSample {
        PoseSample {
            t: self.t,
            p_n: self.p_n,
            v_n: self.v_n,
            c_b_n: self.c_b_n,
            geodetic: self.geodetic,
        }
    }
    /// Euler angles of the attitude.
    pub fn euler(&self) -> Euler {
        Euler::from_rotation(&self.c_b_n)
    }
}

/// The truth of an IMU point: its position, its velocity in its own NED frame and the attitude
/// of the IMU axes C_imu^n, given the reference-point truth `kin` (see [`Kinematics`]). The
/// returned pose tags the IMU axes as `Body` (the navigator's body is the IMU case). For the
/// full model the IMU point's geodetic position is exact (through ECEF) and its NED frame is its
/// own (rotated from the reference point's by about |r| / R).
pub fn imu_point_pose(
    kin: &Kinematics,
    mount: &Mounting,
    model: &EarthModel,
    frame: &LocalFrame,
) -> PoseSample {
    let c_b_n = kin.c_b_n.matrix();
    let r = mount.lever_arm_b.vector();
    let dr_n = c_b_n * r;
    let c_imu_b = mount.c_imu_b.matrix();
    match (model, kin.geodetic) {
        (EarthModel::Full, Some(geo)) => {
            let e = EarthTerms::at(geo.lat, geo.height);
            let omega_en = e.transport_rate(&kin.v_n.vector());
            let omega_eb_b = kin.omega_nb_b.vector() + c_b_n.transpose() * omega_en;
            let v_ref_n = kin.v_n.vector() + c_b_n * omega_eb_b.cross(&r);
            let c_e_n_ref = nav::earth::c_e_n(&geo).matrix();
            let r_e = nav::earth::geodetic_to_ecef(&geo).vector() + c_e_n_ref.transpose() * dr_n;
            let pos: Geodetic = nav::earth::ecef_to_geodetic(&Vec3::from_vector(r_e));
            let c_e_n_imu = nav::earth::c_e_n(&pos).matrix();
            let c_nref_nimu = c_e_n_imu * c_e_n_ref.transpose();
            let c = c_nref_nimu * c_b_n * c_imu_b;
            PoseSample {
                t: kin.t,
                p_n: frame.to_ned(&pos),
                v_n: Vec3::from_vector(c_nref_nimu * v_ref_n),
                c_b_n: rotation_from_matrix(&c),
                geodetic: Some(pos),
            }
        }
        _ => PoseSample {
            t: kin.t,
            p_n: Vec3::<Nav>::from_vector(kin.p_n.vector() + dr_n),
            v_n: Vec3::from_vector(kin.v_n.vector() + c_b_n * kin.omega_nb_b.vector().cross(&r)),
            c_b_n: rotation_from_matrix(&(c_b_n * c_imu_b)),
            geodetic: None,
        },
    }
}

/// Which ideal IMU streams a truth pass produces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ImuStreams {
    /// Rate samples and increments.
    #[default]
    RatesAndIncrements,
    /// Rate samples only (the increments are left empty; their quadrature, two thirds of
    /// the sensor evaluations, is skipped). The rates are bit for bit those of
    /// [`ImuStreams::RatesAndIncrements`].
    Rates,
}

/// Truth at the IMU epochs and the ideal signals of each IMU.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TruthRun {
    /// Kinematics of the reference point at t_0..t_N.
    pub kinematics: Vec<Kinematics>,
    /// Ideal IMU output, one entry per mounting, in the order given.
    pub imus: Vec<IdealImu>,
}

/// A truth generator: a motion flown on an Earth model from a local origin.
#[derive(Clone, Debug)]
pub struct Truth {
    motion: Motion,
    model: EarthModel,
    frame: LocalFrame,
    /// ECEF position of the origin and C_e^n there, both in the ECEF axes turned by the
    /// origin's longitude (so that positions need the sine and cosine of their longitude
    /// difference only), for the fast NED conversion.
    origin_ecef: Vector3<f64>,
    c_e_n: Matrix3<f64>,
    /// sin and cos of the origin's latitude.
    origin_trig: (f64, f64),
    checkpoints: OnceLock<Vec<(f64, Pos)>>,
}

impl Truth {
    /// The truth of `motion` on `model`, with NED positions relative to `origin`.
    pub fn new(motion: Motion, model: EarthModel, origin: Geodetic) -> Self {
        let at_zero_lon = Geodetic::new(origin.lat, 0.0, origin.height);
        Self {
            motion,
            model,
            frame: LocalFrame::new(origin),
            origin_ecef: nav::earth::geodetic_to_ecef(&at_zero_lon).vector(),
            c_e_n: nav::earth::c_e_n(&at_zero_lon).matrix(),
            origin_trig: origin.lat.sin_cos(),
            checkpoints: OnceLock::new(),
        }
    }

    /// North/east/down of a geodetic position: the same conversion as `LocalFrame::to_ned`
    /// (through ECEF), in ECEF axes turned by the origin's longitude, with the sines and
    /// cosines of latitude and longitude by angle addition from the origin's (the differences'
    /// by their series, below 0.01 rad). Round-off about 1e-9 m, as through ECEF. (The Earth
    /// terms a position carries are moved by first-order updates, whose chained round-off,
    /// harmless in the sensor model, would be amplified here by the Earth radius.)
    fn to_ned(&self, lat: f64, lon: f64, h: f64) -> Vector3<f64> {
        let trig = |d: f64| nav::earth::small_sin_cos(d).unwrap_or_else(|| d.sin_cos());
        let o = self.frame.origin();
        let (sd, cd) = trig(lat - o.lat);
        let (s0, c0) = self.origin_trig;
        let (s, c) = (s0 * cd + c0 * sd, c0 * cd - s0 * sd);
        let (so, co) = trig(lon - o.lon);
        let rn = nav::earth::SEMI_MAJOR_AXIS / (1.0 - nav::earth::ECCENTRICITY_SQ * s * s).sqrt();
        let rc = (rn + h) * c;
        let r = Vector3::new(
            rc * co,
            rc * so,
            (rn * (1.0 - nav::earth::ECCENTRICITY_SQ) + h) * s,
        );
        self.c_e_n * (r - self.origin_ecef)
    }

    /// Positions every second up to the motion's natural end, for random access.
    fn checkpoints(&self) -> &[(f64, Pos)] {
        self.checkpoints.get_or_init(|| {
            let mut st = self.stepper(0.0, self.start_pos(), Sensors::Off, false);
            let mut cps = vec![(0.0, st.current().pos)];
            let mut acc = SensorNode::zeros();
            let n = (self.motion.natural_duration() / CHECKPOINT_SPACING).ceil() as usize;
            let sub = (CHECKPOINT_SPACING / RANDOM_ACCESS_STEP).round() as usize;
            for i in 1..=n {
                let t0 = (i - 1) as f64 * CHECKPOINT_SPACING;
                for j in 1..=sub {
                    st.advance(t0 + j as f64 * RANDOM_ACCESS_STEP, &mut acc);
                }
                cps.push((i as f64 * CHECKPOINT_SPACING, st.current().pos));
            }
            cps
        })
    }

    /// The motion.
    pub fn motion(&self) -> &Motion {
        &self.motion
    }
    /// The Earth model.
    pub fn earth_model(&self) -> EarthModel {
        self.model
    }
    /// The local frame of the NED positions.
    pub fn frame(&self) -> &LocalFrame {
        &self.frame
    }

    fn start_pos(&self) -> Pos {
        let p0 = self.motion.start_position_n();
        match self.model {
            EarthModel::Flat { .. } => Pos::Flat(p0),
            EarthModel::Full => {
                let g = self.frame.to_geodetic(&Vec3::from_vector(p0));
                Pos::Full(Geo::new(g.lat, g.lon, g.height))
            }
        }
    }

    fn stepper(&self, t: f64, pos: Pos, sensors: Sensors, lever: bool) -> Stepper<'_> {
        Stepper::new(&self.motion, self.model, t, pos, sensors, lever)
    }

    fn kinematics_of(&self, node: &Node) -> Kinematics {
        let bm = &node.bm;
        let (p_n, geodetic) = match node.pos {
            Pos::Flat(p) => (Vec3::from_vector(p), None),
            Pos::Full(g) => (
                Vec3::from_vector(self.to_ned(g.lat(), g.lon, g.height())),
                Some(Geodetic::new(g.lat(), g.lon, g.height())),
            ),
        };
        Kinematics {
            t: bm.t,
            p_n,
            geodetic,
            v_n: Vec3::from_vector(bm.v_n),
            a_n: Vec3::from_vector(bm.a_n),
            c_b_n: rotation_from_matrix(&bm.c_b_n),
            omega_nb_b: Vec3::from_vector(bm.omega_nb_b),
            omega_dot_nb_b: Vec3::from_vector(bm.omega_dot_nb_b),
        }
    }

    /// The kinematics at time `t` \[s\], integrated from the nearest stored checkpoint in steps
    /// of at most 10 ms (past the stored checkpoints, from the last one).
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a negative or non-finite `t`.
    pub fn kinematics_at(&self, t: f64) -> Result<Kinematics> {
        if !(t.is_finite() && t >= 0.0) {
            return Err(invalid("t", t, "a finite time >= 0 s"));
        }
        let cps = self.checkpoints();
        let i = ((t / CHECKPOINT_SPACING).floor() as usize).min(cps.len() - 1);
        let (t0, pos) = cps[i];
        let mut st = self.stepper(t0, pos, Sensors::Off, false);
        let mut acc = SensorNode::zeros();
        let n = ((t - t0) / RANDOM_ACCESS_STEP).ceil() as usize;
        for j in 1..=n {
            let tj = if j == n {
                t
            } else {
                t0 + j as f64 * RANDOM_ACCESS_STEP
            };
            if tj > st.current().bm.t {
                st.advance(tj, &mut acc);
            }
        }
        Ok(self.kinematics_of(st.current()))
    }

    /// One pass over the epochs t_k = k / `rate_hz`, k = 0..=`intervals`: the truth at every
    /// epoch and the ideal rates (and, as `streams` says, increments) of an IMU at each
    /// mounting.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a non-positive or non-finite rate.
    pub fn generate(
        &self,
        rate_hz: f64,
        intervals: usize,
        mounts: &[Mounting],
        streams: ImuStreams,
    ) -> Result<TruthRun> {
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(invalid("imu_rate_hz", rate_hz, "a finite rate > 0 Hz"));
        }
        let lever = mounts.iter().any(|m| m.lever_arm_b.norm() > 0.0);
        let raw: Vec<_> = mounts.iter().map(Mounting::raw).collect();
        let mounts = &raw[..];
        let increments = streams == ImuStreams::RatesAndIncrements;
        let sensors = if increments {
            Sensors::SamplesAndIntegrals
        } else {
            Sensors::Samples
        };
        let mut st = self.stepper(0.0, self.start_pos(), sensors, lever);
        let mut kinematics = Vec::with_capacity(intervals + 1);
        let mut imus: Vec<IdealImu> = mounts
            .iter()
            .map(|_| IdealImu {
                rates: Vec::with_capacity(intervals + 1),
                increments: Vec::with_capacity(if increments { intervals } else { 0 }),
            })
            .collect();
        let push_rates = |imus: &mut Vec<IdealImu>, node: &Node| {
            for (imu, m) in imus.iter_mut().zip(mounts) {
                let (f, w) = to_imu(&node.sensor, m);
                imu.rates.push(ImuSample {
                    t: node.bm.t,
                    f_b: Vec3::from_vector(f),
                    w_b: Vec3::from_vector(w),
                });
            }
        };
        kinematics.push(self.kinematics_of(st.current()));
        push_rates(&mut imus, st.current());
        let mut t_prev = 0.0;
        for k in 1..=intervals {
            let t = k as f64 / rate_hz;
            let mut acc = SensorNode::zeros();
            st.advance(t, &mut acc);
            let node = st.current();
            kinematics.push(self.kinematics_of(node));
            push_rates(&mut imus, node);
            if !increments {
                continue;
            }
            for (imu, m) in imus.iter_mut().zip(mounts) {
                let (dv, dth) = to_imu(&acc, m);
                imu.increments.push(ImuIncrement {
                    t,
                    dt: t - t_prev,
                    dtheta: Vec3::from_vector(dth),
                    dv: Vec3::from_vector(dv),
                });
            }
            t_prev = t;
        }
        Ok(TruthRun { kinematics, imus })
    }
}

/// A rotation from an orthonormal matrix without re-orthonormalisation (fast, exact for the
/// analytically built DCMs of this crate).
pub(crate) fn rotation_from_matrix<A: nav::Frame, B: nav::Frame>(
    m: &Matrix3<f64>,
) -> Rotation<A, B> {
    Rotation::from_quaternion(UnitQuaternion::from_rotation_matrix(
        &nalgebra::Rotation3::from_matrix_unchecked(*m),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Round-off of an ECEF difference near 6.4e6 m: about 1e-9 m.
    const NED_TOL_M: f64 = 1e-8;

    /// The geodetic ODE against an independent RK4 integration (dt = 10 ms, global error far
    /// below 1e-15 rad for these slow rates) on a 300 s straight descending leg.
    #[test]
    fn geodetic_truth_matches_an_independent_rk4_integration() {
        const ANGLE_TOL_RAD: f64 = 1e-13; // 0.6 micrometre on the ground
        const HEIGHT_TOL_M: f64 = 1e-9;
        let (speed, heading, pitch) = (3.0, 0.5, -0.08);
        let mut b = crate::motion::MotionBuilder::new(Vector3::zeros(), heading, speed, pitch, 0.0);
        b.hold(300.0);
        let origin = Geodetic::haifa();
        let truth = Truth::new(b.build(), EarthModel::Full, origin);
        let k = truth.kinematics_at(300.0).expect("valid time");
        let got = k.geodetic.expect("full model");
        let v = Vec3::<Nav>::new(
            speed * pitch.cos() * heading.cos(),
            speed * pitch.cos() * heading.sin(),
            -speed * pitch.sin(),
        );
        let rate = |y: [f64; 3]| {
            let r = nav::earth::geodetic_rate(&Geodetic::new(y[0], y[1], y[2]), &v);
            [r.x, r.y, r.z]
        };
        let mut y = [origin.lat, origin.lon, origin.height];
        let dt = 0.01;
        for _ in 0..30_000 {
            let add = |a: [f64; 3], k: [f64; 3], s: f64| {
                [a[0] + k[0] * s, a[1] + k[1] * s, a[2] + k[2] * s]
            };
            let k1 = rate(y);
            let k2 = rate(add(y, k1, dt / 2.0));
            let k3 = rate(add(y, k2, dt / 2.0));
            let k4 = rate(add(y, k3, dt));
            for i in 0..3 {
                y[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        assert!(
            (got.lat - y[0]).abs() < ANGLE_TOL_RAD,
            "lat {} vs {}",
            got.lat,
            y[0]
        );
        assert!(
            (got.lon - y[1]).abs() < ANGLE_TOL_RAD,
            "lon {} vs {}",
            got.lon,
            y[1]
        );
        assert!(
            (got.height - y[2]).abs() < HEIGHT_TOL_M,
            "h {} vs {}",
            got.height,
            y[2]
        );
    }

    /// The sequential pass's NED columns against the ECEF conversion of its own geodetic
    /// positions, over many re-anchoring spans of the positions' Earth terms (a conversion
    /// that used those first-order-updated terms fails it: off by 3e-7 m with 1024-step spans,
    /// still above the 1e-8 m tolerance with 64).
    #[test]
    fn sequential_ned_is_the_conversion_of_the_geodetic_truth() {
        let s = crate::datasets::scenario("auv-t10").expect("built-in");
        let truth = crate::simulate::truth_of(&s, 0);
        let run = truth
            .generate(100.0, 12_000, &[], ImuStreams::Rates)
            .expect("valid rate");
        for k in run.kinematics.iter().step_by(97) {
            let g = k.geodetic.expect("full model");
            let slow = truth.frame().to_ned(&g).vector();
            assert!(
                (k.p_n.vector() - slow).norm() < NED_TOL_M,
                "t = {}: {} vs {slow}",
                k.t,
                k.p_n.vector()
            );
        }
    }

    #[test]
    fn fast_ned_matches_local_frame() {
        let origin = Geodetic::haifa();
        let truth = Truth::new(
            crate::motion::MotionBuilder::new(Vector3::zeros(), 0.0, 0.0, 0.0, 0.0).build(),
            EarthModel::Full,
            origin,
        );
        for &(dlat, dlon, h) in &[
            (0.0, 0.0, 0.0),
            (1e-4, -2e-4, -35.0),
            (-3e-3, 5e-3, 120.0),
            (0.02, -0.3, 10.0),
        ] {
            let g = Geodetic::new(origin.lat + dlat, origin.lon + dlon, h);
            let fast = truth.to_ned(g.lat, g.lon, g.height);
            let slow = truth.frame().to_ned(&g).vector();
            assert!((fast - slow).norm() < NED_TOL_M, "{fast} vs {slow}");
        }
    }
}
