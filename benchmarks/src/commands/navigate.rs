//! `pidr-bench navigate`: one method on one IMU file.

use crate::cli::NavigateArgs;
use crate::registry::NavigateInput;
use anyhow::{bail, Context, Result};
use nav::{ImuSample, PoseSample};

/// The IMU samples from the first ground-truth fix's epoch on (the navigator starts there),
/// the GT on the IMU's epochs (a real reference is never on them:
/// [`baselines::epochs::on_imu_epochs`]) and the initial state (the first fix, interpolated at
/// its epoch).
///
/// # Errors
/// An empty GT, or one with no IMU epoch inside its span.
pub fn align_start(
    imu: &[ImuSample],
    gt: &[PoseSample],
) -> Result<(Vec<ImuSample>, Vec<PoseSample>, PoseSample)> {
    if gt.is_empty() {
        bail!("the ground-truth file has no samples");
    }
    let t: Vec<f64> = imu.iter().map(|s| s.t).collect();
    let on = baselines::epochs::on_imu_epochs(&t, gt)?;
    let initial = on.reference[0];
    Ok((imu[on.first..].to_vec(), on.reference, initial))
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
    let (imu, gt, initial) = align_start(&imu, &gt)
        .with_context(|| format!("{} against {}", gt_path.display(), imu_path.display()))?;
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
