//! `pidr-bench import`: a vendor's IMU log and a reference log into the dataset layout
//! (`dataset.toml` over one run folder per recording) that `benchmark`, `train` and `navigate`
//! read.
//!
//! | module | job |
//! |---|---|
//! | [`map`] | the column map (`--map MAP.toml`): columns, units, axes, time alignment, preset |
//! | [`read`] | vendor CSV by column name (header found by the names, bad rows dropped and counted); time stamps to seconds (counter unwrapping) |
//! | [`packets`] | zero packets, lost packets (the packet counter's gaps), the longest gap |
//! | [`fixes`] | the reference's repeated fixes, and fixes outside the IMU log |
//! | [`statics`] | the static window: level, gyro bias, white-noise densities |
//! | [`align`] | the reference's clock offset from the data (`time_offset_s = "auto"`) |
//! | [`derive`](mod@derive) | GT velocity and attitude where the reference has positions only |
//! | [`kinematics`] | an angle wrapped, the yaw rate about the vertical, velocities by differencing (shared by `align` and `derive`) |
//! | [`figures`] | the IMU figures the filters use (static window over preset) |
//! | [`dataset`] | the imported recordings written as a dataset folder, its splits (leave one out), the line printed per recording |
//!
//! Order of work for one recording: the IMU log is read, its zero, bad and time-glitch packets
//! dropped and counted and its gaps checked; it is converted (time to seconds from its first
//! kept sample, accelerometer `g` times 9.80665 m/s^2, gyro `deg/s` to rad/s, sensor axes to
//! body forward-right-down by the map's rotation). The reference is read, its repeated fixes
//! reduced, a geodetic reference (degrees, metres) turned into NED metres from its first fix
//! (the geodetic columns kept, the run marked for the full Earth model). The offset is applied
//! (or found), fixes outside the IMU log clipped or trimmed; the static window before the
//! motion is found, its gyro bias removed from every sample (unless `imu.calibrate_gyro =
//! false`), and the GT velocity and attitude derived where the reference lacks them. Every
//! count goes into [`crate::dataset_dir::ImportFacts`].

pub mod align;
pub mod dataset;
pub mod derive;
pub mod figures;
pub mod fixes;
pub mod kinematics;
pub mod map;
pub mod packets;
pub mod read;
pub mod statics;

use crate::dataset_dir::{ImportFacts, ImuFiguresEntry};
use anyhow::{Context, Result};
use map::{time_scale, ImportMap, TimeOffset, STANDARD_GRAVITY};
use nav::{Euler, Geodetic, ImuSample, LocalFrame, PoseSample, Vec3};
use std::path::Path;

/// One imported recording: IMU samples (body FRD, SI, seconds from its first kept sample) and
/// the reference poses on the same clock, at the reference's own epochs.
#[derive(Debug, Clone)]
pub struct Imported {
    /// IMU samples (the static window's gyro bias removed, when calibrated).
    pub imu: Vec<ImuSample>,
    /// Reference poses (NED from the first reference position; geodetic when the reference
    /// was geodetic).
    pub gt: Vec<PoseSample>,
    /// Whether the reference was geodetic (full Earth model).
    pub geodetic: bool,
    /// What was found and done.
    pub facts: ImportFacts,
    /// The IMU figures, when the log has a static window or the map a preset.
    pub figures: Option<ImuFiguresEntry>,
    /// The reference's position noise from the map \[m\].
    pub reference_sigma_m: Option<f64>,
}

/// The IMU log read, cleaned and converted.
fn read_imu(
    map: &ImportMap,
    path: &Path,
    facts: &mut ImportFacts,
) -> Result<(Vec<ImuSample>, f64)> {
    let m = &map.imu;
    let mut names: Vec<&str> = vec![m.time_column.as_str()];
    names.extend(m.accel_columns.iter().map(String::as_str));
    names.extend(m.gyro_columns.iter().map(String::as_str));
    if let Some(p) = &m.packet_column {
        names.push(p.as_str());
    }
    let cols = read::columns(path, m.skip_lines, &names)?;
    facts.bad_packets_dropped = cols.dropped.len();
    let mut dropped_lines: Vec<u64> = cols.dropped.iter().map(|d| d.0).collect();
    let (rows, zero) = packets::drop_zero(cols.rows);
    facts.zero_packets_dropped = zero.len();
    dropped_lines.extend(&zero);
    let raw: Vec<(u64, f64)> = rows.iter().map(|(l, r)| (*l, r[0])).collect();
    let (times, glitches) = read::times(
        path,
        &raw,
        time_scale("imu.time_unit", &m.time_unit)?,
        m.time_wrap,
    )?;
    facts.time_glitch_packets_dropped = glitches.len();
    dropped_lines.extend(glitches.iter().map(|&i| rows[i].0));
    let rows: Vec<(u64, Vec<f64>)> = rows
        .into_iter()
        .enumerate()
        .filter(|(i, _)| glitches.binary_search(i).is_err())
        .map(|(_, r)| r)
        .collect();
    dropped_lines.sort_unstable();
    dropped_lines.truncate(20);
    facts.dropped_lines = dropped_lines;
    let gaps = packets::gaps(path, &rows, &times, m.packet_wrap, m.max_gap_s)?;
    facts.lost_packets = gaps.lost;
    facts.longest_gap_packets = gaps.longest_packets;
    facts.longest_gap_s = gaps.longest_s;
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
    let axes = m.signed_axes()?;
    let body = |s: &[f64]| {
        Vec3::new(
            axes[0].1 * s[axes[0].0],
            axes[1].1 * s[axes[1].0],
            axes[2].1 * s[axes[2].0],
        )
    };
    let imu = rows
        .iter()
        .zip(&times)
        .map(|((_, r), t)| ImuSample {
            t: t - t0,
            f_b: body(&r[1..4]) * accel,
            w_b: body(&r[4..7]) * gyro,
        })
        .collect();
    Ok((imu, t0))
}

