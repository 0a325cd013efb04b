//! Part `consistency`: the Monte Carlo consistency test (`experiments::consistency`) of every
//! filter of the profile's tables, on the robot's paper protocol and unseen paths (with and
//! without vibration) and the AUV's Set-1.
//!
//! The networks are trained once, on the study run's training trajectories (the same
//! trainings as the other parts); the test trajectories are simulated M times, as Monte Carlo
//! runs `--run`, `--run` + 1, ... (each run its own IMU errors, GT noise and environment:
//! water current and speed variation), and every filter runs on each. The test is of the
//! filter given its network: the network's error on a run is part of what the filter's
//! covariance has to account for.

use super::common::{split_records, StudyContext};
use super::protocols::{unseen_robot_records, VIB_ROBOT_GROUP, VIB_UNSEEN_GROUP};
use crate::data::simulated::load_trajectories;
use crate::experiments::consistency::{
    common_epochs, common_nees, pool, test_epochs, McConsistency, McSeries, MonteCarlo,
    BAND_PROBABILITY, POOLED,
};
use crate::experiments::results::PartResults;
use crate::experiments::study::Study;
use crate::registry::{MethodContext, MethodInfo, Split};
use crate::vocabulary::evaluation::Evaluation;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{Context, Result};
use rayon::prelude::*;
use sim::datasets::Platform;
use std::sync::Arc;
use std::time::Instant;

/// The networks a filter asked for in the first run, handed out again in the others (the
/// same trained models, without the study's mutable cache, so runs go side by side).
#[derive(Clone)]
struct Frozen {
    baselines: baselines::BaselinesConfig,
    pidr_ekf: pidr::PidrEkfConfig,
    networks: Vec<(pidr::ModelKind, Arc<pidr::TrainedModel>)>,
    window: Option<Arc<pidr::window::WindowModel>>,
}

impl MethodContext for Frozen {
    fn baselines(&self) -> &baselines::BaselinesConfig {
        &self.baselines
    }
    fn pidr_ekf(&self) -> &pidr::PidrEkfConfig {
        &self.pidr_ekf
    }
    fn network(&mut self, kind: pidr::ModelKind, _: &Split) -> Result<Arc<pidr::TrainedModel>> {
        self.networks
            .iter()
            .find(|(k, _)| *k == kind)
            .map(|(_, m)| m.clone())
            .with_context(|| format!("no {kind:?} network trained in the first run"))
    }
    fn window(&mut self, _: &Split) -> Result<Arc<pidr::window::WindowModel>> {
        self.window
            .clone()
            .context("no windowed network trained in the first run")
    }
}

/// The study's context, keeping every model it hands out in `frozen`.
struct Recording<'a, 'b> {
    inner: &'a mut StudyContext<'b>,
    frozen: &'a mut Frozen,
}

impl MethodContext for Recording<'_, '_> {
    fn baselines(&self) -> &baselines::BaselinesConfig {
        self.inner.baselines()
    }
    fn pidr_ekf(&self) -> &pidr::PidrEkfConfig {
        self.inner.pidr_ekf()
    }
    fn network(&mut self, kind: pidr::ModelKind, split: &Split) -> Result<Arc<pidr::TrainedModel>> {
        let m = self.inner.network(kind, split)?;
        if !self.frozen.networks.iter().any(|(k, _)| *k == kind) {
            self.frozen.networks.push((kind, m.clone()));
        }
        Ok(m)
    }
    fn window(&mut self, split: &Split) -> Result<Arc<pidr::window::WindowModel>> {
        let m = self.inner.window(split)?;
        self.frozen.window = Some(m.clone());
        Ok(m)
    }
}

/// One protocol: its name, dataset (for the trainings' labels), training records, the test
/// records of Monte Carlo run `run`, and those of the study's own run where the study has
/// simulated them already.
struct Protocol {
    name: String,
    dataset: String,
    platform: Platform,
    train: Vec<TrajectoryRecord>,
    test: Box<dyn Fn(u64) -> Result<Vec<TrajectoryRecord>> + Sync>,
    first: Option<Vec<TrajectoryRecord>>,
}

