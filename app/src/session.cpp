#include "session.h"
#include "session_json.h"

#include "file_dialog.h"
#include "tools/solver_panel.h"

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

constexpr int kVersion = 1;
const char* const kFalloffs[] = {"smooth", "linear", "constant", "sharp"};
const char* const kBoundaries[] = {"free", "keep", "rotate"};

template <std::size_t N>
int indexOf(const char* const (&names)[N], const std::string& name) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == names[i]) return static_cast<int>(i);
  return -1;
}

/// Reads fields of one JSON object with a message naming the file and the field on the first problem.
class Reader {
public:
  Reader(const std::string& file, const json& object, std::string where)
      : file_(file), object_(object), where_(std::move(where)) {}

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const json* find(const char* key, bool required) {
    if (!ok()) return nullptr;
    if (!object_.is_object()) return fail(where_, "is not an object"), nullptr;
    const auto it = object_.find(key);
    if (it == object_.end()) {
      if (required) fail(name(key), "is missing");
      return nullptr;
    }
    return &*it;
  }
  void number(const char* key, double& out, double lo, double hi, bool required = false) {
    const json* v = find(key, required);
    if (!v) return;
    if (!v->is_number()) return fail(name(key), "is not a number");
    const double x = v->get<double>();
    if (!std::isfinite(x) || x < lo || x > hi)
      return fail(name(key), "is " + v->dump() + ", outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    out = x;
  }
  void number(const char* key, float& out, double lo, double hi) {
    double x = out;
    number(key, x, lo, hi);
    out = static_cast<float>(x);
  }
  void integer(const char* key, int& out, int lo, int hi, bool required = false) {
    const json* v = find(key, required);
    if (!v) return;
    if (!v->is_number_integer()) return fail(name(key), "is not an integer");
    const auto x = v->get<long long>();
    if (x < lo || x > hi) return fail(name(key), "is " + v->dump() + ", outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    out = static_cast<int>(x);
  }
  void boolean(const char* key, bool& out) {
    const json* v = find(key, false);
    if (!v) return;
    if (!v->is_boolean()) return fail(name(key), "is not true or false");
    out = v->get<bool>();
  }
  void string(const char* key, std::string& out, bool required = false) {
    const json* v = find(key, required);
    if (!v) return;
    if (!v->is_string()) return fail(name(key), "is not a string");
    out = v->get<std::string>();
  }
  template <std::size_t N>
  void choice(const char* key, const char* const (&names)[N], int& out) {
    std::string s;
    string(key, s);
    if (s.empty()) return;
    const int i = indexOf(names, s);
    if (i < 0) return fail(name(key), "is \"" + s + "\", not one of the known names");
    out = i;
  }
  void vec3(const char* key, float* out, double lo, double hi) {
    const json* v = find(key, false);
    if (!v) return;
    if (!v->is_array() || v->size() != 3) return fail(name(key), "is not an array of 3 numbers");
    float tmp[3];
    for (int i = 0; i < 3; ++i) {
      const json& x = (*v)[static_cast<std::size_t>(i)];
      if (!x.is_number() || !std::isfinite(x.get<double>()) || x.get<double>() < lo || x.get<double>() > hi)
        return fail(name(key), "has an entry that is not a number in [" + fmt(lo) + ", " + fmt(hi) + "]");
      tmp[i] = x.get<float>();
    }
    for (int i = 0; i < 3; ++i) out[i] = tmp[i];
  }
  void fail(const std::string& field, const std::string& what) {
    if (error_.empty()) error_ = file_ + ": " + field + " " + what;
  }
  std::string name(const char* key) const { return where_.empty() ? std::string(key) : where_ + "." + key; }

private:
  static std::string fmt(double x) {
    std::ostringstream s;
    s << x;
    return s.str();
  }
  const std::string& file_;
  const json& object_;
  std::string where_;
  std::string error_;
};

json toJson(const Brush& b, bool enabled) {
  return {{"enabled", enabled},
          {"mode", brushModeName(b.mode)},
          {"falloff", kFalloffs[static_cast<int>(b.falloff)]},
          {"radius", b.radius},
          {"strength", b.strength},
          {"value", b.value},
          {"spacing", b.spacing},
          {"mirror", {b.mirror[0], b.mirror[1], b.mirror[2]}}};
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
  j["brush"] = toJson(s.brush, s.brushEnabled);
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
  // solver.boundary for older readers; the "boundary" object is what this version reads back.
  int boundary = s.solver.boundary == BoundaryCondition::Keep     ? 1
                 : s.solver.boundary == BoundaryCondition::Rotate ? 2
                                                                  : 0;
  if (s.boundary.present) boundary = s.boundary.active ? 1 : 0;
  if (s.boundary.present) {
    json handles = json::array(), base = json::array();
    for (const SessionBoundary::Handle& h : s.boundary.handles)
      handles.push_back({{"vertex", h.vertex}, {"twist", h.twist}, {"tilt", h.tilt}});
    for (const auto& [vertex, t] : s.boundary.base) base.push_back({vertex, t.x(), t.y(), t.z()});
    j["boundary"] = {{"active", s.boundary.active},
                     {"twist", s.boundary.twistAll},
                     {"tilt", s.boundary.tiltAll},
                     {"handles", handles}};
    if (!s.boundary.base.empty()) {
      j["boundary"]["base"] = base;
      j["boundary"]["base_source"] = s.boundary.baseSource;
    }
  }
  j["solver"] = {{"variant", variantName(s.solver.variant)},
                 {"placement", placementName(s.solver.placement)},
                 {"tolerance", s.solver.tolerance},
                 {"max_iterations", s.solver.maxIterations},
                 {"boundary", kBoundaries[boundary]},
                 {"rotate_degrees", s.solver.rotateDegrees},
                 {"boundary_tangent", boundaryTangentName(s.solver.boundaryTangent)},
                 {"boundary_edges", !s.solver.exactBoundaryEdges              ? "soft"
                                    : std::isinf(s.solver.boundaryEdgeWeight) ? "exact"
                                                                              : "weighted"},
                 {"boundary_edge_weight", std::isinf(s.solver.boundaryEdgeWeight) ? 0.0 : s.solver.boundaryEdgeWeight},
                 {"auto_solve", s.autoSolve}};
  const render::OrbitCamera& c = s.camera;
  j["camera"] = {{"target", {c.target.x, c.target.y, c.target.z}},
                 {"distance", c.distance},
                 {"azimuth", c.azimuth},
                 {"elevation", c.elevation},
                 {"fov_y", c.fovY},
                 {"orthographic", c.orthographic}};
  const render::DrawOptions& d = s.draw;
  j["display"] = {
      {"view", render::viewName(d.view)}, {"surface", s.surfaceMode},
      {"wireframe", d.wireframe},         {"uv_scale", d.uvScale},
      {"rho_range", d.rhoRange},          {"texture_repeat", d.textureRepeat},
      {"color_bar", d.colorBar},          {"background", {d.background[0], d.background[1], d.background[2]}}};
  // Doubles print with the shortest text that reads back to the same value (nlohmann's Grisu2).
  return writeTextAtomically(path, j.dump(1) + "\n");
}

namespace {

Status readSessionFields(const std::string& path, SessionData& out) {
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
  Reader r(path, j, "");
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

  if (const json* rp = r.find("repair", false)) {
    Reader rr(path, *rp, "repair");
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
  if (const json* b = r.find("brush", false)) {
    Reader br(path, *b, "brush");
    br.boolean("enabled", s.brushEnabled);
    int falloff = static_cast<int>(s.brush.falloff);
    std::string mode;
    br.string("mode", mode);
    if (!mode.empty() && !parseBrushMode(mode, s.brush.mode))
      br.fail("brush.mode", "is \"" + mode + "\", not one of the known names");
    br.choice("falloff", kFalloffs, falloff);
    s.brush.falloff = static_cast<Falloff>(falloff);
    br.number("radius", s.brush.radius, 1e-9, 1e9);
    br.number("strength", s.brush.strength, -1e6, 1e6);
    br.number("value", s.brush.value, -1e6, 1e6);
    br.number("spacing", s.brush.spacing, 1e-3, 100);
    if (const json* m = br.find("mirror", false)) {
      if (!m->is_array() || m->size() != 3 || !(*m)[0].is_boolean() || !(*m)[1].is_boolean() || !(*m)[2].is_boolean())
        br.fail("brush.mirror", "is not an array of 3 booleans");
      else
        for (int i = 0; i < 3; ++i) s.brush.mirror[i] = (*m)[static_cast<std::size_t>(i)].get<bool>();
    }
    if (!br.ok()) return Status::invalid(br.error());
  }
  if (const json* so = r.find("solver", false)) {
    Reader sr(path, *so, "solver");
    std::string variant, placement;
    sr.string("variant", variant);
    if (!variant.empty() && !parseVariant(variant, s.solver.variant))
      sr.fail("solver.variant", "is \"" + variant + "\", not " + variantList());
    sr.string("placement", placement);
    if (!placement.empty() && !parsePlacement(placement, s.solver.placement))
      sr.fail("solver.placement", "is \"" + placement + "\", not a known placement");
    sr.number("tolerance", s.solver.tolerance, kMinTolerance, kMaxTolerance); // what the Solver panel offers
    sr.integer("max_iterations", s.solver.maxIterations, 1, 1000000);
    int boundary = 0;
    sr.choice("boundary", kBoundaries, boundary);
    s.solver.boundary = boundary == 1   ? BoundaryCondition::Keep
                        : boundary == 2 ? BoundaryCondition::Rotate
                                        : BoundaryCondition::Free;
    sr.number("rotate_degrees", s.solver.rotateDegrees, -1e6, 1e6);
    std::string tangent, edges;
    sr.string("boundary_tangent", tangent);
    if (tangent == "outgoing" || tangent == "central")
      s.solver.boundaryTangent = tangent == "central" ? BoundaryTangent::Central : BoundaryTangent::Outgoing;
    else if (!tangent.empty())
      sr.fail("solver.boundary_tangent", "is \"" + tangent + "\", not central or outgoing");
    sr.string("boundary_edges", edges);
    if (edges == "soft" || edges == "exact" || edges == "weighted") {
      s.solver.exactBoundaryEdges = edges != "soft";
      double weight = 0;
      sr.number("boundary_edge_weight", weight, 0, 1e12);
      s.solver.boundaryEdgeWeight = edges == "weighted" && weight > 0 ? weight : HUGE_VAL;
    } else if (!edges.empty()) {
      sr.fail("solver.boundary_edges", "is \"" + edges + "\", not soft, exact or weighted");
    }
    sr.boolean("auto_solve", s.autoSolve);
    if (!sr.ok()) return Status::invalid(sr.error());
  }
  if (const json* b = r.find("boundary", false)) {
    Reader br(path, *b, "boundary");
    SessionBoundary& sb = s.boundary;
    sb.present = true;
    br.boolean("active", sb.active);
    br.number("twist", sb.twistAll, -1e4, 1e4);
    br.number("tilt", sb.tiltAll, -1e4, 1e4);
    br.string("base_source", sb.baseSource);
    const auto vertexNumber = [&](const json& v, long& out) {
      if (!v.is_number_integer() || v.get<long long>() < 1 || v.get<long long>() > s.nVertices * 16LL + (1LL << 20))
        return false;
      out = static_cast<long>(v.get<long long>());
      return true;
    };
    if (const json* hs = br.find("handles", false)) {
      if (!hs->is_array() || hs->size() > 100000) br.fail("boundary.handles", "is not an array of handles");
      for (std::size_t i = 0; br.ok() && i < hs->size(); ++i) {
        const std::string where = "boundary.handles[" + std::to_string(i) + "]";
        Reader hr(path, (*hs)[i], where);
        SessionBoundary::Handle h;
        const json* v = hr.find("vertex", true);
        if (v && !vertexNumber(*v, h.vertex)) hr.fail(where + ".vertex", "is not a vertex number (1, 2, ...)");
        hr.number("twist", h.twist, -1e4, 1e4);
        hr.number("tilt", h.tilt, -1e4, 1e4);
        if (!hr.ok()) return Status::invalid(hr.error());
        sb.handles.push_back(h);
      }
    }
    if (br.find("base", false)) { // its entries are in `arrays` (session_json.h)
      if (!arrays.basePresent || arrays.base.size() > static_cast<std::size_t>(s.nVertices))
        br.fail("boundary.base", "is not an array of at most mesh_vertices [vertex, tx, ty, tz]");
      for (std::size_t i = 0; br.ok() && i < arrays.base.size(); ++i) {
        const SessionBaseEntry& e = arrays.base[i];
        const double vertex = e.v[0];
        const Eigen::Vector3d t(e.v[1], e.v[2], e.v[3]);
        const bool good = e.count == 4 && e.numbers && e.integerVertex && vertex >= 1 &&
                          vertex <= s.nVertices * 16.0 + (1 << 20) && t.allFinite() && t.stableNorm() >= 1e-12;
        if (!good)
          br.fail("boundary.base[" + std::to_string(i) + "]", "is not [vertex, tx, ty, tz] with a non-zero tangent");
        else
          sb.base.emplace_back(static_cast<long>(vertex), t);
      }
    }
    if (!br.ok()) return Status::invalid(br.error());
  }
  if (const json* c = r.find("camera", false)) {
    Reader cr(path, *c, "camera");
    float target[3] = {s.camera.target.x, s.camera.target.y, s.camera.target.z};
    cr.vec3("target", target, -1e30, 1e30);
    s.camera.target = glm::vec3(target[0], target[1], target[2]);
    cr.number("distance", s.camera.distance, 1e-12, 1e30);
    cr.number("azimuth", s.camera.azimuth, -1e6, 1e6);
    cr.number("elevation", s.camera.elevation, -89.9, 89.9);
    cr.number("fov_y", s.camera.fovY, 1, 170);
    cr.boolean("orthographic", s.camera.orthographic);
    if (!cr.ok()) return Status::invalid(cr.error());
  }
  if (const json* d = r.find("display", false)) {
    Reader dr(path, *d, "display");
    std::string view;
    dr.string("view", view);
    if (!view.empty() && !render::parseView(view, s.draw.view))
      dr.fail("display.view", "is \"" + view + "\", not a known view");
    dr.integer("surface", s.surfaceMode, 0, 2);
    dr.boolean("wireframe", s.draw.wireframe);
    dr.number("uv_scale", s.draw.uvScale, 1e-3, 1e4);
    dr.number("rho_range", s.draw.rhoRange, 0, 1e12);
    dr.boolean("texture_repeat", s.draw.textureRepeat);
    dr.boolean("color_bar", s.draw.colorBar);
    dr.vec3("background", s.draw.background, 0, 1);
    if (!dr.ok()) return Status::invalid(dr.error());
  }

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
Status readSession(const std::string& path, SessionData& out) {
  try {
    return readSessionFields(path, out);
  } catch (const std::exception& e) {
    return Status::invalid(path + ": not a valid session (" + e.what() + ")");
  }
}

bool isSessionPath(const std::string& path) {
  return lowerExtension(path) == kSessionExtension;
}

} // namespace spin::app
