//! The network's input: one window of IMU samples in the body frame at the window's end.
//!
//! # Legend
//!
//! | symbol | meaning | here |
//! |---|---|---|
//! | N | samples per window, round(T_w f_s) | [`WindowLayout::samples`] |
//! | k | index of the window's last sample (the epoch the output belongs to) | `end` |
//! | C_i | rotation from the body frame at sample i to the body frame at k (gyro only) | |
//! | theta_i | trapezoidal rotation increment (w_i + w_i+1) dt / 2 | |
//! | f~_i, w~_i | C_i f_i, C_i w_i | |
//! | B | sub-blocks of the window | [`WindowLayout::blocks`] |
//! | J | spectral bins j / T_w, j = 1..J, up to `max_frequency_hz` and below Nyquist | [`WindowLayout::bins`] |
//!
//! # Why the body frame at the window's end
//!
//! A body frame does not depend on the absolute heading (or position), so a network that reads
//! it can only learn local motion: the same turn gives the same input in any direction. The
//! relative rotations C_i come from the window's own gyro samples (C_k = I,
//! C_i = C_i+1 exp(-[theta_i x])), so the input needs no attitude estimate at all; gravity stays
//! in f~ and tells the network the tilt. The output (body-frame velocity at k) is in the same
//! frame. This is the heading-free choice of the issue ("gravity-aligned with the yaw removed"
//! would need the filter's roll and pitch at every window; on level robots both coincide).
//!
//! # Features, in order (all computed in f64)
//!
//! 1. per block b = 0..B: mean of f~ (3) and of w~ (3) over the block's samples;
//! 2. per accelerometer axis: ln(1e-3 + |X_j|), X_j = (2 / N) sum_i (f~_i - mean) e^(-2 pi i j i / N),
//!    the amplitude spectrum (vibration lines whose frequency follows speed, docs/physics.md
//!    section 10);
//! 3. per accelerometer axis: ln(1e-3 + std of f~) (broadband vibration level);
//! 4. the centripetal speed v_c = mean(f_y) mean(w_z) / (mean(w_z)^2 + eps^2), eps = 0.05 rad/s, from
//!    the body-frame samples as measured (not rotated):
//!    in a turn at rate w_z a vehicle at forward speed v feels f_y = v w_z, the only speed
//!    information an ideal IMU has on a level path (docs/physics.md section 8).

use super::config::WindowConfig;
use crate::error::{Error, Result};
use nalgebra::{Matrix3, Rotation3, Vector3};
use nav::ImuSample;
use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use std::sync::Arc;

/// Regulariser of the centripetal speed feature \[rad/s\].
pub const CENTRIPETAL_EPS_RAD_PER_S: f64 = 0.05;
/// Floor inside the logarithm of the spectral and spread features [m/s^2].
pub const LOG_FLOOR_MPS2: f64 = 1e-3;

/// The real-input FFT of one window length (`realfft`, a plan shared by every window).
#[derive(Clone)]
struct Fft(Arc<dyn RealToComplex<f64>>);

impl Fft {
    fn new(samples: usize) -> Self {
        Self(RealFftPlanner::<f64>::new().plan_fft_forward(samples))
    }
}

impl std::fmt::Debug for Fft {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Fft({})", self.0.len())
    }
}

impl PartialEq for Fft {
    fn eq(&self, other: &Self) -> bool {
        self.0.len() == other.0.len()
    }
}

/// The shape of one window's features at one IMU rate.
#[derive(Clone, Debug, PartialEq)]
pub struct WindowLayout {
    samples: usize,
    blocks: usize,
    bins: usize,
    rate_hz: f64,
    fft: Fft,
}

/// The gyro's rotation increments of a stretch of an IMU stream: exp(-[theta_i x]) between
/// samples i and i + 1, computed once so that overlapping windows share them.
#[derive(Clone, Debug)]
pub(crate) struct Increments {
    first: usize,
    m: Vec<Matrix3<f64>>,
}

