//! The two Earth models of the simulator and the slowly varying Earth terms the truth-to-IMU
//! model needs at a position.
//!
//! | model | navigation frame | gravity | Earth rate |
//! |---|---|---|---|
//! | [`EarthModel::Flat`] | fixed NED at the origin | constant `[0, 0, g0]`, g0 = normal gravity at the origin | none |
//! | [`EarthModel::Full`] | local NED moving with the vehicle on the WGS-84 ellipsoid | Somigliana normal gravity with height (`nav::earth::normal_gravity`) | omega_ie^n and transport rate omega_en^n |
//!
//! Both are exactly the models of the matching `nav` mechanizations (`FlatMechanization`,
//! `FullMechanization`), so an error-free IMU integrated by them returns the truth.

use nalgebra::{Matrix3, Vector3};
use nav::earth::{
    normal_gravity, EARTH_RATE, ECCENTRICITY_SQ, FLATTENING, GM, GRAVITY_EQUATOR, SEMI_MAJOR_AXIS,
    SEMI_MINOR_AXIS, SOMIGLIANA_K,
};
use nav::earth::{EarthPoint, Latitude};
use nav::Geodetic;

/// The Earth model of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EarthModel {
    /// Fixed NED frame, constant gravity magnitude `gravity` [m/s^2] along down, no Earth rate.
    Flat {
        /// Gravity magnitude [m/s^2].
        gravity: f64,
    },
    /// WGS-84 ellipsoid, normal gravity with height, Earth rate and transport rate.
    Full,
}

impl EarthModel {
    /// The flat model with the normal gravity at `origin`.
    pub fn flat_at(origin: &Geodetic) -> Self {
        Self::Flat {
            gravity: normal_gravity(origin.lat, origin.height),
        }
    }
    /// Whether this is the full model.
    pub fn is_full(&self) -> bool {
        matches!(self, Self::Full)
    }
}

/// dR_M/dlat and dR_N/dlat [m/rad] at a latitude: R_N q and 3 R_M q with
/// q = e^2 sin cos / (1 - e^2 sin^2) = e^2 sin cos (R_N / a)^2 (no division).
#[inline]
pub(crate) fn radius_derivatives(l: &Latitude) -> (f64, f64) {
    let inv_root = l.transverse_radius() * (1.0 / SEMI_MAJOR_AXIS);
    let q = ECCENTRICITY_SQ * l.sin() * l.cos() * inv_root * inv_root;
    (3.0 * l.meridian_radius() * q, l.transverse_radius() * q)
}

/// Earth terms at one position of the full model (all vary slowly along a trajectory, so
/// linear interpolation between two epochs 10 ms apart is exact to far below 1e-15).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct EarthTerms {
    pub sin_lat: f64,
    pub cos_lat: f64,
    pub tan_lat: f64,
    /// Meridian radius R_M \[m\].
    pub rm: f64,
    /// Transverse radius R_N \[m\].
    pub rn: f64,
    /// dR_M / dlat [m/rad].
    pub drm: f64,
    /// dR_N / dlat [m/rad].
    pub drn: f64,
    /// 1 / (R_M + h) [1/m].
    pub k_m: f64,
    /// 1 / (R_N + h) [1/m].
    pub k_n: f64,
    /// Height \[m\].
    pub height: f64,
    /// Normal gravity magnitude [m/s^2].
    pub gamma: f64,
    /// Earth rate in NED [rad/s].
    pub omega_ie_n: Vector3<f64>,
}

impl EarthTerms {
    /// The terms at latitude `lat` \[rad\] and height `h` \[m\].
    pub fn at(lat: f64, h: f64) -> Self {
        Self::of(&EarthPoint::at(&Geodetic::new(lat, 0.0, h)))
    }

    /// The terms at a point, with no division, square root or trigonometric call: the radii,
    /// reciprocals, normal gravity and Earth rate are the point's own (bit for bit those of
    /// `nav`'s full mechanization), and 1 / sqrt(1 - e^2 sin^2 lat) = R_N / a.
    #[inline]
    pub fn of(p: &EarthPoint) -> Self {
        let l = p.latitude();
        let (s, c) = (l.sin(), l.cos());
        let (rm, rn) = (l.meridian_radius(), l.transverse_radius());
        let (drm, drn) = radius_derivatives(l);
        Self {
            sin_lat: s,
            cos_lat: c,
            tan_lat: s * p.inv_cos(),
            rm,
            rn,
            drm,
            drn,
            k_m: p.inv_meridian(),
            k_n: p.inv_transverse(),
            height: p.height(),
            gamma: p.normal_gravity(),
            omega_ie_n: p.earth_rate_n().vector(),
        }
    }

