//! EKF-NHC's heading against its own uncertainty: on the simulated robot's paper-protocol test
//! runs R2 and R5 (Monte Carlo runs 1-3), the yaw error, its 1-sigma, the horizontal position
//! error and its 1-sigma, and the gyro z bias 1-sigma, every 50 s, with the configured NHC sigma
//! (0.02 m/s) and a tight one (0.003 m/s), each without and with the observability constraint
//! (`[ekf-nhc.filter] observability_constrained`). docs/physics.md section 5 ("The NHC's
//! noise" and "The observability constraint") quotes it.
//!
//! ```text
//! cargo run --release -p benchmarks --example ekf_nhc_heading
//! ```

use benchmarks::data::simulated::load_dataset;

fn main() -> anyhow::Result<()> {
    let cfg = baselines::BaselinesConfig::default();
    for run in [1u64, 2, 3] {
        let records = load_dataset("rosbot", run)?;
        for name in ["R2", "R5"] {
            let rec = &records[name];
            for (sigma_mps, constrained) in
                [(0.02, false), (0.003, false), (0.02, true), (0.003, true)]
            {
                let params = benchmarks::methods::ekf_nhc::ekf_nhc_params(&cfg, rec)?
                    .with_nhc_sigmas(sigma_mps, sigma_mps)?;
                let params =
                    params.with_filter(params.filter().with_observability_constraint(constrained));
                let mut filter = baselines::ekf::EkfNhc::new(params);
                let mut rows = Vec::new();
                let truth = &rec.truth;
                filter.run_observed(&rec.imu, &rec.initial(), |k, ekf| {
                    if k % 6000 == 0 && k > 0 && k < truth.len() {
                        let e = ekf.error_against(&truth[k], None);
                        let p = ekf.covariance();
                        rows.push(format!(
                            "t {:5.0} s  yaw error {:6.2} deg, sigma {:5.2} deg | position error {:5.2} m, sigma {:5.2} m | gyro z bias sigma {:6.1} deg/h",
                            truth[k].t,
                            e[baselines::ekf::ATT + 2].to_degrees(),
                            p[(baselines::ekf::ATT + 2, baselines::ekf::ATT + 2)]
                                .sqrt()
                                .to_degrees(),
                            e[0].hypot(e[1]),
                            (p[(0, 0)] + p[(1, 1)]).sqrt(),
                            p[(baselines::ekf::BG + 2, baselines::ekf::BG + 2)]
                                .sqrt()
                                .to_degrees()
                                * 3600.0
                        ));
                    }
                    Ok(())
                })?;
                println!("run {run}, {name}, NHC sigma {sigma_mps} m/s, observability-constrained {constrained}");
                for r in rows {
                    println!("  {r}");
                }
            }
        }
    }
    Ok(())
}
