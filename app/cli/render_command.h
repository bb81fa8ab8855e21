#pragma once
// The GL side of `spinpaint-cli render`: an OSMesa context, the renderer, one picture written as PNG.

#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/render/renderer.h"

#include <Eigen/Core>
#include <string>

namespace spin::cli {

struct RenderRequest {
  const TriMesh* mesh = nullptr;
  std::vector<render::MaterialDraw> materials; // the texture view's materials (render::materialsOf)
  std::vector<int> faceMaterial;               // per triangle, -1 for none
  const Eigen::MatrixX3d* deformed = nullptr;  // nullptr: only the original surface exists
  Eigen::VectorXd rho;                         // per face, may be empty
  Eigen::VectorXd quality;                     // per face, may be empty
  render::DrawOptions options;
  bool sideBySide = false; // original left, deformed right, same camera
  int width = 800, height = 600;
  float azimuth = 30, elevation = 20;
  bool orthographic = false;
};

/// Renders headless and writes `path` atomically. The message of a failed texture load comes back in *warning.
Status renderToPng(const RenderRequest& request, const std::string& path, std::string* warning);

} // namespace spin::cli
