// spinpaint-cli generate: test meshes, the demo rho image and the bundled demo

#include "cli.h"

#include "spin/io/demo_assets.h"
#include "spin/io/image.h"
#include "spin/mesh/primitives.h"

#include <iostream>

namespace spin::cli {

// === generate
int cmdGenerate(int argc, char** argv) {
  const Args a = parseArgs(argc, argv, 2, {"-o", "--resolution"}, {});
  if (!a.error.empty()) return usageError(a.error);
  if (a.positional.size() != 1 || !a.has("-o")) return usageError("generate takes a kind and -o OUT.obj");
  int n = 0;
  if (a.has("--resolution") && !parseInt(a.get("--resolution"), n)) return usageError("--resolution needs N > 0");
  const std::string kind = a.positional[0];
  if (kind == "demo") {
    if (n % 2) return usageError("generate demo needs an even --resolution");
    const Status s = writeDemoAssets(a.get("-o"), n ? n : 32);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    return kExitOk;
  }
  ObjModel model;
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  if (kind == "uv-sphere") {
    n = n ? n : 32;
    model = uvSphere(2 * n, n);
  } else if (kind == "icosphere") {
    icosahedralSphere(n ? n : 20, V, F);
    model = modelFromArrays(V, F);
  } else if (kind == "bumps-image") {
    const GrayImage img = bumpsImage(n ? n : 512);
    const Status s = writeGrayPng(a.get("-o"), img);
    if (!s.ok()) return fail(exitCodeFor(s), s.message);
    return kExitOk;
  } else if (kind == "cube-sphere") {
    cubeSphere(n ? n : 48, V, F);
    model = modelFromArrays(V, F);
  } else {
    return usageError("unknown kind '" + kind + "' (uv-sphere, icosphere, cube-sphere, bumps-image, demo)");
  }
  const Status s = writeMesh(a.get("-o"), model, model.positions);
  if (!s.ok()) return fail(exitCodeFor(s), s.message);
  return kExitOk;
}

} // namespace spin::cli
