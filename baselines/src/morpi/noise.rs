//! The noise floor of MoRPI's peak guard: how large a peak white sensor noise alone can make.
//!
//! | symbol | meaning |
//! |---|---|
//! | s_k | the segmented signal (f_y [m/s^2] or w_z [rad/s]) at sample k |
//! | N | white-noise density of the sensor axis that measures s [unit/sqrt(Hz)] |
//! | f_s | sample rate \[Hz\] |
//! | sigma | white-noise standard deviation of one sample [unit] |
//! | m | samples in one window of [`QUIET_WINDOW_S`] |
//!
//! A peak must stand [`NOISE_PROMINENCE_SIGMAS`] sigma above its bases (the guard against
//! strides made of noise). sigma is the *sensor's*, never the spread of the moving signal: on a
//! real vehicle the motion and the vibration make the moving signal's sample-to-sample spread
//! larger than every stride peak (1.3-1.9 m/s^2 per sample on the MoRPINet runs, against
//! about 0.013 m/s^2 of DOT noise), and a guard at that spread refuses every real run.
//!
//! - **Known** ([`NoiseSource::Density`]): sigma = N sqrt(f_s), the discrete white noise of a
//!   density N sampled at f_s (docs/physics.md section 2); N comes from the configuration or
//!   the dataset's IMU figures (a datasheet, or a static window of the recording).
//! - **Unknown** ([`NoiseSource::QuietestWindow`]): sigma is estimated from the quietest
//!   window of [`QUIET_WINDOW_S`] of the run (non-overlapping windows; the whole run when it is
//!   shorter): the RMS of the first differences about their mean, / sqrt(2) (white noise of
//!   sigma has differences of sigma sqrt(2); a smooth motion adds little to the differences of
//!   a quiet window). A static or slow stretch gives about the sensor's noise; a run that is
//!   vigorous throughout gives more, so the guard is then conservative: MoRPI refuses rather
//!   than count vibration as strides, and the error says to give the sensor's density. The
//!   configured prominence alone is no fallback: white noise above it would make strides
//!   (tested in `morpi::tests`). For pure white noise the quietest of the windows reads low:
//!   median 0.86 sigma, lowest 0.79, over 120 runs of 5 minutes at 120 Hz (150 windows of 240
//!   samples each), so the guard then stands at 9.5 sigma or more, above the most prominent
//!   noise peak that passes MoRPI's spacing filter (7.6-8.6 sigma in ten of those runs).

use std::fmt;

/// A peak must stand out from its bases by this many white-noise sigmas. White noise alone
/// makes local maxima whose prominence reaches the range of the noise between higher peaks:
/// about 2 sqrt(2 ln n) sigma for n samples, 9.1 sigma for a 5-minute run at 120 Hz; 12 keeps
/// a straight or static run free of segments at any noise level (tested), while a swing of the
/// robot's snake (about 1 rad/s, 0.9 m/s^2) stands 700 and 70 sigmas above the Xsens DOT's
/// noise (0.0013 rad/s and 0.013 m/s^2 per sample at 120 Hz).
pub const NOISE_PROMINENCE_SIGMAS: f64 = 12.0;

/// Length of the windows searched for the quietest stretch when the sensor noise is unknown \[s\].
pub const QUIET_WINDOW_S: f64 = 2.0;

/// Where the noise sigma of the guard comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum NoiseSource {
    /// The sensor's white-noise density N [unit/sqrt(Hz)] at sample rate f_s \[Hz\].
    Density {
        /// N [unit/sqrt(Hz)].
        density: f64,
        /// f_s \[Hz\].
        sample_rate_hz: f64,
    },
    /// Estimated from the quietest window of the run, `[t_start, t_end]` \[s\].
    QuietestWindow {
        /// Window start \[s\].
        t_start: f64,
        /// Window end \[s\].
        t_end: f64,
    },
}

/// The noise sigma of the guard and where it comes from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NoiseFloor {
    /// sigma, one sample [signal unit].
    pub sigma: f64,
    /// Its source.
    pub source: NoiseSource,
}

impl NoiseFloor {
    /// The floor of a known density `density` [unit/sqrt(Hz)] at `sample_rate_hz`.
    pub fn from_density(density: f64, sample_rate_hz: f64) -> Self {
        Self {
            sigma: density * sample_rate_hz.sqrt(),
            source: NoiseSource::Density {
                density,
                sample_rate_hz,
            },
        }
    }

