//! `pidr-bench train`: one network (PiDR or MoRPI-PINN) on a dataset, with a progress bar, a
//! loss-curve CSV and, for PiDR, the PiDR-EKF measurement noise beside the checkpoint; or the
//! gain of MoRPI-A / MoRPI-G fitted on the dataset's training trajectories (`morpi.json`).

use crate::cli::TrainArgs;
use crate::experiments::data::{load_dataset, TrajectoryRecord};
use crate::output::{OutputDir, Reuse};
use crate::registry::Fit;
use anyhow::{bail, Context, Result};
use indicatif::{ProgressBar, ProgressStyle};
use nav::PoseSample;
use pidr::{ModelKind, PidrConfig, TrajectoryData};
use std::io::IsTerminal;
use std::path::Path;

/// Training trajectories of a built-in dataset (`--train` or the paper's split).
fn built_in(name: &str, train: &[String], run: u64) -> Result<Vec<TrajectoryData>> {
    built_in_records(name, train, run)?
        .iter()
        .map(TrajectoryRecord::training_data)
        .collect()
}

/// The records of [`built_in`]'s training trajectories.
fn built_in_records(name: &str, train: &[String], run: u64) -> Result<Vec<TrajectoryRecord>> {
    let ds = sim::datasets::dataset(name)?;
    let names: Vec<String> = if train.is_empty() {
        ds.splits
            .first()
            .map(|s| s.train.clone())
            .unwrap_or_default()
    } else {
        train.to_vec()
    };
    let records = load_dataset(name, run)?;
    names
        .iter()
        .map(|n| {
            records.get(n).cloned().with_context(|| {
                format!(
                    "dataset {name} has no trajectory {n}; available: {}",
                    records.keys().cloned().collect::<Vec<_>>().join(", ")
                )
            })
        })
        .collect()
}

/// Training trajectories of a directory written by `simulate` (or a real recording in the same
/// schema): `gt.csv` and one `imu-<name>.csv` per IMU; `--train` picks IMU names.
fn from_dir(dir: &Path, train: &[String]) -> Result<Vec<TrajectoryData>> {
    let gt_path = dir.join("gt.csv");
    let gt: Vec<PoseSample> =
        sim::io::read_poses(&gt_path).with_context(|| format!("reading {}", gt_path.display()))?;
    let mut names = Vec::new();
    for e in
        std::fs::read_dir(dir).with_context(|| format!("reading directory {}", dir.display()))?
    {
        let f = e?.file_name().to_string_lossy().into_owned();
        if let Some(n) = f.strip_prefix("imu-").and_then(|s| s.strip_suffix(".csv")) {
            if !n.ends_with("-ideal") && !n.ends_with("-increments") {
                names.push(n.to_string());
            }
        }
    }
    names.sort();
    if !train.is_empty() {
        for t in train {
            if !names.contains(t) {
                bail!(
                    "{}: no imu-{t}.csv; available IMUs: {}",
                    dir.display(),
                    names.join(", ")
                );
            }
        }
        names = train.to_vec();
    }
    if names.is_empty() {
        bail!("{}: no imu-<name>.csv files", dir.display());
    }
    names
        .iter()
        .map(|n| {
            let p = dir.join(format!("imu-{n}.csv"));
            let imu = sim::io::read_imu(&p).with_context(|| format!("reading {}", p.display()))?;
            // a real reference is off the IMU's epochs: put it onto them
            let (imu, gt) = crate::experiments::disk::on_imu_epochs(&imu, &gt)
                .with_context(|| format!("{} against {}", gt_path.display(), p.display()))?;
            Ok(TrajectoryData::new(n.clone(), imu, gt)?)
        })
        .collect()
}

/// Training trajectories of a dataset folder (`dataset.toml`, as `simulate --dataset` writes
/// it): `--train` names trajectories, default the primary split's training set.
fn from_dataset_dir(dir: &Path, train: &[String]) -> Result<Vec<TrajectoryData>> {
    dataset_dir_records(dir, train)?
        .iter()
        .map(TrajectoryRecord::training_data)
        .collect()
}

/// The records of [`from_dataset_dir`]'s training trajectories.
fn dataset_dir_records(dir: &Path, train: &[String]) -> Result<Vec<TrajectoryRecord>> {
    let file = crate::dataset_dir::DatasetFile::read(dir)?;
    let names = if train.is_empty() {
        file.splits
            .first()
            .map(|s| s.train.clone())
            .with_context(|| {
                format!(
                    "{}: no split; name the trajectories with --train",
                    dir.display()
                )
            })?
    } else {
        train.to_vec()
    };
    crate::experiments::disk::records_from_dir(dir, &file, &names)
}

