//! Local-level flat-Earth mechanization: a fixed NED frame, constant gravity, no Earth rate.
//! The model behind the paper's physics loss: p' = v, v' = C_b^n f + g, C' = C Omega_ib.

use super::Mechanization;
use crate::frames::{Nav, Vec3};
use crate::imu::CompensatedIncrement;
use crate::state::LocalState;

/// The flat-Earth mechanization with a constant gravity magnitude.
#[derive(Clone, Copy, Debug)]
pub struct FlatMechanization {
    /// Gravity magnitude along down [m/s^2].
    pub gravity: f64,
}

impl FlatMechanization {
    /// With the given gravity magnitude [m/s^2].
    pub fn new(gravity: f64) -> Self {
        Self { gravity }
    }
    /// With WGS-84 normal gravity at the given latitude \[rad\] and height \[m\].
    pub fn at(lat: f64, height: f64) -> Self {
        Self::new(crate::earth::normal_gravity(lat, height))
    }
}

impl Mechanization for FlatMechanization {
    type State = LocalState;

    #[inline]
    fn step(&self, state: &mut LocalState, inc: &CompensatedIncrement) {
        let g = Vec3::<Nav>::new(0.0, 0.0, self.gravity);
        let v_new = state.v_n + state.c_b_n * inc.dv + g * inc.dt;
        state.p_n += (state.v_n + v_new) * (0.5 * inc.dt);
        state.v_n = v_new;
        state.c_b_n = state
            .c_b_n
            .rotated_in_source(inc.phi.vector())
            .renormalized();
        state.t = inc.t;
    }
}
