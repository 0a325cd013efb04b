//! Filter consistency: NEES and NIS with chi-square bounds (Bar-Shalom, Li and Kirubarajan,
//! *Estimation with Applications to Tracking and Navigation*, 2001, section 5.4).
//!
//! For a consistent filter, the NEES e^T P^-1 e of an n-dimensional error is chi-square with n
//! degrees of freedom; the average over M independent Monte Carlo runs, times M, is chi-square
//! with M n degrees of freedom, so its two-sided interval shrinks like 1 / sqrt(M n).

use crate::error::{Error, Result};
use nalgebra::{SMatrix, SVector};
use nav::validate::{self, Interval, InvalidParameter};
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// The quadratic form e^T C^-1 e through a Cholesky factor of C.
///
/// # Errors
/// [`Error::NotPositiveDefinite`] naming `what` and the time when C has no Cholesky factor.
pub fn normalized_squared<const D: usize>(
    e: &SVector<f64, D>,
    c: &SMatrix<f64, D, D>,
    what: &str,
    t: f64,
) -> Result<f64> {
    let chol = c.cholesky().ok_or_else(|| Error::NotPositiveDefinite {
        matrix: what.to_string(),
        t,
    })?;
    Ok(e.dot(&chol.solve(e)))
}

/// NEES of an estimation error `e` (estimate minus truth) with covariance `p`.
///
/// # Errors
/// [`Error::NotPositiveDefinite`] for a covariance without a Cholesky factor.
pub fn nees<const D: usize>(e: &SVector<f64, D>, p: &SMatrix<f64, D, D>, t: f64) -> Result<f64> {
    normalized_squared(e, p, "covariance P", t)
}

/// NIS of an innovation `y` with covariance `s`.
///
/// # Errors
/// [`Error::NotPositiveDefinite`] for an innovation covariance without a Cholesky factor.
pub fn nis<const D: usize>(y: &SVector<f64, D>, s: &SMatrix<f64, D, D>, t: f64) -> Result<f64> {
    normalized_squared(y, s, "innovation covariance S", t)
}

/// The `p` quantile of the chi-square distribution with `dof` degrees of freedom.
///
/// # Errors
/// [`Error::InvalidParameter`] for dof <= 0 or p outside (0, 1).
pub fn chi_square_quantile(dof: f64, p: f64) -> Result<f64> {
    validate::in_interval("chi_square.probability", p, Interval::open(0.0, 1.0))?;
    let d = ChiSquared::new(validate::positive("chi_square.dof", dof)?).map_err(|e| {
        Error::InvalidParameter(InvalidParameter::new("chi_square.dof", dof, e.to_string()))
    })?;
    Ok(d.inverse_cdf(p))
}

/// Two-sided `probability` interval of a chi-square variable with `dof` degrees of freedom.
///
/// # Errors
/// As [`chi_square_quantile`].
pub fn chi_square_interval(dof: f64, probability: f64) -> Result<(f64, f64)> {
    let tail = 0.5 * (1.0 - probability);
    Ok((
        chi_square_quantile(dof, tail)?,
        chi_square_quantile(dof, 1.0 - tail)?,
    ))
}

/// Two-sided `probability` interval of the average NEES of `dim`-dimensional errors over `runs`
/// independent runs: chi-square(runs * dim) / runs.
///
/// # Errors
/// As [`chi_square_quantile`], or zero runs or dimension.
pub fn mean_nees_interval(dim: usize, runs: usize, probability: f64) -> Result<(f64, f64)> {
    let (lo, hi) = chi_square_interval((dim * runs) as f64, probability)?;
    Ok((lo / runs as f64, hi / runs as f64))
}

/// The mean of a sequence of NEES or NIS values with its chi-square interval and a verdict.
///
/// The interval treats the `count` values as independent (count times the mean is then
/// chi-square with count * dof degrees of freedom). That holds for the NIS of a consistent
/// filter, whose innovations are white (the time-average NIS test, Bar-Shalom et al. 2001,
/// section 5.4), but not for the NEES along one run, whose errors are correlated in time: test
/// the NEES over independent runs instead (`mean_nees_interval`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConsistencySummary {
    /// Degrees of freedom of one value.
    pub dof: usize,
    /// Number of values.
    pub count: usize,
    /// Their mean (dof for a consistent filter).
    pub mean: f64,
    /// Two-sided interval of the mean under consistency.
    pub interval: (f64, f64),
}

