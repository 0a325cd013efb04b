#!/usr/bin/env bash
# Leave-one-out benchmark of recordings in pidr-bench's CSV schema (NAME.imu.csv and
# NAME.gt.csv side by side, the layout of a log converted to the truth schema): imports
# them as one robot dataset with the reference noise you give, then runs `benchmark` on each
# leave-one-out split. Each split's report (OUT/loo-NAME/index.html) has every method's PRMSE
# beside the floors and the filters' single-run NEES against their covariance plus the
# reference's noise (docs/physics.md section 5, "On real logs").
#
#   scripts/leave-one-out.sh DIR OUT REFERENCE_SIGMA_M [PROFILE] [METHODS]
#
# DIR: the folder of the recordings; OUT: a new folder; REFERENCE_SIGMA_M: the reference's
# position noise, one sigma per axis in metres (about 0.1 for RTK); PROFILE: default quick;
# METHODS: default the four filters (ekf-nhc,pidr-ekf,pidr-window-ekf,pidr-window-nhc).
# Environment: PRESET, the IMU preset of the map (benchmarks/maps/truth-schema.toml; default
# xsens-dot: `simulate --list` lists them); PIDR_BENCH, the binary (default `cargo run --release -q --`).
set -euo pipefail
if [ $# -lt 3 ]; then
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 2
fi
dir=$1 out=$2 sigma=$3 profile=${4:-quick}
methods=${5:-ekf-nhc,pidr-ekf,pidr-window-ekf,pidr-window-nhc}
here=$(cd "$(dirname "$0")/.." && pwd)
bin=${PIDR_BENCH:-cargo run --manifest-path $here/Cargo.toml --release -q --}
if [ -e "$out" ]; then
  echo "leave-one-out.sh: $out exists; give a new folder" >&2
  exit 2
fi
names=()
for f in "$dir"/*.imu.csv; do
  [ -e "$f" ] || { echo "leave-one-out.sh: no *.imu.csv in $dir" >&2; exit 2; }
  n=$(basename "$f" .imu.csv)
  [ -e "$dir/$n.gt.csv" ] || { echo "leave-one-out.sh: $dir/$n.gt.csv missing" >&2; exit 2; }
  names+=("$n")
done
if [ ${#names[@]} -lt 2 ]; then
  echo "leave-one-out.sh: $dir has ${#names[@]} recording(s); leave-one-out needs 2 or more" >&2
  exit 2
fi
mkdir -p "$out"
sed "s/^preset = .*/preset = \"${PRESET:-xsens-dot}\"/" "$here/benchmarks/maps/truth-schema.toml" \
  > "$out/map.toml"
printf 'position_sigma_m = %s\n' "$sigma" >> "$out/map.toml"
args=()
for n in "${names[@]}"; do
  args+=(--recording "$n=$dir/$n.imu.csv,$dir/$n.gt.csv")
done
$bin import --map "$out/map.toml" "${args[@]}" --platform robot --out "$out/data"
for n in "${names[@]}"; do
  $bin benchmark --dataset "$out/data" --split "loo-$n" --profile "$profile" \
    --methods "$methods" --out "$out/loo-$n"
done
echo "reports: $out/loo-*/index.html (the filters' NEES: the table 'filter consistency on this run')"
