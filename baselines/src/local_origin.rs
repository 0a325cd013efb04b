//! The local origin a full-Earth navigator reports relative to: the NED frame in which the
//! initial pose's north/east/down offset and geodetic position agree.
//!
//! Poses carry north/east/down metres from the dataset's local origin and, optionally, their
//! geodetic position. A navigator that integrates on the ellipsoid needs the origin to map its
//! geodetic solution back to the same metres: when the initial pose has a geodetic position, the
//! origin is solved from it (r_origin = r_pose - C_n^e(origin) p_n, a fixed point reached in a
//! few iterations); otherwise the configured origin is used.

use nav::earth::{c_e_n, ecef_to_geodetic, geodetic_to_ecef};
use nav::{Geodetic, LocalFrame, PoseSample};

/// Iterations of the origin fixed point; each one shrinks the error by about |p_n| / R (1e-4 for
/// a 600 m offset), so three reach round-off for offsets of tens of kilometres.
const ORIGIN_ITERATIONS: usize = 4;

/// The local frame in which `initial.p_n` is the NED offset of `initial.geodetic`; when the pose
/// has no geodetic position, the frame at `fallback_origin`.
pub fn local_frame_for(initial: &PoseSample, fallback_origin: Geodetic) -> LocalFrame {
    let Some(pos) = initial.geodetic else {
        return LocalFrame::new(fallback_origin);
    };
    let r_pose = geodetic_to_ecef(&pos);
    let mut origin = pos;
    for _ in 0..ORIGIN_ITERATIONS {
        let c_n_e = c_e_n(&origin).inverse();
        origin = ecef_to_geodetic(&(r_pose - c_n_e * initial.p_n));
    }
    LocalFrame::new(origin)
}

/// The geodetic position of a pose: its own when present, else from its NED offset in `frame`.
pub fn geodetic_of(pose: &PoseSample, frame: &LocalFrame) -> Geodetic {
    pose.geodetic
        .unwrap_or_else(|| frame.to_geodetic(&pose.p_n))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::{Rotation, Vec3};

    #[test]
    fn origin_is_recovered_from_an_offset_pose() {
        let origin = Geodetic::haifa();
        let truth = LocalFrame::new(origin);
        let p_n = Vec3::new(1500.0, -800.0, 30.0);
        let pose = PoseSample {
            t: 0.0,
            p_n,
            v_n: Vec3::zeros(),
            c_b_n: Rotation::identity(),
            geodetic: Some(truth.to_geodetic(&p_n)),
        };
        let frame = local_frame_for(&pose, Geodetic::default());
        // position tolerance: 1e-6 m, the round-off of the ECEF round trip at Earth radius
        assert!((frame.to_ned(&pose.geodetic.unwrap()) - p_n).norm() < 1e-6);
        let other = Vec3::new(-300.0, 200.0, 5.0);
        assert!((frame.to_ned(&truth.to_geodetic(&other)) - other).norm() < 1e-6);
    }
}
