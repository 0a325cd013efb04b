//! Water-current states beside the 15: a vehicle that measures its velocity through the water
//! (a learned velocity on an AUV, a DVL in water track, the non-holonomic constraint of a
//! vehicle that crabs) moves over ground with that velocity plus the current, which its IMU
//! cannot sense.
//!
//! # Legend
//!
//! | symbol | meaning | here |
//! |---|---|---|
//! | c^n | water current NED [m/s], c^n = c_0 + x | [`CurrentEkf::current_n`] |
//! | c_0 | the mission's mean current: a random constant of prior second moment Sigma_0 [m^2/s^2] | [`CurrentPrior::mean_square_mps2`] |
//! | x | its slow variation: first-order Gauss-Markov per axis, sigma_x [m/s], time constant T \[s\] | [`CurrentPrior::variation_sigma_mps`], [`CurrentPrior::correlation_time_s`] |
//! | phi | e^(-dt / T), the variation's transition over a step dt | |
//! | z | a body velocity through the water: rows of C_n^b (v^n - c^n) | [`CurrentEkf::update_through_water`] |
//! | H_v, H_psi | the measurement's velocity and attitude columns over ground ([`super::measurement`]) | |
//! | H_c | its current columns: -H_v for c_0 and for x | |
//! | P_xc, P_cc | cross-covariance of the 15 with the 6 current states, and theirs | |
//!
//! # Model
//!
//! The error state is the 15 of [`super`] and 6 more, the errors of c_0 and x (estimate minus
//! truth). The current does not enter the vehicle's dynamics: the IMU senses the acceleration
//! over ground, and the 15 states propagate as before (Phi = I + A of
//! [`ErrorStateEkf::predict_with`]). c_0 is constant; x decays by phi with process noise
//! sigma_x^2 (1 - phi^2). So the joint transition is block-diagonal and P_xc propagates as
//! (I + A) P_xc diag(1, phi). A measurement of the velocity through the water predicts
//! h(v - c): with the current estimate c, the innovation is y - H_v c, the attitude columns
//! become H_psi - H_v [c x] (H_psi = C [v x] for a body velocity), and H_c = -H_v. The update
//! is the Joseph form over all 21 states. The 15-state block of the joint P is what the
//! filter reports: its position NEES includes the current's share.
//!
//! # What it can and cannot learn
//!
//! Through-water velocities alone say nothing of a constant current: the IMU gives the change
//! of the velocity over ground, the measurement that of the velocity through the water, and a
//! constant current changes neither. What ties the two is the velocity over ground the filter
//! knows from its start (a GT fix) and integrates: while that knowledge is better than the
//! prior, the filter learns the current from it and keeps it, since c_0 does not change. When
//! it knows nothing better, the current stays at its prior and the position covariance grows
//! as Sigma_0 t^2, the growth of the current's contribution to the position error. Both cases
//! are tested below.

use super::filter::{ErrorStateEkf, UpdateOutcome};
use super::hyperparams::FilterParams;
use super::measurement::{Measurement, MeasurementModel};
use super::state::{ErrorMatrix, ErrorVector, ATT, N, VEL};
use crate::error::{Error, Result};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use nav::validate::{non_negative3, positive, InvalidParameter};
use nav::{ImuSample, PoseSample};

/// Number of current states: c_0 and x, 3 each.
const K: usize = 6;
/// Number of states of the joint filter.
const J: usize = N + K;

/// The prior of the water current, as a dataset documents it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CurrentPrior {
    /// Second moment E[c_0 c_0^T] of the mean current NED [m^2/s^2] (its covariance when its
    /// mean is zero; a nonzero mean is carried as uncertainty, not as an estimate).
    pub mean_square_mps2: Matrix3<f64>,
    /// Standard deviation of the slow variation per axis NED [m/s].
    pub variation_sigma_mps: [f64; 3],
    /// Time constant of the slow variation \[s\].
    pub correlation_time_s: f64,
}

impl CurrentPrior {
    /// Checks the prior: finite, a symmetric positive semi-definite Sigma_0, non-negative
    /// sigmas, a positive time constant.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field.
    pub fn validate(self) -> Result<Self> {
        let m = self.mean_square_mps2;
        let symmetric = (m - m.transpose()).abs().max() <= 1e-12 * m.abs().max().max(1.0);
        let psd = m.symmetric_eigenvalues().iter().all(|e| *e >= -1e-12);
        if !(m.iter().all(|v| v.is_finite()) && symmetric && psd) {
            return Err(InvalidParameter::new(
                "current.mean_square_mps2",
                format!("{m:?}"),
                "a finite symmetric positive semi-definite 3x3 matrix",
            )
            .into());
        }
        non_negative3("current.variation_sigma_mps", self.variation_sigma_mps)?;
        positive("current.correlation_time_s", self.correlation_time_s)?;
        Ok(self)
    }

