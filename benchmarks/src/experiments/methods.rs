//! Running every method of the study on one trajectory and scoring it with the paper's
//! metrics against the noise-free truth at the GT epochs.

use super::data::TrajectoryRecord;
use anyhow::{Context, Result};
use baselines::metrics::{evaluate_at_truth_epochs, TrajectoryMetrics};
use baselines::morpi::{Morpi, MorpiCalibration, TrainingRun};
use baselines::{Baseline, BaselinesConfig, Method};
use nav::{Navigator, PoseSample};
use serde::{Deserialize, Serialize};

/// Most points kept per plotted series (tracks and ATE curves are thinned to this).
pub const MAX_PLOT_POINTS: usize = 1500;

pub use crate::registry::names;

/// The score of one method on one trajectory, with thinned series for figures.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Evaluation {
    /// Method display name.
    pub method: String,
    /// Trajectory name.
    pub trajectory: String,
    /// PRMSE \[m\].
    pub prmse_m: f64,
    /// MATE \[m\].
    pub mate_m: f64,
    /// FDE \[m\].
    pub fde_m: f64,
    /// TDE = PRMSE / D * 100 [%].
    pub tde_pct: f64,
    /// Final drift FDE / D * 100 [%] (`baselines::metrics`); absent in results written before
    /// it existed.
    #[serde(default)]
    pub drift_pct: Option<f64>,
    /// RTE over windows of `rte_window_s` \[m\] (`baselines::metrics::relative_trajectory_error`);
    /// absent with fewer than two epochs and in results written before it existed.
    #[serde(default)]
    pub rte_m: Option<f64>,
    /// The RTE window \[s\] (RoNIN's 60 s, `baselines::metrics::RTE_WINDOW_S`).
    #[serde(default)]
    pub rte_window_s: Option<f64>,
    /// D \[m\].
    pub path_length_m: f64,
    /// Evaluated epochs.
    pub epochs: usize,
    /// (t \[s\], ATE \[m\]), thinned.
    pub ate: Vec<[f64; 2]>,
    /// (t \[s\], north, east, down \[m\]) of the estimate, thinned.
    pub track: Vec<[f64; 4]>,
    /// For filters: NEES against the truth and NIS of their updates.
    #[serde(default)]
    pub consistency: Option<FilterConsistency>,
}

/// Probability of the consistency intervals.
pub const CONSISTENCY_PROBABILITY: f64 = 0.95;

/// A NEES or NIS mean with its chi-square interval and verdict (see
/// `baselines::ekf::ConsistencySummary`).
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Statistic {
    /// Degrees of freedom of one value.
    pub dof: usize,
    /// Number of values.
    pub count: usize,
    /// Mean.
    pub mean: f64,
    /// Lower end of the 95 % interval of the mean under consistency.
    pub lo: f64,
    /// Upper end.
    pub hi: f64,
    /// Consistent, over-confident by a factor k, or under-confident by a factor k.
    pub verdict: String,
}

impl Statistic {
    /// From values of `dof` degrees of freedom; `None` without values.
    ///
    /// # Errors
    /// Non-finite values.
    pub fn of(values: &[f64], dof: usize) -> Result<Option<Self>> {
        Ok(
            baselines::ekf::ConsistencySummary::of(values, dof, CONSISTENCY_PROBABILITY)?.map(
                |s| Self {
                    dof,
                    count: s.count,
                    mean: s.mean,
                    lo: s.interval.0,
                    hi: s.interval.1,
                    verdict: s.verdict(),
                },
            ),
        )
    }
}

/// The consistency of one filter run.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct FilterConsistency {
    /// Position NEES (3 dof) against the noise-free truth at every reference epoch.
    pub nees_position: Option<Statistic>,
    /// NIS of the filter's updates (NHC: 2 dof; PiDR-EKF: its measurement dimension).
    pub nis: Option<Statistic>,
}

/// For each IMU epoch, the index of the reference epoch at the same time, if any.
pub fn reference_index(imu: &[nav::ImuSample], reference: &[PoseSample]) -> Vec<Option<usize>> {
    let mut out = vec![None; imu.len()];
    for (j, r) in reference.iter().enumerate() {
        let k = imu.partition_point(|s| s.t < r.t - 1e-9 * r.t.abs().max(1.0));
        if k < imu.len() && (imu[k].t - r.t).abs() <= 1e-9 * r.t.abs().max(1.0) {
            out[k] = Some(j);
        }
    }
    out
}

