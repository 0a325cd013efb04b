//! Configuration of MoRPI: `[morpi-a]` and `[morpi-g]` sections.
//!
//! Peak thresholds are in seconds and physical units; they are converted to samples with the
//! run's sample rate (median IMU interval), rounded to the nearest sample, which reproduces the
//! reference code's counts at 120 Hz (docs/physics.md section 4): 0.83 s -> 100 samples,
//! 0.54 s -> 65, 0.92 s -> 110.
//!
//! ```toml
//! [morpi-a]                      # lateral specific force f_y
//! min_peak_spacing_s = 0.83
//! min_prominence_mps2 = 0.9
//! min_width_s = 0.54             # measured at the full base (rel_height 1)
//! # min_height_mps2 = ...        # absent: no height threshold
//! heading = "circular-mean"      # or "straight-route"
//! turn_threshold_deg = 45.0      # straight-route only
//! # gain = 0.88                  # absent: calibrate with MorpiCalibration::fit
//! # noise_density_mps2_per_sqrt_hz = 1.18e-3   # absent: the dataset's IMU figure, else estimated
//!
//! [morpi-g]                      # yaw rate w_z
//! min_peak_spacing_s = 0.92
//! min_prominence_rad_per_s = 0.3
//! min_height_rad_per_s = 0.25
//! # min_width_s = ...            # absent: no width threshold
//! # noise_density_rad_per_s_per_sqrt_hz = 1.22e-4
//! ```
//!
//! A threshold can be neutralised with 0 (prominence, width) or a very negative height.
//!
//! The noise density is the sensor's white-noise density of the segmented axis (the
//! accelerometer's for MoRPI-A, the gyro's for MoRPI-G; the values above are the Xsens DOT
//! datasheet's 120 ug/sqrt(Hz) and 0.007 deg/s/sqrt(Hz)). It sets the guard against strides
//! made of noise ([`super::noise`]); when set it takes precedence over the dataset's figure.

use super::peaks::PeakCriteria;
use crate::check;
use crate::error::{Error, Result};
use nav::units::DEG;
use nav::validate::{self, Interval, InvalidParameter};
use serde::{Deserialize, Serialize};

/// Which signal MoRPI segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MorpiVariant {
    /// MoRPI-A: lateral specific force f_y [m/s^2].
    Accel,
    /// MoRPI-G: yaw rate w_z [rad/s].
    Gyro,
}

impl MorpiVariant {
    /// Navigator name (`morpi-a` or `morpi-g`).
    pub fn name(&self) -> &'static str {
        match self {
            MorpiVariant::Accel => "morpi-a",
            MorpiVariant::Gyro => "morpi-g",
        }
    }
    /// The segmented signal's name with its unit.
    pub fn signal_name(&self) -> &'static str {
        match self {
            MorpiVariant::Accel => "f_y [m/s^2]",
            MorpiVariant::Gyro => "w_z [rad/s]",
        }
    }
    /// The segmented signal of one sample.
    pub fn signal(&self, s: &nav::ImuSample) -> f64 {
        match self {
            MorpiVariant::Accel => s.f_b.y(),
            MorpiVariant::Gyro => s.w_b.z(),
        }
    }
}

/// How the heading of a segment is formed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum HeadingSpec {
    /// Circular mean of the gyro-integrated heading over the segment (the paper: heading from
    /// the DCM).
    #[default]
    CircularMean,
    /// The reference code's straight-route prior: the route keeps the initial heading and
    /// changes only when the gyro heading change accumulated over whole segments exceeds the
    /// turn threshold.
    StraightRoute,
}

/// Validated heading mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum HeadingMode {
    /// Circular mean over the segment.
    CircularMean,
    /// Straight-route prior with the given turn threshold \[rad\].
    StraightRoute {
        /// Accumulated heading change that counts as a turn \[rad\].
        turn_threshold: f64,
    },
}

/// The `[morpi-a]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MorpiASpec {
    /// Minimum spacing between peaks \[s\].
    pub min_peak_spacing_s: f64,
    /// Minimum prominence of an f_y peak [m/s^2].
    pub min_prominence_mps2: f64,
    /// Minimum width at the full base \[s\]; absent: no width threshold.
    pub min_width_s: Option<f64>,
    /// Minimum height of an f_y peak [m/s^2]; absent: no height threshold.
    pub min_height_mps2: Option<f64>,
    /// Heading mode.
    pub heading: HeadingSpec,
    /// Turn threshold of the straight-route prior \[deg\].
    pub turn_threshold_deg: f64,
    /// Segment-length gain k [m / (m/s^2)^(1/4)]; absent: calibrate on training data.
    pub gain: Option<f64>,
    /// Accelerometer white-noise density [m/s^2/sqrt(Hz)]; absent: the dataset's IMU figure,
    /// else estimated from the run ([`super::noise`]).
    pub noise_density_mps2_per_sqrt_hz: Option<f64>,
}

