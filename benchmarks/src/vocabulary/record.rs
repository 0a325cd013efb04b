//! One trajectory ready for the methods: its IMU, its GT, the noise-free truth at the GT
//! epochs it is scored against, its path length and plane, and its IMU's figures; the error
//! plane of a platform; the truth at the GT epochs.

use anyhow::Result;
use baselines::metrics::ErrorPlane;
use nav::{ImuSample, PoseSample, Trajectory};

/// One trajectory ready for the methods.
#[derive(Debug, Clone)]
pub struct TrajectoryRecord {
    /// Name (R1, T10, ...).
    pub name: String,
    /// Scenario it comes from.
    pub scenario: String,
    /// IMU name within the scenario.
    pub imu_name: String,
    /// Measured IMU rate samples.
    pub imu: Vec<ImuSample>,
    /// Sparse noisy GT (body reference point), as a real reference system would give.
    pub gt: Trajectory,
    /// Noise-free truth at the GT epochs (evaluation reference).
    pub truth_at_gt: Trajectory,
    /// Noise-free truth at every IMU epoch.
    pub truth: Trajectory,
    /// Ground-truth path length D in the evaluation plane \[m\] (from the noise-free truth).
    pub path_length_m: f64,
    /// Error plane of the dataset (horizontal robot, 3D AUV).
    pub plane: ErrorPlane,
    /// Whether the scenario uses the full Earth model.
    pub full_earth: bool,
    /// Error magnitudes of the recording IMU, for the closed-form drift reference (and the
    /// filters' and MoRPI's noise figures).
    pub drift: baselines::drift::DriftInputs,
    /// The figures a recording's dataset entry gives its IMU (an imported recording: from
    /// its static window or the map's preset); every EKF method is matched to them. `None`
    /// for simulated data, whose filters keep their configured figures.
    pub imu_figures: Option<crate::dataset_dir::ImuFiguresEntry>,
    /// The noise of the GT samples, where the dataset states it (a simulated run: its
    /// scenario's; an imported recording: its map's `reference.position_sigma_m`). The filters
    /// start from the first GT sample, so their initial sigmas are at least these.
    pub gt_noise: Option<GtNoise>,
    /// Where the IMU sits relative to the body reference point, in the IMU's axes \[m\] (a
    /// simulated run: its IMU's lever arm and mounting; a recording: its dataset entry's, from
    /// the import map). EKF-NHC holds its constraint at that point.
    pub imu_lever_arm_m: [f64; 3],
    /// The prior of the water current the record was flown in, where its dataset documents one
    /// (a simulated run: its scenario's `[current]`; an imported recording: none). A filter that
    /// measures the velocity through the water carries the current as states with this prior.
    pub current: Option<baselines::ekf::CurrentPrior>,
    /// Whether the record is scored against its GT itself (an imported recording has no
    /// noise-free truth): a filter's NEES then compares its error with P plus the GT's noise.
    pub scored_against_gt: bool,
}

/// The 1-sigma noise of a GT sample, per axis, SI units.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GtNoise {
    /// Position north, east, down \[m\].
    pub position_m: [f64; 3],
    /// Velocity north, east, down \[m/s\] (0 where unknown).
    pub velocity_mps: [f64; 3],
    /// Roll, pitch, yaw \[rad\] (0 where unknown).
    pub attitude_rad: [f64; 3],
}

/// The lever arm `lever_arm_b` (body axes) of an IMU mounted with `c_imu_b` (IMU axes to
/// body axes), in the IMU's axes.
pub fn lever_arm_in_imu_axes(m: &sim::ideal_imu::Mounting) -> [f64; 3] {
    (m.c_imu_b.inverse() * m.lever_arm_b).to_array()
}

/// The prior of the current a scenario draws per run: the second moment of its mean and the
/// slow variation's sigmas and correlation time (`sim::environment::current`). `None` for still
/// water.
pub fn current_prior_of(scenario: &sim::Scenario) -> Option<baselines::ekf::CurrentPrior> {
    scenario.environment().current.as_ref().map(current_prior)
}

/// The prior of a current of distribution `c` (a scenario's `[current]`, or a recording's in
/// its dataset entry).
pub fn current_prior(c: &sim::environment::CurrentSpec) -> baselines::ekf::CurrentPrior {
    baselines::ekf::CurrentPrior {
        mean_square_mps2: c.mean_second_moment_mps2(),
        variation_sigma_mps: [
            c.variation_sigma_mps,
            c.variation_sigma_mps,
            c.vertical_sigma_mps,
        ],
        correlation_time_s: c.correlation_time_s,
    }
}

impl GtNoise {
    /// From a scenario's GT settings.
    pub fn of_scenario(gt: &sim::scenario::GroundTruthConfig) -> Self {
        Self {
            position_m: gt.position_sigma_m,
            velocity_mps: gt.velocity_sigma_mps,
            attitude_rad: gt.attitude_sigma_rad,
        }
    }

    /// Position noise alone, `sigma` on every axis.
    pub fn position_only(sigma_m: f64) -> Self {
        Self {
            position_m: [sigma_m; 3],
            velocity_mps: [0.0; 3],
            attitude_rad: [0.0; 3],
        }
    }

    /// The largest per-axis value of each group: (position, velocity, tilt, yaw).
    pub fn largest(&self) -> (f64, f64, f64, f64) {
        let max = |v: &[f64]| v.iter().copied().fold(0.0, f64::max);
        (
            max(&self.position_m),
            max(&self.velocity_mps),
            max(&self.attitude_rad[..2]),
            self.attitude_rad[2],
        )
    }
}

impl TrajectoryRecord {
    /// The initial state: the first GT sample (as the paper initialises its INS).
    pub fn initial(&self) -> PoseSample {
        self.gt[0]
    }
    /// As PiDR training/inference data (IMU stream plus sparse GT).
    ///
    /// # Errors
    /// Data that does not validate (GT not on IMU epochs).
    pub fn training_data(&self) -> Result<pidr::TrajectoryData> {
        Ok(pidr::TrajectoryData::new(
            self.name.clone(),
            self.imu.clone(),
            self.gt.clone(),
        )?)
    }
}

/// The error plane the paper uses for a dataset's platform: horizontal for the robot, 3D for
/// the AUV (a name that is not a built-in dataset is taken as an AUV one).
pub fn plane_of(dataset: &str) -> ErrorPlane {
    match sim::datasets::dataset(dataset) {
        Ok(d) => plane_of_platform(d.platform),
        Err(_) => ErrorPlane::Spatial,
    }
}

/// The error plane of a platform: horizontal for the robot, 3D for the AUV.
pub fn plane_of_platform(platform: sim::datasets::Platform) -> ErrorPlane {
    match platform {
        sim::datasets::Platform::Robot => ErrorPlane::Horizontal,
        sim::datasets::Platform::Auv => ErrorPlane::Spatial,
    }
}

/// The truth samples at the GT epochs (GT epochs are IMU epochs; nearest sample in time).
pub fn truth_at_epochs(truth: &[PoseSample], gt: &[PoseSample]) -> Trajectory {
    gt.iter()
        .map(|g| {
            let i = truth.partition_point(|s| s.t < g.t);
            let i = if i >= truth.len() {
                truth.len() - 1
            } else if i > 0 && (truth[i].t - g.t).abs() > (truth[i - 1].t - g.t).abs() {
                i - 1
            } else {
                i
            };
            truth[i]
        })
        .collect()
}
