//! The study's sweeps: Monte Carlo runs of the study's experiments over a parameter grid, on
//! top of the generic engine in [`crate::sweep`] (`pidr-bench sweep` is the command line).
//!
//! Bases: every built-in dataset (`rosbot`, `rosbot-reruns`, `auv`, `auv-template`).
//! Grid parameters (all optional): `error_scale` (every IMU error magnitude times this, the
//! IMU grade), `noise_scale` (white-noise densities only), `vibration_scale` (every vibration
//! amplitude, lines and broadband, of a `-vib` base), `current_mps` (the water current's
//! magnitude fixed to this value; its direction and slow variation drawn per run as the
//! dataset does, a current added with the defaults where the dataset has none), `gt_rate_hz`, `collocation_points`,
//! `lambda_data`, `lambda_phys`, `train_size` (first k training trajectories of the primary
//! split), `max_epochs`, `inputs` (what the networks see: `all`, `time_only`, `no_time`, the
//! ablation's controls). Methods: every id of the registry ([`crate::registry::BUILTIN`]: the
//! floors, the baselines, the learned methods) and the ids of the profile's outside methods
//! (`[[external]]`, see [`crate::methods::external`]). Each run simulates the base dataset with its own
//! seed, trains what it needs and scores every method on the primary split's test trajectories;
//! rows are the test-set means of `prmse_m`, `mate_m`, `fde_m`, `tde_pct`.

use super::profile::Profile;
use crate::data::simulated::simulate_records;
use crate::registry::{MethodContext, Split};
use crate::sweep::{ParamKind, ResultRow, RunPoint, SweepSchema};
use crate::vocabulary::evaluation::Evaluation;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{bail, Context, Result};
use pidr::ModelKind;
use std::sync::Arc;

/// The parameter schema of study sweeps.
pub fn schema() -> SweepSchema {
    SweepSchema::new(
        &sim::datasets::dataset_names(),
        &crate::registry::builtin_ids(),
    )
    .with_param("error_scale", ParamKind::float(0.0, 100.0))
    .with_param("current_mps", ParamKind::float(0.0, 5.0))
    .with_param("noise_scale", ParamKind::float(0.0, 100.0))
    .with_param("vibration_scale", ParamKind::float(0.0, 100.0))
    .with_param("gt_rate_hz", ParamKind::float(0.01, 120.0))
    .with_param("collocation_points", ParamKind::int(0, 100_000))
    .with_param("lambda_data", ParamKind::float(0.0, 1000.0))
    .with_param("lambda_phys", ParamKind::float(0.0, 1000.0))
    .with_param("train_size", ParamKind::int(1, 7))
    .with_param("max_epochs", ParamKind::int(1, 1_000_000))
    .with_param(
        "inputs",
        ParamKind::choice(&["all", "time_only", "no_time"]),
    )
}

/// Simulates the base dataset for one run point: the primary split's training and test
/// records with the point's IMU and GT parameters applied.
///
/// # Errors
/// Unknown dataset or a scenario that no longer validates after the change (named).
pub fn run_records(
    base: &str,
    run: &RunPoint,
) -> Result<(Vec<TrajectoryRecord>, Vec<TrajectoryRecord>)> {
    let ds = sim::datasets::dataset(base)?;
    let split = ds.splits.first().context("dataset has no split")?;
    let mut train_names = split.train.clone();
    if let Some(k) = run.int_param("train_size")? {
        train_names.truncate(k.max(1) as usize);
    }
    let wanted: Vec<&String> = train_names.iter().chain(split.test.iter()).collect();
    let plane = crate::vocabulary::record::plane_of(base);
    let mut by_scenario: std::collections::BTreeMap<String, Vec<(String, String)>> =
        Default::default();
    for name in wanted {
        let t = ds
            .trajectory(name)
            .with_context(|| format!("no trajectory {name}"))?;
        by_scenario
            .entry(t.scenario.clone())
            .or_default()
            .push((t.name.clone(), t.imu.clone()));
    }
    let mut records = Vec::new();
    for (scen, list) in by_scenario {
        let scenario = modified_scenario(&scen, run)?;
        records.extend(simulate_records(&scenario, run.seed, plane, &list)?);
    }
    let pick = |names: &[String]| -> Result<Vec<TrajectoryRecord>> {
        names
            .iter()
            .map(|n| {
                records
                    .iter()
                    .find(|r| &r.name == n)
                    .cloned()
                    .with_context(|| format!("no record {n}"))
            })
            .collect()
    };
    Ok((pick(&train_names)?, pick(&split.test)?))
}

