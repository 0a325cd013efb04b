//! The 15-element error state (index blocks named once) and the nominal navigation state the
//! filter corrects.

use crate::ins::MechanizationKind;
use crate::local_origin::{geodetic_of, local_frame_for};
use nalgebra::{SMatrix, SVector, Vector3};
use nav::earth::{meridian_radius, transverse_radius};
use nav::state::{FullState, LocalState};
use nav::strapdown::{FlatMechanization, FullMechanization, Mechanization};
use nav::{Body, CompensatedIncrement, Geodetic, LocalFrame, Nav, PoseSample, Rotation, Vec3};

/// Number of error states.
pub const N: usize = 15;
/// Position error delta p^n (north, east, down) \[m\]: states 0..3.
pub const POS: usize = 0;
/// Velocity error delta v^n [m/s]: states 3..6.
pub const VEL: usize = 3;
/// Attitude error psi^n \[rad\]: states 6..9 (see the convention in [`super`]).
pub const ATT: usize = 6;
/// Accelerometer bias error [m/s^2]: states 9..12.
pub const BA: usize = 9;
/// Gyro bias error [rad/s]: states 12..15.
pub const BG: usize = 12;

/// An error-state vector.
pub type ErrorVector = SVector<f64, N>;
/// An error-state covariance or transition matrix.
pub type ErrorMatrix = SMatrix<f64, N, N>;

/// The strapdown core the nominal state runs on.
#[derive(Clone, Copy, Debug)]
enum Core {
    Full {
        state: FullState,
        frame: LocalFrame,
    },
    Flat {
        state: LocalState,
        mech: FlatMechanization,
    },
}

/// The nominal (whole-state) estimate: navigation state plus bias estimates.
#[derive(Clone, Copy, Debug)]
pub struct Nominal {
    core: Core,
    /// Accelerometer bias estimate, subtracted from f [m/s^2].
    pub accel_bias: Vector3<f64>,
    /// Gyro bias estimate, subtracted from w [rad/s].
    pub gyro_bias: Vector3<f64>,
}

impl Nominal {
    /// The nominal state at `initial` (taken at time `t0`), zero bias estimates.
    pub fn new(
        kind: MechanizationKind,
        initial: &PoseSample,
        t0: f64,
        fallback_origin: Geodetic,
    ) -> Self {
        let frame = local_frame_for(initial, fallback_origin);
        let core = match kind {
            MechanizationKind::Full => {
                let mut state = FullState::from_pose(initial, &frame);
                state.t = t0;
                Core::Full { state, frame }
            }
            MechanizationKind::Flat => {
                let pos = geodetic_of(initial, &frame);
                let mut state = LocalState::from_pose(initial);
                state.t = t0;
                Core::Flat {
                    state,
                    mech: FlatMechanization::at(pos.lat, pos.height),
                }
            }
        };
        Self {
            core,
            accel_bias: Vector3::zeros(),
            gyro_bias: Vector3::zeros(),
        }
    }

    /// Whether the full WGS-84 mechanization is in use.
    pub fn is_full(&self) -> bool {
        matches!(self.core, Core::Full { .. })
    }

    /// Time \[s\].
    pub fn t(&self) -> f64 {
        match &self.core {
            Core::Full { state, .. } => state.t,
            Core::Flat { state, .. } => state.t,
        }
    }

    /// Velocity NED [m/s].
    pub fn v_n(&self) -> Vec3<Nav> {
        match &self.core {
            Core::Full { state, .. } => state.v_n,
            Core::Flat { state, .. } => state.v_n,
        }
    }

    /// Attitude C_b^n.
    pub fn c_b_n(&self) -> Rotation<Body, Nav> {
        match &self.core {
            Core::Full { state, .. } => state.c_b_n,
            Core::Flat { state, .. } => state.c_b_n,
        }
    }

    /// Geodetic position (for the flat core: of its NED position in the local frame), used for
    /// the Earth terms of the error dynamics.
    pub fn geodetic(&self) -> Option<Geodetic> {
        match &self.core {
            Core::Full { state, .. } => Some(state.pos),
            Core::Flat { .. } => None,
        }
    }

    /// What an unbiased IMU senses at rest in the current attitude: specific force
    /// C_n^b [0, 0, -g] and angular rate C_n^b omega_ie^n (zero for the flat core).
    pub fn rest_measurement(&self) -> (Vector3<f64>, Vector3<f64>) {
        let c_n_b = self.c_b_n().inverse();
        let (g, w) = match &self.core {
            Core::Full { state, .. } => (
                nav::earth::normal_gravity(state.pos.lat, state.pos.height),
                nav::earth::earth_rate_n(state.pos.lat),
            ),
            Core::Flat { mech, .. } => (mech.gravity, Vec3::zeros()),
        };
        (
            (c_n_b * Vec3::<Nav>::new(0.0, 0.0, -g)).vector(),
            (c_n_b * w).vector(),
        )
    }

