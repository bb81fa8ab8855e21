#pragma once
// The bundled demo (assets/demo/, `spinpaint-cli generate demo`) and the demo rho image, synthesised here: a
// textured cube sphere with conformal texture coordinates (a stereographic atlas), its graticule texture and a
// rho image of raised and lowered bumps, both painted on the sphere through the same atlas.

#include "spin/base/status.h"
#include "spin/io/image.h"

#include <string>

namespace spin {

/// Writes demo.obj, demo.mtl, demo_texture.png (a graticule: hue by longitude, lines every 15 degrees),
/// demo_rho.png (14 bumps on a Fibonacci lattice) and demo_cap.obj (the northern hemisphere of demo.obj, with its
/// texture: an open mesh for boundary editing) into `folder` (made when missing); N is the cube sphere's
/// resolution (even).
Status writeDemoAssets(const std::string& folder, int N);

/// A resolution x resolution rho image: gray 0.5 (no change) with raised and lowered smooth bumps away from the
/// poles of a latitude-longitude parameterisation (longitude wraps).
GrayImage bumpsImage(int resolution);

} // namespace spin
