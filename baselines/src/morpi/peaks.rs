//! Peak detection with the semantics of `scipy.signal.find_peaks` (SciPy 1.x), written from its
//! documented definitions: local maxima (flat tops resolved to their middle sample, rounded
//! down), then the height filter, the minimum-distance filter (higher peaks first), the
//! prominence filter and the width filter, in that order.
//!
//! - **Prominence**: from the peak, walk left and right until a strictly higher sample (or the
//!   signal end); the lowest sample on each side is that side's base; the prominence is the peak
//!   height minus the higher of the two bases.
//! - **Width** at `rel_height`: the distance between the two crossings, linearly interpolated,
//!   of the level `x[peak] - prominence * rel_height`, searched no further than the bases.
//!   `rel_height = 1` is the width at the full base (the MoRPI reference setting).
//! - **Distance**: peaks closer than `min_distance` samples to a higher kept peak are removed;
//!   equal heights are ranked by position (the later sample wins), where SciPy's order is that
//!   of an unstable sort.
//!
//! Thresholds here are in samples and signal units; [`super::hyperparams`] converts the
//! configured seconds with the sample rate.

/// Selection thresholds (each one optional, as in SciPy).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PeakCriteria {
    /// Minimum peak height (signal units).
    pub min_height: Option<f64>,
    /// Minimum prominence (signal units).
    pub min_prominence: Option<f64>,
    /// Minimum width \[samples\], measured at `rel_height`.
    pub min_width: Option<f64>,
    /// Relative height at which the width is measured (SciPy's default 0.5; MoRPI uses 1).
    pub rel_height: f64,
    /// Minimum distance between peaks \[samples\] (>= 1).
    pub min_distance: Option<usize>,
}

impl Default for PeakCriteria {
    fn default() -> Self {
        Self {
            min_height: None,
            min_prominence: None,
            min_width: None,
            rel_height: 0.5,
            min_distance: None,
        }
    }
}

/// One detected peak with its properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Peak {
    /// Sample index.
    pub index: usize,
    /// Signal value at the peak.
    pub height: f64,
    /// Prominence.
    pub prominence: f64,
    /// Index of the left base.
    pub left_base: usize,
    /// Index of the right base.
    pub right_base: usize,
    /// Width at `rel_height` \[samples\].
    pub width: f64,
    /// Interpolated left crossing \[samples\].
    pub left_ip: f64,
    /// Interpolated right crossing \[samples\].
    pub right_ip: f64,
}

/// Indices of the local maxima of `x`; a flat top counts once, at its middle (rounded down).
/// The first and last samples are never maxima.
pub fn local_maxima(x: &[f64]) -> Vec<usize> {
    let mut out = Vec::new();
    if x.len() < 3 {
        return out;
    }
    let i_max = x.len() - 1;
    let mut i = 1;
    while i < i_max {
        if x[i - 1] < x[i] {
            let mut ahead = i + 1;
            while ahead < i_max && x[ahead] == x[i] {
                ahead += 1;
            }
            if x[ahead] < x[i] {
                out.push((i + ahead - 1) / 2);
                i = ahead;
            }
        }
        i += 1;
    }
    out
}

/// Prominence of the peak at `peak` and its (left, right) base indices.
pub fn prominence(x: &[f64], peak: usize) -> (f64, usize, usize) {
    let top = x[peak];
    let (mut left_min, mut left_base) = (top, peak);
    let mut i = peak;
    loop {
        if x[i] > top {
            break;
        }
        if x[i] < left_min {
            left_min = x[i];
            left_base = i;
        }
        if i == 0 {
            break;
        }
        i -= 1;
    }
    let (mut right_min, mut right_base) = (top, peak);
    for (j, &v) in x.iter().enumerate().skip(peak) {
        if v > top {
            break;
        }
        if v < right_min {
            right_min = v;
            right_base = j;
        }
    }
    (top - left_min.max(right_min), left_base, right_base)
}

