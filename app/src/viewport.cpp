#include "viewport.h"

#include "keymap.h"

#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <glm/glm.hpp>

namespace spin::app {

const char* surfaceModeName(SurfaceMode mode) {
  switch (mode) {
  case SurfaceMode::Original:
    return "original";
  case SurfaceMode::Deformed:
    return "deformed";
  case SurfaceMode::SideBySide:
    return "side by side";
  }
  return "?";
}

Viewport::Viewport(Document& document, Messages& messages) : doc_(document), messages_(messages) {}

void Viewport::attachRenderer(std::unique_ptr<render::Renderer> renderer) {
  renderer_ = std::move(renderer);
  uploadedMesh_ = 0; // everything again
  upload();
}

void Viewport::setFramebufferScale(float x, float y) {
  scaleX_ = x > 0 ? x : 1.0f;
  scaleY_ = y > 0 ? y : 1.0f;
}

void Viewport::setSceneRect(const Rect& rect) {
  sceneRect_ = rect;
  const bool split = surfaceMode == SurfaceMode::SideBySide;
  // Into or out of side by side: each view is half or twice as wide, so the surfaces are framed again for it.
  if ((needsFrame_ || split != framedSplit_) && sceneRect_.w > 0 && sceneRect_.h > 0) frameAll();
}

// === Framing

void Viewport::boundsOf(bool deformed, Eigen::Vector3d& center, double& radius) const {
  center.setZero();
  radius = 1.0;
  if (!doc_.loaded()) return;
  const Eigen::MatrixX3d& P = deformed && doc_.hasDeformed ? doc_.deformed : doc_.mesh->V;
  if (P.rows() == 0) return;
  const Eigen::RowVector3d lo = P.colwise().minCoeff(), hi = P.colwise().maxCoeff();
  center = (0.5 * (lo + hi)).transpose();
  radius = std::max((P.rowwise() - center.transpose()).rowwise().norm().maxCoeff(), 1e-9);
}

void Viewport::frameAll() {
  Eigen::Vector3d c0, c1;
  double r0 = 1, r1 = 1;
  boundsOf(false, c0, r0);
  boundsOf(true, c1, r1);
  Eigen::Vector3d c = surfaceMode == SurfaceMode::Original ? c0 : c1;
  double r = surfaceMode == SurfaceMode::Original ? r0 : r1;
  if (surfaceMode == SurfaceMode::SideBySide) r = std::max(r0, r1) + 0.5 * (c1 - c0).norm();
  // OrbitCamera::frame fits the vertical field of view; a narrow view (side by side) needs the horizontal one.
  float w = sceneRect_.w > 0 ? sceneRect_.w : 16.0f, h = sceneRect_.h > 0 ? sceneRect_.h : 10.0f;
  if (surfaceMode == SurfaceMode::SideBySide) w /= 2;
  const float aspect = w / h;
  if (aspect < 1.0f) r /= aspect;
  // Before the first layout the aspect is a guess: frame again once the panels have laid out the view.
  needsFrame_ = !(sceneRect_.w > 0 && sceneRect_.h > 0);
  framedSplit_ = surfaceMode == SurfaceMode::SideBySide;
  camera.frame(glm::vec3(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z())),
               static_cast<float>(r));
}

void Viewport::meshChanged() {
  const bool orthographic = camera.orthographic;
  camera = render::OrbitCamera{};
  camera.orthographic = orthographic;
  frameAll();
  frameOnFirstSolution_ = true;
  dragButton_ = -1;
  pendingPick_.reset();
}

void Viewport::solutionShown() {
  if (!frameOnFirstSolution_) return;
  frameAll(); // the deformed surface may be larger than the original the camera was framed to
  frameOnFirstSolution_ = false;
}

std::vector<std::pair<render::Surface, render::Viewport>> Viewport::layout(const render::Viewport& area) const {
  switch (surfaceMode) {
  case SurfaceMode::Original:
    return {{render::Surface::Original, area}};
  case SurfaceMode::Deformed:
    return {{render::Surface::Deformed, area}};
  case SurfaceMode::SideBySide: {
    const int half = area.width / 2;
    const render::Surface left = targetBeside && doc_.target ? render::Surface::Target : render::Surface::Original;
    return {{left, {area.x, area.y, half, area.height}},
            {render::Surface::Deformed, {area.x + half, area.y, area.width - half, area.height}}};
  }
  }
  return {};
}

