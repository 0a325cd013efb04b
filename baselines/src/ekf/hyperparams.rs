//! Configuration of the error-state EKF: the filter core ([`FilterSpec`], shared by every aided
//! EKF) and the `[ekf-nhc]` navigator ([`EkfNhcSpec`]).
//!
//! ```toml
//! [ekf-nhc.filter]
//! mechanization = "flat"             # "flat" | "full" (WGS-84); FilterSpec's own default is full
//! discretisation_order = 2           # 1: Phi = I + F dt; 2: + (F dt)^2 / 2, trapezoidal Q
//! origin_lat_deg = 32.8              # used only when the initial pose has no geodetic position
//! origin_lon_deg = 35.0
//! origin_height_m = 0.0
//! observability_constrained = true   # keep the updates from learning the heading they cannot
//!                                    # observe (ErrorStateEkf); FilterSpec's own default is false
//!
//! [ekf-nhc.filter.noise]             # Xsens DOT datasheet values (docs/physics.md section 2)
//! accel_noise_density_ug_per_sqrt_hz = 120.0
//! gyro_noise_density_deg_per_s_per_sqrt_hz = 0.007
//! accel_bias_instability_mg = 0.03
//! gyro_bias_instability_deg_per_h = 10.0
//! bias_correlation_time_s = 100.0
//!
//! [ekf-nhc.filter.initial]           # 1-sigma initial uncertainty
//! position_m = 0.01
//! velocity_mps = 0.01
//! roll_pitch_deg = 0.1
//! yaw_deg = 0.5
//! accel_bias_mg = 1.0
//! gyro_bias_deg_per_h = 100.0
//!
//! [ekf-nhc.nhc]
//! lateral_sigma_mps = 0.02
//! vertical_sigma_mps = 0.02
//! interval_s = 0.1                   # 0: every IMU sample
//! fit_on_training = false            # true: both sigmas fitted on a benchmark's training runs (nhc_fit)
//! use_lever_arm = true               # hold the NHC at the body reference point the record's lever arm gives
//! second_order = true                # carry the NHC's second-order terms (velocity error x attitude error)
//!
//! [ekf-nhc.zupt]
//! enabled = true
//! sigma_mps = 0.01
//! window_s = 0.5
//! max_accel_std_mps2 = 0.05
//! max_gyro_std_rad_per_s = 0.01
//! start_probability = 0.999          # chi-square test of mean f against the filter at rest
//! max_rate_residual_rad_per_s = 0.01 # |mean w - w at rest|
//! max_start_speed_mps = 0.05         # the filter's speed estimate when a stop starts
//! onset_window_s = 0.1               # short window that ends a stop (see ekf::stops)
//! onset_accel_mps2 = 0.01            # |short mean f - stop reference|
//! onset_rate_rad_per_s = 0.002       # |short mean w - stop reference|
//! gate_probability = 0.9999          # NIS gate; 1.0 switches the gate off
//! ```
//!
//! **Bias model.** The datasheet bias instability B is the Allan floor; the simulator realises
//! it as a first-order Gauss-Markov process whose Allan maximum is B, i.e. sigma = B / 0.617 with
//! correlation time T. The filter carries the biases as random walks with spectral density
//! q = 2 sigma^2 / T, which matches the Gauss-Markov variance growth 2 sigma^2 t / T for t << T
//! and overbounds it later (conservative). The initial bias variance is the configured turn-on
//! sigma squared plus sigma^2.

use crate::check;
use crate::error::Result;
use crate::ins::hyperparams::validate_origin;
use crate::ins::MechanizationKind;
use crate::stationary::StationarityThresholds;
use nav::units::{DEG, DEG_PER_H, DEG_PER_S_PER_SQRT_HZ, MICRO_G_PER_SQRT_HZ, MILLI_G};
use nav::validate::{self, Interval};
use nav::Geodetic;
use serde::{Deserialize, Serialize};

/// Allan-deviation maximum of a first-order Gauss-Markov process relative to its standard
/// deviation: 0.617364 at tau = 1.8926 T (the maximum of sigma_A^2 = sigma^2 (T/tau)^2
/// (2 tau/T - 3 + 4 e^(-tau/T) - e^(-2 tau/T)); the simulator uses the same mapping).
pub const GM_ALLAN_PEAK: f64 = 0.617_364;

/// IMU noise as written in the config file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NoiseSpec {
    /// Accelerometer white-noise density [micro-g/sqrt(Hz)].
    pub accel_noise_density_ug_per_sqrt_hz: f64,
    /// Gyro white-noise density [deg/s/sqrt(Hz)].
    pub gyro_noise_density_deg_per_s_per_sqrt_hz: f64,
    /// Accelerometer bias instability (Allan floor) \[mg\].
    pub accel_bias_instability_mg: f64,
    /// Gyro bias instability (Allan floor) [deg/h].
    pub gyro_bias_instability_deg_per_h: f64,
    /// Correlation time of the bias-instability process \[s\].
    pub bias_correlation_time_s: f64,
}