impl Evaluation {
    /// From metrics and the estimate.
    pub fn new(
        method: &str,
        trajectory: &str,
        m: &TrajectoryMetrics,
        estimate: &[PoseSample],
    ) -> Self {
        Self {
            method: method.into(),
            trajectory: trajectory.into(),
            prmse_m: m.prmse,
            mate_m: m.mate,
            fde_m: m.fde,
            tde_pct: m.tde_pct,
            drift_pct: Some(m.drift_pct),
            rte_m: m.rte,
            rte_window_s: Some(m.rte_window_s),
            path_length_m: m.path_length,
            epochs: m.series.len(),
            ate: thin(&m.series).into_iter().map(|(t, e)| [t, e]).collect(),
            track: track_of(estimate),
            consistency: None,
        }
    }
}

/// Every `k`-th element so that at most [`MAX_PLOT_POINTS`] remain (the last one is kept).
pub fn thin<T: Copy>(v: &[T]) -> Vec<T> {
    if v.len() <= MAX_PLOT_POINTS {
        return v.to_vec();
    }
    let k = v.len().div_ceil(MAX_PLOT_POINTS);
    let mut out: Vec<T> = v.iter().step_by(k).copied().collect();
    if !(v.len() - 1).is_multiple_of(k) {
        out.push(v[v.len() - 1]);
    }
    out
}

/// The thinned (t, n, e, d) track of a trajectory.
pub fn track_of(poses: &[PoseSample]) -> Vec<[f64; 4]> {
    thin(poses)
        .iter()
        .map(|p| [p.t, p.p_n.x(), p.p_n.y(), p.p_n.z()])
        .collect()
}

/// Checks a dense estimate (one pose per IMU epoch of `rec`) for blow-ups
/// ([`nav::plausibility::check_solution`]) and scores it at every reference epoch: every
/// method of the study and the sweeps is scored here, so none is scored unchecked.
///
/// # Errors
/// A blown-up estimate (naming the epoch), no overlap or non-finite errors.
pub fn score(method: &str, rec: &TrajectoryRecord, estimate: &[PoseSample]) -> Result<Evaluation> {
    nav::plausibility::check_solution(&rec.imu, &rec.initial(), estimate)
        .with_context(|| format!("{method} on {}", rec.name))?;
    let m = evaluate_at_truth_epochs(
        estimate,
        &rec.truth_at_gt,
        rec.plane,
        Some(rec.path_length_m),
    )
    .with_context(|| format!("evaluating {method} on {}", rec.name))?;
    Ok(Evaluation::new(method, &rec.name, &m, estimate))
}

/// The sensor's white-noise density of the axis MoRPI `method` segments, from a record's IMU
/// figures (`rec.drift`: the simulated IMU's, or an imported dataset's preset or static-window
/// estimate): the accelerometer's [m/s^2/sqrt(Hz)] for MoRPI-A, the gyro's [rad/s/sqrt(Hz)] for
/// MoRPI-G; `None` where the figure is 0 or absent (unknown: MoRPI then estimates it from the
/// run's quietest window, `baselines::morpi::noise`).
pub fn morpi_sensor_density(method: Method, drift: &baselines::drift::DriftInputs) -> Option<f64> {
    let d = match method {
        Method::MorpiA => drift.accel_noise_density,
        Method::MorpiG => drift.gyro_noise_density,
        _ => return None,
    };
    (d.is_finite() && d > 0.0).then_some(d)
}

/// Fits the MoRPI gain of `method` on training records (noise-free path lengths, as
/// [`MorpiCalibration::fit_with_lengths`] asks; each record's sensor noise from its IMU
/// figures, [`morpi_sensor_density`]).
///
/// # Errors
/// Calibration failures (no peaks, zero length).
pub fn calibrate_morpi(
    config: &BaselinesConfig,
    method: Method,
    training: &[&TrajectoryRecord],
) -> Result<MorpiCalibration> {
    let params = config
        .morpi_params(method)
        .with_context(|| format!("{method} is not a MoRPI method"))?;
    let runs: Vec<TrainingRun> = training
        .iter()
        .map(|r| TrainingRun {
            imu: &r.imu,
            path_length_m: r.path_length_m,
            noise_density: morpi_sensor_density(method, &r.drift),
        })
        .collect();
    Ok(MorpiCalibration::fit_with_lengths(&params, &runs)?)
}

