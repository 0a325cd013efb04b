//! Reading a vendor's CSV by column name: a preamble skipped, the header located, the named
//! columns parsed as finite numbers; every error names the file, the line and the column.

use anyhow::{bail, Context, Result};
use std::path::Path;

/// The named columns of `path` as rows of numbers (in the order of `names`), with the file
/// line of each row.
///
/// # Errors
/// An unreadable file, a missing column (the header's columns listed), a field that is not a
/// finite number, or no data rows.
pub fn columns(path: &Path, skip_lines: usize, names: &[&str]) -> Result<Vec<(u64, Vec<f64>)>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let body: String = text
        .lines()
        .skip(skip_lines)
        .map(|l| format!("{l}\n"))
        .collect();
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(body.as_bytes());
    let header = reader
        .headers()
        .with_context(|| format!("{}: unreadable header", path.display()))?
        .clone();
    let header_line = skip_lines as u64 + 1;
    let mut idx = Vec::with_capacity(names.len());
    for n in names {
        match header.iter().position(|h| h == *n) {
            Some(i) => idx.push(i),
            None => bail!(
                "{}:{header_line}: no column `{n}`; the header has: {}",
                path.display(),
                header.iter().collect::<Vec<_>>().join(", ")
            ),
        }
    }
    let mut rows = Vec::new();
    for rec in reader.records() {
        let rec = rec.with_context(|| format!("{}: unreadable record", path.display()))?;
        let line = skip_lines as u64 + rec.position().map_or(0, |p| p.line());
        if rec.iter().all(str::is_empty) {
            continue;
        }
        let mut row = Vec::with_capacity(idx.len());
        for (&i, n) in idx.iter().zip(names) {
            let field = rec.get(i).unwrap_or("");
            let x: f64 = field.parse().map_err(|_| {
                anyhow::anyhow!(
                    "{}:{line}: column `{n}`: not a number: '{field}'",
                    path.display()
                )
            })?;
            if !x.is_finite() {
                bail!(
                    "{}:{line}: column `{n}`: non-finite value {field}",
                    path.display()
                );
            }
            row.push(x);
        }
        rows.push((line, row));
    }
    if rows.is_empty() {
        bail!("{}: no data rows after the header", path.display());
    }
    Ok(rows)
}

/// Times in seconds from raw stamps: `scale` seconds per unit, a counter of period `wrap`
/// (units) unwrapped where it steps back by more than half the period; strictly increasing.
///
/// # Errors
/// A time that does not increase after unwrapping, naming the file and line.
pub fn times(path: &Path, raw: &[(u64, f64)], scale: f64, wrap: Option<f64>) -> Result<Vec<f64>> {
    let mut out = Vec::with_capacity(raw.len());
    let mut offset = 0.0;
    let mut prev: Option<f64> = None;
    for &(line, v) in raw {
        if let (Some(w), Some(p)) = (wrap, prev) {
            if v + offset < p - 0.5 * w {
                offset += w;
            }
        }
        let t = v + offset;
        if let Some(p) = prev {
            if t <= p {
                bail!(
                    "{}:{line}: time does not increase ({v} after {})",
                    path.display(),
                    p - offset
                );
            }
        }
        prev = Some(t);
        out.push(t * scale);
    }
    Ok(out)
}
