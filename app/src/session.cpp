#include "session.h"
#include "session_json.h"

#include "file_dialog.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;
using nlohmann::json;

namespace spin::app {

namespace {

constexpr int kVersion = 2; // 2: the tools' sections under "tools"; 1: brush, solver, ... at the top level

/// The sections of a version 1 session: the top-level objects that are a tool's section now, under the names
/// they had ("camera" is the display's).
void readOldLayout(const json& j, const SessionSchema& schema, const SessionContext& context, SessionData& s,
                   std::string& error) {
  const json empty = json::object();
  const auto top = [&](const char* key) -> const json* {
    const auto it = j.find(key);
    return it == j.end() ? nullptr : &*it;
  };
  // An old session without "boundary" kept the condition in solver.boundary ("keep", or "rotate" by
  // solver.rotate_degrees): the boundary's section says the same.
  json boundary;
  const json* oldBoundary = top("boundary");
  if (!oldBoundary) {
    const json* solver = top("solver");
    const auto field = [&](const char* key) -> const json* {
      if (!solver || !solver->is_object()) return nullptr;
      const auto it = solver->find(key);
      return it == solver->end() ? nullptr : &*it;
    };
    const json* condition = field("boundary");
    if (condition && condition->is_string() && (*condition == "keep" || *condition == "rotate")) {
      boundary = {{"active", true}};
      const json* degrees = field("rotate_degrees");
      if (*condition == "rotate" && degrees) boundary["twist"] = *degrees;
      oldBoundary = &boundary;
    }
  }
  json display;
  const json* oldDisplay = top("display");
  const json* camera = top("camera");
  if (camera) {
    display = oldDisplay && oldDisplay->is_object() ? *oldDisplay : json::object();
    display["camera"] = *camera;
    if (!oldDisplay || oldDisplay->is_object()) oldDisplay = &display;
  }
  for (const auto& [id, reader] : schema.sections) {
    const json* section = id == "brush"      ? top("brush")
                          : id == "solver"   ? top("solver")
                          : id == "boundary" ? oldBoundary
                          : id == "display"  ? oldDisplay
                                             : nullptr;
    SessionIn in(context, section ? *section : empty, id, section != nullptr);
    if (id == "display") in.rename("camera", "camera");
    SessionRestore restore = reader(in);
    if (!in.ok()) {
      error = in.error();
      return;
    }
    if (restore) s.restore.push_back(std::move(restore));
  }
}

void readTools(const json& j, const SessionSchema& schema, const SessionContext& context, SessionData& s,
               std::string& error) {
  const json empty = json::object();
  const auto tools = j.find("tools");
  if (tools != j.end() && !tools->is_object()) {
    error = context.file + ": tools is not an object";
    return;
  }
  for (const auto& [id, reader] : schema.sections) {
    const json* section = nullptr;
    if (tools != j.end())
      if (const auto it = tools->find(id); it != tools->end()) section = &*it;
    SessionIn in(context, section ? *section : empty, "tools." + id, section != nullptr);
    SessionRestore restore = reader(in);
    if (!in.ok()) {
      error = in.error();
      return;
    }
    if (restore) s.restore.push_back(std::move(restore));
  }
}

} // namespace

Status writeSession(const std::string& path, const SessionData& s) {
  if (s.rho.size() != s.nFaces) return Status::invalid("the session's rho does not have one value per face");
  if (s.mask.size() != 0 && s.mask.size() != s.nFaces)
    return Status::invalid("the session's mask does not have one value per face");
  json j;
  j["format"] = "spinpaint-session";
  j["version"] = kVersion;
  j["mesh"] = s.meshPath;
  std::error_code ec;
  const fs::path folder = fs::absolute(path, ec).parent_path();
  const fs::path relative = ec ? fs::path() : fs::path(s.meshPath).lexically_relative(folder);
  if (!relative.empty()) j["mesh_relative"] = relative.generic_string();
  j["mesh_vertices"] = s.nVertices;
  j["mesh_faces"] = s.nFaces;
  j["rho"] = std::vector<double>(s.rho.data(), s.rho.data() + s.rho.size());
  j["rho_gain"] = s.rhoGain;
  if (s.mask.size() == s.nFaces) j["mask"] = std::vector<double>(s.mask.data(), s.mask.data() + s.mask.size());
  if (!s.rhoImagePath.empty()) j["rho_image"] = s.rhoImagePath;
  j["rho_scale"] = s.rhoScale;
  if (s.repair) {
    const RepairOptions& o = *s.repair;
    j["repair"] = {{"drop_degenerate", o.dropDegenerate},
                   {"area_threshold", o.areaThreshold},
                   {"fix_non_manifold_edges", o.fixNonManifoldEdges},
                   {"orient", o.orient},
                   {"split_non_manifold_vertices", o.splitNonManifoldVertices},
                   {"weld", o.weld},
                   {"weld_tolerance", o.weldTolerance},
                   {"largest_part", o.keepLargestPart},
                   {"min_part_faces", o.minPartFaces}};
  }
  j["tools"] = s.tools.is_object() ? s.tools : json::object();
  // Doubles print with the shortest text that reads back to the same value (nlohmann's Grisu2).
  return writeTextAtomically(path, j.dump(1) + "\n");
}

namespace {

Status readSessionFields(const std::string& path, SessionData& out, const SessionSchema& schema) {
  std::error_code ec;
  std::string text;
  if (Status st = readFileBounded(path, kMaxSessionBytes, text, "session"); !st.ok()) return st;
  json j;
  SessionArrays arrays;
  if (Status st = parseSessionJson(path, text, j, arrays); !st.ok()) return st;
  const auto format = j.is_object() ? j.find("format") : j.end();
  if (!j.is_object() || format == j.end() || !format->is_string() || *format != "spinpaint-session")
    return Status::invalid(path + ": not a SpinPaint session (no \"format\": \"spinpaint-session\")");

  SessionData s;
  SessionContext context;
  context.file = path;
  SessionIn r(context, j, "");
  int version = 0;
  r.integer("version", version, 1, 1000000, true);
  if (r.ok() && version > kVersion)
    return Status::invalid(path + ": session version " + std::to_string(version) +
                           " is newer than this SpinPaint reads (" + std::to_string(kVersion) + ")");
  r.string("mesh", s.meshPath, true);
  std::string relative;
  r.string("mesh_relative", relative);
  r.integer("mesh_vertices", s.nVertices, 3, 1 << 30, true);
  r.integer("mesh_faces", s.nFaces, 1, 1 << 30, true);
  r.number("rho_gain", s.rhoGain, -1e6, 1e6);
  r.string("rho_image", s.rhoImagePath);
  r.number("rho_scale", s.rhoScale, -1e12, 1e12);
  // rho and mask: their numbers are in `arrays` (session_json.h), their keys hold empty arrays in the tree.
  const auto perFace = [&](const char* key, const SessionNumbers& n, bool required, Eigen::VectorXd& out,
                           const char* what, auto good) {
    const json* field = r.find(key, required);
    if (!field) return;
    if (!n.present || static_cast<long long>(n.values.size()) != s.nFaces)
      return r.fail(key, "does not hold mesh_faces (" + std::to_string(s.nFaces) + ") numbers");
    for (long f = 0; f < s.nFaces; ++f)
      if (f == n.firstBad || !good(n.values[f])) return r.fail(std::string(key) + "[" + std::to_string(f) + "]", what);
    out = Eigen::Map<const Eigen::VectorXd>(n.values.data(), s.nFaces);
  };
  perFace("rho", arrays.rho, true, s.rho, "is not a finite number", [](double v) { return std::isfinite(v); });
  perFace("mask", arrays.mask, false, s.mask, "is not a number in [0, 1]", [](double v) { return v >= 0 && v <= 1; });
  if (!r.ok()) return Status::invalid(r.error());

  if (r.find("repair", false)) {
    SessionIn rr = r.child("repair");
    RepairOptions o;
    rr.boolean("drop_degenerate", o.dropDegenerate);
    rr.number("area_threshold", o.areaThreshold, 0, 1);
    rr.boolean("fix_non_manifold_edges", o.fixNonManifoldEdges);
    rr.boolean("orient", o.orient);
    rr.boolean("split_non_manifold_vertices", o.splitNonManifoldVertices);
    rr.boolean("weld", o.weld);
    rr.number("weld_tolerance", o.weldTolerance, 1e-15, 1);
    rr.boolean("largest_part", o.keepLargestPart);
    rr.integer("min_part_faces", o.minPartFaces, 0, 1 << 30);
    if (!rr.ok()) return Status::invalid(rr.error());
    s.repair = o;
  }
  // The tools' sections, each read by its tool (session_section.h).
  context.nVertices = s.nVertices;
  context.nFaces = s.nFaces;
  context.arrays = &arrays;
  context.session = &s;
  std::string error;
  if (version >= 2)
    readTools(j, schema, context, s, error);
  else
    readOldLayout(j, schema, context, s, error);
  if (!error.empty()) return Status::invalid(error);

  // The mesh: beside the session first (the folder may have moved), else where it was.
  if (!relative.empty()) {
    const fs::path candidate = (fs::absolute(path, ec).parent_path() / relative).lexically_normal();
    if (!ec && fs::is_regular_file(candidate, ec)) s.meshPath = candidate.string();
  }
  out = std::move(s);
  return Status::success();
}

} // namespace

// A session is untrusted input: the fields are checked one by one (Reader), and any exception left (a JSON
// accessor on a type the checks missed, memory) becomes a message instead of escaping to the caller.
Status readSession(const std::string& path, SessionData& out, const SessionSchema& schema) {
  try {
    return readSessionFields(path, out, schema);
  } catch (const std::exception& e) {
    return Status::invalid(path + ": not a valid session (" + e.what() + ")");
  }
}

bool isSessionPath(const std::string& path) {
  return lowerExtension(path) == kSessionExtension;
}

} // namespace spin::app