/// The test records `names` of built-in dataset `dataset` in run `run`, in that order.
fn dataset_test(
    dataset: String,
    names: Vec<String>,
) -> impl Fn(u64) -> Result<Vec<TrajectoryRecord>> + Sync {
    move |run| {
        let mut d = load_trajectories(&dataset, run, Some(&names))?;
        names
            .iter()
            .map(|n| d.remove(n).with_context(|| format!("{dataset} has no {n}")))
            .collect()
    }
}

fn protocols(study: &mut Study) -> Result<Vec<Protocol>> {
    let robot = study.profile.datasets.robot.clone();
    let auv = study.profile.datasets.auv.clone();
    let vib = sim::datasets::VIBRATION_SUFFIX;
    let robot_vib = format!("rosbot{vib}");
    let mut out = Vec::new();
    let (_, rtrain, rtest) = split_records(study, &robot, 0)?;
    let (_, vtrain, vtest) = split_records(study, &robot_vib, 0)?;
    let (_, atrain, atest) = split_records(study, &auv, 0)?;
    let names = |r: &[TrajectoryRecord]| r.iter().map(|r| r.name.clone()).collect::<Vec<_>>();
    out.push(Protocol {
        name: "robot: paper protocol (same motion, other IMU)".into(),
        dataset: robot.clone(),
        platform: Platform::Robot,
        test: Box::new(dataset_test(robot.clone(), names(&rtest))),
        train: rtrain.clone(),
        first: Some(rtest),
    });
    out.push(Protocol {
        name: "robot: unseen path".into(),
        dataset: robot,
        platform: Platform::Robot,
        test: Box::new(|run| unseen_robot_records(run, "", "")),
        train: rtrain,
        first: None,
    });
    out.push(Protocol {
        name: VIB_ROBOT_GROUP.into(),
        dataset: robot_vib.clone(),
        platform: Platform::Robot,
        test: Box::new(dataset_test(robot_vib.clone(), names(&vtest))),
        train: vtrain.clone(),
        first: Some(vtest),
    });
    out.push(Protocol {
        name: VIB_UNSEEN_GROUP.into(),
        dataset: robot_vib,
        platform: Platform::Robot,
        test: Box::new(move |run| unseen_robot_records(run, vib, " vibration")),
        train: vtrain,
        first: None,
    });
    out.push(Protocol {
        name: "AUV: paper split (unseen missions), Set-1".into(),
        dataset: auv.clone(),
        platform: Platform::Auv,
        test: Box::new(dataset_test(auv, names(&atest))),
        train: atrain,
        first: Some(atest),
    });
    Ok(out)
}

/// The filters of `platform`'s tables (methods with a covariance), in registry order.
fn filters(study: &Study, platform: Platform) -> Vec<&'static MethodInfo> {
    let registry = &study.profile.registry;
    study
        .profile
        .methods(platform)
        .iter()
        .filter_map(|id| registry.get(id).ok()?.builtin)
        .filter(|m| m.covariance)
        .collect()
}

/// The Monte Carlo consistency test of every filter.
///
/// # Errors
/// Simulation or training failures (a filter failing on a run is a failed run of its row).
pub fn consistency(study: &mut Study) -> Result<PartResults> {
    let start = Instant::now();
    let settings = study.profile.consistency;
    let mut part = super::common::new_part(
        "consistency",
        &format!(
            "Filter consistency: the Monte Carlo test over {} runs",
            settings.runs
        ),
        "rosbot, rosbot-vib, auv",
    );
    let mut rows = Vec::new();
    for mut protocol in protocols(study)? {
        let methods = filters(study, protocol.platform);
        if methods.is_empty() {
            continue;
        }
        eprintln!(
            "consistency: {} ({} filters, {} runs)",
            protocol.name,
            methods.len(),
            settings.runs
        );
        // the first run through the study's context: the networks are trained (or reused)
        let first = match protocol.first.take() {
            Some(f) => f,
            None => (protocol.test)(study.run)?,
        };
        let mut frozen = Frozen {
            baselines: study.profile.baselines,
            pidr_ekf: study.profile.pidr_ekf,
            networks: Vec::new(),
            window: None,
        };
        let split = Split {
            dataset: &protocol.dataset,
            train: &protocol.train,
            test: &first,
        };
        let mut first_cells = Vec::new();
        {
            let mut ctx = StudyContext::new(study, &mut part);
            let mut rec = Recording {
                inner: &mut ctx,
                frozen: &mut frozen,
            };
            for m in &methods {
                first_cells.push(per_trajectory((m.run)(&mut rec, &split), &first));
            }
        }
        let others: Vec<Vec<Vec<Result<Evaluation>>>> = (1..settings.runs as u64)
            .into_par_iter()
            .map(|k| -> Result<Vec<Vec<Result<Evaluation>>>> {
                let test = (protocol.test)(study.run + k)?;
                let split = Split {
                    dataset: &protocol.dataset,
                    train: &protocol.train,
                    test: &test,
                };
                let mut ctx = frozen.clone();
                Ok(methods
                    .iter()
                    .map(|m| per_trajectory((m.run)(&mut ctx, &split), &test))
                    .collect())
            })
            .collect::<Result<_>>()?;
        for (mi, m) in methods.iter().enumerate() {
            // runs[k][trajectory]
            let runs: Vec<&Vec<Result<Evaluation>>> = std::iter::once(&first_cells[mi])
                .chain(others.iter().map(|o| &o[mi]))
                .collect();
            rows.extend(rows_of(
                &protocol.name,
                m.display,
                &first,
                &runs,
                study.run,
                settings.settle_s,
            ));
        }
    }
    part.monte_carlo = Some(MonteCarlo {
        runs: settings.runs,
        first_run: study.run,
        settle_s: settings.settle_s,
        probability: BAND_PROBABILITY,
        rows,
    });
    part.wall_s = start.elapsed().as_secs_f64();
    Ok(part)
}

