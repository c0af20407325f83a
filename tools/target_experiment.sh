#!/bin/sh
# The target-based baseline of issue 7 over seeds, on the rigs of the target-less experiment
# (tools/calib_experiment.sh):
#   tools/target_experiment.sh BUILD_DIR WORK_DIR [BOARDS] [SEEDS...]
# per seed: renders the small synthetic world (skipped if WORK_DIR/world_S exists, so the two
# scripts can share worlds), a board set of BOARDS poses (default 24) on that world's rig,
# runs `heatnet calibrate-target`, and scores it with `heatnet calib-compare` on the world's
# day drives (the frames calib-experiment scores), appending one JSON line per seed to
# WORK_DIR/target_results.jsonl.
set -eu
build=$1; work=$2; boards=${3:-24}
shift 2; [ $# -gt 0 ] && shift
seeds=${*:-"1 2 3"}
mkdir -p "$work"
for s in $seeds; do
  world="$work/world_$s"
  [ -f "$world/calibration.json" ] || "$build/heatnet" synth --preset small --seed "$s" --out "$world"
  "$build/heatnet" synth-board --world "$world" --seed "$s" --boards "$boards" --out "$work/board_$s"
  "$build/heatnet" calibrate-target --data "$work/board_$s" --rig "$work/board_$s/rig.json" --out "$work/target_$s.json"
  "$build/heatnet" calib-compare --calib "$work/target_$s.json" --truth "$world/calibration.json" \
    --data "$world/freiburg/train/seq_00_day" --data "$world/freiburg/train/seq_01_day" --json "$work/target_compare_$s.json"
  cat "$work/target_compare_$s.json" >> "$work/target_results.jsonl"
done
