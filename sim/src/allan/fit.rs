//! Least-squares fits of the Allan-variance noise model to an Allan curve (see the parent
//! module for the models and the interval method).

use super::{check_confidence, AllanPoint, FLICKER_FLOOR_RATIO};
use crate::imu_errors::process::{gauss_markov_allan_variance, GM_ALLAN_PEAK_RATIO};
use crate::{Error, Result};
use nalgebra::{DMatrix, DVector};
use statrs::distribution::{ContinuousCDF, Normal};

/// A fitted parameter with its confidence interval.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Estimate {
    /// Point estimate (0 when the term was not found).
    pub value: f64,
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

impl Estimate {
    /// Whether `truth` lies in [lo, hi].
    pub fn contains(&self, truth: f64) -> bool {
        self.lo <= truth && truth <= self.hi
    }
    /// |value / truth - 1|.
    pub fn relative_error(&self, truth: f64) -> f64 {
        (self.value / truth - 1.0).abs()
    }
    /// The estimate of sqrt(theta) from an estimate of theta with standard error `se` at
    /// normal quantile `z`.
    fn from_square(theta: f64, se: f64, z: f64) -> Self {
        Self {
            value: theta.max(0.0).sqrt(),
            lo: (theta - z * se).max(0.0).sqrt(),
            hi: (theta + z * se).max(0.0).sqrt(),
        }
    }
    fn scaled(self, k: f64) -> Self {
        Self {
            value: self.value * k,
            lo: self.lo * k,
            hi: self.hi * k,
        }
    }
}

/// Result of [`fit_standard`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StandardFit {
    /// White-noise density N [unit sqrt(s)] (Allan deviation of the white part at 1 s).
    pub white_noise: Estimate,
    /// Flicker bias-instability coefficient B [unit]; the floor reads 0.664 B.
    pub flicker_coefficient: Estimate,
    /// Random walk K [unit / sqrt(s)].
    pub random_walk: Estimate,
    /// Reduced chi-square of the fit.
    pub reduced_chi2: f64,
}

impl StandardFit {
    /// The bias-instability floor as read on the Allan plot: 0.664 B.
    pub fn floor(&self) -> Estimate {
        self.flicker_coefficient.scaled(FLICKER_FLOOR_RATIO)
    }
}

/// Result of [`fit_gauss_markov`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaussMarkovFit {
    /// White-noise density N [unit sqrt(s)].
    pub white_noise: Estimate,
    /// Gauss-Markov standard deviation sigma [unit] (interval widened over the T interval).
    pub sigma: Estimate,
    /// Gauss-Markov correlation time T \[s\], with its profile interval (0 when no Gauss-Markov
    /// term was found).
    pub correlation_time: Estimate,
    /// Random walk K [unit / sqrt(s)].
    pub random_walk: Estimate,
    /// Reduced chi-square of the fit.
    pub reduced_chi2: f64,
}

impl GaussMarkovFit {
    /// The bias instability as the error model defines it: the Gauss-Markov Allan maximum,
    /// 0.6174 sigma.
    pub fn bias_instability(&self) -> Estimate {
        self.sigma.scaled(GM_ALLAN_PEAK_RATIO)
    }
}

/// One non-negative weighted least-squares solution.
struct Solution {
    coef: Vec<f64>,
    se: Vec<f64>,
    chi2: f64,
}

/// A term is kept in a fit only when its coefficient is at least this many (inflated) standard
/// errors above zero; otherwise it is dropped and the fit repeated (backward elimination).
/// Without this, an absent term (e.g. a flicker floor in white noise plus random walk) takes a
/// spurious positive value that trades against its neighbours and biases them.
pub const SIGNIFICANCE: f64 = 2.0;

/// Iteratively reweighted least squares of the Allan variance on the columns `cols` of `x`;
/// `None` unless every coefficient is positive.
fn irls(points: &[AllanPoint], y: &[f64], x: &[Vec<f64>], cols: &[usize]) -> Option<Solution> {
    let n = points.len();
    let p = x.first()?.len();
    let k = cols.len();
    let mut model = y.to_vec();
    let mut out = None;
    for _ in 0..6 {
        let w: Vec<f64> = (0..n)
            .map(|i| points[i].edf / (2.0 * model[i].max(f64::MIN_POSITIVE).powi(2)))
            .collect();
        let a = DMatrix::from_fn(n, k, |i, j| x[i][cols[j]] * w[i].sqrt());
        let b = DVector::from_fn(n, |i, _| y[i] * w[i].sqrt());
        let inv = (a.transpose() * &a).try_inverse()?;
        let sol = &inv * (a.transpose() * &b);
        if sol.iter().any(|c| c.is_nan() || *c <= 0.0) {
            return None;
        }
        let mut coef = vec![0.0; p];
        let mut se = vec![0.0; p];
        for (j, &c) in cols.iter().enumerate() {
            coef[c] = sol[j];
            se[c] = inv[(j, j)].max(0.0).sqrt();
        }
        model = x
            .iter()
            .map(|row| row.iter().zip(&coef).map(|(a, c)| a * c).sum())
            .collect();
        out = Some(Solution {
            coef,
            se,
            chi2: 0.0,
        });
    }
    let mut s = out?;
    s.chi2 = (0..n)
        .map(|i| points[i].edf / (2.0 * model[i].powi(2)) * (y[i] - model[i]).powi(2))
        .sum();
    Some(s)
}

