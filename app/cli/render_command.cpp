#include "render_command.h"

#include "osmesa_context.h"

#include <GL/gl.h>
#include <algorithm>

namespace spin::cli {

Status renderToPng(const RenderRequest& r, const std::string& path, std::string* warning) {
  std::string error;
  auto context = headless::OsMesaContext::create(r.width, r.height, &error);
  if (!context) return Status::fail(StatusCode::InternalError, error);
  auto renderer = render::Renderer::create(&error);
  if (!renderer) return Status::fail(StatusCode::InternalError, error);
  renderer->setMesh(*r.mesh);
  if (!r.faceMaterial.empty()) {
    const std::vector<std::string> w = renderer->setMaterials(r.materials, r.faceMaterial);
    for (const std::string& line : w)
      if (warning) *warning += (warning->empty() ? "" : "\n") + line;
  }
  if (r.deformed) renderer->updatePositions(render::Surface::Deformed, *r.deformed);
  if (r.rho.size() == r.mesh->nFaces()) renderer->setRho(r.rho);
  if (r.quality.size() == r.mesh->nFaces()) renderer->setQuality(r.quality, 0, 0);

  render::OrbitCamera camera;
  camera.azimuth = r.azimuth;
  camera.elevation = r.elevation;
  camera.orthographic = r.orthographic;
  // Frame what is drawn: both surfaces share one camera in side-by-side mode.
  float c0[3], c1[3], r0 = 0, r1 = 0;
  renderer->bounds(render::Surface::Original, c0, &r0);
  renderer->bounds(render::Surface::Deformed, c1, &r1);
  const bool deformedView = r.options.surface == render::Surface::Deformed && r.deformed;
  if (r.sideBySide)
    camera.frame({c1[0], c1[1], c1[2]}, std::max(r0, r1));
  else if (deformedView)
    camera.frame({c1[0], c1[1], c1[2]}, r1);
  else
    camera.frame({c0[0], c0[1], c0[2]}, r0);

  render::DrawOptions options = r.options;
  if (!r.deformed) options.surface = render::Surface::Original;
  if (r.sideBySide && r.deformed) {
    const int half = r.width / 2;
    options.surface = render::Surface::Original;
    options.colorBar = false;
    render::OrbitCamera left = camera;
    left.target = {c0[0], c0[1], c0[2]};
    renderer->draw(left, options, {0, 0, half, r.height});
    options.surface = render::Surface::Deformed;
    options.colorBar = r.options.colorBar;
    renderer->draw(camera, options, {half, 0, r.width - half, r.height});
  } else {
    renderer->draw(camera, options, {0, 0, r.width, r.height});
  }
  glFinish();
  if (glGetError() != GL_NO_ERROR) return Status::fail(StatusCode::InternalError, "OpenGL reported an error");
  const auto pixels = render::Renderer::readPixels({0, 0, r.width, r.height});
  return render::writePng(path, r.width, r.height, pixels);
}

} // namespace spin::cli