/// Width of a peak at `rel_height` of its prominence: (width, left crossing, right crossing),
/// the crossings linearly interpolated, in samples.
pub fn width(
    x: &[f64],
    peak: usize,
    prominence: f64,
    bases: (usize, usize),
    rel_height: f64,
) -> (f64, f64, f64) {
    let (left_base, right_base) = bases;
    let level = x[peak] - prominence * rel_height;
    let mut i = peak;
    while left_base < i && level < x[i] {
        i -= 1;
    }
    let mut left_ip = i as f64;
    if x[i] < level {
        left_ip += (level - x[i]) / (x[i + 1] - x[i]);
    }
    let mut i = peak;
    while i < right_base && level < x[i] {
        i += 1;
    }
    let mut right_ip = i as f64;
    if x[i] < level {
        right_ip -= (level - x[i]) / (x[i - 1] - x[i]);
    }
    (right_ip - left_ip, left_ip, right_ip)
}

/// Keeps peaks at least `distance` samples apart, higher ones first.
fn select_by_distance(x: &[f64], peaks: &[usize], distance: usize) -> Vec<bool> {
    let n = peaks.len();
    let mut keep = vec![true; n];
    let mut order: Vec<usize> = (0..n).collect();
    // ascending by height, ties by position; processed from the back (highest first)
    order.sort_by(|&a, &b| x[peaks[a]].total_cmp(&x[peaks[b]]).then(a.cmp(&b)));
    for &j in order.iter().rev() {
        if !keep[j] {
            continue;
        }
        let mut k = j;
        while k > 0 && peaks[j] - peaks[k - 1] < distance {
            keep[k - 1] = false;
            k -= 1;
        }
        let mut k = j + 1;
        while k < n && peaks[k] - peaks[j] < distance {
            keep[k] = false;
            k += 1;
        }
    }
    keep
}