impl Default for NoiseSpec {
    fn default() -> Self {
        Self {
            accel_noise_density_ug_per_sqrt_hz: 120.0,
            gyro_noise_density_deg_per_s_per_sqrt_hz: 0.007,
            accel_bias_instability_mg: 0.03,
            gyro_bias_instability_deg_per_h: 10.0,
            bias_correlation_time_s: 100.0,
        }
    }
}

/// Initial 1-sigma uncertainty as written in the config file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct InitialSpec {
    /// Position \[m\].
    pub position_m: f64,
    /// Velocity [m/s].
    pub velocity_mps: f64,
    /// Roll and pitch \[deg\].
    pub roll_pitch_deg: f64,
    /// Yaw \[deg\].
    pub yaw_deg: f64,
    /// Accelerometer turn-on bias \[mg\].
    pub accel_bias_mg: f64,
    /// Gyro turn-on bias [deg/h].
    pub gyro_bias_deg_per_h: f64,
}

impl Default for InitialSpec {
    fn default() -> Self {
        Self {
            position_m: 0.01,
            velocity_mps: 0.01,
            roll_pitch_deg: 0.1,
            yaw_deg: 0.5,
            accel_bias_mg: 1.0,
            gyro_bias_deg_per_h: 100.0,
        }
    }
}

/// The filter core as written in the config file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FilterSpec {
    /// Mechanization of the nominal state.
    pub mechanization: MechanizationKind,
    /// Order of the transition-matrix expansion (1 or 2).
    pub discretisation_order: u32,
    /// Fallback local origin latitude \[deg\].
    pub origin_lat_deg: f64,
    /// Fallback local origin longitude \[deg\].
    pub origin_lon_deg: f64,
    /// Fallback local origin height \[m\].
    pub origin_height_m: f64,
    /// IMU noise.
    pub noise: NoiseSpec,
    /// Initial uncertainty.
    pub initial: InitialSpec,
    /// Keep the yaw direction unobservable to updates that cannot observe it (body-frame
    /// velocities, the NHC): the observability-constrained EKF (see
    /// [`crate::ekf::ErrorStateEkf`]). Off for a filter with absolute position updates.
    pub observability_constrained: bool,
}

impl Default for FilterSpec {
    fn default() -> Self {
        let h = Geodetic::haifa();
        Self {
            mechanization: MechanizationKind::Full,
            discretisation_order: 2,
            origin_lat_deg: h.lat / DEG,
            origin_lon_deg: h.lon / DEG,
            origin_height_m: h.height,
            noise: NoiseSpec::default(),
            initial: InitialSpec::default(),
            observability_constrained: false,
        }
    }
}

/// Validated filter-core parameters, SI units. Built by [`FilterSpec::validate`] or `Default`,
/// then changed only through the `with_*` methods, which check what they set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterParams {
    mechanization: MechanizationKind,
    discretisation_order: u32,
    origin: Geodetic,
    accel_noise_density: f64,
    gyro_noise_density: f64,
    accel_bias_psd: f64,
    gyro_bias_psd: f64,
    initial_sigma: InitialSigma,
    accel_bias_gm_sigma: f64,
    gyro_bias_gm_sigma: f64,
    observability_constrained: bool,
}

/// The figures of the IMU a filter is matched to, SI units (what a simulation knows of the
/// IMU it simulated); see [`FilterParams::with_imu`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImuFigures {
    /// Accelerometer white-noise density [m/s^2/sqrt(Hz)].
    pub accel_noise_density: f64,
    /// Gyro white-noise density [rad/s/sqrt(Hz)].
    pub gyro_noise_density: f64,
    /// Accelerometer turn-on bias sigma [m/s^2].
    pub accel_turn_on_bias: f64,
    /// Gyro turn-on bias sigma [rad/s].
    pub gyro_turn_on_bias: f64,
}

/// The initial accelerometer-bias sigma: turn-on and instability parts combined (floored so
/// the covariance stays positive definite).
fn accel_bias_sigma(turn_on: f64, gm: f64) -> f64 {
    (turn_on * turn_on + gm * gm).sqrt().max(1e-12)
}

/// The initial gyro-bias sigma (as [`accel_bias_sigma`]).
fn gyro_bias_sigma(turn_on: f64, gm: f64) -> f64 {
    (turn_on * turn_on + gm * gm).sqrt().max(1e-15)
}

