#!/usr/bin/env bash
# Installs what is missing, builds, and runs SpinPaint's main job on the bundled demo: a spin transformation
# of the demo sphere by the demo rho image, printing its statistics and writing out/demo-deformed.obj.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh build
mkdir -p out
./build/bin/spinpaint-cli info assets/demo/demo.obj
./build/bin/spinpaint-cli apply assets/demo/demo.obj --rho-image assets/demo/demo_rho.png -o out/demo-deformed.obj "$@"
