//! The unaided strapdown INS (`baselines::ins`): `ins-2d`, planar for the ground robot, and
//! `ins-3d` on the full Earth model for the AUV. Nothing is fitted; `--config` is a baselines
//! config (its `[ins-2d]` / `[ins-3d]` table).

use super::shared::{baseline_cells, baseline_config, navigate_baseline};
use crate::vocabulary::method::{Cells, Fit, Kind, MethodContext, MethodInfo, Split};
use crate::vocabulary::names;
use baselines::Method;
use reports::PALETTE;
use sim::datasets::Platform;

/// The row of `ins-2d`.
pub const INS_2D: MethodInfo = MethodInfo {
    id: "ins-2d",
    display: names::INS_2D,
    kind: Kind::Baseline,
    summary: "planar strapdown INS (ground robot)",
    config_section: Some("baselines.ins-2d"),
    colour: PALETTE[6],
    paper_row: Some("2D INS"),
    pointwise: false,
    covariance: false,
    platforms: &[Platform::Robot],
    fit: Fit::Nothing,
    train: None,
    run: run_ins_2d,
    navigate: navigate_baseline,
    show_config: baseline_config,
};

/// The row of `ins-3d`.
pub const INS_3D: MethodInfo = MethodInfo {
    id: "ins-3d",
    display: names::INS_3D,
    kind: Kind::Baseline,
    summary: "3D strapdown INS on the full Earth model (AUV)",
    config_section: Some("baselines.ins-3d"),
    colour: PALETTE[10],
    paper_row: Some("3D INS"),
    pointwise: false,
    covariance: false,
    platforms: &[Platform::Auv],
    fit: Fit::Nothing,
    train: None,
    run: run_ins_3d,
    navigate: navigate_baseline,
    show_config: baseline_config,
};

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