/// A method's cells of one run, one per test trajectory: a failure of the whole split (the
/// NHC fit on the training runs diverging, say) is a failed run of every trajectory's row,
/// with its reason, and the other runs go on.
fn per_trajectory(
    cells: Result<Vec<Result<Evaluation>>>,
    test: &[TrajectoryRecord],
) -> Vec<Result<Evaluation>> {
    match cells {
        Ok(c) => c,
        Err(e) => test.iter().map(|_| Err(anyhow::anyhow!("{e:#}"))).collect(),
    }
}

/// A filter's statistics the test averages: the position NEES (3 dof) and the NIS of its
/// updates (its own dof).
#[derive(Clone, Copy)]
enum Stat {
    Nees,
    Nis,
}

impl Stat {
    const BOTH: [Stat; 2] = [Stat::Nees, Stat::Nis];

    fn name(self) -> &'static str {
        match self {
            Stat::Nees => "NEES",
            Stat::Nis => "NIS",
        }
    }

    /// The (t, value) series of one run, and the dof of one value (`None`: the filter
    /// reported no such statistic).
    fn of(self, e: &Evaluation) -> Option<(Vec<[f64; 2]>, usize)> {
        let c = e.consistency.as_ref()?;
        match self {
            Stat::Nees => Some((c.nees_series(), 3)),
            Stat::Nis => c.nis.as_ref().map(|s| (c.nis_series.clone(), s.dof)),
        }
    }
}

/// Epochs matched over the runs (time since the start, every run's value), for pooling.
type Matched = Vec<(f64, Vec<f64>)>;

/// The test of `stat` over the runs `ok` of one trajectory, with its matched epochs and dof;
/// `None` where the filter reports no such statistic.
fn test_stat(
    ok: &[&Evaluation],
    stat: Stat,
    t0: f64,
    settle_s: f64,
) -> Option<Result<(Matched, usize, McSeries)>> {
    let dof = ok.iter().find_map(|e| stat.of(e))?.1;
    let series: Vec<Vec<[f64; 2]>> = ok
        .iter()
        .map(|e| stat.of(e).map_or_else(Vec::new, |(s, _)| s))
        .collect();
    Some(common_epochs(&series, t0).and_then(|m| {
        let s = test_epochs(&m, dof, settle_s)?;
        Ok((m, dof, s))
    }))
}

/// Sets `stat`'s test in `row`.
fn set(row: &mut McConsistency, stat: Stat, s: McSeries) {
    match stat {
        Stat::Nees => row.nees = Some(s),
        Stat::Nis => row.nis = Some(s),
    }
}

