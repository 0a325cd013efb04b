//! Times the paper-configuration training step (median of N steps after warm-up) for the fused
//! and the graph implementation on synthetic data.
//! usage: cargo run --release -p pidr --example step_timing [steps]
use mimalloc::MiMalloc;
#[global_allocator]
static GLOBAL: MiMalloc = MiMalloc;

#[path = "../tests/common/mod.rs"]
mod common;

use pidr::{Implementation, ModelKind, PidrSpec, Trainer};
use std::time::Instant;

fn main() {
    let steps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200);
    let m = common::Motion::circle();
    let data = vec![
        common::trajectory("a", &m, 300.0, 120.0, 24, &common::ImuErrors::mems(1, 1.0)),
        common::trajectory("b", &m, 300.0, 120.0, 24, &common::ImuErrors::mems(2, -1.0)),
    ];
    for imp in std::env::args()
        .nth(2)
        .map(|s| {
            if s == "graph" {
                vec![Implementation::Graph]
            } else {
                vec![Implementation::Fused]
            }
        })
        .unwrap_or(vec![Implementation::Fused, Implementation::Graph])
    {
        let mut spec = PidrSpec::default();
        spec.training.implementation = Some(imp);
        let config = spec.check().unwrap();
        let mut tr = Trainer::new(&config, ModelKind::Pidr, &data).unwrap();
        for _ in 0..10 {
            tr.step().unwrap();
        }
        let cpu0 = cpu_seconds();
        let mut ts = Vec::with_capacity(steps);
        let mut last = 0.0;
        for _ in 0..steps {
            let t0 = Instant::now();
            last = tr.step().unwrap().loss.total;
            ts.push(t0.elapsed().as_secs_f64() * 1e3);
        }
        let cpu = (cpu_seconds() - cpu0) * 1e3 / steps as f64;
        ts.sort_by(|a, b| a.total_cmp(b));
        println!(
            "{imp:?}: step median {:.3} ms  min {:.3} ms  cpu {cpu:.3} ms/step  (final loss {last:.4})",
            ts[ts.len() / 2],
            ts[0]
        );
    }
}

/// User + system CPU time of this process (all threads) \[s\], from /proc/self/stat.
fn cpu_seconds() -> f64 {
    let s = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let rest = s.rsplit(')').next().unwrap_or("");
    let f: Vec<f64> = rest
        .split_whitespace()
        .map(|x| x.parse().unwrap_or(0.0))
        .collect();
    // fields 14 and 15 (1-based) are utime and stime; `rest` starts at field 3
    (f.get(11).copied().unwrap_or(0.0) + f.get(12).copied().unwrap_or(0.0)) / 100.0
}
