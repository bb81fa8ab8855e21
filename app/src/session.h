#pragma once
// Session files: everything needed to pick up work where it was left. JSON (nlohmann), one object:
//
//   format "spinpaint-session", version 2,
//   mesh (absolute path) and mesh_relative (from the session's folder; tried first, so a moved folder works),
//   mesh_vertices / mesh_faces (checked on load: rho is per face and must fit the mesh),
//   rho (painted, per face, exact doubles), rho_gain, rho_image / rho_scale (the image rho came from, if any),
//   mask (per face in [0, 1], only when there is one), repair (the options of a repair, made again on open),
//   tools: one section per tool by its id, written and read by the tool (session_section.h): "brush",
//   "boundary" (free or active, the twist and tilt, the handles, the base targets when not T), "solver",
//   "display" (the view and the camera), ...
//
// Version 1 (before tools owned their sections) kept brush, boundary, solver, camera and display at the top
// level; it still reads, each into its tool's section.
//
// Writing is atomic (temporary file, then rename). Reading validates every field before anything is used: a
// malformed or hostile file gets a message naming the file and the field, never a partial session.

#include "session_section.h"

#include "spin/base/status.h"
#include "spin/mesh/mesh_repair.h"

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

namespace spin::app {

struct SessionData {
  std::string meshPath; // absolute when written by the editor
  int nVertices = 0, nFaces = 0;
  Eigen::VectorXd rho;  // #F, painted
  Eigen::VectorXd mask; // #F in [0, 1], or empty (no mask)
  double rhoGain = 1.0;
  std::string rhoImagePath; // "" when rho did not come from an image
  double rhoScale = 5.0;
  std::optional<RepairOptions> repair; // repeated on the mesh file when the session opens (none: as it is)
  /// Written: each tool's section by its id (Tool::saveSession), an object.
  nlohmann::json tools = nlohmann::json::object();
  /// Read: what applies each tool's section (Tool::restoreSession), in the schema's order.
  std::vector<SessionRestore> restore;
};

/// File extension of sessions.
inline const char* kSessionExtension = ".spinpaint";
/// Whether `path` names a session (by its extension, in any case).
bool isSessionPath(const std::string& path);

Status writeSession(const std::string& path, const SessionData& session);
/// Reads a session: the document's fields, then every section of `schema` (a tool's, by its id) from "tools", or
/// from the older layout's top-level "brush", "solver", "boundary", "camera" and "display" (version 1). On
/// failure `out` is left as it was.
Status readSession(const std::string& path, SessionData& out, const SessionSchema& schema = {});

} // namespace spin::app