impl FilterParams {
    /// Mechanization.
    pub fn mechanization(&self) -> MechanizationKind {
        self.mechanization
    }
    /// Order of the transition-matrix expansion: 1 or 2.
    pub fn discretisation_order(&self) -> u32 {
        self.discretisation_order
    }
    /// Fallback local origin.
    pub fn origin(&self) -> Geodetic {
        self.origin
    }
    /// Accelerometer white-noise density [m/s^2/sqrt(Hz)].
    pub fn accel_noise_density(&self) -> f64 {
        self.accel_noise_density
    }
    /// Gyro white-noise density [rad/s/sqrt(Hz)].
    pub fn gyro_noise_density(&self) -> f64 {
        self.gyro_noise_density
    }
    /// Accelerometer bias random-walk spectral density [(m/s^2)^2/s].
    pub fn accel_bias_psd(&self) -> f64 {
        self.accel_bias_psd
    }
    /// Gyro bias random-walk spectral density [(rad/s)^2/s].
    pub fn gyro_bias_psd(&self) -> f64 {
        self.gyro_bias_psd
    }
    /// Initial sigmas: position \[m\], velocity [m/s], roll/pitch \[rad\], yaw \[rad\],
    /// accelerometer bias [m/s^2], gyro bias [rad/s].
    pub fn initial_sigma(&self) -> InitialSigma {
        self.initial_sigma
    }
    /// Gauss-Markov sigma of the accelerometer bias instability [m/s^2] (in the initial
    /// accelerometer-bias sigma beside the turn-on bias).
    pub fn accel_bias_gm_sigma(&self) -> f64 {
        self.accel_bias_gm_sigma
    }
    /// Gauss-Markov sigma of the gyro bias instability [rad/s].
    pub fn gyro_bias_gm_sigma(&self) -> f64 {
        self.gyro_bias_gm_sigma
    }

    /// Whether updates are kept from observing yaw (see [`FilterSpec::observability_constrained`]).
    pub fn observability_constrained(&self) -> bool {
        self.observability_constrained
    }

    /// These parameters with the observability constraint on or off.
    pub fn with_observability_constraint(mut self, on: bool) -> Self {
        self.observability_constrained = on;
        self
    }

    /// These parameters with another mechanization (every kind is valid).
    pub fn with_mechanization(mut self, mechanization: MechanizationKind) -> Self {
        self.mechanization = mechanization;
        self
    }

    /// These parameters with another order of the transition-matrix expansion.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] (field `filter.discretisation_order`) unless the
    /// order is 1 or 2.
    pub fn with_discretisation_order(mut self, order: u32) -> Result<Self> {
        self.discretisation_order =
            validate::one_of("filter.discretisation_order", order, &[1, 2])?;
        Ok(self)
    }

    /// These parameters matched to an IMU given in SI units: its white-noise densities replace
    /// the configured ones, and its turn-on bias sigmas join the configured bias instability in
    /// the initial bias sigmas, by the same rule [`FilterSpec::validate`] applies to the
    /// configured values. The values stay in SI: no round trip through the file's units.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] (fields `imu.*`) for a density that is not finite and
    /// > 0, or a bias sigma that is not finite and >= 0.
    pub fn with_imu(mut self, imu: &ImuFigures) -> Result<Self> {
        self.accel_noise_density =
            validate::positive("imu.accel_noise_density", imu.accel_noise_density)?;
        self.gyro_noise_density =
            validate::positive("imu.gyro_noise_density", imu.gyro_noise_density)?;
        let ta = validate::non_negative("imu.accel_turn_on_bias", imu.accel_turn_on_bias)?;
        let tg = validate::non_negative("imu.gyro_turn_on_bias", imu.gyro_turn_on_bias)?;
        self.initial_sigma.accel_bias = accel_bias_sigma(ta, self.accel_bias_gm_sigma);
        self.initial_sigma.gyro_bias = gyro_bias_sigma(tg, self.gyro_bias_gm_sigma);
        Ok(self)
    }

    /// These parameters with initial sigmas of at least `position` \[m\], `velocity` [m/s],
    /// `tilt` and `yaw` \[rad\]: a filter started from a reference sample is no more certain of
    /// its initial state than that sample's noise (the configured sigmas stay where larger).
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] (fields `initial.*`) for a value that is not finite
    /// and >= 0.
    pub fn with_initial_at_least(
        mut self,
        position: f64,
        velocity: f64,
        tilt: f64,
        yaw: f64,
    ) -> Result<Self> {
        let s = &mut self.initial_sigma;
        s.position = s
            .position
            .max(validate::non_negative("initial.position", position)?);
        s.velocity = s
            .velocity
            .max(validate::non_negative("initial.velocity", velocity)?);
        s.tilt = s.tilt.max(validate::non_negative("initial.tilt", tilt)?);
        s.yaw = s.yaw.max(validate::non_negative("initial.yaw", yaw)?);
        Ok(self)
    }
}

/// Initial 1-sigma uncertainty in SI units (validated: a part of [`FilterParams`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InitialSigma {
    position: f64,
    velocity: f64,
    tilt: f64,
    yaw: f64,
    accel_bias: f64,
    gyro_bias: f64,
}

impl InitialSigma {
    /// Position \[m\].
    pub fn position(&self) -> f64 {
        self.position
    }
    /// Velocity [m/s].
    pub fn velocity(&self) -> f64 {
        self.velocity
    }
    /// Roll and pitch (north and east attitude error) \[rad\].
    pub fn tilt(&self) -> f64 {
        self.tilt
    }
    /// Yaw (down attitude error) \[rad\].
    pub fn yaw(&self) -> f64 {
        self.yaw
    }
    /// Accelerometer bias [m/s^2].
    pub fn accel_bias(&self) -> f64 {
        self.accel_bias
    }
    /// Gyro bias [rad/s].
    pub fn gyro_bias(&self) -> f64 {
        self.gyro_bias
    }
}

