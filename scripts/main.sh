#!/usr/bin/env bash
# The README's first command: install, build, and run heatnet's main job: the whole HeatNet
# method and its ablation on the synthetic world (heatnet demo).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/heatnet demo --preset small --out "${HEATNET_DEMO_OUT:-heatnet-demo-$(date +%Y%m%d-%H%M%S)}" "$@"
