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
# The whole suite again under AddressSanitizer + UndefinedBehaviorSanitizer, failing on any report: clang, then
# GCC (each instruments differently).
bash scripts/asan.sh clang
bash scripts/asan.sh gcc