impl Increments {
    /// The increments of the sample pairs (i, i + 1) for i in `range` (clipped to the stream).
    pub(crate) fn of(imu: &[ImuSample], range: std::ops::Range<usize>) -> Self {
        use rayon::prelude::*;
        let end = range.end.min(imu.len().saturating_sub(1));
        let first = range.start.min(end);
        let m = (first..end)
            .into_par_iter()
            .map(|i| Rotation3::new(-theta(imu, i)).into_inner())
            .collect();
        Self { first, m }
    }

    fn get(&self, i: usize) -> Option<&Matrix3<f64>> {
        self.m.get(i.checked_sub(self.first)?)
    }
}

/// The trapezoidal rotation increment between samples i and i + 1 [rad].
pub(crate) fn theta(imu: &[ImuSample], i: usize) -> Vector3<f64> {
    let dt = imu[i + 1].t - imu[i].t;
    0.5 * (imu[i].w_b.vector() + imu[i + 1].w_b.vector()) * dt
}

/// Buffers of one feature computation (reused across windows).
#[derive(Debug, Default)]
pub(crate) struct Scratch {
    f: Vec<Vector3<f64>>,
    w: Vec<Vector3<f64>>,
    input: Vec<f64>,
    spectrum: Vec<Complex<f64>>,
    fft: Vec<Complex<f64>>,
}

impl WindowLayout {
    /// The layout of `config` for IMU data at `rate_hz`.
    ///
    /// # Errors
    /// [`Error::InvalidConfig`] when a window holds fewer samples than blocks, or fewer than
    /// 4 samples.
    pub fn new(config: &WindowConfig, rate_hz: f64) -> Result<Self> {
        let samples = (config.window_s() * rate_hz).round() as usize;
        if samples < 4 || samples < config.blocks() {
            return Err(crate::error::invalid(
                "window.window_s",
                config.window_s(),
                &format!(
                    "a window of at least 4 samples and at least `blocks` = {} at the IMU rate {rate_hz:.1} Hz",
                    config.blocks()
                ),
            ));
        }
        let t_w = samples as f64 / rate_hz;
        let by_frequency = (config.max_frequency_hz() * t_w).floor() as usize;
        let bins = by_frequency.min((samples - 1) / 2);
        Ok(Self {
            samples,
            blocks: config.blocks(),
            bins,
            rate_hz,
            fft: Fft::new(samples),
        })
    }

    /// N, samples per window.
    pub fn samples(&self) -> usize {
        self.samples
    }
    /// B, sub-blocks.
    pub fn blocks(&self) -> usize {
        self.blocks
    }
    /// J, spectral bins per axis.
    pub fn bins(&self) -> usize {
        self.bins
    }
    /// The IMU rate the layout is for \[Hz\].
    pub fn rate_hz(&self) -> f64 {
        self.rate_hz
    }
    /// Number of features.
    pub fn input_dim(&self) -> usize {
        6 * self.blocks + 3 * self.bins + 3 + 1
    }

    /// The first sample index that ends a full window.
    pub fn first_end(&self) -> usize {
        self.samples - 1
    }

    /// The samples of the window ending at `end`, or an error when it does not fit.
    fn window(&self, imu: &[ImuSample], end: usize) -> Result<std::ops::Range<usize>> {
        if end < self.first_end() || end >= imu.len() {
            return Err(Error::InvalidData {
                trajectory: "window".into(),
                reason: format!(
                    "a window of {} samples cannot end at sample {end} of {}",
                    self.samples,
                    imu.len()
                ),
            });
        }
        Ok(end + 1 - self.samples..end + 1)
    }

    /// The features of the window ending at sample `end`.
    ///
    /// # Errors
    /// [`Error::InvalidData`] when `end` has fewer than N - 1 samples before it.
    pub fn features(&self, imu: &[ImuSample], end: usize) -> Result<Vec<f64>> {
        let range = self.window(imu, end)?;
        let inc = Increments::of(imu, range);
        self.features_with(imu, end, &inc, &mut Scratch::default())
    }

