//! The physical reference of an unaided INS for one trajectory (the expected ATE growth from the
//! recording IMU's error magnitudes), as a curve: a linear covariance analysis along the true
//! path, of the planar INS for the level robot ([`baselines::drift::planar_path_reference`])
//! and of the 3D INS for the AUV ([`baselines::drift::spatial_path_reference`]). Unlike the
//! straight-path closed forms of docs/physics.md section 3 they see the heading modulate the
//! body-fixed biases.

use crate::vocabulary::record::TrajectoryRecord;
use anyhow::Result;
use baselines::drift::{
    planar_path_reference, spatial_path_reference, PlanarPathSample, SpatialPathSample,
};
use baselines::ins::MechanizationKind;
use baselines::metrics::ErrorPlane;
use nav::{Euler, Geodetic};

/// Points of a reference curve.
const POINTS: usize = 200;

/// The reference's 1-sigma radial error (t \[s\], sigma \[m\]) over the trajectory, for the planar
/// INS (robot) or the 3D INS (AUV).
///
/// # Errors
/// Invalid drift inputs (a zero-length trajectory, IMU and truth epochs that differ).
pub fn reference_curve(rec: &TrajectoryRecord) -> Result<Vec<[f64; 2]>> {
    let t0 = rec.truth.first().map_or(0.0, |p| p.t);
    anyhow::ensure!(
        rec.imu.len() == rec.truth.len(),
        "{}: {} IMU samples against {} truth epochs",
        rec.name,
        rec.imu.len(),
        rec.truth.len()
    );
    // the measured specific force stands in for the true one in the linearisation (its noise
    // enters the attitude coupling at second order only)
    let curve = match rec.plane {
        ErrorPlane::Horizontal => {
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
            let path: Vec<SpatialPathSample> = rec
                .truth
                .iter()
                .zip(&rec.imu)
                .map(|(p, s)| SpatialPathSample {
                    pose: *p,
                    f_b: s.f_b.vector(),
                })
                .collect();
            let kind = if rec.full_earth {
                MechanizationKind::Full
            } else {
                MechanizationKind::Flat
            };
            // the origin only places poses without a geodetic position (flat runs), for the
            // flat mechanization's gravity
            spatial_path_reference(&rec.drift, &path, kind, Geodetic::haifa(), POINTS)?
        }
    };
    Ok(curve.iter().map(|&(t, s)| [t0 + t, s]).collect())
}
