//! The WGS-84 quantities of one latitude and height, evaluated once and shared.
//!
//! A full-mechanization step needs the radii of curvature, normal gravity, Earth rate and
//! transport rate at the start, the middle and the end of the step. They depend on the
//! latitude through its sine and cosine only, and the latitude moves by less than 1e-6 rad per
//! step, so [`Latitude::shifted`] moves a latitude by the angle-addition formula with the series
//! of the small shift instead of new trigonometric calls (equal to a fresh [`Latitude::new`] to
//! round-off). [`EarthPoint`] adds the height and the reciprocals the rate equations divide by,
//! all from one division, and [`EarthPoint::moved`] moves a point over one step with neither
//! a division nor a square root.

use super::{
    Geodetic, EARTH_RATE, ECCENTRICITY_SQ, FLATTENING, GM, GRAVITY_EQUATOR, SEMI_MAJOR_AXIS,
    SEMI_MINOR_AXIS, SOMIGLIANA_K,
};
use crate::frames::{Nav, Vec3};
use nalgebra::Vector3;

/// sin and cos of a small angle `x` \[rad\] by their series, for |x| < 0.01 (first omitted
/// terms x^9 / 9! and x^8 / 8!, below 3e-24 and 3e-21); `None` for larger angles.
#[inline]
pub fn small_sin_cos(x: f64) -> Option<(f64, f64)> {
    if x.abs() >= 0.01 {
        return None;
    }
    // (constant reciprocals are multiplications: a division by 6.0 would not be folded)
    let x2 = x * x;
    Some((
        x * (1.0 - x2 * (1.0 / 6.0) * (1.0 - x2 * (1.0 / 20.0) * (1.0 - x2 * (1.0 / 42.0)))),
        1.0 - x2 * 0.5 * (1.0 - x2 * (1.0 / 12.0) * (1.0 - x2 * (1.0 / 30.0))),
    ))
}

/// sin and cos of `a + d`, given `sin_a = sin a` and `cos_a = cos a`, by angle addition: the
/// shift's sine and cosine come from [`small_sin_cos`] where it applies (a strapdown step's
/// move), from `sin_cos` otherwise. Equal to a fresh evaluation to round-off.
#[inline]
pub fn shifted_sin_cos(sin_a: f64, cos_a: f64, d: f64) -> (f64, f64) {
    let (sd, cd) = small_sin_cos(d).unwrap_or_else(|| d.sin_cos());
    (sin_a * cd + cos_a * sd, cos_a * cd - sin_a * sd)
}

/// A latitude with its sine, cosine and radii of curvature.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Latitude {
    lat: f64,
    sin: f64,
    cos: f64,
    meridian_radius: f64,
    transverse_radius: f64,
}

impl Latitude {
    /// The latitude `lat` \[rad\] (one `sin_cos`).
    #[inline]
    pub fn new(lat: f64) -> Self {
        let (sin, cos) = lat.sin_cos();
        Self::from_trig(lat, sin, cos)
    }

    #[inline]
    fn from_trig(lat: f64, sin: f64, cos: f64) -> Self {
        // R_N = a / sqrt(d), R_M = a (1 - e^2) / d^1.5 with d = 1 - e^2 sin^2: one division
        let d = 1.0 - ECCENTRICITY_SQ * sin * sin;
        let inv = 1.0 / (d * d.sqrt());
        Self {
            lat,
            sin,
            cos,
            meridian_radius: SEMI_MAJOR_AXIS * (1.0 - ECCENTRICITY_SQ) * inv,
            transverse_radius: SEMI_MAJOR_AXIS * d * inv,
        }
    }

    /// This latitude moved by `dlat` \[rad\], by [`shifted_sin_cos`].
    #[inline]
    pub fn shifted(&self, dlat: f64) -> Self {
        let (sin, cos) = shifted_sin_cos(self.sin, self.cos, dlat);
        Self::from_trig(self.lat + dlat, sin, cos)
    }

    /// The latitude \[rad\].
    pub fn value(&self) -> f64 {
        self.lat
    }
    /// sin(latitude).
    pub fn sin(&self) -> f64 {
        self.sin
    }
    /// cos(latitude).
    pub fn cos(&self) -> f64 {
        self.cos
    }
    /// Meridian radius of curvature R_M \[m\].
    pub fn meridian_radius(&self) -> f64 {
        self.meridian_radius
    }
    /// Transverse (prime vertical) radius of curvature R_N \[m\].
    pub fn transverse_radius(&self) -> f64 {
        self.transverse_radius
    }
}

/// A latitude and height with the reciprocals of the rate equations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EarthPoint {
    lat: Latitude,
    height: f64,
    inv_rm_h: f64,
    inv_rn_h: f64,
    inv_cos: f64,
}

