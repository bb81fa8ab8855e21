#!/usr/bin/env bash
# Builds the Google Benchmark programs (the `benchmarks` target, not in the default build) and runs them.
#   scripts/bench.sh [build-dir]            every benchmark of every program (long: the large-mesh rows take
#                                           minutes and several GB; docs/performance.md has the figures)
#   scripts/bench.sh --smoke [build-dir]    each program once on its smallest case (CI: they build and run)
# and then the Python module's benchmark (tests/bench/bench_python.py) where the module is built.
# A single program or row: build/bin/spin_bench_solver --benchmark_filter='BM_Setup/48'.
set -euo pipefail
cd "$(dirname "$0")/.."
SMOKE=0
if [ "${1:-}" = --smoke ]; then SMOKE=1; shift; fi
BUILD_DIR=${1:-build}
cmake --build "$BUILD_DIR" -j "$(nproc)" --target benchmarks
declare -A SMALLEST=(
  [spin_bench_solver]='^BM_Setup/48/' [spin_bench_commands]='^BM_LowPass/48/' [spin_bench_boundary]='^BM_DragPreview/68/'
  [spin_bench_render]='^BM_FrameTextured/92/' [spin_bench_editor]='^BM_FilterAmount/48/'
  [spin_bench_latency]='^BM_DabToScreen/48/0/'
)
for program in "${!SMALLEST[@]}"; do
  exe="$BUILD_DIR/bin/$program"
  [ -x "$exe" ] || continue # built without the GUI
  if [ $SMOKE = 1 ]; then
    echo "== $program (smoke: ${SMALLEST[$program]})"
    out=$("$exe" --benchmark_filter="${SMALLEST[$program]}" 2>&1) || { echo "$out"; exit 1; }
    echo "$out" | grep -q '^BM_' || { echo "$out"; echo "bench: $program ran no benchmark" >&2; exit 1; }
    echo "$out" | grep '^BM_'
  else
    echo "== $program"
    "$exe"
  fi
done
# The Python module's Solver reused (tests/bench/bench_python.py), where the module is built.
if [ -d "$BUILD_DIR/python/spinpaint" ]; then
  PY=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$BUILD_DIR/CMakeCache.txt")
  echo "== bench_python.py"
  if [ $SMOKE = 1 ]; then
    PYTHONPATH="$BUILD_DIR/python" "$PY" tests/bench/bench_python.py --smoke
  else
    PYTHONPATH="$BUILD_DIR/python" "$PY" tests/bench/bench_python.py
  fi
fi
