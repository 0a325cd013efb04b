//! `pidr-bench navigate`: one method on one IMU file.

use crate::cli::NavigateArgs;
use crate::registry::NavigateInput;
use anyhow::{bail, Context, Result};
use nav::{ImuSample, PoseSample};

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
/// Bad files or config (named), a method failure, or a missing `--model` for methods that
/// need one.
pub fn run(args: NavigateArgs) -> Result<()> {
    let method = crate::registry::builtin(&args.method)?;
    if args.show_config {
        print!("{}", (method.show_config)(method.id)?);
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
    let input = NavigateInput {
        id: method.id,
        imu: &imu,
        initial: &initial,
        gt: &gt,
        config: config_text.as_deref().zip(args.config.as_deref()),
        model: args.model.as_deref(),
    };
    let solution = (method.navigate)(&input)?;
    let geodetic = solution.iter().all(|p| p.geodetic.is_some());
    write_poses_atomic(out, &solution, geodetic)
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
    sim::io::atomic::write_with(path, |tmp| {
        sim::io::write_poses(tmp, poses, geodetic)
            .with_context(|| format!("writing {}", path.display()))
    })
}
