#!/usr/bin/env bash
# Regenerates the bundled demo (assets/demo/) with the project's own generator. Run after building.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${CLI:-build/bin/spinpaint-cli}
mkdir -p assets/demo
"$CLI" generate uv-sphere --resolution 48 -o assets/demo/sphere.obj
"$CLI" generate bumps-image --resolution 512 -o assets/demo/bumps.png
