//! The integrated autocorrelation time of a measurement's error series: how many of its
//! samples carry one independent piece of information. The noise models of measurements whose
//! errors persist (a network's learned velocity in `pidr`, the NHC's constraint violation in
//! [`super::nhc_fit`]) use it: fused as if white, a persistent error would be averaged down
//! and the filter's covariance would shrink below the real error.
//!
//! # Legend
//!
//! | symbol | meaning |
//! |---|---|
//! | e_k | component i of the error at sample k of one series, centred on the pooled mean |
//! | C(L) | sum over the series of sum_k e_k e_(k+L) (the lag-L autocovariance, pooled) |
//! | rho(L) | C(L) / C(0) |
//! | tau | 1 + 2 sum_(L >= 1) rho(L): the integrated autocorrelation in samples |
//!
//! The sum runs while rho stays positive (the initial positive sequence; Geyer, *Practical
//! Markov chain Monte Carlo*, Statistical Science 7, 1992) and over fewer than a quarter of the
//! longest series' samples. Multiplied by the sample spacing, tau is the correlation time T_int
//! of the error; measurements fused every dt_u then each carry about dt_u / T_int independent
//! pieces of information, and the equivalent white noise has the variance times
//! max(1, T_int / dt_u) (Bar-Shalom, Li and Kirubarajan, 2001, section 8.2, coloured
//! measurement noise), [`correlation_factor`].

/// tau of component `i` of the error series (one per trajectory, each sample a `K`-vector,
/// centred on `mean`), in samples; 1 for a constant error or an empty input.
pub fn integrated_correlation<const K: usize>(
    series: &[Vec<[f64; K]>],
    i: usize,
    mean: f64,
) -> f64 {
    let c = |lag: usize| -> f64 {
        series
            .iter()
            .filter(|s| s.len() > lag)
            .map(|s| {
                s.iter()
                    .zip(&s[lag..])
                    .map(|(a, b)| (a[i] - mean) * (b[i] - mean))
                    .sum::<f64>()
            })
            .sum()
    };
    let c0 = c(0);
    if c0.is_nan() || c0 <= 0.0 {
        return 1.0;
    }
    let longest = series.iter().map(Vec::len).max().unwrap_or(0);
    let mut tau = 1.0;
    for lag in 1..(longest / 4).max(1) {
        let rho = c(lag) / c0;
        if rho.is_nan() || rho <= 0.0 {
            break;
        }
        tau += 2.0 * rho;
    }
    tau
}

/// max(1, T_int / dt_u): the factor on the variance of measurements fused every
/// `update_interval_s` whose error has the correlation time `correlation_time_s` (1 for a
/// non-finite or non-positive input).
pub fn correlation_factor(correlation_time_s: f64, update_interval_s: f64) -> f64 {
    let f = correlation_time_s / update_interval_s;
    if f.is_finite() {
        f.max(1.0)
    } else {
        1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    /// AR(1) series e_k = a e_{k-1} + w_k in component 0, white noise in component 1.
    fn series(a: f64, n: usize, runs: usize) -> Vec<Vec<[f64; 2]>> {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        (0..runs)
            .map(|_| {
                let mut e = 0.0;
                (0..n)
                    .map(|_| {
                        let w: f64 = StandardNormal.sample(&mut rng);
                        e = a * e + w;
                        [e, StandardNormal.sample(&mut rng)]
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn the_integrated_correlation_of_an_ar1_error_is_its_closed_form() {
        // 1 + 2 sum a^L = (1 + a) / (1 - a): 19 for a = 0.9, 1 for white noise
        let s = series(0.9, 4000, 4);
        let tau = integrated_correlation(&s, 0, 0.0);
        assert!((tau - 19.0).abs() < 3.0, "{tau}");
        let white = integrated_correlation(&s, 1, 0.0);
        assert!((white - 1.0).abs() < 0.1, "{white}");
        // a constant error has no spread about its mean: no factor
        assert_eq!(integrated_correlation(&[vec![[2.0; 2]; 50]], 0, 2.0), 1.0);
        assert_eq!(integrated_correlation::<2>(&[], 0, 0.0), 1.0);
    }

    #[test]
    fn the_factor_counts_independent_updates() {
        assert_eq!(correlation_factor(4.0, 0.2), 20.0);
        // updates sparser than the correlation time are independent
        assert_eq!(correlation_factor(4.0, 10.0), 1.0);
        assert_eq!(correlation_factor(f64::NAN, 1.0), 1.0);
        assert_eq!(correlation_factor(1.0, 0.0), 1.0);
    }
}