/// Runs `train`.
///
/// # Errors
/// A bad dataset, config or trajectory name (named), or a training failure (NaN loss names the
/// step).
pub fn run(args: TrainArgs) -> Result<()> {
    let fit = crate::registry::builtin(&args.method)?.fit;
    let network = matches!(fit, Fit::Network(_));
    let config = match &args.config {
        // MoRPI reads a baselines config (in fit_morpi); a floor takes none
        Some(_) if !network => PidrConfig::paper(),
        Some(p) => PidrConfig::from_toml_str(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )
        .with_context(|| format!("config {}", p.display()))?,
        None => PidrConfig::paper(),
    }
    .with_seed(args.seed);
    let path = Path::new(&args.dataset);
    let mut inputs: Vec<&Path> = vec![path];
    if let Some(c) = &args.config {
        inputs.push(c);
    }
    // refuse a bad --out before the training, not after it
    crate::output::check_dir(
        &args.out,
        "train",
        Reuse::Replace { force: args.force },
        &inputs,
    )?;
    if let Fit::MorpiGain(method) = fit {
        // MoRPI needs the IMU, the GT path length and the sensor noise, not GT on IMU epochs
        let runs = morpi_runs(path, &args, method)?;
        return fit_morpi(
            &args,
            method,
            &inputs,
            &runs,
            platform_of(path, &args.dataset),
        );
    }
    let data = if path.join(crate::dataset_dir::DATASET_FILE).is_file() {
        from_dataset_dir(path, &args.train)?
    } else if path.is_dir() {
        from_dir(path, &args.train)?
    } else {
        built_in(&args.dataset, &args.train, args.run)?
    };
    let kind = match fit {
        Fit::Network(kind) => kind,
        Fit::MorpiGain(_) => bail!("{}: a MoRPI fit is not a network", args.method),
        Fit::FloorGt => return store_floor(&args, &inputs, &data),
        Fit::Window => return train_window(&args, &inputs, &data),
        Fit::Nothing => bail!("{} has nothing to train", args.method),
    };
    let bar = if std::io::stderr().is_terminal() {
        ProgressBar::new(config.training().max_epochs() as u64)
    } else {
        ProgressBar::hidden()
    };
    bar.set_style(
        ProgressStyle::with_template(
            "[{bar:30}] epoch {pos}/{len} {elapsed_precise} eta {eta} {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> "),
    );
    let mut curve = String::from(pidr::EpochRecord::CSV_HEADER);
    curve.push('\n');
    let (model, report) = pidr::train(&config, kind, &data, |e| {
        bar.set_position(e.epoch as u64 + 1);
        bar.set_message(format!(
            "loss {:.3e} (data {:.2e}, phys {:.2e}) lr {:.0e}",
            e.loss.total, e.loss.data, e.loss.physics, e.learning_rate
        ));
        curve.push_str(&e.csv_row());
        curve.push('\n');
    })?;
    bar.finish_and_clear();
    let dir = OutputDir::claim(
        &args.out,
        "train",
        Reuse::Replace { force: args.force },
        &inputs,
    )?;
    let staging = dir.staging()?.to_path_buf();
    model
        .save(&staging)
        .with_context(|| format!("saving the model into {}", args.out.display()))?;
    sim::io::atomic::write_file(&staging.join("loss_curve.csv"), curve.as_bytes())?;
    if kind == ModelKind::Pidr {
        pidr::pidr_ekf::measurement_noise_from_training(&model, &data)?.save(&staging)?;
    }
    let mut details = serde_json::Map::new();
    details.insert("method".into(), kind.name().into());
    details.insert("dataset".into(), args.dataset.clone().into());
    details.insert("seed".into(), args.seed.into());
    details.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
    dir.commit(details)?;
    eprintln!(
        "trained {} on {} trajectories: {} steps in {:.1} s ({:.2} ms/step), stop: {:?}; model in {}",
        kind.name(),
        data.len(),
        report.steps,
        report.elapsed_s,
        1e3 * report.elapsed_s / report.steps.max(1) as f64,
        report.stop,
        args.out.display()
    );
    Ok(())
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

/// Reads the JSON fit `file` of a model directory written by `train --method <methods>`
/// (`what` says what it holds); its path and value.
fn read_fit<T: serde::de::DeserializeOwned>(
    dir: &Path,
    file: &str,
    what: &str,
    methods: &str,
) -> Result<(std::path::PathBuf, T)> {
    let path = dir.join(file);
    let text = std::fs::read_to_string(&path).with_context(|| {
        format!(
            "reading {} ({what} from `pidr-bench train --method {methods}`)",
            path.display()
        )
    })?;
    let fit = serde_json::from_str(&text).with_context(|| format!("parsing {}", path.display()))?;
    Ok((path, fit))
}

/// Claims `args.out`, lets `extra` write its files into the staging folder, writes the fit as
/// pretty JSON to `file` and commits the folder with the method, dataset and crate version.
fn store_fit(
    args: &TrainArgs,
    inputs: &[&Path],
    file: &str,
    fit: &impl serde::Serialize,
    extra: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    store_dir(args, inputs, |staging| {
        extra(staging)?;
        sim::io::atomic::write_file(
            &staging.join(file),
            (serde_json::to_string_pretty(fit)? + "\n").as_bytes(),
        )?;
        Ok(())
    })
}

/// Claims `--out`, lets `fill` write the model files into the staging folder, and commits
/// them with the method, dataset and crate version in the manifest.
fn store_dir(
    args: &TrainArgs,
    inputs: &[&Path],
    fill: impl FnOnce(&Path) -> Result<()>,
) -> Result<()> {
    let dir = OutputDir::claim(
        &args.out,
        "train",
        Reuse::Replace { force: args.force },
        inputs,
    )?;
    let staging = dir.staging()?.to_path_buf();
    fill(&staging)?;
    let mut details = serde_json::Map::new();
    details.insert("method".into(), args.method.clone().into());
    details.insert("dataset".into(), args.dataset.clone().into());
    details.insert("crate_version".into(), env!("CARGO_PKG_VERSION").into());
    dir.commit(details)?;
    Ok(())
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

/// The platform of a `--dataset` argument: a built-in dataset's, a dataset folder's, or the
/// AUV's (3D lengths) for a single run folder.
fn platform_of(path: &Path, name: &str) -> sim::datasets::Platform {
    if let Ok(ds) = sim::datasets::dataset(name) {
        return ds.platform;
    }
    match crate::dataset_dir::DatasetFile::read(path) {
        Ok(f) if f.platform == "robot" => sim::datasets::Platform::Robot,
        _ => sim::datasets::Platform::Auv,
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
fn morpi_runs(path: &Path, args: &TrainArgs, method: baselines::Method) -> Result<Vec<MorpiRun>> {
    let of_records = |records: Vec<TrajectoryRecord>| {
        records
            .into_iter()
            .map(|r| MorpiRun {
                noise_density: crate::experiments::methods::morpi_sensor_density(method, &r.drift),
                name: r.name,
                imu: r.imu,
                gt: r.gt,
            })
            .collect()
    };
    Ok(if path.join(crate::dataset_dir::DATASET_FILE).is_file() {
        of_records(dataset_dir_records(path, &args.train)?)
    } else if path.is_dir() {
        from_dir(path, &args.train)?
            .into_iter()
            .map(|d| MorpiRun {
                name: d.name,
                imu: d.imu,
                gt: d.gt,
                noise_density: None,
            })
            .collect()
    } else {
        of_records(built_in_records(&args.dataset, &args.train, args.run)?)
    })
}

/// Fits the MoRPI gain on `runs` (each trajectory's GT path length, denoised, in the platform's
/// plane; each run's noise guard from the config's density, else its sensor figure) and stores
/// it with the training list and the noise density in `args.out`.
fn fit_morpi(
    args: &TrainArgs,
    method: baselines::Method,
    inputs: &[&Path],
    runs: &[MorpiRun],
    platform: sim::datasets::Platform,
) -> Result<()> {
    let name = args.method.as_str();
    let spec = match &args.config {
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
    store_fit(args, inputs, MORPI_FILE, &stored, |_| Ok(()))?;
    let noise = match noise_density {
        Some(d) => format!("sensor noise density {d:.3e} /sqrt(Hz)"),
        None => "sensor noise unknown (each run's guard from its quietest window)".into(),
    };
    eprintln!(
        "fitted {name} on {} trajectories: gain {:.6}, {noise}; model in {}",
        runs.len(),
        fit.gain,
        args.out.display()
    );
    Ok(())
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

/// The file a floor's fit is stored in, beside `floor-gt-<k>.csv`, one per training run.
pub const FLOOR_FILE: &str = "floor.json";

/// The format tag of [`FloorFit`].
pub const FLOOR_FORMAT: &str = "pidr-bench-floor-v1";

/// A stored floor fit (`floor.json`): the training runs whose GT `train-mean` averages and
/// `motion-prior` takes its speed from; their GT lies beside it (the fit is redone from it,
/// exactly as the study fits it).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloorFit {
    /// Format tag.
    pub format: String,
    /// `train-mean` or `motion-prior`.
    pub method: String,
    /// The training trajectories, in the order of their GT files.
    pub training: Vec<String>,
}

impl FloorFit {
    /// Reads `dir/floor.json`.
    ///
    /// # Errors
    /// A missing, unreadable or malformed file, or another format, naming the file.
    pub fn load(dir: &Path) -> Result<Self> {
        let (path, fit): (_, Self) =
            read_fit(dir, FLOOR_FILE, "a floor", "train-mean|motion-prior")?;
        if fit.format != FLOOR_FORMAT || fit.training.is_empty() {
            bail!(
                "{}: format '{}' with {} training runs: expected format {FLOOR_FORMAT} and at least one run",
                path.display(),
                fit.format,
                fit.training.len()
            );
        }
        Ok(fit)
    }

    /// The file of the `k`-th training run's GT.
    pub fn gt_file(k: usize) -> String {
        format!("floor-gt-{k}.csv")
    }

    /// The training runs' GT, read from `dir`.
    ///
    /// # Errors
    /// A missing or malformed file, named.
    pub fn read_gt(&self, dir: &Path) -> Result<Vec<Vec<PoseSample>>> {
        (0..self.training.len())
            .map(|k| {
                let p = dir.join(Self::gt_file(k));
                sim::io::read_poses(&p).with_context(|| format!("reading {}", p.display()))
            })
            .collect()
    }
}

/// Stores the training runs' GT of a floor (`train-mean`, `motion-prior`) in `args.out`.
/// `train --method pidr-window-ekf`: the windowed network with the `[window]` keys of
/// `--config` (default their defaults), seeded by `--seed`; writes the checkpoint and
/// `loss_curve.csv` (epoch, total, data, physics).
fn train_window(args: &TrainArgs, inputs: &[&Path], data: &[TrajectoryData]) -> Result<()> {
    let config = match &args.config {
        Some(p) => pidr::window::WindowSpec::from_toml_str(
            &std::fs::read_to_string(p).with_context(|| format!("reading {}", p.display()))?,
        )
        .with_context(|| format!("config {}", p.display()))?,
        None => pidr::window::WindowConfig::default(),
    }
    .with_seed(args.seed);
    let mut curve = String::from("epoch,total,data,physics\n");
    let (model, report) = pidr::window::train_window(&config, data, |e| {
        curve.push_str(&format!(
            "{},{},{},{}\n",
            e.epoch, e.total, e.data, e.physics
        ));
    })?;
    store_dir(args, inputs, |staging| {
        model
            .save(staging)
            .with_context(|| format!("saving the model into {}", args.out.display()))?;
        sim::io::atomic::write_file(&staging.join("loss_curve.csv"), curve.as_bytes())?;
        Ok(())
    })?;
    eprintln!(
        "trained {} on {} trajectories ({} labelled windows, {} physics pairs, {} steps); model in {}",
        args.method,
        data.len(),
        report.labelled,
        report.pairs,
        report.steps,
        args.out.display()
    );
    Ok(())
}

fn store_floor(args: &TrainArgs, inputs: &[&Path], data: &[TrajectoryData]) -> Result<()> {
    if data.iter().any(|d| d.gt.is_empty()) {
        bail!("{}: a training run without GT", args.dataset);
    }
    let stored = FloorFit {
        format: FLOOR_FORMAT.into(),
        method: args.method.clone(),
        training: data.iter().map(|d| d.name.clone()).collect(),
    };
    store_fit(args, inputs, FLOOR_FILE, &stored, |staging| {
        for (k, d) in data.iter().enumerate() {
            let p = staging.join(FloorFit::gt_file(k));
            sim::io::write_poses(&p, &d.gt, d.gt.iter().all(|g| g.geodetic.is_some()))
                .with_context(|| format!("writing {}", p.display()))?;
        }
        Ok(())
    })?;
    eprintln!(
        "stored the GT of {} training trajectories for {}; model in {}",
        data.len(),
        args.method,
        args.out.display()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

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
