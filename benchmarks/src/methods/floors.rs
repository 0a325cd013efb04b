//! The floors, every number's yardstick (`baselines::floors`): `stay-at-start` (the first GT
//! pose held), `train-mean` (the mean of the training runs' GT at the same time since start)
//! and `motion-prior` (the gyro's attitude times the training runs' mean speed). Their rows,
//! their run on a split (fitted on the training records' GT only), their fit for `train` (the
//! training runs' GT, `floor.json` beside `floor-gt-<k>.csv`) and their `navigate`.

use super::fit_files::{read_fit, store_fit};
use super::shared::{model_of, no_config, same_method};
use crate::data::training::training_data;
use crate::vocabulary::evaluation::{run_navigator, Evaluation};
use crate::vocabulary::method::{
    Cells, Fit, Kind, MethodContext, MethodInfo, NavigateInput, Split, TrainRequest,
};
use crate::vocabulary::names;
use crate::vocabulary::record::TrajectoryRecord;
use anyhow::{bail, Context, Result};
use baselines::floors::{MotionPrior, StayAtStart, TrainMean};
use nav::{Navigator, PoseSample};
use reports::PALETTE;
use sim::datasets::Platform;
use std::path::Path;

/// The row of `stay-at-start`.
pub const STAY_AT_START: MethodInfo = MethodInfo {
    id: "stay-at-start",
    display: names::STAY_AT_START,
    kind: Kind::Floor,
    summary: "the first GT pose, held",
    config_section: None,
    colour: PALETTE[12],
    paper_row: None,
    pointwise: false,
    covariance: false,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::Nothing,
    train: None,
    run: run_stay_at_start,
    navigate: navigate_floor,
    show_config: no_config,
};

/// The row of `train-mean`.
pub const TRAIN_MEAN: MethodInfo = MethodInfo {
    id: "train-mean",
    display: names::TRAIN_MEAN,
    kind: Kind::Floor,
    summary: "the mean of the training runs' GT at the same time since start",
    config_section: None,
    colour: PALETTE[13],
    paper_row: None,
    pointwise: false,
    covariance: false,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::FloorGt,
    train: Some(train_floor),
    run: run_train_mean,
    navigate: navigate_floor,
    show_config: no_config,
};

/// The row of `motion-prior`.
pub const MOTION_PRIOR: MethodInfo = MethodInfo {
    id: "motion-prior",
    display: names::MOTION_PRIOR,
    kind: Kind::Floor,
    summary: "gyro attitude and the training runs' mean speed, dead reckoned",
    config_section: None,
    colour: PALETTE[14],
    paper_row: None,
    pointwise: false,
    covariance: false,
    platforms: &[Platform::Robot, Platform::Auv],
    fit: Fit::FloorGt,
    train: Some(train_floor),
    run: run_motion_prior,
    navigate: navigate_floor,
    show_config: no_config,
};

/// The floors' display names, in table order.
pub const FLOORS: [&str; 3] = [names::STAY_AT_START, names::TRAIN_MEAN, names::MOTION_PRIOR];

/// The floor `floor` (one of [`FLOORS`]) fitted on `train` (their GT only) and scored on
/// `rec`.
///
/// # Errors
/// An unknown floor name, a fit without training GT, or the scoring's failures.
pub fn run_floor(
    floor: &str,
    train: &[&TrajectoryRecord],
    rec: &TrajectoryRecord,
) -> Result<Evaluation> {
    let gts: Vec<&[PoseSample]> = train.iter().map(|r| r.gt.as_slice()).collect();
    match floor {
        names::STAY_AT_START => run_navigator(&mut StayAtStart, floor, rec),
        names::TRAIN_MEAN => run_navigator(&mut TrainMean::fit(&gts)?, floor, rec),
        names::MOTION_PRIOR => run_navigator(&mut MotionPrior::fit(&gts)?, floor, rec),
        other => bail!("unknown floor {other}; floors: {}", FLOORS.join(", ")),
    }
}

/// Every floor fitted on `train` and scored on `rec`, in table order.
pub fn run_floors(
    train: &[&TrajectoryRecord],
    rec: &TrajectoryRecord,
) -> Vec<(&'static str, Result<Evaluation>)> {
    FLOORS
        .into_iter()
        .map(|f| (f, run_floor(f, train, rec)))
        .collect()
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

/// `navigate` with a floor: `stay-at-start` needs nothing, `train-mean` and `motion-prior`
/// the training GT stored by `train --method <floor>` (`--model`).
///
/// # Errors
/// A missing or mismatched `--model`, navigation failures.
pub fn navigate_floor(input: &NavigateInput) -> Result<nav::Trajectory> {
    if let Some((_, path)) = input.config {
        bail!(
            "--method {} takes no --config ({} given): a floor has no settings",
            input.id,
            path.display()
        );
    }
    if input.id == STAY_AT_START.id {
        return Ok(StayAtStart.navigate_checked(input.imu, input.initial)?);
    }
    let dir = model_of(input, "the training GT stored")?;
    let fit = FloorFit::load(dir)?;
    same_method(&fit.method, input.id, dir)?;
    let gts = fit.read_gt(dir)?;
    let refs: Vec<&[PoseSample]> = gts.iter().map(Vec::as_slice).collect();
    Ok(if input.id == TRAIN_MEAN.id {
        TrainMean::fit(&refs)?.navigate_checked(input.imu, input.initial)?
    } else {
        MotionPrior::fit(&refs)?.navigate_checked(input.imu, input.initial)?
    })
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

/// `train --method train-mean|motion-prior`: stores the training runs' GT.
///
/// # Errors
/// A bad training set, a run without GT, I/O.
pub fn train_floor(request: &TrainRequest) -> Result<String> {
    let data = training_data(request.dataset, request.train, request.run)?;
    if data.iter().any(|d| d.gt.is_empty()) {
        bail!("{}: a training run without GT", request.dataset);
    }
    let stored = FloorFit {
        format: FLOOR_FORMAT.into(),
        method: request.method.into(),
        training: data.iter().map(|d| d.name.clone()).collect(),
    };
    store_fit(request, FLOOR_FILE, &stored, |staging| {
        for (k, d) in data.iter().enumerate() {
            let p = staging.join(FloorFit::gt_file(k));
            sim::io::write_poses(&p, &d.gt, d.gt.iter().all(|g| g.geodetic.is_some()))
                .with_context(|| format!("writing {}", p.display()))?;
        }
        Ok(())
    })?;
    Ok(format!(
        "stored the GT of {} training trajectories for {}; model in {}",
        data.len(),
        request.method,
        request.out.display()
    ))
}
