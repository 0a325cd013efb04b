//! MoRPI (`baselines::morpi`): dead reckoning by the periodic motion of a snake-gait robot,
//! the step length from the peaks of the lateral specific force (`morpi-a`) or of the yaw
//! rate (`morpi-g`) times one gain fitted on the training runs' GT path lengths. Their rows,
//! the gain's fit on a split and for `train` (`morpi.json`, with the sensor noise density its
//! noise guard used), their run and their `navigate`.

use super::fit_files::{read_fit, store_fit};
use super::shared::{baseline_config, baselines_config_of, model_of, same_method};
use crate::data::training::{built_in_records, dataset_dir_records, from_dir, platform_of};
use crate::vocabulary::evaluation::{run_navigator, Evaluation};
use crate::vocabulary::method::{
    Cells, Fit, Kind, MethodContext, MethodInfo, NavigateInput, Split, TrainRequest,
};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{bail, Context, Result};
use baselines::morpi::{Morpi, MorpiCalibration, TrainingRun};
use baselines::{BaselinesConfig, Method};
use nav::{Navigator, PoseSample};
use reports::PALETTE;
use sim::datasets::Platform;
use std::path::Path;

/// The row of `morpi-a`.
pub const MORPI_A: MethodInfo = MethodInfo {
    id: "morpi-a",
    display: names::MORPI_A,
    kind: Kind::Baseline,
    summary: "MoRPI with the lateral specific force (gain fitted on the training runs)",
    config_section: Some("baselines.morpi-a"),
    colour: PALETTE[4],
    paper_row: Some("MoRPI"),
    pointwise: false,
    covariance: false,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::MorpiGain(Method::MorpiA),
    train: Some(train_morpi),
    run: run_morpi_a,
    navigate: navigate_morpi,
    show_config: baseline_config,
};

/// The row of `morpi-g`.
pub const MORPI_G: MethodInfo = MethodInfo {
    id: "morpi-g",
    display: names::MORPI_G,
    kind: Kind::Baseline,
    summary: "MoRPI with the yaw rate (gain fitted on the training runs)",
    config_section: Some("baselines.morpi-g"),
    colour: PALETTE[5],
    paper_row: None,
    pointwise: false,
    covariance: false,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::MorpiGain(Method::MorpiG),
    train: Some(train_morpi),
    run: run_morpi_g,
    navigate: navigate_morpi,
    show_config: baseline_config,
};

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

/// `navigate` with MoRPI: the `--config` file is a baselines config (the method's `[<id>]`
/// table), `--model` the gain from `train`.
///
/// # Errors
/// A bad config (named), no `--model` or one fitted for another method, navigation failures.
pub fn navigate_morpi(input: &NavigateInput) -> Result<nav::Trajectory> {
    let config = baselines_config_of(input)?;
    let method: Method = input.id.parse()?;
    let dir = model_of(input, "a gain fitted")?;
    let fit = MorpiFit::load(dir)?;
    same_method(&fit.method, input.id, dir)?;
    let params = config
        .morpi_params(method)
        .with_context(|| format!("{method} is not a MoRPI method"))?;
    // the sensor noise: the config's density, else the one the fit used (morpi.json), else
    // estimated from the run (baselines::morpi::noise)
    let mut nav = Morpi::new(params, fit.gain)?.with_sensor_density(fit.noise_density);
    Ok(nav.navigate_checked(input.imu, input.initial)?)
}

/// `train --method morpi-a|morpi-g`: the gain fitted on the training runs (each run's IMU, GT
/// path length and sensor noise), stored in `morpi.json`.
///
/// # Errors
/// A bad dataset or config (named), a failed calibration (naming the training runs).
pub fn train_morpi(request: &TrainRequest) -> Result<String> {
    let method: Method = request.method.parse()?;
    let path = Path::new(request.dataset);
    // MoRPI needs the IMU, the GT path length and the sensor noise, not GT on IMU epochs
    let runs = morpi_runs(path, request, method)?;
    fit_morpi(request, method, &runs, platform_of(path, request.dataset))
}