fn modified_scenario(name: &str, run: &RunPoint) -> Result<sim::Scenario> {
    let scenario = sim::datasets::scenario(name)?;
    let mut spec = scenario.resolved_spec().clone();
    if let Some(rate) = run.f64_param("gt_rate_hz")? {
        spec.ground_truth.rate_hz = rate;
    }
    if let Some(c) = run.f64_param("current_mps")? {
        // the magnitude fixed, the direction and slow variation as the dataset draws them
        let current = spec.current.get_or_insert_with(Default::default);
        current.speed_mps = [c, c];
    }
    if let Some(s) = run.f64_param("noise_scale")? {
        for imu in &mut spec.imus {
            imu.noise_scale *= s;
        }
    }
    if let Some(s) = run.f64_param("vibration_scale")? {
        let Some(v) = spec.vibration.as_mut() else {
            bail!(
                "vibration_scale: scenario {name} has no [vibration]; use a base with vibration ({})",
                sim::datasets::dataset_names()
                    .into_iter()
                    .filter(|n| n.ends_with(sim::datasets::VIBRATION_SUFFIX))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        };
        *v = v.resolved();
        v.broadband_sigma_mps2 = v.broadband_sigma_mps2.map(|b| b * s);
        for line in v.harmonics.iter_mut().flatten() {
            line.accel_mps2 *= s;
            line.gyro_radps *= s;
        }
    }
    if let Some(s) = run.f64_param("error_scale")? {
        for imu in &mut spec.imus {
            imu.error_scale *= s;
        }
    }
    Ok(sim::Scenario::from_spec(
        &spec,
        &format!("<{name} for sweep run {}>", run.index),
    )?)
}

fn pidr_config(base: &pidr::PidrConfig, run: &RunPoint) -> Result<pidr::PidrConfig> {
    let mut spec = base.to_spec();
    if let Some(n) = run.int_param("collocation_points")? {
        spec.loss.collocation_points = Some(n as usize);
    }
    if let Some(x) = run.f64_param("lambda_data")? {
        spec.loss.lambda_data = Some(x);
    }
    if let Some(x) = run.f64_param("lambda_phys")? {
        spec.loss.lambda_phys = Some(x);
    }
    if let Some(e) = run.int_param("max_epochs")? {
        spec.training.max_epochs = Some(e as usize);
    }
    if let Some(i) = run.str_param("inputs")? {
        spec.network.inputs = Some(match i {
            "time_only" => pidr::InputSet::TimeOnly,
            "no_time" => pidr::InputSet::NoTime,
            _ => pidr::InputSet::All,
        });
    }
    spec.training.seed = Some(run.seed);
    Ok(spec.check()?)
}

/// The result rows of one method: the means over the test trajectories, and
/// `failed_trajectories`, the number of test trajectories the method could not navigate (a
/// MoRPI calibration without step peaks, an EKF that diverged). When any failed, the means are
/// left out (a mean over the survivors would flatter the method) and only the count is kept,
/// so the summary shows how often a method fails at each grid point instead of hiding it.
fn rows_of(method: &str, evals: &[Evaluation], failed: usize) -> Vec<ResultRow> {
    let mut rows = vec![ResultRow::new(method, "failed_trajectories", failed as f64)];
    if failed > 0 || evals.is_empty() {
        return rows;
    }
    rows.extend(crate::registry::METRICS.iter().map(|m| {
        let mean = evals.iter().map(m.of).sum::<f64>() / evals.len() as f64;
        ResultRow::new(method, m.id, mean)
    }));
    rows
}

/// The evaluations that succeeded and the number that failed.
fn split_failures(results: Vec<Result<Evaluation>>) -> (Vec<Evaluation>, usize) {
    let n = results.len();
    let evals: Vec<Evaluation> = results.into_iter().filter_map(Result::ok).collect();
    let failed = n - evals.len();
    (evals, failed)
}

/// What a sweep point gives a method of the registry: the profile's settings, and networks
/// trained with the point's settings and seed (one per kind, shared by PiDR and PiDR-EKF).
struct SweepContext<'a> {
    profile: &'a Profile,
    run: &'a RunPoint,
    models: Vec<(ModelKind, Arc<pidr::TrainedModel>)>,
    window: Option<Arc<pidr::window::WindowModel>>,
}

impl MethodContext for SweepContext<'_> {
    fn baselines(&self) -> &baselines::BaselinesConfig {
        &self.profile.baselines
    }

    fn pidr_ekf(&self) -> &pidr::PidrEkfConfig {
        &self.profile.pidr_ekf
    }

    fn network(&mut self, kind: ModelKind, split: &Split) -> Result<Arc<pidr::TrainedModel>> {
        if let Some((_, m)) = self.models.iter().find(|(k, _)| *k == kind) {
            return Ok(m.clone());
        }
        let base = match kind {
            ModelKind::Pidr => &self.profile.pidr,
            ModelKind::MorpiPinn => &self.profile.morpi_pinn,
        };
        let config = pidr_config(base, self.run)?;
        let data = split
            .train
            .iter()
            .map(|r| r.training_data())
            .collect::<Result<Vec<_>>>()?;
        let (model, _) = pidr::train(&config, kind, &data, |_| {})?;
        let model = Arc::new(model);
        self.models.push((kind, model.clone()));
        Ok(model)
    }

    fn window(&mut self, split: &Split) -> Result<Arc<pidr::window::WindowModel>> {
        if let Some(m) = &self.window {
            return Ok(m.clone());
        }
        let data = split
            .train
            .iter()
            .map(|r| r.training_data())
            .collect::<Result<Vec<_>>>()?;
        let config = self.profile.window.clone().with_seed(self.run.seed);
        let (model, _) = pidr::window::train_window(&config, &data, |_| {})?;
        let model = Arc::new(model);
        self.window = Some(model.clone());
        Ok(model)
    }
}

