"""Times the simulator's and the mechanization's work in pyins (PyPI `python-ins`), for the
ratios in the notes of issue 2. A measuring tool, not part of the product:

    python3 -m venv venv-pyins && venv-pyins/bin/pip install python-ins
    taskset -c 0 venv-pyins/bin/python benchmarks/peers/pyins_throughput.py [seconds]

Work timed, on a 100 Hz, full-Earth trajectory of `seconds` (default 400, as auv-t10):
  1. truth -> ideal IMU: pyins.sim.generate_imu (rates) from a smooth NED-velocity trajectory;
  2. errors: pyins.inertial_sensor.apply_imu_parameters (transform, bias, white noise, bias walk);
  3. increments: pyins.strapdown.compute_increments_from_imu (coning and sculling);
  4. full mechanization: pyins.strapdown.Integrator.integrate (numba; WGS-84, Earth rate,
     transport rate, trapezoidal position), after one warm-up call that compiles it.
Each is the median of 5 runs; the output is one line per item in samples (steps) per second.
Compare with `cargo bench -p benchmarks --bench simulator` pinned to the same core.
"""
import statistics
import sys
import time

import numpy as np
import pyins
from pyins import inertial_sensor, sim, strapdown


def median_time(f, runs=5):
    times = []
    out = None
    for _ in range(runs):
        t0 = time.perf_counter()
        out = f()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def main():
    seconds = float(sys.argv[1]) if len(sys.argv) > 1 else 400.0
    dt = 0.01
    lla0 = [32.8, 35.0, 0.0]
    gen = lambda: sim.generate_sine_velocity_motion(
        dt, seconds, lla0, [1.0, 0.5, 0.05], velocity_change_amplitude=[0.5, 0.5, 0.1])
    t_gen, (trajectory, imu) = median_time(gen)
    n = len(imu)
    gyro = inertial_sensor.Parameters(bias=np.full(3, 1e-4), noise=1e-5, bias_walk=1e-6, rng=0)
    accel = inertial_sensor.Parameters(bias=np.full(3, 1e-3), noise=1e-3, bias_walk=1e-5, rng=1)
    t_err, imu_meas = median_time(
        lambda: inertial_sensor.apply_imu_parameters(imu, 'rate', gyro, accel))
    t_inc, increments = median_time(
        lambda: strapdown.compute_increments_from_imu(imu_meas, 'rate'))
    pva0 = trajectory.iloc[0]
    strapdown.Integrator(pva0).integrate(increments.iloc[:100])  # numba compilation
    t_int, _ = median_time(lambda: strapdown.Integrator(pva0).integrate(increments))
    m = len(increments)
    print(f"pyins {getattr(pyins, '__version__', '?')}, {n} samples at 100 Hz")
    print(f"truth -> ideal IMU (generate_imu): {n / t_gen / 1e6:.3f} M samples/s")
    print(f"errors (apply_imu_parameters): {n / t_err / 1e6:.3f} M samples/s")
    print(f"truth + ideal IMU + errors: {n / (t_gen + t_err) / 1e6:.3f} M samples/s")
    print(f"increments (compute_increments_from_imu): {m / t_inc / 1e6:.3f} M samples/s")
    print(f"full mechanization (Integrator.integrate): {m / t_int / 1e6:.3f} M steps/s")


if __name__ == "__main__":
    main()
