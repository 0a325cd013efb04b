//! Cross-validation Sets 1-3 on the AUV: PiDR and PiDR-EKF, and the windowed network's EKF
//! when the profile's AUV methods include it.

use super::common::{add_tracks, names_of, new_part, push, push_floors, split_records, titled};
use crate::experiments::results::{Group, PartResults};
use crate::experiments::study::Study;
use crate::methods::networks::run_model;
use crate::vocabulary::names;
use anyhow::Result;
use pidr::ModelKind;
use std::time::Instant;
/// Cross-validation Sets 1-3 on the AUV: PiDR and PiDR-EKF, and `pidr-window-ekf` when the
/// profile's AUV methods include it.
///
/// # Errors
/// Simulation or training failures.
pub fn crossval(study: &mut Study) -> Result<PartResults> {
    let start = Instant::now();
    let ds = study.profile.datasets.auv.clone();
    let title = titled("AUV cross-validation, Sets 1-3", &ds, "auv");
    let mut part = new_part("crossval", &title, &ds);
    let n = sim::datasets::dataset(&ds)?.splits.len();
    for split in 0..n.min(3) {
        let (name, train, test) = split_records(study, &ds, split)?;
        add_tracks(&mut part, &test);
        let label = format!(
            "PiDR {ds} [{}]",
            train
                .iter()
                .map(|r| r.name.as_str())
                .collect::<Vec<_>>()
                .join(",")
        );
        let pc = study.profile.pidr.clone();
        let (model, rec) = study.train(&label, ModelKind::Pidr, &pc, &train)?;
        part.trainings.push(rec);
        let mut g = Group::new(name, names_of(&train), names_of(&test));
        push_floors(&mut g, &mut part.notes, &train, &test);
        let noise = crate::methods::pidr_ekf::pidr_ekf_noise(&model, &train);
        for r in &test {
            push(
                &mut g,
                &mut part.notes,
                names::PIDR,
                &r.name,
                run_model(&model, names::PIDR, r),
            );
            push(
                &mut g,
                &mut part.notes,
                names::PIDR_EKF,
                &r.name,
                crate::methods::pidr_ekf::run_pidr_ekf(&model, &study.profile.pidr_ekf, &noise, r),
            );
        }
        // the windowed method where the profile runs it on the AUV: the question the Sets
        // ask (does it hold on other missions?) is the one it was built for
        let window_id = crate::registry::names::WINDOW_EKF_ID;
        if study.profile.auv_methods.iter().any(|m| m == window_id) {
            let label = format!(
                "{} {ds} [{}]",
                names::WINDOW_EKF,
                names_of(&train).join(",")
            );
            let (wm, rec) = study.train_window(&label, &train)?;
            part.trainings.push(rec);
            let section = study.profile.pidr_ekf;
            let nhc = crate::methods::window_ekf::nhc_of(&study.profile.baselines);
            for r in &test {
                push(
                    &mut g,
                    &mut part.notes,
                    names::WINDOW_EKF,
                    &r.name,
                    crate::methods::window_ekf::run_window_ekf(&wm, &section, nhc, r),
                );
            }
        }
        part.groups.push(g);
    }
    part.wall_s = start.elapsed().as_secs_f64();
    Ok(part)
}
