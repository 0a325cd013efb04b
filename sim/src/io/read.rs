//! CSV readers that accept the crate's schema from any source and reject malformed files with
//! an error naming the file, the line and what is wrong.

use super::{GEODETIC_COLUMNS, IMU_COLUMNS, INCREMENT_COLUMNS, POSE_COLUMNS};
use crate::{Error, Result};
use nav::{Euler, Geodetic, ImuIncrement, ImuSample, PoseSample, Trajectory, Vec3};
use std::path::Path;

fn csv_error(path: &Path, line: u64, message: impl Into<String>) -> Error {
    Error::Csv {
        path: path.to_path_buf(),
        line,
        message: message.into(),
    }
}

/// The rows of `path` as the values of `required` columns (in that order) plus those of the
/// `optional` group when all of its columns are present. Checks: non-empty, a header with every
/// required column, equal field counts, finite numbers, strictly increasing `t_s`.
fn read_table(path: &Path, required: &[&str], optional: &[&str]) -> Result<(Vec<Vec<f64>>, bool)> {
    let mut reader = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(false)
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| csv_error(path, 0, format!("cannot open: {e}")))?;
    let header = reader
        .headers()
        .map_err(|e| csv_error(path, 1, format!("unreadable header: {e}")))?
        .clone();
    if header.is_empty() || (header.len() == 1 && header[0].is_empty()) {
        return Err(csv_error(
            path,
            1,
            format!("empty file: expected the header {}", required.join(",")),
        ));
    }
    let index_of = |name: &str| header.iter().position(|h| h == name);
    let mut cols = Vec::with_capacity(required.len() + optional.len());
    for name in required {
        match index_of(name) {
            Some(i) => cols.push(i),
            None => {
                return Err(csv_error(
                    path,
                    1,
                    format!(
                        "missing column `{name}`; required: {}; found: {}",
                        required.join(","),
                        header.iter().collect::<Vec<_>>().join(",")
                    ),
                ))
            }
        }
    }
    let opt: Vec<Option<usize>> = optional.iter().map(|n| index_of(n)).collect();
    let with_optional = !optional.is_empty() && opt.iter().all(Option::is_some);
    if with_optional {
        cols.extend(opt.into_iter().flatten());
    }
    let names: Vec<&str> = required
        .iter()
        .chain(if with_optional { optional } else { &[] })
        .copied()
        .collect();
    let mut rows = Vec::new();
    let mut previous_t: Option<f64> = None;
    for record in reader.records() {
        let record = record.map_err(|e| {
            let line = e.position().map_or(0, |p| p.line());
            match e.kind() {
                csv::ErrorKind::UnequalLengths {
                    expected_len, len, ..
                } => csv_error(
                    path,
                    line,
                    format!("wrong number of fields: {len}, the header has {expected_len}"),
                ),
                _ => csv_error(path, line, format!("unreadable record: {e}")),
            }
        })?;
        let line = record.position().map_or(0, |p| p.line());
        let mut row = Vec::with_capacity(cols.len());
        for (&c, name) in cols.iter().zip(&names) {
            let text = record.get(c).unwrap_or("");
            let x: f64 = text.parse().map_err(|_| {
                csv_error(
                    path,
                    line,
                    format!("column `{name}`: not a number: '{text}'"),
                )
            })?;
            if !x.is_finite() {
                return Err(csv_error(
                    path,
                    line,
                    format!("column `{name}`: non-finite value {text}"),
                ));
            }
            row.push(x);
        }
        let t = row[0];
        if let Some(p) = previous_t {
            if t <= p {
                return Err(csv_error(
                    path,
                    line,
                    format!("time is not strictly increasing: t_s = {t} after {p}"),
                ));
            }
        }
        previous_t = Some(t);
        rows.push(row);
    }
    if rows.is_empty() {
        return Err(csv_error(path, 1, "no data rows after the header"));
    }
    Ok((rows, with_optional))
}

/// Reads a pose file (truth or ground truth); geodetic positions are read when the
/// `lat_rad,lon_rad,height_m` columns are present.
///
/// # Errors
/// [`Error::Csv`] naming the file and line: missing column, wrong number of fields, a value
/// that is not a finite number, time not strictly increasing, no data.
pub fn read_poses(path: &Path) -> Result<Trajectory> {
    let (rows, geo) = read_table(path, &POSE_COLUMNS, &GEODETIC_COLUMNS)?;
    Ok(rows
        .into_iter()
        .map(|r| PoseSample {
            t: r[0],
            p_n: Vec3::new(r[1], r[2], r[3]),
            v_n: Vec3::new(r[4], r[5], r[6]),
            c_b_n: Euler::new(r[7], r[8], r[9]).to_rotation(),
            geodetic: geo.then(|| Geodetic::new(r[10], r[11], r[12])),
        })
        .collect())
}

/// Reads a position-only estimate: `t_s,north_m,east_m,down_m` are required; the velocity and
/// attitude columns of [`read_poses`] are used when all six are present, else velocity is zero
/// and attitude the identity (what the metrics do not look at). A method that outputs positions
/// only can be scored this way.
///
/// # Errors
/// As [`read_poses`] (the required columns named).
pub fn read_positions(path: &Path) -> Result<Trajectory> {
    let (rows, full) = read_table(path, &POSE_COLUMNS[..4], &POSE_COLUMNS[4..])?;
    Ok(rows
        .into_iter()
        .map(|r| {
            let (v, e) = if full {
                (Vec3::new(r[4], r[5], r[6]), Euler::new(r[7], r[8], r[9]))
            } else {
                (Vec3::new(0.0, 0.0, 0.0), Euler::new(0.0, 0.0, 0.0))
            };
            PoseSample {
                t: r[0],
                p_n: Vec3::new(r[1], r[2], r[3]),
                v_n: v,
                c_b_n: e.to_rotation(),
                geodetic: None,
            }
        })
        .collect())
}

/// Reads an IMU rate file.
///
/// # Errors
/// As [`read_poses`].
pub fn read_imu(path: &Path) -> Result<Vec<ImuSample>> {
    let (rows, _) = read_table(path, &IMU_COLUMNS, &[])?;
    Ok(rows
        .into_iter()
        .map(|r| ImuSample {
            t: r[0],
            f_b: Vec3::new(r[1], r[2], r[3]),
            w_b: Vec3::new(r[4], r[5], r[6]),
        })
        .collect())
}

/// Reads an IMU increment file; `dt_s` must be positive.
///
/// # Errors
/// As [`read_poses`], and a non-positive interval.
pub fn read_increments(path: &Path) -> Result<Vec<ImuIncrement>> {
    let (rows, _) = read_table(path, &INCREMENT_COLUMNS, &[])?;
    rows.into_iter()
        .enumerate()
        .map(|(i, r)| {
            if r[1] <= 0.0 {
                // data line i + 2 (the header is line 1) for files without embedded newlines
                return Err(csv_error(
                    path,
                    i as u64 + 2,
                    format!("column `dt_s`: {} is not > 0", r[1]),
                ));
            }
            Ok(ImuIncrement {
                t: r[0],
                dt: r[1],
                dv: Vec3::new(r[2], r[3], r[4]),
                dtheta: Vec3::new(r[5], r[6], r[7]),
            })
        })
        .collect()
}
