//! The two main tables: the mobile robot (train R1, R4; test R2, R3, R5, R6) and the AUV
//! Set-1 (train T1-T3, T5-T8; test T10, T11, T13), every method of the profile's table.

use super::common::{add_tracks, evaluate_methods, new_part, split_records, titled};
use crate::experiments::results::PartResults;
use crate::experiments::study::Study;
use anyhow::Result;
use std::time::Instant;

/// One main table (part `part_name`): the primary split of `dataset`, every method.
fn main_part(
    study: &mut Study,
    part_name: &str,
    dataset: &str,
    title: &str,
) -> Result<PartResults> {
    let start = Instant::now();
    let mut part = new_part(part_name, title, dataset);
    let (name, train, test) = split_records(study, dataset, 0)?;
    add_tracks(&mut part, &test);
    let methods = study
        .profile
        .methods(sim::datasets::dataset(dataset)?.platform)
        .to_vec();
    let g = evaluate_methods(study, &mut part, dataset, &name, &train, &test, &methods)?;
    part.groups.push(g);
    part.wall_s = start.elapsed().as_secs_f64();
    Ok(part)
}

/// The mobile-robot table: train R1, R4; test R2, R3, R5, R6.
///
/// # Errors
/// Simulation or training failures.
pub fn rosbot(study: &mut Study) -> Result<PartResults> {
    let ds = study.profile.datasets.robot.clone();
    let title = titled(
        "Mobile robot (ROSbot stand-in), paper protocol",
        &ds,
        "rosbot",
    );
    main_part(study, "rosbot", &ds, &title)
}

/// The AUV Set-1 table: train T1-T3, T5-T8; test T10, T11, T13.
///
/// # Errors
/// Simulation or training failures.
pub fn auv(study: &mut Study) -> Result<PartResults> {
    let ds = study.profile.datasets.auv.clone();
    let title = titled("AUV (Snapir stand-in), Set-1", &ds, "auv");
    main_part(study, "auv", &ds, &title)
}
