//! The error-state EKF: predict on the strapdown mechanization, update with any
//! [`MeasurementModel`], Joseph-form covariance, closed-loop correction and reset.

use super::blocks::BlockMatrix;
use super::consistency::{chi_square_quantile, nees};
use super::hyperparams::FilterParams;
use super::measurement::{Measurement, MeasurementModel};
use super::observability::{constrain_yaw, yaw_direction};
use super::propagation::{process_noise, system_blocks, transition_blocks};
use super::state::{ErrorMatrix, ErrorVector, Nominal, ATT, BA, BG, N, POS, VEL};
use crate::error::{Error, Result};
use nalgebra::{SMatrix, Vector3};
use nav::{CompensatedIncrement, ImuSample, PoseSample, Vec3};

/// Which 3-column blocks of H have a nonzero entry.
fn nonzero_column_blocks<const M: usize>(h: &SMatrix<f64, M, N>) -> [bool; N / 3] {
    std::array::from_fn(|b| h.fixed_columns::<3>(3 * b).iter().any(|v| *v != 0.0))
}

/// X H^T through the nonzero column blocks of H only.
fn times_ht<const M: usize>(
    x: &ErrorMatrix,
    h: &SMatrix<f64, M, N>,
    blocks: &[bool; N / 3],
) -> SMatrix<f64, N, M> {
    let mut out = SMatrix::<f64, N, M>::zeros();
    for (b, _) in blocks.iter().enumerate().filter(|(_, nz)| **nz) {
        out += x.fixed_columns::<3>(3 * b) * h.fixed_columns::<3>(3 * b).transpose();
    }
    out
}

/// P -= U V^T for N x M factors (a rank-M update written as plain loops, which the compiler
/// vectorises better than the generic product for these shapes).
fn subtract_outer<const M: usize>(
    p: &mut ErrorMatrix,
    u: &SMatrix<f64, N, M>,
    v: &SMatrix<f64, N, M>,
) {
    for j in 0..N {
        for m in 0..M {
            let vj = v[(j, m)];
            for i in 0..N {
                p[(i, j)] -= u[(i, m)] * vj;
            }
        }
    }
}

/// Replaces P by (P + P^T) / 2 in place.
fn symmetrize(p: &mut ErrorMatrix) {
    for i in 0..N {
        for j in (i + 1)..N {
            let v = 0.5 * (p[(i, j)] + p[(j, i)]);
            p[(i, j)] = v;
            p[(j, i)] = v;
        }
    }
}

/// Whether a symmetric P has a Cholesky factor: an in-place LL^T on a stack copy (rows as
/// arrays, so the inner products are slice dot products), stopping at the first non-positive
/// pivot.
fn is_positive_definite(p: &ErrorMatrix) -> bool {
    let mut l = [[0.0f64; N]; N];
    for (i, row) in l.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate().take(i + 1) {
            *v = p[(i, j)];
        }
    }
    for j in 0..N {
        let (row_j, below) = l[j..]
            .split_first_mut()
            .unwrap_or_else(|| unreachable!("j < N"));
        let d = row_j[j] - dot(&row_j[..j], &row_j[..j]);
        // also false for NaN
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let d = d.sqrt();
        row_j[j] = d;
        for row_i in below.iter_mut() {
            row_i[j] = (row_i[j] - dot(&row_i[..j], &row_j[..j])) / d;
        }
    }
    true
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// What one update did.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdateOutcome {
    /// Normalised innovation squared y^T S^-1 y.
    pub nis: f64,
    /// False when the NIS gate rejected the measurement (no correction applied).
    pub accepted: bool,
}

/// A filter's position against a reference: the error (estimate minus reference), the
/// covariance it is judged by (P plus the reference's noise) and the NEES of the one by the
/// other.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PositionCheck {
    /// NEES (3 dof).
    pub nees: f64,
    /// Position error north, east, down \[m\].
    pub error_m: Vector3<f64>,
    /// Its covariance [m^2].
    pub covariance_m2: nalgebra::Matrix3<f64>,
}

/// A 15-state error-state extended Kalman filter (see the module doc of [`super`]).
#[derive(Clone, Debug)]
pub struct ErrorStateEkf {
    params: FilterParams,
    nominal: Nominal,
    p: ErrorMatrix,
    /// With the observability constraint: the velocity v_ref at which the yaw direction the
    /// updates must leave unobserved is defined (the last prediction's end, before updates).
    yaw_reference_v: Option<Vector3<f64>>,
}