impl FilterSpec {
    /// Validates; fields are named `prefix.field`.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the field.
    pub fn validate(&self, prefix: &str) -> Result<FilterParams> {
        let f = |n: &str| format!("{prefix}.{n}");
        let n = &self.noise;
        let i = &self.initial;
        let tau = validate::positive(
            &f("noise.bias_correlation_time_s"),
            n.bias_correlation_time_s,
        )?;
        let ba_inst = validate::non_negative(
            &f("noise.accel_bias_instability_mg"),
            n.accel_bias_instability_mg,
        )? * MILLI_G;
        let bg_inst = validate::non_negative(
            &f("noise.gyro_bias_instability_deg_per_h"),
            n.gyro_bias_instability_deg_per_h,
        )? * DEG_PER_H;
        let ba_gm = ba_inst / GM_ALLAN_PEAK;
        let bg_gm = bg_inst / GM_ALLAN_PEAK;
        let turn_on_a =
            validate::non_negative(&f("initial.accel_bias_mg"), i.accel_bias_mg)? * MILLI_G;
        let turn_on_g =
            validate::non_negative(&f("initial.gyro_bias_deg_per_h"), i.gyro_bias_deg_per_h)?
                * DEG_PER_H;
        Ok(FilterParams {
            mechanization: self.mechanization,
            discretisation_order: validate::one_of(
                &f("discretisation_order"),
                self.discretisation_order,
                &[1, 2],
            )?,
            origin: validate_origin(
                prefix,
                self.origin_lat_deg,
                self.origin_lon_deg,
                self.origin_height_m,
            )?,
            accel_noise_density: validate::positive(
                &f("noise.accel_noise_density_ug_per_sqrt_hz"),
                n.accel_noise_density_ug_per_sqrt_hz,
            )? * MICRO_G_PER_SQRT_HZ,
            gyro_noise_density: validate::positive(
                &f("noise.gyro_noise_density_deg_per_s_per_sqrt_hz"),
                n.gyro_noise_density_deg_per_s_per_sqrt_hz,
            )? * DEG_PER_S_PER_SQRT_HZ,
            accel_bias_psd: 2.0 * ba_gm * ba_gm / tau,
            gyro_bias_psd: 2.0 * bg_gm * bg_gm / tau,
            initial_sigma: InitialSigma {
                position: validate::positive(&f("initial.position_m"), i.position_m)?,
                velocity: validate::positive(&f("initial.velocity_mps"), i.velocity_mps)?,
                tilt: validate::positive(&f("initial.roll_pitch_deg"), i.roll_pitch_deg)? * DEG,
                yaw: validate::positive(&f("initial.yaw_deg"), i.yaw_deg)? * DEG,
                accel_bias: accel_bias_sigma(turn_on_a, ba_gm),
                gyro_bias: gyro_bias_sigma(turn_on_g, bg_gm),
            },
            accel_bias_gm_sigma: ba_gm,
            gyro_bias_gm_sigma: bg_gm,
            observability_constrained: self.observability_constrained,
        })
    }
}

impl Default for FilterParams {
    fn default() -> Self {
        FilterSpec::default()
            .validate("filter")
            .unwrap_or_else(|_| unreachable!("the default filter spec is valid"))
    }
}

/// Non-holonomic constraint settings as written in the config file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct NhcSpec {
    /// Sigma of the zero lateral body velocity [m/s].
    pub lateral_sigma_mps: f64,
    /// Sigma of the zero vertical body velocity [m/s].
    pub vertical_sigma_mps: f64,
    /// Interval between NHC updates \[s\]; 0 updates at every IMU sample.
    pub interval_s: f64,
    /// Whether a benchmark's `ekf-nhc` fits both sigmas on its split's training runs
    /// ([`super::nhc_fit`]), starting from the configured ones; without training runs (or
    /// false) the configured sigmas hold. `pidr-window-nhc` keeps the configured sigmas.
    pub fit_on_training: bool,
    /// Whether a benchmark holds the NHC at the body reference point rather than at the IMU,
    /// with the lever arm (and mounting) its record states: the reference point of a
    /// simulated run, a recording's map's `lever_arm_m`. A wheeled vehicle has no sideways
    /// velocity at its axles; an IMU away from them has, in every turn.
    pub use_lever_arm: bool,
    /// Whether the NHC updates carry their second-order terms ([`super::second_order`]): the
    /// product of the velocity error and the attitude error the first-order H drops, its mean
    /// taken off the innovation and its covariance added to R.
    pub second_order: bool,
}

impl Default for NhcSpec {
    fn default() -> Self {
        Self {
            lateral_sigma_mps: 0.02,
            vertical_sigma_mps: 0.02,
            interval_s: 0.1,
            fit_on_training: false,
            use_lever_arm: true,
            second_order: true,
        }
    }
}