impl EarthPoint {
    /// The point at latitude `lat` and height `height` \[m\] (one division).
    #[inline]
    pub fn new(lat: Latitude, height: f64) -> Self {
        let rm = lat.meridian_radius + height;
        let rn = lat.transverse_radius + height;
        let inv = 1.0 / (rm * rn * lat.cos);
        Self {
            lat,
            height,
            inv_rm_h: inv * rn * lat.cos,
            inv_rn_h: inv * rm * lat.cos,
            inv_cos: inv * rm * rn,
        }
    }

    /// The point at a geodetic position.
    #[inline]
    pub fn at(pos: &Geodetic) -> Self {
        Self::new(Latitude::new(pos.lat), pos.height)
    }

    /// This point moved by `dlat` \[rad\] and `dheight` \[m\], exact to round-off.
    ///
    /// A strapdown step moves by less than [`EarthPoint::SMALL_SHIFT`] rad; then the move is a
    /// first-order update with no division or square root: sine and cosine by angle addition
    /// (first omitted term dlat^3/6 < 2e-22), the radii by their derivatives
    /// dR_N/dlat = e^2 sin cos R_N^3 / a^2 and dR_M/dlat = 3 e^2 sin cos R_M R_N^2 / a^2
    /// (omitted term R'' dlat^2 / 2 < 1e-9 m, parts in 1e16), and each reciprocal 1 / (y + dy)
    /// as (1 - x + x^2) / y with x = dy / y, used only while |x| < 1e-6 (omitted term x^3,
    /// below 1e-18). Larger moves are evaluated afresh.
    #[inline]
    pub fn moved(&self, dlat: f64, dheight: f64) -> Self {
        if dlat.abs() < Self::SMALL_SHIFT {
            let l = &self.lat;
            let sd = dlat;
            let cd = 1.0 - 0.5 * dlat * dlat;
            let sin = l.sin * cd + l.cos * sd;
            let cos = l.cos * cd - l.sin * sd;
            let k = ECCENTRICITY_SQ * (1.0 / (SEMI_MAJOR_AXIS * SEMI_MAJOR_AXIS)) * l.sin * l.cos;
            let rn2 = l.transverse_radius * l.transverse_radius;
            let d_rn = k * rn2 * l.transverse_radius * dlat;
            let d_rm = 3.0 * k * l.meridian_radius * rn2 * dlat;
            let x_m = (d_rm + dheight) * self.inv_rm_h;
            let x_n = (d_rn + dheight) * self.inv_rn_h;
            let x_c = (cos - l.cos) * self.inv_cos;
            if x_m.abs().max(x_n.abs()).max(x_c.abs()) < 1e-6 {
                let recip = |inv: f64, x: f64| inv * (1.0 - x + x * x);
                return Self {
                    lat: Latitude {
                        lat: l.lat + dlat,
                        sin,
                        cos,
                        meridian_radius: l.meridian_radius + d_rm,
                        transverse_radius: l.transverse_radius + d_rn,
                    },
                    height: self.height + dheight,
                    inv_rm_h: recip(self.inv_rm_h, x_m),
                    inv_rn_h: recip(self.inv_rn_h, x_n),
                    inv_cos: recip(self.inv_cos, x_c),
                };
            }
        }
        Self::new(self.lat.shifted(dlat), self.height + dheight)
    }

    /// Largest latitude move \[rad\] that [`EarthPoint::moved`] makes by first-order update
    /// (64 cm of latitude; a strapdown step at 100 Hz moves this far only above 64 m/s).
    pub const SMALL_SHIFT: f64 = 1e-7;

    /// The latitude.
    pub fn latitude(&self) -> &Latitude {
        &self.lat
    }

    /// Height above the ellipsoid \[m\].
    pub fn height(&self) -> f64 {
        self.height
    }

    /// 1 / (R_M + h) \[1/m\].
    pub fn inv_meridian(&self) -> f64 {
        self.inv_rm_h
    }

    /// 1 / (R_N + h) \[1/m\].
    pub fn inv_transverse(&self) -> f64 {
        self.inv_rn_h
    }

    /// 1 / cos(latitude).
    pub fn inv_cos(&self) -> f64 {
        self.inv_cos
    }

