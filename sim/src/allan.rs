//! Overlapping Allan deviation with chi-square confidence intervals, and least-squares fits of
//! the standard Allan-variance noise model.
//!
//! For a rate signal y_k sampled every dt, the angle (phase) is theta_j = dt sum_{k<j} y_k and
//! the overlapping Allan variance at cluster size m (tau = m dt) is
//!
//! ```text
//! sigma^2(tau) = sum_{j=0}^{N-2m-1} (theta_{j+2m} - 2 theta_{j+m} + theta_j)^2 / (2 tau^2 (N - 2m))
//! ```
//!
//! with N = n + 1 phase points: O(n) per tau from the cumulative sum. Confidence intervals use
//! the equivalent degrees of freedom (edf) of the overlapping estimator for the noise type
//! identified from the local slope of the curve (Howe, Allan and Barnes, "Properties of
//! signal sources and measurement methods", 1981; the formulas Stable32 uses) and chi-square
//! quantiles: edf s^2 / chi^2_{(1+c)/2} <= sigma^2 <= edf s^2 / chi^2_{(1-c)/2}.
//!
//! Fits (weighted least squares of the Allan *variance*, weights edf / (2 model^2),
//! iteratively reweighted, non-negative coefficients):
//!
//! | model | terms | what is reported |
//! |---|---|---|
//! | [`fit_standard`] | N^2/tau + (2 ln 2 / pi) B^2 + K^2 tau / 3 | N (the -1/2 line at tau = 1 s), flicker coefficient B (the floor reads 0.664 B), K (the +1/2 line at tau = 3 s) |
//! | [`fit_gauss_markov`] | N^2/tau + GM(sigma, T) + K^2 tau / 3 | N, sigma, T, and the floor 0.6174 sigma (the model's bias instability) |
//!
//! Parameter intervals come from the WLS covariance, scaled by the reduced chi-square where
//! that exceeds one and by the number of points per octave (adjacent overlapping estimates
//! share most of their data); the Gauss-Markov fit widens them over the profile interval of T.
//! The correlation of the estimates across tau is otherwise ignored, so the intervals remain
//! optimistic: nominal 95 % intervals held the truth in 60-90 % of seeded runs
//! (`examples/error_model_bench.rs -- allan`).

mod fit;

pub use fit::{
    fit_gauss_markov, fit_standard, Estimate, GaussMarkovFit, StandardFit, SIGNIFICANCE,
};

use crate::validate::invalid;
use crate::Result;
use statrs::distribution::{ChiSquared, ContinuousCDF};

/// The Allan-deviation floor of flicker noise of coefficient B, in units of B: sqrt(2 ln 2 / pi).
pub const FLICKER_FLOOR_RATIO: f64 = 0.664_282_470_267_960_1;

/// Noise type identified at one cluster time, named for the *rate* signal (the "frequency"
/// of the time-and-frequency literature).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum NoiseType {
    /// White noise of the integrated signal (e.g. quantization): Allan slope -1.
    WhiteAngle,
    /// White rate noise (angle / velocity random walk): slope -1/2.
    WhiteRate,
    /// Flicker rate noise (bias instability floor): slope 0.
    FlickerRate,
    /// Random walk of the rate (rate / acceleration random walk): slope +1/2.
    RandomWalkRate,
}

/// One point of an Allan-deviation curve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AllanPoint {
    /// Cluster time \[s\].
    pub tau: f64,
    /// Cluster size (samples).
    pub m: usize,
    /// Overlapping Allan deviation [unit of the signal].
    pub adev: f64,
    /// Equivalent degrees of freedom.
    pub edf: f64,
    /// Lower confidence bound of the deviation.
    pub lo: f64,
    /// Upper confidence bound of the deviation.
    pub hi: f64,
    /// Noise type used for the edf.
    pub noise: NoiseType,
}

pub(crate) fn check_confidence(confidence: f64) -> Result<()> {
    if confidence > 0.0 && confidence < 1.0 {
        Ok(())
    } else {
        Err(invalid("confidence", confidence, "in (0, 1)"))
    }
}

/// Cluster sizes 1 <= m <= n / 3, log-spaced with about `per_decade` per decade (duplicates
/// removed).
pub fn log_spaced_cluster_sizes(n: usize, per_decade: usize) -> Vec<usize> {
    let m_max = n / 3;
    let mut out: Vec<usize> = Vec::new();
    if m_max == 0 || per_decade == 0 {
        return out;
    }
    let decades = (m_max as f64).log10();
    let steps = (decades * per_decade as f64).floor() as usize;
    for i in 0..=steps {
        let m = 10f64.powf(i as f64 / per_decade as f64).round() as usize;
        if m >= 1 && m <= m_max && out.last() != Some(&m) {
            out.push(m);
        }
    }
    out
}

