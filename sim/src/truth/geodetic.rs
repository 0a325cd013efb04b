//! The geodetic position of the full-model truth and the time derivatives of its rate
//! equations, for the stepper's Hermite quadrature.
//!
//! Latitude, longitude and height move by `lat' = v_N / (R_M + h)`,
//! `lon' = v_E / ((R_N + h) cos lat)` and `h' = -v_D`. [`rate_jet`] gives these rates and their
//! first two time derivatives from the velocity, acceleration and jerk, differentiated
//! analytically through the radii of curvature. The second derivative leaves out the terms in
//! d2R/dlat2 lat'^2: about 3e-9 m/s^2 against R'' = dR/dlat lat'' + h'', they change the
//! second derivative of the rates by below 1e-22 of a radian per s^3, and a quadrature step's
//! position by below 1e-30 rad.

use crate::earth_model::radius_derivatives;
use crate::motion::BodyMotion;
use nalgebra::Vector3;
use nav::earth::EarthPoint;
use nav::Geodetic;

/// Steps after which a position's Earth point is evaluated afresh instead of moved by
/// first-order updates: `nav`'s full mechanization's span, over which the biased round-off
/// of the updates stays near 5e-15 of the radii and of gravity.
const REANCHOR_STEPS: u32 = nav::state::EarthCache::MAX_AGE;

/// A full-model position: latitude and height (with their Earth point), longitude.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Geo {
    /// Longitude \[rad\].
    pub lon: f64,
    /// Latitude and height with the radii and reciprocals of the rate equations.
    pub point: EarthPoint,
    /// Steps since `point` was last evaluated afresh.
    age: u32,
}

impl Geo {
    /// The position at latitude `lat`, longitude `lon` \[rad\] and height `h` \[m\].
    pub fn new(lat: f64, lon: f64, h: f64) -> Self {
        Self::anchored(EarthPoint::at(&Geodetic::new(lat, lon, h)), lon)
    }

    fn anchored(point: EarthPoint, lon: f64) -> Self {
        Self { lon, point, age: 0 }
    }

    /// Latitude \[rad\].
    pub fn lat(&self) -> f64 {
        self.point.latitude().value()
    }

    /// Height \[m\].
    pub fn height(&self) -> f64 {
        self.point.height()
    }

    /// This position moved by `d` = (dlat, dlon \[rad\], dh \[m\]).
    pub fn moved(&self, d: &Vector3<f64>) -> Self {
        let lon = self.lon + d.y;
        if self.age >= REANCHOR_STEPS {
            let fresh = Geodetic::new(self.lat() + d.x, lon, self.height() + d.z);
            return Self::anchored(EarthPoint::at(&fresh), lon);
        }
        Self {
            lon,
            point: self.point.moved(d.x, d.z),
            age: self.age + 1,
        }
    }
}

