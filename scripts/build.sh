#!/usr/bin/env bash
# Installs what is missing, configures once and builds (incrementally) into build/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
if [[ ! -f build/build.ninja ]]; then
  cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHEATNET_WERROR=ON >/dev/null
fi
ninja -C build