/// Non-negative fit of the Allan variance on the columns `basis(tau)`: the best (least
/// chi-square) subset of columns with all-positive coefficients, then backward elimination of
/// terms below [`SIGNIFICANCE`].
fn fit_columns(points: &[AllanPoint], basis: &dyn Fn(f64) -> Vec<f64>) -> Option<Solution> {
    let y: Vec<f64> = points.iter().map(|p| p.adev * p.adev).collect();
    let x: Vec<Vec<f64>> = points.iter().map(|p| basis(p.tau)).collect();
    let p = x.first()?.len();
    let mut active: Vec<usize> = (0..p).collect();
    loop {
        let mut best: Option<Solution> = None;
        for mask in 1u32..(1 << active.len()) {
            let cols: Vec<usize> = (0..active.len())
                .filter(|j| mask & (1 << j) != 0)
                .map(|j| active[j])
                .collect();
            if let Some(s) = irls(points, &y, &x, &cols) {
                if best.as_ref().is_none_or(|b| s.chi2 < b.chi2) {
                    best = Some(s);
                }
            }
        }
        let s = best?;
        let used: Vec<usize> = (0..p).filter(|&j| s.coef[j] > 0.0).collect();
        let k = variance_scale(s.chi2, points, used.len()).sqrt();
        let weakest = used
            .iter()
            .map(|&j| (j, s.coef[j] / (s.se[j] * k)))
            .min_by(|a, b| a.1.total_cmp(&b.1));
        match weakest {
            Some((j, t)) if used.len() > 1 && t < SIGNIFICANCE => {
                active = used.into_iter().filter(|&c| c != j).collect();
            }
            _ => return Some(s),
        }
    }
}

fn z_of(confidence: f64) -> Result<f64> {
    check_confidence(confidence)?;
    let normal = Normal::standard();
    Ok(normal.inverse_cdf(0.5 + confidence / 2.0))
}

/// The factor by which the WLS parameter variances are scaled: the reduced chi-square when it
/// exceeds 1, times the number of Allan points per octave (neighbouring overlapping estimates
/// share most of their data, so points denser than one per octave add little information).
fn variance_scale(chi2: f64, points: &[AllanPoint], params: usize) -> f64 {
    let dof = points.len().saturating_sub(params).max(1) as f64;
    let tau_min = points.iter().map(|p| p.tau).fold(f64::INFINITY, f64::min);
    let tau_max = points.iter().map(|p| p.tau).fold(0.0, f64::max);
    let octaves = (tau_max / tau_min).log2();
    let per_octave = if octaves > 0.0 {
        ((points.len() - 1) as f64 / octaves).max(1.0)
    } else {
        1.0
    };
    (chi2 / dof).max(1.0) * per_octave
}

fn fit_error(message: &str) -> Error {
    Error::AllanFit(message.to_string())
}

/// Fits N^2/tau + (2 ln 2/pi) B^2 + K^2 tau/3 to `points`, with `confidence` intervals.
///
/// # Errors
/// [`Error::InvalidParameter`] for a confidence outside (0, 1); [`Error::AllanFit`] when fewer
/// than 3 points are given or no non-negative fit exists.
pub fn fit_standard(points: &[AllanPoint], confidence: f64) -> Result<StandardFit> {
    let z = z_of(confidence)?;
    if points.len() < 3 {
        return Err(fit_error("need at least 3 Allan points"));
    }
    let flicker = 2.0 * std::f64::consts::LN_2 / std::f64::consts::PI;
    let s = fit_columns(points, &|tau| vec![1.0 / tau, flicker, tau / 3.0])
        .ok_or_else(|| fit_error("no non-negative least-squares solution"))?;
    let reduced = s.chi2 / points.len().saturating_sub(3).max(1) as f64;
    let k = variance_scale(s.chi2, points, 3).sqrt() * z;
    Ok(StandardFit {
        white_noise: Estimate::from_square(s.coef[0], s.se[0], k),
        flicker_coefficient: Estimate::from_square(s.coef[1], s.se[1], k),
        random_walk: Estimate::from_square(s.coef[2], s.se[2], k),
        reduced_chi2: reduced,
    })
}