    /// The nominal state as a pose (NED metres from the local origin).
    pub fn pose(&self) -> PoseSample {
        match &self.core {
            Core::Full { state, frame } => state.to_pose(frame),
            Core::Flat { state, .. } => state.to_pose(),
        }
    }

    /// Advances the navigation state over a bias-corrected increment.
    pub fn step(&mut self, inc: &CompensatedIncrement) {
        match &mut self.core {
            Core::Full { state, .. } => FullMechanization.step(state, inc),
            Core::Flat { state, mech } => mech.step(state, inc),
        }
    }

    /// Removes an estimated error (estimate minus truth) from the nominal state:
    /// p -= dp, v -= dv, C <- exp(-[psi x]) C, biases -= their errors.
    pub fn correct(&mut self, dx: &ErrorVector) {
        let dp = dx.fixed_rows::<3>(POS).into_owned();
        let dv = Vec3::<Nav>::from_vector(dx.fixed_rows::<3>(VEL).into_owned());
        let psi = dx.fixed_rows::<3>(ATT).into_owned();
        match &mut self.core {
            Core::Full { state, .. } => {
                let p = state.pos;
                let rm = meridian_radius(p.lat) + p.height;
                let rn = transverse_radius(p.lat) + p.height;
                state.pos = Geodetic::new(
                    p.lat - dp.x / rm,
                    p.lon - dp.y / (rn * p.lat.cos()),
                    p.height + dp.z,
                );
                state.v_n -= dv;
                state.c_b_n = state.c_b_n.rotated_target(psi).renormalized();
            }
            Core::Flat { state, .. } => {
                state.p_n -= Vec3::from_vector(dp);
                state.v_n -= dv;
                state.c_b_n = state.c_b_n.rotated_target(psi).renormalized();
            }
        }
        self.accel_bias -= dx.fixed_rows::<3>(BA).into_owned();
        self.gyro_bias -= dx.fixed_rows::<3>(BG).into_owned();
    }

    /// The error of this estimate against a truth pose (estimate minus truth; attitude error
    /// psi with C_est C_true^T = exp([psi x])), with the true biases when known.
    pub fn error_against(
        &self,
        truth: &PoseSample,
        true_biases: Option<(Vector3<f64>, Vector3<f64>)>,
    ) -> ErrorVector {
        let est = self.pose();
        let mut e = ErrorVector::zeros();
        e.fixed_rows_mut::<3>(POS)
            .copy_from(&(est.p_n - truth.p_n).vector());
        e.fixed_rows_mut::<3>(VEL)
            .copy_from(&(est.v_n - truth.v_n).vector());
        let psi = (est.c_b_n * truth.c_b_n.inverse()).rotation_vector();
        e.fixed_rows_mut::<3>(ATT).copy_from(&psi);
        if let Some((ba, bg)) = true_biases {
            e.fixed_rows_mut::<3>(BA).copy_from(&(self.accel_bias - ba));
            e.fixed_rows_mut::<3>(BG).copy_from(&(self.gyro_bias - bg));
        }
        e
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::Euler;

    fn pose() -> PoseSample {
        PoseSample {
            t: 0.0,
            p_n: Vec3::new(10.0, -5.0, 1.0),
            v_n: Vec3::new(1.0, 0.5, 0.0),
            c_b_n: Euler::new(0.1, -0.05, 1.2).to_rotation(),
            geodetic: None,
        }
    }

    #[test]
    fn correcting_by_the_error_restores_the_truth() {
        for kind in [MechanizationKind::Full, MechanizationKind::Flat] {
            let truth = pose();
            let mut n = Nominal::new(kind, &truth, 0.0, Geodetic::haifa());
            let mut dx = ErrorVector::zeros();
            dx.fixed_rows_mut::<3>(POS)
                .copy_from(&Vector3::new(0.5, -0.3, 0.2));
            dx.fixed_rows_mut::<3>(VEL)
                .copy_from(&Vector3::new(0.01, 0.02, -0.01));
            dx.fixed_rows_mut::<3>(ATT)
                .copy_from(&Vector3::new(1e-3, -2e-3, 5e-3));
            // make the nominal wrong by dx: p += dp, v += dv, C = exp([psi x]) C
            let mut wrong = n;
            wrong.correct(&(-dx));
            let e = wrong.error_against(&truth, None);
            // first-order conventions agree: the measured error is dx (position to 1e-5 m: the
            // NED axes 11 m from the origin turn by 1.7e-6 rad; attitude to second order)
            assert!((e - dx).fixed_rows::<6>(0).norm() < 1e-5, "{kind:?} {e}");
            assert!((e - dx).fixed_rows::<3>(ATT).norm() < 1e-5);
            wrong.correct(&e);
            let back = wrong.error_against(&truth, None);
            assert!(back.norm() < 1e-5, "{kind:?} {back}");
            n.correct(&ErrorVector::zeros());
            // the geodetic round trip of the full core is converged to 1e-6 m (nav::earth)
            let e0 = n.error_against(&truth, None).norm();
            assert!(e0 < 1e-6, "{kind:?} {e0}");
        }
    }
}
