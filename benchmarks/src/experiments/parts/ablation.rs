//! The ablation on AUV Set-1: one PiDR training per loss variant, scored on T10, T11, T13
//! beside the floors.

use super::common::{names_of, new_part, push, push_floors, split_records, titled};
use crate::experiments::results::{Group, PartResults};
use crate::experiments::study::Study;
use crate::methods::networks::run_model;
use anyhow::Result;
use pidr::{ModelKind, Variant};
use std::time::Instant;

/// The name of the ablation's group of floors.
pub const FLOORS_GROUP: &str = "floors";

/// Display names of the ablation variants, as in the paper's table.
pub fn variant_label(v: Variant) -> &'static str {
    match v {
        Variant::Pidr => "PiDR",
        Variant::FixedWeights => "Fixed-weight (lambda=1)",
        Variant::PositionLossOnly => "Position loss-only",
        Variant::Collocation700 => "PiDR (700 collocation pts)",
        Variant::DataOnly => "Data-only",
        Variant::PhysicsOnly => "Physics-only",
        Variant::VelocityOrientationOnly => "Vel. & orient. loss-only",
        Variant::TimeOnly => "Control: time only (input t)",
        Variant::NoTime => "Control: no time (inputs f, w)",
    }
}

/// The ablation on AUV Set-1: one training per variant, MATE on T10, T11, T13.
///
/// # Errors
/// Simulation or training failures.
pub fn ablation(study: &mut Study) -> Result<PartResults> {
    let start = Instant::now();
    let ds = study.profile.datasets.auv.clone();
    let title = titled("Ablation on AUV Set-1 (no EKF)", &ds, "auv");
    let mut part = new_part("ablation", &title, &ds);
    let (_, train, test) = split_records(study, &ds, 0)?;
    for v in Variant::ALL {
        let cfg = study.profile.pidr_variant(v)?;
        let label = if v == Variant::Pidr {
            format!(
                "PiDR {ds} [{}]",
                train
                    .iter()
                    .map(|r| r.name.as_str())
                    .collect::<Vec<_>>()
                    .join(",")
            )
        } else {
            format!("{} {ds}", variant_label(v))
        };
        let (model, rec) = study.train(&label, ModelKind::Pidr, &cfg, &train)?;
        part.trainings.push(rec);
        let mut g = Group::new(variant_label(v), names_of(&train), names_of(&test));
        for r in &test {
            push(
                &mut g,
                &mut part.notes,
                variant_label(v),
                &r.name,
                run_model(&model, variant_label(v), r),
            );
        }
        part.groups.push(g);
    }
    let mut floors = Group::new(FLOORS_GROUP, names_of(&train), names_of(&test));
    push_floors(&mut floors, &mut part.notes, &train, &test);
    part.groups.push(floors);
    part.wall_s = start.elapsed().as_secs_f64();
    Ok(part)
}
