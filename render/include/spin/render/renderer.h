#pragma once
// Draws a TriMesh, original or deformed, into whatever OpenGL 3.3 core context is current (a GLFW window in the
// editor, OSMesa in the CLI and the tests). Knows nothing of GLFW, ImGui or OSMesa.
//
// Geometry is uploaded once per mesh, one vertex per face corner (so UV seams, flat shading and per-face
// scalars are exact). A new solution re-uploads only positions and normals (updatePositions); nothing is
// rebuilt per frame.

#include "spin/base/status.h"
#include "spin/mesh/obj_model.h"
#include "spin/mesh/stand_in.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "spin/render/camera.h"

namespace spin::render {

enum class View {
  Texture,        // the mesh's own map_Kd texture (checker when it has none)
  Checker,        // a checkerboard in UV space
  Grid,           // grid lines in UV space
  Rho,            // rho per face, diverging zero-centred colormap, symmetric range
  QuasiConformal, // quasi-conformal error per face, clamped to [1, 1.5]
  Smooth,         // plain smooth shading
  Flat            // plain flat shading
};
const char* viewName(View v);
bool parseView(const std::string& name, View& out);

/// The surfaces a renderer holds: the mesh as read, the solution, and a target (a projection's deformation).
enum class Surface { Original, Deformed, Target };

/// Lines over a surface (boundary loops, tangent arrows): segments in the surface's coordinates, a colour each,
/// drawn as quads `width` pixels wide, depth-tested against the surface with a small bias towards the camera;
/// where the surface hides them they are drawn with their alpha times hiddenAlpha (0: not at all).
struct LineSet {
  std::vector<float> points; // 6 floats per segment: x0 y0 z0 x1 y1 z1
  std::vector<float> colors; // 4 floats per segment: r g b a
  float width = 2.0f;
  float hiddenAlpha = 0.3f;
  void add(const float a[3], const float b[3], const float rgba[4]) {
    points.insert(points.end(), a, a + 3);
    points.insert(points.end(), b, b + 3);
    colors.insert(colors.end(), rgba, rgba + 4);
  }
  std::size_t size() const { return colors.size() / 4; }
};

/// A circle on the surface: the points of the Original surface at distance `radius` from `center` (original
/// coordinates), drawn on whichever surface is drawn as a ring 2 pixels wide in `color`, with `fill` of that colour
/// mixed in inside it.
struct SurfaceCircle {
  float center[3] = {0.0f, 0.0f, 0.0f};
  float radius = 0.0f; // <= 0: not drawn
  float color[3] = {1.0f, 1.0f, 1.0f};
  float fill = 0.10f;
};
/// The circles a draw shows at most (DrawOptions::circles beyond them are left out).
constexpr int kMaxSurfaceCircles = 4;

/// Another of the renderer's surfaces drawn over the one drawn, flat-coloured and translucent: depth-tested against
/// it, not written. Not drawn over itself, nor as the Target before a target was uploaded (updatePositions).
struct TranslucentSurface {
  Surface surface = Surface::Target;
  float color[3] = {1.0f, 1.0f, 1.0f};
  float alpha = 0.35f;
};

/// The weights per face of Renderer::setFaceTint, shown in every view: each face's colour is moved towards
/// `color` by strength x its weight.
struct FaceTint {
  float color[3] = {1.0f, 1.0f, 1.0f};
  float strength = 0.0f; // 0: not shown
};

struct DrawOptions {
  View view = View::Texture;
  Surface surface = Surface::Deformed;
  bool wireframe = false;
  float uvScale = 8.0f;      // checker squares / grid cells per unit of UV
  float rhoRange = 0.0f;     // symmetric colour range [-r, r] for rho; 0 = max |rho|
  bool textureRepeat = true; // repeat (else clamp) for UVs outside [0, 1]
  bool transparentBackground = false;
  float background[3] = {0.18f, 0.19f, 0.21f};
  bool colorBar = true; // the rho / quasi-conformal colour bar at the right edge
  // Overlays, from whoever draws (the editor's tools): the renderer knows nothing of what they stand for.
  std::vector<SurfaceCircle> circles;          // on the surface (at most kMaxSurfaceCircles)
  FaceTint faceTint;                           // the weights of Renderer::setFaceTint
  std::vector<TranslucentSurface> translucent; // drawn over the surface, in order
  // Draw the mesh's stand-in (Renderer::setStandIn), when it has one, instead of the mesh: a frame that costs
  // the stand-in's triangles, for while the view moves. No wireframe on it.
  bool standIn = false;
  // Lines over this surface (in its coordinates); none when null. A renderer uploads a set once and draws it
  // again while the same set is given.
  std::shared_ptr<const LineSet> lines;
};

/// How the Texture view draws one material: its texture, else its colour, else the checker.
struct MaterialDraw {
  std::string texturePath; // "" for none
  bool hasColor = false;
  float color[3] = {1, 1, 1};
};
/// The materials of a model (map_Kd, else a non-black Kd) and each triangle's index among them (-1: none).
std::vector<MaterialDraw> materialsOf(const ObjModel& model);
std::vector<int> faceMaterialsOf(const ObjModel& model, const TriMesh& mesh);

/// Pixel rectangle to draw into, in the current framebuffer (origin bottom-left, as glViewport).
struct Viewport {
  int x = 0, y = 0, width = 0, height = 0;
};

class Renderer {
public:
  /// Compiles the shaders; nullptr and a message when the context lacks OpenGL 3.3 core.
  static std::unique_ptr<Renderer> create(std::string* error);
  ~Renderer();

