//! Trajectory kinds as they appear in scenario files, and their construction into a smooth
//! [`Motion`].
//!
//! | kind | what | module |
//! |---|---|---|
//! | `static` | at rest, optionally tilted | [`shapes`] |
//! | `circle` | constant-radius circle (`cw` or `ccw`) at constant speed | [`shapes`] |
//! | `rectangle` | rectangle with smooth corner turns | [`shapes`] |
//! | `snake` | a heading weave (period, amplitude) over any base kind | [`shapes`] |
//! | `mission` | 3D AUV mission: legs with turns, depth changes at a pitch, speed changes | [`mission`] |
//! | `segments` | a user list of motion segments (straight, turn, speed, pitch, roll, depth, stop) | [`segments`] |
//!
//! Angles in files are in degrees (`_deg`), everything else SI with the unit in the name.
//! Heading is measured from north towards east; a positive turn (`cw`) turns right.

pub mod mission;
pub mod segments;
pub mod shapes;

use crate::motion::Motion;
use crate::Result;
use serde::{Deserialize, Serialize};

pub use mission::{LegSpec, MissionSpec};
pub use segments::{SegmentSpec, SegmentsSpec};
pub use shapes::{CircleSpec, Direction, RectangleSpec, SnakeSpec, StaticSpec};

/// One trajectory of a scenario (the `[trajectory]` table; `kind` selects the variant).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case")]
pub enum TrajectorySpec {
    /// At rest.
    Static(StaticSpec),
    /// Circle.
    Circle(CircleSpec),
    /// Rectangle with smooth corners.
    Rectangle(RectangleSpec),
    /// Heading weave over a base trajectory.
    Snake(SnakeSpec),
    /// AUV mission.
    Mission(MissionSpec),
    /// Generic segment list.
    Segments(SegmentsSpec),
}

impl TrajectorySpec {
    /// Builds the motion; errors name fields below `field` (e.g. `trajectory.radius_m`).
    ///
    /// # Errors
    /// [`crate::Error::InvalidParameter`] for a value outside its allowed range or a geometry
    /// that does not fit (a turn too short for its ramps, a leg too short for its dive).
    pub fn build(&self, field: &str) -> Result<Motion> {
        match self {
            Self::Static(s) => s.build(field),
            Self::Circle(s) => s.build(field),
            Self::Rectangle(s) => s.build(field),
            Self::Snake(s) => s.build(field),
            Self::Mission(s) => s.build(field),
            Self::Segments(s) => s.build(field),
        }
    }

    /// The kind name as written in files.
    pub fn kind(&self) -> &'static str {
        match self {
            Self::Static(_) => "static",
            Self::Circle(_) => "circle",
            Self::Rectangle(_) => "rectangle",
            Self::Snake(_) => "snake",
            Self::Mission(_) => "mission",
            Self::Segments(_) => "segments",
        }
    }
}
