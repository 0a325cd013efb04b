//! The closed-form physical reference of an unaided INS for one trajectory (the expected ATE
//! growth from the recording IMU's error magnitudes; REFERENCE.md section 3), as a curve.

use super::data::TrajectoryRecord;
use anyhow::Result;
use baselines::drift::{DriftModel, DriftReference};
use baselines::metrics::ErrorPlane;

/// Points of a reference curve.
const POINTS: usize = 200;

/// The reference's 1-sigma radial error (t \[s\], sigma \[m\]) over the trajectory, for the planar
/// INS (robot) or the 3D INS (AUV).
///
/// # Errors
/// Invalid drift inputs (a zero-length trajectory).
pub fn reference_curve(rec: &TrajectoryRecord) -> Result<Vec<[f64; 2]>> {
    let (r, t0) = reference(rec)?;
    Ok(r.total_radial.iter().map(|&(t, s)| [t0 + t, s]).collect())
}

/// The reference itself and the trajectory's start time.
///
/// # Errors
/// As [`reference_curve`].
pub fn reference(rec: &TrajectoryRecord) -> Result<(DriftReference, f64)> {
    let t0 = rec.truth.first().map_or(0.0, |p| p.t);
    let t1 = rec.truth.last().map_or(0.0, |p| p.t);
    let model = match rec.plane {
        ErrorPlane::Horizontal => DriftModel::Planar,
        ErrorPlane::Spatial => DriftModel::Spatial,
    };
    Ok((DriftReference::new(&rec.drift, model, t1 - t0, POINTS)?, t0))
}