/// One sweep run: simulate, train what is needed, score every requested method.
///
/// # Errors
/// Any failure of the run, naming the run point.
pub fn run_point(base: &str, profile: &Profile, run: &RunPoint) -> Result<Vec<ResultRow>> {
    let (train, test) = run_records(base, run)?;
    let split = Split {
        dataset: base,
        train: &train,
        test: &test,
    };
    let mut ctx = SweepContext {
        profile,
        run,
        models: Vec::new(),
        window: None,
    };
    let mut rows = Vec::new();
    for m in &run.methods {
        let (evals, failed) = match profile.registry.get(m)?.builtin {
            Some(info) => split_failures((info.run)(&mut ctx, &split)?),
            // an outside method of the profile: trained and run in a scratch folder
            None => match profile.externals.iter().find(|e| &e.id == m) {
                Some(ext) => split_failures(run_external(ext, &train, &test, run.seed)),
                None => bail!("unknown method {m}"),
            },
        };
        rows.extend(rows_of(m, &evals, failed));
    }
    Ok(rows)
}

/// An outside method trained on `train` and run on every `test` record, in a scratch folder
/// removed afterwards; each trajectory's result (a failure kept, not raised).
fn run_external(
    ext: &crate::methods::external::External,
    train: &[TrajectoryRecord],
    test: &[TrajectoryRecord],
    seed: u64,
) -> Vec<Result<Evaluation>> {
    let root = match crate::methods::external::work_root() {
        Ok(r) => r,
        Err(e) => return test.iter().map(|_| Err(anyhow::anyhow!("{e:#}"))).collect(),
    };
    let model = root.join("model");
    let trained = ext.train(train, seed, &root, &model).map(|()| model);
    let mut k = 0;
    let out = ext.cells(&trained, test, seed, |_| {
        k += 1;
        Ok(root.join(format!("run-{k}")))
    });
    let _ = std::fs::remove_dir_all(&root);
    out
}

/// The sweep schema with the profile's outside methods added to the method list.
pub fn schema_with(profile: &Profile) -> SweepSchema {
    let base = schema();
    let mut s = SweepSchema::new(&base.bases, &profile.registry.ids());
    s.params = base.params;
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::SweepSpecFile;

    fn eval(prmse: f64) -> Evaluation {
        Evaluation {
            method: "MoRPI-A".into(),
            trajectory: "R2".into(),
            prmse_m: prmse,
            mate_m: 2.0 * prmse,
            fde_m: 3.0 * prmse,
            tde_pct: 4.0 * prmse,
            drift_pct: Some(5.0 * prmse),
            rte_m: Some(6.0 * prmse),
            rte_window_s: Some(60.0),
            path_length_m: 38.0,
            epochs: 10,
            ate: Vec::new(),
            track: Vec::new(),
            consistency: None,
        }
    }

    fn metric(rows: &[ResultRow], name: &str) -> Option<f64> {
        rows.iter().find(|r| r.metric == name).map(|r| r.value)
    }

    #[test]
    fn the_example_sweep_specs_are_valid() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps");
        let mut n = 0;
        for entry in std::fs::read_dir(&dir).expect("benchmarks/sweeps exists") {
            let path = entry.expect("readable").path();
            if path.extension().is_some_and(|e| e == "toml") {
                let file = SweepSpecFile::read(&path).expect("parses");
                let spec = file
                    .validate(&schema(), &path.display().to_string())
                    .expect("valid");
                assert!(spec.n_runs() > 0, "{}", path.display());
                n += 1;
            }
        }
        assert!(n >= 2, "found {n} example specs");
    }

    #[test]
    fn a_run_without_failures_reports_the_means_and_a_zero_count() {
        let rows = rows_of("morpi-a", &[eval(1.0), eval(3.0)], 0);
        assert_eq!(metric(&rows, "failed_trajectories"), Some(0.0));
        assert_eq!(metric(&rows, "prmse_m"), Some(2.0));
        assert_eq!(metric(&rows, "tde_pct"), Some(8.0));
    }

    #[test]
    fn a_failed_trajectory_is_counted_not_averaged_away() {
        let rows = rows_of("morpi-a", &[eval(1.0), eval(3.0)], 2);
        assert_eq!(metric(&rows, "failed_trajectories"), Some(2.0));
        assert_eq!(metric(&rows, "prmse_m"), None);
        let (ok, failed) = split_failures(vec![Ok(eval(1.0)), Err(anyhow::anyhow!("no peaks"))]);
        assert_eq!((ok.len(), failed), (1, 1));
    }
}
