#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite (CTest). Exits non-zero when any test fails.
# Usage: scripts/test.sh [build-dir]   (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-build}
bash scripts/setup.sh "$BUILD_DIR"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$(nproc)" --timeout 900
# The solver thread's tests again, under ThreadSanitizer.
bash scripts/tsan.sh
# Every parser of untrusted input under libFuzzer (ASan + UBSan), 60 s each from the seeds, a fixed random seed.
bash scripts/fuzz.sh 60
# Not yet here (issue 12: one flaky OpenBLAS crash under ASan to settle first): scripts/asan.sh, the whole suite
# under AddressSanitizer + UndefinedBehaviorSanitizer.
