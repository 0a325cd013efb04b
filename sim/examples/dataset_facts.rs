//! Prints the facts that define each built-in dataset: per trajectory the duration, the
//! commanded motion's natural duration, the path length over ground (3D and horizontal), the
//! mean speed, and the run's drawn current and speed factor; per split the cumulative path
//! lengths. The numbers in the `sim::datasets` docs come from here.
//!
//! `cargo run --release -p sim --example dataset_facts -- [DATASET ...] [--runs N]`

use sim::datasets;
use sim::simulate::simulate_ideal;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut names: Vec<String> = Vec::new();
    let mut runs = 1u64;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        if a == "--runs" {
            runs = args.next().ok_or("--runs needs a number")?.parse()?;
        } else {
            names.push(a);
        }
    }
    if names.is_empty() {
        names = datasets::dataset_names()
            .iter()
            .map(|s| s.to_string())
            .collect();
    }
    for name in names {
        let ds = datasets::dataset(&name)?;
        println!("# {name}: {}", ds.description);
        for run in 0..runs {
            let mut lengths = std::collections::BTreeMap::new();
            for t in &ds.trajectories {
                let s = datasets::scenario(&t.scenario)?;
                let truth = simulate_ideal(&s, run)?;
                let (mut d3, mut d2) = (0.0, 0.0);
                for w in truth.kinematics.windows(2) {
                    let d = w[1].p_n - w[0].p_n;
                    d3 += d.norm();
                    d2 += d.x().hypot(d.y());
                }
                let motion = s.motion_of_run(run);
                let water = through_water_m(&motion, s.duration_s());
                let env = motion.environment().clone();
                let current = env.current.as_ref().map_or(0.0, |c| c.mean_n.norm());
                let factor = env.speed.as_ref().map_or(1.0, |v| v.factor);
                println!(
                    "run {run} {:>4} {:>20}: {:6.1} s (natural {:6.1} s), path {:7.1} m 3D {:7.1} m horizontal {:7.1} m through the water, mean speed {:.3} m/s, current {:.3} m/s, speed factor {:.3}",
                    t.name,
                    t.scenario,
                    s.duration_s(),
                    s.motion().natural_duration(),
                    d3,
                    d2,
                    water,
                    d3 / s.duration_s(),
                    current,
                    factor
                );
                lengths.insert(t.name.clone(), (d3, water));
            }
            for split in &ds.splits {
                let sum = |v: &[String], w: bool| {
                    v.iter()
                        .map(|n| if w { lengths[n].1 } else { lengths[n].0 })
                        .sum::<f64>()
                };
                println!(
                    "run {run} split {}: training {:.1} m over ground, {:.1} m through the water ({} trajectories); test {:.1} m, {:.1} m ({})",
                    split.name,
                    sum(&split.train, false),
                    sum(&split.train, true),
                    split.train.len(),
                    sum(&split.test, false),
                    sum(&split.test, true),
                    split.test.len()
                );
            }
        }
    }
    Ok(())
}

/// Distance flown through the medium over [0, duration] \[m\]: the speed channel (speed
/// variation included, current excluded) integrated by the trapezoid rule at 100 Hz.
fn through_water_m(motion: &sim::motion::Motion, duration: f64) -> f64 {
    let n = (duration * 100.0).round() as usize;
    let mut hint = 0;
    let speeds: Vec<f64> = (0..=n)
        .map(|k| motion.state(k as f64 / 100.0, &mut hint).speed)
        .collect();
    speeds.windows(2).map(|w| 0.5 * (w[0] + w[1]) / 100.0).sum()
}