float Viewport::pointsPerUnit() const {
  return sceneRect_.h / std::max(camera.viewHeight(), 1e-12f);
}

// === Picking and navigation

std::optional<SurfaceHit> Viewport::pick(float windowX, float windowY) const {
  if (!doc_.loaded() || framebufferHeight_ <= 0) return std::nullopt;
  const int px = static_cast<int>(windowX * scaleX_);
  const int py = framebufferHeight_ - 1 - static_cast<int>(windowY * scaleY_);
  for (const auto& [surface, vp] : layout(sceneViewport_)) {
    if (px < vp.x || py < vp.y || px >= vp.x + vp.width || py >= vp.y + vp.height) continue;
    if (surface == render::Surface::Target) return std::nullopt; // a target is shown, not painted
    // The ray through the pixel, from the near to the far plane.
    const float aspect = static_cast<float>(vp.width) / static_cast<float>(vp.height);
    const glm::mat4 inverse = glm::inverse(camera.projection(aspect) * camera.view());
    const float nx = (px + 0.5f - vp.x) / vp.width * 2.0f - 1.0f, ny = (py + 0.5f - vp.y) / vp.height * 2.0f - 1.0f;
    glm::vec4 a = inverse * glm::vec4(nx, ny, -1.0f, 1.0f), b = inverse * glm::vec4(nx, ny, 1.0f, 1.0f);
    a /= a.w;
    b /= b.w;
    Ray ray;
    ray.origin = Eigen::Vector3d(a.x, a.y, a.z);
    ray.direction = Eigen::Vector3d(b.x - a.x, b.y - a.y, b.z - a.z);
    const bool deformed = surface == render::Surface::Deformed && doc_.hasDeformed;
    if (deformed && (bvhMeshVersion_ != doc_.meshVersion || bvhDeformedRevision_ != doc_.deformedRevision)) {
      if (bvhMeshVersion_ != doc_.meshVersion) bvhDeformed_ = doc_.bvh;
      bvhDeformed_.refit(doc_.deformed);
      bvhMeshVersion_ = doc_.meshVersion;
      bvhDeformedRevision_ = doc_.deformedRevision;
    }
    SurfaceHit hit = (deformed ? bvhDeformed_ : doc_.bvh).raycast(ray);
    if (!hit.hit) return std::nullopt;
    if (doc_.painter) hit.point = doc_.painter->originalPoint(hit);
    return hit;
  }
  return std::nullopt;
}

std::optional<render::Surface> Viewport::surfaceAt(float windowX, float windowY) const {
  if (framebufferHeight_ <= 0) return std::nullopt;
  const int px = static_cast<int>(windowX * scaleX_);
  const int py = framebufferHeight_ - 1 - static_cast<int>(windowY * scaleY_);
  for (const auto& [surface, vp] : layout(sceneViewport_))
    if (px >= vp.x && py >= vp.y && px < vp.x + vp.width && py < vp.y + vp.height) return surface;
  return std::nullopt;
}

std::optional<Eigen::Vector2f> Viewport::toWindow(const Eigen::Vector3d& point, render::Surface surface) const {
  if (framebufferHeight_ <= 0) return std::nullopt;
  for (const auto& [shown, vp] : layout(sceneViewport_)) {
    if (shown != surface || vp.width <= 0 || vp.height <= 0) continue;
    const float aspect = static_cast<float>(vp.width) / static_cast<float>(vp.height);
    const glm::vec4 clip =
        camera.projection(aspect) * camera.view() *
        glm::vec4(static_cast<float>(point.x()), static_cast<float>(point.y()), static_cast<float>(point.z()), 1.0f);
    if (clip.w <= 1e-9f) return std::nullopt;
    const float px = vp.x + (clip.x / clip.w + 1.0f) * 0.5f * vp.width;
    const float py = vp.y + (clip.y / clip.w + 1.0f) * 0.5f * vp.height; // framebuffer pixels, origin bottom-left
    return Eigen::Vector2f(px / scaleX_, (framebufferHeight_ - py) / scaleY_);
  }
  return std::nullopt;
}

