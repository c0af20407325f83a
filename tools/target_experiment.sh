#!/bin/sh
# The target-based baseline of issue 7 over seeds, on the rigs of the target-less experiment
# (tools/calib_experiment.sh):
#   tools/target_experiment.sh BUILD_DIR WORK_DIR [BOARDS] [SEEDS...]
# per seed: renders the small synthetic world (skipped if WORK_DIR/world_S exists, so the two
# scripts can share worlds), a board set of BOARDS poses (default 24) on that world's rig,
# runs `heatnet calibrate-target`, and scores it with `heatnet calib-compare` on the world's
# day drives (the frames calib-experiment scores), appending one JSON line per seed to
# WORK_DIR/target_results.jsonl. With FULL=1 in the environment, the same on the full-size rig
# of the same seed (1920x650 RGB, 640x512 thermal; about 3 min a seed here), scored on the
# small world's depth (the presets share their geometry) in full-size thermal pixels:
# WORK_DIR/target_results_full.jsonl.
set -eu
build=$1; work=$2; boards=${3:-24}
shift 2; [ $# -gt 0 ] && shift
seeds=${*:-"1 2 3"}
mkdir -p "$work"
for s in $seeds; do
  world="$work/world_$s"
  [ -f "$world/calibration.json" ] || "$build/heatnet" synth --preset small --seed "$s" --out "$world"
  days="--data $world/freiburg/train/seq_00_day --data $world/freiburg/train/seq_01_day"
  "$build/heatnet" synth-board --world "$world" --seed "$s" --boards "$boards" --out "$work/board_$s"
  "$build/heatnet" calibrate-target --data "$work/board_$s" --rig "$work/board_$s/rig.json" --out "$work/target_$s.json"
  "$build/heatnet" calib-compare --calib "$work/target_$s.json" --truth "$world/calibration.json" $days \
    --json "$work/target_compare_$s.json"
  cat "$work/target_compare_$s.json" >> "$work/target_results.jsonl"
  if [ "${FULL:-0}" = 1 ]; then
    "$build/heatnet" synth-board --preset full --seed "$s" --boards "$boards" --out "$work/board_full_$s"
    "$build/heatnet" calibrate-target --data "$work/board_full_$s" --rig "$work/board_full_$s/rig.json" \
      --out "$work/target_full_$s.json"
    "$build/heatnet" calib-compare --calib "$work/target_full_$s.json" --truth "$work/board_full_$s/calibration.json" \
      --depth-calib "$world/calibration.json" $days --json "$work/target_compare_full_$s.json"
    cat "$work/target_compare_full_$s.json" >> "$work/target_results_full.jsonl"
  fi
done
