//! Robust statistics shared by the metrics and MoRPI: the median and the standard deviation
//! estimated from the median absolute deviation (MAD / 0.6745, exact for Gaussian data and
//! blind to a few outliers or a smooth trend in a differenced signal).

/// The median of `v` (the upper median for an even count; 0 for an empty slice). Reorders `v`.
pub fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mid = v.len() / 2;
    *v.select_nth_unstable_by(mid, f64::total_cmp).1
}

/// The standard deviation of `v` from its median absolute deviation: MAD / 0.6745.
pub fn mad_sigma(mut v: Vec<f64>) -> f64 {
    let m = median(&mut v);
    let mut dev: Vec<f64> = v.iter().map(|x| (x - m).abs()).collect();
    median(&mut dev) / 0.6745
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mad_sigma_ignores_outliers() {
        // +-1 around 10 (MAD 1) with two wild values
        let v = vec![9.0, 11.0, 9.0, 11.0, 10.0, 1e9, -1e9, 9.0, 11.0];
        assert!((mad_sigma(v) - 1.0 / 0.6745).abs() < 1e-12);
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&mut []), 0.0);
    }
}
