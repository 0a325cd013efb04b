//! The `auv-template` dataset: 13 missions T1-T13 that all fly one survey pattern from one
//! launch point, with small per-mission variations. It is the structure under which a map from
//! the time since launch to position can work (every mission is nearly at the same place at the
//! same time), so PiDR on this dataset beside `auv` shows what the paper's AUV number requires
//! of the data.
//!
//! | choice | value | why |
//! |---|---|---|
//! | pattern | launch at 5 m depth heading north; 70 m dive to 15 m, right 90 deg, 20 m, right 90 deg, 70 m, left 90 deg, 20 m, left 90 deg, 40 m climb to 10 m (turn radius 15 m) | a short lawnmower survey, the commonest AUV mission |
//! | speed | 0.76 m/s through the water for every mission, then the `auv` speed variation (per-mission factor 3 %, fluctuation 1 %) | the paper's mean mission speed (2983 m over 10 missions of 6.6 min); the variation is the same as on `auv` |
//! | heading | start heading 0 deg plus an offset in [-2, +2] deg per mission (table below) | a vehicle aligned on the surface before the dive: compass-grade alignment (assumed) |
//! | timing | 2-6 s at rest before accelerating over 10 s (table below) | launch timing differs by seconds between dives (assumed) |
//! | current | magnitude uniform on [0, 0.05] m/s, direction uniform, 0.5 cm/s slow variation | a sheltered survey site; with `auv`'s 0-0.3 m/s the pattern would be smeared by up to 120 m and the template lost |
//! | IMU, GT, Earth model, duration | as `auv` | only the motion differs |
//!
//! Per-mission variations (mission i = 1..13, golden-ratio sequence u_i = frac(i 0.618034)):
//! heading offset 4 (u_i - 0.5) deg, rest before launch 2 + 4 frac(i 0.381966) s. They are
//! fixed per mission (the speed and current draws vary per run).
//!
//! Splits as `auv` (same trajectory names), so the same tables apply.

use super::auv::{mission_scenario, DURATION_S};
use super::{DatasetTrajectory, Platform};
use crate::environment::{CurrentSpec, SpeedVariationSpec};
use crate::scenario::ScenarioSpec;
use crate::trajectory::{LegSpec, MissionSpec};
use crate::Result;

/// Number of missions.
const MISSIONS: usize = 13;
/// Nominal speed through the water [m/s].
const SPEED_MPS: f64 = 0.76;
/// The pattern: turn before the leg \[deg\], leg length \[m\], depth at its end \[m\].
const PATTERN: [(f64, f64, Option<f64>); 5] = [
    (0.0, 70.0, Some(15.0)),
    (90.0, 20.0, None),
    (90.0, 70.0, None),
    (-90.0, 20.0, None),
    (-90.0, 40.0, Some(10.0)),
];
/// Launch depth \[m\].
const LAUNCH_DEPTH_M: f64 = 5.0;
/// Largest heading offset magnitude \[deg\].
const HEADING_OFFSET_DEG: f64 = 2.0;
/// Rest before launch: shortest \[s\] and spread \[s\].
const REST_MIN_S: f64 = 2.0;
const REST_SPREAD_S: f64 = 4.0;
/// Range of the current magnitude [m/s] and its slow-variation sigma [m/s].
const CURRENT_MPS: [f64; 2] = [0.0, 0.05];
const CURRENT_VARIATION_MPS: f64 = 0.005;
/// Seed of mission 1 (the others follow).
const FIRST_SEED: u64 = 301;

fn frac(x: f64) -> f64 {
    x - x.floor()
}

/// Heading offset \[deg\] and rest before launch \[s\] of mission `i` (1-based).
pub(super) fn variation(i: usize) -> (f64, f64) {
    let u = frac(i as f64 * 0.618_034);
    let w = frac(i as f64 * 0.381_966);
    (
        2.0 * HEADING_OFFSET_DEG * (u - 0.5),
        REST_MIN_S + REST_SPREAD_S * w,
    )
}

pub(super) fn scenario_names() -> Vec<String> {
    (1..=MISSIONS)
        .map(|i| format!("auv-template-t{i:02}"))
        .collect()
}

pub(super) fn spec(name: &str) -> Result<Option<ScenarioSpec>> {
    let Some(k) = scenario_names().iter().position(|n| n == name) else {
        return Ok(None);
    };
    let i = k + 1;
    let (heading, rest) = variation(i);
    let mission = MissionSpec {
        start_position_m: [0.0, 0.0, LAUNCH_DEPTH_M],
        start_heading_deg: heading,
        speed_mps: SPEED_MPS,
        start_still_s: rest,
        turn_radius_m: 15.0,
        max_pitch_deg: 10.0,
        pitch_ramp_s: 5.0,
        speed_ramp_s: 10.0,
        legs: PATTERN
            .iter()
            .map(|&(turn_deg, length_m, depth_m)| LegSpec {
                turn_deg,
                length_m,
                depth_m,
                speed_mps: None,
            })
            .collect(),
    };
    let current = CurrentSpec {
        speed_mps: CURRENT_MPS,
        variation_sigma_mps: CURRENT_VARIATION_MPS,
        ..CurrentSpec::default()
    };
    Ok(Some(mission_scenario(
        name,
        format!(
            "AUV template survey T{i} ({:.1} min, heading offset {heading:.2} deg, {rest:.2} s rest)",
            DURATION_S / 60.0
        ),
        FIRST_SEED + k as u64,
        mission,
        Some(current),
        Some(SpeedVariationSpec::default()),
    )?))
}

pub(super) fn dataset() -> super::Dataset {
    let auv = super::auv::dataset();
    super::Dataset {
        name: "auv-template".into(),
        platform: Platform::Auv,
        description: "AUV template surveys T1-T13: one pattern from one launch point, small per-mission variations; splits as auv".into(),
        trajectories: (1..=MISSIONS)
            .map(|i| DatasetTrajectory {
                name: format!("T{i}"),
                scenario: format!("auv-template-t{i:02}"),
                imu: "ins".into(),
            })
            .collect(),
        splits: auv.splits,
    }
}