  /// Uploads a new mesh (every surface starts at the original positions; no target). Clears rho, quality,
  /// face tint and texture.
  void setMesh(const TriMesh& mesh);
  /// Loads the diffuse texture (stb_image; flipped so v = 0 is the image's bottom row). Keeps the previous one
  /// and returns InvalidInput when the file cannot be read.
  Status setTexture(const std::string& path);
  void clearTexture();
  /// Every material drawn with its own texture or colour in the Texture view (replaces setTexture's one
  /// texture): faceMaterial has one entry per triangle (-1: the checker). A texture that cannot be read is a
  /// warning (returned, once per file) and its faces get the checker. Each texture file is read and uploaded
  /// once however many materials name it, and materials that look the same are drawn as one range.
  std::vector<std::string> setMaterials(const std::vector<MaterialDraw>& materials,
                                        const std::vector<int>& faceMaterial);
  bool hasTexture() const;
  /// What setMaterials made: the textures uploaded and the ranges the texture view draws.
  int materialTextureCount() const;
  int materialRangeCount() const;

  /// A coarse copy of the mesh drawn instead of it where DrawOptions::standIn asks (stand_in.h; null: none;
  /// setMesh drops it; one of another mesh is refused). It takes the surfaces, rho, quality, face tint and materials
  /// the mesh has now and every later one. While there is one, the mesh's own uploads wait for its next draw,
  /// so a frame of the stand-in never pays for them (a frame of the mesh pays for all that waited).
  void setStandIn(std::shared_ptr<const StandIn> standIn);
  bool hasStandIn() const;
  /// Uploads to the mesh what waits for its next draw (a draw of the mesh does it first).
  void catchUp();
  /// Waits for the drawing to finish (glFinish).
  static void finish();
  /// The triangles a draw with DrawOptions::standIn = standIn draws.
  int drawnFaces(bool standIn) const;
  /// The triangles the last draw drew (of the mesh or of its stand-in; 0 before any).
  int lastDrawnFaces() const;

  /// New positions of one surface (#V by 3, TriMesh order): re-uploads positions and normals only.
  void updatePositions(Surface surface, const Eigen::MatrixX3d& positions);
  void setRho(const Eigen::VectorXd& rhoPerFace);
  /// A weight per face in [0, 1] (empty: none) by which DrawOptions::faceTint tints the faces in every view.
  void setFaceTint(const Eigen::VectorXd& weightPerFace);
  void setQuality(const Eigen::VectorXd& qPerFace, double qMean, double qMax);

  /// Clears the viewport and draws. The caller owns the camera; the aspect comes from the viewport.
  void draw(const OrbitCamera& camera, const DrawOptions& options, const Viewport& viewport);

  /// Bounding sphere of a surface (for framing).
  void bounds(Surface surface, float center[3], float* radius) const;

  /// Reads back RGBA pixels of the current framebuffer, top row first (PNG order).
  static std::vector<std::uint8_t> readPixels(const Viewport& viewport);
  /// The depth buffer's value at pixel (x, y) of the current framebuffer (origin bottom-left), in [0, 1]; 1 is
  /// the far plane (nothing drawn there).
  static float readDepth(int x, int y);
  /// Draws into an offscreen width x height RGBA framebuffer (with depth) and reads it back, top row first;
  /// the framebuffer that was bound is bound again afterwards. `draw` gets the whole target as its viewport.
  /// @return InternalError when the framebuffer cannot be made or OpenGL reports an error
  static Status renderOffscreen(int width, int height, const std::function<void(const Viewport&)>& draw,
                                std::vector<std::uint8_t>& rgba);

private:
  Renderer();
  struct Internals;
  std::unique_ptr<Internals> d_;
};

/// Writes RGBA pixels (top row first) as PNG, atomically.
Status writePng(const std::string& path, int width, int height, const std::vector<std::uint8_t>& rgba);

} // namespace spin::render