/// The reference's columns after its repeated fixes are reduced: (times on its own clock in
/// seconds, rows).
fn read_reference(
    map: &ImportMap,
    path: &Path,
    facts: &mut ImportFacts,
) -> Result<(Vec<f64>, Vec<Vec<f64>>)> {
    let r = &map.reference;
    let mut names: Vec<&str> = vec![r.time_column.as_str()];
    names.extend(r.position_columns.iter().map(String::as_str));
    if let Some(v) = &r.velocity_columns {
        names.extend(v.iter().map(String::as_str));
    }
    if let Some(a) = &r.attitude_columns {
        names.extend(a.iter().map(String::as_str));
    }
    let cols = read::columns(path, r.skip_lines, &names)?;
    let (rows, repeats) = fixes::drop_repeats(cols.rows);
    facts.reference_repeats_dropped = repeats;
    let raw: Vec<(u64, f64)> = rows.iter().map(|(l, x)| (*l, x[0])).collect();
    let (t, glitches) = read::times(
        path,
        &raw,
        time_scale("reference.time_unit", &r.time_unit)?,
        None,
    )?;
    facts.reference_bad_rows_dropped = cols.dropped.len() + glitches.len();
    let rows: Vec<Vec<f64>> = rows
        .into_iter()
        .enumerate()
        .filter(|(i, _)| glitches.binary_search(i).is_err())
        .map(|(_, r)| r.1)
        .collect();
    Ok((t, rows))
}