/// Zero-velocity update settings as written in the config file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ZuptSpec {
    /// Whether zero-velocity updates are applied at detected stops.
    pub enabled: bool,
    /// Sigma of the zero-velocity pseudo-measurement per axis [m/s].
    pub sigma_mps: f64,
    /// Length of the causal stop-detection window \[s\].
    pub window_s: f64,
    /// Largest per-axis specific-force standard deviation at a stop [m/s^2].
    pub max_accel_std_mps2: f64,
    /// Largest per-axis angular-rate standard deviation at a stop [rad/s].
    pub max_gyro_std_rad_per_s: f64,
    /// Probability of the chi-square test (3 dof) that starts a stop: the window-mean specific
    /// force minus the filter's expectation at rest (gravity reaction in its attitude plus its
    /// bias estimate), normalised by the covariance of that difference from P and the noise.
    pub start_probability: f64,
    /// Largest norm of the window-mean angular rate minus the expected rate at rest (Earth rate
    /// for the full mechanization, plus the bias estimate) [rad/s].
    pub max_rate_residual_rad_per_s: f64,
    /// Largest speed of the filter's estimate at which a stop may start [m/s]; the filter's
    /// 1-sigma velocity uncertainty must also be below half of it. An IMU cannot
    /// tell rest from motion at constant velocity (on a straight leg its windows are as quiet
    /// as at rest, and the specific force is the gravity reaction alone), but a vehicle that
    /// stops has decelerated first, and the filter has integrated that deceleration; without
    /// this test a robot driving a straight leg at 0.13 m/s was stopped by the filter within
    /// seconds (docs/physics.md section 5). The default is below the slowest cruise speed of
    /// the platforms the suite simulates (the robot's 0.11 m/s).
    pub max_start_speed_mps: f64,
    /// Length of the short window whose mean ends a stop when it leaves the stop's
    /// reference \[s\].
    pub onset_window_s: f64,
    /// Largest norm of the short-window mean specific force minus the stop reference [m/s^2].
    pub onset_accel_mps2: f64,
    /// Largest norm of the short-window mean angular rate minus the stop reference [rad/s].
    pub onset_rate_rad_per_s: f64,
    /// Probability of the chi-square NIS gate (3 dof); 1 switches the gate off.
    pub gate_probability: f64,
}

impl Default for ZuptSpec {
    fn default() -> Self {
        Self {
            enabled: true,
            sigma_mps: 0.01,
            window_s: 0.5,
            max_accel_std_mps2: 0.05,
            max_gyro_std_rad_per_s: 0.01,
            start_probability: 0.999,
            max_rate_residual_rad_per_s: 0.01,
            max_start_speed_mps: 0.05,
            // a 0.1 s mean of Xsens DOT noise at 120 Hz has a norm of about 0.0065 m/s^2 and
            // 7e-4 rad/s; the onset thresholds are 1.5x and 3x that (a false onset at rest only
            // costs updates, a late one lets the filter learn a pulling-away acceleration as bias)
            onset_window_s: 0.1,
            onset_accel_mps2: 0.01,
            onset_rate_rad_per_s: 0.002,
            gate_probability: 0.9999,
        }
    }
}

/// The `[ekf-nhc]` section. Its filter defaults to the flat mechanization (unlike
/// [`FilterSpec`]'s full default): the ground-robot datasets are simulated on the flat Earth
/// model, whose IMU does not sense the Earth rate the full mechanization would expect; set
/// `filter.mechanization = "full"` for a full-Earth scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EkfNhcSpec {
    /// Filter core.
    pub filter: FilterSpec,
    /// Non-holonomic constraint.
    pub nhc: NhcSpec,
    /// Zero-velocity updates.
    pub zupt: ZuptSpec,
}

impl Default for EkfNhcSpec {
    fn default() -> Self {
        Self {
            filter: FilterSpec {
                mechanization: MechanizationKind::Flat,
                observability_constrained: true,
                ..FilterSpec::default()
            },
            nhc: NhcSpec::default(),
            zupt: ZuptSpec::default(),
        }
    }
}

/// Validated NHC settings, SI units (a part of [`EkfNhcParams`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NhcParams {
    lateral_sigma: f64,
    vertical_sigma: f64,
    interval: f64,
    fit_on_training: bool,
    use_lever_arm: bool,
    second_order: bool,
}

impl NhcParams {
    /// Lateral sigma [m/s].
    pub fn lateral_sigma(&self) -> f64 {
        self.lateral_sigma
    }
    /// Vertical sigma [m/s].
    pub fn vertical_sigma(&self) -> f64 {
        self.vertical_sigma
    }
    /// Update interval \[s\] (0: every sample).
    pub fn interval(&self) -> f64 {
        self.interval
    }
    /// Whether a benchmark fits the sigmas on its training runs ([`super::nhc_fit`]).
    pub fn fit_on_training(&self) -> bool {
        self.fit_on_training
    }
    /// Whether a benchmark holds the NHC at the body reference point its record's lever arm
    /// gives.
    pub fn use_lever_arm(&self) -> bool {
        self.use_lever_arm
    }
    /// Whether the NHC updates carry their second-order terms ([`super::second_order`]).
    pub fn second_order(&self) -> bool {
        self.second_order
    }
}

