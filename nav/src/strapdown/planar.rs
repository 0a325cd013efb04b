//! Planar mechanization of a level ground vehicle: heading from the z gyro, horizontal velocity
//! from f_x and f_y rotated by heading. Gravity does not enter (the vehicle is assumed level).

use super::Mechanization;
use crate::imu::CompensatedIncrement;
use crate::state::PlanarState;

/// The planar (2D) mechanization.
#[derive(Clone, Copy, Debug, Default)]
pub struct PlanarMechanization;

impl Mechanization for PlanarMechanization {
    type State = PlanarState;

    #[inline]
    fn step(&self, state: &mut PlanarState, inc: &CompensatedIncrement) {
        let (s, c) = state.yaw.sin_cos();
        let (dx, dy) = (inc.dv.x(), inc.dv.y());
        let vn = state.v_north + c * dx - s * dy;
        let ve = state.v_east + s * dx + c * dy;
        state.north += 0.5 * inc.dt * (state.v_north + vn);
        state.east += 0.5 * inc.dt * (state.v_east + ve);
        state.v_north = vn;
        state.v_east = ve;
        state.yaw += inc.phi.z();
        state.t = inc.t;
    }

    fn is_planar(&self) -> bool {
        true
    }
}
