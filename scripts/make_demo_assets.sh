#!/usr/bin/env bash
# Regenerates the bundled demo (assets/demo/) with the project's own generator: a textured cube sphere
# (demo.obj + demo.mtl), its texture (a graticule, demo_texture.png) and a rho image of bumps (demo_rho.png),
# both painted on the sphere through the cube-sphere atlas. Run after building.
set -euo pipefail
cd "$(dirname "$0")/.."
CLI=${CLI:-build/bin/spinpaint-cli}
"$CLI" generate demo --resolution 32 -o assets/demo
