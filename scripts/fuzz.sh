#!/usr/bin/env bash
# Fuzzes the parsers of untrusted input with libFuzzer (clang, AddressSanitizer, UndefinedBehaviorSanitizer):
# OBJ files, boundary tangent files, sessions and editor scripts, each for SECONDS (default 60), from seed inputs
# in tests/fuzz/seeds and the bundled assets. Fails on the first crash, leak or sanitizer report (the input is
# left in the build folder as crash-*). Not part of scripts/test.sh (it takes minutes); run it after touching a
# parser. Installs clang and libFuzzer when they are missing.
# Usage: scripts/fuzz.sh [seconds] [build-dir]   (default: 60, build-fuzz)
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
BUILD_DIR=${2:-build-fuzz}
source scripts/lib/install_missing.sh
install_missing clang libfuzzer-14-dev cmake ninja-build
CC=clang CXX=clang++ cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DSPIN_SANITIZE="address,undefined" -DSPIN_FUZZ=ON -DSPIN_BUILD_TESTS=OFF -DSPIN_BUILD_BENCHMARKS=OFF \
  > "$BUILD_DIR.configure.log" 2>&1 || { cat "$BUILD_DIR.configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$(nproc)" --target fuzz_obj fuzz_tangent_file fuzz_session fuzz_script
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1" UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
for target in obj tangent_file session script; do
  corpus="$BUILD_DIR/corpus_$target"
  mkdir -p "$corpus"
  cp tests/fuzz/seeds/$target/* "$corpus"/ 2>/dev/null || true
  if [ "$target" = obj ]; then cp assets/demo/demo_cap.obj "$corpus"/ 2>/dev/null || true; fi
  echo "== fuzz_$target for ${SECONDS_EACH} s"
  (cd "$BUILD_DIR" && "./bin/fuzz_$target" -max_total_time="$SECONDS_EACH" -max_len=65536 -timeout=10 \
    -rss_limit_mb=4096 "corpus_$target" 2>&1 | tail -4)
done
echo "libFuzzer: no crash in any parser"
