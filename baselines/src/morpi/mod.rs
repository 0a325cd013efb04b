//! MoRPI: mobile-robot pure inertial navigation for periodic (snake) motion (Etzion and Klein
//! 2022), variants A (lateral specific force f_y) and G (yaw rate w_z), as the public reference
//! code does it (docs/physics.md section 4).
//!
//! 1. Peaks of the signal, scipy-style ([`peaks`]), with thresholds in seconds converted at the
//!    run's sample rate ([`hyperparams`]) and a guard of 12 sigma of the sensor's white noise
//!    against strides made of noise ([`noise`]); the first and last samples close the outer
//!    segments.
//! 2. Segment length d_j = k (max s - min s)^(1/4) over each peak-to-peak segment (a
//!    Weinberg-style stride law); k from [`MorpiCalibration::fit`] on training runs only.
//! 3. Heading from the gyro-integrated DCM: circular mean over the segment by default, or the
//!    reference code's straight-route prior ([`heading`]).
//! 4. Position at each segment end; none in between ([`algorithm`]).
//!
//! **Where it works and where it cannot.** The stride law needs one signal period per
//! displacement of known length: periodic swinging at a speed, period and amplitude related as
//! in the training runs. On a plain circle or straight line without swinging, f_y and w_z are
//! constant: there are no peaks, the whole run is one segment whose range is sensor noise, and
//! the distance is meaningless. The paper's R2/R3 circles are such runs, which is why MoRPI is
//! worse than the 2D INS there.

pub mod algorithm;
pub mod calibration;
pub mod heading;
pub mod hyperparams;
pub mod noise;
pub mod peaks;

