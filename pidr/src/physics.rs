//! Strapdown physics residuals on plain tensors, from any source (network outputs and their
//! exact time derivatives, or an analytic truth trajectory).
//!
//! 3D (PiDR, flat earth; Earth rate and transport rate neglected as in the paper):
//!
//! | residual | value | divided by |
//! |---|---|---|
//! | position | r_p = dp/dt - v | velocity scale |
//! | velocity | r_v = dv/dt - (C_b^n f + g e_down) | acceleration scale |
//! | attitude | r_C = dC/dt - C_b^n [w x] (9 entries, DCM form) | sqrt(2) * angular-rate scale |
//!
//! For a rotation C, C^T dC/dt is skew ([w_eta x]), so |r_C|_F^2 = 2 |w_eta - w|^2: the sqrt(2)
//! makes the attitude term the squared body-rate error, like the other two terms a squared
//! vector norm. The DCM form has no 1/cos(pitch) singularity (docs/physics.md section 7).
//! Given Euler angles, dC/dt is computed exactly as C [w_eta x] with the ZYX body rate
//! w_eta = (phi' - sin(theta) psi', cos(phi) theta' + sin(phi) cos(theta) psi',
//! -sin(phi) theta' + cos(phi) cos(theta) psi').
//!
//! Planar (MoRPI-PINN re-derivation): r_p = d(N, E)/dt - (v_N, v_E),
//! r_v = d(v_N, v_E)/dt - R(yaw) (f_x, f_y), r_psi = dyaw/dt - w_z and optionally the
//! non-holonomic residual r_nhc = -sin(yaw) v_N + cos(yaw) v_E (lateral body velocity).
//!
//! All tensors are (n, k) with one row per epoch; n >= 1.

use crate::layout::ResidualScales;
use candle_core::{Result, Tensor, D};

/// The columns of an (n, k) tensor as (n, 1) views.
fn cols(t: &Tensor) -> Result<Vec<Tensor>> {
    (0..t.dim(D::Minus1)?).map(|i| t.narrow(1, i, 1)).collect()
}

/// C_b^n of ZYX Euler angles (n, 3) as 3 x 3 entries, each (n, 1).
///
/// # Errors
/// Candle errors (shapes).
pub fn dcm_from_euler(eta: &Tensor) -> Result<[[Tensor; 3]; 3]> {
    let e = cols(eta)?;
    let (sf, cf) = (e[0].sin()?, e[0].cos()?);
    let (st, ct) = (e[1].sin()?, e[1].cos()?);
    let (sp, cp) = (e[2].sin()?, e[2].cos()?);
    let sf_st = (&sf * &st)?;
    let cf_st = (&cf * &st)?;
    Ok([
        [
            (&ct * &cp)?,
            ((&sf_st * &cp)? - (&cf * &sp)?)?,
            ((&cf_st * &cp)? + (&sf * &sp)?)?,
        ],
        [
            (&ct * &sp)?,
            ((&sf_st * &sp)? + (&cf * &cp)?)?,
            ((&cf_st * &sp)? - (&sf * &cp)?)?,
        ],
        [st.neg()?, (&sf * &ct)?, (&cf * &ct)?],
    ])
}

/// Body angular rate (n, 3 columns) of Euler angles and their rates (both (n, 3)).
///
/// # Errors
/// Candle errors (shapes).
pub fn body_rate_from_euler_rates(eta: &Tensor, eta_dot: &Tensor) -> Result<[Tensor; 3]> {
    let e = cols(eta)?;
    let d = cols(eta_dot)?;
    let (sf, cf) = (e[0].sin()?, e[0].cos()?);
    let (st, ct) = (e[1].sin()?, e[1].cos()?);
    let ct_psi = (&ct * &d[2])?;
    Ok([
        (&d[0] - (&st * &d[2])?)?,
        ((&cf * &d[1])? + (&sf * &ct_psi)?)?,
        ((&cf * &ct_psi)? - (&sf * &d[1])?)?,
    ])
}

/// M [w x] for 3 x 3 entries M and w (3 columns): (M [w x])_ij = sum_k M_ik [w x]_kj with
/// [w x] = [[0, -w3, w2], [w3, 0, -w1], [-w2, w1, 0]].
fn times_skew(m: &[[Tensor; 3]; 3], w: &[Tensor; 3]) -> Result<[[Tensor; 3]; 3]> {
    let row = |r: &[Tensor; 3]| -> Result<[Tensor; 3]> {
        Ok([
            ((&r[1] * &w[2])? - (&r[2] * &w[1])?)?,
            ((&r[2] * &w[0])? - (&r[0] * &w[2])?)?,
            ((&r[0] * &w[1])? - (&r[1] * &w[0])?)?,
        ])
    };
    Ok([row(&m[0])?, row(&m[1])?, row(&m[2])?])
}

fn flatten9(m: &[[Tensor; 3]; 3]) -> Result<Tensor> {
    let all: Vec<&Tensor> = m.iter().flatten().collect();
    Tensor::cat(&all, 1)
}

/// dC_b^n/dt (n, 9 row-major entries) of Euler angles and their rates: C [w_eta x].
///
/// # Errors
/// Candle errors (shapes).
pub fn dcm_rate_from_euler(eta: &Tensor, eta_dot: &Tensor) -> Result<Tensor> {
    let c = dcm_from_euler(eta)?;
    let w = body_rate_from_euler_rates(eta, eta_dot)?;
    flatten9(&times_skew(&c, &w)?)
}

