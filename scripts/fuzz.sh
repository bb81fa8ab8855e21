#!/usr/bin/env bash
# Fuzzes the parsers of untrusted input with libFuzzer (clang, AddressSanitizer, UndefinedBehaviorSanitizer):
# OBJ files (with their .mtl, then checked and repaired), PLY, STL, OFF and glTF files (checked and repaired
# alike), rho files, rho / displacement images and texture headers,
# boundary tangent files, sessions and editor scripts, ordering-cache files, each for SECONDS (default 60), from the seeds in
# tests/fuzz/seeds (every class of input that once broke something), the test meshes and the bundled assets, with
# the dictionaries in tests/fuzz/dict. Fails on the first crash, sanitizer report, leak, input slower than 10 s or
# process above 2 GB (sessions: 1 GB, and no allocation over 64 MB); the input is left in the build folder as
# crash-*, leak-*, timeout-* or oom-*: make it a seed and a regression test. Called by .ci/run with 35 s each (11 harnesses); run it longer after touching a
# parser: `bash scripts/fuzz.sh 600`. Installs clang and libFuzzer when they are missing.
# The harnesses live in the clang ASan + UBSan build of scripts/asan.sh (scripts/lib/sanitized_build.sh): after it
# only they are built here; alone, this builds the libraries and the harnesses, not the tests.
# Usage: scripts/fuzz.sh [seconds] [build-dir]   (default: 60, build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH=${1:-60}
BUILD_DIR=${2:-build-asan}
source scripts/lib/install_missing.sh
install_missing clang libfuzzer-14-dev cmake ninja-build
TARGETS=(obj ply stl off gltf rho_file image tangent_file session script ordering_cache)
# A session is read within a budget of values before its JSON tree is built (docs/testing.md, "Hostile
# inputs"): its harness gets half the others' 2 GB (measured peak 520 MB over 60 s, 256 MB of it ASan's
# quarantine) and no single allocation over 64 MB.
SESSION_RSS_MB=1024 SESSION_MALLOC_MB=64
source scripts/lib/sanitized_build.sh
configure_sanitized clang "$BUILD_DIR"
cmake --build "$BUILD_DIR" -j "$(nproc)" --target "${TARGETS[@]/#/fuzz_}"
export ASAN_OPTIONS="detect_leaks=1:allocator_may_return_null=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
for target in "${TARGETS[@]}"; do
  # A fresh corpus from the seeds and a fixed random seed: a run here repeats what CI runs (FUZZ_SEED=0: random).
  corpus="$BUILD_DIR/corpus_$target"
  rm -rf "$corpus"
  mkdir -p "$corpus"
  cp tests/fuzz/seeds/$target/* "$corpus"/ 2>/dev/null || true
  dict=()
  rss=2048 malloc=()
  case $target in
  obj) cp tests/data/*.obj assets/demo/demo_cap.obj "$corpus"/ 2>/dev/null || true; dict=(-dict=tests/fuzz/dict/obj.dict) ;;
  gltf) dict=(-dict=tests/fuzz/dict/json.dict) ;;
  session) dict=(-dict=tests/fuzz/dict/json.dict); rss=$SESSION_RSS_MB; malloc=(-malloc_limit_mb=$SESSION_MALLOC_MB) ;;
  image) cp tests/data/*.ppm "$corpus"/ 2>/dev/null || true ;;
  esac
  echo "== fuzz_$target for ${SECONDS_EACH} s"
  "$BUILD_DIR/bin/fuzz_$target" -seed="${FUZZ_SEED:-1}" -max_total_time="$SECONDS_EACH" -max_len=65536 -timeout=10 \
    -rss_limit_mb="$rss" "${malloc[@]}" \
    -artifact_prefix="$BUILD_DIR/" "${dict[@]}" "$corpus" > "$BUILD_DIR/fuzz_$target.log" 2>&1 ||
    { tail -60 "$BUILD_DIR/fuzz_$target.log"; echo "fuzz_$target failed (log: $BUILD_DIR/fuzz_$target.log)"; exit 1; }
  tail -1 "$BUILD_DIR/fuzz_$target.log"
done
echo "libFuzzer: no crash, leak, timeout or sanitizer report in any parser"
