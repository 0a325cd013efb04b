//! Speed variety: a per-run factor on every commanded speed and a small smooth fluctuation.
//!
//! ```toml
//! [speed_variation]
//! run_sigma = 0.03                # 1-sigma of the per-run factor k - 1 (relative)
//! fluctuation_sigma = 0.01        # 1-sigma of the fluctuation e(t) (relative)
//! fluctuation_correlation_s = 30.0
//! fluctuation_shortest_period_s = 5.0
//! components = 16
//! ```
//!
//! | symbol | meaning |
//! |---|---|
//! | s(t) | commanded speed through the water (the trajectory's speed channel) |
//! | k | per-run factor, 1 + run_sigma z, z standard normal truncated to abs(z) <= 3 |
//! | e(t) | fluctuation ([`super::spectral::SpectralProcess`], relative) |
//!
//! The speed flown is `s(t) k (1 + e(t))`: zero where the commanded speed is zero, so rests
//! stay rests. Turn rates are the trajectory's, so a turn's radius scales with the speed
//! (by k, a few per cent). Defaults: a propelled vehicle's speed through water follows its
//! propeller command, which a mission planner sets per leg; from run to run the same command
//! gives a speed a few per cent apart (trim, payload, hull fouling: 3 % assumed), and within a
//! run it fluctuates by about 1 % over tens of seconds (assumed); a wheeled robot's speed
//! controller holds its set point to about the same.

use super::spectral::{check_components, SpectralProcess};
use crate::Result;
use nav::validate::{in_range, positive};
use rand::Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

fn default_run_sigma() -> f64 {
    0.03
}
fn default_fluctuation_sigma() -> f64 {
    0.01
}
fn default_fluctuation_correlation() -> f64 {
    30.0
}
fn default_fluctuation_shortest_period() -> f64 {
    5.0
}
fn default_components() -> usize {
    16
}

/// Truncation of the per-run factor's normal draw, in sigmas.
const TRUNCATION_SIGMAS: f64 = 3.0;
/// Largest relative sigma of the per-run factor and of the fluctuation (3 sigma must leave
/// the speed positive).
const MAX_RELATIVE_SIGMA: f64 = 0.3;

/// The `[speed_variation]` table of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpeedVariationSpec {
    /// Relative 1-sigma of the per-run factor on every commanded speed.
    #[serde(default = "default_run_sigma")]
    pub run_sigma: f64,
    /// Relative 1-sigma of the smooth fluctuation.
    #[serde(default = "default_fluctuation_sigma")]
    pub fluctuation_sigma: f64,
    /// Correlation time of the fluctuation \[s\].
    #[serde(default = "default_fluctuation_correlation")]
    pub fluctuation_correlation_s: f64,
    /// Shortest period present in the fluctuation \[s\].
    #[serde(default = "default_fluctuation_shortest_period")]
    pub fluctuation_shortest_period_s: f64,
    /// Spectral components of the fluctuation.
    #[serde(default = "default_components")]
    pub components: usize,
}

impl Default for SpeedVariationSpec {
    fn default() -> Self {
        Self {
            run_sigma: default_run_sigma(),
            fluctuation_sigma: default_fluctuation_sigma(),
            fluctuation_correlation_s: default_fluctuation_correlation(),
            fluctuation_shortest_period_s: default_fluctuation_shortest_period(),
            components: default_components(),
        }
    }
}

impl SpeedVariationSpec {
    /// Checks every field; `field` is the table's name in error messages.
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] naming the field, the value and the allowed range.
    pub fn check(&self, field: &str) -> Result<Self> {
        let f = |n: &str| format!("{field}.{n}");
        in_range(&f("run_sigma"), self.run_sigma, 0.0, MAX_RELATIVE_SIGMA)?;
        in_range(
            &f("fluctuation_sigma"),
            self.fluctuation_sigma,
            0.0,
            MAX_RELATIVE_SIGMA,
        )?;
        positive(
            &f("fluctuation_correlation_s"),
            self.fluctuation_correlation_s,
        )?;
        positive(
            &f("fluctuation_shortest_period_s"),
            self.fluctuation_shortest_period_s,
        )?;
        check_components(&f("components"), self.components)?;
        Ok(self.clone())
    }

    /// Draws one run's variation: the factor's normal draw (redrawn while beyond the
    /// truncation), then the fluctuation's frequency-phase pairs.
    pub fn draw<R: Rng + ?Sized>(&self, rng: &mut R) -> SpeedVariation {
        let z = loop {
            let z: f64 = StandardNormal.sample(rng);
            if z.abs() <= TRUNCATION_SIGMAS {
                break z;
            }
        };
        SpeedVariation {
            factor: 1.0 + self.run_sigma * z,
            fluctuation: SpectralProcess::draw(
                rng,
                self.fluctuation_sigma,
                self.fluctuation_correlation_s,
                self.fluctuation_shortest_period_s,
                self.components,
            ),
        }
    }
}

/// One realisation of the speed variation.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedVariation {
    /// The per-run factor k.
    pub factor: f64,
    /// The relative fluctuation e(t).
    pub fluctuation: SpectralProcess,
}

impl SpeedVariation {
    /// The multiplier k (1 + e(t)) and its first two time derivatives at `t`.
    #[inline]
    pub fn eval(&self, t: f64) -> [f64; 3] {
        let [e, e1, e2] = self.fluctuation.eval(t);
        [self.factor * (1.0 + e), self.factor * e1, self.factor * e2]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn module_doc_shows_the_defaults() {
        let doc = crate::doc_check::module_doc_toml(include_str!("speed.rs"));
        let code = toml::Value::try_from(SpeedVariationSpec::default()).unwrap();
        // the doc's numbers are the defaults' literals: equal to the last bit
        crate::doc_check::assert_doc_matches(
            "speed_variation",
            &doc["speed_variation"],
            &code,
            0.0,
        );
    }
}