    /// The floor estimated from the quietest window of `signal` sampled at `times` (the same
    /// length) and `sample_rate_hz` (see the module doc).
    pub fn estimated(signal: &[f64], times: &[f64], sample_rate_hz: f64) -> Self {
        let m = ((QUIET_WINDOW_S * sample_rate_hz).round() as usize).max(3);
        let windows: Vec<(usize, usize)> = if signal.len() <= m {
            vec![(0, signal.len())]
        } else {
            (0..signal.len() / m)
                .map(|w| (w * m, (w + 1) * m))
                .collect()
        };
        let (sigma, (a, b)) = windows
            .into_iter()
            .map(|(a, b)| (difference_sigma(&signal[a..b]), (a, b)))
            .min_by(|x, y| x.0.total_cmp(&y.0))
            .unwrap_or((0.0, (0, 0)));
        let t = |k: usize| times.get(k).copied().unwrap_or(0.0);
        Self {
            sigma,
            source: NoiseSource::QuietestWindow {
                t_start: t(a),
                t_end: t(b.saturating_sub(1)),
            },
        }
    }

    /// The floor of a run: from `density` when it is known (finite and > 0), else estimated.
    pub fn of(density: Option<f64>, signal: &[f64], times: &[f64], sample_rate_hz: f64) -> Self {
        match density.filter(|d| d.is_finite() && *d > 0.0) {
            Some(d) => Self::from_density(d, sample_rate_hz),
            None => Self::estimated(signal, times, sample_rate_hz),
        }
    }

    /// The guard: [`NOISE_PROMINENCE_SIGMAS`] sigma [signal unit].
    pub fn guard(&self) -> f64 {
        NOISE_PROMINENCE_SIGMAS * self.sigma
    }
}

impl fmt::Display for NoiseFloor {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.source {
            NoiseSource::Density {
                density,
                sample_rate_hz,
            } => write!(
                f,
                "the sensor's white-noise sigma {:.3e} (density {density:.3e} /sqrt(Hz) at \
                 {sample_rate_hz:.1} Hz)",
                self.sigma
            ),
            NoiseSource::QuietestWindow { t_start, t_end } => write!(
                f,
                "the white-noise sigma {:.3e} estimated from the quietest {QUIET_WINDOW_S} s of \
                 the run ({t_start:.2}-{t_end:.2} s; the sensor's density is unknown: give it \
                 for the guard to use the sensor's noise)",
                self.sigma
            ),
        }
    }
}

/// The white-noise sigma of a stretch from its first differences: their RMS about their mean,
/// / sqrt(2); 0 for fewer than three samples.
pub fn difference_sigma(signal: &[f64]) -> f64 {
    if signal.len() < 3 {
        return 0.0;
    }
    let d: Vec<f64> = signal.windows(2).map(|w| w[1] - w[0]).collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n).sqrt() / std::f64::consts::SQRT_2
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_density_gives_density_times_root_rate() {
        // the Xsens DOT accelerometer, 120 ug/sqrt(Hz) at 120 Hz: 1.177e-3 * 10.954 = 0.01289
        let f = NoiseFloor::from_density(120e-6 * 9.806_65, 120.0);
        assert!((f.sigma - 0.012_891).abs() < 1e-6, "{}", f.sigma);
        assert!((f.guard() - 12.0 * f.sigma).abs() < 1e-15);
        // zero or non-finite: unknown, estimated (here from a flat signal: 0)
        let flat = [1.0; 10];
        let t: Vec<f64> = (0..10).map(|k| k as f64).collect();
        for d in [Some(0.0), Some(f64::NAN), None] {
            let f = NoiseFloor::of(d, &flat, &t, 1.0);
            assert!(matches!(f.source, NoiseSource::QuietestWindow { .. }));
            assert_eq!(f.sigma, 0.0);
        }
    }

    #[test]
    fn the_quietest_window_is_found() {
        // at 2 Hz a window is 4 samples; alternating +-1 except a quiet window (samples
        // 8..12) alternating +-0.1
        let fs = 2.0;
        let s: Vec<f64> = (0..16)
            .map(|k| {
                let a = if (8..12).contains(&k) { 0.1 } else { 1.0 };
                if k % 2 == 0 {
                    a
                } else {
                    -a
                }
            })
            .collect();
        let t: Vec<f64> = (0..16).map(|k| k as f64 / fs).collect();
        let f = NoiseFloor::estimated(&s, &t, fs);
        // the window's differences: -0.2, 0.2, -0.2 (mean -0.2/3, RMS about the mean
        // sqrt(0.04 - 0.04/9) = 0.18856); / sqrt(2) = 0.13333
        assert!((f.sigma - 0.133_333).abs() < 1e-5, "{}", f.sigma);
        assert_eq!(
            f.source,
            NoiseSource::QuietestWindow {
                t_start: 4.0,
                t_end: 5.5
            }
        );
        assert!(f.to_string().contains("quietest 2 s"), "{f}");
    }
}