void Viewport::navigate(const ImGuiIO& io, bool overScene) {
  if (dragButton_ < 0 && overScene) {
    for (int button : {0, 2}) {
      if (!ImGui::IsMouseClicked(button)) continue;
      dragButton_ = button;
      // SpinPaint: middle or Shift+left pans, left orbits. Blender: middle orbits, Shift+middle pans,
      // Ctrl+middle zooms (left as in SpinPaint, so the brush and the handles work the same).
      if (button == 2 && keymapPreset() == KeymapPreset::Blender)
        dragMode_ = io.KeyShift ? DragMode::Pan : io.KeyCtrl ? DragMode::Zoom : DragMode::Orbit;
      else
        dragMode_ = button == 2 || io.KeyShift ? DragMode::Pan : DragMode::Orbit;
      break;
    }
  }
  if (dragButton_ >= 0) {
    if (!io.MouseDown[dragButton_]) {
      dragButton_ = -1;
    } else if (io.MouseDelta.x != 0.0f || io.MouseDelta.y != 0.0f) {
      frameOnFirstSolution_ = false;
      standIn_.noteMotion();
      const float h = std::max(sceneRect_.h, 1.0f);
      if (dragMode_ == DragMode::Pan)
        camera.pan(2.0f * io.MouseDelta.x / h, -2.0f * io.MouseDelta.y / h);
      else if (dragMode_ == DragMode::Zoom) // up: closer, a factor of e per window height
        camera.zoom(std::exp(3.0f * io.MouseDelta.y / h));
      else
        camera.orbit(-0.35f * io.MouseDelta.x, 0.35f * io.MouseDelta.y);
    }
  }
  if (overScene && io.MouseWheel != 0.0f) {
    camera.zoom(std::pow(0.88f, io.MouseWheel));
    frameOnFirstSolution_ = false;
    standIn_.noteMotion();
  }
  if (overScene && ImGui::IsMouseDoubleClicked(0)) {
    pendingPick_ = std::make_pair(io.MousePos.x, io.MousePos.y);
    frameOnFirstSolution_ = false;
  }
}

void Viewport::pickOrbitCenter(float windowX, float windowY) {
  const int px = static_cast<int>(windowX * scaleX_);
  const int py = framebufferHeight_ - 1 - static_cast<int>(windowY * scaleY_);
  for (const auto& [surface, vp] : layout(sceneViewport_)) {
    if (px < vp.x || py < vp.y || px >= vp.x + vp.width || py >= vp.y + vp.height) continue;
    const float depth = render::Renderer::readDepth(px, py);
    if (!(depth < 1.0f)) return; // background: keep the centre
    const float aspect = static_cast<float>(vp.width) / static_cast<float>(vp.height);
    const glm::mat4 inverse = glm::inverse(camera.projection(aspect) * camera.view());
    const glm::vec4 ndc((px + 0.5f - vp.x) / vp.width * 2.0f - 1.0f, (py + 0.5f - vp.y) / vp.height * 2.0f - 1.0f,
                        depth * 2.0f - 1.0f, 1.0f);
    glm::vec4 world = inverse * ndc;
    if (std::abs(world.w) < 1e-12f) return;
    world /= world.w;
    const glm::vec3 point(world);
    const float distance = glm::length(camera.eye() - point);
    camera.target = point;
    if (!camera.orthographic && distance > 0) camera.distance = distance;
    return;
  }
}

// === Drawing