impl Default for MorpiASpec {
    fn default() -> Self {
        Self {
            min_peak_spacing_s: 0.83,
            min_prominence_mps2: 0.9,
            min_width_s: Some(0.54),
            min_height_mps2: None,
            heading: HeadingSpec::CircularMean,
            turn_threshold_deg: 45.0,
            gain: None,
            noise_density_mps2_per_sqrt_hz: None,
        }
    }
}

/// The `[morpi-g]` section.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MorpiGSpec {
    /// Minimum spacing between peaks \[s\].
    pub min_peak_spacing_s: f64,
    /// Minimum prominence of a w_z peak [rad/s].
    pub min_prominence_rad_per_s: f64,
    /// Minimum width at the full base \[s\]; absent: no width threshold.
    pub min_width_s: Option<f64>,
    /// Minimum height of a w_z peak [rad/s]; absent: no height threshold.
    pub min_height_rad_per_s: Option<f64>,
    /// Heading mode.
    pub heading: HeadingSpec,
    /// Turn threshold of the straight-route prior \[deg\].
    pub turn_threshold_deg: f64,
    /// Segment-length gain k [m / (rad/s)^(1/4)]; absent: calibrate on training data.
    pub gain: Option<f64>,
    /// Gyro white-noise density [rad/s/sqrt(Hz)]; absent: the dataset's IMU figure, else
    /// estimated from the run ([`super::noise`]).
    pub noise_density_rad_per_s_per_sqrt_hz: Option<f64>,
}

impl Default for MorpiGSpec {
    fn default() -> Self {
        Self {
            min_peak_spacing_s: 0.92,
            min_prominence_rad_per_s: 0.3,
            min_width_s: None,
            min_height_rad_per_s: Some(0.25),
            heading: HeadingSpec::CircularMean,
            turn_threshold_deg: 45.0,
            gain: None,
            noise_density_rad_per_s_per_sqrt_hz: None,
        }
    }
}

/// Validated MoRPI parameters (SI units, times in seconds); built by the specs' `validate` or
/// [`MorpiParams::defaults`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MorpiParams {
    variant: MorpiVariant,
    min_peak_spacing: f64,
    min_prominence: f64,
    min_width: Option<f64>,
    min_height: Option<f64>,
    heading: HeadingMode,
    gain: Option<f64>,
    noise_density: Option<f64>,
}

/// Relative height of the width measurement: the full base, as in the reference code.
pub const WIDTH_REL_HEIGHT: f64 = 1.0;

impl MorpiParams {
    /// Signal.
    pub fn variant(&self) -> MorpiVariant {
        self.variant
    }
    /// Minimum peak spacing \[s\].
    pub fn min_peak_spacing(&self) -> f64 {
        self.min_peak_spacing
    }
    /// Minimum prominence (signal units).
    pub fn min_prominence(&self) -> f64 {
        self.min_prominence
    }
    /// Minimum width at the full base \[s\].
    pub fn min_width(&self) -> Option<f64> {
        self.min_width
    }
    /// Minimum height (signal units).
    pub fn min_height(&self) -> Option<f64> {
        self.min_height
    }
    /// Heading mode.
    pub fn heading(&self) -> HeadingMode {
        self.heading
    }
    /// Gain k, when configured.
    pub fn gain(&self) -> Option<f64> {
        self.gain
    }
    /// The configured white-noise density of the segmented axis [unit/sqrt(Hz)], when set.
    pub fn noise_density(&self) -> Option<f64> {
        self.noise_density
    }

    /// The defaults of a variant (docs/physics.md section 4), without a gain.
    pub fn defaults(variant: MorpiVariant) -> Self {
        let r = match variant {
            MorpiVariant::Accel => MorpiASpec::default().validate(),
            MorpiVariant::Gyro => MorpiGSpec::default().validate(),
        };
        r.unwrap_or_else(|_| unreachable!("default MoRPI specs are valid"))
    }