/// Validated ZUPT settings, SI units (a part of [`EkfNhcParams`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZuptParams {
    sigma: f64,
    window: f64,
    spread: StationarityThresholds,
    start_probability: f64,
    max_rate_residual: f64,
    max_start_speed: f64,
    onset_window: f64,
    onset_accel: f64,
    onset_rate: f64,
    gate_probability: Option<f64>,
}

impl ZuptParams {
    /// Sigma per axis [m/s].
    pub fn sigma(&self) -> f64 {
        self.sigma
    }
    /// Window length \[s\].
    pub fn window(&self) -> f64 {
        self.window
    }
    /// Spread limits of the long window.
    pub fn spread(&self) -> StationarityThresholds {
        self.spread
    }
    /// Chi-square probability of the specific-force test that starts a stop.
    pub fn start_probability(&self) -> f64 {
        self.start_probability
    }
    /// Largest norm of the window-mean rate minus the rate expected at rest [rad/s].
    pub fn max_rate_residual(&self) -> f64 {
        self.max_rate_residual
    }
    /// Largest speed of the filter's estimate at which a stop may start [m/s].
    pub fn max_start_speed(&self) -> f64 {
        self.max_start_speed
    }
    /// Short onset window \[s\].
    pub fn onset_window(&self) -> f64 {
        self.onset_window
    }
    /// Onset threshold on the specific force [m/s^2].
    pub fn onset_accel(&self) -> f64 {
        self.onset_accel
    }
    /// Onset threshold on the angular rate [rad/s].
    pub fn onset_rate(&self) -> f64 {
        self.onset_rate
    }
    /// NIS gate probability (None: no gate).
    pub fn gate_probability(&self) -> Option<f64> {
        self.gate_probability
    }
}

/// Validated parameters of the `ekf-nhc` navigator; built by [`EkfNhcSpec::validate`] or
/// `Default`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EkfNhcParams {
    filter: FilterParams,
    nhc: NhcParams,
    zupt: Option<ZuptParams>,
    nhc_imu_from_point_m: [f64; 3],
}

impl EkfNhcParams {
    /// Filter core.
    pub fn filter(&self) -> FilterParams {
        self.filter
    }
    /// NHC.
    pub fn nhc(&self) -> NhcParams {
        self.nhc
    }
    /// ZUPT, when enabled.
    pub fn zupt(&self) -> Option<ZuptParams> {
        self.zupt
    }
    /// These parameters with another filter core (e.g. one matched to a recording's IMU by
    /// [`FilterParams::with_imu`]); the NHC and ZUPT stay.
    pub fn with_filter(mut self, filter: FilterParams) -> Self {
        self.filter = filter;
        self
    }
    /// r \[m\]: the IMU's position relative to the point whose lateral and vertical velocity
    /// the NHC holds at zero, in the IMU's axes: the NHC then holds rows 2 and 3 of
    /// v^b - w x r at zero (`measurement::NonHolonomicAt`). Zero (the default): the NHC at the
    /// IMU.
    pub fn nhc_imu_from_point_m(&self) -> [f64; 3] {
        self.nhc_imu_from_point_m
    }
    /// These parameters with the NHC at the point the IMU sits at `imu_from_point_m` from
    /// (IMU axes \[m\]: a record's lever arm from the body reference point); the rest stays.
    ///
    /// # Errors
    /// A non-finite component.
    pub fn with_nhc_lever_arm(mut self, imu_from_point_m: [f64; 3]) -> Result<Self> {
        self.nhc_imu_from_point_m = validate::finite3("ekf-nhc.nhc.lever_arm_m", imu_from_point_m)?;
        Ok(self)
    }
    /// These parameters with the NHC's point a further `lever_arm_m` \[m\] behind along body x
    /// (the fitted distance of the IMU's reference ahead of the rear axle) and the lateral
    /// sigma `lateral_sigma` [m/s] (fitted on training runs, say); the rest stays.
    ///
    /// # Errors
    /// A non-finite lever arm or a sigma that is not finite and > 0.
    pub fn with_nhc_fit(mut self, lever_arm_m: f64, lateral_sigma: f64) -> Result<Self> {
        self.nhc_imu_from_point_m[0] += validate::finite("ekf-nhc.nhc.lever_arm_m", lever_arm_m)?;
        self.nhc.lateral_sigma =
            validate::positive("ekf-nhc.nhc.lateral_sigma_mps", lateral_sigma)?;
        Ok(self)
    }
    /// These parameters with the NHC's second-order terms on or off ([`super::second_order`]);
    /// the rest stays.
    pub fn with_nhc_second_order(mut self, second_order: bool) -> Self {
        self.nhc.second_order = second_order;
        self
    }
    /// These parameters with the NHC sigmas `lateral_sigma` and `vertical_sigma` [m/s]
    /// (fitted on training runs by [`super::nhc_fit`], say); the rest stays.
    ///
    /// # Errors
    /// A sigma that is not finite and > 0.
    pub fn with_nhc_sigmas(mut self, lateral_sigma: f64, vertical_sigma: f64) -> Result<Self> {
        self.nhc.lateral_sigma =
            validate::positive("ekf-nhc.nhc.lateral_sigma_mps", lateral_sigma)?;
        self.nhc.vertical_sigma =
            validate::positive("ekf-nhc.nhc.vertical_sigma_mps", vertical_sigma)?;
        Ok(self)
    }
}

