//! Every method under the paper protocol, under the unseen-path protocol and on the dataset
//! variants (`rosbot-reruns`, `auv-template`, vibration), side by side; and PiDR with the test
//! trajectories exposed to its training (transductive, aided).

use super::common::{
    add_tracks, evaluate_methods, names_of, new_part, push, push_floors, split_records,
};
use crate::data::simulated::simulate_records;
use crate::experiments::results::{Group, PartResults};
use crate::experiments::study::Study;
use crate::methods::networks::run_model;
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use pidr::ModelKind;
use std::time::Instant;
/// Unseen-path variants of the two robot sessions: other radius, speed, direction, start
/// heading, rest time and size, recorded by the held-out IMUs.
/// `suffix` picks the scenario variant (`""`, or [`sim::datasets::VIBRATION_SUFFIX`]) and
/// `tag` is appended to the trajectory names.
pub(super) fn unseen_robot_records(
    run: u64,
    suffix: &str,
    tag: &str,
) -> Result<Vec<TrajectoryRecord>> {
    use sim::trajectory::TrajectorySpec;
    let mut out = Vec::new();
    for (scen, traj, imu) in [
        ("rosbot-circle", "U1 (circle, unseen)", "dot-b"),
        ("rosbot-rect", "U2 (rect, unseen)", "dot-c"),
    ] {
        let mut spec = sim::datasets::scenario_spec(&format!("{scen}{suffix}"))?;
        spec.name = format!("{scen}{suffix}-unseen");
        spec.seed += 1000;
        match &mut spec.trajectory {
            TrajectorySpec::Circle(c) => {
                c.radius_m = 2.2;
                c.speed_mps = 0.16;
                c.direction = sim::trajectory::Direction::Ccw;
                c.start_heading_deg = 60.0;
                c.start_still_s = 12.0;
            }
            TrajectorySpec::Rectangle(r) => {
                r.length_m = 5.0;
                r.width_m = 2.0;
                r.speed_mps = 0.11;
                r.start_heading_deg = -30.0;
                r.start_still_s = 8.0;
            }
            _ => {}
        }
        let scenario = sim::Scenario::from_spec(&spec, &format!("<unseen variant of {scen}>"))?;
        out.extend(simulate_records(
            &scenario,
            run,
            baselines::metrics::ErrorPlane::Horizontal,
            &[(format!("{traj}{tag}"), imu.to_string())],
        )?);
    }
    Ok(out)
}

/// AUV training missions re-recorded: the same motion (the study run's current and speed
/// draws), a fresh error and GT-noise draw (Monte Carlo run `run + 1000`), as the paper
/// protocol on the robot (same motion, other IMU).
fn same_motion_auv_records(
    study: &mut Study,
    train: &[TrajectoryRecord],
) -> Result<Vec<TrajectoryRecord>> {
    let ds = sim::datasets::dataset("auv")?;
    let mut out = Vec::new();
    for r in train.iter().take(3) {
        let t = ds
            .trajectory(&r.name)
            .with_context(|| format!("no AUV trajectory {}", r.name))?;
        let scenario = sim::datasets::scenario(&t.scenario)?;
        let recording = sim::simulate_recording(
            &scenario,
            study.run,
            study.run + 1000,
            sim::ImuStreams::Rates,
        )
        .with_context(|| format!("re-recording {}", scenario.name()))?;
        out.extend(crate::data::simulated::records_of(
            &recording,
            &scenario,
            baselines::metrics::ErrorPlane::Spatial,
            &[(format!("{} (re-recorded)", r.name), t.imu.clone())],
        )?);
    }
    Ok(out)
}

/// The protocols column of the robot's `rosbot-reruns` dataset.
pub const RERUNS_GROUP: &str = "robot: separate runs of the nominal paths (rosbot-reruns)";
/// The robot's paper protocol with vibration on.
pub const VIB_ROBOT_GROUP: &str = "robot: paper protocol, vibration (rosbot-vib)";
/// The robot's unseen paths with vibration on.
pub const VIB_UNSEEN_GROUP: &str = "robot: unseen path, vibration";
/// The AUV's paper split with vibration on.
pub const VIB_AUV_GROUP: &str = "AUV: unseen missions, vibration (auv-vib)";
/// The protocols column of the `auv-template` dataset.
pub const TEMPLATE_GROUP: &str = "AUV: one survey pattern flown 13 times (auv-template)";