impl ErrorStateEkf {
    /// A filter at `initial` (taken at time `t0`) with the configured initial covariance.
    pub fn new(params: FilterParams, initial: &PoseSample, t0: f64) -> Self {
        let s = params.initial_sigma();
        let mut diag = ErrorVector::zeros();
        for i in 0..3 {
            diag[POS + i] = s.position().powi(2);
            diag[VEL + i] = s.velocity().powi(2);
            diag[BA + i] = s.accel_bias().powi(2);
            diag[BG + i] = s.gyro_bias().powi(2);
        }
        diag[ATT] = s.tilt().powi(2);
        diag[ATT + 1] = s.tilt().powi(2);
        diag[ATT + 2] = s.yaw().powi(2);
        let nominal = Nominal::new(params.mechanization(), initial, t0, params.origin());
        Self {
            yaw_reference_v: params
                .observability_constrained()
                .then(|| nominal.v_n().vector()),
            nominal,
            params,
            p: ErrorMatrix::from_diagonal(&diag),
        }
    }

    /// The filter parameters.
    pub fn params(&self) -> &FilterParams {
        &self.params
    }

    /// The nominal state.
    pub fn nominal(&self) -> &Nominal {
        &self.nominal
    }

    /// The error covariance P.
    pub fn covariance(&self) -> &ErrorMatrix {
        &self.p
    }

    /// Replaces P (e.g. to start from a known covariance in tests).
    pub fn set_covariance(&mut self, p: ErrorMatrix) {
        self.p = p;
    }

    /// The current estimate as a pose.
    pub fn pose(&self) -> PoseSample {
        self.nominal.pose()
    }

    /// Time of the estimate \[s\].
    pub fn t(&self) -> f64 {
        self.nominal.t()
    }

    /// Propagates from rate sample `s0` to `s1` (the estimated biases are removed first).
    ///
    /// # Errors
    /// [`Error::NonFinite`] when the nominal state or P becomes non-finite.
    pub fn predict(&mut self, s0: &ImuSample, s1: &ImuSample) -> Result<()> {
        self.predict_with(s0, s1, |_| {})
    }

    /// [`Self::predict`], handing the step's transition A = Phi - I to `on_transition` (for
    /// states carried beside the 15, whose cross-covariance with them propagates as
    /// (I + A) P_xc).
    ///
    /// # Errors
    /// [`Error::NonFinite`] when the nominal state or P becomes non-finite.
    pub fn predict_with(
        &mut self,
        s0: &ImuSample,
        s1: &ImuSample,
        on_transition: impl FnOnce(&BlockMatrix),
    ) -> Result<()> {
        let correct = |s: &ImuSample| ImuSample {
            t: s.t,
            f_b: Vec3::from_vector(s.f_b.vector() - self.nominal.accel_bias),
            w_b: Vec3::from_vector(s.w_b.vector() - self.nominal.gyro_bias),
        };
        let inc = CompensatedIncrement::from_rates(&correct(s0), &correct(s1));
        self.step(&inc, on_transition)
    }

    /// Propagates over one bias-corrected compensated increment.
    ///
    /// # Errors
    /// [`Error::NonFinite`] when the nominal state or P becomes non-finite.
    pub fn predict_increment(&mut self, inc: &CompensatedIncrement) -> Result<()> {
        self.step(inc, |_| {})
    }

    #[inline(always)]
    fn step(
        &mut self,
        inc: &CompensatedIncrement,
        on_transition: impl FnOnce(&BlockMatrix),
    ) -> Result<()> {
        let dt = inc.dt;
        // navigation-frame specific force over the step, resolved with the start attitude
        let f_n: Vector3<f64> = (self.nominal.c_b_n() * inc.dv).vector() / dt;
        let f = system_blocks(&self.nominal, &f_n);
        let order = self.params.discretisation_order();
        let a = transition_blocks(&f, dt, order);
        let q = process_noise(&self.params, &a, dt, order);
        self.nominal.step(inc);
        if self.yaw_reference_v.is_some() {
            // its own path: with the constraint's branch inline, the unconstrained step took
            // about twice its time at the same instruction count (measured on 12k steps)
            return self.constrained_covariance_step(a, &q, inc.t, on_transition);
        }
        self.p = a.sandwich(&self.p) + q;
        self.check_propagated(inc.t)?;
        on_transition(&a);
        Ok(())
    }