/// The file a MoRPI fit is stored in.
pub const MORPI_FILE: &str = "morpi.json";

/// A stored MoRPI fit (`morpi.json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MorpiFit {
    /// Format tag.
    pub format: String,
    /// `morpi-a` or `morpi-g`.
    pub method: String,
    /// The fitted gain k of the step-length model.
    pub gain: f64,
    /// The training trajectories and the GT path length of each \[m\].
    pub training: Vec<(String, f64)>,
    /// `horizontal` or `3d`: how the path lengths were measured.
    pub plane: String,
    /// The sensor's white-noise density of the segmented axis that the fit's noise guard used
    /// ([m/s^2/sqrt(Hz)] for `morpi-a`, [rad/s/sqrt(Hz)] for `morpi-g`): the config's, else the
    /// training data's IMU figure where every run has the same; `null` where unknown (each run's
    /// guard was then estimated from its quietest window). `navigate --model` takes it unless its
    /// `--config` sets one. Absent in fits written before it existed (read as `null`).
    #[serde(default)]
    pub noise_density: Option<f64>,
}

/// The format tag of [`MorpiFit`].
pub const MORPI_FORMAT: &str = "pidr-bench-morpi-v1";

impl MorpiFit {
    /// Reads `dir/morpi.json`.
    ///
    /// # Errors
    /// A missing, unreadable or malformed file, or another format, naming the file.
    pub fn load(dir: &Path) -> Result<Self> {
        let (path, fit): (_, Self) = read_fit(dir, MORPI_FILE, "a MoRPI model", "morpi-a|morpi-g")?;
        if fit.format != MORPI_FORMAT || !(fit.gain.is_finite() && fit.gain > 0.0) {
            bail!(
                "{}: format '{}' with gain {}: expected format {MORPI_FORMAT} and a finite gain > 0",
                path.display(),
                fit.format,
                fit.gain
            );
        }
        Ok(fit)
    }
}

/// One training run of a MoRPI fit: its name, IMU, GT and the sensor's white-noise density
/// of the segmented axis (`None`: unknown).
struct MorpiRun {
    name: String,
    imu: Vec<nav::ImuSample>,
    gt: Vec<PoseSample>,
    noise_density: Option<f64>,
}

/// The training runs of a MoRPI fit of `--method` from `path`: a dataset folder's or built-in
/// dataset's records with their IMU figures (`drift`), or a `simulate` folder's runs (noise
/// unknown).
fn morpi_runs(path: &Path, args: &TrainRequest, method: Method) -> Result<Vec<MorpiRun>> {
    let of_records = |records: Vec<TrajectoryRecord>| {
        records
            .into_iter()
            .map(|r| MorpiRun {
                noise_density: morpi_sensor_density(method, &r.drift),
                name: r.name,
                imu: r.imu,
                gt: r.gt,
            })
            .collect()
    };
    Ok(if path.join(crate::dataset_dir::DATASET_FILE).is_file() {
        of_records(dataset_dir_records(path, args.train)?)
    } else if path.is_dir() {
        from_dir(path, args.train)?
            .into_iter()
            .map(|d| MorpiRun {
                name: d.name,
                imu: d.imu,
                gt: d.gt,
                noise_density: None,
            })
            .collect()
    } else {
        of_records(built_in_records(args.dataset, args.train, args.run)?)
    })
}