pub use algorithm::{
    noise_floor, sample_rate, segments, Morpi, MorpiSegment, MorpiSolution, SegmentBounds,
};
pub use calibration::{MorpiCalibration, TrainingRun};
pub use hyperparams::{
    HeadingMode, HeadingSpec, MorpiASpec, MorpiGSpec, MorpiParams, MorpiVariant,
};
pub use noise::{NoiseFloor, NoiseSource, NOISE_PROMINENCE_SIGMAS, QUIET_WINDOW_S};
pub use peaks::{find_peaks, Peak, PeakCriteria};

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{evaluate_at_estimate_epochs, polyline_length, ErrorPlane};
    use nav::{Euler, ImuSample, Navigator, PoseSample, Vec3};
    use std::f64::consts::PI;

    const FS: f64 = 120.0;

    /// A level snake run built by hand: constant speed v, heading psi0 + A sin(2 pi t / T).
    /// Body: f_x = 0, f_y = v psi' (centripetal), w_z = psi'. Truth by fine trapezoid.
    fn snake(
        v: f64,
        period: f64,
        amp: f64,
        psi0: f64,
        secs: f64,
    ) -> (Vec<ImuSample>, Vec<PoseSample>) {
        let n = (secs * FS) as usize + 1;
        let w = 2.0 * PI / period;
        let mut imu = Vec::with_capacity(n);
        let mut gt = Vec::with_capacity(n);
        let (mut pn, mut pe) = (0.0, 0.0);
        for k in 0..n {
            let t = k as f64 / FS;
            let psi = psi0 + amp * (w * t).sin();
            let rate = amp * w * (w * t).cos();
            if k > 0 {
                let tp = (k - 1) as f64 / FS;
                let psp = psi0 + amp * (w * tp).sin();
                pn += 0.5 / FS * v * (psi.cos() + psp.cos());
                pe += 0.5 / FS * v * (psi.sin() + psp.sin());
            }
            imu.push(ImuSample {
                t,
                f_b: Vec3::new(0.0, v * rate, -9.81),
                w_b: Vec3::new(0.0, 0.0, rate),
            });
            gt.push(PoseSample {
                t,
                p_n: Vec3::new(pn, pe, 0.0),
                v_n: Vec3::new(v * psi.cos(), v * psi.sin(), 0.0),
                c_b_n: Euler::new(0.0, 0.0, psi).to_rotation(),
                geodetic: None,
            });
        }
        (imu, gt)
    }

    #[test]
    fn one_segment_per_period_on_a_clean_snake() {
        let (imu, _) = snake(0.8, 3.0, 0.6, 0.0, 30.0);
        let params = MorpiParams::defaults(MorpiVariant::Gyro);
        let segs = segments(&params, &imu, None).unwrap();
        // w_z peaks at t = 0, 3, 6, ...; t = 0 is the first sample (not a peak), so peaks at
        // 3..27 s (9) plus the first and last samples: 10 segments
        assert_eq!(segs.len(), 10);
        assert_eq!(segs[1].start, 360);
        assert_eq!(segs.last().unwrap().end, imu.len() - 1);
    }

    #[test]
    fn calibrated_gain_reproduces_distance_on_the_same_family() {
        // gain fitted on two runs; held-out run with another start heading and duration
        let params = MorpiParams::defaults(MorpiVariant::Gyro);
        let a = snake(0.8, 3.0, 0.6, 0.0, 60.0);
        let b = snake(0.8, 3.0, 0.6, 1.0, 45.0);
        let cal = MorpiCalibration::fit(&params, &[(&a.0, &a.1), (&b.0, &b.1)], None).unwrap();
        assert_eq!(cal.per_trajectory.len(), 2);
        let (imu, gt) = snake(0.8, 3.0, 0.6, -0.5, 42.0);
        let mut m = Morpi::new(params, cal.gain).unwrap();
        let dense = m.navigate(&imu, &gt[0]).unwrap();
        assert_eq!(dense.len(), imu.len());
        let travelled: f64 = m.segments().iter().map(|s| s.length).sum();
        let d = polyline_length(&gt, ErrorPlane::Horizontal);
        // all segments are whole periods here (runs of whole periods starting at a w_z peak), so
        // the calibrated law is exact per period up to the trapezoid truth (1e-6); a partial
        // last period would add up to 0.6 of a stride (see the sim-based tests)
        assert!((travelled / d - 1.0).abs() < 0.02, "{travelled} vs {d}");
        // each segment is one whole period: its heading (circular mean of a symmetric swing)
        // is the direction of the true displacement over it
        for seg in m.segments() {
            let k0 = (seg.t_start * FS).round() as usize;
            let k1 = (seg.t_end * FS).round() as usize;
            let chord = gt[k1].p_n - gt[k0].p_n;
            assert!((chord.y().atan2(chord.x()) - seg.heading).abs() < 1e-9);
        }
        // the gain maps a period to its path length, but the position advances by the chord:
        // the position error grows at 1 - chord / arc = 1 - J0(0.6) = 8.8 % of the distance
        let eval =
            evaluate_at_estimate_epochs(m.segment_end_poses(), &gt, ErrorPlane::Horizontal, None)
                .unwrap();
        let overshoot = 1.0 - 0.912_005; // J0(0.6), Abramowitz and Stegun table 9.1
        let expected_fde = overshoot * travelled;
        assert!(
            (eval.fde / expected_fde - 1.0).abs() < 0.01,
            "fde {} vs {expected_fde}",
            eval.fde
        );
        assert_eq!(m.segment_end_epochs().len(), m.segments().len());
    }

    #[test]
    fn a_plain_circle_has_no_peaks_and_is_refused() {
        let n = (60.0 * FS) as usize;
        let imu: Vec<_> = (0..n)
            .map(|k| ImuSample {
                t: k as f64 / FS,
                f_b: Vec3::new(0.0, 0.13 * 0.1, -9.81),
                w_b: Vec3::new(0.0, 0.0, 0.1),
            })
            .collect();
        let err = segments(&MorpiParams::defaults(MorpiVariant::Gyro), &imu, None).unwrap_err();
        assert!(
            matches!(err, crate::Error::NoPeriodicMotion { .. }),
            "{err}"
        );
        let start = PoseSample {
            t: 0.0,
            p_n: Vec3::zeros(),
            v_n: Vec3::zeros(),
            c_b_n: nav::Rotation::identity(),
            geodetic: None,
        };
        let mut m = Morpi::new(MorpiParams::defaults(MorpiVariant::Gyro), 1.0).unwrap();
        assert!(
            m.navigate(&imu, &start).is_err(),
            "a failure, never a number"
        );
    }

    #[test]
    fn noise_makes_no_segments_on_a_static_or_straight_run() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        // 5 minutes at 120 Hz; white noise from far below to far above the configured
        // prominences, on a constant offset (a bias, or the lateral force of a gentle turn);
        // the guard's sigma given as the sensor's density (sigma / sqrt(f_s)) and estimated
        // from the run (the quietest window)
        for (case, sigma) in [1e-4, 1e-2, 0.1, 1.0, 30.0].into_iter().enumerate() {
            for offset in [0.0, 0.05] {
                let noise = Normal::new(0.0, sigma).unwrap();
                let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(case as u64);
                let imu: Vec<_> = (0..36_000)
                    .map(|k| ImuSample {
                        t: k as f64 / FS,
                        f_b: Vec3::new(
                            noise.sample(&mut rng),
                            offset + noise.sample(&mut rng),
                            -9.81 + noise.sample(&mut rng),
                        ),
                        w_b: Vec3::new(
                            noise.sample(&mut rng),
                            noise.sample(&mut rng),
                            offset + noise.sample(&mut rng),
                        ),
                    })
                    .collect();
                for variant in [MorpiVariant::Accel, MorpiVariant::Gyro] {
                    for density in [Some(sigma / FS.sqrt()), None] {
                        let r = segments(&MorpiParams::defaults(variant), &imu, density);
                        assert!(
                            matches!(r, Err(crate::Error::NoPeriodicMotion { .. })),
                            "{variant:?} at sigma {sigma}, density {density:?}: noise made {} \
                             segments",
                            r.map(|s| s.len()).unwrap_or(0)
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_configured_noise_prominence_alone_lets_noise_make_strides() {
        use rand::SeedableRng;
        use rand_distr::{Distribution, Normal};
        // why the unknown-noise case estimates sigma instead of dropping the guard: white noise
        // of 1 m/s^2 passes MoRPI-A's configured 0.9 m/s^2 prominence (a guard below it, as
        // from a tiny stated density, leaves the configured thresholds alone)
        let noise = Normal::new(0.0, 1.0).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        let imu: Vec<_> = (0..36_000)
            .map(|k| ImuSample {
                t: k as f64 / FS,
                f_b: Vec3::new(0.0, noise.sample(&mut rng), -9.81),
                w_b: Vec3::zeros(),
            })
            .collect();
        let params = MorpiParams::defaults(MorpiVariant::Accel);
        let made = segments(&params, &imu, Some(1e-9)).unwrap().len();
        assert!(made > 100, "{made}");
    }

    #[test]
    fn vibration_is_not_sensor_noise() {
        // a clean snake (f_y peaks 1.0 m/s^2 every 3 s) under a 25 Hz vibration of 1.5 m/s^2:
        // the moving signal's sample-to-sample spread is about 1.6 m/s^2 (12 times that is
        // above every stride peak, the old guard's failure on real runs), the sensor's white
        // noise (the Xsens DOT's 120 ug/sqrt(Hz): 0.013 m/s^2 per sample) is far below
        let (mut imu, _) = snake(0.8, 3.0, 0.6, 0.0, 30.0);
        for s in &mut imu {
            let y = s.f_b.y() + 1.5 * (2.0 * PI * 25.0 * s.t).sin();
            s.f_b = Vec3::new(s.f_b.x(), y, s.f_b.z());
        }
        let params = MorpiParams::defaults(MorpiVariant::Accel);
        let dot = 120e-6 * 9.806_65;
        let segs = segments(&params, &imu, Some(dot)).unwrap();
        assert_eq!(segs.len(), 10, "{segs:?}");
        // the same with the density configured
        let spec = MorpiASpec {
            noise_density_mps2_per_sqrt_hz: Some(dot),
            ..MorpiASpec::default()
        };
        assert_eq!(
            segments(&spec.validate().unwrap(), &imu, None)
                .unwrap()
                .len(),
            10
        );
        // unknown noise on a run that vibrates throughout: the quietest window is no quieter,
        // so the guard refuses (conservative), and the message says to give the density
        let err = segments(&params, &imu, None).unwrap_err().to_string();
        assert!(
            err.contains("quietest 2 s") && err.contains("give it"),
            "{err}"
        );
    }

    #[test]
    fn calibration_rejects_a_flat_signal() {
        let imu: Vec<_> = (0..240)
            .map(|k| ImuSample {
                t: k as f64 / FS,
                f_b: Vec3::zeros(),
                w_b: Vec3::zeros(),
            })
            .collect();
        let (_, gt) = snake(0.8, 3.0, 0.6, 0.0, 2.0);
        let err = MorpiCalibration::fit(
            &MorpiParams::defaults(MorpiVariant::Accel),
            &[(&imu, &gt)],
            None,
        )
        .unwrap_err();
        assert!(err.to_string().contains("trajectory 0"), "{err}");
    }
}