impl ConsistencySummary {
    /// The summary of `values` of `dof` degrees of freedom at `probability`; `None` without
    /// values.
    ///
    /// # Errors
    /// As [`chi_square_quantile`]; [`Error::NonFinite`] for a non-finite value.
    pub fn of(values: &[f64], dof: usize, probability: f64) -> Result<Option<Self>> {
        if values.is_empty() {
            return Ok(None);
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("consistency statistic {v}"),
                t: f64::NAN,
            });
        }
        let (lo, hi) = mean_nees_interval(dof, values.len(), probability)?;
        Ok(Some(Self {
            dof,
            count: values.len(),
            mean: values.iter().sum::<f64>() / values.len() as f64,
            interval: (lo, hi),
        }))
    }

    /// `mean / dof`: 1 for a consistent filter, above 1 when its covariance is too small.
    pub fn factor(&self) -> f64 {
        self.mean / self.dof as f64
    }

    /// The verdict in plain words: consistent, over-confident by a factor k (the covariance
    /// is k times too small) or under-confident by a factor k (k times too large).
    pub fn verdict(&self) -> String {
        let (lo, hi) = self.interval;
        if self.mean > hi {
            format!("over-confident by a factor {:.2}", self.factor())
        } else if self.mean < lo {
            format!("under-confident by a factor {:.2}", 1.0 / self.factor())
        } else {
            "consistent".to_string()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn summary_verdicts_name_the_factor() {
        let consistent = ConsistencySummary::of(&[3.0; 100], 3, 0.95)
            .unwrap()
            .unwrap();
        assert_eq!(consistent.verdict(), "consistent");
        let over = ConsistencySummary::of(&[12.0; 100], 3, 0.95)
            .unwrap()
            .unwrap();
        assert_eq!(over.verdict(), "over-confident by a factor 4.00");
        let under = ConsistencySummary::of(&[0.3; 100], 3, 0.95)
            .unwrap()
            .unwrap();
        assert_eq!(under.verdict(), "under-confident by a factor 10.00");
        assert!(ConsistencySummary::of(&[], 3, 0.95).unwrap().is_none());
    }

    #[test]
    fn chi_square_quantiles_match_tables() {
        // standard tables: chi2_{0.95}(1) = 3.841, chi2_{0.95}(3) = 7.815, chi2_{0.025}(3) = 0.216
        assert!((chi_square_quantile(1.0, 0.95).unwrap() - 3.841).abs() < 1e-3);
        assert!((chi_square_quantile(3.0, 0.95).unwrap() - 7.815).abs() < 1e-3);
        let (lo, hi) = chi_square_interval(3.0, 0.95).unwrap();
        assert!((lo - 0.216).abs() < 1e-3 && (hi - 9.348).abs() < 1e-3);
    }

    #[test]
    fn mean_interval_narrows_with_runs() {
        let (lo, hi) = mean_nees_interval(3, 50, 0.95).unwrap();
        // chi2(150) / 50: about [2.37, 3.72] (mean 3, sd sqrt(2*150)/50 = 0.35)
        assert!(lo > 2.3 && lo < 2.45 && hi > 3.65 && hi < 3.8, "{lo} {hi}");
    }

    #[test]
    fn nees_of_a_diagonal_covariance_is_the_weighted_sum() {
        let e = Vector2::new(1.0, 2.0);
        let p = Matrix2::new(4.0, 0.0, 0.0, 1.0);
        assert!((nees(&e, &p, 0.0).unwrap() - 4.25).abs() < 1e-12);
        let bad = Matrix2::new(1.0, 2.0, 2.0, 1.0);
        let err = nis(&e, &bad, 3.5).unwrap_err();
        assert!(err.to_string().contains("t = 3.5"), "{err}");
    }

    #[test]
    fn bad_probability_names_the_field() {
        assert!(chi_square_quantile(2.0, 1.0).is_err());
        assert!(chi_square_quantile(0.0, 0.5).is_err());
    }
}
