//! MoRPI segmentation and dead reckoning.
//!
//! The signal (f_y or w_z) is cut at its detected peaks; the first and last samples close the
//! first and last segments. Segment j spans samples b_j..=b_{j+1} and has length
//! d_j = k (max s - min s)^(1/4) over those samples; the position advances by d_j along the
//! segment heading, p_{j+1} = p_j + d_j [cos psi_j, sin psi_j] (north, east).
//!
//! MoRPI has a solution only at segment ends. [`Morpi::navigate`] (the [`Navigator`] view) holds
//! the last segment-end position between ends, with the last completed segment's mean velocity
//! and the gyro-integrated attitude; evaluate MoRPI at its own epochs with
//! [`Morpi::segment_end_poses`] / [`Morpi::segment_end_epochs`] and
//! [`crate::metrics::evaluate_at_estimate_epochs`].

use super::heading::{integrate_attitude, yaw_series, SegmentHeading};
use super::hyperparams::MorpiParams;
use super::noise::{NoiseFloor, NOISE_PROMINENCE_SIGMAS};
use super::peaks::find_peaks;
use crate::error::{Error, Result};
use nav::validate;
use nav::{ImuSample, Navigator, PoseSample, Trajectory, Vec3};

/// One peak-to-peak segment of the signal, before the gain is applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SegmentBounds {
    /// First sample (inclusive).
    pub start: usize,
    /// Last sample (inclusive).
    pub end: usize,
    /// (max s - min s)^(1/4) over the segment (signal units^(1/4)).
    pub quarter_root: f64,
}

/// A navigated segment.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MorpiSegment {
    /// Start time \[s\].
    pub t_start: f64,
    /// End time \[s\].
    pub t_end: f64,
    /// Length d_j = k (max - min)^(1/4) \[m\].
    pub length: f64,
    /// Heading psi_j \[rad\].
    pub heading: f64,
}

/// Sample rate of a stream from its median interval \[Hz\].
///
/// # Errors
/// [`Error::InsufficientData`] for fewer than two samples.
pub fn sample_rate(imu: &[ImuSample]) -> Result<f64> {
    if imu.len() < 2 {
        return Err(Error::InsufficientData {
            what: "sample rate".into(),
            needed: 2,
            got: imu.len(),
        });
    }
    let mut dt: Vec<f64> = imu.windows(2).map(|w| w[1].t - w[0].t).collect();
    let mid = dt.len() / 2;
    let (_, median, _) = dt.select_nth_unstable_by(mid, f64::total_cmp);
    Ok(1.0 / validate::positive("IMU sample interval [s]", *median)?)
}

/// The noise floor of the guard on `imu` for `params`: the configured noise density
/// (`params.noise_density()`), else `sensor_density` (the dataset's IMU figure for the
/// variant's axis), else estimated from the quietest window ([`NoiseFloor::of`]).
///
/// # Errors
/// Fewer than two samples or a bad sample interval.
pub fn noise_floor(
    params: &MorpiParams,
    imu: &[ImuSample],
    sensor_density: Option<f64>,
) -> Result<NoiseFloor> {
    let fs = sample_rate(imu)?;
    let signal: Vec<f64> = imu.iter().map(|s| params.variant().signal(s)).collect();
    let times: Vec<f64> = imu.iter().map(|s| s.t).collect();
    Ok(NoiseFloor::of(
        params.noise_density().or(sensor_density),
        &signal,
        &times,
        fs,
    ))
}

/// The segments of an IMU stream under `params` (peaks of the variant's signal, with the first
/// and last samples as outer bounds). A peak must have the configured prominence and
/// [`NOISE_PROMINENCE_SIGMAS`] times the sensor's white-noise sigma ([`noise_floor`]: the
/// configured density, else `sensor_density` [unit/sqrt(Hz)], else the quietest window's
/// estimate), so that noise cannot make strides.
///
/// # Errors
/// Invalid IMU input ([`nav::navigator::validate_imu`]), fewer than two samples, or
/// [`Error::NoPeriodicMotion`] when no peak stands out (MoRPI cannot navigate the run).
pub fn segments(
    params: &MorpiParams,
    imu: &[ImuSample],
    sensor_density: Option<f64>,
) -> Result<Vec<SegmentBounds>> {
    nav::navigator::validate_imu(imu)?;
    let fs = sample_rate(imu)?;
    let signal: Vec<f64> = imu.iter().map(|s| params.variant().signal(s)).collect();
    let times: Vec<f64> = imu.iter().map(|s| s.t).collect();
    let floor = NoiseFloor::of(
        params.noise_density().or(sensor_density),
        &signal,
        &times,
        fs,
    );
    let mut criteria = params.criteria(fs);
    criteria.min_prominence = Some(params.min_prominence().max(floor.guard()));
    let peaks = find_peaks(&signal, &criteria);
    if peaks.is_empty() {
        return Err(Error::NoPeriodicMotion {
            signal: params.variant().signal_name().into(),
            thresholds: params.describe_thresholds(),
            noise_sigmas: NOISE_PROMINENCE_SIGMAS,
            noise: floor.to_string(),
        });
    }
    let mut bounds = Vec::with_capacity(peaks.len() + 2);
    bounds.push(0);
    bounds.extend(peaks.iter().map(|p| p.index));
    bounds.push(signal.len() - 1);
    bounds.dedup();
    Ok(bounds
        .windows(2)
        .map(|b| {
            let seg = &signal[b[0]..=b[1]];
            let (lo, hi) = seg
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                    (lo.min(v), hi.max(v))
                });
            SegmentBounds {
                start: b[0],
                end: b[1],
                quarter_root: (hi - lo).max(0.0).powf(0.25),
            }
        })
        .collect())
}

