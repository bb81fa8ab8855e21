#!/usr/bin/env bash
# Installs what is missing, builds, and runs SpinPaint's main job on the bundled demo: the editor on the demo
# sphere with the demo rho image. Without a display it runs the same job headless: the statistics of the
# spin transformation, the deformed mesh (out/demo-deformed.obj) and a picture of it (out/demo.png).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
if [ -n "${DISPLAY:-}${WAYLAND_DISPLAY:-}" ]; then
  exec ./build/bin/spinpaint assets/demo/demo.obj --rho-image assets/demo/demo_rho.png "$@"
fi
echo "run: no display (DISPLAY is unset): running the demo headless instead of the editor"
mkdir -p out
./build/bin/spinpaint-cli info assets/demo/demo.obj
./build/bin/spinpaint-cli apply assets/demo/demo.obj --rho-image assets/demo/demo_rho.png -o out/demo-deformed.obj
./build/bin/spinpaint-cli render assets/demo/demo.obj --rho-image assets/demo/demo_rho.png --surface both \
  --size 1200x600 -o out/demo.png