    /// The prior covariance of the 6 current states.
    fn covariance(&self) -> SMatrix<f64, K, K> {
        let mut p = SMatrix::<f64, K, K>::zeros();
        p.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&self.mean_square_mps2);
        for (i, s) in self.variation_sigma_mps.iter().enumerate() {
            p[(3 + i, 3 + i)] = s * s;
        }
        p
    }
}

/// The current states and their covariances.
#[derive(Clone, Copy, Debug)]
struct CurrentStates {
    prior: CurrentPrior,
    /// Estimates of c_0 and x, NED [m/s].
    estimate: SVector<f64, K>,
    p_xc: SMatrix<f64, N, K>,
    p_cc: SMatrix<f64, K, K>,
}

/// The error-state EKF of [`super`] with the water current's states beside it (see the module
/// doc), or without them: with no prior it is the 15-state filter, step for step.
#[derive(Clone, Debug)]
pub struct CurrentEkf {
    ekf: ErrorStateEkf,
    current: Option<CurrentStates>,
}

impl CurrentEkf {
    /// A filter at `initial` (taken at time `t0`) with the configured initial covariance and,
    /// for `Some(prior)`, the current at zero with the prior's covariance, uncorrelated with
    /// the rest.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for an invalid prior.
    pub fn new(
        params: FilterParams,
        initial: &PoseSample,
        t0: f64,
        prior: Option<CurrentPrior>,
    ) -> Result<Self> {
        let current = prior
            .map(|p| p.validate())
            .transpose()?
            .map(|prior| CurrentStates {
                prior,
                estimate: SVector::zeros(),
                p_xc: SMatrix::zeros(),
                p_cc: prior.covariance(),
            });
        Ok(Self {
            ekf: ErrorStateEkf::new(params, initial, t0),
            current,
        })
    }

    /// The 15-state filter: its nominal state, and the marginal covariance of its 15 states in
    /// the joint filter.
    pub fn ekf(&self) -> &ErrorStateEkf {
        &self.ekf
    }

    /// The current estimate c_0 + x NED [m/s] (`None` without current states).
    pub fn current_n(&self) -> Option<Vector3<f64>> {
        self.current
            .as_ref()
            .map(|c| c.estimate.fixed_rows::<3>(0).into_owned() + c.estimate.fixed_rows::<3>(3))
    }

    /// Propagates from rate sample `s0` to `s1`.
    ///
    /// # Errors
    /// As [`ErrorStateEkf::predict`].
    pub fn predict(&mut self, s0: &ImuSample, s1: &ImuSample) -> Result<()> {
        let Some(c) = &mut self.current else {
            return self.ekf.predict(s0, s1);
        };
        let phi = (-(s1.t - s0.t) / c.prior.correlation_time_s).exp();
        self.ekf.predict_with(s0, s1, |a| {
            c.p_xc = a.plus_identity_times(&c.p_xc);
            c.p_xc.fixed_columns_mut::<3>(3).scale_mut(phi);
        })?;
        // diag(1, phi) P_cc diag(1, phi)
        let d = SVector::<f64, K>::from_fn(|i, _| if i < 3 { 1.0 } else { phi });
        c.p_cc.component_mul_assign(&(d * d.transpose()));
        for (i, s) in c.prior.variation_sigma_mps.iter().enumerate() {
            c.p_cc[(3 + i, 3 + i)] += s * s * (1.0 - phi * phi);
        }
        let mut x = c.estimate.fixed_rows_mut::<3>(3);
        x *= phi;
        Ok(())
    }