    /// The peak criteria in samples at sample rate `fs` \[Hz\] (thresholds rounded to the
    /// nearest sample).
    pub fn criteria(&self, fs: f64) -> PeakCriteria {
        let samples = |s: f64| (s * fs).round();
        PeakCriteria {
            min_height: self.min_height,
            min_prominence: Some(self.min_prominence),
            min_width: self.min_width.map(samples),
            rel_height: WIDTH_REL_HEIGHT,
            min_distance: Some(samples(self.min_peak_spacing).max(1.0) as usize),
        }
    }

    /// The peak thresholds in words, for messages: `prominence 0.9, width 0.54 s, spacing
    /// 0.83 s` (the height only where one is set).
    pub fn describe_thresholds(&self) -> String {
        let mut parts = vec![format!("prominence {}", self.min_prominence)];
        if let Some(h) = self.min_height {
            parts.push(format!("height {h}"));
        }
        if let Some(w) = self.min_width {
            parts.push(format!("width {w} s"));
        }
        parts.push(format!("spacing {} s", self.min_peak_spacing));
        parts.join(", ")
    }

    /// The gain, or an error naming the missing field.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] when no gain is configured.
    pub fn require_gain(&self) -> Result<f64> {
        self.gain.ok_or_else(|| {
            Error::InvalidParameter(InvalidParameter::new(
                format!("{}.gain", self.variant.name()),
                "absent",
                "a finite value > 0, or a gain from MorpiCalibration::fit on training runs",
            ))
        })
    }
}

#[allow(clippy::too_many_arguments)]
fn validate_common(
    variant: MorpiVariant,
    spacing: f64,
    prominence: (&str, f64),
    width: Option<f64>,
    height: Option<f64>,
    heading: HeadingSpec,
    turn_deg: f64,
    gain: Option<f64>,
    noise_density: (&str, Option<f64>),
) -> Result<MorpiParams> {
    let p = variant.name();
    let f = |n: &str| format!("{p}.{n}");
    let min_peak_spacing = validate::in_interval(
        &f("min_peak_spacing_s"),
        spacing,
        Interval::closed(0.0, 60.0),
    )?;
    let min_prominence = validate::non_negative(&f(prominence.0), prominence.1)?;
    let min_width = width
        .map(|w| validate::in_interval(&f("min_width_s"), w, Interval::closed(0.0, 60.0)))
        .transpose()?;
    if let Some(h) = height {
        if !h.is_finite() {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                f(match variant {
                    MorpiVariant::Accel => "min_height_mps2",
                    MorpiVariant::Gyro => "min_height_rad_per_s",
                }),
                h,
                "a finite value",
            )));
        }
    }
    let turn = validate::in_interval(
        &f("turn_threshold_deg"),
        turn_deg,
        Interval::open(0.0, 180.0),
    )? * DEG;
    let gain = gain
        .map(|g| validate::positive(&f("gain"), g))
        .transpose()?;
    let noise_density = noise_density
        .1
        .map(|d| validate::positive(&f(noise_density.0), d))
        .transpose()?;
    Ok(MorpiParams {
        variant,
        min_peak_spacing,
        min_prominence,
        min_width,
        min_height: height,
        heading: match heading {
            HeadingSpec::CircularMean => HeadingMode::CircularMean,
            HeadingSpec::StraightRoute => HeadingMode::StraightRoute {
                turn_threshold: turn,
            },
        },
        gain,
        noise_density,
    })
}

impl MorpiASpec {
    /// Parses the body of a `[morpi-a]` section.
    ///
    /// # Errors
    /// [`Error::Toml`] for syntax errors and unknown fields.
    pub fn from_toml(text: &str) -> Result<Self> {
        check::parse_section("morpi-a", text)
    }
    /// Validates.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field.
    pub fn validate(&self) -> Result<MorpiParams> {
        validate_common(
            MorpiVariant::Accel,
            self.min_peak_spacing_s,
            ("min_prominence_mps2", self.min_prominence_mps2),
            self.min_width_s,
            self.min_height_mps2,
            self.heading,
            self.turn_threshold_deg,
            self.gain,
            (
                "noise_density_mps2_per_sqrt_hz",
                self.noise_density_mps2_per_sqrt_hz,
            ),
        )
    }
}

