//! Reading a vendor's CSV by column name: the header is the first line that holds every named
//! column (a preamble such as the DOT app's `sep=,` is passed over), trailing separators and
//! spaces are accepted, and the named columns are parsed as numbers. A row with a field that
//! is not a finite number is an isolated bad packet: dropped and counted, not a reason to
//! refuse the recording, unless bad rows are more than [`MAX_BAD_FRACTION`] of the file.

use anyhow::{bail, Context, Result};
use std::path::Path;

/// How many lines are searched for the header after `skip_lines`.
pub const HEADER_SEARCH_LINES: usize = 64;

/// Bad rows above this fraction of the rows (and above [`MAX_BAD_ROWS`]) refuse the file: the
/// columns are then probably not what the map says.
pub const MAX_BAD_FRACTION: f64 = 0.01;

/// Bad rows that are always accepted (dropped and counted), whatever the file's length.
pub const MAX_BAD_ROWS: usize = 10;

/// The named columns of a file.
#[derive(Debug, Clone)]
pub struct Columns {
    /// The header's line (1-based).
    pub header_line: u64,
    /// Rows of numbers (in the order of the names), with the file line of each.
    pub rows: Vec<(u64, Vec<f64>)>,
    /// Rows dropped: file line and why.
    pub dropped: Vec<(u64, String)>,
}

/// The fields of one CSV line, trimmed (a trailing separator gives no extra field).
fn fields(line: &str) -> Vec<&str> {
    let mut f: Vec<&str> = line.split(',').map(str::trim).collect();
    while f.len() > 1 && f.last().is_some_and(|s| s.is_empty()) {
        f.pop();
    }
    f
}

/// The named columns of `path` (see the module doc).
///
/// # Errors
/// An unreadable file, no header line with every named column within
/// [`HEADER_SEARCH_LINES`] lines (the first line's fields listed), more bad rows than allowed
/// (the first ones named by line), or no data rows.
pub fn columns(path: &Path, skip_lines: usize, names: &[&str]) -> Result<Columns> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let lines: Vec<&str> = text.lines().collect();
    let mut header = None;
    for (k, line) in lines
        .iter()
        .enumerate()
        .skip(skip_lines)
        .take(HEADER_SEARCH_LINES)
    {
        let f = fields(line);
        if names.iter().all(|n| f.contains(n)) {
            header = Some((k, f));
            break;
        }
    }
    let Some((hk, head)) = header else {
        let first = lines
            .iter()
            .skip(skip_lines)
            .find(|l| !l.trim().is_empty())
            .copied()
            .unwrap_or("");
        let missing: Vec<&str> = names
            .iter()
            .copied()
            .filter(|n| !fields(first).contains(n))
            .collect();
        bail!(
            "{}: no header line with the map's columns {} in the first {HEADER_SEARCH_LINES} lines \
             (the first line has: {}; missing there: {})",
            path.display(),
            names.join(", "),
            fields(first).join(", "),
            missing.join(", ")
        );
    };
    let idx: Vec<usize> = names
        .iter()
        .map(|n| head.iter().position(|h| h == n).unwrap_or(0))
        .collect();
    let mut rows = Vec::new();
    let mut dropped = Vec::new();
    for (k, line) in lines.iter().enumerate().skip(hk + 1) {
        let f = fields(line);
        if f.iter().all(|s| s.is_empty()) {
            continue;
        }
        let lineno = k as u64 + 1;
        let mut row = Vec::with_capacity(idx.len());
        let mut bad = None;
        for (&i, n) in idx.iter().zip(names) {
            let field = f.get(i).copied().unwrap_or("");
            match field.parse::<f64>() {
                Ok(x) if x.is_finite() => row.push(x),
                Ok(_) => {
                    bad = Some(format!("column `{n}`: non-finite value {field}"));
                    break;
                }
                Err(_) => {
                    bad = Some(format!("column `{n}`: not a number: '{field}'"));
                    break;
                }
            }
        }
        match bad {
            Some(why) => dropped.push((lineno, why)),
            None => rows.push((lineno, row)),
        }
    }
    if rows.is_empty() {
        bail!(
            "{}: no data rows after the header (line {})",
            path.display(),
            hk + 1
        );
    }
    let allowed =
        MAX_BAD_ROWS.max((MAX_BAD_FRACTION * (rows.len() + dropped.len()) as f64) as usize);
    if dropped.len() > allowed {
        let first: Vec<String> = dropped
            .iter()
            .take(3)
            .map(|(l, w)| format!("line {l}: {w}"))
            .collect();
        bail!(
            "{}: {} of {} rows are not numbers in the map's columns (more than {allowed}); {}",
            path.display(),
            dropped.len(),
            rows.len() + dropped.len(),
            first.join("; ")
        );
    }
    Ok(Columns {
        header_line: hk as u64 + 1,
        rows,
        dropped,
    })
}

