//! What the parts share: a new part, a score kept or its failure noted, the floors of a
//! split, the truth tracks, the study's context for the registry's methods (networks trained
//! through the study's cache), every method of one split, and a dataset's split as records.

use crate::experiments::reference::reference_curve;
use crate::experiments::results::{Group, PartResults};
use crate::experiments::study::Study;
use crate::methods::floors::run_floors;
use crate::registry::{Cells, MethodContext, Split};
use crate::vocabulary::evaluation::{track_of, Evaluation};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use pidr::ModelKind;
use std::collections::BTreeMap;
use std::sync::Arc;

pub(super) fn new_part(part: &str, title: &str, dataset: &str) -> PartResults {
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
        monte_carlo: None,
    }
}

/// Keeps a score, or records the failure in the group (a failed cell) and in the notes.
pub(super) fn push(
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
pub(super) fn push_floors(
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

pub(super) fn add_tracks(part: &mut PartResults, recs: &[TrajectoryRecord]) {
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
pub(super) struct StudyContext<'a> {
    study: &'a mut Study,
    part: &'a mut PartResults,
    models: Vec<(ModelKind, Arc<pidr::TrainedModel>)>,
}

impl<'a> StudyContext<'a> {
    /// The context of `study`, recording trainings into `part`.
    pub(super) fn new(study: &'a mut Study, part: &'a mut PartResults) -> Self {
        Self {
            study,
            part,
            models: Vec::new(),
        }
    }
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
pub(super) fn evaluate_methods(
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
    let mut ctx = StudyContext::new(study, part);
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
pub(super) fn external_cells(study: &mut Study, id: &str, split: &Split) -> Cells {
    let Some(ext) = study.profile.externals.iter().find(|e| e.id == id).cloned() else {
        anyhow::bail!("no outside method {id} in the profile");
    };
    let model = study.external_model(&ext, split.train);
    let seed = study.seed;
    Ok(ext.cells(&model, split.test, seed, |name| {
        study.external_work(&format!("{}-{name}", ext.id))
    }))
}

pub(super) fn names_of(recs: &[TrajectoryRecord]) -> Vec<String> {
    recs.iter().map(|r| r.name.clone()).collect()
}

pub(super) fn split_records(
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
pub(super) fn titled(title: &str, dataset: &str, default: &str) -> String {
    if dataset == default {
        title.to_string()
    } else {
        format!("{title}, on the {dataset} dataset")
    }
}