/// The full result of one MoRPI run.
#[derive(Clone, Debug, PartialEq)]
pub struct MorpiSolution {
    /// One pose per IMU epoch (moving along each segment at its mean velocity).
    pub dense: Trajectory,
    /// The initial pose followed by one pose at every segment end.
    pub segment_ends: Trajectory,
    /// The segments.
    pub segments: Vec<MorpiSegment>,
}

/// The MoRPI navigator (Etzion and Klein 2022), variant A or G by its parameters.
#[derive(Clone, Debug)]
pub struct Morpi {
    params: MorpiParams,
    gain: f64,
    sensor_density: Option<f64>,
    last_segments: Vec<MorpiSegment>,
    last_ends: Trajectory,
}

impl Morpi {
    /// MoRPI with `params` and gain `gain` (from [`super::MorpiCalibration::fit`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a gain that is not finite and positive.
    pub fn new(params: MorpiParams, gain: f64) -> Result<Self> {
        let gain = validate::positive(&format!("{}.gain", params.variant().name()), gain)?;
        Ok(Self {
            params,
            gain,
            sensor_density: None,
            last_segments: Vec::new(),
            last_ends: Vec::new(),
        })
    }

    /// MoRPI with the gain configured in `params`.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming `morpi-?.gain` when it is absent.
    pub fn from_params(params: MorpiParams) -> Result<Self> {
        Self::new(params, params.require_gain()?)
    }

    /// The same MoRPI with the sensor's white-noise density of the variant's axis (the
    /// accelerometer's [m/s^2/sqrt(Hz)] for MoRPI-A, the gyro's [rad/s/sqrt(Hz)] for MoRPI-G),
    /// from the dataset's IMU figures; `None`, 0 or non-finite: unknown. A density in the
    /// parameters (the configuration) takes precedence ([`segments`]).
    pub fn with_sensor_density(mut self, density: Option<f64>) -> Self {
        self.sensor_density = density.filter(|d| d.is_finite() && *d > 0.0);
        self
    }

    /// The sensor density given by [`Self::with_sensor_density`].
    pub fn sensor_density(&self) -> Option<f64> {
        self.sensor_density
    }

    /// The gain k in use.
    pub fn gain(&self) -> f64 {
        self.gain
    }

    /// The parameters.
    pub fn params(&self) -> &MorpiParams {
        &self.params
    }

    /// The last run's segments (empty before the first run).
    pub fn segments(&self) -> &[MorpiSegment] {
        &self.last_segments
    }

    /// The last run's segment-end epochs \[s\] (empty before the first run).
    pub fn segment_end_epochs(&self) -> Vec<f64> {
        self.last_segments.iter().map(|g| g.t_end).collect()
    }

    /// The last run's initial pose followed by its segment-end poses (MoRPI's own epochs).
    pub fn segment_end_poses(&self) -> &[PoseSample] {
        &self.last_ends
    }

    /// Runs MoRPI over `imu` from `initial` and returns the full solution (its segments and
    /// segment ends are also kept for [`Self::segments`] and [`Self::segment_end_poses`]).
    ///
    /// # Errors
    /// Invalid IMU input or fewer than two samples.
    pub fn run(&mut self, imu: &[ImuSample], initial: &PoseSample) -> Result<MorpiSolution> {
        let bounds = segments(&self.params, imu, self.sensor_density)?;
        let attitude = integrate_attitude(imu, initial.c_b_n);
        let yaw = yaw_series(&attitude);
        let mut former = SegmentHeading::new(self.params.heading(), initial.euler().yaw);
        let mut p = initial.p_n;
        let mut v = initial.v_n;
        let mut segs = Vec::with_capacity(bounds.len());
        let mut ends = Vec::with_capacity(bounds.len() + 1);
        let mut dense = Vec::with_capacity(imu.len());
        let pose = |k: usize, p: Vec3<nav::Nav>, v: Vec3<nav::Nav>| PoseSample {
            t: imu[k].t,
            p_n: p,
            v_n: v,
            c_b_n: attitude[k],
            geodetic: None,
        };
        ends.push(pose(0, p, v));
        dense.push(pose(0, p, v));
        for b in &bounds {
            let heading = former.next(&yaw, b.start, b.end);
            let length = self.gain * b.quarter_root;
            let step = Vec3::new(length * heading.cos(), length * heading.sin(), 0.0);
            // between segment ends: the segment's displacement at its mean velocity
            let duration = imu[b.end].t - imu[b.start].t;
            v = step * (1.0 / duration);
            for k in (b.start + 1)..b.end {
                dense.push(pose(k, p + v * (imu[k].t - imu[b.start].t), v));
            }
            p += step;
            dense.push(pose(b.end, p, v));
            ends.push(pose(b.end, p, v));
            segs.push(MorpiSegment {
                t_start: imu[b.start].t,
                t_end: imu[b.end].t,
                length,
                heading,
            });
        }
        self.last_segments.clone_from(&segs);
        self.last_ends.clone_from(&ends);
        Ok(MorpiSolution {
            dense,
            segment_ends: ends,
            segments: segs,
        })
    }
}

impl Navigator for Morpi {
    fn name(&self) -> &str {
        self.params.variant().name()
    }

    /// One pose per IMU epoch; the position is held between segment ends (see the module doc).
    fn navigate(&mut self, imu: &[ImuSample], initial: &PoseSample) -> nav::Result<Trajectory> {
        let name = self.params.variant().name();
        self.run(imu, initial)
            .map(|s| s.dense)
            .map_err(|e| e.into_nav(name))
    }
}