void Viewport::upload() {
  if (!renderer_ || !doc_.loaded()) return;
  const bool fresh = uploadedMesh_ != doc_.meshVersion;
  if (fresh) {
    renderer_->setMesh(*doc_.mesh);
    // Every material its own texture or Kd colour; one that cannot be read shows the checker.
    std::vector<int> faceMaterial = render::faceMaterialsOf(doc_.model, *doc_.mesh);
    for (const std::string& w : renderer_->setMaterials(render::materialsOf(doc_.model), faceMaterial)) {
      doc_.info.textureMissing = true;
      messages_.warning(w);
    }
    uploadedMesh_ = doc_.meshVersion;
    standIn_.meshChanged(doc_.mesh, std::move(faceMaterial)); // setMesh dropped the last one's
    uploadedRho_ = uploadedMask_ = uploadedDeformed_ = uploadedTarget_ = ~std::uint64_t(0);
  }
  standIn_.poll(*renderer_);
  if (uploadedRho_ != doc_.rhoRevision) {
    if (doc_.rho.size() == doc_.mesh->nFaces()) renderer_->setRho(doc_.effectiveRho());
    uploadedRho_ = doc_.rhoRevision;
  }
  if (uploadedDeformed_ != doc_.deformedRevision) {
    if (doc_.hasDeformed) {
      renderer_->updatePositions(render::Surface::Deformed, doc_.deformed);
      if (doc_.quality.size() == doc_.mesh->nFaces()) renderer_->setQuality(doc_.quality, 0, 0);
    } else if (!fresh) { // setMesh put both surfaces at the original positions
      renderer_->updatePositions(render::Surface::Deformed, doc_.mesh->V);
    }
    uploadedDeformed_ = doc_.deformedRevision;
  }
  if (uploadedTarget_ != doc_.targetRevision) {
    if (doc_.target && doc_.target->rows() == doc_.mesh->nVertices())
      renderer_->updatePositions(render::Surface::Target, *doc_.target);
    uploadedTarget_ = doc_.targetRevision;
  }
  if (uploadedMask_ != doc_.maskRevision) {
    // The mask, as the weights of the face tint the mask tool asks for (MaskTool::decorate).
    renderer_->setFaceTint(doc_.mask.size() == doc_.mesh->nFaces() ? doc_.mask : Eigen::VectorXd());
    uploadedMask_ = doc_.maskRevision;
  }
}

void Viewport::drawScene(int framebufferWidth, int framebufferHeight, const Decorate& decorate) {
  render::Viewport area;
  area.x = static_cast<int>(std::lround(sceneRect_.x * scaleX_));
  area.width = static_cast<int>(std::lround(sceneRect_.w * scaleX_));
  area.height = static_cast<int>(std::lround(sceneRect_.h * scaleY_));
  area.y = framebufferHeight - static_cast<int>(std::lround(sceneRect_.y * scaleY_)) - area.height;
  area.width = std::min(area.width, framebufferWidth - area.x);
  sceneViewport_ = area;
  framebufferHeight_ = framebufferHeight;
  if (!renderer_ || area.width <= 0 || area.height <= 0) {
    pendingPick_.reset();
    return;
  }
  upload();
  // While the view moves, a large mesh's slow frames give way to its stand-in's; a frame of the mesh is timed
  // (glFinish: a GPU's frames too) after the uploads that waited, to decide the next moving frames.
  const bool coarse = standIn_.choose(*renderer_, pendingPick_.has_value()); // a double-click reads the depth
  const bool timed = !coarse && standIn_.timesFrames(*renderer_);
  if (timed) renderer_->catchUp();
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& [surface, viewport] : layout(area)) {
    render::DrawOptions o = draw;
    o.surface = surface;
    o.standIn = coarse;
    if (surfaceMode == SurfaceMode::SideBySide && surface != render::Surface::Deformed) o.colorBar = false;
    if (decorate) decorate(o);
    renderer_->draw(camera, o, viewport);
  }
  if (timed) {
    render::Renderer::finish();
    standIn_.fullFrameTook(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  if (pendingPick_) {
    pickOrbitCenter(pendingPick_->first, pendingPick_->second);
    pendingPick_.reset();
  }
}

Status Viewport::screenshot(const std::string& path, const ScreenshotOptions& options, const Decorate& decorate) {
  int w = options.width > 0 ? options.width : sceneViewport_.width;
  int h = options.height > 0 ? options.height : sceneViewport_.height;
  if (w <= 0 || h <= 0) w = 1280, h = 800;
  if (!renderer_) return Status::fail(StatusCode::InternalError, "no renderer (the editor runs without a window)");
  if (w > 16384 || h > 16384) return Status::invalid("the screenshot size is too large");
  upload();
  // Offscreen: the panels stay out of the picture and the alpha channel is the background's.
  std::vector<std::uint8_t> pixels;
  Status s = render::Renderer::renderOffscreen(
      w, h,
      [&](const render::Viewport& target) {
        render::DrawOptions o = draw;
        o.transparentBackground = options.transparentBackground;
        for (const auto& [surface, viewport] : layout(target)) {
          render::DrawOptions part = o;
          part.surface = surface;
          if (surfaceMode == SurfaceMode::SideBySide && surface != render::Surface::Deformed) part.colorBar = false;
          if (decorate) decorate(part);
          renderer_->draw(camera, part, viewport);
        }
      },
      pixels);
  if (s.ok()) s = render::writePng(path, w, h, pixels);
  return s;
}

} // namespace spin::app