/// The geodetic rates r = (lat', lon', h') at Earth point `p` for the body motion `bm`, and
/// their first and second time derivatives: `[r, r', r'']`.
#[inline]
pub(crate) fn rate_jet(p: &EarthPoint, bm: &BodyMotion) -> [Vector3<f64>; 3] {
    let (v, a, j) = (&bm.v_n, &bm.a_n, &bm.j_n);
    let l = p.latitude();
    let (drm, drn) = radius_derivatives(l);
    let (k_m, k_n, sec) = (p.inv_meridian(), p.inv_transverse(), p.inv_cos());
    let tan = l.sin() * sec;
    let (hd, hd1) = (-v.z, -a.z);
    // latitude: L = v_N k_m with k_m = 1 / (R_M + h), k_m' = -k_m^2 (R_M + h)'
    let lat = v.x * k_m;
    let rm_dot = drm * lat + hd;
    let km_dot = -k_m * k_m * rm_dot;
    let lat1 = a.x * k_m + v.x * km_dot;
    let rm_ddot = drm * lat1 + hd1;
    let km_ddot = k_m * k_m * (2.0 * k_m * rm_dot * rm_dot - rm_ddot);
    let lat2 = j.x * k_m + 2.0 * a.x * km_dot + v.x * km_ddot;
    // longitude: O = v_E m with m = k_n / cos lat, m' = -m g, g = k_n (R_N + h)' - tan lat L
    let m = k_n * sec;
    let rn_dot = drn * lat + hd;
    let g = k_n * rn_dot - tan * lat;
    let g_dot = -k_n * k_n * rn_dot * rn_dot + k_n * (drn * lat1 + hd1)
        - (sec * sec * lat * lat + tan * lat1);
    let m_dot = -m * g;
    let m_ddot = m * (g * g - g_dot);
    let lon = v.y * m;
    let lon1 = a.y * m + v.y * m_dot;
    let lon2 = j.y * m + 2.0 * a.y * m_dot + v.y * m_ddot;
    [
        Vector3::new(lat, lon, hd),
        Vector3::new(lat1, lon1, hd1),
        Vector3::new(lat2, lon2, -j.z),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth_model::EarthTerms;
    use crate::motion::{Motion, MotionBuilder, Targets};

    /// A climb with a turn, a speed change and a pitch change, fast (150 to 250 m/s) so that
    /// the curvature terms of the derivatives (through R_M + h, R_N + h and cos lat) reach
    /// parts in 1e5 to 1e8 of them: every term of the jet moves.
    fn manoeuvre() -> Motion {
        let mut b = MotionBuilder::new(Vector3::zeros(), 0.4, 150.0, -0.3, 0.0);
        b.ramp(
            20.0,
            Targets {
                speed: Some(250.0),
                turn_rate: Some(0.2),
                pitch: Some(0.4),
                roll: None,
            },
        );
        b.build()
    }

    /// The jet's derivatives against central differences (0.1 ms, truncation and round-off
    /// about 1e-9 relative) of the jet itself, along a path whose position comes from the same
    /// rates (midpoint rule in 1 ms steps: its position error, below 1e-12 rad, changes the
    /// rates by parts in 1e15). Dropping any term but the smallest (2 k_m^3 ((R_M + h)')^2,
    /// 1e-8 of lat'') fails this.
    #[test]
    fn rate_derivatives_match_finite_differences() {
        const STEP: f64 = 1e-3;
        const DT: f64 = 1e-4;
        let m = manoeuvre();
        let mut hint = 0;
        let start = Geodetic::new(1.1, 0.6, -30.0);
        // position along the path, integrated from t = 0 to each probe time
        let mut pos = [start.lat, start.lon, start.height];
        let mut t = 0.0;
        let mut at = |t_end: f64, pos: &mut [f64; 3], t: &mut f64| {
            while *t < t_end - 1e-12 {
                let h = (t_end - *t).min(STEP);
                let mid = m.body_motion(*t + 0.5 * h, &mut hint);
                let p = EarthPoint::at(&Geodetic::new(pos[0], pos[1], pos[2]));
                let r = rate_jet(&p, &mid)[0];
                pos[0] += h * r.x;
                pos[1] += h * r.y;
                pos[2] += h * r.z;
                *t += h;
            }
            let p = EarthPoint::at(&Geodetic::new(pos[0], pos[1], pos[2]));
            rate_jet(&p, &m.body_motion(t_end, &mut 0))
        };
        for probe in [3.0, 9.7, 15.2] {
            let lo = at(probe - DT, &mut pos, &mut t);
            let mid = at(probe, &mut pos, &mut t);
            let hi = at(probe + DT, &mut pos, &mut t);
            for k in 0..2 {
                let fd = (hi[k] - lo[k]) / (2.0 * DT);
                for i in 0..3 {
                    let scale = mid[k + 1][i].abs().max(1e-3 * mid[k][i].abs());
                    assert!(
                        (fd[i] - mid[k + 1][i]).abs() < 2e-8 * scale,
                        "t {probe}, derivative {} of rate {i}: {} vs {}",
                        k + 1,
                        mid[k + 1][i],
                        fd[i]
                    );
                }
            }
        }
    }

    #[test]
    fn moved_positions_stay_on_the_fresh_evaluation_across_reanchoring() {
        let mut g = Geo::new(0.5725, 0.61, -5.0);
        let (mut lat, mut lon, mut h) = (0.5725, 0.61, -5.0);
        for k in 0..3 * REANCHOR_STEPS {
            let d = Vector3::new(2e-8 * (k as f64 * 0.01).cos(), -1e-8, 0.003);
            g = g.moved(&d);
            lat += d.x;
            lon += d.y;
            h += d.z;
        }
        assert_eq!((g.lat(), g.lon, g.height()), (lat, lon, h));
        let (moved, fresh) = (EarthTerms::of(&g.point), EarthTerms::at(lat, h));
        assert!((moved.sin_lat - fresh.sin_lat).abs() < 1e-14);
        assert!((moved.k_m - fresh.k_m).abs() < 1e-14 * fresh.k_m);
        assert!((moved.gamma - fresh.gamma).abs() < 1e-13);
    }
}
