//! Consistent colours per method name, so the same method looks the same in
//! every figure of every report.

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

/// The fixed palette: (normalised aliases, colour). Colours follow the
/// Okabe–Ito / Tableau colour-blind-friendly sets; method families share a
/// hue family (INS oranges, MoRPI blues/greens, PiDR reds).
const PALETTE: &[(&[&str], Rgb)] = &[
    (&["gt", "truth", "ground-truth"], Rgb::new(0, 0, 0)),
    (&["ins"], Rgb::new(230, 159, 0)),
    (&["2d-ins", "ins-2d"], Rgb::new(213, 94, 0)),
    (&["3d-ins", "ins-3d"], Rgb::new(140, 86, 75)),
    (&["morpi"], Rgb::new(0, 114, 178)),
    (&["morpi-a"], Rgb::new(86, 180, 233)),
    (&["morpi-g"], Rgb::new(0, 158, 115)),
    (&["morpi-pinn"], Rgb::new(117, 112, 179)),
    (&["pidr"], Rgb::new(214, 39, 40)),
    (&["pidr-ekf"], Rgb::new(204, 121, 167)),
    (&["ekf-nhc"], Rgb::new(128, 128, 0)),
    // the floors: dark, muted tones, apart from the methods' hues
    (&["stay-at-start"], Rgb::new(60, 60, 60)),
    (&["train-mean"], Rgb::new(31, 78, 121)),
    (&["motion-prior"], Rgb::new(102, 51, 0)),
    (
        &["closed-form-reference", "closed-form", "reference"],
        Rgb::new(96, 96, 96),
    ),
    (&["paper"], Rgb::new(170, 170, 170)),
];

/// Normalises a method name for matching: lower case, and every run of
/// spaces, underscores or hyphens becomes one `-` (so `"2D INS"`,
/// `"2d_ins"` and `"2d-ins"` are the same method).
pub fn normalize_method_name(name: &str) -> String {
    let mut out = String::with_capacity(name.len());
    let mut pending_sep = false;
    for ch in name.trim().chars() {
        if ch.is_whitespace() || ch == '_' || ch == '-' {
            pending_sep = true;
            continue;
        }
        if pending_sep && !out.is_empty() {
            out.push('-');
        }
        pending_sep = false;
        out.extend(ch.to_lowercase());
    }
    out
}

/// The colour for a method name, matched case-insensitively.
///
/// Known methods (`GT`/`truth`, `INS`, `2D INS`, `3D INS`, `MoRPI`,
/// `MoRPI-A`, `MoRPI-G`, `MoRPI-PINN`, `PiDR`, `PiDR-EKF`, `EKF-NHC`,
/// `closed-form reference`, `paper`) get a fixed colour; any other name gets
/// a deterministic colour derived from a hash of its normalised form.
pub fn method_color(name: &str) -> Rgb {
    let key = normalize_method_name(name);
    known_color(&key).unwrap_or_else(|| hashed_color(&key))
}

/// Whether `name` denotes the ground truth (`GT`, `truth`, `ground truth`,
/// any case).
pub fn is_truth(name: &str) -> bool {
    matches!(
        normalize_method_name(name).as_str(),
        "gt" | "truth" | "ground-truth"
    )
}

fn known_color(key: &str) -> Option<Rgb> {
    PALETTE
        .iter()
        .find(|(aliases, _)| aliases.contains(&key))
        .map(|(_, c)| *c)
}

/// FNV-1a hash of the normalised name mapped to a hue; saturation and
/// lightness are fixed so fallback colours stay readable on white.
fn hashed_color(key: &str) -> Rgb {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in key.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    let hue = (h % 360) as f64;
    let lightness = 0.38 + ((h >> 16) % 12) as f64 / 100.0;
    hsl_to_rgb(hue, 0.65, lightness)
}

fn hsl_to_rgb(h: f64, s: f64, l: f64) -> Rgb {
    let c = (1.0 - (2.0 * l - 1.0).abs()) * s;
    let hp = h / 60.0;
    let x = c * (1.0 - (hp % 2.0 - 1.0).abs());
    let (r1, g1, b1) = match hp as u32 {
        0 => (c, x, 0.0),
        1 => (x, c, 0.0),
        2 => (0.0, c, x),
        3 => (0.0, x, c),
        4 => (x, 0.0, c),
        _ => (c, 0.0, x),
    };
    let m = l - c / 2.0;
    let to = |v: f64| ((v + m) * 255.0).round().clamp(0.0, 255.0) as u8;
    Rgb::new(to(r1), to(g1), to(b1))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn method_color_is_case_and_separator_insensitive() {
        assert_eq!(method_color("MoRPI-A"), method_color("morpi_a"));
        assert_eq!(method_color("2D INS"), method_color("2d-ins"));
        assert_eq!(method_color("PIDR"), method_color("PiDR"));
    }

    #[test]
    fn method_color_gives_black_for_truth_aliases() {
        for n in ["GT", "truth", "Ground Truth"] {
            assert_eq!(method_color(n), Rgb::new(0, 0, 0), "{n}");
            assert!(is_truth(n));
        }
        assert!(!is_truth("PiDR"));
    }

    #[test]
    fn method_color_distinguishes_all_known_methods() {
        let names = [
            "GT",
            "INS",
            "2D INS",
            "3D INS",
            "MoRPI",
            "MoRPI-A",
            "MoRPI-G",
            "MoRPI-PINN",
            "PiDR",
            "PiDR-EKF",
            "EKF-NHC",
            "closed-form reference",
            "paper",
        ];
        let mut colors: Vec<Rgb> = names.iter().map(|n| method_color(n)).collect();
        colors.sort_by_key(|c| (c.r, c.g, c.b));
        colors.dedup();
        assert_eq!(colors.len(), names.len());
    }

    #[test]
    fn method_color_fallback_is_deterministic_and_not_black() {
        let a = method_color("SomeNewFilter v2");
        assert_eq!(a, method_color("somenewfilter_V2"));
        assert_ne!(a, Rgb::new(0, 0, 0));
        assert_ne!(method_color("alpha"), method_color("beta"));
    }

    #[test]
    fn hex_formats_lowercase_six_digits() {
        assert_eq!(Rgb::new(214, 39, 40).hex(), "#d62728");
    }
}
