#!/usr/bin/env bash
# The README's second command: install, build, and run the whole test suite on the chosen
# Vulkan device (lavapipe on CPU machines) with the validation layers on.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
export HEATNET_VALIDATE=1 HEATNET_POISON=1 MESA_SHADER_CACHE_DISABLE=true
cd build
ctest -j"$(nproc)" --output-on-failure --timeout 900 "$@"
