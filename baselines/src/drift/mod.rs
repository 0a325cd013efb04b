//! Closed-form position-error growth of an unaided INS, the physical reference line of the
//! reports (docs/physics.md section 3; Woodman 2007, UCAM-CL-TR-696; Groves 2013, ch. 14.2;
//! Titterton and Weston 2004).
//!
//! Each error source gives a 1-sigma (or, for a deterministic bias, exact) position error along
//! one axis that grows as a power of time, short-term (t much less than the 84-minute Schuler
//! period; with Schuler feedback the bias terms differ by under 2 % at 300-400 s):
//!
//! | term | sigma(t) | exponent | RMS over [0, T] | planar | spatial |
//! |---|---|---|---|---|---|
//! | accelerometer white noise N_a | N_a t^1.5 / sqrt(3) | 1.5 | final / 2 | 2 axes | 3 axes |
//! | accelerometer bias b_a | b_a t^2 / 2 | 2 | final / sqrt(5) | 2 axes | 3 axes |
//! | gyro white noise N_g through tilt | g N_g t^2.5 / sqrt(20) | 2.5 | final / sqrt(6) | - | 2 axes |
//! | gyro bias b_g through tilt | g b_g t^3 / 6 | 3 | final / sqrt(7) | - | 2 axes |
//! | tilt d0 (initial error; planar: uncompensated mounting tilt) | g d0 t^2 / 2 | 2 | final / sqrt(5) | 2 axes | 2 axes |
//! | initial velocity error dv0 | dv0 t | 1 | final / sqrt(3) | 2 axes | 3 axes |
//! | yaw-gyro bias at speed v (cross-track) | v b_gz t^2 / 2 | 2 | final / sqrt(5) | 1 axis | 1 axis |
//! | yaw-gyro white noise at speed v (cross-track) | v N_g t^1.5 / sqrt(3) | 1.5 | final / 2 | 1 axis | 1 axis |
//!
//! The RMS over [0, T] of c t^n is c T^n / sqrt(2n + 1). The last row is derived the same way as
//! the first (heading error N_g sqrt(t) integrated at speed v); it is not in the source table.
//! The per-axis total is the root-sum-square of the terms; the radial total weights each term by
//! the number of axes it acts on, sqrt(sum axes_i sigma_i^2), to compare with a horizontal (2D
//! model) or spatial (3D model) ATE. On rotation-rich paths a body-fixed accelerometer bias is
//! modulated by the heading and grows far slower than b_a t^2 / 2 (docs/physics.md section 3: about
//! 7 m PRMSE on a 5-minute circle against 200 m on a straight line); the curves assume a straight
//! path. On a real path, [`planar_path_reference`] (level planar INS) and
//! [`spatial_path_reference`] (3D INS, the EKF's 15-state error model) propagate the same error
//! sources through the error dynamics linearised along the true attitude and specific force
//! (a linear covariance analysis), which captures that modulation.

mod covariance;
mod path;
mod spatial;

pub use path::{planar_path_reference, PlanarPathSample};
pub use spatial::{spatial_path_reference, SpatialPathSample};

use crate::error::{Error, Result};
use nav::validate::{self, InvalidParameter};

/// IMU error magnitudes and initial errors, in SI units (plain numbers: no simulator types).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DriftInputs {
    /// Accelerometer white-noise density N_a [m/s/sqrt(s)] (= m/s^2/sqrt(Hz)).
    pub accel_noise_density: f64,
    /// Accelerometer bias, one axis [m/s^2].
    pub accel_bias: f64,
    /// Gyro white-noise density N_g [rad/sqrt(s)] (= rad/s/sqrt(Hz)).
    pub gyro_noise_density: f64,
    /// Gyro bias, one axis [rad/s].
    pub gyro_bias: f64,
    /// Initial (3D) or uncompensated (planar) tilt error d0 \[rad\].
    pub tilt: f64,
    /// Initial velocity error dv0 [m/s].
    pub initial_velocity_error: f64,
    /// Speed along the path for the heading terms [m/s].
    pub speed: f64,
    /// Gravity magnitude [m/s^2].
    pub gravity: f64,
}

/// Which INS the reference describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DriftModel {
    /// Level planar INS: gravity does not enter, heading errors act through the speed.
    Planar,
    /// 3D INS: gyro errors act through tilt on the horizontal axes.
    Spatial,
}

/// One error source's curve.
#[derive(Clone, Debug, PartialEq)]
pub struct DriftTerm {
    /// Short name (e.g. `accel noise`).
    pub name: &'static str,
    /// Coefficient c of sigma(t) = c t^n.
    pub coefficient: f64,
    /// Exponent n.
    pub exponent: f64,
    /// Number of position axes the term acts on.
    pub axes: usize,
    /// (t \[s\], sigma \[m\]) samples.
    pub curve: Vec<(f64, f64)>,
}

