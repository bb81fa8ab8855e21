// The boundary tool's section of a session ("tools": {"boundary": {...}}): free or active, the whole-loop twist
// and tilt, the handles and, when not T, the base targets, with vertices numbered as in the OBJ file (1-based), so
// the section reads without the mesh. The base's numbers are read outside the JSON tree (session_json.h).

#include "boundary_tool.h"

#include "../session_json.h"

#include <utility>
#include <vector>

namespace spin::app {

namespace {

/// The section as read, before the mesh is there.
struct SavedBoundary {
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

} // namespace

void BoundaryTool::saveSession(nlohmann::json& section) const {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return;
  const BoundarySpec& b = doc.boundary;
  nlohmann::json handles = nlohmann::json::array();
  for (const BoundaryHandle& h : b.handles)
    handles.push_back({{"vertex", static_cast<long>(doc.mesh->vertexToObj[h.vertex]) + 1},
                       {"twist", h.twistDegrees},
                       {"tilt", h.tiltDegrees}});
  section = {{"active", b.active}, {"twist", b.twistAll}, {"tilt", b.tiltAll}, {"handles", handles}};
  if (b.base) {
    nlohmann::json base = nlohmann::json::array();
    for (const std::vector<int>& loop : doc.mesh->boundaryLoops)
      for (int v : loop) {
        const Eigen::Vector3d& t = (*b.base)[v];
        base.push_back({static_cast<long>(doc.mesh->vertexToObj[v]) + 1, t.x(), t.y(), t.z()});
      }
    section["base"] = std::move(base);
    section["base_source"] = b.baseSource;
  }
}

SessionRestore BoundaryTool::restoreSession(SessionIn& in) {
  SavedBoundary sb;
  const SessionContext& context = in.context();
  in.boolean("active", sb.active);
  in.number("twist", sb.twistAll, -1e4, 1e4);
  in.number("tilt", sb.tiltAll, -1e4, 1e4);
  in.string("base_source", sb.baseSource);
  const double maxVertex = context.nVertices * 16.0 + (1 << 20);
  if (const nlohmann::json* hs = in.find("handles")) {
    if (!hs->is_array() || hs->size() > 100000) in.fail(in.name("handles"), "is not an array of handles");
    for (std::size_t i = 0; in.ok() && i < hs->size(); ++i) {
      SessionIn hr = in.at((*hs)[i], in.name("handles") + "[" + std::to_string(i) + "]");
      SavedBoundary::Handle h;
      const nlohmann::json* v = hr.find("vertex", true);
      if (v && (!v->is_number_integer() || v->get<long long>() < 1 || v->get<long long>() > maxVertex))
        hr.fail(hr.name("vertex"), "is not a vertex number (1, 2, ...)");
      else if (v)
        h.vertex = static_cast<long>(v->get<long long>());
      hr.number("twist", h.twist, -1e4, 1e4);
      hr.number("tilt", h.tilt, -1e4, 1e4);
      if (hr.ok()) sb.handles.push_back(h);
    }
  }
  if (in.find("base")) { // its entries are in the session's arrays (session_json.h)
    const SessionArrays* arrays = context.arrays;
    if (!arrays || !arrays->basePresent || arrays->baseTwice ||
        arrays->base.size() > static_cast<std::size_t>(context.nVertices))
      in.fail(in.name("base"), "is not an array of at most mesh_vertices [vertex, tx, ty, tz]");
    for (std::size_t i = 0; in.ok() && i < arrays->base.size(); ++i) {
      const SessionBaseEntry& e = arrays->base[i];
      const double vertex = e.v[0];
      const Eigen::Vector3d t(e.v[1], e.v[2], e.v[3]);
      const bool good = e.count == 4 && e.numbers && e.integerVertex && vertex >= 1 && vertex <= maxVertex &&
                        t.allFinite() && t.stableNorm() >= 1e-12;
      if (!good)
        in.fail(in.name("base") + "[" + std::to_string(i) + "]", "is not [vertex, tx, ty, tz] with a non-zero tangent");
      else
        sb.base.emplace_back(static_cast<long>(vertex), t);
    }
  }
  return [this, sb = std::move(sb)] {
    Document& doc = parts_.document;
    selected_ = -1;
    if (!doc.loaded()) return;
    BoundarySpec b;
    const TriMesh& m = *doc.mesh;
    const auto vertexOf = [&m](long objVertex) {
      return objVertex >= 1 && objVertex <= static_cast<long>(m.objToVertex.size()) ? m.objToVertex[objVertex - 1] : -1;
    };
    b.active = sb.active;
    b.twistAll = sb.twistAll;
    b.tiltAll = sb.tiltAll;
    int skipped = 0;
    for (const SavedBoundary::Handle& h : sb.handles) {
      const int v = vertexOf(h.vertex);
      if (v < 0 || !m.isBoundaryVertex[v]) {
        ++skipped;
        continue;
      }
      b.handles.push_back({v, h.twist, h.tilt});
    }
    if (!sb.base.empty()) {
      auto base = std::make_shared<std::vector<Eigen::Vector3d>>(m.nVertices(), Eigen::Vector3d::Zero());
      for (int v = 0; v < m.nVertices(); ++v) (*base)[v] = tangents().row(v).transpose();
      for (const auto& [objVertex, t] : sb.base) {
        const int v = vertexOf(objVertex);
        if (v < 0 || !m.isBoundaryVertex[v]) {
          ++skipped;
          continue;
        }
        (*base)[v] = t.stableNormalized();
      }
      b.base = std::move(base);
      b.baseSource = sb.baseSource;
    }
    if (skipped > 0)
      parts_.messages.warning("the session's boundary names " + std::to_string(skipped) +
                              " vertices that are not on the mesh's boundary: left out");
    if (m.closed()) b.active = false;
    doc.boundary = std::move(b);
    doc.boundaryChanged();
  };
}

} // namespace spin::app
