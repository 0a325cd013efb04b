//! Consistent colours per method name, so the same method looks the same in
//! every figure of every report.

use crate::color::{self, Rgb};

/// The report palette, in assignment order: the eight colours of Okabe and
/// Ito's "Color Universal Design" set (2008, colour-blind safe), then seven
/// darker tones chosen by a search that keeps every pair of all fifteen at a
/// CIEDE2000 difference of at least 21.7 (the closest Okabe–Ito pair, orange
/// and yellow) and every colour clearly apart from the white background.
pub const PALETTE: [Rgb; 15] = [
    Rgb::new(0x00, 0x00, 0x00), // black: ground truth
    Rgb::new(0xD5, 0x5E, 0x00), // vermillion
    Rgb::new(0xCC, 0x79, 0xA7), // reddish purple
    Rgb::new(0x00, 0x72, 0xB2), // blue
    Rgb::new(0x56, 0xB4, 0xE9), // sky blue
    Rgb::new(0x00, 0x9E, 0x73), // bluish green
    Rgb::new(0xE6, 0x9F, 0x00), // orange
    Rgb::new(0xF0, 0xE4, 0x42), // yellow
    Rgb::new(0x9F, 0x00, 0x07), // dark red
    Rgb::new(0x8F, 0x18, 0x65), // wine
    Rgb::new(0x86, 0x9C, 0x16), // olive
    Rgb::new(0x0E, 0x5E, 0x49), // dark teal
    Rgb::new(0x6F, 0x59, 0x33), // brown
    Rgb::new(0x7C, 0x77, 0x7F), // grey
    Rgb::new(0x00, 0x19, 0x90), // navy
];

/// Palette entries from this index on are the extension tones; in figures
/// with more than [`DASH_CUE_ABOVE`] series their lines are dashed as a
/// second cue besides colour.
pub(crate) const FIRST_EXTENSION: usize = 8;

/// Figures with more series than this add dash patterns as a second cue.
pub const DASH_CUE_ABOVE: usize = 8;

/// Smallest CIEDE2000 difference between the colours of two series of one
/// figure (see [`crate::ciede2000`]).
pub const MIN_SERIES_DELTA_E: f64 = 20.0;

/// How much the paper's bars are lightened towards white (see [`paper_tint`]).
pub const PAPER_TINT: f64 = 0.5;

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

/// The default colour of a series name, matched case- and
/// separator-insensitively (see [`normalize_method_name`]): black for the
/// ground truth ([`is_truth`]), otherwise a deterministic colour derived
/// from a hash of the normalised name. This crate knows no methods: a
/// caller with fixed method colours (the benchmarks' method registry) sets
/// them on each series (`with_color`), and figures still separate series
/// whose colours come out too close (see [`figure_colors`]).
pub fn method_color(name: &str) -> Rgb {
    if is_truth(name) {
        return PALETTE[0];
    }
    hashed_color(&normalize_method_name(name))
}

/// The lighter tint of a method colour used for the paper's bars.
pub fn paper_tint(c: Rgb) -> Rgb {
    color::tint(c, PAPER_TINT)
}

/// Colours for the series of one figure, in order: each keeps its
/// preferred colour (explicit or [`method_color`]) when that is at least
/// [`MIN_SERIES_DELTA_E`] (CIEDE2000) from every colour chosen before it;
/// otherwise it takes the first [`PALETTE`] entry after black (kept for
/// the ground truth) that is, or failing that
/// (more series than the palette can separate) the entry farthest from all
/// chosen ones. Deterministic: the same preferences give the same colours.
pub fn figure_colors(preferred: &[Rgb]) -> Vec<Rgb> {
    let mut chosen: Vec<Rgb> = Vec::with_capacity(preferred.len());
    for &want in preferred {
        let min_to_chosen = |c: Rgb| {
            chosen
                .iter()
                .map(|&o| color::ciede2000(c, o))
                .fold(f64::INFINITY, f64::min)
        };
        let pick = if min_to_chosen(want) >= MIN_SERIES_DELTA_E {
            want
        } else if let Some(&p) = PALETTE[1..]
            .iter()
            .find(|&&p| min_to_chosen(p) >= MIN_SERIES_DELTA_E)
        {
            p
        } else {
            PALETTE[1..]
                .iter()
                .copied()
                .max_by(|&a, &b| min_to_chosen(a).total_cmp(&min_to_chosen(b)))
                .unwrap_or(want)
        };
        chosen.push(pick);
    }
    chosen
}

/// Whether a figure colour is one of the palette's extension tones, which
/// get a dashed line as a second cue in crowded figures.
pub(crate) fn is_extension_tone(c: Rgb) -> bool {
    PALETTE[FIRST_EXTENSION..].contains(&c)
}

/// Whether `name` denotes the ground truth (`GT`, `truth`, `ground truth`,
/// any case).
pub fn is_truth(name: &str) -> bool {
    matches!(
        normalize_method_name(name).as_str(),
        "gt" | "truth" | "ground-truth"
    )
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

    /// The closest Okabe–Ito pair (orange, yellow) is 21.72 apart; the
    /// extension was chosen not to come closer.
    const PALETTE_MIN_DELTA_E: f64 = 21.7;

    #[test]
    fn palette_pairs_differ_by_at_least_the_okabe_ito_minimum() {
        for (i, &a) in PALETTE.iter().enumerate() {
            for &b in &PALETTE[i + 1..] {
                let d = color::ciede2000(a, b);
                assert!(
                    d >= PALETTE_MIN_DELTA_E,
                    "{} vs {}: {d:.2}",
                    a.hex(),
                    b.hex()
                );
            }
        }
    }

    #[test]
    fn figure_colors_separates_near_identical_preferences() {
        let near = [
            Rgb::new(177, 37, 65),
            Rgb::new(194, 41, 97),
            Rgb::new(177, 37, 66),
        ];
        let got = figure_colors(&near);
        assert_eq!(got[0], near[0], "the first keeps its colour");
        for (i, &a) in got.iter().enumerate() {
            for &b in &got[i + 1..] {
                assert!(color::ciede2000(a, b) >= MIN_SERIES_DELTA_E);
            }
        }
        // far-apart preferences are kept as they are
        let far = [PALETTE[1], PALETTE[4], PALETTE[0]];
        assert_eq!(figure_colors(&far), far.to_vec());
    }

    #[test]
    fn figure_colors_gives_same_method_variants_distinct_hues() {
        let names = [
            "PiDR auv",
            "PiDR data_only auv",
            "PiDR no_time auv",
            "PiDR time_only auv",
        ];
        let pref: Vec<Rgb> = names.iter().map(|n| method_color(n)).collect();
        let got = figure_colors(&pref);
        assert_eq!(got[0], pref[0]);
        assert!(!got.contains(&Rgb::new(0, 0, 0)), "black is the truth's");
        let mut dedup = got.clone();
        dedup.sort_by_key(|c| (c.r, c.g, c.b));
        dedup.dedup();
        assert_eq!(dedup.len(), names.len());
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
