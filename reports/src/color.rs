//! Colours: the opaque sRGB type [`Rgb`] and the colour science behind the
//! palette: sRGB to CIELAB (D65) and the CIEDE2000 colour difference, used
//! to keep the series of one figure apart.
//!
//! Formulas: IEC 61966-2-1 (sRGB transfer curve and primaries), CIE 15
//! (CIELAB), and G. Sharma, W. Wu, E. N. Dalal, "The CIEDE2000
//! color-difference formula: implementation notes, supplementary test data,
//! and mathematical observations", Color Research & Application 30(1), 2005,
//! whose test pairs the unit tests reproduce.

use serde::{Deserialize, Serialize};

/// An opaque sRGB colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Rgb {
    /// Red, 0..=255.
    pub r: u8,
    /// Green, 0..=255.
    pub g: u8,
    /// Blue, 0..=255.
    pub b: u8,
}

impl Rgb {
    /// Builds a colour from its components.
    pub const fn new(r: u8, g: u8, b: u8) -> Self {
        Rgb { r, g, b }
    }

    /// CSS hex notation, e.g. `#d62728`.
    pub fn hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.r, self.g, self.b)
    }
}

impl From<Rgb> for plotters::style::RGBColor {
    fn from(c: Rgb) -> Self {
        plotters::style::RGBColor(c.r, c.g, c.b)
    }
}

/// A colour in CIELAB (D65 white, 2° observer).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lab {
    /// Lightness L*, 0 (black) to 100 (white).
    pub l: f64,
    /// Green-red axis a*.
    pub a: f64,
    /// Blue-yellow axis b*.
    pub b: f64,
}

impl Lab {
    /// Builds a CIELAB colour from its components.
    pub const fn new(l: f64, a: f64, b: f64) -> Self {
        Lab { l, a, b }
    }
}

/// sRGB component (0..=255) to linear light (0..=1).
fn srgb_to_linear(c: u8) -> f64 {
    let c = f64::from(c) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// Linear light (0..=1) to an sRGB component.
fn linear_to_srgb(v: f64) -> u8 {
    let v = v.clamp(0.0, 1.0);
    let c = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (c * 255.0).round().clamp(0.0, 255.0) as u8
}

/// Converts an sRGB colour to CIELAB with the D65 reference white.
pub fn srgb_to_lab(c: Rgb) -> Lab {
    let (r, g, b) = (
        srgb_to_linear(c.r),
        srgb_to_linear(c.g),
        srgb_to_linear(c.b),
    );
    // sRGB primaries to CIE XYZ (D65).
    let x = 0.412_456_4 * r + 0.357_576_1 * g + 0.180_437_5 * b;
    let y = 0.212_672_9 * r + 0.715_152_2 * g + 0.072_175_0 * b;
    let z = 0.019_333_9 * r + 0.119_192_0 * g + 0.950_304_1 * b;
    let (xn, yn, zn) = (0.950_47, 1.0, 1.088_83);
    let f = |t: f64| {
        const EPS: f64 = 216.0 / 24_389.0;
        const KAPPA: f64 = 24_389.0 / 27.0;
        if t > EPS {
            t.cbrt()
        } else {
            (KAPPA * t + 16.0) / 116.0
        }
    };
    let (fx, fy, fz) = (f(x / xn), f(y / yn), f(z / zn));
    Lab::new(116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz))
}

/// The CIEDE2000 colour difference ΔE00 between two CIELAB colours
/// (parametric factors kL = kC = kH = 1), following Sharma, Wu and Dalal
/// (2005). About 1 is a just-noticeable difference; 20 and more reads as
/// clearly different colours.
pub fn ciede2000_lab(p: Lab, q: Lab) -> f64 {
    let pow7 = |v: f64| v.powi(7);
    let c1 = p.a.hypot(p.b);
    let c2 = q.a.hypot(q.b);
    let c_mean = (c1 + c2) / 2.0;
    let g = 0.5 * (1.0 - (pow7(c_mean) / (pow7(c_mean) + pow7(25.0))).sqrt());
    let a1 = (1.0 + g) * p.a;
    let a2 = (1.0 + g) * q.a;
    let c1p = a1.hypot(p.b);
    let c2p = a2.hypot(q.b);
    let hue = |b: f64, a: f64| {
        if b == 0.0 && a == 0.0 {
            0.0
        } else {
            b.atan2(a).to_degrees().rem_euclid(360.0)
        }
    };
    let h1 = hue(p.b, a1);
    let h2 = hue(q.b, a2);
    let dl = q.l - p.l;
    let dc = c2p - c1p;
    let zero_chroma = c1p * c2p == 0.0;
    let dh = if zero_chroma {
        0.0
    } else {
        let d = h2 - h1;
        if d > 180.0 {
            d - 360.0
        } else if d < -180.0 {
            d + 360.0
        } else {
            d
        }
    };
    let d_hue = 2.0 * (c1p * c2p).sqrt() * (dh.to_radians() / 2.0).sin();
    let l_mean = (p.l + q.l) / 2.0;
    let cp_mean = (c1p + c2p) / 2.0;
    let h_mean = if zero_chroma {
        h1 + h2
    } else if (h1 - h2).abs() <= 180.0 {
        (h1 + h2) / 2.0
    } else if h1 + h2 < 360.0 {
        (h1 + h2 + 360.0) / 2.0
    } else {
        (h1 + h2 - 360.0) / 2.0
    };
    let cos_deg = |d: f64| d.to_radians().cos();
    let t = 1.0 - 0.17 * cos_deg(h_mean - 30.0)
        + 0.24 * cos_deg(2.0 * h_mean)
        + 0.32 * cos_deg(3.0 * h_mean + 6.0)
        - 0.20 * cos_deg(4.0 * h_mean - 63.0);
    let d_theta = 30.0 * (-((h_mean - 275.0) / 25.0).powi(2)).exp();
    let r_c = 2.0 * (pow7(cp_mean) / (pow7(cp_mean) + pow7(25.0))).sqrt();
    let s_l = 1.0 + 0.015 * (l_mean - 50.0).powi(2) / (20.0 + (l_mean - 50.0).powi(2)).sqrt();
    let s_c = 1.0 + 0.045 * cp_mean;
    let s_h = 1.0 + 0.015 * cp_mean * t;
    let r_t = -(2.0 * d_theta).to_radians().sin() * r_c;
    let (tl, tc, th) = (dl / s_l, dc / s_c, d_hue / s_h);
    (tl * tl + tc * tc + th * th + r_t * tc * th)
        .max(0.0)
        .sqrt()
}

