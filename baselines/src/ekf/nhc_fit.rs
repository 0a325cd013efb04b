//! The NHC's pseudo-measurement noise fitted on training runs by covariance matching of its
//! innovations.
//!
//! # Legend
//!
//! | symbol | meaning |
//! |---|---|
//! | y_c | innovation of NHC component c (lateral, vertical) at one update [m/s] |
//! | (H P H^T)_c | the part of its variance the filter's state predicts [m^2/s^2] |
//! | r_c | the fitted variance of the constraint's violation [m^2/s^2] |
//! | T_c | the innovations' integrated autocorrelation time \[s\] ([`super::autocorrelation`]) |
//!
//! # Method
//!
//! A wheeled vehicle's lateral and vertical body velocity is not zero: tyres slip, the body
//! rolls and pitches on its suspension, the IMU is not at the axle or not aligned with it. The
//! NHC's sigma is the size of that violation, a property of the vehicle, its mounting and its
//! surface, which no datasheet gives. In a consistent filter the innovation covariance is
//! E[y y^T] = H P H^T + R (Mehra, *On the identification of variances and adaptive Kalman
//! filtering*, IEEE TAC 15, 1970; applied to INS by Mohamed and Schwarz, *Adaptive Kalman
//! filtering for INS/GPS*, Journal of Geodesy 73, 1999), so on the training runs, filtered with
//! the configured sigmas,
//!
//!   r_c = max(floor^2, mean(y_c^2) - mean((H P H^T)_c)).
//!
//! One step, not a fixed point: iterated, the estimate diverges on a vehicle whose violation
//! is large and systematic (the real RC car: a looser NHC lets the filter drift, the drift
//! enlarges the innovations, and the sigma grows without bound; measured, 75 m/s after three
//! steps). T_c is reported, not applied: with the equivalent white noise of a persistent
//! violation (r_c max(1, T_c / dt)) the NHC loses most of its information and the position
//! error of the real logs grew by orders of magnitude. With the observability constraint
//! ([`super::ErrorStateEkf`]) the filter's heading variance is honest, and a slip that
//! persists for seconds is partly taken up as heading error: (H P H^T)_c grows and the fitted
//! sigma falls (this module's test vehicle, a 0.071 m/s RMS slip: 0.034 m/s with the
//! constraint, 0.041 m/s without; configured NIS 2.8 against 4.1). docs/physics.md section 5 has the measurements.

use super::autocorrelation::integrated_correlation;
use super::hyperparams::EkfNhcParams;
use super::navigator::EkfNhc;
use crate::error::Result;
use nav::{ImuSample, PoseSample};

/// Floor of a fitted sigma [m/s]: below it, the violation is below what a MEMS velocity
/// integral resolves over an update interval, and R would only make the filter stiff.
pub const MIN_SIGMA_MPS: f64 = 1e-3;

/// What the fit found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NhcNoiseFit {
    /// The fitted sigmas, lateral and vertical, sqrt(r_c) [m/s].
    pub sigma_mps: [f64; 2],
    /// The innovations' integrated autocorrelation time with the configured sigmas \[s\].
    pub correlation_time_s: [f64; 2],
    /// NHC updates on the training runs.
    pub updates: usize,
    /// Mean NIS of those updates (2 dof) with the configured sigmas.
    pub configured_nis: f64,
    /// Mean NIS (2 dof) on the training runs with the fitted sigmas.
    pub fitted_nis: f64,
}

/// One filter pass over `runs`: the innovations of every run, and the mean NIS.
fn innovations(
    params: &EkfNhcParams,
    runs: &[(&[ImuSample], &PoseSample)],
) -> Result<(Vec<Vec<super::NhcInnovation>>, f64)> {
    let mut out = Vec::with_capacity(runs.len());
    let (mut nis, mut n) = (0.0, 0usize);
    for (imu, initial) in runs {
        let mut filter = EkfNhc::new(*params);
        filter.run_observed(imu, initial, |_, _| Ok(()))?;
        nis += filter.nhc_nis().sum::<f64>();
        n += filter.nhc_nis().len();
        out.push(filter.nhc_innovations().to_vec());
    }
    Ok((out, nis / n.max(1) as f64))
}