/// Every method under the paper protocol, under the unseen-path protocol and on the dataset
/// variants (`rosbot-reruns`, `auv-template`), side by side.
///
/// # Errors
/// Simulation or training failures.
pub fn protocols(study: &mut Study) -> Result<PartResults> {
    let start = Instant::now();
    let mut part = new_part(
        "protocols",
        "Protocols and dataset variants",
        "rosbot, rosbot-reruns, auv, auv-template, rosbot-vib, auv-vib",
    );
    let (_, rtrain, rtest) = split_records(study, "rosbot", 0)?;
    let unseen = unseen_robot_records(study.run, "", "")?;
    let (_, atrain, atest) = split_records(study, "auv", 0)?;
    let same = same_motion_auv_records(study, &atrain)?;
    // the dataset variants: trajectory names carry the variant, so tracks and figures of the
    // same name in another column stay apart
    let tagged = |recs: Vec<TrajectoryRecord>, tag: &str| -> Vec<TrajectoryRecord> {
        recs.into_iter()
            .map(|mut r| {
                r.name = format!("{} ({tag})", r.name);
                r
            })
            .collect()
    };
    let (_, rr_train, rr_test) = split_records(study, "rosbot-reruns", 0)?;
    // (training names stay: R1 and R4 are the rosbot sessions, and their trainings are reused)
    let rr_test = tagged(rr_test, "re-run");
    let (_, tp_train, tp_test) = split_records(study, "auv-template", 0)?;
    let tp_test = tagged(tp_test, "template");
    // vibration on: the same splits with the platform's speed-dependent vibration sensed by
    // every IMU (sim::vibration), the one signal that tells a window of IMU data its speed on
    // a straight leg
    let vib = sim::datasets::VIBRATION_SUFFIX;
    let (_, rv_train, rv_test) = split_records(study, &format!("rosbot{vib}"), 0)?;
    let rv_test = tagged(rv_test, "vibration");
    let unseen_vib = unseen_robot_records(study.run, vib, " vibration")?;
    let (_, av_train, av_test) = split_records(study, &format!("auv{vib}"), 0)?;
    let av_test = tagged(av_test, "vibration");
    let (rosbot_vib, auv_vib) = (format!("rosbot{vib}"), format!("auv{vib}"));
    let groups = [
        (
            "rosbot",
            "robot: paper protocol (same motion, other IMU)",
            &rtrain,
            &rtest,
        ),
        ("rosbot-reruns", RERUNS_GROUP, &rr_train, &rr_test),
        ("rosbot", "robot: unseen path", &rtrain, &unseen),
        ("auv", "AUV: same missions re-recorded", &atrain, &same),
        ("auv", "AUV: paper split (unseen missions)", &atrain, &atest),
        ("auv-template", TEMPLATE_GROUP, &tp_train, &tp_test),
        (rosbot_vib.as_str(), VIB_ROBOT_GROUP, &rv_train, &rv_test),
        (
            rosbot_vib.as_str(),
            VIB_UNSEEN_GROUP,
            &rv_train,
            &unseen_vib,
        ),
        (auv_vib.as_str(), VIB_AUV_GROUP, &av_train, &av_test),
    ];
    for (dataset, name, train, test) in groups {
        add_tracks(&mut part, test);
        let methods = study
            .profile
            .methods(sim::datasets::dataset(dataset)?.platform)
            .to_vec();
        let g = evaluate_methods(study, &mut part, dataset, name, train, test, &methods)?;
        part.groups.push(g);
    }
    // what the paper's numbers would need: the test IMU as collocation points (transductive),
    // or the test GT in the training set (aided), on the protocols where PiDR has to generalise
    for (dataset, name, train, test) in [
        ("rosbot", "robot: unseen path", &rtrain, &unseen),
        ("auv", "AUV: paper split (unseen missions)", &atrain, &atest),
    ] {
        for mode in [Exposure::Transductive, Exposure::Aided] {
            let g = exposed_split(study, &mut part, dataset, name, train, test, mode)?;
            part.groups.push(g);
        }
    }
    part.wall_s = start.elapsed().as_secs_f64();
    Ok(part)
}

/// How much of the test trajectories a training may see.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exposure {
    /// The test IMU streams join the training as collocation points (no test GT): the paper's
    /// "collocation points from all trajectories" read literally.
    Transductive,
    /// The test trajectories join the training with their GT: the upper bound of recall.
    Aided,
}

impl Exposure {
    /// The suffix of the protocol's group name.
    pub fn label(&self) -> &'static str {
        match self {
            Self::Transductive => "transductive (test IMU as collocation points)",
            Self::Aided => "aided (test GT in training)",
        }
    }
}

/// PiDR trained on `train` plus what `mode` exposes of `test`, scored on `test` beside the
/// floors (fitted on `train` alone).
fn exposed_split(
    study: &mut Study,
    part: &mut PartResults,
    dataset: &str,
    name: &str,
    train: &[TrajectoryRecord],
    test: &[TrajectoryRecord],
    mode: Exposure,
) -> Result<Group> {
    let mut g = Group::new(
        format!("{name}, {}", mode.label()),
        names_of(train),
        names_of(test),
    );
    push_floors(&mut g, &mut part.notes, train, test);
    let mut set: Vec<TrajectoryRecord> = train.to_vec();
    for r in test {
        let mut seen = r.clone();
        if mode == Exposure::Transductive {
            seen.name = format!("{} (IMU only)", r.name);
            seen.gt.clear();
        }
        set.push(seen);
    }
    let label = format!(
        "PiDR {dataset} [{}] + test {}",
        g.train.join(","),
        match mode {
            Exposure::Transductive => "IMU",
            Exposure::Aided => "IMU and GT",
        }
    );
    let pc = study.profile.pidr.clone();
    let (model, rec) = study.train(&label, ModelKind::Pidr, &pc, &set)?;
    part.trainings.push(rec);
    for r in test {
        push(
            &mut g,
            &mut part.notes,
            names::PIDR,
            &r.name,
            run_model(&model, names::PIDR, r),
        );
    }
    Ok(g)
}
