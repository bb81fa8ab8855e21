#pragma once
// The 3-D view between the panels: the camera, the draw options, which surface is shown (original, deformed or
// both side by side), the layout, picking (rays through the BVHs), camera navigation and drawing.
//
// Drawing is lazy: the viewport compares the document's revisions with what it uploaded last and sends only what
// changed (a new mesh, rho, the mask, the solution) before it draws, so editing code never touches the renderer.
// Without a renderer (the UI tests) nothing is drawn, and layout and picking still work.

#include "document.h"
#include "messages.h"
#include "stand_in_display.h"

#include "spin/editing/brush.h"
#include "spin/mesh/bvh.h"
#include "spin/render/camera.h"
#include "spin/render/renderer.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

struct ImGuiIO;

namespace spin::app {

enum class SurfaceMode { Original, Deformed, SideBySide };
const char* surfaceModeName(SurfaceMode mode);

/// A rectangle in window coordinates (points), origin top-left.
struct Rect {
  float x = 0, y = 0, w = 0, h = 0;
  bool contains(float px, float py) const { return px >= x && py >= y && px < x + w && py < y + h; }
};

struct ScreenshotOptions {
  bool transparentBackground = false;
  int width = 0, height = 0; // pixels; 0 = the size of the scene view
};

/// Export in the original frame and units, or normalised: the bounding box centred at the origin and the
/// largest distance from that centre 1 (the same similarity for every vertex, so the shape is the same).
enum class ExportFrame { Original, Normalised };

class Viewport {
public:
  /// What tools add to a draw (the brush ring, ...).
  using Decorate = std::function<void(render::DrawOptions&)>;

  Viewport(Document& document, Messages& messages);

  // === GL (optional)
  void attachRenderer(std::unique_ptr<render::Renderer> renderer);
  void releaseRenderer() { renderer_.reset(); }
  bool hasRenderer() const { return renderer_ != nullptr; }
  const render::Renderer* renderer() const { return renderer_.get(); }

  // === What is shown
  render::OrbitCamera camera;
  render::DrawOptions draw;
  SurfaceMode surfaceMode = SurfaceMode::Deformed;
  /// Side by side shows the document's target (a projection's) on the left instead of the original.
  bool targetBeside = false;

  // === Layout (set by the panels every frame)
  void setFramebufferScale(float x, float y);
  void setSceneRect(const Rect& rect);
  const Rect& sceneRect() const { return sceneRect_; }
  /// Frames the shown surfaces (again once the panels have laid out the view, when they have not yet).
  void frameAll();
  /// A new mesh: camera reset (orthographic kept), framed, and framed again on its first solution.
  void meshChanged();
  /// After a new solution: frames once after a load (until the user moves the camera).
  void solutionShown();
  /// A session's camera: no automatic framing.
  void keepCamera() {
    frameOnFirstSolution_ = false, needsFrame_ = false;
    framedSplit_ = surfaceMode == SurfaceMode::SideBySide;
  }
  /// Bounding sphere (box centre, largest distance) of the original or the deformed surface.
  void boundsOf(bool deformed, Eigen::Vector3d& center, double& radius) const;

  // === Input
  /// The surface point under window coordinates (original or deformed view), mapped to the original surface.
  std::optional<SurfaceHit> pick(float windowX, float windowY) const;
  /// The surface laid out under window coordinates (nothing outside the view).
  std::optional<render::Surface> surfaceAt(float windowX, float windowY) const;
  /// Window coordinates (points) of a point drawn on `surface` (in that surface's coordinates) where it is laid
  /// out now; nothing where it is not shown or the point is behind the camera. Needs a drawn scene.
  std::optional<Eigen::Vector2f> toWindow(const Eigen::Vector3d& point, render::Surface surface) const;
  /// Orbit, pan, zoom and double-click from ImGui's mouse state (overScene: the cursor is over the view and
  /// ImGui does not want the mouse).
  void navigate(const ImGuiIO& io, bool overScene);
  /// A camera drag that started in the scene is in progress.
  bool dragging() const { return dragButton_ >= 0; }
  /// The on-screen size (points) of a length at the orbit target's depth.
  float pointsPerUnit() const;

  // === The stand-in of a large mesh, drawn while the view moves (stand_in_display.h)
  StandInDisplay& standIn() { return standIn_; }
  const StandInDisplay& standIn() const { return standIn_; }
  /// Something moves what the view shows (a brush dab): the next frames may draw the stand-in.
  void noteMotion() { standIn_.noteMotion(); }

  // === Drawing (GL context of the renderer)
  /// Draws into the view left between the panels of a framebuffer of the given size (pixels).
  void drawScene(int framebufferWidth, int framebufferHeight, const Decorate& decorate);
  /// Renders the scene (without the panels) offscreen and writes a PNG.
  Status screenshot(const std::string& path, const ScreenshotOptions& options, const Decorate& decorate = nullptr);
  /// Uploads what changed in the document (called by drawScene; for tests and benchmarks too).
  void upload();

private:
  std::vector<std::pair<render::Surface, render::Viewport>> layout(const render::Viewport& area) const;
  void pickOrbitCenter(float windowX, float windowY);

  Document& doc_; // the viewport marks a texture that fails to load as missing
  Messages& messages_;
  std::unique_ptr<render::Renderer> renderer_;
  Rect sceneRect_;                 // the 3-D view between the panels
  render::Viewport sceneViewport_; // the same in framebuffer pixels, set by drawScene()
  float scaleX_ = 1.0f, scaleY_ = 1.0f;
  int framebufferHeight_ = 0;
  bool needsFrame_ = false;           // frame all once the view's size is known (after a load)
  bool frameOnFirstSolution_ = false; // after a load, until the user moves the camera
  bool framedSplit_ = false;          // whether the camera was framed for side by side (half-width views)
  int dragButton_ = -1;               // mouse button of a drag that started in the scene, -1 = none
  enum class DragMode { Orbit, Pan, Zoom };
  DragMode dragMode_ = DragMode::Orbit;
  std::optional<std::pair<float, float>> pendingPick_; // window coordinates of a double-click
  // Ray casts on the deformed surface: the original's BVH refit lazily to each new solution.
  mutable TriangleBvh bvhDeformed_;
  StandInDisplay standIn_;
  mutable std::uint64_t bvhDeformedRevision_ = 0, bvhMeshVersion_ = 0;
  // What the renderer holds.
  std::uint64_t uploadedMesh_ = 0, uploadedRho_ = 0, uploadedMask_ = 0, uploadedDeformed_ = 0, uploadedTarget_ = 0;
};

} // namespace spin::app
