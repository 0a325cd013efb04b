//! The imported recordings as a dataset folder: one run folder per recording (`imu-imu.csv`,
//! `gt.csv`), `dataset.toml` with each recording's IMU figures and import facts, the splits
//! (the given one and, with three recordings or more, one leave-one-out split per recording),
//! and the line `import` prints per recording.

use super::Imported;
use crate::dataset_dir::{DatasetFile, SplitEntry, TrajectoryEntry, DATASET_FILE};
use anyhow::{Context, Result};
use std::path::Path;

/// The IMU name of an imported recording (its file is `imu-imu.csv`).
pub const IMU_NAME: &str = "imu";

/// Writes `recordings` (name, imported log) as dataset `name` of `platform` into `staging`
/// (the map `map` named in its description); the lines to print, one per recording.
///
/// # Errors
/// An unknown platform, I/O.
pub fn write_dataset(
    staging: &Path,
    recordings: &[(String, &Imported)],
    name: &str,
    platform: &str,
    map: &Path,
    train: Vec<String>,
    test: Vec<String>,
) -> Result<Vec<String>> {
    let names: Vec<String> = recordings.iter().map(|r| r.0.clone()).collect();
    let mut entries = Vec::new();
    let mut lines = Vec::new();
    for (name, rec) in recordings {
        let rec = *rec;
        let folder = staging.join(name);
        std::fs::create_dir_all(&folder)
            .with_context(|| format!("creating {}", folder.display()))?;
        sim::io::write_imu(&folder.join(format!("imu-{IMU_NAME}.csv")), &rec.imu)?;
        sim::io::write_poses(&folder.join("gt.csv"), &rec.gt, rec.geodetic)?;
        let t: Vec<f64> = rec.imu.iter().map(|s| s.t).collect();
        let g: Vec<f64> = rec.gt.iter().map(|p| p.t).collect();
        entries.push(TrajectoryEntry {
            name: name.clone(),
            dir: name.clone(),
            scenario: "imported".into(),
            scenario_seed: 0,
            imu: IMU_NAME.into(),
            imu_file: format!("{name}/imu-{IMU_NAME}.csv"),
            lever_arm_m: [0.0; 3],
            mounting_deg: [0.0; 3],
            imu_rate_hz: rate_of(&t),
            gt_rate_hz: rate_of(&g),
            duration_s: t.last().copied().unwrap_or(0.0),
            earth_model: if rec.geodetic { "full" } else { "flat" }.into(),
            imu_figures: rec.figures.clone(),
            import: Some(rec.facts.clone()),
            reference_sigma_m: rec.reference_sigma_m,
            current: None,
        });
        lines.push(summary(name, rec));
    }
    let file = DatasetFile {
        name: name.into(),
        platform: platform.into(),
        description: format!(
            "imported by `pidr-bench import` with the map {}",
            map.display()
        ),
        run: 0,
        trajectories: entries,
        splits: splits(&names, train, test),
    };
    file.platform()?;
    sim::io::atomic::write_file(
        &staging.join(DATASET_FILE),
        toml::to_string(&file)
            .context("serialising dataset.toml")?
            .as_bytes(),
    )?;
    Ok(lines)
}

/// The split of `--train`/`--test` (named `imported`), and with three recordings or more one
/// leave-one-out split per recording (`loo-NAME`: trained on all the others, scored on it), for
/// `benchmark --split`. Recordings of one run (several IMUs) are not grouped: leave them out
/// together by a split of your own.
pub fn splits(names: &[String], train: Vec<String>, test: Vec<String>) -> Vec<SplitEntry> {
    let mut out = vec![SplitEntry {
        name: "imported".into(),
        train,
        test,
    }];
    if names.len() >= 3 {
        for n in names {
            out.push(SplitEntry {
                name: format!("loo-{n}"),
                train: names.iter().filter(|x| *x != n).cloned().collect(),
                test: vec![n.clone()],
            });
        }
    }
    out
}

/// The median sample interval's rate \[Hz\].
fn rate_of(t: &[f64]) -> f64 {
    let mut dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    dt.sort_by(f64::total_cmp);
    dt.get(dt.len() / 2).map_or(0.0, |d| 1.0 / d)
}

/// The line `import` prints for one recording: what was dropped, the offset, the static window, the
/// derived heading.
pub fn summary(name: &str, rec: &Imported) -> String {
    let f = &rec.facts;
    let mut parts = vec![format!(
        "offset {:+.3} s ({}{})",
        f.time_offset_s,
        f.time_offset_source,
        f.time_offset_correlation
            .map_or(String::new(), |r| format!(", r = {r:.3}"))
    )];
    let dropped = f.zero_packets_dropped + f.bad_packets_dropped + f.time_glitch_packets_dropped;
    if dropped > 0 {
        parts.push(format!(
            "{dropped} IMU packet(s) dropped ({} zero, {} not finite, {} time glitch)",
            f.zero_packets_dropped, f.bad_packets_dropped, f.time_glitch_packets_dropped
        ));
    }
    if f.lost_packets > 0 {
        parts.push(format!(
            "{} packet(s) lost (longest gap {} packets)",
            f.lost_packets, f.longest_gap_packets
        ));
    }
    if f.reference_repeats_dropped + f.reference_fixes_trimmed + f.reference_fixes_clipped > 0 {
        parts.push(format!(
            "reference: {} repeated fix(es) dropped, {} fix(es) outside the log trimmed, {} clipped",
            f.reference_repeats_dropped, f.reference_fixes_trimmed, f.reference_fixes_clipped
        ));
    }
    match f.static_window_s {
        Some([a, b]) => parts.push(format!("static window {a:.1}..{b:.1} s")),
        None => parts.push("no static window".into()),
    }
    if let Some(y) = f.initial_yaw_deg {
        parts.push(format!("initial yaw {y:.1} deg"));
    }
    if rec.figures.is_none() {
        parts.push("no IMU figures (set imu.preset in the map)".into());
    }
    format!("{name}: {}", parts.join("; "))
}
