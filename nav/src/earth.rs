//! WGS-84 Earth model: radii of curvature, normal gravity with height, Earth rate, transport
//! rate, and geodetic <-> ECEF <-> local NED conversions.
//!
//! Sources: NIMA TR8350.2 (WGS-84 constants, Somigliana normal gravity); P. D. Groves,
//! *Principles of GNSS, Inertial, and Multisensor Integrated Navigation Systems*, 2nd ed.,
//! eqs. (2.105)-(2.106) (radii), (2.134) and (2.139) (gravity with height), (5.41)-(5.44)
//! (Earth and transport rates). The paper prints the Earth rate as 7.2921158 rad/s; the correct
//! value is 7.292115e-5 rad/s (WGS-84).

mod point;

pub use point::{shifted_sin_cos, small_sin_cos, EarthPoint, Latitude};

use crate::frames::{Ecef, Nav, Rotation, Vec3};
use nalgebra::{Matrix3, Vector3};

/// WGS-84 semi-major axis \[m\].
pub const SEMI_MAJOR_AXIS: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const FLATTENING: f64 = 1.0 / 298.257_223_563;
/// WGS-84 first eccentricity squared.
pub const ECCENTRICITY_SQ: f64 = FLATTENING * (2.0 - FLATTENING);
/// WGS-84 semi-minor axis \[m\].
pub const SEMI_MINOR_AXIS: f64 = SEMI_MAJOR_AXIS * (1.0 - FLATTENING);
/// WGS-84 Earth rotation rate [rad/s].
pub const EARTH_RATE: f64 = 7.292_115e-5;
/// WGS-84 Earth gravitational constant GM [m^3/s^2].
pub const GM: f64 = 3.986_004_418e14;
/// Normal gravity at the equator [m/s^2].
pub const GRAVITY_EQUATOR: f64 = 9.780_325_335_9;
/// Somigliana constant k.
pub const SOMIGLIANA_K: f64 = 0.001_931_852_652_41;

/// Geodetic position: latitude, longitude \[rad\] and height above the ellipsoid \[m\].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude \[rad\].
    pub lat: f64,
    /// Longitude \[rad\].
    pub lon: f64,
    /// Height above the WGS-84 ellipsoid \[m\].
    pub height: f64,
}

impl Geodetic {
    /// A geodetic position from latitude and longitude \[rad\] and height \[m\].
    pub fn new(lat: f64, lon: f64, height: f64) -> Self {
        Self { lat, lon, height }
    }
    /// Haifa, the location of the paper's experiments (32.8 N, 35.0 E, sea level).
    pub fn haifa() -> Self {
        Self::new(32.8 * crate::units::DEG, 35.0 * crate::units::DEG, 0.0)
    }
}

/// Meridian radius of curvature R_M (north-south) \[m\].
pub fn meridian_radius(lat: f64) -> f64 {
    Latitude::new(lat).meridian_radius()
}

/// Transverse (prime vertical) radius of curvature R_N (east-west) \[m\].
pub fn transverse_radius(lat: f64) -> f64 {
    Latitude::new(lat).transverse_radius()
}

/// Normal gravity magnitude at latitude `lat` and height `height` (Somigliana with the
/// second-order height correction) [m/s^2].
pub fn normal_gravity(lat: f64, height: f64) -> f64 {
    EarthPoint::new(Latitude::new(lat), height).normal_gravity()
}

/// Normal gravity vector in NED, `[0, 0, g]` [m/s^2].
pub fn gravity_n(pos: &Geodetic) -> Vec3<Nav> {
    EarthPoint::at(pos).gravity_n()
}

/// Earth rotation rate resolved in NED, omega_ie^n [rad/s].
pub fn earth_rate_n(lat: f64) -> Vec3<Nav> {
    EarthPoint::new(Latitude::new(lat), 0.0).earth_rate_n()
}

/// Transport rate omega_en^n of the NED frame moving over the ellipsoid [rad/s].
pub fn transport_rate_n(pos: &Geodetic, v_n: &Vec3<Nav>) -> Vec3<Nav> {
    EarthPoint::at(pos).transport_rate_n(v_n)
}

/// Rate of change of geodetic position, the paper's D(phi, h) v^n: `[dlat, dlon, dheight]`.
pub fn geodetic_rate(pos: &Geodetic, v_n: &Vec3<Nav>) -> Vector3<f64> {
    EarthPoint::at(pos).geodetic_rate(v_n)
}

/// Geodetic to ECEF position \[m\].
pub fn geodetic_to_ecef(pos: &Geodetic) -> Vec3<Ecef> {
    let rn = transverse_radius(pos.lat);
    let (sl, cl) = pos.lat.sin_cos();
    let (so, co) = pos.lon.sin_cos();
    Vec3::new(
        (rn + pos.height) * cl * co,
        (rn + pos.height) * cl * so,
        (rn * (1.0 - ECCENTRICITY_SQ) + pos.height) * sl,
    )
}

