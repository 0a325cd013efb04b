//! The environment a trajectory is flown in: water current and speed variety, drawn per
//! Monte Carlo run.
//!
//! A scenario's trajectory is the commanded motion through the water (heading, pitch, roll,
//! speed). Its optional `[current]` and `[speed_variation]` tables describe distributions;
//! [`EnvironmentSpec::draw`] takes one realisation from the keyed streams
//! `(seed, run, 0, Term::Current)` and `(seed, run, 0, Term::SpeedVariation)`, and
//! [`crate::motion::Motion::with_environment`] applies it: the speed channel is multiplied by
//! the speed variation, and the current is added to the velocity over ground. Each table has
//! its own stream, so switching the current off leaves the speed draws, the IMU errors and the
//! GT noise unchanged (they have streams of their own too).

mod chunks;
pub mod current;
mod hermite;
pub mod spectral;
pub mod speed;
mod tabulated;

pub use current::{CurrentSpec, WaterCurrent};
pub use spectral::SpectralProcess;
pub use speed::{SpeedVariation, SpeedVariationSpec};

use crate::rng::{StreamKey, Term};
use crate::Result;

/// The distributions of a scenario's environment (both parts optional).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct EnvironmentSpec {
    /// Water current.
    pub current: Option<CurrentSpec>,
    /// Speed variety.
    pub speed_variation: Option<SpeedVariationSpec>,
}

/// One run's environment.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Environment {
    /// Water current.
    pub current: Option<WaterCurrent>,
    /// Speed variation.
    pub speed: Option<SpeedVariation>,
}

impl EnvironmentSpec {
    /// Checks both parts (fields named `current.*` and `speed_variation.*`).
    ///
    /// # Errors
    /// As [`CurrentSpec::check`] and [`SpeedVariationSpec::check`].
    pub fn check(&self) -> Result<Self> {
        Ok(Self {
            current: self
                .current
                .as_ref()
                .map(|c| c.check("current"))
                .transpose()?,
            speed_variation: self
                .speed_variation
                .as_ref()
                .map(|s| s.check("speed_variation"))
                .transpose()?,
        })
    }

    /// Whether neither part is present.
    pub fn is_empty(&self) -> bool {
        self.current.is_none() && self.speed_variation.is_none()
    }

    /// The environment of Monte Carlo run `run` of a scenario with master seed `seed`.
    pub fn draw(&self, seed: u64, run: u64) -> Environment {
        let key = StreamKey::new(seed, run, 0, Term::Current);
        Environment {
            current: self.current.as_ref().map(|c| c.draw(&mut key.rng())),
            speed: self
                .speed_variation
                .as_ref()
                .map(|s| s.draw(&mut key.with_term(Term::SpeedVariation).rng())),
        }
    }
}

impl Environment {
    /// Whether this environment changes nothing.
    pub fn is_still(&self) -> bool {
        self.current.is_none() && self.speed.is_none()
    }
}
