//! The Monte Carlo consistency test of a filter (Bar-Shalom, Li and Kirubarajan, *Estimation
//! with Applications to Tracking and Navigation*, 2001, section 5.4): M independent runs of
//! the same trajectory, the average NEES over the runs at each epoch, and the fraction of
//! epochs at which that average lies inside its two-sided 95 % band; the same for the NIS.
//!
//! | symbol | meaning |
//! |---|---|
//! | M | number of runs averaged at an epoch |
//! | n | degrees of freedom of one value (3 for position NEES) |
//! | eps_m(t_k) | NEES (or NIS) of run m at epoch t_k |
//! | ANEES(t_k) | (1 / M) sum_m eps_m(t_k) |
//!
//! For a consistent filter, M ANEES(t_k) is chi-square with M n degrees of freedom at every
//! epoch, so ANEES(t_k) lies inside [chi2_{0.025}(M n) / M, chi2_{0.975}(M n) / M] at about
//! 95 % of the epochs. Unlike the mean of one run's values, this needs no independence in
//! time: the runs are independent, the epochs need not be. Pooling T trajectories of one
//! protocol (their epochs matched by time since the start) averages M T independent values,
//! with the band of M T n degrees of freedom.
//!
//! # The share every run has in common
//!
//! | symbol | meaning |
//! |---|---|
//! | e_m(t_k), C_m(t_k) | position error of run m at epoch t_k and the covariance it is judged by |
//! | e_bar, C_bar | their means over the M runs |
//! | B(t_k) | e_bar^T C_bar^-1 e_bar, the NEES of the run-averaged error |
//!
//! The runs repeat one trajectory, so an error that is a function of the path (a network's
//! error on a motion it learnt badly, a constraint the path violates) is the same in every
//! run, while IMU noise differs from run to run. For independent, consistent runs e_bar has
//! covariance C / M, so B is chi-square(n) / M with mean n / M: the share B / ANEES is about
//! 1 / M. A share near 1 says the filter's error at that epoch is common to all runs, an error
//! of the path that no covariance of the noise can describe as it does (the test asks the
//! covariance of the error given the path, and given the path that error is not random).
//! The test reports the mean of B over the tested epochs beside the ANEES
//! ([`common_nees`]).

use crate::vocabulary::evaluation::{thin, PositionAt};
use anyhow::{ensure, Result};
use serde::{Deserialize, Serialize};

/// Probability of the band.
pub const BAND_PROBABILITY: f64 = 0.95;

/// The average of one statistic over the runs, epoch by epoch, with its band.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct McSeries {
    /// Degrees of freedom of one value.
    pub dof: usize,
    /// Values averaged at each epoch (runs, times trajectories when pooled).
    pub values_per_epoch: usize,
    /// Lower end of the band of the average.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Epochs tested (after the settling time).
    pub epochs: usize,
    /// Fraction of the tested epochs with the average inside the band.
    pub inside: f64,
    /// Fraction above it (the filter's covariance too small there).
    pub above: f64,
    /// Fraction below it (too large).
    pub below: f64,
    /// Mean of the average over the tested epochs (n for a consistent filter).
    pub mean: f64,
    /// (time since the start \[s\], average), thinned for the figures.
    pub series: Vec<[f64; 2]>,
}

impl McSeries {
    /// `mean / dof`: 1 for a consistent filter.
    pub fn factor(&self) -> f64 {
        self.mean / self.dof.max(1) as f64
    }
}

/// Matches the (t, value) series of several runs epoch by epoch: the epochs present in every
/// run (times equal to a microsecond), as (time since `t0`, values).
///
/// # Errors
/// No runs, or no epoch common to all runs.
pub fn common_epochs<S: AsRef<[[f64; 2]]>>(runs: &[S], t0: f64) -> Result<Vec<(f64, Vec<f64>)>> {
    ensure!(!runs.is_empty(), "no runs to average");
    let key = |t: f64| (t * 1e6).round() as i64;
    let mut common: Vec<(i64, f64)> = runs[0].as_ref().iter().map(|p| (key(p[0]), p[0])).collect();
    for r in &runs[1..] {
        let keys: std::collections::BTreeSet<i64> = r.as_ref().iter().map(|p| key(p[0])).collect();
        common.retain(|(k, _)| keys.contains(k));
    }
    ensure!(!common.is_empty(), "the runs share no epoch");
    let maps: Vec<std::collections::BTreeMap<i64, f64>> = runs
        .iter()
        .map(|r| r.as_ref().iter().map(|p| (key(p[0]), p[1])).collect())
        .collect();
    Ok(common
        .iter()
        .map(|(k, t)| (t - t0, maps.iter().map(|m| m[k]).collect()))
        .collect())
}

