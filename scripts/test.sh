#!/usr/bin/env bash
# Installs what is missing, builds, and runs the test suite (CTest). Exits non-zero when any test fails.
# The heavier checks are scripts of their own (docs/testing.md): scripts/tsan.sh, scripts/fuzz.sh,
# scripts/asan.sh and scripts/bench.sh; CI (.ci/run) runs this and then them.
# Usage: scripts/test.sh [build-dir]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}
bash scripts/setup.sh "$BUILD_DIR"
# The set-up installed Xvfb, so the window tests must run: their fixture fails instead of skipping where
# xvfb-run is missing (a run that lost it does not pass without them). SPIN_REQUIRE_WINDOW_TESTS=0 lets them skip.
export SPIN_REQUIRE_WINDOW_TESTS=${SPIN_REQUIRE_WINDOW_TESTS:-1}
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" --timeout 900
