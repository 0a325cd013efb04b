//! Full mechanization on the WGS-84 ellipsoid (Groves ch. 5.4, the paper's eqs. for p, v, C).
//!
//! Attitude: C_b^n(k) = exp(-[zeta x]) C_b^n(k-1) exp([phi x]) with zeta = (omega_ie^n +
//! omega_en^n) dt at mid-interval, exact for constant rates. Velocity: v(k) = v(k-1) +
//! (I - [zeta x] / 2) C_b^n(k-1) dv_rot + (g^n - (2 omega_ie^n + omega_en^n) x v^n) dt with
//! gravity, Earth rate and transport rate at the mid-interval point and the Coriolis term at
//! the mid-interval velocity. Position: trapezoidal latitude, longitude and height.
//!
//! The mid-interval point and velocity are extrapolated half a step with the start-of-step
//! rates. Their O(dt^2) error enters only the Earth terms, which change by parts in 1e8 over a
//! step, so this costs nothing in accuracy against a full predictor pass (the closure tests
//! bound the whole mechanization to below 1 mm over 10 min). The Earth quantities of the start,
//! middle and end of the step come from the start's by first-order updates that are exact to
//! round-off ([`crate::earth::EarthPoint::moved`]), and the start's is the previous step's end
//! ([`crate::state::EarthCache`]), so a step evaluates no trigonometric function, division or
//! square root for the Earth model, except the step after every
//! [`crate::state::EarthCache::MAX_AGE`] (64) cached steps in a row, which evaluates afresh.

use super::Mechanization;
use crate::earth::Geodetic;
use crate::frames::{Nav, Vec3};
use crate::imu::CompensatedIncrement;
use crate::state::FullState;

/// The full mechanization (no parameters: the Earth model is WGS-84).
#[derive(Clone, Copy, Debug, Default)]
pub struct FullMechanization;

impl Mechanization for FullMechanization {
    type State = FullState;

    #[inline]
    fn step(&self, state: &mut FullState, inc: &CompensatedIncrement) {
        let dt = inc.dt;
        let v0 = state.v_n;
        let h0 = state.pos.height;
        let start = state.earth.take(&state.pos);
        let r0 = start.geodetic_rate(&v0);
        let mid = start.moved(0.5 * dt * r0.x, 0.5 * dt * r0.z);

        let dv_n = state.c_b_n * inc.dv;
        let g = mid.gravity_n();
        let omega_ie = mid.earth_rate_n();
        // predictor: the step's velocity change with the transport rate of the start velocity
        let omega_en0 = mid.transport_rate_n(&v0);
        let zeta0 = (omega_ie + omega_en0) * dt;
        let coriolis0 = (omega_ie * 2.0 + omega_en0).cross(&v0);
        let v_mid = v0 + (dv_n - zeta0.cross(&dv_n) * 0.5 + (g - coriolis0) * dt) * 0.5;
        let omega_en = mid.transport_rate_n(&v_mid);
        let zeta = (omega_ie + omega_en) * dt;
        let dv_sf = dv_n - zeta.cross(&dv_n) * 0.5;
        let coriolis = (omega_ie * 2.0 + omega_en).cross(&v_mid);
        let v1: Vec3<Nav> = v0 + dv_sf + (g - coriolis) * dt;

        state.c_b_n = state
            .c_b_n
            .rotated_in_source(inc.phi.vector())
            .rotated_target(zeta.vector())
            .renormalized_fast();

        // trapezoid; the end rate at the end point predicted with the start rate (its radii
        // differ from the trapezoid end's by parts in 1e15)
        let h1 = h0 - 0.5 * dt * (v0.z() + v1.z());
        let r1 = start.moved(dt * r0.x, h1 - h0).geodetic_rate(&v1);
        let end = start.moved(0.5 * dt * (r0.x + r1.x), h1 - h0);
        state.pos = Geodetic::new(
            end.latitude().value(),
            state.pos.lon + 0.5 * dt * (r0.y + r1.y),
            end.height(),
        );
        state.earth.keep(end);
        state.v_n = v1;
        state.t = inc.t;
    }
}