/// Fits the NHC sigmas of `params` on `runs` (IMU and initial pose of each training run) and
/// returns the parameters with them, beside what the fit found; `params` unchanged (and
/// `None`) when the runs hold no NHC update.
///
/// # Errors
/// A run the filter cannot navigate.
pub fn fit_nhc_noise(
    params: &EkfNhcParams,
    runs: &[(&[ImuSample], &PoseSample)],
) -> Result<(EkfNhcParams, Option<NhcNoiseFit>)> {
    let (runs_innovations, configured_nis) = innovations(params, runs)?;
    let all: Vec<&super::NhcInnovation> = runs_innovations.iter().flatten().collect();
    if all.is_empty() {
        return Ok((*params, None));
    }
    let n = all.len() as f64;
    let sigma: [f64; 2] = std::array::from_fn(|c| {
        let r = all.iter().map(|u| u.y[c] * u.y[c] - u.hph[c]).sum::<f64>() / n;
        r.max(MIN_SIGMA_MPS * MIN_SIGMA_MPS).sqrt()
    });
    let mut spacing: Vec<f64> = runs_innovations
        .iter()
        .flat_map(|r| r.windows(2).map(|w| w[1].t - w[0].t))
        .collect();
    spacing.sort_by(f64::total_cmp);
    let dt = spacing.get(spacing.len() / 2).copied().unwrap_or(0.0);
    let series: Vec<Vec<[f64; 2]>> = runs_innovations
        .iter()
        .map(|r| r.iter().map(|u| u.y).collect())
        .collect();
    let fitted = params.with_nhc_sigmas(sigma[0], sigma[1])?;
    let (_, fitted_nis) = innovations(&fitted, runs)?;
    Ok((
        fitted,
        Some(NhcNoiseFit {
            sigma_mps: sigma,
            correlation_time_s: std::array::from_fn(|c| {
                dt * integrated_correlation(&series, c, 0.0)
            }),
            updates: all.len(),
            configured_nis,
            fitted_nis,
        }),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::{Euler, Vec3};

    /// A vehicle driving north at 1 m/s, heading fixed, its body sliding sideways at
    /// `slip` sin(w t) m/s (w = 0.5 rad/s): the IMU senses the lateral acceleration, and the
    /// NHC's violation has the RMS slip / sqrt(2). 120 s at 100 Hz, no sensor noise.
    fn sliding(slip: f64) -> (Vec<ImuSample>, PoseSample) {
        let (rate, w) = (100.0, 0.5);
        let g = nav::earth::gravity_n(&nav::earth::Geodetic {
            lat: 32.8_f64.to_radians(),
            lon: 35.0_f64.to_radians(),
            height: 0.0,
        })
        .vector()
        .z;
        let imu = (0..12_000)
            .map(|k| {
                let t = k as f64 / rate;
                ImuSample {
                    t,
                    f_b: Vec3::new(0.0, slip * w * (w * t).cos(), -g),
                    w_b: Vec3::new(0.0, 0.0, 0.0),
                }
            })
            .collect();
        let initial = PoseSample {
            t: 0.0,
            p_n: Vec3::new(0.0, 0.0, 0.0),
            v_n: Vec3::new(1.0, 0.0, 0.0),
            c_b_n: Euler::new(0.0, 0.0, 0.0).to_rotation(),
            geodetic: None,
        };
        (imu, initial)
    }

    /// The fit with the observability constraint off: this vehicle's heading is fixed, and a
    /// filter free to let its heading drift (the constraint's honest yaw variance) takes more
    /// of the slip as heading error (measured: fitted 0.034 m/s with the constraint, 0.041 m/s
    /// without, against the slip's 0.071 m/s RMS; configured NIS 2.8 and 4.1), which is not
    /// what this test is about.
    fn fit(slip: f64) -> NhcNoiseFit {
        let (imu, initial) = sliding(slip);
        let defaults = EkfNhcParams::default();
        let params = defaults.with_filter(defaults.filter().with_observability_constraint(false));
        let (params, fit) = fit_nhc_noise(&params, &[(&imu, &initial)]).unwrap();
        let fit = fit.unwrap();
        assert_eq!(params.nhc().lateral_sigma(), fit.sigma_mps[0]);
        fit
    }

    #[test]
    fn the_fit_measures_the_slip_and_its_persistence() {
        let rms = 0.1 / 2f64.sqrt();
        let f = fit(0.1);
        let sigma = f.sigma_mps[0];
        assert!(sigma > 0.5 * rms && sigma < 1.5 * rms, "{f:?}");
        // the configured 0.02 m/s is too tight for this slip, the fitted sigma is not
        assert!(
            f.configured_nis > 4.0 && f.fitted_nis < f.configured_nis,
            "{f:?}"
        );
        // a slip with a 12.6 s period persists over many 0.1 s updates
        assert!(f.correlation_time_s[0] > 1.0, "{f:?}");
        // a vehicle that does not slip gets the floor
        let none = fit(0.0);
        assert_eq!(none.sigma_mps[0], MIN_SIGMA_MPS, "{none:?}");
        assert!(none.fitted_nis.is_finite());
    }
}
