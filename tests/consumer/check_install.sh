#!/usr/bin/env bash
# The installed package as a user meets it: `cmake --install` of this build into a scratch prefix, then
#  - the installed programs answer --version with the project's version and run from the prefix (the CLI on the
#    installed demo; the editor opens the installed demo with --demo under Xvfb when xvfb-run is there);
#  - the desktop entry, the MIME package and the icon are installed;
#  - the Python package imports from PREFIX/lib/python3.X/site-packages alone and solves the installed demo;
#  - a separate project (tests/consumer) finds the package with find_package(SpinPaint), links SpinPaint::core,
#    builds, and its solve passes its geometric checks.
# Usage: check_install.sh BUILD_DIR SOURCE_DIR SCRATCH_DIR VERSION
set -euo pipefail
BUILD=$1 SRC=$2 SCRATCH=$3 VERSION=$4
rm -rf "$SCRATCH"
mkdir -p "$SCRATCH"
PREFIX=$SCRATCH/prefix
cmake --install "$BUILD" --prefix "$PREFIX" > "$SCRATCH/install.log"
fail() { echo "check_install: $*" >&2; exit 1; }

for f in bin/spinpaint-cli share/spinpaint/demo/demo.obj share/spinpaint/demo/demo_rho.png \
  share/spinpaint/demo/demo.mtl share/spinpaint/demo/demo_texture.png include/spin/solver/spin_solver.h \
  include/spin/base/version.h lib/cmake/SpinPaint/SpinPaintConfig.cmake; do
  [ -f "$PREFIX/$f" ] || fail "$f is not installed"
done
# SpinPaint::core links every module of the core, each a static library with its headers in include/spin/NAME/.
for m in base mesh numerics io solver editing jobs; do
  [ -f "$PREFIX/lib/libspinpaint_$m.a" ] || fail "lib/libspinpaint_$m.a is not installed"
  compgen -G "$PREFIX/include/spin/$m/*.h" > /dev/null || fail "include/spin/$m/ holds no header"
done
[ "$("$PREFIX/bin/spinpaint-cli" --version)" = "spinpaint-cli $VERSION" ] || fail "spinpaint-cli --version"
# The CLI from the prefix on the installed demo (nothing of the source or build tree on its path).
(cd "$SCRATCH" && "$PREFIX/bin/spinpaint-cli" info "$PREFIX/share/spinpaint/demo/demo.obj" --json > info.json)
grep -q '"faces": 12288' "$SCRATCH/info.json" || fail "the installed CLI's info of the installed demo"

if [ -f "$BUILD/bin/spinpaint" ]; then
  for f in bin/spinpaint share/applications/spinpaint.desktop share/mime/packages/spinpaint.xml \
    share/icons/hicolor/256x256/apps/spinpaint.png; do
    [ -f "$PREFIX/$f" ] || fail "$f is not installed"
  done
  [ "$("$PREFIX/bin/spinpaint" --version)" = "spinpaint $VERSION" ] || fail "spinpaint --version"
  grep -q '^Exec=spinpaint %f$' "$PREFIX/share/applications/spinpaint.desktop" || fail "the desktop entry's Exec"
  grep -q '^MimeType=.*model/obj;' "$PREFIX/share/applications/spinpaint.desktop" || fail "the desktop entry's types"
  if command -v xvfb-run > /dev/null; then
    # The installed editor finds its demo from its own location: with the source tree's assets out of reach
    # (SPINPAINT_DATA_DIR pointing nowhere is ignored), --demo opens PREFIX/share/spinpaint/demo and solves.
    HOME=$SCRATCH XDG_CONFIG_HOME=$SCRATCH/config XDG_CACHE_HOME=$SCRATCH/cache SPINPAINT_DATA_DIR=/nonexistent \
      xvfb-run -a -s "-screen 0 1024x768x24" "$PREFIX/bin/spinpaint" --demo --solve --no-recent --no-autosave \
      --size 640x480 --screenshot "$SCRATCH/demo.png" > "$SCRATCH/editor.log" 2>&1 ||
      { cat "$SCRATCH/editor.log"; fail "the installed editor on --demo"; }
    [ -s "$SCRATCH/demo.png" ] || fail "the installed editor wrote no screenshot"
  else
    echo "check_install: xvfb-run is not installed: the installed editor's --demo run is skipped"
  fi
fi

# The Python package (built unless -DSPIN_BUILD_PYTHON=OFF): a scratch prefix is none of the interpreter's, so
# under PREFIX/lib/python3.X/site-packages, importable from there alone, by the interpreter it was built for.
if [ -d "$BUILD/python/spinpaint" ]; then
  PY=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$BUILD/CMakeCache.txt")
  SITE=$(echo "$PREFIX"/lib/python3*/site-packages)
  [ -f "$SITE/spinpaint/__init__.py" ] && ls "$SITE"/spinpaint/_core.*.so > /dev/null ||
    fail "the spinpaint Python package is not installed in PREFIX/lib/python3.X/site-packages"
  (cd "$SCRATCH" && PYTHONPATH=$SITE PYTHONDONTWRITEBYTECODE=1 "$PY" -c "
import sys, spinpaint as sp
assert sp.__file__.startswith(sys.argv[1]), sp.__file__
assert sp.__version__ == sys.argv[3], sp.__version__
mesh = sp.read_mesh(sys.argv[2])
r = sp.apply(mesh.V, mesh.F, sp.rho_from_image(mesh, sys.argv[2].replace('demo.obj', 'demo_rho.png'), 5))
assert r.converged and abs(r.q_mean - 1.0097) < 1e-3, r
" "$SITE" "$PREFIX/share/spinpaint/demo/demo.obj" "$VERSION") || fail "the installed Python package"
fi

cmake -S "$SRC/tests/consumer" -B "$SCRATCH/consumer" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$PREFIX" > "$SCRATCH/consumer-configure.log" 2>&1 ||
  { cat "$SCRATCH/consumer-configure.log"; fail "configuring the consumer project"; }
cmake --build "$SCRATCH/consumer" > "$SCRATCH/consumer-build.log" 2>&1 ||
  { cat "$SCRATCH/consumer-build.log"; fail "building the consumer project"; }
"$SCRATCH/consumer/consumer"
echo "check_install: the installed package works"
