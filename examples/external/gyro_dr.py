#!/usr/bin/env python3
"""An outside method for pidr-bench, in Python with the standard library only.

Gyro dead reckoning: the heading is integrated from the z gyro, starting from the first GT
sample's yaw; the vehicle moves forward at one speed learned from the training trajectories
(the mean of their GT speeds), level, without sideslip. It is the suite's motion-prior floor
written as an outside method: a template for your own.

    gyro_dr.py train --list TRAIN_LIST.csv --model MODEL_DIR
    gyro_dr.py navigate --imu IMU.csv --gt0 GT0.csv --model MODEL_DIR --out OUT.csv

Files (the suite writes and reads them; see benchmarks/src/external.rs):
- TRAIN_LIST.csv: name,imu,gt per training trajectory (paths to CSVs in the suite's schema)
- IMU.csv: t_s,f_x_mps2,f_y_mps2,f_z_mps2,w_x_radps,w_y_radps,w_z_radps (body FRD)
- GT0.csv: the first GT sample (t_s,north_m,east_m,down_m,v_north_mps,...,yaw_rad)
- OUT.csv: t_s,north_m,east_m,down_m (the other columns of the truth schema are optional)
"""

import argparse
import csv
import json
import math
import os
import sys


def read_rows(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def train(args):
    speeds = []
    with open(args.list, newline="") as f:
        for entry in csv.DictReader(f):
            gt = read_rows(entry["gt"])
            speeds += [math.hypot(r["v_north_mps"], r["v_east_mps"]) for r in gt]
    if not speeds:
        sys.exit("no GT samples in the training list")
    os.makedirs(args.model, exist_ok=True)
    with open(os.path.join(args.model, "speed.json"), "w") as f:
        json.dump({"speed_mps": sum(speeds) / len(speeds)}, f)


def navigate(args):
    with open(os.path.join(args.model, "speed.json")) as f:
        speed = json.load(f)["speed_mps"]
    imu = read_rows(args.imu)
    gt0 = read_rows(args.gt0)[0]
    yaw, n, e, d = gt0["yaw_rad"], gt0["north_m"], gt0["east_m"], gt0["down_m"]
    with open(args.out, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["t_s", "north_m", "east_m", "down_m"])
        prev = None
        for s in imu:
            if s["t_s"] < gt0["t_s"] - 1e-9:
                continue
            if prev is not None:
                dt = s["t_s"] - prev["t_s"]
                yaw += 0.5 * (s["w_z_radps"] + prev["w_z_radps"]) * dt
                n += speed * math.cos(yaw) * dt
                e += speed * math.sin(yaw) * dt
            out.writerow([repr(s["t_s"]), repr(n), repr(e), repr(d)])
            prev = s


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    t = sub.add_parser("train")
    t.add_argument("--list", required=True)
    t.add_argument("--model", required=True)
    nv = sub.add_parser("navigate")
    nv.add_argument("--imu", required=True)
    nv.add_argument("--gt0", required=True)
    nv.add_argument("--model", required=True)
    nv.add_argument("--out", required=True)
    args = p.parse_args()
    train(args) if args.cmd == "train" else navigate(args)


if __name__ == "__main__":
    main()