    /// Normal gravity magnitude (Somigliana with the second-order height correction) [m/s^2].
    #[inline]
    pub fn normal_gravity(&self) -> f64 {
        let s2 = self.lat.sin * self.lat.sin;
        let h = self.height;
        // 1 / sqrt(1 - e^2 sin^2 lat) = R_N / a
        let g0 = GRAVITY_EQUATOR
            * (1.0 + SOMIGLIANA_K * s2)
            * (self.lat.transverse_radius * (1.0 / SEMI_MAJOR_AXIS));
        let m = EARTH_RATE * EARTH_RATE * SEMI_MAJOR_AXIS * SEMI_MAJOR_AXIS * SEMI_MINOR_AXIS / GM;
        g0 * (1.0 - 2.0 / SEMI_MAJOR_AXIS * (1.0 + FLATTENING + m - 2.0 * FLATTENING * s2) * h
            + 3.0 * h * h / (SEMI_MAJOR_AXIS * SEMI_MAJOR_AXIS))
    }

    /// Normal gravity vector in NED, `[0, 0, g]` [m/s^2].
    #[inline]
    pub fn gravity_n(&self) -> Vec3<Nav> {
        Vec3::new(0.0, 0.0, self.normal_gravity())
    }

    /// Earth rotation rate resolved in NED, omega_ie^n [rad/s].
    #[inline]
    pub fn earth_rate_n(&self) -> Vec3<Nav> {
        Vec3::new(EARTH_RATE * self.lat.cos, 0.0, -EARTH_RATE * self.lat.sin)
    }

    /// Transport rate omega_en^n of the NED frame moving with velocity `v_n` [rad/s].
    #[inline]
    pub fn transport_rate_n(&self, v_n: &Vec3<Nav>) -> Vec3<Nav> {
        let tan_lat = self.lat.sin * self.inv_cos;
        Vec3::new(
            v_n.y() * self.inv_rn_h,
            -v_n.x() * self.inv_rm_h,
            -v_n.y() * tan_lat * self.inv_rn_h,
        )
    }