/// Overlapping Allan deviation of the rate signal `rate` (sampled every `dt` seconds) at the
/// given cluster sizes, with `confidence` (e.g. 0.95) intervals.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] when `dt` is not finite and > 0, `confidence` is not in
/// (0, 1), a sample is not finite, or a cluster size is 0 or larger than n / 2.
pub fn overlapping_adev(
    rate: &[f64],
    dt: f64,
    cluster_sizes: &[usize],
    confidence: f64,
) -> Result<Vec<AllanPoint>> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(invalid("dt", dt, "finite and > 0 s"));
    }
    check_confidence(confidence)?;
    let n = rate.len();
    if let Some(k) = rate.iter().position(|v| !v.is_finite()) {
        return Err(invalid(&format!("rate[{k}]"), rate[k], "finite"));
    }
    // Subtracting the mean leaves the Allan variance unchanged (a linear phase is removed by
    // the second difference) and keeps the cumulative sum small.
    let mean = rate.iter().sum::<f64>() / n.max(1) as f64;
    let mut theta = Vec::with_capacity(n + 1);
    theta.push(0.0);
    let mut acc = 0.0;
    for v in rate {
        acc += (v - mean) * dt;
        theta.push(acc);
    }
    let phase_points = n + 1;
    let mut raw = Vec::with_capacity(cluster_sizes.len());
    for &m in cluster_sizes {
        if m == 0 || 2 * m >= phase_points {
            return Err(invalid(
                "cluster_size",
                m,
                &format!("in [1, {}] for {n} samples", (phase_points - 1) / 2),
            ));
        }
        let count = phase_points - 2 * m;
        let mut s = 0.0;
        for j in 0..count {
            let d = theta[j + 2 * m] - 2.0 * theta[j + m] + theta[j];
            s += d * d;
        }
        let tau = m as f64 * dt;
        raw.push((tau, m, (s / (2.0 * tau * tau * count as f64)).sqrt()));
    }
    let lo_q = (1.0 - confidence) / 2.0;
    let hi_q = 1.0 - lo_q;
    let mut out = Vec::with_capacity(raw.len());
    for (i, &(tau, m, adev)) in raw.iter().enumerate() {
        let noise = identify(&raw, i);
        // The white-angle formula gives about N/2 at any m; a noisy slope at a long tau
        // misidentified as white angle would then claim thousands of degrees of freedom. The
        // edf is capped at the white-rate value, the largest of the rate noise types.
        let (np, mf) = (phase_points as f64, m as f64);
        let edf = edf_overlapping(noise, np, mf)
            .min(edf_overlapping(NoiseType::WhiteRate, np, mf))
            .max(1.0);
        let (lo, hi) = match ChiSquared::new(edf) {
            Ok(chi) => (
                adev * (edf / chi.inverse_cdf(hi_q)).sqrt(),
                adev * (edf / chi.inverse_cdf(lo_q)).sqrt(),
            ),
            Err(_) => (0.0, f64::INFINITY),
        };
        out.push(AllanPoint {
            tau,
            m,
            adev,
            edf,
            lo,
            hi,
            noise,
        });
    }
    Ok(out)
}

/// The Allan curve at `per_decade` log-spaced cluster sizes (see [`log_spaced_cluster_sizes`]).
///
/// # Errors
/// As [`overlapping_adev`]; also when fewer than 3 samples are given.
pub fn allan_deviation(
    rate: &[f64],
    dt: f64,
    per_decade: usize,
    confidence: f64,
) -> Result<Vec<AllanPoint>> {
    if rate.len() < 3 {
        return Err(invalid("rate.len()", rate.len(), ">= 3 samples"));
    }
    overlapping_adev(
        rate,
        dt,
        &log_spaced_cluster_sizes(rate.len(), per_decade),
        confidence,
    )
}

/// Pools Allan curves of independent channels with the same noise (e.g. the three axes of a
/// triad): the Allan variances are averaged and the edf added, point by point.
///
/// # Errors
/// [`crate::Error::InvalidParameter`] when fewer than one curve is given, the curves have different
/// cluster sizes, or `confidence` is not in (0, 1).
pub fn pool(curves: &[Vec<AllanPoint>], confidence: f64) -> Result<Vec<AllanPoint>> {
    check_confidence(confidence)?;
    let first = curves
        .first()
        .ok_or_else(|| invalid("curves.len()", 0, ">= 1"))?;
    for (c, curve) in curves.iter().enumerate() {
        let same = curve.len() == first.len() && curve.iter().zip(first).all(|(a, b)| a.m == b.m);
        if !same {
            return Err(invalid(
                &format!("curves[{c}]"),
                "different cluster sizes",
                "the cluster sizes of curves[0]",
            ));
        }
    }
    let k = curves.len() as f64;
    let lo_q = (1.0 - confidence) / 2.0;
    Ok((0..first.len())
        .map(|i| {
            let var = curves.iter().map(|c| c[i].adev * c[i].adev).sum::<f64>() / k;
            let edf: f64 = curves.iter().map(|c| c[i].edf).sum();
            let adev = var.sqrt();
            let (lo, hi) = match ChiSquared::new(edf) {
                Ok(chi) => (
                    adev * (edf / chi.inverse_cdf(1.0 - lo_q)).sqrt(),
                    adev * (edf / chi.inverse_cdf(lo_q)).sqrt(),
                ),
                Err(_) => (0.0, f64::INFINITY),
            };
            AllanPoint {
                adev,
                edf,
                lo,
                hi,
                ..first[i]
            }
        })
        .collect())
}