    /// The covariance step with the observability constraint (see the module doc of
    /// [`super`]): A constrained, then P = (I + A) P (I + A)^T + Q.
    #[inline(never)]
    fn constrained_covariance_step(
        &mut self,
        mut a: BlockMatrix,
        q: &ErrorMatrix,
        t: f64,
        on_transition: impl FnOnce(&BlockMatrix),
    ) -> Result<()> {
        if let Some(v_ref) = &mut self.yaw_reference_v {
            let v_end = self.nominal.v_n().vector();
            constrain_yaw(&mut a, v_ref, &v_end);
            *v_ref = v_end;
        }
        self.p = a.sandwich(&self.p) + q;
        self.check_propagated(t)?;
        on_transition(&a);
        Ok(())
    }

    /// [`Error::NonFinite`] unless the nominal velocity and P stayed finite.
    #[inline(always)]
    fn check_propagated(&self, t: f64) -> Result<()> {
        if !(self.nominal.v_n().is_finite() && self.p[(0, 0)].is_finite()) {
            return Err(Error::NonFinite {
                what: "EKF state after prediction".into(),
                t,
            });
        }
        Ok(())
    }

    /// Updates with a measurement model; `gate` is a NIS threshold above which the measurement
    /// is rejected.
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when S or the updated P has no Cholesky factor.
    pub fn update<const M: usize>(
        &mut self,
        model: &impl MeasurementModel<M>,
        gate: Option<f64>,
    ) -> Result<UpdateOutcome> {
        let m = model.linearize(&self.nominal);
        self.update_with(&m, gate)
    }

    /// Updates with an already linearised measurement (Joseph form, P symmetrised, then the
    /// nominal state is corrected and the error state reset to zero).
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when S or the updated P has no Cholesky factor.
    pub fn update_with<const M: usize>(
        &mut self,
        m: &Measurement<M>,
        gate: Option<f64>,
    ) -> Result<UpdateOutcome> {
        if let Some(v_ref) = &self.yaw_reference_v {
            let projected = m.without_direction(&yaw_direction(v_ref));
            return self.update_unprojected(&projected, gate);
        }
        self.update_unprojected(m, gate)
    }

    /// [`Self::update_with`] with H as given.
    #[inline(always)]
    fn update_unprojected<const M: usize>(
        &mut self,
        m: &Measurement<M>,
        gate: Option<f64>,
    ) -> Result<UpdateOutcome> {
        let t = self.t();
        let blocks = nonzero_column_blocks(&m.h);
        let pht: SMatrix<f64, N, M> = times_ht(&self.p, &m.h, &blocks);
        let s = m.h * pht + m.r;
        let chol = s.cholesky().ok_or_else(|| Error::NotPositiveDefinite {
            matrix: "innovation covariance S".into(),
            t,
        })?;
        let nis = m.innovation.dot(&chol.solve(&m.innovation));
        if gate.is_some_and(|g| nis > g) {
            return Ok(UpdateOutcome {
                nis,
                accepted: false,
            });
        }
        // K = P H^T S^-1, through the Cholesky factor: K^T = S^-1 (P H^T)^T
        let k: SMatrix<f64, N, M> = chol.solve(&pht.transpose()).transpose();
        let dx: ErrorVector = k * m.innovation;
        // Joseph form with the rank-M structure, in place: A = (I - K H) P = P - K (P H^T)^T,
        // P+ = A (I - K H)^T + K R K^T = A - (A H^T) K^T + K R K^T
        subtract_outer(&mut self.p, &k, &pht);
        let ah: SMatrix<f64, N, M> = times_ht(&self.p, &m.h, &blocks);
        subtract_outer(&mut self.p, &ah, &k);
        let rk: SMatrix<f64, N, M> = k * m.r.transpose();
        subtract_outer(&mut self.p, &(-k), &rk);
        symmetrize(&mut self.p);
        if !is_positive_definite(&self.p) {
            return Err(Error::NotPositiveDefinite {
                matrix: "error covariance P after update".into(),
                t,
            });
        }
        self.nominal.correct(&dx);
        Ok(UpdateOutcome {
            nis,
            accepted: true,
        })
    }

