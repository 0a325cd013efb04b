//! One IMU, two output streams: the rate samples (`imu-<name>.csv`) and the increments
//! (`imu-<name>-increments.csv`) of a simulated IMU come from one error realisation (turn-on
//! bias, bias instability, random walk, white noise, every constant), so that integrating
//! either stream gives the same navigation to within the discretisation error. Before the two
//! streams shared their bias paths, one 3D INS run on each stream of `auv-t10` ended 43 m apart
//! after 396 s, 3 % of the drift.

use nav::state::FullState;
use nav::strapdown::{integrate_increments, integrate_rates, FullMechanization};
use nav::LocalFrame;

#[test]
fn rates_and_increments_of_one_imu_navigate_alike() {
    let scenario = sim::datasets::scenario("auv-t10").expect("built-in");
    let out = sim::simulate(&scenario, 0).expect("simulates");
    let frame = LocalFrame::new(scenario.origin());
    let truth = out.truth_trajectory();
    let imu = &out.imus[0];
    assert_eq!(imu.rates.len(), imu.increments.len() + 1);
    let init = FullState::from_pose(&truth[0], &frame);
    let m = FullMechanization;
    let by_rates = integrate_rates(&m, init, &imu.rates);
    let by_increments = integrate_increments(&m, init, &imu.increments);
    let mut drift: f64 = 0.0;
    let mut apart: f64 = 0.0;
    for ((t, r), i) in truth.iter().zip(&by_rates).zip(&by_increments) {
        let (pr, pi) = (r.to_pose(&frame).p_n, i.to_pose(&frame).p_n);
        drift = drift.max((pr - t.p_n).norm());
        apart = apart.max((pr - pi).norm());
    }
    eprintln!("auv-t10: INS drift {drift:.1} m, rates vs increments {apart:.3} m");
    assert!(drift > 50.0, "the test needs a drifting INS: {drift} m");
    assert!(
        apart < 0.01 * drift,
        "the two streams are two sensors: {apart:.2} m apart for {drift:.1} m of drift"
    );
}