/// The test of `epochs` (time since the start, the values of every run there): the average
/// at each epoch against the band of `dof` degrees of freedom, tested after `settle_s`.
///
/// # Errors
/// No epoch after the settling time, a non-finite value, or a bad band.
pub fn test_epochs(epochs: &[(f64, Vec<f64>)], dof: usize, settle_s: f64) -> Result<McSeries> {
    let m = epochs.first().map_or(0, |e| e.1.len());
    ensure!(m > 0, "no values to average");
    let (lo, hi) = baselines::ekf::mean_nees_interval(dof, m, BAND_PROBABILITY)?;
    let average: Vec<[f64; 2]> = epochs
        .iter()
        .map(|(t, v)| [*t, v.iter().sum::<f64>() / v.len() as f64])
        .collect();
    if let Some(p) = average.iter().find(|p| !p[1].is_finite()) {
        anyhow::bail!("the average at t = {} s is not finite", p[0]);
    }
    let tested: Vec<f64> = average
        .iter()
        .filter(|p| p[0] >= settle_s)
        .map(|p| p[1])
        .collect();
    ensure!(
        !tested.is_empty(),
        "no epoch after the first {settle_s} s to test"
    );
    let n = tested.len() as f64;
    let count = |f: &dyn Fn(f64) -> bool| tested.iter().filter(|v| f(**v)).count() as f64 / n;
    Ok(McSeries {
        dof,
        values_per_epoch: m,
        lo,
        hi,
        epochs: tested.len(),
        inside: count(&|v| v >= lo && v <= hi),
        above: count(&|v| v > hi),
        below: count(&|v| v < lo),
        mean: tested.iter().sum::<f64>() / n,
        series: thin(&average),
    })
}

/// The test of one trajectory: its runs' (t, value) series matched epoch by epoch.
///
/// # Errors
/// As [`common_epochs`] and [`test_epochs`].
pub fn test_runs<S: AsRef<[[f64; 2]]>>(
    runs: &[S],
    t0: f64,
    dof: usize,
    settle_s: f64,
) -> Result<McSeries> {
    test_epochs(&common_epochs(runs, t0)?, dof, settle_s)
}

/// Pools the matched epochs of several trajectories (each from [`common_epochs`], times since
/// their own start): epoch k of the pool holds every trajectory's values at its epoch k, over
/// the epochs all of them have and whose times agree to `tolerance_s`.
///
/// # Errors
/// No trajectory, or times that disagree at an epoch.
pub fn pool(
    trajectories: &[Vec<(f64, Vec<f64>)>],
    tolerance_s: f64,
) -> Result<Vec<(f64, Vec<f64>)>> {
    ensure!(!trajectories.is_empty(), "no trajectories to pool");
    let n = trajectories.iter().map(Vec::len).min().unwrap_or(0);
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let t = trajectories[0][k].0;
        let mut values = Vec::new();
        for tr in trajectories {
            ensure!(
                (tr[k].0 - t).abs() <= tolerance_s,
                "pooled trajectories disagree in time at epoch {k} ({} s against {t} s)",
                tr[k].0
            );
            values.extend_from_slice(&tr[k].1);
        }
        out.push((t, values));
    }
    Ok(out)
}