    /// Applies an update computed outside (by a filter that carries more states than these
    /// 15, [`super::current`]): P becomes `p` (symmetrised), then the nominal state is
    /// corrected by `dx` and the error state reset.
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when `p` has no Cholesky factor (nothing is changed).
    pub fn apply_update(&mut self, dx: &ErrorVector, mut p: ErrorMatrix) -> Result<()> {
        symmetrize(&mut p);
        if !is_positive_definite(&p) {
            return Err(Error::NotPositiveDefinite {
                matrix: "error covariance P after update".into(),
                t: self.t(),
            });
        }
        self.p = p;
        self.nominal.correct(dx);
        // an update of states beside the 15 is not projected: the next step starts afresh
        if let Some(v_ref) = &mut self.yaw_reference_v {
            *v_ref = self.nominal.v_n().vector();
        }
        Ok(())
    }

    /// The NIS gate for probability `p` and dimension `M`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for p outside (0, 1).
    pub fn gate<const M: usize>(p: f64) -> Result<f64> {
        chi_square_quantile(M as f64, p)
    }

    /// The estimation error against a truth pose (estimate minus truth), with the true biases
    /// when known (else the bias entries are zero).
    pub fn error_against(
        &self,
        truth: &PoseSample,
        true_biases: Option<(Vector3<f64>, Vector3<f64>)>,
    ) -> ErrorVector {
        self.nominal.error_against(truth, true_biases)
    }

    /// NEES of position (3 dof) against a truth pose.
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when that block of P is not positive definite.
    pub fn nees_position(&self, truth: &PoseSample) -> Result<f64> {
        let e = self.error_against(truth, None);
        nees(
            &e.fixed_rows::<3>(POS).into_owned(),
            &self.p.fixed_view::<3, 3>(POS, POS).into_owned(),
            self.t(),
        )
    }

    /// NEES of position (3 dof) against a reference pose that has its own noise, of variances
    /// `reference_var` north, east, down [m^2] (an RTK fix, say): the error is compared with
    /// P plus that noise, the covariance of estimate minus reference.
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when that sum is not positive definite.
    pub fn nees_position_against(
        &self,
        reference: &PoseSample,
        reference_var: [f64; 3],
    ) -> Result<f64> {
        self.position_check_against(reference, reference_var)
            .map(|c| c.nees)
    }

    /// [`Self::nees_position_against`] with the error and the covariance it was judged by.
    ///
    /// # Errors
    /// As [`Self::nees_position_against`].
    pub fn position_check_against(
        &self,
        reference: &PoseSample,
        reference_var: [f64; 3],
    ) -> Result<PositionCheck> {
        let e = self
            .error_against(reference, None)
            .fixed_rows::<3>(POS)
            .into_owned();
        let mut c = self.p.fixed_view::<3, 3>(POS, POS).into_owned();
        for (i, v) in reference_var.iter().enumerate() {
            c[(i, i)] += v;
        }
        Ok(PositionCheck {
            nees: nees(&e, &c, self.t())?,
            error_m: e,
            covariance_m2: c,
        })
    }

    /// NEES of position, velocity and attitude (9 dof) against a truth pose.
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when that block of P is not positive definite.
    pub fn nees_navigation(&self, truth: &PoseSample) -> Result<f64> {
        let e = self.error_against(truth, None);
        nees(
            &e.fixed_rows::<9>(POS).into_owned(),
            &self.p.fixed_view::<9, 9>(POS, POS).into_owned(),
            self.t(),
        )
    }