impl DriftTerm {
    /// sigma(t) \[m\].
    pub fn sigma(&self, t: f64) -> f64 {
        self.coefficient * t.powf(self.exponent)
    }
    /// RMS over [0, T] divided by the final value: 1 / sqrt(2n + 1).
    pub fn rms_factor(&self) -> f64 {
        1.0 / (2.0 * self.exponent + 1.0).sqrt()
    }
    /// RMS of sigma(t) over [0, T] \[m\].
    pub fn rms_over(&self, duration: f64) -> f64 {
        self.sigma(duration) * self.rms_factor()
    }
}

/// The closed-form reference for one IMU and duration.
#[derive(Clone, Debug, PartialEq)]
pub struct DriftReference {
    /// Model.
    pub model: DriftModel,
    /// Duration T \[s\].
    pub duration: f64,
    /// The terms with a non-zero coefficient.
    pub terms: Vec<DriftTerm>,
    /// Root-sum-square of the terms, per axis: (t, sigma).
    pub total_per_axis: Vec<(f64, f64)>,
    /// Root-sum-square weighted by the axes each term acts on: (t, sigma), to compare with ATE.
    pub total_radial: Vec<(f64, f64)>,
}

impl DriftReference {
    /// Builds the reference on `points` evenly spaced times over [0, duration].
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a non-positive duration, fewer than two points, or a
    /// negative or non-finite input.
    pub fn new(
        inputs: &DriftInputs,
        model: DriftModel,
        duration: f64,
        points: usize,
    ) -> Result<Self> {
        validate::positive("drift.duration_s", duration)?;
        if points < 2 {
            return Err(Error::InvalidParameter(InvalidParameter::new(
                "drift.points",
                points,
                ">= 2",
            )));
        }
        let fields = [
            ("drift.accel_noise_density", inputs.accel_noise_density),
            ("drift.accel_bias", inputs.accel_bias),
            ("drift.gyro_noise_density", inputs.gyro_noise_density),
            ("drift.gyro_bias", inputs.gyro_bias),
            ("drift.tilt", inputs.tilt),
            (
                "drift.initial_velocity_error",
                inputs.initial_velocity_error,
            ),
            ("drift.speed", inputs.speed),
            ("drift.gravity", inputs.gravity),
        ];
        for (name, v) in fields {
            // biases and errors are magnitudes here; the sign does not change the growth
            validate::non_negative(name, v.abs())?;
        }
        let g = inputs.gravity;
        let spatial_axes = |planar: usize, spatial: usize| match model {
            DriftModel::Planar => planar,
            DriftModel::Spatial => spatial,
        };
        let mut raw: Vec<(&'static str, f64, f64, usize)> = vec![
            (
                "accel noise",
                inputs.accel_noise_density / 3f64.sqrt(),
                1.5,
                spatial_axes(2, 3),
            ),
            (
                "accel bias",
                inputs.accel_bias.abs() / 2.0,
                2.0,
                spatial_axes(2, 3),
            ),
            ("tilt", g * inputs.tilt.abs() / 2.0, 2.0, 2),
            (
                "initial velocity",
                inputs.initial_velocity_error.abs(),
                1.0,
                spatial_axes(2, 3),
            ),
            (
                "yaw-gyro bias at speed",
                inputs.speed.abs() * inputs.gyro_bias.abs() / 2.0,
                2.0,
                1,
            ),
            (
                "yaw-gyro noise at speed",
                inputs.speed.abs() * inputs.gyro_noise_density / 3f64.sqrt(),
                1.5,
                1,
            ),
        ];
        if model == DriftModel::Spatial {
            raw.push((
                "gyro noise via tilt",
                g * inputs.gyro_noise_density / 20f64.sqrt(),
                2.5,
                2,
            ));
            raw.push((
                "gyro bias via tilt",
                g * inputs.gyro_bias.abs() / 6.0,
                3.0,
                2,
            ));
        }
        let times: Vec<f64> = (0..points)
            .map(|i| duration * i as f64 / (points - 1) as f64)
            .collect();
        let terms: Vec<DriftTerm> = raw
            .into_iter()
            .filter(|r| r.1 > 0.0)
            .map(|(name, coefficient, exponent, axes)| DriftTerm {
                name,
                coefficient,
                exponent,
                axes,
                curve: times
                    .iter()
                    .map(|&t| (t, coefficient * t.powf(exponent)))
                    .collect(),
            })
            .collect();
        let total = |weighted: bool| -> Vec<(f64, f64)> {
            times
                .iter()
                .map(|&t| {
                    let s2: f64 = terms
                        .iter()
                        .map(|k| {
                            let w = if weighted { k.axes as f64 } else { 1.0 };
                            w * k.sigma(t).powi(2)
                        })
                        .sum();
                    (t, s2.sqrt())
                })
                .collect()
        };
        Ok(Self {
            model,
            duration,
            total_per_axis: total(false),
            total_radial: total(true),
            terms,
        })
    }