/// The rows of one filter on one protocol: one per trajectory, then the pooled one.
fn rows_of(
    protocol: &str,
    method: &str,
    first: &[TrajectoryRecord],
    runs: &[&Vec<Result<Evaluation>>],
    first_run: u64,
    settle_s: f64,
) -> Vec<McConsistency> {
    let row = |trajectory: &str, runs: usize, failed: Vec<String>, prmse_m: f64| McConsistency {
        protocol: protocol.into(),
        method: method.into(),
        trajectory: trajectory.into(),
        runs,
        failed,
        prmse_m,
        nees: None,
        nis: None,
        nees_common: None,
        note: None,
    };
    let mut rows = Vec::new();
    // per statistic: every trajectory's matched epochs (all runs succeeded), and the dof
    let mut pooled: [(Vec<Matched>, Option<usize>); 2] = Default::default();
    // every trajectory's common NEES (all runs succeeded)
    let mut pooled_common: Vec<f64> = Vec::new();
    for (j, rec) in first.iter().enumerate() {
        let t0 = rec.imu.first().map_or(0.0, |s| s.t);
        let mut failed = Vec::new();
        let mut ok: Vec<&Evaluation> = Vec::new();
        for (k, cells) in runs.iter().enumerate() {
            match cells.get(j) {
                Some(Ok(e)) => ok.push(e),
                Some(Err(e)) => {
                    failed.push(format!("run {}: {}", first_run + k as u64, e.root_cause()))
                }
                None => failed.push(format!("run {}: no result", first_run + k as u64)),
            }
        }
        // 0 where no run succeeded (the row's `runs` says so; the table shows "-")
        let prmse = ok.iter().map(|e| e.prmse_m).sum::<f64>() / ok.len().max(1) as f64;
        let mut r = row(&rec.name, ok.len(), failed, prmse);
        let mut notes = Vec::new();
        if ok.len() >= 2 {
            for (stat, pool_of) in Stat::BOTH.into_iter().zip(pooled.iter_mut()) {
                match test_stat(&ok, stat, t0, settle_s) {
                    None => {}
                    Some(Ok((matched, dof, s))) => {
                        if ok.len() == runs.len() {
                            pool_of.0.push(matched);
                        }
                        pool_of.1 = Some(dof);
                        set(&mut r, stat, s);
                    }
                    Some(Err(e)) => notes.push(format!("{}: {e:#}", stat.name())),
                }
            }
            let checks: Vec<&[crate::vocabulary::evaluation::PositionAt]> = ok
                .iter()
                .filter_map(|e| e.consistency.as_ref())
                .map(|c| c.position_checks.as_slice())
                .collect();
            if checks.len() == ok.len() && r.nees.is_some() {
                match common_nees(&checks, t0, settle_s) {
                    Ok(c) => {
                        r.nees_common = c;
                        if let (Some(c), true) = (c, ok.len() == runs.len()) {
                            pooled_common.push(c);
                        }
                    }
                    Err(e) => notes.push(format!("common NEES: {e:#}")),
                }
            }
        } else {
            notes.push(format!(
                "{} of {} runs succeeded: nothing to average",
                ok.len(),
                runs.len()
            ));
        }
        r.note = (!notes.is_empty()).then(|| notes.join("; "));
        rows.push(r);
    }
    if first.len() > 1 {
        let prmse = rows.iter().map(|r| r.prmse_m).sum::<f64>() / rows.len() as f64;
        // a trajectory without a successful run has no PRMSE to pool
        let scored = rows.iter().all(|r| r.runs > 0);
        let mut r = row(
            POOLED,
            if scored { runs.len() } else { 0 },
            Vec::new(),
            prmse,
        );
        let mut notes = Vec::new();
        if !scored {
            notes.push("a trajectory had no successful run: no pooled PRMSE".to_string());
        }
        for (stat, (matched, dof)) in Stat::BOTH.into_iter().zip(&pooled) {
            let Some(dof) = *dof else { continue };
            if matched.len() < first.len() {
                notes.push(format!(
                    "{} not pooled: a trajectory had failed runs",
                    stat.name()
                ));
                continue;
            }
            match pool(matched, 1e-3).and_then(|p| test_epochs(&p, dof, settle_s)) {
                Ok(s) => set(&mut r, stat, s),
                Err(e) => notes.push(format!("{} not pooled: {e:#}", stat.name())),
            }
        }
        if pooled_common.len() == first.len() {
            r.nees_common = Some(pooled_common.iter().sum::<f64>() / first.len() as f64);
        }
        r.note = (!notes.is_empty()).then(|| notes.join("; "));
        rows.push(r);
    }
    rows
}