/// Runs MoRPI `method` with gain `gain` on a record (its sensor noise from the record's IMU
/// figures, [`morpi_sensor_density`]) and scores it at every reference epoch: it moves along
/// each segment at the segment's mean velocity.
///
/// # Errors
/// Not a MoRPI method, an invalid gain, navigation or evaluation failures, naming the method
/// and trajectory.
pub fn run_morpi(
    config: &BaselinesConfig,
    method: Method,
    display: &str,
    gain: f64,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let params = config
        .morpi_params(method)
        .with_context(|| format!("{method} is not a MoRPI method"))?;
    let mut nav =
        Morpi::new(params, gain)?.with_sensor_density(morpi_sensor_density(method, &rec.drift));
    run_navigator(&mut nav, display, rec)
}

/// Runs a baseline on a record and scores it at every reference epoch (MoRPI with gain
/// `morpi_gain` goes through [`run_morpi`], with the record's sensor noise).
///
/// # Errors
/// Navigation or evaluation failures, naming the method and trajectory.
pub fn run_baseline(
    config: &BaselinesConfig,
    method: Method,
    display: &str,
    morpi_gain: Option<f64>,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    if let (Method::MorpiA | Method::MorpiG, Some(gain)) = (method, morpi_gain) {
        return run_morpi(config, method, display, gain, rec);
    }
    let mut nav: Baseline = config.baseline(method, morpi_gain)?;
    run_navigator(&mut nav, display, rec)
}

/// Runs EKF-NHC on a record, scores it, and measures its consistency: position NEES against
/// the noise-free truth at every reference epoch, NIS of its NHC updates.
///
/// # Errors
/// Navigation or evaluation failures, naming the trajectory.
pub fn run_ekf_nhc(config: &BaselinesConfig, rec: &TrajectoryRecord) -> Result<Evaluation> {
    // a recording's own IMU figures (an imported log) replace the configured noise and bias
    let params = match &rec.imu_figures {
        Some(f) => {
            let p = config.ekf_nhc();
            p.with_filter(f.match_filter(p.filter())?)
        }
        None => config.ekf_nhc(),
    };
    let mut filter = baselines::ekf::EkfNhc::new(params);
    let index = reference_index(&rec.imu, &rec.truth_at_gt);
    let mut nees = Vec::new();
    let est = filter
        .run_observed(&rec.imu, &rec.initial(), |k, ekf| {
            if let Some(j) = index[k] {
                nees.push(ekf.nees_position(&rec.truth_at_gt[j])?);
            }
            Ok(())
        })
        .with_context(|| format!("{} on {}", names::EKF_NHC, rec.name))?;
    let mut e = score(names::EKF_NHC, rec, &est)?;
    e.consistency = Some(FilterConsistency {
        nees_position: Statistic::of(&nees, 3)?,
        nis: Statistic::of(filter.nhc_nis(), 2)?,
    });
    Ok(e)
}

/// Runs any navigator on a record (blow-up checked) and scores it.
///
/// # Errors
/// Navigation or evaluation failures, naming the method and trajectory.
pub fn run_navigator(
    nav: &mut dyn Navigator,
    display: &str,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let est = nav
        .navigate(&rec.imu, &rec.initial())
        .with_context(|| format!("{display} on {}", rec.name))?;
    score(display, rec, &est)
}

/// The floor `floor` (the display name of a floor of [`crate::registry::BUILTIN`]) fitted on `train` (their GT only) and scored
/// on `rec`.
///
/// # Errors
/// An unknown floor name, a fit without training GT, or the scoring's failures.
pub fn run_floor(
    floor: &str,
    train: &[&TrajectoryRecord],
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    use baselines::floors::{MotionPrior, StayAtStart, TrainMean};
    let gts: Vec<&[PoseSample]> = train.iter().map(|r| r.gt.as_slice()).collect();
    match floor {
        names::STAY_AT_START => run_navigator(&mut StayAtStart, floor, rec),
        names::TRAIN_MEAN => run_navigator(&mut TrainMean::fit(&gts)?, floor, rec),
        names::MOTION_PRIOR => run_navigator(&mut MotionPrior::fit(&gts)?, floor, rec),
        other => anyhow::bail!(
            "unknown floor {other}; floors: {}",
            crate::registry::floor_names().join(", ")
        ),
    }
}