/// The mean over the epochs after `settle_s` (time since `t0`) that every run has of the NEES
/// of the run-averaged position error against the runs' mean covariance (the module doc's B);
/// `None` without such an epoch.
///
/// # Errors
/// A mean covariance without a Cholesky factor (names the time).
pub fn common_nees(runs: &[&[PositionAt]], t0: f64, settle_s: f64) -> Result<Option<f64>> {
    use nalgebra::{Matrix3, Vector3};
    let key = |t: f64| (t * 1e6).round() as i64;
    let Some((first, rest)) = runs.split_first() else {
        return Ok(None);
    };
    let maps: Vec<std::collections::BTreeMap<i64, &PositionAt>> = rest
        .iter()
        .map(|r| r.iter().map(|p| (key(p.t), p)).collect())
        .collect();
    let m = runs.len() as f64;
    let mut sum = 0.0;
    let mut count = 0usize;
    for p in first.iter().filter(|p| p.t - t0 >= settle_s) {
        let k = key(p.t);
        let Some(others) = maps.iter().map(|m| m.get(&k)).collect::<Option<Vec<_>>>() else {
            continue;
        };
        let (mut e, mut c) = (p.check.error_m, p.check.covariance_m2);
        for o in others {
            e += o.check.error_m;
            c += o.check.covariance_m2;
        }
        let (e, c): (Vector3<f64>, Matrix3<f64>) = (e / m, c / m);
        let b = baselines::ekf::nees(&e, &c, p.t)?;
        sum += b;
        count += 1;
    }
    Ok((count > 0).then(|| sum / count as f64))
}

/// One filter's Monte Carlo test on one trajectory (or pooled over a protocol's).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct McConsistency {
    /// Protocol (the group's name).
    pub protocol: String,
    /// Method display name.
    pub method: String,
    /// Trajectory name, or [`POOLED`].
    pub trajectory: String,
    /// Runs that produced a result.
    pub runs: usize,
    /// Runs that failed, with the reason ("run 7: ...").
    pub failed: Vec<String>,
    /// Mean PRMSE over the runs \[m\] (0 where none succeeded: `runs` is then 0).
    pub prmse_m: f64,
    /// The position NEES (3 dof).
    pub nees: Option<McSeries>,
    /// The NIS of the filter's updates.
    pub nis: Option<McSeries>,
    /// Mean over the tested epochs of the NEES of the run-averaged position error
    /// ([`common_nees`]; the pooled row: the mean over its trajectories): n / M for
    /// independent consistent runs, the ANEES itself for an error every run shares.
    #[serde(default)]
    pub nees_common: Option<f64>,
    /// Why a statistic could not be tested, if one could not.
    #[serde(default)]
    pub note: Option<String>,
}

/// The trajectory name of a protocol's pooled row.
pub const POOLED: &str = "all (pooled)";