/// Finds the peaks of `x` that satisfy `criteria` (SciPy `find_peaks` order of filters).
pub fn find_peaks(x: &[f64], criteria: &PeakCriteria) -> Vec<Peak> {
    let mut peaks = local_maxima(x);
    if let Some(h) = criteria.min_height {
        peaks.retain(|&p| x[p] >= h);
    }
    if let Some(d) = criteria.min_distance.filter(|&d| d > 1) {
        let keep = select_by_distance(x, &peaks, d);
        peaks = peaks
            .into_iter()
            .zip(keep)
            .filter_map(|(p, k)| k.then_some(p))
            .collect();
    }
    peaks
        .into_iter()
        .filter_map(|p| {
            let (prom, lb, rb) = prominence(x, p);
            if criteria.min_prominence.is_some_and(|m| prom < m) {
                return None;
            }
            let (w, lip, rip) = width(x, p, prom, (lb, rb), criteria.rel_height);
            if criteria.min_width.is_some_and(|m| w < m) {
                return None;
            }
            Some(Peak {
                index: p,
                height: x[p],
                prominence: prom,
                left_base: lb,
                right_base: rb,
                width: w,
                left_ip: lip,
                right_ip: rip,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn indices(p: &[Peak]) -> Vec<usize> {
        p.iter().map(|p| p.index).collect()
    }

    #[test]
    fn local_maxima_resolve_flat_tops_to_the_middle() {
        // scipy: find_peaks([0, 1, 1, 1, 0, 2, 2, 0, 3]) -> [2, 5] (the end sample is no peak)
        let x = [0.0, 1.0, 1.0, 1.0, 0.0, 2.0, 2.0, 0.0, 3.0];
        assert_eq!(local_maxima(&x), vec![2, 5]);
        // a plateau that runs into the end is not a peak
        assert!(local_maxima(&[0.0, 1.0, 1.0]).is_empty());
    }

    #[test]
    fn prominence_matches_the_scipy_documentation_example() {
        // x = [0, 3, 1, 4, 0, 2, 0]: peaks 1, 3, 5 with prominences 2, 4, 2 (hand: peak 1's
        // left walk stops at 0 (min 0), right walk meets 4 > 3 after min 1: base max(0, 1) = 1)
        let x = [0.0, 3.0, 1.0, 4.0, 0.0, 2.0, 0.0];
        let p: Vec<_> = local_maxima(&x)
            .iter()
            .map(|&i| prominence(&x, i))
            .collect();
        assert_eq!(p[0], (2.0, 0, 2));
        assert_eq!(p[1], (4.0, 0, 4));
        assert_eq!(p[2], (2.0, 4, 6));
    }

    #[test]
    fn width_interpolates_the_crossings() {
        // triangle 0, 1, 2, 1, 0: at rel_height 0.5 the level 1 is crossed at samples 1 and 3;
        // at rel_height 1 (full base) at 0 and 4; at 0.25 (level 1.5) at 1.5 and 2.5
        let x = [0.0, 1.0, 2.0, 1.0, 0.0];
        let (prom, lb, rb) = prominence(&x, 2);
        assert_eq!((prom, lb, rb), (2.0, 0, 4));
        assert_eq!(width(&x, 2, prom, (lb, rb), 0.5), (2.0, 1.0, 3.0));
        assert_eq!(width(&x, 2, prom, (lb, rb), 1.0), (4.0, 0.0, 4.0));
        assert_eq!(width(&x, 2, prom, (lb, rb), 0.25), (1.0, 1.5, 2.5));
    }

    #[test]
    fn distance_keeps_the_higher_of_close_peaks() {
        // peaks at 1 (h 2), 3 (h 3), 7 (h 1): distance 3 removes 1; 7 is 4 away from 3
        let x = [0.0, 2.0, 0.0, 3.0, 0.0, 0.0, 0.0, 1.0, 0.0];
        let c = PeakCriteria {
            min_distance: Some(3),
            ..PeakCriteria::default()
        };
        assert_eq!(indices(&find_peaks(&x, &c)), vec![3, 7]);
        let c = PeakCriteria {
            min_distance: Some(5),
            ..PeakCriteria::default()
        };
        assert_eq!(indices(&find_peaks(&x, &c)), vec![3]);
    }

    #[test]
    fn distance_is_applied_before_the_width_filter() {
        // the tall narrow spike at 2 (half-height width 1.06 by hand) removes the broad bump at
        // 4 (prominence 0.5, half-height width 1.67) by distance, then fails the width test
        // itself, so nothing survives (SciPy's filter order)
        let x = [0.0, 0.0, 5.0, 0.5, 1.0, 0.9, 0.0];
        let c = PeakCriteria {
            min_distance: Some(3),
            min_width: Some(1.5),
            ..PeakCriteria::default()
        };
        assert!(find_peaks(&x, &c).is_empty());
        let c = PeakCriteria {
            min_width: Some(1.5),
            ..PeakCriteria::default()
        };
        let p = find_peaks(&x, &c);
        assert_eq!(indices(&p), vec![4]);
        assert!((p[0].width - (6.0 - 0.75 / 0.9 - 3.5)).abs() < 1e-12);
    }

    #[test]
    fn height_and_prominence_thresholds_filter_independently() {
        // x: peaks at 2 (h 3, prom 3), 5 (h 2.5, prom 0.5 above the saddle 2), 8 (h 1, prom 1)
        let x = [0.0, 1.0, 3.0, 2.0, 2.2, 2.5, 0.5, 0.0, 1.0, 0.0];
        let c = PeakCriteria {
            min_height: Some(2.0),
            ..PeakCriteria::default()
        };
        assert_eq!(indices(&find_peaks(&x, &c)), vec![2, 5]);
        let c = PeakCriteria {
            min_prominence: Some(0.9),
            ..PeakCriteria::default()
        };
        assert_eq!(indices(&find_peaks(&x, &c)), vec![2, 8]);
        let p = find_peaks(&x, &PeakCriteria::default());
        assert!((p[1].prominence - 0.5).abs() < 1e-12);
    }

    #[test]
    fn sine_gives_one_peak_per_period() {
        let fs = 120.0;
        let x: Vec<f64> = (0..(10.0 * fs) as usize)
            .map(|k| (2.0 * std::f64::consts::PI * 0.5 * k as f64 / fs).sin())
            .collect();
        let c = PeakCriteria {
            min_prominence: Some(0.9),
            min_distance: Some(100),
            ..PeakCriteria::default()
        };
        let p = find_peaks(&x, &c);
        // 0.5 Hz for 10 s: peaks at 0.5, 2.5, ..., 8.5 s
        assert_eq!(p.len(), 5);
        assert_eq!(p[0].index, 60);
        // the first peak's left base is the signal start (sin 0 = 0); later ones span a trough
        assert!((p[0].prominence - 1.0).abs() < 1e-3);
        assert!((p[1].prominence - 2.0).abs() < 1e-3);
    }
}