    /// Linear interpolation `(1 - x) a + x b`.
    pub fn lerp(a: &Self, b: &Self, x: f64) -> Self {
        let l = |p: f64, q: f64| p + (q - p) * x;
        Self {
            sin_lat: l(a.sin_lat, b.sin_lat),
            cos_lat: l(a.cos_lat, b.cos_lat),
            tan_lat: l(a.tan_lat, b.tan_lat),
            rm: l(a.rm, b.rm),
            rn: l(a.rn, b.rn),
            drm: l(a.drm, b.drm),
            drn: l(a.drn, b.drn),
            k_m: l(a.k_m, b.k_m),
            k_n: l(a.k_n, b.k_n),
            height: l(a.height, b.height),
            gamma: l(a.gamma, b.gamma),
            omega_ie_n: a.omega_ie_n + (b.omega_ie_n - a.omega_ie_n) * x,
        }
    }

    /// The transport rate omega_en^n for NED velocity `v` [rad/s].
    pub fn transport_rate(&self, v: &Vector3<f64>) -> Vector3<f64> {
        Vector3::new(
            v.y * self.k_n,
            -v.x * self.k_m,
            -v.y * self.tan_lat * self.k_n,
        )
    }

    /// Time derivative of omega_ie^n + omega_en^n for velocity `v` and acceleration `a` (NED).
    pub fn omega_in_dot(&self, v: &Vector3<f64>, a: &Vector3<f64>) -> Vector3<f64> {
        let lat_dot = v.x * self.k_m;
        let w = nav::earth::EARTH_RATE;
        let ie_dot = Vector3::new(-w * self.sin_lat, 0.0, -w * self.cos_lat) * lat_dot;
        let h_dot = -v.z;
        let k_n_dot = -self.k_n * self.k_n * (self.drn * lat_dot + h_dot);
        let k_m_dot = -self.k_m * self.k_m * (self.drm * lat_dot + h_dot);
        let tan_dot = lat_dot / (self.cos_lat * self.cos_lat);
        let en_dot = Vector3::new(
            a.y * self.k_n + v.y * k_n_dot,
            -(a.x * self.k_m + v.x * k_m_dot),
            -(a.y * self.tan_lat * self.k_n
                + v.y * tan_dot * self.k_n
                + v.y * self.tan_lat * k_n_dot),
        );
        ie_dot + en_dot
    }

    /// The matrix M^n with `g^n(p + dr) - g^n(p) + omega_ie x (omega_ie x dr) = M^n dr` to first
    /// order in |dr| / R (the normal-gravity gradient plus the centrifugal gradient), used for
    /// the specific force of an IMU away from the reference point.
    pub fn gravity_gradient(&self) -> Matrix3<f64> {
        let (s, c) = (self.sin_lat, self.cos_lat);
        let d = Gravity::at(
            s * s,
            2.0 * s * c,
            self.rn * (1.0 / SEMI_MAJOR_AXIS),
            self.height,
        );
        let g = Matrix3::new(
            -self.gamma * self.k_m,
            0.0,
            0.0,
            0.0,
            -self.gamma * self.k_n,
            0.0,
            d.gamma_lat * self.k_m,
            0.0,
            -d.gamma_h,
        );
        let w = self.omega_ie_n.cross_matrix();
        g + w * w
    }
}

/// The partial derivatives of normal gravity (Somigliana with the second-order height
/// correction, as `nav::earth::normal_gravity`), differentiated analytically.
struct Gravity {
    gamma_h: f64,
    gamma_lat: f64,
}