/// Every floor fitted on `train` and scored on `rec`, in registry order.
pub fn run_floors(
    train: &[&TrajectoryRecord],
    rec: &TrajectoryRecord,
) -> Vec<(&'static str, Result<Evaluation>)> {
    crate::registry::floor_names()
        .into_iter()
        .map(|f| (f, run_floor(f, train, rec)))
        .collect()
}

/// Runs a trained network on a record and scores it.
///
/// # Errors
/// Inference or evaluation failures.
pub fn run_model(
    model: &pidr::TrainedModel,
    display: &str,
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let est = model
        .predict(&rec.imu)
        .with_context(|| format!("{display} on {}", rec.name))?;
    score(display, rec, &est)
}

// ---------------------------------------------------------------------------------------
// The registry's entry points of the baselines and floors (see `crate::registry`).

use crate::registry::{Cells, MethodContext, NavigateInput, Split};

/// A baseline without fitted parameters on every test record.
fn baseline_cells(ctx: &dyn MethodContext, split: &Split, method: Method, display: &str) -> Cells {
    let cfg = *ctx.baselines();
    Ok(split
        .test
        .iter()
        .map(|r| run_baseline(&cfg, method, display, None, r))
        .collect())
}

/// MoRPI: the gain fitted on the training records, then every test record (a failed
/// calibration fails every cell, naming the training set).
fn morpi_cells(ctx: &dyn MethodContext, split: &Split, method: Method, display: &str) -> Cells {
    let cfg = *ctx.baselines();
    let refs: Vec<&TrajectoryRecord> = split.train.iter().collect();
    let gain = calibrate_morpi(&cfg, method, &refs).map(|c| c.gain);
    let train: Vec<&str> = split.train.iter().map(|r| r.name.as_str()).collect();
    Ok(split
        .test
        .iter()
        .map(|r| match &gain {
            Ok(k) => run_morpi(&cfg, method, display, *k, r),
            Err(e) => Err(anyhow::anyhow!("{e:#}"))
                .with_context(|| format!("calibration on {}", train.join(", "))),
        })
        .collect())
}

/// Registry entry of `ins-2d`.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_ins_2d(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    baseline_cells(ctx, split, Method::Ins2d, names::INS_2D)
}

/// Registry entry of `ins-3d`.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_ins_3d(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    baseline_cells(ctx, split, Method::Ins3d, names::INS_3D)
}

/// Registry entry of `morpi-a`.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_morpi_a(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    morpi_cells(ctx, split, Method::MorpiA, names::MORPI_A)
}

/// Registry entry of `morpi-g`.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_morpi_g(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    morpi_cells(ctx, split, Method::MorpiG, names::MORPI_G)
}

/// Registry entry of `ekf-nhc` (with its consistency).
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_ekf_nhc_split(ctx: &mut dyn MethodContext, split: &Split) -> Cells {
    let cfg = *ctx.baselines();
    Ok(split.test.iter().map(|r| run_ekf_nhc(&cfg, r)).collect())
}

fn floor_cells(split: &Split, floor: &str) -> Cells {
    let refs: Vec<&TrajectoryRecord> = split.train.iter().collect();
    Ok(split
        .test
        .iter()
        .map(|r| run_floor(floor, &refs, r))
        .collect())
}

/// Registry entry of `stay-at-start`.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_stay_at_start(_: &mut dyn MethodContext, split: &Split) -> Cells {
    floor_cells(split, names::STAY_AT_START)
}

/// Registry entry of `train-mean`.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_train_mean(_: &mut dyn MethodContext, split: &Split) -> Cells {
    floor_cells(split, names::TRAIN_MEAN)
}

/// Registry entry of `motion-prior`.
///
/// # Errors
/// None at this level: every record's failure is its cell.
pub fn run_motion_prior(_: &mut dyn MethodContext, split: &Split) -> Cells {
    floor_cells(split, names::MOTION_PRIOR)
}

