#!/usr/bin/env bash
# The README's first command: install, build, and run heatnet's main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
./build/heatnet devices