/// Fits N^2/tau + GM(sigma, T) + K^2 tau/3 to `points`: T by a log-spaced search between the
/// smallest and a third of the largest cluster time refined by golden section, N^2, sigma^2 and
/// K^2 by non-negative weighted least squares at each T.
///
/// # Errors
/// As [`fit_standard`].
pub fn fit_gauss_markov(points: &[AllanPoint], confidence: f64) -> Result<GaussMarkovFit> {
    let z = z_of(confidence)?;
    if points.len() < 4 {
        return Err(fit_error("need at least 4 Allan points"));
    }
    let tau_min = points.iter().map(|p| p.tau).fold(f64::INFINITY, f64::min);
    let tau_max = points.iter().map(|p| p.tau).fold(0.0, f64::max);
    let (lo, hi) = (tau_min.ln(), (tau_max / 3.0).max(tau_min).ln());
    let solve = |log_t: f64| {
        let t = log_t.exp();
        fit_columns(points, &|tau| {
            vec![
                1.0 / tau,
                gauss_markov_allan_variance(1.0, t, tau),
                tau / 3.0,
            ]
        })
    };
    let cost = |log_t: f64| solve(log_t).map_or(f64::INFINITY, |s| s.chi2);
    const GRID: usize = 48;
    let grid: Vec<f64> = (0..=GRID)
        .map(|i| lo + (hi - lo) * i as f64 / GRID as f64)
        .collect();
    let costs: Vec<f64> = grid.iter().map(|&g| cost(g)).collect();
    let (ib, _) = costs
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.total_cmp(b.1))
        .ok_or_else(|| fit_error("empty search grid"))?;
    let (mut a, mut b) = (grid[ib.saturating_sub(1)], grid[(ib + 1).min(GRID)]);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    for _ in 0..40 {
        let c = b - g * (b - a);
        let d = a + g * (b - a);
        if cost(c) < cost(d) {
            b = d;
        } else {
            a = c;
        }
    }
    let log_t = 0.5 * (a + b);
    let s = solve(log_t).ok_or_else(|| fit_error("no non-negative least-squares solution"))?;
    let reduced = s.chi2 / points.len().saturating_sub(4).max(1) as f64;
    let scale = variance_scale(s.chi2, points, 4);
    let k = scale.sqrt() * z;
    let mut white_noise = Estimate::from_square(s.coef[0], s.se[0], k);
    let mut sigma = Estimate::from_square(s.coef[1], s.se[1], k);
    let mut random_walk = Estimate::from_square(s.coef[2], s.se[2], k);
    if s.coef[1].is_nan() || s.coef[1] <= 0.0 {
        return Ok(GaussMarkovFit {
            white_noise,
            sigma,
            correlation_time: Estimate {
                value: 0.0,
                lo: 0.0,
                hi: 0.0,
            },
            random_walk,
            reduced_chi2: reduced,
        });
    }
    // Profile over T: the interval where the chi-square rises by at most z^2 (in the scaled
    // metric), and the other parameters' intervals widened to cover their values across it.
    let threshold = s.chi2 + z * z * scale;
    let bound = |direction: f64| {
        let limit = if direction < 0.0 { lo } else { hi };
        let (mut inside, mut outside) = (log_t, log_t);
        let mut step = 0.01;
        loop {
            let next = (outside + direction * step).clamp(lo.min(hi), hi.max(lo));
            outside = next;
            if cost(next) > threshold || next == limit {
                break;
            }
            inside = next;
            step *= 2.0;
        }
        if cost(outside) <= threshold {
            return outside;
        }
        for _ in 0..30 {
            let mid = 0.5 * (inside + outside);
            if cost(mid) <= threshold {
                inside = mid;
            } else {
                outside = mid;
            }
        }
        inside
    };
    let (t_lo, t_hi) = (bound(-1.0), bound(1.0));
    for edge in [t_lo, t_hi] {
        if let Some(e) = solve(edge) {
            let widen = |est: &mut Estimate, coef: f64| {
                let v = coef.max(0.0).sqrt();
                est.lo = est.lo.min(v);
                est.hi = est.hi.max(v);
            };
            widen(&mut white_noise, e.coef[0]);
            widen(&mut sigma, e.coef[1]);
            widen(&mut random_walk, e.coef[2]);
        }
    }
    Ok(GaussMarkovFit {
        white_noise,
        sigma,
        correlation_time: Estimate {
            value: log_t.exp(),
            lo: t_lo.exp(),
            hi: t_hi.exp(),
        },
        random_walk,
        reduced_chi2: reduced,
    })
}