/// The CIEDE2000 colour difference between two sRGB colours.
pub fn ciede2000(p: Rgb, q: Rgb) -> f64 {
    ciede2000_lab(srgb_to_lab(p), srgb_to_lab(q))
}

/// `c` mixed towards white in linear light: `amount` 0 keeps `c`, 1 gives
/// white (e.g. 0.55 for the paper's bars beside ours).
pub fn tint(c: Rgb, amount: f64) -> Rgb {
    let t = amount.clamp(0.0, 1.0);
    let mix = |v: u8| linear_to_srgb(srgb_to_linear(v) * (1.0 - t) + t);
    Rgb::new(mix(c.r), mix(c.g), mix(c.b))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Sharma, Wu and Dalal (2005), Table 1: (pair number, Lab 1, Lab 2,
    /// ΔE00 as printed to 4 decimals).
    const SHARMA_PAIRS: &[(u32, [f64; 3], [f64; 3], f64)] = &[
        (1, [50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485], 2.0425),
        (4, [50.0, -1.3802, -84.2814], [50.0, 0.0, -82.7485], 1.0000),
        (7, [50.0, 0.0, 0.0], [50.0, -1.0, 2.0], 2.3669),
        (13, [50.0, 2.4900, -0.0010], [50.0, -2.4900, 0.0011], 7.2195),
        (17, [50.0, 2.5, 0.0], [73.0, 25.0, -18.0], 27.1492),
        (20, [50.0, 2.5, 0.0], [50.0, 3.1736, 0.5854], 1.0000),
        (
            25,
            [60.2574, -34.0099, 36.2677],
            [60.4626, -34.1751, 39.4387],
            1.2644,
        ),
        (
            29,
            [22.7233, 20.0904, -46.6940],
            [23.0331, 14.9730, -42.5619],
            2.0373,
        ),
        (
            32,
            [90.9257, -0.5406, -0.9208],
            [88.6381, -0.8985, -0.7239],
            1.5381,
        ),
        (
            34,
            [2.0776, 0.0795, -1.1350],
            [0.9033, -0.0636, -0.5514],
            0.9082,
        ),
    ];

    /// The published values are rounded to 4 decimals.
    const PRINTED_TOLERANCE: f64 = 5e-5;

    #[test]
    fn ciede2000_matches_sharma_wu_dalal_test_pairs() {
        for &(n, p, q, expected) in SHARMA_PAIRS {
            let p = Lab::new(p[0], p[1], p[2]);
            let q = Lab::new(q[0], q[1], q[2]);
            let d = ciede2000_lab(p, q);
            assert!(
                (d - expected).abs() < PRINTED_TOLERANCE,
                "pair {n}: {d:.5} vs {expected}"
            );
            let back = ciede2000_lab(q, p);
            assert!((back - d).abs() < 1e-9, "pair {n} is not symmetric");
        }
    }

    #[test]
    fn srgb_to_lab_gives_reference_white_and_black() {
        let w = srgb_to_lab(Rgb::new(255, 255, 255));
        assert!((w.l - 100.0).abs() < 1e-3 && w.a.abs() < 1e-2 && w.b.abs() < 1e-2);
        let k = srgb_to_lab(Rgb::new(0, 0, 0));
        assert!(k.l.abs() < 1e-9);
        // sRGB red, as tabulated by common converters: L 53.24, a 80.09, b 67.20.
        let r = srgb_to_lab(Rgb::new(255, 0, 0));
        assert!((r.l - 53.24).abs() < 0.01 && (r.a - 80.09).abs() < 0.02);
        assert!((r.b - 67.20).abs() < 0.02, "{r:?}");
    }

    #[test]
    fn ciede2000_is_zero_for_identical_colours_and_large_for_black_white() {
        let c = Rgb::new(213, 94, 0);
        assert_eq!(ciede2000(c, c), 0.0);
        assert!((ciede2000(Rgb::new(0, 0, 0), Rgb::new(255, 255, 255)) - 100.0).abs() < 0.01);
    }

    #[test]
    fn tint_moves_towards_white() {
        let c = Rgb::new(0, 114, 178);
        assert_eq!(tint(c, 0.0), c);
        assert_eq!(tint(c, 1.0), Rgb::new(255, 255, 255));
        let t = tint(c, 0.5);
        assert!(t.r > c.r && t.g > c.g && t.b > c.b);
    }
}
