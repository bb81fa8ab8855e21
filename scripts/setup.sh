#!/usr/bin/env bash
# Installs the Debian packages SpinPaint needs (only those missing), then configures and builds.
# Usage: scripts/setup.sh [build-dir [target...]]   (default: build, every default target: the programs and the
# tests; benchmarks are the `benchmarks` target). Safe to run again: a ready machine installs nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}
shift || true
TARGETS=()
for t in "$@"; do TARGETS+=(--target "$t"); done

PACKAGES=(
  cmake ninja-build g++ pkg-config zlib1g-dev libpng-dev
  libeigen3-dev libspectra-dev libtinyobjloader-dev libstb-dev nlohmann-json3-dev libtinygltf-dev
  libsuitesparse-dev libopenblas0-pthread libopenblas-dev
  libgtest-dev libbenchmark-dev
  libglfw3-dev libimgui-dev libglm-dev libgl-dev libosmesa6-dev xvfb xauth
  pybind11-dev python3-dev python3-numpy python3-pytest
)

source scripts/lib/install_missing.sh
install_missing "${PACKAGES[@]}"

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}"
cmake --build "$BUILD_DIR" -j "$(nproc)" "${TARGETS[@]}"