/// The Monte Carlo test of a study: its settings and every row.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MonteCarlo {
    /// Runs per trajectory (M).
    pub runs: usize,
    /// The first run's index (the study's `--run`); the others follow it.
    pub first_run: u64,
    /// Epochs before this time since the start are not tested \[s\].
    pub settle_s: f64,
    /// Probability of the band.
    pub probability: f64,
    /// One row per protocol, filter and trajectory, then the protocol's pooled row.
    pub rows: Vec<McConsistency>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{ChiSquared, Distribution};

    /// Runs of chi-square(dof) values scaled by `scale` at 1 Hz for `n` s.
    fn runs(m: usize, n: usize, dof: usize, scale: f64, seed: u64) -> Vec<Vec<[f64; 2]>> {
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        let d = ChiSquared::new(dof as f64).unwrap();
        (0..m)
            .map(|_| {
                (0..n)
                    .map(|k| [100.0 + k as f64, scale * d.sample(&mut rng)])
                    .collect()
            })
            .collect()
    }

    #[test]
    fn a_consistent_filter_is_inside_the_band_at_about_95_percent_of_epochs() {
        let s = test_runs(&runs(20, 2000, 3, 1.0, 1), 100.0, 3, 10.0).unwrap();
        assert_eq!(s.epochs, 1990);
        assert!((s.inside - 0.95).abs() < 0.02, "{}", s.inside);
        assert!((s.mean - 3.0).abs() < 0.05, "{}", s.mean);
        // chi2(60) / 20: [40.48, 83.30] / 20 (standard tables)
        assert!(
            (s.lo - 2.024).abs() < 0.002 && (s.hi - 4.165).abs() < 0.002,
            "{:?}",
            (s.lo, s.hi)
        );
    }

    #[test]
    fn a_covariance_twice_too_small_fails() {
        let s = test_runs(&runs(20, 500, 3, 2.0, 2), 100.0, 3, 10.0).unwrap();
        assert!(s.inside < 0.2 && s.above > 0.8, "{s:?}");
        let s = test_runs(&runs(20, 500, 3, 0.5, 3), 100.0, 3, 10.0).unwrap();
        assert!(s.inside < 0.2 && s.below > 0.8, "{s:?}");
    }

    #[test]
    fn epochs_missing_from_a_run_are_left_out() {
        let mut r = runs(3, 50, 2, 1.0, 4);
        r[1].remove(7);
        let e = common_epochs(&r, 100.0).unwrap();
        assert_eq!(e.len(), 49);
        assert!(e
            .iter()
            .all(|(t, v)| v.len() == 3 && (*t - 7.0).abs() > 1e-9));
        assert!(common_epochs::<Vec<[f64; 2]>>(&[], 0.0).is_err());
    }

    #[test]
    fn pooling_averages_every_trajectory_and_refuses_other_times() {
        let a = common_epochs(&runs(10, 100, 3, 1.0, 5), 100.0).unwrap();
        let b = common_epochs(&runs(10, 80, 3, 1.0, 6), 100.0).unwrap();
        let p = pool(&[a.clone(), b], 1e-3).unwrap();
        assert_eq!(p.len(), 80);
        assert_eq!(p[0].1.len(), 20);
        let s = test_epochs(&p, 3, 0.0).unwrap();
        assert_eq!(s.values_per_epoch, 20);
        let shifted: Vec<(f64, Vec<f64>)> = a.iter().map(|(t, v)| (t + 0.5, v.clone())).collect();
        assert!(pool(&[a, shifted], 1e-3).is_err());
    }

    /// M runs of `n` epochs at 1 Hz whose position error is `bias` plus unit normal noise,
    /// judged by `sigma^2 I`.
    fn checks(m: usize, n: usize, bias: f64, sigma: f64, seed: u64) -> Vec<Vec<PositionAt>> {
        use rand::Rng;
        use rand_distr::StandardNormal;
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
        (0..m)
            .map(|_| {
                (0..n)
                    .map(|k| {
                        let e = nalgebra::Vector3::from_fn(|_, _| {
                            bias + rng.sample::<f64, _>(StandardNormal)
                        });
                        let c = nalgebra::Matrix3::identity() * sigma * sigma;
                        PositionAt {
                            t: 100.0 + k as f64,
                            check: baselines::ekf::PositionCheck {
                                nees: e.dot(&e) / (sigma * sigma),
                                error_m: e,
                                covariance_m2: c,
                            },
                        }
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_common_share_is_one_over_m_for_independent_runs_and_near_one_for_a_shared_error() {
        let share = |runs: &[Vec<PositionAt>]| {
            let refs: Vec<&[PositionAt]> = runs.iter().map(Vec::as_slice).collect();
            let b = common_nees(&refs, 100.0, 10.0).unwrap().unwrap();
            let nees: f64 = runs
                .iter()
                .flat_map(|r| r.iter().skip(10))
                .map(|p| p.check.nees)
                .sum::<f64>()
                / (runs.len() * (runs[0].len() - 10)) as f64;
            b / nees
        };
        // consistent and independent: B averages 3 / 20, the ANEES 3
        let s = share(&checks(20, 1000, 0.0, 1.0, 11));
        assert!((s - 0.05).abs() < 0.01, "{s}");
        // the same 3 m error in every run, noise of 1 m, a covariance of (1 m)^2: the ANEES
        // is 3 (1 + 9) = 30, B about 27 + 0.15
        let s = share(&checks(20, 1000, 3.0, 1.0, 12));
        assert!(s > 0.85, "{s}");
        // nothing after the settling time
        let r = checks(3, 5, 0.0, 1.0, 13);
        let refs: Vec<&[PositionAt]> = r.iter().map(Vec::as_slice).collect();
        assert_eq!(common_nees(&refs, 100.0, 10.0).unwrap(), None);
    }

    #[test]
    fn nothing_after_the_settling_time_is_an_error() {
        assert!(test_runs(&runs(2, 5, 3, 1.0, 7), 100.0, 3, 10.0).is_err());
    }
}
