#!/usr/bin/env bash
# Installs heatnet's build and test dependencies from Debian 12's archive.
# Idempotent: packages already present are skipped, so a second run is quick.
set -euo pipefail
packages=(
  build-essential cmake ninja-build pkg-config
  mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers vulkan-tools
  glslang-tools spirv-tools
  libeigen3-dev libopencv-dev libglm-dev catch2
  nlohmann-json3-dev libcli11-dev
  python3 python3-numpy python3-torch  # tools/ converters and the PyTorch cross-checks
  libopenblas0  # a fast libblas.so.3 for PyTorch (tools/bench_torch_conv.py); Debian's default is the reference BLAS
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  sudo=""; [[ $(id -u) -ne 0 ]] && sudo="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo apt-get update -qq
  $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
