//! `pidr-bench import`: a vendor's IMU log and a reference log into the dataset layout
//! (`dataset.toml` over one run folder per recording) that `benchmark`, `train` and `navigate`
//! read.
//!
//! | module | job |
//! |---|---|
//! | [`map`] | the column map (`--map MAP.toml`): columns, units, axes, time alignment |
//! | [`read`] | vendor CSV by column name; time stamps to seconds (counter unwrapping) |
//! | [`derive`](mod@derive) | GT velocity and attitude where the reference has positions only |
//!
//! Conversions: time to seconds (`s`/`ms`/`us`/`ns`, a wrapping counter unwrapped), then every
//! time relative to the recording's first IMU sample; accelerometer `g` times 9.80665 m/s^2;
//! gyro `deg/s` to rad/s; sensor axes to body forward-right-down by the map's signed
//! permutation; reference times plus `time_offset_s` onto the IMU clock; a geodetic reference
//! (degrees, metres) to NED metres from its first sample (the geodetic columns kept, the run
//! marked for the full Earth model). The map for the paper's IMU, a Movella (Xsens) DOT CSV
//! export, is `benchmarks/maps/xsens-dot.toml`.

pub mod derive;
pub mod map;
pub mod read;

use anyhow::{bail, Result};
use map::{signed_axis, time_scale, ImportMap, STANDARD_GRAVITY};
use nav::{Euler, Geodetic, ImuSample, LocalFrame, PoseSample, Vec3};
use std::path::Path;

/// One imported recording: IMU samples (body FRD, SI, seconds from its first sample) and the
/// reference poses on the same clock.
#[derive(Debug, Clone)]
pub struct Imported {
    /// IMU samples.
    pub imu: Vec<ImuSample>,
    /// Reference poses (NED from the first reference position; geodetic when the reference
    /// was geodetic).
    pub gt: Vec<PoseSample>,
    /// Whether the reference was geodetic (full Earth model).
    pub geodetic: bool,
}

/// Imports one recording with `map`.
///
/// # Errors
/// A file that does not read (file, line and column named), reference times outside the IMU
/// log, or a derivation that cannot be made (named).
pub fn import(
    map: &ImportMap,
    derive_spec: &derive::DeriveSpec,
    imu_path: &Path,
    reference_path: &Path,
) -> Result<Imported> {
    let m = &map.imu;
    let mut names: Vec<&str> = vec![m.time_column.as_str()];
    names.extend(m.accel_columns.iter().map(String::as_str));
    names.extend(m.gyro_columns.iter().map(String::as_str));
    let rows = read::columns(imu_path, m.skip_lines, &names)?;
    let raw: Vec<(u64, f64)> = rows.iter().map(|(l, r)| (*l, r[0])).collect();
    let times = read::times(
        imu_path,
        &raw,
        time_scale("imu.time_unit", &m.time_unit)?,
        m.time_wrap,
    )?;
    let t0 = times[0];
    let accel = if m.accel_unit == "g" {
        STANDARD_GRAVITY
    } else {
        1.0
    };
    let gyro = if m.gyro_unit == "deg/s" {
        std::f64::consts::PI / 180.0
    } else {
        1.0
    };
    let axes: Vec<(usize, f64)> = m
        .axes
        .iter()
        .map(|a| signed_axis("imu.axes", a))
        .collect::<Result<_>>()?;
    let body = |s: &[f64]| {
        Vec3::new(
            axes[0].1 * s[axes[0].0],
            axes[1].1 * s[axes[1].0],
            axes[2].1 * s[axes[2].0],
        )
    };
    let imu: Vec<ImuSample> = rows
        .iter()
        .zip(&times)
        .map(|((_, r), t)| ImuSample {
            t: t - t0,
            f_b: body(&r[1..4]) * accel,
            w_b: body(&r[4..7]) * gyro,
        })
        .collect();

    let r = &map.reference;
    let mut names: Vec<&str> = vec![r.time_column.as_str()];
    names.extend(r.position_columns.iter().map(String::as_str));
    if let Some(v) = &r.velocity_columns {
        names.extend(v.iter().map(String::as_str));
    }
    if let Some(a) = &r.attitude_columns {
        names.extend(a.iter().map(String::as_str));
    }
    let rows = read::columns(reference_path, r.skip_lines, &names)?;
    let raw: Vec<(u64, f64)> = rows.iter().map(|(l, x)| (*l, x[0])).collect();
    let scale = time_scale("reference.time_unit", &r.time_unit)?;
    let t: Vec<f64> = read::times(reference_path, &raw, scale, None)?
        .into_iter()
        .map(|x| x + r.time_offset_s - t0)
        .collect();
    let (first, last) = (imu[0].t, imu[imu.len() - 1].t);
    if t[0] < first - 1e-9 || t[t.len() - 1] > last + 1e-9 {
        bail!(
            "{}: reference times {:.3}..{:.3} s are not inside the IMU log's {first:.3}..{last:.3} s (after reference.time_offset_s = {} s)",
            reference_path.display(),
            t[0],
            t[t.len() - 1],
            r.time_offset_s
        );
    }
    let geodetic = r.position == "geodetic";
    let (p, geo): (Vec<Vec3<nav::Nav>>, Option<Vec<Geodetic>>) = if geodetic {
        let deg = std::f64::consts::PI / 180.0;
        let g: Vec<Geodetic> = rows
            .iter()
            .map(|(_, x)| Geodetic::new(x[1] * deg, x[2] * deg, x[3]))
            .collect();
        let frame = LocalFrame::new(g[0]);
        (g.iter().map(|q| frame.to_ned(q)).collect(), Some(g))
    } else {
        (
            rows.iter()
                .map(|(_, x)| Vec3::new(x[1], x[2], x[3]))
                .collect(),
            None,
        )
    };
    let mut col = 4;
    let v = match &r.velocity_columns {
        Some(_) => {
            let v = rows
                .iter()
                .map(|(_, x)| Vec3::new(x[col], x[col + 1], x[col + 2]))
                .collect();
            col += 3;
            v
        }
        None => derive::velocities(&p, &t),
    };
    let e: Vec<Euler> = match &r.attitude_columns {
        Some(_) => {
            let u = if r.attitude_unit.as_deref() == Some("deg") {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            rows.iter()
                .map(|(_, x)| Euler::new(x[col] * u, x[col + 1] * u, x[col + 2] * u))
                .collect()
        }
        None => derive::attitudes(derive_spec, &imu, &p, &t)?,
    };
    let gt = derive::poses(&t, &p, &v, &e, geo.as_deref());
    Ok(Imported { imu, gt, geodetic })
}
