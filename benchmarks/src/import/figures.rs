//! The IMU figures of an imported recording, which every filter uses: estimated from the
//! static window where the log has one, else the map's preset.
//!
//! | figure | static window | preset only |
//! |---|---|---|
//! | white-noise densities | N from the window's Allan deviation ([`super::statics`]), root mean square over the axes | the preset's |
//! | accelerometer turn-on bias | the preset's turn-on sigma and fixed bias (a static window cannot tell a bias from a tilt) | the same |
//! | gyro turn-on bias | calibrated: what is left, the standard error N_g / sqrt(T) of the window's mean over T; not calibrated: the bias measured there | the preset's turn-on sigma and fixed bias |
//!
//! A preset that gives no turn-on bias (the Xsens DOT's datasheet gives only the in-run
//! stability, an Allan floor far below a MEMS part's turn-on bias) leaves the accelerometer's
//! figure absent: a filter then keeps its own configured initial sigma instead of being told
//! the bias is the in-run stability. The in-run stability itself stays the filter's.
//!
//! Neither a static window nor a preset: no figures, and the methods that need them say so
//! when `benchmark` starts.

use super::map::ImportMap;
use super::statics::StaticWindow;
use crate::dataset_dir::ImuFiguresEntry;
use anyhow::Result;
use nav::units::{MICRO_G, MILLI_G};

/// The root mean square of three values.
fn rms(x: [f64; 3]) -> f64 {
    ((x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) / 3.0).sqrt()
}

/// One axis's turn-on bias sigma of a triad: turn-on sigma and fixed turn-on bias combined;
/// `None` where the preset gives neither.
fn turn_on(t: &sim::imu_errors::TriadErrors) -> Option<f64> {
    let fixed = t.turn_on_fixed().norm() / 3f64.sqrt();
    let s = (t.turn_on_sigma().powi(2) + fixed * fixed).sqrt();
    (s > 0.0).then_some(s)
}

/// The figures of one recording (see the module doc).
///
/// # Errors
/// A preset that does not load.
pub fn figures(map: &ImportMap, window: Option<&StaticWindow>) -> Result<Option<ImuFiguresEntry>> {
    let preset = map.preset()?;
    let model = preset.as_ref().map(|p| p.model()).transpose()?;
    let preset_name = preset.as_ref().map(|p| p.name.clone());
    Ok(match (window, &model) {
        (Some(w), _) => {
            let na = rms(w.accel_noise_density);
            let ng = rms(w.gyro_noise_density);
            let gyro_bias = if map.imu.calibrate_gyro {
                ng / w.duration().max(1e-9).sqrt()
            } else {
                rms(w.w_mean)
            };
            let accel_bias = model.as_ref().and_then(|m| turn_on(m.accel()));
            Some(ImuFiguresEntry {
                source: format!(
                    "white noise from the static window {:.1}..{:.1} s (Allan deviation at tau = min({} s, window / 4)); accelerometer turn-on bias {}; gyro turn-on bias {}",
                    w.t_s[0],
                    w.t_s[1],
                    map.statics.noise_tau_s,
                    match (&preset_name, accel_bias) {
                        (Some(n), Some(_)) => format!("from the preset {n}"),
                        (Some(n), None) => format!("not given (not observable at rest, and the preset {n} gives none)"),
                        (None, _) => "not given (not observable at rest, and no imu.preset)".into(),
                    },
                    if map.imu.calibrate_gyro {
                        "the standard error of the window's mean (calibrated)"
                    } else {
                        "as measured over the window (not calibrated)"
                    }
                ),
                accel_noise_density_ug_per_rthz: na / MICRO_G,
                gyro_noise_density_deg_per_s_per_rthz: ng.to_degrees(),
                accel_turn_on_bias_mg: accel_bias.map(|b| b / MILLI_G),
                gyro_turn_on_bias_deg_per_s: gyro_bias.to_degrees(),
                accel_noise_density_per_axis_ug_per_rthz: Some(w.accel_noise_density.map(|x| x / MICRO_G)),
                gyro_noise_density_per_axis_deg_per_s_per_rthz: Some(w.gyro_noise_density.map(f64::to_degrees)),
            })
        }
        (None, Some(m)) => Some(ImuFiguresEntry {
            source: format!(
                "the preset {} (the log has no static window)",
                preset_name.unwrap_or_default()
            ),
            accel_noise_density_ug_per_rthz: m.accel().noise_density() / MICRO_G,
            gyro_noise_density_deg_per_s_per_rthz: m.gyro().noise_density().to_degrees(),
            accel_turn_on_bias_mg: turn_on(m.accel()).map(|b| b / MILLI_G),
            gyro_turn_on_bias_deg_per_s: turn_on(m.gyro()).unwrap_or(0.0).to_degrees(),
            accel_noise_density_per_axis_ug_per_rthz: None,
            gyro_noise_density_per_axis_deg_per_s_per_rthz: None,
        }),
        (None, None) => None,
    })
}
