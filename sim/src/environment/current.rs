//! Water current: the motion of the water the vehicle flies through.
//!
//! ```toml
//! [current]
//! speed_mps = [0.0, 0.3]        # per-run magnitude, uniform on [min, max]
//! direction_deg = [0.0, 360.0]  # direction it flows towards (from north, to east), uniform
//! variation_sigma_mps = 0.02    # slow variation per horizontal axis (1 sigma)
//! correlation_time_s = 600.0    # of the slow variation (first-order Gauss-Markov)
//! shortest_period_s = 60.0      # band limit of the slow variation
//! vertical_sigma_mps = 0.0      # optional vertical variation (1 sigma)
//! components = 16               # spectral components per axis
//! ```
//!
//! | symbol | meaning |
//! |---|---|
//! | c^n(t) | current in NED [m/s] |
//! | c_0 | per-run mean current: magnitude uniform on `speed_mps`, direction uniform on `direction_deg` |
//! | x_N, x_E, x_D | slow variations ([`super::spectral::SpectralProcess`]) |
//!
//! `c^n(t) = c_0 [cos dir, sin dir, 0] + [x_N(t), x_E(t), x_D(t)]`. The vehicle's heading,
//! pitch and speed are through the water; its velocity over ground is its velocity through
//! the water plus c^n, so holding a heading across a current makes it crab. Defaults: coastal
//! currents of 0.1-0.5 m/s are common (the Levantine coastal jet off Israel, where the paper's
//! AUV dives, is of this order and varies with season and depth); the default magnitude range
//! 0-0.3 m/s spans still water to a moderate coastal current. The slow variation (2 cm/s,
//! correlation time 10 min, nothing faster than a minute) stands for tidal and wind-driven
//! changes over a mission; these three numbers are assumed, not measured.

use super::spectral::{check_components, SpectralProcess, NODES_PER_PERIOD};
use super::tabulated::Tabulated;
use crate::validate::invalid;
use crate::Result;
use nalgebra::{Matrix3, Vector3};
use nav::units::DEG;
use nav::validate::{in_range, non_negative, positive};
use rand::Rng;
use serde::{Deserialize, Serialize};

fn default_speed() -> [f64; 2] {
    [0.0, 0.3]
}
fn default_direction() -> [f64; 2] {
    [0.0, 360.0]
}
fn default_variation() -> f64 {
    0.02
}
fn default_correlation() -> f64 {
    600.0
}
fn default_shortest_period() -> f64 {
    60.0
}
fn default_components() -> usize {
    16
}

/// Largest current magnitude a scenario may ask for [m/s] (faster than any ocean current).
const MAX_CURRENT_MPS: f64 = 5.0;

/// The `[current]` table of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurrentSpec {
    /// Range of the per-run mean magnitude [m/s], drawn uniformly (min = max fixes it).
    #[serde(default = "default_speed")]
    pub speed_mps: [f64; 2],
    /// Range of the direction the current flows towards \[deg\], drawn uniformly.
    #[serde(default = "default_direction")]
    pub direction_deg: [f64; 2],
    /// Standard deviation of the slow variation per horizontal axis [m/s].
    #[serde(default = "default_variation")]
    pub variation_sigma_mps: f64,
    /// Correlation time of the slow variation \[s\].
    #[serde(default = "default_correlation")]
    pub correlation_time_s: f64,
    /// Shortest period present in the slow variation \[s\].
    #[serde(default = "default_shortest_period")]
    pub shortest_period_s: f64,
    /// Standard deviation of the vertical variation [m/s] (0: none).
    #[serde(default)]
    pub vertical_sigma_mps: f64,
    /// Spectral components per axis.
    #[serde(default = "default_components")]
    pub components: usize,
}

impl Default for CurrentSpec {
    fn default() -> Self {
        Self {
            speed_mps: default_speed(),
            direction_deg: default_direction(),
            variation_sigma_mps: default_variation(),
            correlation_time_s: default_correlation(),
            shortest_period_s: default_shortest_period(),
            vertical_sigma_mps: 0.0,
            components: default_components(),
        }
    }
}

fn range(field: &str, r: [f64; 2], lo: f64, hi: f64) -> Result<[f64; 2]> {
    in_range(field, r[0], lo, hi)?;
    in_range(field, r[1], lo, hi)?;
    if r[0] > r[1] {
        return Err(invalid(
            field,
            format!("{r:?}"),
            "[min, max] with min <= max",
        ));
    }
    Ok(r)
}

impl CurrentSpec {
    /// Checks every field; `field` is the table's name in error messages.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the field, the value and the allowed range.
    pub fn check(&self, field: &str) -> Result<Self> {
        let f = |n: &str| format!("{field}.{n}");
        range(&f("speed_mps"), self.speed_mps, 0.0, MAX_CURRENT_MPS)?;
        range(&f("direction_deg"), self.direction_deg, -720.0, 720.0)?;
        in_range(
            &f("variation_sigma_mps"),
            self.variation_sigma_mps,
            0.0,
            MAX_CURRENT_MPS,
        )?;
        positive(&f("correlation_time_s"), self.correlation_time_s)?;
        positive(&f("shortest_period_s"), self.shortest_period_s)?;
        non_negative(&f("vertical_sigma_mps"), self.vertical_sigma_mps)?;
        in_range(
            &f("vertical_sigma_mps"),
            self.vertical_sigma_mps,
            0.0,
            MAX_CURRENT_MPS,
        )?;
        check_components(&f("components"), self.components)?;
        Ok(self.clone())
    }