    /// The features of the window ending at `end` with the stream's increments `inc`
    /// (covering the window) and reusable buffers.
    ///
    /// # Errors
    /// [`Error::InvalidData`] when the window does not fit or `inc` does not cover it.
    pub(crate) fn features_with(
        &self,
        imu: &[ImuSample],
        end: usize,
        inc: &Increments,
        scratch: &mut Scratch,
    ) -> Result<Vec<f64>> {
        let range = self.window(imu, end)?;
        let start = range.start;
        let raw = &imu[range];
        let n = self.samples;
        let Scratch {
            f,
            w,
            input,
            spectrum,
            fft,
        } = scratch;
        // the body frame at the end: C_k = I, C_i = C_i+1 exp(-[theta_i x])
        f.resize(n, Vector3::zeros());
        w.resize(n, Vector3::zeros());
        let mut c = Matrix3::identity();
        for i in (0..n).rev() {
            if i + 1 < n {
                let m = inc.get(start + i).ok_or_else(|| Error::InvalidData {
                    trajectory: "window".into(),
                    reason: format!("no rotation increment at sample {}", start + i),
                })?;
                c *= *m;
            }
            f[i] = c * raw[i].f_b.vector();
            w[i] = c * raw[i].w_b.vector();
        }
        let mut out = Vec::with_capacity(self.input_dim());
        for b in 0..self.blocks {
            let (lo, hi) = (b * n / self.blocks, (b + 1) * n / self.blocks);
            let m = (hi - lo) as f64;
            let mf: Vector3<f64> = f[lo..hi].iter().sum::<Vector3<f64>>() / m;
            let mw: Vector3<f64> = w[lo..hi].iter().sum::<Vector3<f64>>() / m;
            out.extend_from_slice(mf.as_slice());
            out.extend_from_slice(mw.as_slice());
        }
        let mean_f: Vector3<f64> = f.iter().sum::<Vector3<f64>>() / n as f64;
        input.resize(n, 0.0);
        spectrum.resize(n / 2 + 1, Complex::default());
        fft.resize(self.fft.0.get_scratch_len(), Complex::default());
        for a in 0..3 {
            for (x, v) in input.iter_mut().zip(f.iter()) {
                *x = v[a] - mean_f[a];
            }
            self.fft
                .0
                .process_with_scratch(input, spectrum, fft)
                .map_err(|e| Error::InvalidData {
                    trajectory: "window".into(),
                    reason: format!("spectrum: {e}"),
                })?;
            for x in &spectrum[1..=self.bins] {
                let amplitude = 2.0 / n as f64 * x.norm();
                out.push((LOG_FLOOR_MPS2 + amplitude).ln());
            }
        }
        for a in 0..3 {
            let var = f.iter().map(|v| (v[a] - mean_f[a]).powi(2)).sum::<f64>() / n as f64;
            out.push((LOG_FLOOR_MPS2 + var.sqrt()).ln());
        }
        // the centripetal relation holds in the body frame at each instant: raw body means
        let fy = raw.iter().map(|s| s.f_b.y()).sum::<f64>() / n as f64;
        let wz = raw.iter().map(|s| s.w_b.z()).sum::<f64>() / n as f64;
        out.push(fy * wz / (wz * wz + CENTRIPETAL_EPS_RAD_PER_S.powi(2)));
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::Vec3;

    fn layout(rate: f64) -> WindowLayout {
        WindowLayout::new(&WindowConfig::default(), rate).unwrap()
    }

    fn stream(rate: f64, n: usize, f: impl Fn(f64) -> [f64; 3], w: [f64; 3]) -> Vec<ImuSample> {
        (0..n)
            .map(|k| {
                let t = k as f64 / rate;
                let a = f(t);
                ImuSample {
                    t,
                    f_b: Vec3::new(a[0], a[1], a[2]),
                    w_b: Vec3::new(w[0], w[1], w[2]),
                }
            })
            .collect()
    }

    #[test]
    fn a_sinusoid_shows_in_its_bin_with_its_amplitude() {
        let l = layout(100.0);
        assert_eq!((l.samples(), l.bins()), (200, 40));
        // 3 Hz = bin 6 of a 2 s window, amplitude 0.2 m/s^2 on x, at rest otherwise
        let imu = stream(
            100.0,
            400,
            |t| {
                [
                    0.2 * (2.0 * std::f64::consts::PI * 3.0 * t).sin(),
                    0.0,
                    -9.8,
                ]
            },
            [0.0; 3],
        );
        let x = l.features(&imu, 399).unwrap();
        assert_eq!(x.len(), l.input_dim());
        let spectrum_x = &x[6 * l.blocks()..][..l.bins()];
        let peak = spectrum_x
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap()
            .0;
        assert_eq!(peak + 1, 6);
        let amplitude = spectrum_x[peak].exp() - LOG_FLOOR_MPS2;
        assert!((amplitude - 0.2).abs() < 1e-9, "{amplitude}");
    }

    #[test]
    fn the_features_do_not_depend_on_heading_and_see_the_turn() {
        // a steady right turn at 0.3 rad/s and 0.5 m/s: f_y = v w_z in the body frame, whatever
        // the heading; the rotated f~ of earlier samples differs, the block means show it
        let v = 0.5;
        let wz = 0.3;
        let imu = stream(120.0, 300, |_| [0.0, v * wz, -9.8], [0.0, 0.0, wz]);
        let l = layout(120.0);
        let x = l.features(&imu, 299).unwrap();
        let vc = *x.last().unwrap();
        assert!((vc - v * wz * wz / (wz * wz + 0.0025)).abs() < 1e-9, "{vc}");
        // the last block's mean f~ is close to the body values; the first is rotated by
        // about w_z * 1.8 s
        let last = &x[6 * (l.blocks() - 1)..][..3];
        assert!((last[1] - v * wz).abs() < 0.01, "{last:?}");
        let first = &x[0..3];
        let angle = -wz * (2.0 - 0.1);
        let expected_x = -(v * wz) * angle.sin();
        assert!(
            (first[0] - expected_x).abs() < 0.01,
            "{first:?} vs {expected_x}"
        );
    }

    /// The features as first written: a fresh exponential per sample and window, the spectrum
    /// by the direct DFT sum X_j = sum_i x_i e^(-2 pi i j i / N).
    fn features_direct(l: &WindowLayout, imu: &[ImuSample], end: usize) -> Vec<f64> {
        let n = l.samples();
        let window = &imu[end + 1 - n..=end];
        let mut f = vec![Vector3::zeros(); n];
        let mut w = vec![Vector3::zeros(); n];
        let mut c = Matrix3::identity();
        for i in (0..n).rev() {
            if i + 1 < n {
                let dt = window[i + 1].t - window[i].t;
                let theta = 0.5 * (window[i].w_b.vector() + window[i + 1].w_b.vector()) * dt;
                c *= Rotation3::new(-theta).into_inner();
            }
            f[i] = c * window[i].f_b.vector();
            w[i] = c * window[i].w_b.vector();
        }
        let mut out = Vec::new();
        for b in 0..l.blocks() {
            let (lo, hi) = (b * n / l.blocks(), (b + 1) * n / l.blocks());
            let m = (hi - lo) as f64;
            out.extend_from_slice((f[lo..hi].iter().sum::<Vector3<f64>>() / m).as_slice());
            out.extend_from_slice((w[lo..hi].iter().sum::<Vector3<f64>>() / m).as_slice());
        }
        let mean_f: Vector3<f64> = f.iter().sum::<Vector3<f64>>() / n as f64;
        for a in 0..3 {
            for j in 1..=l.bins() {
                let (mut re, mut im) = (0.0, 0.0);
                for (i, v) in f.iter().enumerate() {
                    let angle = 2.0 * std::f64::consts::PI * (j * i) as f64 / n as f64;
                    re += (v[a] - mean_f[a]) * angle.cos();
                    im -= (v[a] - mean_f[a]) * angle.sin();
                }
                out.push((LOG_FLOOR_MPS2 + 2.0 / n as f64 * re.hypot(im)).ln());
            }
        }
        for a in 0..3 {
            let var = f.iter().map(|v| (v[a] - mean_f[a]).powi(2)).sum::<f64>() / n as f64;
            out.push((LOG_FLOOR_MPS2 + var.sqrt()).ln());
        }
        let fy = window.iter().map(|s| s.f_b.y()).sum::<f64>() / n as f64;
        let wz = window.iter().map(|s| s.w_b.z()).sum::<f64>() / n as f64;
        out.push(fy * wz / (wz * wz + CENTRIPETAL_EPS_RAD_PER_S.powi(2)));
        out
    }

    #[test]
    fn shared_increments_and_the_fft_give_the_direct_features() {
        // a vibrating vehicle in a wobbling turn: block means, spread and centripetal speed are
        // the same bits as the direct computation; the spectrum differs by the rounding of two
        // summation orders only
        let rate = 120.0;
        let imu: Vec<ImuSample> = (0..900)
            .map(|k| {
                let t = k as f64 / rate;
                ImuSample {
                    t,
                    f_b: Vec3::new(
                        0.3 * (7.0 * t).sin() + 0.05 * (93.0 * t).sin(),
                        0.2 + 0.1 * (11.0 * t).cos(),
                        -9.8 + 0.2 * (51.0 * t).sin(),
                    ),
                    w_b: Vec3::new(
                        0.02 * (3.0 * t).sin(),
                        0.01 * t.cos(),
                        0.3 + 0.1 * (0.5 * t).sin(),
                    ),
                }
            })
            .collect();
        let l = layout(rate);
        let inc = Increments::of(&imu, 0..imu.len());
        let mut scratch = Scratch::default();
        let spectral = 6 * l.blocks()..6 * l.blocks() + 3 * l.bins();
        let mut worst = 0.0f64;
        for end in [239, 240, 500, 899] {
            let fast = l.features_with(&imu, end, &inc, &mut scratch).unwrap();
            assert_eq!(fast, l.features(&imu, end).unwrap());
            let direct = features_direct(&l, &imu, end);
            assert_eq!(fast.len(), direct.len());
            for (j, (a, b)) in fast.iter().zip(&direct).enumerate() {
                if spectral.contains(&j) {
                    worst = worst.max((a - b).abs());
                } else {
                    assert_eq!(a.to_bits(), b.to_bits(), "feature {j}");
                }
            }
        }
        // ln(1e-3 + |X|) of amplitudes up to 0.3 m/s^2 summed over 240 samples
        assert!(worst < 1e-11, "spectral features differ by {worst}");
        eprintln!("largest difference of a spectral feature: {worst:e}");
    }

    #[test]
    fn increments_that_do_not_cover_the_window_are_an_error() {
        let imu = stream(100.0, 400, |_| [0.0, 0.0, -9.8], [0.0, 0.0, 0.1]);
        let l = layout(100.0);
        let inc = Increments::of(&imu, 250..400);
        assert!(l
            .features_with(&imu, 399, &inc, &mut Scratch::default())
            .is_err());
    }

    #[test]
    fn windows_that_do_not_fit_are_errors() {
        let l = layout(100.0);
        let imu = stream(100.0, 150, |_| [0.0, 0.0, -9.8], [0.0; 3]);
        assert!(l.features(&imu, 149).is_err());
        let short = super::super::config::WindowSpec::from_toml_str("window_s = 0.02").unwrap();
        assert!(WindowLayout::new(&short, 100.0).is_err());
    }
}
