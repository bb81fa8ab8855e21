#pragma once
// Session files: everything needed to pick up work where it was left. JSON (nlohmann), one object:
//
//   format "spinpaint-session", version 1,
//   mesh (absolute path) and mesh_relative (from the session's folder; tried first, so a moved folder works),
//   mesh_vertices / mesh_faces (checked on load: rho is per face and must fit the mesh),
//   rho (painted, per face, exact doubles), rho_gain, rho_image / rho_scale (the image rho came from, if any),
//   mask (per face in [0, 1], only when there is one),
//   boundary (free or active, the whole-loop twist and tilt, the handles, the base targets when not T),
//   brush, solver, camera and display settings.
//
// Writing is atomic (temporary file, then rename). Reading validates every field before anything is used: a
// malformed or hostile file gets a message naming the file and the field, never a partial session.

#include "spin/base/status.h"
#include "spin/editing/brush.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/render/camera.h"
#include "spin/render/renderer.h"
#include "spin/solver/spin_solver.h"

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace spin::app {

/// The boundary condition of a session (the document's BoundarySpec with vertices numbered as in the OBJ file,
/// 1-based, so the session reads without the mesh).
struct SessionBoundary {
  bool present = false; // the session has a "boundary" object (older ones have solver.boundary only)
  bool active = false;
  double twistAll = 0, tiltAll = 0;
  struct Handle {
    long vertex = 0;
    double twist = 0, tilt = 0;
  };
  std::vector<Handle> handles;
  std::string baseSource;
  std::vector<std::pair<long, Eigen::Vector3d>> base; // OBJ vertex and base target; empty: T
};

struct SessionData {
  std::string meshPath; // absolute when written by the editor
  int nVertices = 0, nFaces = 0;
  Eigen::VectorXd rho;  // #F, painted
  Eigen::VectorXd mask; // #F in [0, 1], or empty (no mask)
  double rhoGain = 1.0;
  std::string rhoImagePath; // "" when rho did not come from an image
  double rhoScale = 5.0;
  Brush brush;
  bool brushEnabled = false;
  SpinOptions solver; // variant, placement, tolerance, maxIterations, the boundary's tangent and edge mode
  SessionBoundary boundary;
  std::optional<RepairOptions> repair; // repeated on the mesh file when the session opens (none: as it is)
  bool autoSolve = true;
  render::OrbitCamera camera;
  render::DrawOptions draw; // view, wireframe, uvScale, rhoRange, textureRepeat, colorBar, background
  int surfaceMode = 1;      // SurfaceMode as an int (0 original, 1 deformed, 2 side by side)
};

/// File extension of sessions.
inline const char* kSessionExtension = ".spinpaint";
/// Whether `path` names a session (by its extension, in any case).
bool isSessionPath(const std::string& path);

Status writeSession(const std::string& path, const SessionData& session);
/// On failure `out` is left as it was.
Status readSession(const std::string& path, SessionData& out);

} // namespace spin::app