impl Default for EkfNhcParams {
    fn default() -> Self {
        EkfNhcSpec::default()
            .validate()
            .unwrap_or_else(|_| unreachable!("the default [ekf-nhc] is valid"))
    }
}

impl EkfNhcSpec {
    /// Parses the body of an `[ekf-nhc]` section.
    ///
    /// # Errors
    /// [`crate::Error::Toml`] for syntax errors and unknown fields.
    pub fn from_toml(text: &str) -> Result<Self> {
        check::parse_section("ekf-nhc", text)
    }

    /// Validates.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the field.
    pub fn validate(&self) -> Result<EkfNhcParams> {
        let n = &self.nhc;
        let z = &self.zupt;
        let nhc = NhcParams {
            lateral_sigma: validate::positive(
                "ekf-nhc.nhc.lateral_sigma_mps",
                n.lateral_sigma_mps,
            )?,
            vertical_sigma: validate::positive(
                "ekf-nhc.nhc.vertical_sigma_mps",
                n.vertical_sigma_mps,
            )?,
            interval: validate::in_interval(
                "ekf-nhc.nhc.interval_s",
                n.interval_s,
                Interval::closed(0.0, 60.0),
            )?,
            fit_on_training: n.fit_on_training,
            use_lever_arm: n.use_lever_arm,
            second_order: n.second_order,
        };
        let zupt = ZuptParams {
            sigma: validate::positive("ekf-nhc.zupt.sigma_mps", z.sigma_mps)?,
            window: validate::in_interval(
                "ekf-nhc.zupt.window_s",
                z.window_s,
                Interval::closed(0.01, 60.0),
            )?,
            spread: StationarityThresholds::validate(
                "ekf-nhc.zupt",
                z.max_accel_std_mps2,
                z.max_gyro_std_rad_per_s,
            )?,
            start_probability: validate::in_interval(
                "ekf-nhc.zupt.start_probability",
                z.start_probability,
                Interval::open(0.0, 1.0),
            )?,
            max_rate_residual: validate::positive(
                "ekf-nhc.zupt.max_rate_residual_rad_per_s",
                z.max_rate_residual_rad_per_s,
            )?,
            max_start_speed: validate::positive(
                "ekf-nhc.zupt.max_start_speed_mps",
                z.max_start_speed_mps,
            )?,
            onset_window: validate::in_interval(
                "ekf-nhc.zupt.onset_window_s",
                z.onset_window_s,
                Interval::closed(0.01, 60.0),
            )?,
            onset_accel: validate::positive("ekf-nhc.zupt.onset_accel_mps2", z.onset_accel_mps2)?,
            onset_rate: validate::positive(
                "ekf-nhc.zupt.onset_rate_rad_per_s",
                z.onset_rate_rad_per_s,
            )?,
            gate_probability: {
                let p = validate::in_interval(
                    "ekf-nhc.zupt.gate_probability",
                    z.gate_probability,
                    Interval::closed(0.5, 1.0),
                )?;
                (p < 1.0).then_some(p)
            },
        };
        Ok(EkfNhcParams {
            filter: self.filter.validate("ekf-nhc.filter")?,
            nhc,
            zupt: z.enabled.then_some(zupt),
            nhc_imu_from_point_m: [0.0; 3],
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Relative tolerance of a documented default against the code's: round-off only (a
    /// latitude stored as radians and shown in degrees).
    const DOC_TOL: f64 = 1e-12;

    #[test]
    fn module_doc_shows_the_defaults() {
        let doc = sim::doc_check::module_doc_toml(include_str!("hyperparams.rs"));
        let code = toml::Value::try_from(EkfNhcSpec::default()).unwrap();
        sim::doc_check::assert_doc_matches("ekf-nhc", &doc["ekf-nhc"], &code, DOC_TOL);
    }

    #[test]
    fn gauss_markov_ratio_is_the_simulators() {
        // the doc of GM_ALLAN_PEAK: "the simulator uses the same mapping"
        let sim = sim::imu_errors::process::GM_ALLAN_PEAK_RATIO;
        assert!(
            (GM_ALLAN_PEAK - sim).abs() < 1e-6,
            "{GM_ALLAN_PEAK} vs {sim}"
        );
    }

    #[test]
    fn defaults_validate_to_dot_values() {
        let p = EkfNhcParams::default();
        assert!((p.filter().accel_noise_density() - 1.1768e-3).abs() < 1e-6);
        assert!((p.filter().gyro_noise_density() - 1.2217e-4).abs() < 1e-7);
        // q = 2 (B / 0.617)^2 / T for the gyro: B = 10 deg/h
        let sigma = 10.0 * DEG_PER_H / GM_ALLAN_PEAK;
        assert!((p.filter().gyro_bias_psd() - 2.0 * sigma * sigma / 100.0).abs() < 1e-20);
        assert!(p.zupt().is_some());
        assert_eq!(p.filter().discretisation_order(), 2);
        assert_eq!(p.filter().mechanization(), MechanizationKind::Flat);
        assert_eq!(
            FilterParams::default().mechanization(),
            MechanizationKind::Full
        );
    }

    #[test]
    fn bad_order_and_sigma_name_their_fields() {
        let s = EkfNhcSpec::from_toml("[filter]\ndiscretisation_order = 3").unwrap();
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("ekf-nhc.filter.discretisation_order"), "{msg}");
        assert!(msg.contains('3'), "{msg}");
        let e = FilterParams::default()
            .with_discretisation_order(3)
            .unwrap_err();
        let msg = e.to_string();
        assert!(
            msg.contains("filter.discretisation_order") && msg.contains('3'),
            "{msg}"
        );
        let s = EkfNhcSpec::from_toml("[nhc]\nlateral_sigma_mps = 0.0").unwrap();
        let msg = s.validate().unwrap_err().to_string();
        assert!(msg.contains("ekf-nhc.nhc.lateral_sigma_mps"), "{msg}");
        let s = EkfNhcSpec::from_toml("[filter.noise]\nbias_correlation_time_s = -5.0").unwrap();
        let msg = s.validate().unwrap_err().to_string();
        assert!(
            msg.contains("ekf-nhc.filter.noise.bias_correlation_time_s"),
            "{msg}"
        );
    }

    #[test]
    fn matching_an_imu_in_si_equals_configuring_it_in_file_units() {
        // the same IMU given in the file's units and in SI gives the same filter
        let mut spec = FilterSpec::default();
        spec.noise.accel_noise_density_ug_per_sqrt_hz = 60.0;
        spec.noise.gyro_noise_density_deg_per_s_per_sqrt_hz = 0.004;
        spec.initial.accel_bias_mg = 2.0;
        spec.initial.gyro_bias_deg_per_h = 50.0;
        let from_file = spec.validate("filter").unwrap();
        let from_si = FilterParams::default()
            .with_imu(&ImuFigures {
                accel_noise_density: 60.0 * MICRO_G_PER_SQRT_HZ,
                gyro_noise_density: 0.004 * DEG_PER_S_PER_SQRT_HZ,
                accel_turn_on_bias: 2.0 * MILLI_G,
                gyro_turn_on_bias: 50.0 * DEG_PER_H,
            })
            .unwrap();
        let rel = |a: f64, b: f64| ((a - b) / b).abs();
        assert!(
            rel(
                from_si.accel_noise_density(),
                from_file.accel_noise_density()
            ) < 1e-15
        );
        assert!(rel(from_si.gyro_noise_density(), from_file.gyro_noise_density()) < 1e-15);
        let (a, b) = (from_si.initial_sigma(), from_file.initial_sigma());
        assert!(
            rel(a.accel_bias(), b.accel_bias()) < 1e-15
                && rel(a.gyro_bias(), b.gyro_bias()) < 1e-15
        );
        let e = FilterParams::default()
            .with_imu(&ImuFigures {
                accel_noise_density: 0.0,
                ..ImuFigures {
                    accel_noise_density: 1.0,
                    gyro_noise_density: 1.0,
                    accel_turn_on_bias: 0.0,
                    gyro_turn_on_bias: 0.0,
                }
            })
            .unwrap_err();
        assert!(e.to_string().contains("imu.accel_noise_density"), "{e}");
    }

    #[test]
    fn unknown_nested_field_is_rejected() {
        let err = EkfNhcSpec::from_toml("[zupt]\nsigma = 0.1").unwrap_err();
        let msg = err.to_string();
        assert!(msg.contains("sigma") && msg.contains("ekf-nhc"), "{msg}");
    }

    #[test]
    fn gate_probability_one_switches_the_gate_off() {
        let s = EkfNhcSpec::from_toml("[zupt]\ngate_probability = 1.0").unwrap();
        assert_eq!(
            s.validate().unwrap().zupt().unwrap().gate_probability(),
            None
        );
        let s = EkfNhcSpec::from_toml("[zupt]\nenabled = false").unwrap();
        assert!(s.validate().unwrap().zupt().is_none());
    }

    #[test]
    fn filter_values_set_with_with_are_what_the_getters_return() {
        let p = FilterParams::default()
            .with_mechanization(MechanizationKind::Flat)
            .with_discretisation_order(1)
            .unwrap();
        assert_eq!(p.mechanization(), MechanizationKind::Flat);
        assert_eq!(p.discretisation_order(), 1);
        // nothing else moved
        let d = FilterParams::default();
        assert_eq!(p.initial_sigma(), d.initial_sigma());
        assert_eq!(p.accel_bias_psd(), d.accel_bias_psd());
    }
}
