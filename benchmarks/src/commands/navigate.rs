//! `pidr-bench navigate`: one method on one IMU file.

use crate::cli::{Method, NavigateArgs};
use anyhow::{bail, Context, Result};
use nav::{ImuSample, Navigator, PoseSample};

/// The IMU samples from the first ground-truth epoch on (the navigator starts there), and the
/// initial state (the first GT sample).
///
/// # Errors
/// No IMU sample at or after the first GT epoch.
pub fn align_start(imu: &[ImuSample], gt: &[PoseSample]) -> Result<(Vec<ImuSample>, PoseSample)> {
    let Some(first) = gt.first() else {
        bail!("the ground-truth file has no samples");
    };
    let tol = 1e-9 * first.t.abs().max(1.0);
    let start = imu.partition_point(|s| s.t < first.t - tol);
    if start >= imu.len() {
        bail!(
            "no IMU sample at or after the first ground-truth epoch t = {} s",
            first.t
        );
    }
    let mut initial = *first;
    initial.t = imu[start].t;
    Ok((imu[start..].to_vec(), initial))
}

/// Runs `navigate`.
///
/// # Errors
/// Bad files or config (named), a method failure, or a missing `--model` for learned methods.
pub fn run(args: NavigateArgs) -> Result<()> {
    if args.show_config {
        print!("{}", default_config(args.method)?);
        return Ok(());
    }
    let (Some(imu_path), Some(gt_path), Some(out)) = (&args.imu, &args.gt, &args.out) else {
        bail!("--imu, --gt and --out are required (or use --show-config)");
    };
    let mut inputs: Vec<&std::path::Path> = vec![imu_path, gt_path];
    inputs.extend(args.config.as_deref());
    inputs.extend(args.model.as_deref());
    crate::output::check_output_file(out, &inputs, args.force)?;
    let imu = sim::io::read_imu(imu_path)
        .with_context(|| format!("reading IMU {}", imu_path.display()))?;
    let gt = sim::io::read_poses(gt_path)
        .with_context(|| format!("reading ground truth {}", gt_path.display()))?;
    let (imu, initial) = align_start(&imu, &gt)?;
    let config_text = match &args.config {
        Some(p) => Some(
            std::fs::read_to_string(p)
                .with_context(|| format!("reading config {}", p.display()))?,
        ),
        None => None,
    };
    let solution = match args.method {
        Method::Ins2d | Method::Ins3d | Method::MorpiA | Method::MorpiG | Method::EkfNhc => {
            let spec = match &config_text {
                Some(t) => baselines::BaselinesSpec::from_toml(t).with_context(|| {
                    format!(
                        "config {}",
                        args.config
                            .as_ref()
                            .map(|p| p.display().to_string())
                            .unwrap_or_default()
                    )
                })?,
                None => baselines::BaselinesSpec::default(),
            };
            let config = spec.validate()?;
            let method: baselines::Method = cli_name(args.method).parse()?;
            let gain = match (args.method, &args.model) {
                (Method::MorpiA | Method::MorpiG, Some(dir)) => {
                    let fit = crate::commands::train::MorpiFit::load(dir)?;
                    if fit.method != cli_name(args.method) {
                        bail!(
                            "--model {} holds a {} fit, not {}",
                            dir.display(),
                            fit.method,
                            cli_name(args.method)
                        );
                    }
                    Some(fit.gain)
                }
                (Method::MorpiA | Method::MorpiG, None) => bail!(
                    "--method {m} needs --model MODEL_DIR with a gain fitted by `pidr-bench train --method {m} --dataset DATA --out MODEL_DIR`",
                    m = cli_name(args.method)
                ),
                _ => None,
            };
            let mut nav = config.baseline(method, gain)?;
            nav.navigate_checked(&imu, &initial)?
        }
        Method::Pidr | Method::PidrEkf | Method::MorpiPinn => {
            let Some(model) = &args.model else {
                bail!(
                    "--method {} needs --model MODEL_DIR (from `pidr-bench train`)",
                    cli_name(args.method)
                );
            };
            crate::learned::navigate_with_model(
                args.method,
                model,
                config_text.as_deref(),
                &imu,
                &initial,
                &gt,
            )?
        }
    };
    let geodetic = solution.iter().all(|p| p.geodetic.is_some());
    write_poses_atomic(out, &solution, geodetic)
}

/// The `--config` file of `method` with every key at its default value (TOML).
///
/// # Errors
/// Serialisation failures (none for the built-in defaults).
pub fn default_config(method: Method) -> Result<String> {
    let name = cli_name(method);
    Ok(match method {
        Method::Pidr | Method::MorpiPinn => format!(
            "# {name} takes no --config: the model directory from `pidr-bench train --method {name}` holds the network and its settings\n"
        ),
        Method::PidrEkf => format!(
            "# pidr-ekf: every key with its default\n{}",
            toml::to_string(&pidr::PidrEkfSpec::default())?
        ),
        _ => {
            let spec = toml::Value::try_from(baselines::BaselinesSpec::default())?;
            let section = spec
                .get(name)
                .cloned()
                .with_context(|| format!("no [{name}] section in the baselines config"))?;
            let mut table = toml::Table::new();
            table.insert(name.to_string(), section);
            format!(
                "# {name}: every key with its default (a baselines config; other methods' tables may sit beside it)\n{}",
                toml::to_string(&table)?
            )
        }
    })
}

/// Writes poses in the truth schema atomically (temporary sibling, then rename).
///
/// # Errors
/// I/O failures naming the file.
pub fn write_poses_atomic(
    path: &std::path::Path,
    poses: &[PoseSample],
    geodetic: bool,
) -> Result<()> {
    crate::atomic::write_with(path, |tmp| {
        sim::io::write_poses(tmp, poses, geodetic)
            .with_context(|| format!("writing {}", path.display()))
    })
}

/// The command-line name of a method.
pub fn cli_name(m: Method) -> &'static str {
    match m {
        Method::Ins2d => "ins-2d",
        Method::Ins3d => "ins-3d",
        Method::MorpiA => "morpi-a",
        Method::MorpiG => "morpi-g",
        Method::EkfNhc => "ekf-nhc",
        Method::Pidr => "pidr",
        Method::PidrEkf => "pidr-ekf",
        Method::MorpiPinn => "morpi-pinn",
    }
}
