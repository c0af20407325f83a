#!/bin/sh
# The accuracy experiment of the target-less calibration (issue 7) over seeds:
#   tools/calib_experiment.sh BUILD_DIR WORK_DIR SCHEDULE DEPTH [ITERATIONS] [SEEDS...]
# renders the small synthetic world per seed (its rig's rotation differs per seed), then runs
# `heatnet calib-experiment` on its day drives and appends one JSON line per seed to
# WORK_DIR/results.jsonl. SCHEDULE auto is calibrate's default. EDGE_SCALE=centred|matched|fixed
# picks the loss's edge scale (centred, the default), OCCLUSION=0 keeps the pixels hidden from
# the thermal camera (masked by default), FIXED_SUPPORT=1 fixes the loss's pixels per stage
# (--fixed-support).
set -eu
edge=${EDGE_SCALE:-centred}
occlusion="--occlusion"; tag="_occ"
[ "${OCCLUSION:-1}" = 0 ] && occlusion="--no-occlusion" && tag=""
[ "${FIXED_SUPPORT:-0}" = 1 ] && occlusion="$occlusion --fixed-support" && tag="${tag}_fs"
build=$1; work=$2; schedule=$3; depth=$4; iterations=${5:-0}
shift 4; [ $# -gt 0 ] && shift
seeds=${*:-"1 2 3"}
mkdir -p "$work"
for s in $seeds; do
  world="$work/world_$s"
  [ -f "$world/calibration.json" ] || "$build/heatnet" synth --preset small --seed "$s" --out "$world"
  "$build/heatnet" calib-experiment --data "$world/freiburg/train/seq_00_day" --data "$world/freiburg/train/seq_01_day" \
    --truth "$world/calibration.json" --schedule "$schedule" --depth "$depth" --iterations "$iterations" --seed "$s" \
    --edge-scale "$edge" $occlusion --json "$work/result_${schedule}_${depth}_${edge}${tag}_$s.json"
  cat "$work/result_${schedule}_${depth}_${edge}${tag}_$s.json" >> "$work/results.jsonl"
done