/// `navigate` with a baseline: the `--config` file is a baselines config (the method's
/// `[<id>]` table), `--model` the MoRPI gain from `train`.
///
/// # Errors
/// A bad config (named), a MoRPI method without or with the wrong `--model`, navigation
/// failures.
pub fn navigate_baseline(input: &NavigateInput) -> Result<nav::Trajectory> {
    let spec = match input.config {
        Some((text, path)) => baselines::BaselinesSpec::from_toml(text)
            .with_context(|| format!("config {}", path.display()))?,
        None => baselines::BaselinesSpec::default(),
    };
    let config = spec.validate()?;
    let method: Method = input.id.parse()?;
    if let Method::MorpiA | Method::MorpiG = method {
        let dir = model_of(input, "a gain fitted")?;
        let fit = crate::commands::train::MorpiFit::load(dir)?;
        same_method(&fit.method, input.id, dir)?;
        let params = config
            .morpi_params(method)
            .with_context(|| format!("{method} is not a MoRPI method"))?;
        // the sensor noise: the config's density, else the one the fit used (morpi.json), else
        // estimated from the run (baselines::morpi::noise)
        let mut nav = Morpi::new(params, fit.gain)?.with_sensor_density(fit.noise_density);
        return Ok(nav.navigate_checked(input.imu, input.initial)?);
    }
    let mut nav = config.baseline(method, None)?;
    Ok(nav.navigate_checked(input.imu, input.initial)?)
}

/// The `--model` of a method that needs `what` (from `train --method <id>`), or the error
/// that says how to get one.
fn model_of<'a>(input: &NavigateInput<'a>, what: &str) -> Result<&'a std::path::Path> {
    input.model.with_context(|| {
        format!(
            "--method {m} needs --model MODEL_DIR with {what} by `pidr-bench train --method {m} --dataset DATA --out MODEL_DIR`",
            m = input.id
        )
    })
}

/// Refuses a model directory fitted for another method.
fn same_method(fitted: &str, id: &str, dir: &std::path::Path) -> Result<()> {
    if fitted != id {
        anyhow::bail!("--model {} holds a {fitted} fit, not {id}", dir.display());
    }
    Ok(())
}

/// `navigate` with a floor: `stay-at-start` needs nothing, `train-mean` and `motion-prior`
/// the training GT stored by `train --method <floor>` (`--model`).
///
/// # Errors
/// A missing or mismatched `--model`, navigation failures.
pub fn navigate_floor(input: &NavigateInput) -> Result<nav::Trajectory> {
    use baselines::floors::{MotionPrior, StayAtStart, TrainMean};
    if let Some((_, path)) = input.config {
        anyhow::bail!(
            "--method {} takes no --config ({} given): a floor has no settings",
            input.id,
            path.display()
        );
    }
    if input.id == "stay-at-start" {
        return Ok(StayAtStart.navigate_checked(input.imu, input.initial)?);
    }
    let dir = model_of(input, "the training GT stored")?;
    let fit = crate::commands::train::FloorFit::load(dir)?;
    same_method(&fit.method, input.id, dir)?;
    let gts = fit.read_gt(dir)?;
    let refs: Vec<&[PoseSample]> = gts.iter().map(Vec::as_slice).collect();
    Ok(match input.id {
        "train-mean" => TrainMean::fit(&refs)?.navigate_checked(input.imu, input.initial)?,
        _ => MotionPrior::fit(&refs)?.navigate_checked(input.imu, input.initial)?,
    })
}

/// `--show-config` of a method without settings.
///
/// # Errors
/// None.
pub fn no_config(id: &str) -> Result<String> {
    Ok(format!("# {id} takes no --config\n"))
}

/// `--show-config` of a baseline: its table of the baselines config, every key at its
/// default.
///
/// # Errors
/// Serialisation failures (none for the built-in defaults).
pub fn baseline_config(id: &str) -> Result<String> {
    let spec = toml::Value::try_from(baselines::BaselinesSpec::default())?;
    let section = spec
        .get(id)
        .cloned()
        .with_context(|| format!("no [{id}] section in the baselines config"))?;
    let mut table = toml::Table::new();
    table.insert(id.to_string(), section);
    Ok(format!(
        "# {id}: every key with its default (a baselines config; other methods' tables may sit beside it)\n{}",
        toml::to_string(&table)?
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn morpi_takes_the_density_of_its_axis_and_zero_is_unknown() {
        let drift = baselines::drift::DriftInputs {
            accel_noise_density: 1.2e-3,
            gyro_noise_density: 1.2e-4,
            ..Default::default()
        };
        assert_eq!(morpi_sensor_density(Method::MorpiA, &drift), Some(1.2e-3));
        assert_eq!(morpi_sensor_density(Method::MorpiG, &drift), Some(1.2e-4));
        assert_eq!(morpi_sensor_density(Method::Ins2d, &drift), None);
        let unknown = baselines::drift::DriftInputs::default();
        assert_eq!(morpi_sensor_density(Method::MorpiA, &unknown), None);
    }
}
