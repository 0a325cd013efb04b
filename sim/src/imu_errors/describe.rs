//! A human-readable summary of an error model, for reports and logs.

use super::model::{TriadErrors, DEG_PER_H_PER_G, DEG_PER_H_PER_SQRT_H, MILLI_RAD, PPM};
use super::process::GM_ALLAN_PEAK_TAU_OVER_T;
use super::ImuErrorModel;
use nav::units::{
    DEG_PER_H, DEG_PER_S, DEG_PER_SQRT_H, MICRO_G, MILLI_G, MPS_PER_SQRT_H, STANDARD_GRAVITY,
};
use std::fmt::Write;

/// Display units of one triad: (unit name, SI value of one unit) per quantity.
struct Units {
    name: &'static str,
    noise: (&'static str, f64),
    bias: (&'static str, f64),
    rw: (&'static str, f64),
    range: (&'static str, f64),
}

const ACCEL: Units = Units {
    name: "accelerometer",
    noise: ("m/s/sqrt(h) (VRW)", MPS_PER_SQRT_H),
    bias: ("mg", MILLI_G),
    rw: ("ug/sqrt(s)", MICRO_G),
    range: ("g", STANDARD_GRAVITY),
};
const GYRO: Units = Units {
    name: "gyro",
    noise: ("deg/sqrt(h) (ARW)", DEG_PER_SQRT_H),
    bias: ("deg/h", DEG_PER_H),
    rw: ("deg/h/sqrt(h)", DEG_PER_H_PER_SQRT_H),
    range: ("deg/s", DEG_PER_S),
};

fn describe_triad(out: &mut String, t: &TriadErrors, u: &Units) {
    let on = |v: f64| v > 0.0;
    let _ = writeln!(out, "{}:", u.name);
    let line = |out: &mut String, label: &str, text: String| {
        let _ = writeln!(out, "  {label:<22} {text}");
    };
    if on(t.noise_density) {
        line(
            out,
            "white noise",
            format!("{:.4} {}", t.noise_density / u.noise.1, u.noise.0),
        );
    }
    if on(t.bias_instability) {
        line(
            out,
            "bias instability",
            format!(
                "{:.4} {} (GM sigma {:.4}, T = {} s, Allan peak at {:.1} s)",
                t.bias_instability / u.bias.1,
                u.bias.0,
                t.gauss_markov_sigma() / u.bias.1,
                t.correlation_time,
                GM_ALLAN_PEAK_TAU_OVER_T * t.correlation_time
            ),
        );
    }
    if on(t.random_walk) {
        line(
            out,
            "random walk",
            format!("{:.4} {}", t.random_walk / u.rw.1, u.rw.0),
        );
    }
    if on(t.turn_on_sigma) || t.turn_on_fixed.norm() > 0.0 {
        let f = t.turn_on_fixed * (1.0 / u.bias.1);
        line(
            out,
            "turn-on bias",
            format!(
                "sigma {:.4} {} + fixed ({:.4}, {:.4}, {:.4})",
                t.turn_on_sigma / u.bias.1,
                u.bias.0,
                f.x(),
                f.y(),
                f.z()
            ),
        );
    }
    if on(t.scale_factor_sigma) {
        line(
            out,
            "scale factor",
            format!("sigma {:.1} ppm", t.scale_factor_sigma / PPM),
        );
    }
    if on(t.misalignment_sigma) {
        line(
            out,
            "misalignment",
            format!("sigma {:.3} mrad", t.misalignment_sigma / MILLI_RAD),
        );
    }
    if on(t.quantization) {
        line(
            out,
            "quantization (rate)",
            format!("{:e} SI", t.quantization),
        );
    }
    if on(t.increment_quantization) {
        line(
            out,
            "quantization (incr.)",
            format!("{:e} SI", t.increment_quantization),
        );
    }
    if let Some(r) = t.range {
        line(
            out,
            "range",
            format!("+-{:.1} {}", r / u.range.1, u.range.0),
        );
    }
}

impl ImuErrorModel {
    /// A multi-line summary of every active term in datasheet units (terms that are off are not
    /// listed; an ideal model says so).
    pub fn describe(&self) -> String {
        if self.is_ideal() {
            return "ideal IMU (every error term off)\n".to_string();
        }
        let mut out = String::new();
        describe_triad(&mut out, &self.accel, &ACCEL);
        describe_triad(&mut out, &self.gyro, &GYRO);
        if self.g_sensitivity_sigma > 0.0 {
            let _ = writeln!(
                out,
                "  {:<22} sigma {:.3} deg/h/g",
                "g-sensitivity",
                self.g_sensitivity_sigma / DEG_PER_H_PER_G
            );
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::super::ImuErrorSpec;
    use super::*;

    #[test]
    fn describe_lists_active_terms_in_datasheet_units() {
        let mut spec = ImuErrorSpec::default();
        spec.gyro.noise_density_deg_per_s_per_sqrt_hz = 0.007;
        spec.accel.bias_instability_mg = 0.03;
        spec.accel.bias_correlation_time_s = 100.0;
        let m = ImuErrorModel::from_spec(&spec, "").unwrap();
        let d = m.describe();
        assert!(d.contains("0.4200 deg/sqrt(h)"), "{d}");
        assert!(d.contains("0.0300 mg"), "{d}");
        assert!(!d.contains("random walk"), "{d}");
        assert!(ImuErrorModel::ideal().describe().contains("ideal"));
    }
}