/// How the attitude rate is given to [`residuals_3d`].
#[derive(Clone, Debug)]
pub enum AttitudeRate {
    /// d(roll, pitch, yaw)/dt, (n, 3).
    Euler(Tensor),
    /// dC_b^n/dt, (n, 9) row-major.
    Dcm(Tensor),
}

/// A navigation state and its time derivative, (n, 3) each, from any source.
#[derive(Clone, Debug)]
pub struct StateAndRates3d {
    /// Position NED \[m\].
    pub p: Tensor,
    /// Velocity NED [m/s].
    pub v: Tensor,
    /// Euler angles ZYX \[rad\].
    pub eta: Tensor,
    /// dp/dt [m/s].
    pub p_dot: Tensor,
    /// dv/dt [m/s^2].
    pub v_dot: Tensor,
    /// Attitude rate.
    pub attitude_rate: AttitudeRate,
}

/// The scaled 3D residuals.
#[derive(Clone, Debug)]
pub struct Residuals3d {
    /// (n, 3) position residual / velocity scale.
    pub position: Tensor,
    /// (n, 3) velocity residual / acceleration scale.
    pub velocity: Tensor,
    /// (n, 9) attitude residual / (sqrt(2) angular-rate scale).
    pub attitude: Tensor,
}

/// The 3D strapdown residuals (flat earth, gravity `gravity` along down) with IMU specific
/// force `f` and angular rate `w`, both (n, 3) in the body frame.
///
/// # Errors
/// Candle errors (shapes).
pub fn residuals_3d(
    s: &StateAndRates3d,
    f: &Tensor,
    w: &Tensor,
    gravity: f64,
    scales: &ResidualScales,
) -> Result<Residuals3d> {
    let position = ((&s.p_dot - &s.v)? / scales.velocity_m_per_s)?;
    let c = dcm_from_euler(&s.eta)?;
    let fc = cols(f)?;
    let cf: Vec<Tensor> = c
        .iter()
        .map(|r| (&r[0] * &fc[0])? + (&r[1] * &fc[1])? + (&r[2] * &fc[2])?)
        .collect::<Result<_>>()?;
    let cf = (Tensor::cat(&cf, 1)?
        + Tensor::new(&[[0.0, 0.0, gravity]], f.device())?
            .to_dtype(f.dtype())?
            .broadcast_as(f.shape())?)?;
    let velocity = ((&s.v_dot - cf)? / scales.acceleration_m_per_s2)?;
    let c_dot = match &s.attitude_rate {
        AttitudeRate::Euler(eta_dot) => {
            let w_eta = body_rate_from_euler_rates(&s.eta, eta_dot)?;
            flatten9(&times_skew(&c, &w_eta)?)?
        }
        AttitudeRate::Dcm(c_dot) => c_dot.clone(),
    };
    let wc = cols(w)?;
    let c_omega = flatten9(&times_skew(
        &c,
        &[wc[0].clone(), wc[1].clone(), wc[2].clone()],
    )?)?;
    let attitude =
        ((c_dot - c_omega)? / (std::f64::consts::SQRT_2 * scales.angular_rate_rad_per_s))?;
    Ok(Residuals3d {
        position,
        velocity,
        attitude,
    })
}

/// A planar state and its time derivative, from any source.
#[derive(Clone, Debug)]
pub struct StateAndRatesPlanar {
    /// (n, 2) north, east \[m\] (not used by the residuals; kept for symmetry and checks).
    pub p: Tensor,
    /// (n, 2) v_north, v_east [m/s].
    pub v: Tensor,
    /// (n, 1) yaw \[rad\].
    pub yaw: Tensor,
    /// (n, 2) d(north, east)/dt.
    pub p_dot: Tensor,
    /// (n, 2) d(v_north, v_east)/dt.
    pub v_dot: Tensor,
    /// (n, 1) dyaw/dt.
    pub yaw_dot: Tensor,
}

/// The scaled planar residuals.
#[derive(Clone, Debug)]
pub struct ResidualsPlanar {
    /// (n, 2) position residual / velocity scale.
    pub position: Tensor,
    /// (n, 2) velocity residual / acceleration scale.
    pub velocity: Tensor,
    /// (n, 1) heading residual / angular-rate scale.
    pub heading: Tensor,
    /// (n, 1) lateral body velocity / velocity scale, when requested.
    pub non_holonomic: Option<Tensor>,
}

/// The planar INS residuals with `f_xy` (n, 2) and `w_z` (n, 1).
///
/// # Errors
/// Candle errors (shapes).
pub fn residuals_planar(
    s: &StateAndRatesPlanar,
    f_xy: &Tensor,
    w_z: &Tensor,
    non_holonomic: bool,
    scales: &ResidualScales,
) -> Result<ResidualsPlanar> {
    let position = ((&s.p_dot - &s.v)? / scales.velocity_m_per_s)?;
    let (sy, cy) = (s.yaw.sin()?, s.yaw.cos()?);
    let f = cols(f_xy)?;
    let an = ((&cy * &f[0])? - (&sy * &f[1])?)?;
    let ae = ((&sy * &f[0])? + (&cy * &f[1])?)?;
    let velocity = ((&s.v_dot - Tensor::cat(&[an, ae], 1)?)? / scales.acceleration_m_per_s2)?;
    let heading = ((&s.yaw_dot - w_z)? / scales.angular_rate_rad_per_s)?;
    let non_holonomic = if non_holonomic {
        let v = cols(&s.v)?;
        Some((((&cy * &v[1])? - (&sy * &v[0])?)? / scales.velocity_m_per_s)?)
    } else {
        None
    };
    Ok(ResidualsPlanar {
        position,
        velocity,
        heading,
        non_holonomic,
    })
}
