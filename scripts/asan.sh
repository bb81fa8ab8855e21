#!/usr/bin/env bash
# Builds the whole project with clang's AddressSanitizer and UndefinedBehaviorSanitizer in its own build folder and
# runs the whole test suite there; fails on any report (UBSan halts on the first). Leaks inside Mesa are
# suppressed by library (tests/lsan.supp). Called by scripts/test.sh (so by CI) after the normal run; installs
# clang when it is missing. Usage: scripts/asan.sh [clang|gcc] [build-dir]   (default: clang, build-asan or
# build-asan-gcc). CI runs both compilers: each instruments differently and finds different things.
set -euo pipefail
cd "$(dirname "$0")/.."
COMPILER=${1:-clang}
case "$COMPILER" in
  clang) CC=clang CXX=clang++ BUILD_DIR=${2:-build-asan} LINK_FLAGS="" ;;
  # GCC links its sanitizer runtimes dynamically by default, and ASan's must then come first in the process
  # (before the preloaded Mesa driver below): linked statically instead, as clang does.
  gcc) CC=gcc CXX=g++ BUILD_DIR=${2:-build-asan-gcc} LINK_FLAGS="-static-libasan -static-libubsan" ;;
  *) echo "usage: scripts/asan.sh [clang|gcc] [build-dir]" >&2; exit 2 ;;
esac
source scripts/lib/install_missing.sh
if [ "$COMPILER" = clang ]; then install_missing clang; fi
# -O1 and line tables only (CMakeLists adds -g1): a shorter build on 2 cores; reports still name file and line.
CC=$CC CXX=$CXX cmake -S . -B "$BUILD_DIR" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O1" \
  -DCMAKE_EXE_LINKER_FLAGS="$LINK_FLAGS" \
  -DSPIN_SANITIZE="address,undefined" -DSPIN_BUILD_BENCHMARKS=OFF > "$BUILD_DIR.configure.log" 2>&1 ||
  { cat "$BUILD_DIR.configure.log"; exit 1; }
cmake --build "$BUILD_DIR" -j "$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1:detect_stack_use_after_return=0"
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
export OPENBLAS_NUM_THREADS=1 OMP_NUM_THREADS=1
# Mesa's software driver stays loaded (preloaded), so that LeakSanitizer can name it in the stacks of the few
# bytes it never frees once the editor's window closes (else they come from an "unknown module", the unloaded
# driver) and tests/lsan.supp suppresses them by library.
for dri in /usr/lib/*/dri/swrast_dri.so; do [ -e "$dri" ] && export LD_PRELOAD="$dri" && break; done
(cd "$BUILD_DIR" && ctest -j "$(nproc)" --output-on-failure --timeout 600)
echo "AddressSanitizer + UndefinedBehaviorSanitizer ($COMPILER): the test suite ran without a report"