impl MorpiGSpec {
    /// Parses the body of a `[morpi-g]` section.
    ///
    /// # Errors
    /// [`Error::Toml`] for syntax errors and unknown fields.
    pub fn from_toml(text: &str) -> Result<Self> {
        check::parse_section("morpi-g", text)
    }
    /// Validates.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the field.
    pub fn validate(&self) -> Result<MorpiParams> {
        validate_common(
            MorpiVariant::Gyro,
            self.min_peak_spacing_s,
            ("min_prominence_rad_per_s", self.min_prominence_rad_per_s),
            self.min_width_s,
            self.min_height_rad_per_s,
            self.heading,
            self.turn_threshold_deg,
            self.gain,
            (
                "noise_density_rad_per_s_per_sqrt_hz",
                self.noise_density_rad_per_s_per_sqrt_hz,
            ),
        )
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
        for (section, code) in [
            (
                "morpi-a",
                toml::Value::try_from(MorpiASpec::default()).unwrap(),
            ),
            (
                "morpi-g",
                toml::Value::try_from(MorpiGSpec::default()).unwrap(),
            ),
        ] {
            sim::doc_check::assert_doc_matches(section, &doc[section], &code, DOC_TOL);
        }
    }

    #[test]
    fn reference_thresholds_give_the_reference_sample_counts_at_120_hz() {
        let a = MorpiParams::defaults(MorpiVariant::Accel).criteria(120.0);
        assert_eq!(a.min_distance, Some(100));
        assert_eq!(a.min_width, Some(65.0));
        assert_eq!(a.min_prominence, Some(0.9));
        assert_eq!(a.rel_height, 1.0);
        let g = MorpiParams::defaults(MorpiVariant::Gyro).criteria(120.0);
        assert_eq!(g.min_distance, Some(110));
        assert_eq!(g.min_height, Some(0.25));
        assert_eq!(g.min_width, None);
    }

    #[test]
    fn thresholds_are_described_with_their_units() {
        assert_eq!(
            MorpiParams::defaults(MorpiVariant::Accel).describe_thresholds(),
            "prominence 0.9, width 0.54 s, spacing 0.83 s"
        );
        assert_eq!(
            MorpiParams::defaults(MorpiVariant::Gyro).describe_thresholds(),
            "prominence 0.3, height 0.25, spacing 0.92 s"
        );
    }

    #[test]
    fn thresholds_scale_with_the_sample_rate() {
        let a = MorpiParams::defaults(MorpiVariant::Accel).criteria(60.0);
        assert_eq!(a.min_distance, Some(50));
    }

    #[test]
    fn missing_gain_names_the_field() {
        let msg = MorpiParams::defaults(MorpiVariant::Gyro)
            .require_gain()
            .unwrap_err()
            .to_string();
        assert!(msg.contains("morpi-g.gain"), "{msg}");
    }

    #[test]
    fn bad_values_name_their_fields() {
        let s = MorpiASpec::from_toml("gain = -1.0").unwrap();
        assert!(s
            .validate()
            .unwrap_err()
            .to_string()
            .contains("morpi-a.gain"));
        let s = MorpiGSpec::from_toml("turn_threshold_deg = 200.0").unwrap();
        let msg = s.validate().unwrap_err().to_string();
        assert!(
            msg.contains("morpi-g.turn_threshold_deg") && msg.contains("200"),
            "{msg}"
        );
        let err = MorpiGSpec::from_toml("min_prominence_mps2 = 1.0").unwrap_err();
        assert!(err.to_string().contains("min_prominence_mps2"), "{err}");
        let s = MorpiASpec::from_toml("noise_density_mps2_per_sqrt_hz = 0.0").unwrap();
        let msg = s.validate().unwrap_err().to_string();
        assert!(
            msg.contains("morpi-a.noise_density_mps2_per_sqrt_hz"),
            "{msg}"
        );
        let err = MorpiASpec::from_toml("noise_density_rad_per_s_per_sqrt_hz = 1e-4").unwrap_err();
        assert!(err.to_string().contains("noise_density_rad_per_s"), "{err}");
    }

    #[test]
    fn a_configured_noise_density_is_kept() {
        let s = MorpiGSpec::from_toml("noise_density_rad_per_s_per_sqrt_hz = 1.22e-4").unwrap();
        assert_eq!(s.validate().unwrap().noise_density(), Some(1.22e-4));
        assert_eq!(
            MorpiParams::defaults(MorpiVariant::Accel).noise_density(),
            None
        );
    }

    #[test]
    fn straight_route_parses() {
        let s =
            MorpiASpec::from_toml("heading = \"straight-route\"\nturn_threshold_deg = 30").unwrap();
        match s.validate().unwrap().heading() {
            HeadingMode::StraightRoute { turn_threshold } => {
                assert!((turn_threshold - 30.0 * DEG).abs() < 1e-15)
            }
            other => panic!("{other:?}"),
        }
    }
}