impl Gravity {
    /// From sin^2 lat, sin 2 lat, 1 / sqrt(1 - e^2 sin^2 lat) and the height.
    #[inline]
    fn at(s2: f64, sin2lat: f64, inv_root: f64, h: f64) -> Self {
        let g0 = GRAVITY_EQUATOR * (1.0 + SOMIGLIANA_K * s2) * inv_root;
        let dg0_ds2 = GRAVITY_EQUATOR
            * inv_root
            * (SOMIGLIANA_K
                + (1.0 + SOMIGLIANA_K * s2) * 0.5 * ECCENTRICITY_SQ * inv_root * inv_root);
        let m = EARTH_RATE * EARTH_RATE * SEMI_MAJOR_AXIS * SEMI_MAJOR_AXIS * SEMI_MINOR_AXIS / GM;
        let c1 = 2.0 / SEMI_MAJOR_AXIS * (1.0 + FLATTENING + m - 2.0 * FLATTENING * s2);
        let dc1_ds2 = 2.0 / SEMI_MAJOR_AXIS * (-2.0 * FLATTENING);
        let c2 = 3.0 / (SEMI_MAJOR_AXIS * SEMI_MAJOR_AXIS);
        let height_factor = 1.0 - c1 * h + c2 * h * h;
        Self {
            gamma_h: g0 * (-c1 + 2.0 * c2 * h),
            gamma_lat: sin2lat * (dg0_ds2 * height_factor - g0 * dc1_ds2 * h),
        }
    }
}

/// Partial derivatives (d/dh, d/dlat) of `nav::earth::normal_gravity`.
#[cfg(test)]
fn gravity_derivatives(lat: f64, h: f64) -> (f64, f64) {
    let s = lat.sin();
    let g = Gravity::at(
        s * s,
        (2.0 * lat).sin(),
        1.0 / (1.0 - ECCENTRICITY_SQ * s * s).sqrt(),
        h,
    );
    (g.gamma_h, g.gamma_lat)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nav::earth::{meridian_radius, transverse_radius};

    #[test]
    fn gravity_derivatives_match_finite_differences_of_nav_model() {
        for &(lat, h) in &[(0.57, 0.0), (0.57, -40.0), (1.2, 800.0), (-0.3, 10.0)] {
            let (gh, glat) = gravity_derivatives(lat, h);
            // gamma is quadratic in h: a central difference is exact up to round-off
            let fd_h = (normal_gravity(lat, h + 1.0) - normal_gravity(lat, h - 1.0)) / 2.0;
            let d = 1e-5;
            let fd_lat = (normal_gravity(lat + d, h) - normal_gravity(lat - d, h)) / (2.0 * d);
            assert!((gh - fd_h).abs() < 1e-13, "gamma_h {gh} vs {fd_h}");
            assert!((glat - fd_lat).abs() < 1e-9, "gamma_lat {glat} vs {fd_lat}");
        }
    }

    /// Round-off of radii near 6.4e6 m: a few ulp, about 1e-9 m; of gravity: 1e-15 m/s^2.
    const RADIUS_TOL_M: f64 = 1e-8;
    const GRAVITY_TOL: f64 = 1e-14;

    #[test]
    fn terms_match_nav_earth_model_to_round_off() {
        for &(lat, h) in &[
            (0.0, 0.0),
            (0.3, -40.0),
            (0.5725, 0.0),
            (1.2, 900.0),
            (-0.9, 5.0),
        ] {
            let e = EarthTerms::at(lat, h);
            assert!(
                (e.rm - meridian_radius(lat)).abs() < RADIUS_TOL_M,
                "R_M at {lat}"
            );
            assert!(
                (e.rn - transverse_radius(lat)).abs() < RADIUS_TOL_M,
                "R_N at {lat}"
            );
            assert!(
                (e.gamma - normal_gravity(lat, h)).abs() < GRAVITY_TOL,
                "gamma at {lat}"
            );
            assert!((e.omega_ie_n - nav::earth::earth_rate_n(lat).vector()).norm() < 1e-20);
        }
    }

    #[test]
    fn radius_derivatives_match_finite_differences() {
        let lat = 0.57;
        let e = EarthTerms::at(lat, 0.0);
        let d = 1e-5;
        let fd_rm = (meridian_radius(lat + d) - meridian_radius(lat - d)) / (2.0 * d);
        let fd_rn = (transverse_radius(lat + d) - transverse_radius(lat - d)) / (2.0 * d);
        // |dR/dlat| ~ 6e4 m/rad; round-off of the difference ~6e6 * 1e-16 / 1e-5 = 6e-5
        assert!((e.drm - fd_rm).abs() < 1e-2);
        assert!((e.drn - fd_rn).abs() < 1e-2);
    }
}
