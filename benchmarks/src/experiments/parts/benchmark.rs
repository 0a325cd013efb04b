//! A dataset folder benchmarked (`pidr-bench benchmark`): the chosen methods trained or fitted
//! on the training records, scored on the test records beside the floors.

use super::common::{evaluate_methods, new_part};
use crate::experiments::reference::reference_curve;
use crate::experiments::results::PartResults;
use crate::experiments::study::Study;
use crate::vocabulary::evaluation::track_of;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::Result;
use std::time::Instant;
/// A dataset folder benchmarked: the chosen methods trained or fitted on `train`, scored on
/// `test` beside the floors (part `benchmark`). Without `methods`, those of the profile's
/// tables for the platform (by default EKF-NHC on robot data only, as in the study).
///
/// # Errors
/// An unknown method id (the message lists them), training failures.
pub fn benchmark(
    study: &mut Study,
    label: &str,
    platform: sim::datasets::Platform,
    split: &str,
    train: &[TrajectoryRecord],
    test: &[TrajectoryRecord],
    methods: &[String],
) -> Result<PartResults> {
    let start = Instant::now();
    let methods = if methods.is_empty() {
        study.profile.methods(platform).to_vec()
    } else {
        study.profile.registry.check_ids(methods, "--methods")?;
        study.profile.registry.with_floors(methods)
    };
    let robot = platform == sim::datasets::Platform::Robot;
    let mut part = new_part("benchmark", &format!("Benchmark of {label}"), label);
    part.platform = Some(if robot { "robot" } else { "auv" }.to_string());
    for r in test {
        part.truth_tracks
            .entry(r.name.clone())
            .or_insert_with(|| track_of(&r.truth));
        if r.drift != baselines::drift::DriftInputs::default() {
            if let Ok(c) = reference_curve(r) {
                part.reference_curves.entry(r.name.clone()).or_insert(c);
            }
        }
    }
    let g = evaluate_methods(study, &mut part, label, split, train, test, &methods)?;
    part.groups.push(g);
    part.wall_s = start.elapsed().as_secs_f64();
    Ok(part)
}