    /// NEES of the whole 15-state error against a truth pose and the true biases.
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when P is not positive definite.
    pub fn nees_full(
        &self,
        truth: &PoseSample,
        true_biases: (Vector3<f64>, Vector3<f64>),
    ) -> Result<f64> {
        nees(
            &self.error_against(truth, Some(true_biases)),
            &self.p,
            self.t(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ekf::measurement::{PositionMeasurement, ZeroVelocity};
    use nalgebra::Matrix3;
    use nav::{Euler, Geodetic};

    fn level_at_rest() -> PoseSample {
        PoseSample {
            t: 0.0,
            p_n: Vec3::zeros(),
            v_n: Vec3::zeros(),
            c_b_n: Euler::new(0.0, 0.0, 0.3).to_rotation(),
            geodetic: None,
        }
    }

    fn flat_params() -> FilterParams {
        FilterParams::default().with_mechanization(crate::ins::MechanizationKind::Flat)
    }

    #[test]
    fn position_fix_shrinks_the_position_variance_as_the_scalar_formula() {
        let mut ekf = ErrorStateEkf::new(flat_params(), &level_at_rest(), 0.0);
        let p0 = ekf.covariance()[(0, 0)];
        let r = 0.02f64.powi(2);
        let fix = PositionMeasurement {
            p_n: Vec3::new(0.01, 0.0, 0.0),
            r: Matrix3::identity() * r,
        };
        let out = ekf.update(&fix, None).unwrap();
        assert!(out.accepted);
        // independent scalar update: P+ = P R / (P + R); x+ = P / (P + R) z
        let expected = p0 * r / (p0 + r);
        assert!((ekf.covariance()[(0, 0)] - expected).abs() < 1e-15);
        let gain = p0 / (p0 + r);
        assert!((ekf.pose().p_n.x() - gain * 0.01).abs() < 1e-12);
        // NIS of the scalar innovation 0.01 with S = p0 + r
        assert!((out.nis - 0.01f64.powi(2) / (p0 + r)).abs() < 1e-9);
    }

    #[test]
    fn gate_rejects_an_outlier_without_touching_the_state() {
        let mut ekf = ErrorStateEkf::new(flat_params(), &level_at_rest(), 0.0);
        let before = ekf.covariance().clone_owned();
        let fix = PositionMeasurement {
            p_n: Vec3::new(100.0, 0.0, 0.0),
            r: Matrix3::identity() * 1e-4,
        };
        let gate = ErrorStateEkf::gate::<3>(0.999).unwrap();
        let out = ekf.update(&fix, Some(gate)).unwrap();
        assert!(!out.accepted);
        assert_eq!(ekf.covariance(), &before);
        assert_eq!(ekf.pose().p_n, Vec3::zeros());
    }

    #[test]
    fn non_positive_definite_s_is_a_named_error_with_time() {
        let mut ekf = ErrorStateEkf::new(flat_params(), &level_at_rest(), 2.5);
        ekf.set_covariance(ErrorMatrix::zeros());
        let fix = ZeroVelocity { sigma: 0.0 };
        let err = ekf.update(&fix, None).unwrap_err();
        match err {
            Error::NotPositiveDefinite { t, ref matrix } => {
                assert_eq!(t, 2.5);
                assert!(matrix.contains('S'));
            }
            other => panic!("{other}"),
        }
    }

    #[test]
    fn positive_definiteness_check_agrees_with_nalgebra_cholesky() {
        let pd = ErrorMatrix::from_fn(|i, j| {
            if i == j {
                2.0
            } else {
                0.5 / (1.0 + (i + j) as f64)
            }
        });
        assert!(is_positive_definite(&pd));
        assert!(pd.cholesky().is_some());
        let mut indefinite = pd;
        indefinite[(7, 7)] = -0.1;
        assert!(!is_positive_definite(&indefinite));
        assert!(indefinite.cholesky().is_none());
        let mut singular = pd;
        singular.row_mut(3).fill(0.0);
        singular.column_mut(3).fill(0.0);
        assert!(!is_positive_definite(&singular));
    }

    #[test]
    fn static_prediction_grows_velocity_variance_by_the_noise_density() {
        let mut ekf = ErrorStateEkf::new(flat_params(), &level_at_rest(), 0.0);
        let g = nav::earth::normal_gravity(Geodetic::haifa().lat, 0.0);
        let s = |t: f64| ImuSample {
            t,
            f_b: Vec3::new(0.0, 0.0, -g),
            w_b: Vec3::zeros(),
        };
        let p0 = ekf.covariance()[(VEL + 2, VEL + 2)];
        let dt = 0.01;
        for k in 0..100 {
            ekf.predict(&s(k as f64 * dt), &s((k + 1) as f64 * dt))
                .unwrap();
        }
        // the vertical velocity sees accel noise and the accel-bias variance:
        // P = P0 + N_a^2 t + sigma_ba^2 t^2 (+ tiny bias random walk)
        let pr = ekf.params();
        let t = 1.0;
        let expected = p0
            + pr.accel_noise_density().powi(2) * t
            + pr.initial_sigma().accel_bias().powi(2) * t * t;
        let got = ekf.covariance()[(VEL + 2, VEL + 2)];
        assert!((got / expected - 1.0).abs() < 1e-3, "{got} vs {expected}");
        // the nominal stays at rest
        assert!(ekf.pose().p_n.norm() < 1e-9);
    }
}
