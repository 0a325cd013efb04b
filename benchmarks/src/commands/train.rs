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
            records
                .get(n)
                .with_context(|| {
                    format!(
                        "dataset {name} has no trajectory {n}; available: {}",
                        records.keys().cloned().collect::<Vec<_>>().join(", ")
                    )
                })
                .and_then(TrajectoryRecord::training_data)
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
    crate::experiments::disk::records_from_dir(dir, &file, &names)?
        .iter()
        .map(TrajectoryRecord::training_data)
        .collect()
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
    let data = if path.join(crate::dataset_dir::DATASET_FILE).is_file() {
        from_dataset_dir(path, &args.train)?
    } else if path.is_dir() {
        from_dir(path, &args.train)?
    } else {
        built_in(&args.dataset, &args.train, args.run)?
    };
    let kind = match fit {
        Fit::Network(kind) => kind,
        Fit::MorpiGain(method) => {
            return fit_morpi(
                &args,
                method,
                &inputs,
                &data,
                platform_of(path, &args.dataset),
            );
        }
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

/// Fits the MoRPI gain on `data` (each trajectory's GT path length, denoised, in the
/// platform's plane) and stores it with the training list in `args.out`.
fn fit_morpi(
    args: &TrainArgs,
    method: baselines::Method,
    inputs: &[&Path],
    data: &[TrajectoryData],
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
    let lengths: Vec<f64> = data
        .iter()
        .map(|d| baselines::metrics::path_length_denoised(&d.gt, plane))
        .collect();
    let pairs: Vec<(&[nav::ImuSample], f64)> = data
        .iter()
        .zip(&lengths)
        .map(|(d, l)| (d.imu.as_slice(), *l))
        .collect();
    let fit = baselines::morpi::MorpiCalibration::fit_with_lengths(&params, &pairs)
        .with_context(|| format!("fitting {name} on {}", args.dataset))?;
    let stored = MorpiFit {
        format: MORPI_FORMAT.into(),
        method: name.into(),
        gain: fit.gain,
        training: data.iter().map(|d| d.name.clone()).zip(lengths).collect(),
        plane: plane_name.into(),
    };
    store_fit(args, inputs, MORPI_FILE, &stored, |_| Ok(()))?;
    eprintln!(
        "fitted {name} on {} trajectories: gain {:.6}; model in {}",
        data.len(),
        fit.gain,
        args.out.display()
    );
    Ok(())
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