/// Raw time stamps made into seconds: `scale` seconds per unit, a counter of period `wrap`
/// (units) unwrapped where it steps back by more than half the period. A stamp that repeats
/// or steps back (less than half a period) is an isolated bad packet: its index is returned in
/// the second list and its time left out.
///
/// # Errors
/// More such packets than [`MAX_BAD_ROWS`] or [`MAX_BAD_FRACTION`] allow, naming the first.
pub fn times(
    path: &Path,
    raw: &[(u64, f64)],
    scale: f64,
    wrap: Option<f64>,
) -> Result<(Vec<f64>, Vec<usize>)> {
    let mut out = Vec::with_capacity(raw.len());
    let mut bad = Vec::new();
    let mut offset = 0.0;
    let mut prev: Option<f64> = None;
    for (i, &(line, v)) in raw.iter().enumerate() {
        let mut t = v + offset;
        if let (Some(w), Some(p)) = (wrap, prev) {
            if t < p - 0.5 * w {
                offset += w;
                t = v + offset;
            }
        }
        if let Some(p) = prev {
            if t <= p {
                bad.push(i);
                let allowed = MAX_BAD_ROWS.max((MAX_BAD_FRACTION * raw.len() as f64) as usize);
                if bad.len() > allowed {
                    bail!(
                        "{}:{line}: time does not increase ({v} after {}): more than {allowed} such rows, the time column is not a clock",
                        path.display(),
                        p - offset
                    );
                }
                continue;
            }
        }
        prev = Some(t);
        out.push(t * scale);
    }
    Ok((out, bad))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(text: &str) -> (tempfile::TempDir, std::path::PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("log.csv");
        std::fs::write(&p, text).unwrap();
        (dir, p)
    }

    #[test]
    fn a_preamble_and_trailing_separators_are_passed_over() {
        let (_d, p) = write("sep=,\nA,B,\n0, 1, \n1, 2, \n");
        let c = columns(&p, 0, &["A", "B"]).unwrap();
        assert_eq!(c.header_line, 2);
        assert_eq!(c.rows, vec![(3, vec![0.0, 1.0]), (4, vec![1.0, 2.0])]);
        assert!(c.dropped.is_empty());
    }

    #[test]
    fn a_non_finite_row_is_dropped_and_named() {
        let (_d, p) = write("A,B\n0,1\n1,NaN\n2,-Infinity\n3,4\n");
        let c = columns(&p, 0, &["A", "B"]).unwrap();
        assert_eq!(c.rows.len(), 2);
        assert_eq!(c.dropped.len(), 2);
        assert_eq!(c.dropped[0].0, 3);
        assert!(c.dropped[0].1.contains("`B`"), "{}", c.dropped[0].1);
    }

    #[test]
    fn a_file_of_mostly_bad_rows_is_refused() {
        let mut s = String::from("A,B\n");
        for k in 0..40 {
            s.push_str(&format!("{k},{}\n", if k % 2 == 0 { "x" } else { "1" }));
        }
        let (_d, p) = write(&s);
        let e = columns(&p, 0, &["A", "B"]).unwrap_err().to_string();
        assert!(e.contains("20 of 40") && e.contains("line 2"), "{e}");
    }

    #[test]
    fn a_missing_column_names_what_the_first_line_has() {
        let (_d, p) = write("sep=,\nA,C\n0,1\n");
        let e = columns(&p, 0, &["A", "B"]).unwrap_err().to_string();
        assert!(
            e.contains("sep=") && e.contains("missing there: A, B"),
            "{e}"
        );
    }

    #[test]
    fn a_repeated_stamp_is_dropped_and_a_wrap_unwrapped() {
        let raw = [(1, 8.0), (2, 9.0), (3, 9.0), (4, 0.0), (5, 1.0)];
        let (t, bad) = times(Path::new("f"), &raw, 1.0, Some(10.0)).unwrap();
        assert_eq!(t, vec![8.0, 9.0, 10.0, 11.0]);
        assert_eq!(bad, vec![2]);
    }
}
