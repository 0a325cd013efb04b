//! The reference's fixes: repeats of a receiver logged faster than it fixes, and fixes outside
//! the IMU log.
//!
//! - Repeats: a row whose three position values equal the previous row's exactly. Independent
//!   fixes of a real receiver repeat to the last digit only while it stands still, so repeats
//!   are collapsed (each run to its first row) only when they make up at least
//!   [`REPEAT_FRACTION`] of the rows: the receiver then held its last fix between fixes.
//! - Outside the IMU log: a fix up to one IMU period before the first or after the last IMU
//!   sample is kept (clipped: it is interpolated at the log's end epoch where IMU epochs are
//!   needed); a fix further out is dropped (trimmed), and both are counted.

use anyhow::{bail, Result};
use std::path::Path;

/// Repeats make up at least this fraction of the rows for the log to be a held-fix log.
pub const REPEAT_FRACTION: f64 = 0.25;

/// The rows without held fixes (see the module doc), and how many were dropped.
pub fn drop_repeats(rows: Vec<(u64, Vec<f64>)>) -> (Vec<(u64, Vec<f64>)>, usize) {
    let same = |a: &[f64], b: &[f64]| a[1..4] == b[1..4];
    let repeats = rows.windows(2).filter(|w| same(&w[0].1, &w[1].1)).count();
    if rows.is_empty() || (repeats as f64) < REPEAT_FRACTION * rows.len() as f64 {
        return (rows, 0);
    }
    let mut out: Vec<(u64, Vec<f64>)> = Vec::with_capacity(rows.len() - repeats);
    for r in rows {
        if out.last().is_some_and(|l| same(&l.1, &r.1)) {
            continue;
        }
        out.push(r);
    }
    (out, repeats)
}

/// Which fixes are kept.
#[derive(Debug, Clone, PartialEq)]
pub struct Kept {
    /// Indices of the kept fixes.
    pub indices: Vec<usize>,
    /// Fixes kept within one period outside the log.
    pub clipped: usize,
    /// Fixes dropped.
    pub trimmed: usize,
}

/// The fixes at `t` (IMU clock) kept against the IMU log `first..last` of sample `period`.
///
/// # Errors
/// Fewer than two fixes left, naming the spans and the offset used.
pub fn inside_log(
    path: &Path,
    t: &[f64],
    first: f64,
    last: f64,
    period: f64,
    offset_s: f64,
) -> Result<Kept> {
    let mut k = Kept {
        indices: Vec::with_capacity(t.len()),
        clipped: 0,
        trimmed: 0,
    };
    for (j, &x) in t.iter().enumerate() {
        let out = (first - x).max(x - last);
        if out > period {
            k.trimmed += 1;
        } else {
            if out > 0.0 {
                k.clipped += 1;
            }
            k.indices.push(j);
        }
    }
    if k.indices.len() < 2 {
        bail!(
            "{}: reference times {:.3}..{:.3} s are not inside the IMU log's {first:.3}..{last:.3} s (after the time offset {offset_s} s)",
            path.display(),
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(0.0),
        );
    }
    Ok(k)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(p: &[f64]) -> Vec<(u64, Vec<f64>)> {
        p.iter()
            .enumerate()
            .map(|(k, &x)| (k as u64, vec![k as f64, x, 0.0, 0.0]))
            .collect()
    }

    #[test]
    fn a_held_fix_log_is_reduced_to_its_fixes() {
        let (r, n) = drop_repeats(rows(&[0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0]));
        assert_eq!(n, 6);
        assert_eq!(
            r.iter().map(|x| x.1[1]).collect::<Vec<_>>(),
            vec![0.0, 1.0, 2.0]
        );
    }

    #[test]
    fn a_few_repeats_at_rest_are_kept() {
        let (r, n) = drop_repeats(rows(&[0.0, 0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0]));
        assert_eq!((r.len(), n), (9, 0));
    }

    #[test]
    fn fixes_just_outside_are_clipped_and_far_outside_trimmed() {
        let t = [-0.5, -0.005, 0.0, 5.0, 10.004, 11.0];
        let k = inside_log(Path::new("r"), &t, 0.0, 10.0, 0.00833, 0.0).unwrap();
        assert_eq!(k.indices, vec![1, 2, 3, 4]);
        assert_eq!((k.clipped, k.trimmed), (2, 2));
    }
}
