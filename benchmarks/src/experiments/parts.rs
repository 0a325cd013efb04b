//! The five parts of the study. Each returns plain [`PartResults`]; a method that cannot run on
//! a trajectory (MoRPI finding no periodic peaks on an AUV mission, say) becomes a note, not a
//! failure of the study.

use super::reference::reference_curve;
use super::results::{Group, PartResults};
use super::study::Study;
use crate::data::simulated::simulate_records;
use crate::methods::floors::run_floors;
use crate::methods::networks::run_model;
use crate::registry::{Cells, MethodContext, Split};
use crate::vocabulary::evaluation::{track_of, Evaluation};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use pidr::{ModelKind, Variant};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Instant;

fn new_part(part: &str, title: &str, dataset: &str) -> PartResults {
    PartResults {
        part: part.into(),
        title: title.into(),
        dataset: dataset.into(),
        groups: Vec::new(),
        trainings: Vec::new(),
        truth_tracks: BTreeMap::new(),
        reference_curves: BTreeMap::new(),
        notes: Vec::new(),
        wall_s: 0.0,
        platform: None,
    }
}

/// Keeps a score, or records the failure in the group (a failed cell) and in the notes.
fn push(
    group: &mut Group,
    notes: &mut Vec<String>,
    method: &str,
    trajectory: &str,
    r: Result<Evaluation>,
) {
    if let Some(f) = group.record(method, trajectory, r) {
        notes.push(format!("{method} on {trajectory} failed: {}", f.reason));
    }
}

/// Fits the floors on `train` and scores them on every test record.
fn push_floors(
    group: &mut Group,
    notes: &mut Vec<String>,
    train: &[TrajectoryRecord],
    test: &[TrajectoryRecord],
) {
    let train_refs: Vec<&TrajectoryRecord> = train.iter().collect();
    for rec in test {
        for (name, r) in run_floors(&train_refs, rec) {
            push(group, notes, name, &rec.name, r);
        }
    }
}

fn add_tracks(part: &mut PartResults, recs: &[TrajectoryRecord]) {
    for r in recs {
        part.truth_tracks
            .entry(r.name.clone())
            .or_insert_with(|| track_of(&r.truth));
        if let Ok(c) = reference_curve(r) {
            part.reference_curves.entry(r.name.clone()).or_insert(c);
        }
    }
}

/// What the study's parts give a method of the registry: the profile's settings, and
/// networks trained through the study's cache (each training recorded once in the part).
struct StudyContext<'a> {
    study: &'a mut Study,
    part: &'a mut PartResults,
    models: Vec<(ModelKind, Arc<pidr::TrainedModel>)>,
}

impl MethodContext for StudyContext<'_> {
    fn baselines(&self) -> &baselines::BaselinesConfig {
        &self.study.profile.baselines
    }

    fn pidr_ekf(&self) -> &pidr::PidrEkfConfig {
        &self.study.profile.pidr_ekf
    }

    fn network(&mut self, kind: ModelKind, split: &Split) -> Result<Arc<pidr::TrainedModel>> {
        if let Some((_, m)) = self.models.iter().find(|(k, _)| *k == kind) {
            return Ok(m.clone());
        }
        let (name, config) = match kind {
            ModelKind::Pidr => (names::PIDR, self.study.profile.pidr.clone()),
            ModelKind::MorpiPinn => (names::MORPI_PINN, self.study.profile.morpi_pinn.clone()),
        };
        let label = format!("{name} {} [{}]", split.dataset, split.train_names());
        let (model, rec) = self.study.train(&label, kind, &config, split.train)?;
        self.part.trainings.push(rec);
        self.models.push((kind, model.clone()));
        Ok(model)
    }

    fn window(&mut self, split: &Split) -> Result<Arc<pidr::window::WindowModel>> {
        let label = format!(
            "{} {} [{}]",
            crate::registry::names::WINDOW_EKF,
            split.dataset,
            split.train_names()
        );
        let (model, rec) = self.study.train_window(&label, split.train)?;
        if !self.part.trainings.iter().any(|t| t.label == rec.label) {
            self.part.trainings.push(rec);
        }
        Ok(model)
    }
}

/// Runs the methods `methods` (registry ids, in registry order; the floors among them) of one
/// split and returns its group: built-in methods through their registry entries, the
/// profile's outside methods as commands. A method that fails on a trajectory is a failed
/// cell with a note; a training that fails stops the study.
#[allow(clippy::too_many_arguments)]
fn evaluate_methods(
    study: &mut Study,
    part: &mut PartResults,
    dataset: &str,
    group_name: &str,
    train: &[TrajectoryRecord],
    test: &[TrajectoryRecord],
    methods: &[String],
) -> Result<Group> {
    let mut g = Group::new(group_name, names_of(train), names_of(test));
    let split = Split {
        dataset,
        train,
        test,
    };
    let registry = study.profile.registry.clone();
    let mut ctx = StudyContext {
        study,
        part,
        models: Vec::new(),
    };
    for id in registry.with_floors(methods) {
        let entry = registry.get(&id)?;
        let cells = match entry.builtin {
            Some(m) => (m.run)(&mut ctx, &split)?,
            None => external_cells(ctx.study, &id, &split)?,
        };
        for (rec, r) in test.iter().zip(cells) {
            push(&mut g, &mut ctx.part.notes, &entry.display, &rec.name, r);
        }
    }
    Ok(g)
}

/// An outside method trained on the split (cached by the study) and run on every test
/// record; a failure (exit status, timeout, bad output) is a failed cell with the command's
/// stderr.
fn external_cells(study: &mut Study, id: &str, split: &Split) -> Cells {
    let Some(ext) = study.profile.externals.iter().find(|e| e.id == id).cloned() else {
        anyhow::bail!("no outside method {id} in the profile");
    };
    let model = study.external_model(&ext, split.train);
    let seed = study.seed;
    Ok(ext.cells(&model, split.test, seed, |name| {
        study.external_work(&format!("{}-{name}", ext.id))
    }))
}

/// The name of the ablation's group of floors.
pub const FLOORS_GROUP: &str = "floors";

fn names_of(recs: &[TrajectoryRecord]) -> Vec<String> {
    recs.iter().map(|r| r.name.clone()).collect()
}

fn split_records(
    study: &mut Study,
    dataset: &str,
    split: usize,
) -> Result<(String, Vec<TrajectoryRecord>, Vec<TrajectoryRecord>)> {
    let ds = sim::datasets::dataset(dataset)?;
    let s = ds
        .splits
        .get(split)
        .with_context(|| format!("dataset {dataset} has no split {split}"))?
        .clone();
    let train = study.records(dataset, &s.train)?;
    let test = study.records(dataset, &s.test)?;
    Ok((s.name, train, test))
}

/// The title of a part on `dataset`, naming the dataset when it is not the default one.
fn titled(title: &str, dataset: &str, default: &str) -> String {
    if dataset == default {
        title.to_string()
    } else {
        format!("{title}, on the {dataset} dataset")
    }
}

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

/// Unseen-path variants of the two robot sessions: other radius, speed, direction, start
/// heading, rest time and size, recorded by the held-out IMUs.
/// `suffix` picks the scenario variant (`""`, or [`sim::datasets::VIBRATION_SUFFIX`]) and
/// `tag` is appended to the trajectory names.
fn unseen_robot_records(run: u64, suffix: &str, tag: &str) -> Result<Vec<TrajectoryRecord>> {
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