/// Noise type at point `i` from the log-log slope across two neighbours on each side.
fn identify(raw: &[(f64, usize, f64)], i: usize) -> NoiseType {
    let slope = |a: usize, b: usize| {
        let (ta, _, da) = raw[a];
        let (tb, _, db) = raw[b];
        if da > 0.0 && db > 0.0 && tb > ta {
            (db / da).ln() / (tb / ta).ln()
        } else {
            -0.5
        }
    };
    let mu = match raw.len() {
        0 | 1 => -0.5,
        len => slope(i.saturating_sub(2), (i + 2).min(len - 1)),
    };
    if mu < -0.75 {
        NoiseType::WhiteAngle
    } else if mu < -0.25 {
        NoiseType::WhiteRate
    } else if mu < 0.25 {
        NoiseType::FlickerRate
    } else {
        NoiseType::RandomWalkRate
    }
}

/// Equivalent degrees of freedom of the overlapping Allan variance with `n` phase points and
/// cluster size `m` (Howe, Allan and Barnes 1981, as used by Stable32).
fn edf_overlapping(noise: NoiseType, n: f64, m: f64) -> f64 {
    match noise {
        NoiseType::WhiteAngle => (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)),
        NoiseType::WhiteRate => {
            (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m / (4.0 * m * m + 5.0)
        }
        NoiseType::FlickerRate => {
            if m <= 1.0 {
                2.0 * (n - 2.0) / (2.3 * n - 4.9)
            } else {
                5.0 * n * n / (4.0 * m * (n + 3.0 * m))
            }
        }
        NoiseType::RandomWalkRate => {
            (n - 2.0) / m * ((n - 1.0).powi(2) - 3.0 * m * (n - 1.0) + 4.0 * m * m)
                / (n - 3.0).powi(2)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flicker_floor_ratio_is_sqrt_2ln2_over_pi() {
        let r = (2.0 * std::f64::consts::LN_2 / std::f64::consts::PI).sqrt();
        assert!((r - FLICKER_FLOOR_RATIO).abs() < 1e-15);
    }

    #[test]
    fn cluster_sizes_are_increasing_and_bounded() {
        let m = log_spaced_cluster_sizes(10_000, 10);
        assert_eq!(m[0], 1);
        assert!(m.windows(2).all(|w| w[0] < w[1]));
        assert!(*m.last().unwrap() <= 10_000 / 3);
    }

    #[test]
    fn constant_ramp_has_zero_allan_deviation_for_a_constant_rate() {
        let rate = vec![3.0; 1000];
        let pts = overlapping_adev(&rate, 0.01, &[1, 10, 100], 0.95).unwrap();
        assert!(pts.iter().all(|p| p.adev < 1e-12));
    }

    #[test]
    fn alternating_signal_has_known_allan_deviation_at_m1() {
        // y = +-a alternating: theta second difference at m = 1 is dt (y1 - y0) = +-2 a dt,
        // so sigma^2 = (2 a dt)^2 / (2 dt^2) = 2 a^2.
        let a = 0.5;
        let rate: Vec<f64> = (0..1001).map(|k| if k % 2 == 0 { a } else { -a }).collect();
        let p = overlapping_adev(&rate, 0.1, &[1], 0.95).unwrap()[0];
        assert!((p.adev - (2.0f64).sqrt() * a).abs() < 1e-3, "{}", p.adev);
    }

    #[test]
    fn bad_inputs_name_the_parameter() {
        let e = overlapping_adev(&[1.0, 2.0, 3.0], 0.0, &[1], 0.95).unwrap_err();
        assert!(e.to_string().contains("dt"), "{e}");
        let e = overlapping_adev(&[1.0, f64::NAN, 3.0], 1.0, &[1], 0.95).unwrap_err();
        assert!(e.to_string().contains("rate[1]"), "{e}");
        let e = overlapping_adev(&[1.0, 2.0, 3.0], 1.0, &[2], 0.95).unwrap_err();
        assert!(e.to_string().contains("cluster_size"), "{e}");
        let e = overlapping_adev(&[1.0, 2.0, 3.0], 1.0, &[1], 1.5).unwrap_err();
        assert!(e.to_string().contains("confidence"), "{e}");
    }
}
