//! `pidr-bench import`: vendor logs into a dataset folder (see [`crate::import`]).

use crate::cli::ImportArgs;
use crate::dataset_dir::{DatasetFile, SplitEntry, TrajectoryEntry, DATASET_FILE};
use crate::import::map::{ImportMap, TimeOffset};
use crate::output::{OutputDir, Reuse};
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};

/// The IMU name of an imported recording (its file is `imu-imu.csv`).
const IMU_NAME: &str = "imu";

/// One `--recording NAME=IMU.csv,REF.csv`.
fn parse_recording(s: &str) -> Result<(String, PathBuf, PathBuf)> {
    let (name, files) = s
        .split_once('=')
        .with_context(|| format!("--recording '{s}': expected NAME=IMU.csv,REFERENCE.csv"))?;
    let (imu, reference) = files
        .split_once(',')
        .with_context(|| format!("--recording '{s}': expected NAME=IMU.csv,REFERENCE.csv"))?;
    let ok = !name.is_empty()
        && name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c));
    if !ok {
        bail!("--recording '{s}': the name must be letters, digits, '-', '_' or '.'");
    }
    Ok((name.into(), PathBuf::from(imu), PathBuf::from(reference)))
}

/// The split of `--train`/`--test` (named `imported`), and with three recordings or more one
/// leave-one-out split per recording (`loo-NAME`: trained on all the others, scored on it), for
/// `benchmark --split`. Recordings of one run (several IMUs) are not grouped: leave them out
/// together by a split of your own.
fn splits(names: &[String], train: Vec<String>, test: Vec<String>) -> Vec<SplitEntry> {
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

/// One line per recording on stderr: what was dropped, the offset, the static window, the
/// derived heading.
fn report(name: &str, rec: &crate::import::Imported) {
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
    eprintln!("{name}: {}", parts.join("; "));
}

/// Runs `import`.
///
/// # Errors
/// A bad map or log (file, line and field named), a duplicate or unknown recording name in the
/// split, an output directory that is not ours; nothing partial is left.
pub fn run(args: ImportArgs) -> Result<()> {
    let map = ImportMap::load(&args.map)?;
    let recordings: Vec<(String, PathBuf, PathBuf)> = args
        .recording
        .iter()
        .map(|s| parse_recording(s))
        .collect::<Result<_>>()?;
    if recordings.is_empty() {
        bail!("no --recording NAME=IMU.csv,REFERENCE.csv given");
    }
    let names: Vec<String> = recordings.iter().map(|r| r.0.clone()).collect();
    for (i, n) in names.iter().enumerate() {
        if names[..i].contains(n) {
            bail!("--recording name '{n}' is used twice");
        }
    }
    let pick = |list: &[String], flag: &str| -> Result<Vec<String>> {
        if list.is_empty() {
            return Ok(names.clone());
        }
        for n in list {
            if !names.contains(n) {
                bail!(
                    "{flag} {n}: no such recording; recordings: {}",
                    names.join(", ")
                );
            }
        }
        Ok(list.to_vec())
    };
    let (train, test) = (pick(&args.train, "--train")?, pick(&args.test, "--test")?);
    let mut offsets: Vec<(String, TimeOffset)> = Vec::new();
    for o in &args.offset {
        let (n, v) = o
            .split_once('=')
            .with_context(|| format!("--offset '{o}': expected NAME=SECONDS or NAME=auto"))?;
        if !names.iter().any(|x| x == n) {
            bail!(
                "--offset {o}: no such recording; recordings: {}",
                names.join(", ")
            );
        }
        if offsets.iter().any(|(x, _)| x == n) {
            bail!("--offset: recording '{n}' is given twice");
        }
        let v = TimeOffset::parse(v).map_err(|e| anyhow::anyhow!("--offset {o}: {e}"))?;
        offsets.push((n.to_string(), v));
    }
    let offset_of = |n: &str| {
        offsets
            .iter()
            .find(|(x, _)| x == n)
            .map_or(map.reference.time_offset_s, |(_, v)| *v)
    };
    let mut inputs: Vec<&Path> = vec![&args.map];
    for (_, i, r) in &recordings {
        inputs.push(i);
        inputs.push(r);
    }
    // every log is read before anything is written
    let imported = recordings
        .iter()
        .map(|(n, i, r)| {
            crate::import::import(&map, offset_of(n), i, r)
                .with_context(|| format!("importing recording {n}"))
        })
        .collect::<Result<Vec<_>>>()?;
    let dir = OutputDir::claim(
        &args.out,
        "import",
        Reuse::Replace { force: args.force },
        &inputs,
    )?;
    let staging = dir.staging()?.to_path_buf();
    let mut entries = Vec::new();
    for ((name, _, _), rec) in recordings.iter().zip(&imported) {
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
        });
        report(name, rec);
    }
    let file = DatasetFile {
        name: args.name.clone(),
        platform: args.platform.clone(),
        description: format!(
            "imported by `pidr-bench import` with the map {}",
            args.map.display()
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
    let mut details = serde_json::Map::new();
    details.insert("map".into(), args.map.display().to_string().into());
    details.insert("recordings".into(), names.join(",").into());
    dir.commit(details)?;
    eprintln!(
        "imported {} recording(s) into {}",
        recordings.len(),
        args.out.display()
    );
    Ok(())
}