    /// Updates with a measurement of the velocity through the water (a model whose H has
    /// velocity and attitude columns only, such as [`super::BodyVelocity`],
    /// [`super::NonHolonomic`] or [`super::ForwardSpeed`]); `gate` as
    /// [`ErrorStateEkf::update`]. Without current states it is that update.
    ///
    /// # Errors
    /// [`Error::NotPositiveDefinite`] when S or the updated P has no Cholesky factor.
    pub fn update_through_water<const M: usize>(
        &mut self,
        model: &impl MeasurementModel<M>,
        gate: Option<f64>,
    ) -> Result<UpdateOutcome> {
        let m = model.linearize(self.ekf.nominal());
        let Some(c) = &mut self.current else {
            return self.ekf.update_with(&m, gate);
        };
        let t = self.ekf.t();
        let (p_joint, h, y) = joint(&self.ekf, c, &m);
        let pht: SMatrix<f64, J, M> = p_joint * h.transpose();
        let s = h * pht + m.r;
        let chol = s.cholesky().ok_or_else(|| Error::NotPositiveDefinite {
            matrix: "innovation covariance S".into(),
            t,
        })?;
        let nis = y.dot(&chol.solve(&y));
        if gate.is_some_and(|g| nis > g) {
            return Ok(UpdateOutcome {
                nis,
                accepted: false,
            });
        }
        let k: SMatrix<f64, J, M> = chol.solve(&pht.transpose()).transpose();
        let dx = k * y;
        let i_kh = SMatrix::<f64, J, J>::identity() - k * h;
        let p = i_kh * p_joint * i_kh.transpose() + k * m.r * k.transpose();
        let p = (p + p.transpose()) * 0.5;
        let dx15: ErrorVector = dx.fixed_rows::<N>(0).into_owned();
        let p15: ErrorMatrix = p.fixed_view::<N, N>(0, 0).into_owned();
        self.ekf.apply_update(&dx15, p15)?;
        c.estimate -= dx.fixed_rows::<K>(N);
        c.p_xc = p.fixed_view::<N, K>(0, N).into_owned();
        c.p_cc = p.fixed_view::<K, K>(N, N).into_owned();
        Ok(UpdateOutcome {
            nis,
            accepted: true,
        })
    }
}