    /// Rate of change of geodetic position `[dlat, dlon, dheight]` at velocity `v_n`.
    #[inline]
    pub fn geodetic_rate(&self, v_n: &Vec3<Nav>) -> Vector3<f64> {
        Vector3::new(
            v_n.x() * self.inv_rm_h,
            v_n.y() * self.inv_rn_h * self.inv_cos,
            -v_n.z(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, rel: f64) -> bool {
        (a - b).abs() <= rel * a.abs().max(b.abs()).max(1e-300)
    }

    #[test]
    fn small_angle_series_equal_libm_to_round_off() {
        for x in [0.0, 1e-12, -3e-9, 2e-6, -4e-4, 1e-3, 0.004, -0.0099] {
            let (s, c) = small_sin_cos(x).expect("small angle");
            assert!((s - x.sin()).abs() <= f64::EPSILON * x.abs(), "sin {x}");
            assert!((c - x.cos()).abs() <= f64::EPSILON, "cos {x}");
        }
        assert!(small_sin_cos(0.01).is_none());
        assert!(small_sin_cos(-0.5).is_none());
        let (s, c) = shifted_sin_cos(0.3_f64.sin(), 0.3_f64.cos(), -0.8);
        assert!((s - (-0.5_f64).sin()).abs() < 2e-16 && (c - (-0.5_f64).cos()).abs() < 2e-16);
    }

    #[test]
    fn shifted_latitude_equals_a_fresh_evaluation() {
        for lat0 in [-1.2, -0.3, 0.0, 0.5725, 1.4] {
            let base = Latitude::new(lat0);
            for d in [1e-9, -3e-7, 2e-4, -9e-4, 0.002, -0.3] {
                let s = base.shifted(d);
                let fresh = Latitude::new(lat0 + d);
                assert!((s.sin() - fresh.sin()).abs() < 2e-16, "{lat0} {d}");
                assert!((s.cos() - fresh.cos()).abs() < 2e-16, "{lat0} {d}");
                assert!(close(s.meridian_radius(), fresh.meridian_radius(), 1e-15));
                assert!(close(
                    s.transverse_radius(),
                    fresh.transverse_radius(),
                    1e-15
                ));
                assert_eq!(s.value(), lat0 + d);
            }
        }
    }

    fn assert_same_point(a: &EarthPoint, b: &EarthPoint, what: &str) {
        let (la, lb) = (a.latitude(), b.latitude());
        assert_eq!(la.value(), lb.value(), "{what}");
        assert_eq!(a.height(), b.height(), "{what}");
        assert!((la.sin() - lb.sin()).abs() < 3e-16, "{what}: sin");
        assert!((la.cos() - lb.cos()).abs() < 3e-16, "{what}: cos");
        assert!(
            close(la.meridian_radius(), lb.meridian_radius(), 1e-15),
            "{what}: R_M"
        );
        assert!(
            close(la.transverse_radius(), lb.transverse_radius(), 1e-15),
            "{what}: R_N"
        );
        assert!(close(a.inv_rm_h, b.inv_rm_h, 1e-15), "{what}: 1/(R_M+h)");
        assert!(close(a.inv_rn_h, b.inv_rn_h, 1e-15), "{what}: 1/(R_N+h)");
        // angle addition has absolute round-off in cos, relative 1/|cos| in 1/cos
        let rel_cos = 1e-15_f64.max(4e-16 / lb.cos().abs());
        assert!(close(a.inv_cos, b.inv_cos, rel_cos), "{what}: 1/cos");
    }

    #[test]
    fn moved_point_equals_a_fresh_evaluation() {
        // small moves take the first-order path, large ones (and high latitudes, where
        // 1/cos changes fast) the fresh evaluation; both must agree with `at`
        for lat0 in [-1.2, -0.3, 0.0, 0.5725, 1.4, 1.5703] {
            for h0 in [-3000.0, 0.0, 120.0] {
                let base = EarthPoint::at(&Geodetic::new(lat0, 0.0, h0));
                for (d, dh) in [
                    (1e-9, 0.01),
                    (-3e-8, -0.2),
                    (9e-8, 3.0),
                    (2e-4, 1.0),
                    (-0.3, 0.0),
                ] {
                    let m = base.moved(d, dh);
                    let fresh = EarthPoint::at(&Geodetic::new(lat0 + d, 0.0, h0 + dh));
                    assert_same_point(&m, &fresh, &format!("lat {lat0} h {h0} move {d} {dh}"));
                }
            }
        }
    }

    #[test]
    fn chained_small_moves_stay_on_the_fresh_evaluation() {
        // the round-off of chained first-order moves (a strapdown run's cache) stays small;
        // nearly constant moves (a straight leg) are the worst case, as their roundings share
        // a direction
        for varying in [false, true] {
            let mut p = EarthPoint::at(&Geodetic::new(0.5725, 0.0, 5.0));
            let (mut lat, mut h) = (0.5725, 5.0);
            for k in 0..crate::state::EarthCache::MAX_AGE {
                let d = if varying {
                    2e-8 * ((k as f64) * 0.01).sin()
                } else {
                    1.3e-9
                };
                p = p.moved(d, -0.01);
                lat += d;
                h -= 0.01;
            }
            let fresh = EarthPoint::at(&Geodetic::new(lat, 0.0, h));
            let (a, b) = (p.latitude(), fresh.latitude());
            // measured on the constant moves: sin 1e-15, R_N 4e-15 relative, 1/(R_M + h)
            // 2e-15, 1/cos 3e-15, gravity 4e-14 m/s^2
            assert!((a.sin() - b.sin()).abs() < 1e-14);
            assert!(close(a.transverse_radius(), b.transverse_radius(), 1e-14));
            assert!(close(p.inv_rm_h, fresh.inv_rm_h, 1e-14));
            assert!(close(p.inv_cos, fresh.inv_cos, 1e-14));
            assert!((p.normal_gravity() - fresh.normal_gravity()).abs() < 1e-13);
            assert!((p.height() - h).abs() < 1e-12);
        }
    }

    #[test]
    fn radii_and_rates_match_their_textbook_forms() {
        let pos = Geodetic::new(0.5725, 0.61, -12.0);
        let p = EarthPoint::at(&pos);
        let lat = p.latitude();
        let d = 1.0 - ECCENTRICITY_SQ * pos.lat.sin().powi(2);
        let rm = SEMI_MAJOR_AXIS * (1.0 - ECCENTRICITY_SQ) / d.powf(1.5);
        let rn = SEMI_MAJOR_AXIS / d.sqrt();
        assert!(close(lat.meridian_radius(), rm, 1e-15));
        assert!(close(lat.transverse_radius(), rn, 1e-15));
        let g0 = GRAVITY_EQUATOR * (1.0 + SOMIGLIANA_K * pos.lat.sin().powi(2)) / d.sqrt();
        assert!(close(
            EarthPoint::at(&Geodetic::new(pos.lat, 0.0, 0.0)).normal_gravity(),
            g0,
            1e-15
        ));
        let v = Vec3::<Nav>::new(1.3, -0.7, 0.2);
        let rate = p.geodetic_rate(&v);
        // dlat = v_n / (R_M + h), dlon = v_e / ((R_N + h) cos lat), dh = -v_d
        assert!(close(rate.x, 1.3 / (rm - 12.0), 1e-15));
        assert!(close(rate.y, -0.7 / ((rn - 12.0) * pos.lat.cos()), 1e-15));
        assert_eq!(rate.z, -0.2);
        let t = p.transport_rate_n(&v);
        assert!(close(t.x(), -0.7 / (rn - 12.0), 1e-15));
        assert!(close(t.y(), -1.3 / (rm - 12.0), 1e-15));
        assert!(close(t.z(), 0.7 * pos.lat.tan() / (rn - 12.0), 1e-14));
    }
}