/// ECEF to geodetic position (iterative, converged to below 1e-12 rad / 1e-6 m).
pub fn ecef_to_geodetic(r: &Vec3<Ecef>) -> Geodetic {
    let (x, y, z) = (r.x(), r.y(), r.z());
    let p = (x * x + y * y).sqrt();
    let lon = y.atan2(x);
    let mut lat = z.atan2(p * (1.0 - ECCENTRICITY_SQ));
    let mut height = 0.0;
    for _ in 0..20 {
        let rn = transverse_radius(lat);
        let cl = lat.cos();
        height = if cl.abs() > 1e-10 {
            p / cl - rn
        } else {
            z.abs() - rn * (1.0 - ECCENTRICITY_SQ)
        };
        let next = z.atan2(p * (1.0 - ECCENTRICITY_SQ * rn / (rn + height)));
        let done = (next - lat).abs() < 1e-14;
        lat = next;
        if done {
            break;
        }
    }
    Geodetic::new(lat, lon, height)
}

/// The DCM C_e^n from ECEF to the NED frame at `pos`.
pub fn c_e_n(pos: &Geodetic) -> Rotation<Ecef, Nav> {
    let (sl, cl) = pos.lat.sin_cos();
    let (so, co) = pos.lon.sin_cos();
    let m = Matrix3::new(
        -sl * co,
        -sl * so,
        cl,
        -so,
        co,
        0.0,
        -cl * co,
        -cl * so,
        -sl,
    );
    Rotation::from_matrix(&m)
}

/// A local tangent-plane NED frame with a fixed geodetic origin; converts geodetic positions to
/// north/east/down metres from the origin and back (exactly, through ECEF).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocalFrame {
    origin: Geodetic,
    origin_ecef: Vec3<Ecef>,
    c_e_n: Rotation<Ecef, Nav>,
}

impl LocalFrame {
    /// A local frame at `origin`.
    pub fn new(origin: Geodetic) -> Self {
        Self {
            origin,
            origin_ecef: geodetic_to_ecef(&origin),
            c_e_n: c_e_n(&origin),
        }
    }
    /// The origin.
    pub fn origin(&self) -> Geodetic {
        self.origin
    }
    /// North/east/down offset \[m\] of `pos` from the origin.
    pub fn to_ned(&self, pos: &Geodetic) -> Vec3<Nav> {
        self.c_e_n * (geodetic_to_ecef(pos) - self.origin_ecef)
    }
    /// Geodetic position of a north/east/down offset \[m\] from the origin.
    pub fn to_geodetic(&self, ned: &Vec3<Nav>) -> Geodetic {
        ecef_to_geodetic(&(self.origin_ecef + self.c_e_n.inverse() * *ned))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::DEG;
    use proptest::prelude::*;

    #[test]
    fn gravity_matches_published_values() {
        // Somigliana normal gravity: 9.7803253 at the equator, 9.8321849 at the pole (TR8350.2).
        assert!((normal_gravity(0.0, 0.0) - 9.780_325_3).abs() < 1e-6);
        assert!((normal_gravity(90.0 * DEG, 0.0) - 9.832_184_9).abs() < 1e-6);
        // free-air gradient about -3.086e-6 s^-2
        let grad = (normal_gravity(45.0 * DEG, 1000.0) - normal_gravity(45.0 * DEG, 0.0)) / 1000.0;
        assert!((grad + 3.086e-6).abs() < 0.01e-6);
    }

    #[test]
    fn radii_match_published_values() {
        assert!((meridian_radius(0.0) - 6_335_439.327).abs() < 1e-3);
        assert!((transverse_radius(0.0) - SEMI_MAJOR_AXIS).abs() < 1e-9);
        assert!((transverse_radius(90.0 * DEG) - meridian_radius(90.0 * DEG)).abs() < 1e-6);
    }

    #[test]
    fn earth_rate_has_published_magnitude() {
        assert!((earth_rate_n(0.6).norm() - 7.292_115e-5).abs() < 1e-15);
    }

    proptest! {
        #[test]
        fn geodetic_ecef_round_trip(lat in -1.5..1.5f64, lon in -3.1..3.1f64, h in -5000.0..20000.0f64) {
            let g = Geodetic::new(lat, lon, h);
            let back = ecef_to_geodetic(&geodetic_to_ecef(&g));
            prop_assert!((back.lat - lat).abs() < 1e-11);
            prop_assert!((back.lon - lon).abs() < 1e-11);
            prop_assert!((back.height - h).abs() < 1e-5);
        }

        #[test]
        fn local_ned_round_trip(n in -5000.0..5000.0f64, e in -5000.0..5000.0f64, d in -100.0..100.0f64) {
            let frame = LocalFrame::new(Geodetic::haifa());
            let ned = Vec3::<Nav>::new(n, e, d);
            let back = frame.to_ned(&frame.to_geodetic(&ned));
            prop_assert!((back - ned).norm() < 1e-5);
        }
    }

    #[test]
    fn small_north_offset_matches_meridian_radius() {
        let origin = Geodetic::haifa();
        let frame = LocalFrame::new(origin);
        let dlat = 1e-6;
        let ned = frame.to_ned(&Geodetic::new(origin.lat + dlat, origin.lon, 0.0));
        assert!((ned.x() - dlat * meridian_radius(origin.lat)).abs() < 1e-5);
        assert!(ned.y().abs() < 1e-6);
    }
}