/// The joint covariance, the joint H and the innovation of a through-water measurement `m`
/// linearised over ground (see the module doc).
fn joint<const M: usize>(
    ekf: &ErrorStateEkf,
    c: &CurrentStates,
    m: &Measurement<M>,
) -> (SMatrix<f64, J, J>, SMatrix<f64, M, J>, SVector<f64, M>) {
    let mut p = SMatrix::<f64, J, J>::zeros();
    p.fixed_view_mut::<N, N>(0, 0).copy_from(ekf.covariance());
    p.fixed_view_mut::<N, K>(0, N).copy_from(&c.p_xc);
    p.fixed_view_mut::<K, N>(N, 0)
        .copy_from(&c.p_xc.transpose());
    p.fixed_view_mut::<K, K>(N, N).copy_from(&c.p_cc);
    let current = c.estimate.fixed_rows::<3>(0) + c.estimate.fixed_rows::<3>(3);
    let h_v = m.h.fixed_columns::<3>(VEL).into_owned();
    let mut h = SMatrix::<f64, M, J>::zeros();
    h.fixed_columns_mut::<N>(0).copy_from(&m.h);
    let h_att = m.h.fixed_columns::<3>(ATT) - h_v * current.cross_matrix();
    h.fixed_columns_mut::<3>(ATT).copy_from(&h_att);
    h.fixed_columns_mut::<3>(N).copy_from(&(-h_v));
    h.fixed_columns_mut::<3>(N + 3).copy_from(&(-h_v));
    let y = m.innovation - h_v * current;
    (p, h, y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ekf::hyperparams::InitialSpec;
    use crate::ekf::measurement::BodyVelocity;
    use crate::ins::MechanizationKind;
    use nav::{Euler, Geodetic, Vec3};

    /// A vehicle heading north at 1 m/s through the water, in a current of 0.2 m/s towards
    /// the east, for `duration_s` at 10 Hz; an exact IMU; a through-water body velocity of
    /// 5 cm/s noise-free every second. Returns the filter and its truth at the end.
    fn crabbing(
        initial_velocity_sigma_mps: f64,
        prior: Option<CurrentPrior>,
        duration_s: f64,
    ) -> (CurrentEkf, PoseSample) {
        let v_ground = Vec3::new(1.0, 0.2, 0.0);
        let attitude = Euler::new(0.0, 0.0, 0.0).to_rotation();
        let pose = |t: f64| PoseSample {
            t,
            p_n: Vec3::from_vector(v_ground.vector() * t),
            v_n: v_ground,
            c_b_n: attitude,
            geodetic: None,
        };
        // a tactical-grade IMU, so that the current dominates the position error
        let initial = InitialSpec {
            velocity_mps: initial_velocity_sigma_mps,
            accel_bias_mg: 0.1,
            gyro_bias_deg_per_h: 1.0,
            ..InitialSpec::default()
        };
        let noise = crate::ekf::hyperparams::NoiseSpec {
            accel_noise_density_ug_per_sqrt_hz: 50.0,
            gyro_noise_density_deg_per_s_per_sqrt_hz: 0.002,
            accel_bias_instability_mg: 0.01,
            gyro_bias_instability_deg_per_h: 0.5,
            bias_correlation_time_s: 100.0,
        };
        let params = crate::ekf::FilterSpec {
            initial,
            noise,
            ..Default::default()
        }
        .validate("test")
        .unwrap()
        .with_mechanization(MechanizationKind::Flat);
        let mut f = CurrentEkf::new(params, &pose(0.0), 0.0, prior).unwrap();
        let g = nav::earth::normal_gravity(Geodetic::haifa().lat, 0.0);
        let s = |t: f64| ImuSample {
            t,
            f_b: Vec3::new(0.0, 0.0, -g),
            w_b: Vec3::zeros(),
        };
        let dt = 0.1;
        let steps = (duration_s / dt).round() as usize;
        let z = BodyVelocity {
            v_b: Vector3::new(1.0, 0.0, 0.0),
            r: Matrix3::identity() * 0.05f64.powi(2),
        };
        for k in 0..steps {
            f.predict(&s(k as f64 * dt), &s((k + 1) as f64 * dt))
                .unwrap();
            if (k + 1) % 10 == 0 {
                f.update_through_water(&z, None).unwrap();
            }
        }
        (f, pose(steps as f64 * dt))
    }

    fn prior() -> CurrentPrior {
        CurrentPrior {
            mean_square_mps2: Matrix3::from_diagonal(&Vector3::new(0.015, 0.015, 0.0)),
            variation_sigma_mps: [0.02, 0.02, 0.0],
            correlation_time_s: 600.0,
        }
    }

    fn east_error_and_nees(f: &CurrentEkf, truth: &PoseSample) -> (f64, f64) {
        let e = f.ekf().error_against(truth, None);
        (e[1], f.ekf().nees_position(truth).unwrap())
    }

    #[test]
    fn a_known_start_velocity_teaches_the_filter_the_current() {
        let (plain, truth) = crabbing(0.01, None, 300.0);
        let (with, _) = crabbing(0.01, Some(prior()), 300.0);
        let (plain_err, plain_nees) = east_error_and_nees(&plain, &truth);
        let (with_err, with_nees) = east_error_and_nees(&with, &truth);
        // the plain filter follows the through-water velocity and drifts with the current
        assert!(plain_err.abs() > 40.0, "{plain_err}");
        assert!(plain_nees > 100.0, "{plain_nees}");
        // the current filter learnt 0.2 m/s east from the start velocity and kept it
        let c = with.current_n().unwrap();
        assert!((c.y - 0.2).abs() < 0.02, "{c:?}");
        assert!(with_err.abs() < 5.0, "{with_err}");
        assert!(with_nees < 11.3, "{with_nees}"); // chi2(3) 99 %
    }

    #[test]
    fn an_unknown_current_grows_the_position_covariance_with_its_prior() {
        // a start velocity known to 1 m/s: nothing to learn the current from
        let (with, truth) = crabbing(1.0, Some(prior()), 300.0);
        let (err, nees) = east_error_and_nees(&with, &truth);
        assert!(err.abs() > 40.0, "{err}");
        let var_east = with.ekf().covariance()[(1, 1)];
        // the mean current's share alone: 0.015 (300 s)^2
        assert!(var_east > 0.8 * 0.015 * 300.0f64.powi(2), "{var_east}");
        assert!(nees < 11.3, "{nees}");
        let (plain, _) = crabbing(1.0, None, 300.0);
        assert!(east_error_and_nees(&plain, &truth).1 > 100.0);
    }

    #[test]
    fn without_a_prior_it_is_the_15_state_filter() {
        let (f, truth) = crabbing(0.01, None, 20.0);
        let mut plain = ErrorStateEkf::new(
            *f.ekf().params(),
            &{
                let mut p = truth;
                p.t = 0.0;
                p.p_n = Vec3::zeros();
                p
            },
            0.0,
        );
        let g = nav::earth::normal_gravity(Geodetic::haifa().lat, 0.0);
        let s = |t: f64| ImuSample {
            t,
            f_b: Vec3::new(0.0, 0.0, -g),
            w_b: Vec3::zeros(),
        };
        let z = BodyVelocity {
            v_b: Vector3::new(1.0, 0.0, 0.0),
            r: Matrix3::identity() * 0.05f64.powi(2),
        };
        for k in 0..200 {
            plain
                .predict(&s(k as f64 * 0.1), &s((k + 1) as f64 * 0.1))
                .unwrap();
            if (k + 1) % 10 == 0 {
                plain.update(&z, None).unwrap();
            }
        }
        assert_eq!(plain.covariance(), f.ekf().covariance());
        assert_eq!(plain.pose().p_n, f.ekf().pose().p_n);
        assert!(f.current_n().is_none());
    }

    #[test]
    fn a_bad_prior_names_its_field() {
        let mut p = prior();
        p.correlation_time_s = 0.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("current.correlation_time_s"), "{e}");
        let mut p = prior();
        p.mean_square_mps2[(0, 0)] = -1.0;
        let e = p.validate().unwrap_err().to_string();
        assert!(e.contains("mean_square_mps2"), "{e}");
    }
}