/// Fits the MoRPI gain on `runs` (each trajectory's GT path length, denoised, in the platform's
/// plane; each run's noise guard from the config's density, else its sensor figure) and stores
/// it with the training list and the noise density in `args.out`.
fn fit_morpi(
    args: &TrainRequest,
    method: Method,
    runs: &[MorpiRun],
    platform: sim::datasets::Platform,
) -> Result<String> {
    let name = args.method;
    let spec = match args.config {
        Some(p) => baselines::BaselinesSpec::from_toml(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )
        .with_context(|| format!("config {}", p.display()))?,
        None => baselines::BaselinesSpec::default(),
    };
    let params = spec
        .validate()?
        .morpi_params(method)
        .with_context(|| format!("{name} is not a MoRPI method"))?;
    let (plane, plane_name) = match platform {
        sim::datasets::Platform::Robot => {
            (baselines::metrics::ErrorPlane::Horizontal, "horizontal")
        }
        sim::datasets::Platform::Auv => (baselines::metrics::ErrorPlane::Spatial, "3d"),
    };
    let lengths: Vec<f64> = runs
        .iter()
        .map(|d| baselines::metrics::path_length_denoised(&d.gt, plane))
        .collect();
    let training: Vec<baselines::morpi::TrainingRun> = runs
        .iter()
        .zip(&lengths)
        .map(|(d, l)| baselines::morpi::TrainingRun {
            imu: &d.imu,
            path_length_m: *l,
            noise_density: d.noise_density,
        })
        .collect();
    let fit = baselines::morpi::MorpiCalibration::fit_with_lengths(&params, &training)
        .with_context(|| {
            let names: Vec<String> = runs
                .iter()
                .enumerate()
                .map(|(k, r)| format!("{k}: {}", r.name))
                .collect();
            format!(
                "fitting {name} on {} (training trajectories {})",
                args.dataset,
                names.join(", ")
            )
        })?;
    let noise_density = params.noise_density().or_else(|| common_density(runs));
    let stored = MorpiFit {
        format: MORPI_FORMAT.into(),
        method: name.into(),
        gain: fit.gain,
        training: runs.iter().map(|d| d.name.clone()).zip(lengths).collect(),
        plane: plane_name.into(),
        noise_density,
    };
    store_fit(args, MORPI_FILE, &stored, |_| Ok(()))?;
    let noise = match noise_density {
        Some(d) => format!("sensor noise density {d:.3e} /sqrt(Hz)"),
        None => "sensor noise unknown (each run's guard from its quietest window)".into(),
    };
    Ok(format!(
        "fitted {name} on {} trajectories: gain {:.6}, {noise}; model in {}",
        runs.len(),
        fit.gain,
        args.out.display()
    ))
}

/// The noise density every run shares (within 1e-9 relative), `None` if one is unknown or
/// they differ.
fn common_density(runs: &[MorpiRun]) -> Option<f64> {
    let first = runs.first()?.noise_density?;
    runs.iter()
        .all(|r| {
            r.noise_density
                .is_some_and(|d| (d - first).abs() <= 1e-9 * first)
        })
        .then_some(first)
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

    #[test]
    fn a_morpi_fit_without_the_noise_density_still_loads() {
        // a morpi.json written before the fit stored its noise density
        let dir = tempfile::tempdir().unwrap();
        let old = r#"{"format": "pidr-bench-morpi-v1", "method": "morpi-a", "gain": 0.88,
            "training": [["a", 33.7]], "plane": "horizontal"}"#;
        std::fs::write(dir.path().join(MORPI_FILE), old).unwrap();
        let fit = MorpiFit::load(dir.path()).unwrap();
        assert_eq!((fit.gain, fit.noise_density), (0.88, None));
        // and a new one keeps it
        let new = MorpiFit {
            noise_density: Some(1.1768e-3),
            ..fit
        };
        std::fs::write(
            dir.path().join(MORPI_FILE),
            serde_json::to_string(&new).unwrap(),
        )
        .unwrap();
        assert_eq!(
            MorpiFit::load(dir.path()).unwrap().noise_density,
            Some(1.1768e-3)
        );
    }

    #[test]
    fn the_common_density_is_that_of_every_run_or_none() {
        let run = |d: Option<f64>| MorpiRun {
            name: "r".into(),
            imu: Vec::new(),
            gt: Vec::new(),
            noise_density: d,
        };
        assert_eq!(
            common_density(&[run(Some(1e-3)), run(Some(1e-3))]),
            Some(1e-3)
        );
        assert_eq!(common_density(&[run(Some(1e-3)), run(Some(2e-3))]), None);
        assert_eq!(common_density(&[run(Some(1e-3)), run(None)]), None);
        assert_eq!(common_density(&[]), None);
    }
}