    /// The second moment E[c_0 c_0^T] of the mean current over runs, NED [m^2/s^2], in closed
    /// form: E[m^2] = (a^2 + a b + b^2) / 3 for a magnitude uniform on [a, b], times the
    /// moments of (cos, sin) of a direction uniform on [d_0, d_1], e.g.
    /// E[cos^2] = 1/2 + (sin 2 d_1 - sin 2 d_0) / (4 (d_1 - d_0)). A filter that carries the
    /// current as a state takes it as its prior (`baselines::ekf::current`).
    pub fn mean_second_moment_mps2(&self) -> Matrix3<f64> {
        let [a, b] = self.speed_mps;
        let m2 = (a * a + a * b + b * b) / 3.0;
        let (d0, d1) = (self.direction_deg[0] * DEG, self.direction_deg[1] * DEG);
        let w = d1 - d0;
        let (cc, ss, cs) = if w.abs() < 1e-12 {
            (d0.cos().powi(2), d0.sin().powi(2), d0.cos() * d0.sin())
        } else {
            let s2 = ((2.0 * d1).sin() - (2.0 * d0).sin()) / (4.0 * w);
            (
                0.5 + s2,
                0.5 - s2,
                (d1.sin().powi(2) - d0.sin().powi(2)) / (2.0 * w),
            )
        };
        Matrix3::new(cc, cs, 0.0, cs, ss, 0.0, 0.0, 0.0, 0.0) * m2
    }

    /// Draws one run's current. The draws, in this order: magnitude, direction, then the
    /// north, east and down variations (each `components` frequency-phase pairs; a zero sigma
    /// draws nothing).
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> WaterCurrent {
        let (s, d) = (self.speed_mps, self.direction_deg);
        let magnitude = s[0] + (s[1] - s[0]) * rng.random::<f64>();
        let direction = (d[0] + (d[1] - d[0]) * rng.random::<f64>()) * DEG;
        let (tau, period, k) = (
            self.correlation_time_s,
            self.shortest_period_s,
            self.components,
        );
        let sigma = self.variation_sigma_mps;
        let north = SpectralProcess::draw(rng, sigma, tau, period, k);
        let east = SpectralProcess::draw(rng, sigma, tau, period, k);
        let down = SpectralProcess::draw(rng, self.vertical_sigma_mps, tau, period, k);
        WaterCurrent::new(
            Vector3::new(
                magnitude * direction.cos(),
                magnitude * direction.sin(),
                0.0,
            ),
            [north, east, down],
            period / NODES_PER_PERIOD as f64,
        )
    }
}

/// One realisation of the current.
#[derive(Clone, Debug, PartialEq)]
pub struct WaterCurrent {
    /// Mean current c_0 in NED [m/s].
    pub mean_n: Vector3<f64>,
    /// Slow variation per NED axis.
    variation: [SpectralProcess; 3],
    /// The three variations interpolated on one grid, evaluated together (a zero one is a
    /// lane without terms).
    table: Tabulated<3>,
}

impl WaterCurrent {
    /// The current of mean `mean_n` and variations `variation`, tabulated with step `step_s`.
    fn new(mean_n: Vector3<f64>, variation: [SpectralProcess; 3], step_s: f64) -> Self {
        let table = Tabulated::new(step_s, variation.each_ref().map(|p| p.terms().clone()));
        Self {
            mean_n,
            variation,
            table,
        }
    }

    /// A constant current (no variation).
    pub fn constant(mean_n: Vector3<f64>) -> Self {
        Self::new(mean_n, [(); 3].map(|_| SpectralProcess::zero()), 1.0)
    }

    /// The slow variation per NED axis.
    pub fn variation(&self) -> &[SpectralProcess; 3] {
        &self.variation
    }

    /// The current and its first two time derivatives at `t` \[s\], NED [m/s, m/s^2, m/s^3]:
    /// c_0 plus each axis's variation as [`SpectralProcess::eval`] gives it (the three are
    /// interpolated on one grid; the lanes' arithmetic is that of one process alone).
    #[inline]
    pub fn eval(&self, t: f64) -> [Vector3<f64>; 3] {
        let [x, x1, x2] = self.table.eval(t);
        [
            self.mean_n + Vector3::from(x),
            Vector3::from(x1),
            Vector3::from(x2),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn module_doc_shows_the_defaults() {
        let doc = crate::doc_check::module_doc_toml(include_str!("current.rs"));
        let code = toml::Value::try_from(CurrentSpec::default()).unwrap();
        // the doc's numbers are the defaults' literals: equal to the last bit
        crate::doc_check::assert_doc_matches("current", &doc["current"], &code, 0.0);
    }

    #[test]
    fn the_mean_current_second_moment_matches_its_draws() {
        use rand::SeedableRng;
        for spec in [
            CurrentSpec::default(),
            CurrentSpec {
                speed_mps: [0.1, 0.4],
                direction_deg: [20.0, 110.0],
                ..CurrentSpec::default()
            },
            CurrentSpec {
                speed_mps: [0.2, 0.2],
                direction_deg: [45.0, 45.0],
                ..CurrentSpec::default()
            },
        ] {
            let mut rng = rand::rngs::StdRng::seed_from_u64(7);
            let n = 20_000;
            let mut sample = Matrix3::zeros();
            for _ in 0..n {
                let c = spec.draw(&mut rng).mean_n;
                sample += c * c.transpose() / n as f64;
            }
            let exact = spec.mean_second_moment_mps2();
            assert!(
                (sample - exact).abs().max() < 0.03 * exact.abs().max(),
                "{sample} against {exact}"
            );
        }
    }
}
