//! The physical reference of an unaided INS for one trajectory (the expected ATE growth from the
//! recording IMU's error magnitudes), as a curve: for the level robot a linear covariance
//! analysis of the planar INS along the true path ([`baselines::drift::planar_path_reference`],
//! which sees the heading modulate the body-fixed biases); for the AUV the straight-path closed
//! forms of REFERENCE.md section 3 ([`DriftReference`]).

use super::data::TrajectoryRecord;
use anyhow::Result;
use baselines::drift::{planar_path_reference, DriftModel, DriftReference, PlanarPathSample};
use baselines::metrics::ErrorPlane;
use nav::Euler;

/// Points of a reference curve.
const POINTS: usize = 200;

/// The reference's 1-sigma radial error (t \[s\], sigma \[m\]) over the trajectory, for the planar
/// INS (robot) or the 3D INS (AUV).
///
/// # Errors
/// Invalid drift inputs (a zero-length trajectory, IMU and truth epochs that differ).
pub fn reference_curve(rec: &TrajectoryRecord) -> Result<Vec<[f64; 2]>> {
    let t0 = rec.truth.first().map_or(0.0, |p| p.t);
    let curve = match rec.plane {
        ErrorPlane::Horizontal => {
            anyhow::ensure!(
                rec.imu.len() == rec.truth.len(),
                "{}: {} IMU samples against {} truth epochs",
                rec.name,
                rec.imu.len(),
                rec.truth.len()
            );
            // the measured specific force stands in for the true one in the linearisation
            // (its noise enters the heading coupling at second order only)
            let path: Vec<PlanarPathSample> = rec
                .truth
                .iter()
                .zip(&rec.imu)
                .map(|(p, s)| PlanarPathSample {
                    t: p.t,
                    yaw: Euler::from_rotation(&p.c_b_n).yaw,
                    f_b: [s.f_b.x(), s.f_b.y()],
                })
                .collect();
            planar_path_reference(&rec.drift, &path, POINTS)?
        }
        ErrorPlane::Spatial => {
            let t1 = rec.truth.last().map_or(0.0, |p| p.t);
            DriftReference::new(&rec.drift, DriftModel::Spatial, t1 - t0, POINTS)?.total_radial
        }
    };
    Ok(curve.iter().map(|&(t, s)| [t0 + t, s]).collect())
}