    /// A term by name.
    pub fn term(&self, name: &str) -> Option<&DriftTerm> {
        self.terms.iter().find(|t| t.name == name)
    }

    /// Final value of the per-axis total \[m\].
    pub fn final_per_axis(&self) -> f64 {
        self.total_per_axis.last().map_or(0.0, |p| p.1)
    }

    /// RMS over [0, T] of the radial total \[m\] (the quantity to compare with PRMSE), by the
    /// exact integral of the sum of squares: sqrt(sum_i axes_i (c_i T^n_i)^2 / (2 n_i + 1)).
    pub fn rms_radial(&self) -> f64 {
        self.terms
            .iter()
            .map(|k| k.axes as f64 * k.rms_over(self.duration).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::units::{DEG_PER_H, DEG_PER_S_PER_SQRT_HZ, MICRO_G_PER_SQRT_HZ};

    fn dot() -> DriftInputs {
        DriftInputs {
            accel_noise_density: 120.0 * MICRO_G_PER_SQRT_HZ,
            gyro_noise_density: 0.007 * DEG_PER_S_PER_SQRT_HZ,
            gyro_bias: 10.0 * DEG_PER_H,
            gravity: 9.81,
            ..DriftInputs::default()
        }
    }

    #[test]
    fn dot_grade_300_s_matches_the_reference_worked_numbers() {
        // docs/physics.md section 3: accel noise 3.5 m, gyro noise via tilt about 420 m, 10 deg/h
        // gyro bias via tilt about 2.1 km (final, 1 sigma, 300 s, full 3D)
        let r = DriftReference::new(&dot(), DriftModel::Spatial, 300.0, 31).unwrap();
        let at = |name: &str| r.term(name).unwrap().sigma(300.0);
        assert!(
            (at("accel noise") - 3.5).abs() < 0.05,
            "{}",
            at("accel noise")
        );
        assert!((at("gyro noise via tilt") - 420.0).abs() < 10.0);
        assert!((at("gyro bias via tilt") - 2140.0).abs() < 50.0);
    }

    #[test]
    fn rms_factors_are_the_table_values() {
        let inputs = DriftInputs {
            accel_noise_density: 1.0,
            accel_bias: 1.0,
            gyro_noise_density: 1.0,
            gyro_bias: 1.0,
            tilt: 1.0,
            initial_velocity_error: 1.0,
            speed: 1.0,
            gravity: 1.0,
        };
        let r = DriftReference::new(&inputs, DriftModel::Spatial, 10.0, 5).unwrap();
        let f = |n: &str| r.term(n).unwrap().rms_factor();
        assert!((f("accel noise") - 0.5).abs() < 1e-12);
        assert!((f("accel bias") - 1.0 / 5f64.sqrt()).abs() < 1e-12);
        assert!((f("gyro noise via tilt") - 1.0 / 6f64.sqrt()).abs() < 1e-12);
        assert!((f("gyro bias via tilt") - 1.0 / 7f64.sqrt()).abs() < 1e-12);
        assert!((f("initial velocity") - 1.0 / 3f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn rms_factor_matches_numerical_integration() {
        let inputs = DriftInputs {
            gyro_bias: 1e-4,
            gravity: 9.81,
            ..DriftInputs::default()
        };
        let r = DriftReference::new(&inputs, DriftModel::Spatial, 60.0, 6001).unwrap();
        let term = r.term("gyro bias via tilt").unwrap();
        // trapezoid over 6001 points: relative error O(1/N^2), well under 1e-4
        let c = &term.curve;
        let integral: f64 = c
            .windows(2)
            .map(|w| 0.5 * (w[0].1.powi(2) + w[1].1.powi(2)) * (w[1].0 - w[0].0))
            .sum();
        let rms = (integral / 60.0).sqrt();
        assert!((rms / term.rms_over(60.0) - 1.0).abs() < 1e-4);
    }

    #[test]
    fn planar_model_has_no_tilt_coupled_gyro_terms() {
        let mut inputs = dot();
        inputs.speed = 0.13;
        let r = DriftReference::new(&inputs, DriftModel::Planar, 600.0, 11).unwrap();
        assert!(r.term("gyro bias via tilt").is_none());
        let cross = r.term("yaw-gyro bias at speed").unwrap();
        assert!((cross.sigma(600.0) - 0.13 * 10.0 * DEG_PER_H * 600f64.powi(2) / 2.0).abs() < 1e-9);
        // totals: radial >= per axis, both grow
        let last = r.total_radial.last().unwrap().1;
        assert!(last >= r.final_per_axis());
        assert!(r.total_per_axis[5].1 < r.final_per_axis());
    }

    #[test]
    fn bad_duration_names_the_field() {
        let err = DriftReference::new(&dot(), DriftModel::Planar, 0.0, 10).unwrap_err();
        assert!(err.to_string().contains("drift.duration_s"), "{err}");
    }
}