/// Imports one recording with `map`; `offset` is the map's `time_offset_s` or the command
/// line's for this recording.
///
/// # Errors
/// A file that does not read (file, line and column named), a gap in the IMU log longer than
/// `imu.max_gap_s`, an ambiguous alignment, a reference outside the IMU log, or a derivation
/// that cannot be made (named).
pub fn import(
    map: &ImportMap,
    offset: TimeOffset,
    imu_path: &Path,
    reference_path: &Path,
) -> Result<Imported> {
    let mut facts = ImportFacts {
        imu_log: imu_path.display().to_string(),
        reference_log: reference_path.display().to_string(),
        ..ImportFacts::default()
    };
    let (mut imu, t0) = read_imu(map, imu_path, &mut facts)?;
    let (t_raw, rows) = read_reference(map, reference_path, &mut facts)?;
    let r = &map.reference;
    let geodetic = r.position == "geodetic";
    let (p_all, geo_all): (Vec<Vec3<nav::Nav>>, Option<Vec<Geodetic>>) = if geodetic {
        let deg = std::f64::consts::PI / 180.0;
        let g: Vec<Geodetic> = rows
            .iter()
            .map(|x| Geodetic::new(x[1] * deg, x[2] * deg, x[3]))
            .collect();
        let frame = LocalFrame::new(g[0]);
        (g.iter().map(|q| frame.to_ned(q)).collect(), Some(g))
    } else {
        (
            rows.iter().map(|x| Vec3::new(x[1], x[2], x[3])).collect(),
            None,
        )
    };
    // the reference's own clock, relative to the IMU's first kept sample
    let t_rel: Vec<f64> = t_raw.iter().map(|x| x - t0).collect();
    let imu_t: Vec<f64> = imu.iter().map(|s| s.t).collect();
    let moving_speed = map.derive.moving_speed_mps;
    let offset_s = match offset {
        TimeOffset::Seconds(x) => {
            facts.time_offset_source = "map".into();
            x
        }
        TimeOffset::Auto => {
            // level and bias of the first quiet stretch: enough for the yaw rate's axis
            let pre = statics::find(&map.statics, &imu, None);
            let (level, bias) = match &pre {
                Some(w) => (w.level(), w.w_mean),
                None => (derive::level_of(&imu), [0.0; 3]),
            };
            let rate = kinematics::vertical_rate(&imu, level.0, level.1, bias);
            let a = align::find_offset(&map.align, moving_speed, &imu_t, &rate, &t_rel, &p_all)
                .with_context(|| {
                    format!(
                        "{}: reference.time_offset_s = \"auto\"",
                        reference_path.display()
                    )
                })?;
            facts.time_offset_source = "auto".into();
            facts.time_offset_correlation = Some(a.correlation);
            facts.time_offset_runner_up_s = a.runner_up.map(|x| x.0);
            facts.time_offset_runner_up_correlation = a.runner_up.map(|x| x.1);
            a.offset_s
        }
    };
    facts.time_offset_s = offset_s;
    let t_all: Vec<f64> = t_rel.iter().map(|x| x + offset_s).collect();
    let period = (imu_t[imu_t.len() - 1] - imu_t[0]) / (imu_t.len() - 1).max(1) as f64;
    let keep = fixes::inside_log(
        reference_path,
        &t_all,
        imu_t[0],
        imu_t[imu_t.len() - 1],
        period,
        offset_s,
    )?;
    facts.reference_fixes_clipped = keep.clipped;
    facts.reference_fixes_trimmed = keep.trimmed;
    let idx = keep.indices;
    let t: Vec<f64> = idx.iter().map(|&j| t_all[j]).collect();
    facts.reference_start_s = t[0];
    let p: Vec<Vec3<nav::Nav>> = idx.iter().map(|&j| p_all[j]).collect();
    let geo: Option<Vec<Geodetic>> = geo_all.map(|g| idx.iter().map(|&j| g[j]).collect());
    let rows: Vec<&Vec<f64>> = idx.iter().map(|&j| &rows[j]).collect();
    let mut col = 4;
    let (v, v_from) = match &r.velocity_columns {
        Some(_) => {
            let v = rows
                .iter()
                .map(|x| Vec3::new(x[col], x[col + 1], x[col + 2]))
                .collect();
            col += 3;
            (v, "velocity from the reference's columns")
        }
        None => (
            kinematics::velocities(&p, &t),
            "velocity by central differences of the positions",
        ),
    };
    // the static window before the motion, its gyro bias removed
    let window = statics::find(
        &map.statics,
        &imu,
        derive::motion_start(&v, &t, moving_speed),
    );
    if let Some(w) = &window {
        facts.static_window_s = Some(w.t_s);
        if map.imu.calibrate_gyro {
            let b = Vec3::<nav::Body>::new(w.w_mean[0], w.w_mean[1], w.w_mean[2]);
            for s in &mut imu {
                s.w_b -= b;
            }
            facts.gyro_bias_removed_deg_per_s = Some(w.w_mean.map(f64::to_degrees));
        }
    }
    let (e, e_from): (Vec<Euler>, String) = match &r.attitude_columns {
        Some(_) => {
            let u = if r.attitude_unit.as_deref() == Some("deg") {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            (
                rows.iter()
                    .map(|x| Euler::new(x[col] * u, x[col + 1] * u, x[col + 2] * u))
                    .collect(),
                "attitude from the reference's columns".into(),
            )
        }
        None => {
            let (level, level_from) = match &window {
                Some(w) => (
                    w.level(),
                    format!("roll and pitch from the static window {:.1}..{:.1} s", w.t_s[0], w.t_s[1]),
                ),
                None => (
                    derive::level_of(&imu),
                    "roll and pitch from the mean specific force of the whole log (no static window)".into(),
                ),
            };
            let a = derive::attitudes(&map.derive, level, &imu, &p, &v, &t).with_context(|| {
                format!("deriving the GT attitude of {}", reference_path.display())
            })?;
            facts.roll_deg = Some(level.0.to_degrees());
            facts.pitch_deg = Some(level.1.to_degrees());
            facts.initial_yaw_deg = Some(a.initial_yaw.to_degrees());
            (
                a.euler,
                format!(
                    "{level_from}; initial yaw from the speed-weighted circular mean of course minus gyro heading over the first {} m of motion above {} m/s ({} epochs, agreement {:.3}); then the course while moving (no sideslip), the gyro while slow",
                    map.derive.yaw_distance_m, moving_speed, a.heading_epochs, a.heading_agreement
                ),
            )
        }
    };
    facts.gt_derived = format!("positions from the reference; {v_from}; {e_from}");
    let figures = figures::figures(map, window.as_ref())?;
    let gt = derive::poses(&t, &p, &v, &e, geo.as_deref());
    Ok(Imported {
        imu,
        gt,
        geodetic,
        facts,
        figures,
        reference_sigma_m: map.reference.position_sigma_m,
    })
}
