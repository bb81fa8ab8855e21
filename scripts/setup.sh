#!/usr/bin/env bash
# Installs the Debian packages SpinPaint needs (only those missing), then configures and builds.
# Usage: scripts/setup.sh [build-dir]   (default: build). Safe to run again: a ready machine installs nothing.
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}

PACKAGES=(
  cmake ninja-build g++ pkg-config zlib1g-dev libpng-dev
  libeigen3-dev libspectra-dev libtinyobjloader-dev libstb-dev nlohmann-json3-dev
  libsuitesparse-dev libopenblas0-pthread libopenblas-dev
  libgtest-dev libbenchmark-dev
  libglfw3-dev libimgui-dev libglm-dev libgl-dev libosmesa6-dev xvfb xauth
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg -s "$p" 2>/dev/null | grep -q '^Status: install ok installed'; then missing+=("$p"); fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing missing Debian packages: ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE="${CMAKE_BUILD_TYPE:-Release}"
cmake --build "$BUILD_DIR" -j "$(nproc)"
