// TriMesh construction: polygon triangulation, compaction, validation and topology.
//
// Connectivity comes from one sorted array of half-edge keys (min vertex, max vertex, half-edge id): groups of
// equal keys are the undirected edges, so non-manifold edges, orientation and neighbours fall out of one
// O(n log n) sort. Vertex fans and components use union-find on corners and triangles.
//
// Boundary loops follow the boundary half-edges in the triangles' own direction: a boundary half-edge i->j of
// a triangle is followed by the boundary half-edge that starts at j. The surface therefore lies to the left of
// the walking direction seen from the side its normals point to (an open disk in the xy plane with +z normals
// has its outer loop counter-clockwise; a hole runs clockwise).

#include "spin/mesh/tri_mesh.h"

#include "spin/base/tolerances.h"
#include "spin/mesh/polygon_triangulation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <functional>
#include <map>
#include <numeric>
#include <string>
#include <vector>

namespace spin {

namespace {

struct DisjointSets {
  std::vector<int> parent, size;
  explicit DisjointSets(int n) : parent(n), size(n, 1) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];
      x = parent[x];
    }
    return x;
  }
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (size[a] < size[b]) std::swap(a, b);
    parent[b] = a;
    size[a] += size[b];
  }
};

// Names things in messages: "path:line", "path: face N" or "face N" when there is neither.
struct Namer {
  std::string path;
  const std::vector<int>* polyLine = nullptr;
  const std::vector<int>* positionLine = nullptr;

  static int lineOf(const std::vector<int>* lines, int i) {
    return lines && i >= 0 && static_cast<size_t>(i) < lines->size() ? (*lines)[i] : 0;
  }
  std::string file() const { return path.empty() ? std::string() : path + ": "; }
  std::string loc(const std::vector<int>* lines, int i, const char* what) const {
    const int line = lineOf(lines, i);
    if (line > 0) return (path.empty() ? std::string("line ") : path + ":") + std::to_string(line) + ": ";
    return file() + what + " " + std::to_string(i + 1) + ": ";
  }
  std::string face(int p) const { return loc(polyLine, p, "face"); }
  std::string vertex(int v) const { return loc(positionLine, v, "vertex"); }
  // "the face at line 12" or "face 4".
  std::string faceRef(int p) const {
    const int line = lineOf(polyLine, p);
    return line > 0 ? "the face at line " + std::to_string(line) : "face " + std::to_string(p + 1);
  }
  std::string facesRef(const std::vector<int>& polys) const {
    bool lines = true;
    for (int p : polys) lines = lines && lineOf(polyLine, p) > 0;
    std::string s = lines ? "lines " : "faces ";
    for (size_t i = 0; i < polys.size(); ++i) {
      if (i) s += ", ";
      s += std::to_string(lines ? lineOf(polyLine, polys[i]) : polys[i] + 1);
    }
    return s;
  }
};

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

struct HalfEdgeKey {
  uint64_t key; // (min vertex << 32) | max vertex
  int he;       // 3 * triangle + k: edge k runs from corner k to corner k+1
  bool operator<(const HalfEdgeKey& o) const { return key != o.key ? key < o.key : he < o.he; }
};

// Records a problem that blocks the solve: in the strict build (report == nullptr) it is the error; else it
// goes into the report (its text without the file's path) and the build goes on.
struct Problems {
  MeshReport* report = nullptr;
  Status first;
  bool strict() const { return report == nullptr; }
  // `prefix` / `localPrefix`: the place with and without the file's path.
  bool add(ProblemKind kind, const std::string& prefix, const std::string& localPrefix, const std::string& what,
           int line, std::vector<int> objVertices, std::vector<int> triangles) {
    if (strict()) {
      first = Status::invalid(prefix + what);
      return false;
    }
    report->add(kind, {localPrefix + what, line, std::move(objVertices), std::move(triangles)});
    return true;
  }
};

Status build(const ObjModel& model, const Namer& name, TriMesh& out, MeshReport* report) {
  Namer local = name;
  local.path.clear();
  Problems problems{report, Status::success()};
  const int nPoly = model.nPolygons();
  const int nPos = static_cast<int>(model.positions.size());
  if (nPoly <= 0)
    return Status::invalid(name.path.empty() ? "the mesh has no faces" : name.path + ": the file has no faces");

  // Structure and indices (readObj already guarantees these; generated models may not).
  if (model.polyStart.front() != 0 || static_cast<size_t>(model.polyStart.back()) != model.cornerV.size())
    return Status::invalid(name.file() + "inconsistent model: polyStart does not span the corners");
  const bool uv = model.hasTexcoords() && model.cornerVT.size() == model.cornerV.size();
  for (int p = 0; p < nPoly; ++p) {
    const int s = model.polyStart[p], n = model.polyStart[p + 1] - s;
    if (n < 3) return Status::invalid(name.face(p) + "face has fewer than 3 corners (" + std::to_string(n) + ")");
    for (int c = s; c < s + n; ++c) {
      const int v = model.cornerV[c];
      if (v < 0 || v >= nPos)
        return Status::invalid(name.face(p) + "face refers to vertex " + std::to_string(v + 1) + " but there are " +
                               std::to_string(nPos) + " vertices");
      if (uv && model.cornerVT[c] >= static_cast<int>(model.texcoords.size()))
        return Status::invalid(name.face(p) + "face refers to texture coordinate " +
                               std::to_string(model.cornerVT[c] + 1) + " but there are " +
                               std::to_string(model.texcoords.size()));
    }
  }

  TriMesh m;
  // Compaction: used vertices in file order.
  m.objToVertex.assign(nPos, -1);
  for (int v : model.cornerV) m.objToVertex[v] = 0;
  for (int v = 0; v < nPos; ++v)
    if (m.objToVertex[v] == 0) {
      m.objToVertex[v] = static_cast<int>(m.vertexToObj.size());
      m.vertexToObj.push_back(v);
    }
  const int nV = static_cast<int>(m.vertexToObj.size());
  m.V.resize(nV, 3);
  for (int i = 0; i < nV; ++i) {
    const Eigen::Vector3d& x = model.positions[m.vertexToObj[i]];
    if (!x.allFinite())
      return Status::invalid(name.vertex(m.vertexToObj[i]) + "vertex " + std::to_string(m.vertexToObj[i] + 1) +
                             " has a non-finite coordinate (" + num(x.x()) + " " + num(x.y()) + " " + num(x.z()) + ")");
    m.V.row(i) = x.transpose();
  }

  // Each polygon split into triangles (loops at repeated vertices, ear clipping in its plane), with the repeat
  // and zero-area checks. A polygon that repeats a vertex in a loop of fewer than three corners (a b a c) is
  // degenerate: it is reported and its fan is kept only for drawing, out of the topology.
  std::vector<std::array<int, 3>> corner; // the triangles' corners, indices into model.cornerV
  corner.reserve(model.cornerV.size());
  m.faceToPolygon.clear();
  m.faceToPolygon.reserve(model.cornerV.size());
  std::vector<char> inTopology; // faces of degenerate polygons have no edges of their own
  inTopology.reserve(model.cornerV.size());
  PolygonTriangulator triangulator;
  std::vector<int> ids;
  for (int p = 0; p < nPoly; ++p) {
    const int s = model.polyStart[p], n = model.polyStart[p + 1] - s;
    const int* v = model.cornerV.data() + s;
    const int first = static_cast<int>(corner.size());
    const auto& tris = triangulator.triangulate(model.positions, v, n);
    const bool repeats = triangulator.droppedCorners() > 0;
    if (repeats) {
      ids.assign(v, v + n);
      std::sort(ids.begin(), ids.end());
      const int rep = *std::adjacent_find(ids.begin(), ids.end());
      std::vector<int> faces;
      for (int k = 1; k + 1 < n; ++k) {
        corner.push_back({s, s + k, s + k + 1});
        faces.push_back(static_cast<int>(corner.size()) - 1);
      }
      if (!problems.add(ProblemKind::RepeatedVertex, name.face(p), local.face(p),
                        "face repeats vertex " + std::to_string(rep + 1) + " (degenerate face)",
                        Namer::lineOf(name.polyLine, p), {rep + 1}, faces))
        return problems.first;
    } else {
      for (const auto& t : tris) corner.push_back({s + t[0], s + t[1], s + t[2]});
    }
    for (int t = first; t < static_cast<int>(corner.size()); ++t) {
      m.faceToPolygon.push_back(p);
      inTopology.push_back(!repeats);
      if (repeats) continue;
      const Eigen::Vector3d a = model.positions[model.cornerV[corner[t][0]]],
                            b = model.positions[model.cornerV[corner[t][1]]],
                            d = model.positions[model.cornerV[corner[t][2]]];
      const double area = 0.5 * (b - a).cross(d - a).norm();
      const double longest2 = std::max({(b - a).squaredNorm(), (d - a).squaredNorm(), (d - b).squaredNorm()});
      if (isDegenerateTriangle(area, longest2)) {
        const int o[3] = {model.cornerV[corner[t][0]] + 1, model.cornerV[corner[t][1]] + 1,
                          model.cornerV[corner[t][2]] + 1};
        if (!problems.add(ProblemKind::ZeroArea, name.face(p), local.face(p),
                          "zero-area (degenerate) face: vertices " + std::to_string(o[0]) + ", " +
                              std::to_string(o[1]) + ", " + std::to_string(o[2]) + " span no area",
                          Namer::lineOf(name.polyLine, p), {o[0], o[1], o[2]}, {t}))
          return problems.first;
      }
    }
  }
  const int nF = static_cast<int>(corner.size());
  m.F.resize(nF, 3);
  m.hasUV = uv;
  if (uv) m.cornerUV.resize(nF, 6);
  for (int t = 0; t < nF; ++t)
    for (int j = 0; j < 3; ++j) {
      m.F(t, j) = m.objToVertex[model.cornerV[corner[t][j]]];
      if (uv) {
        const Eigen::Vector2d& tc = model.texcoords[model.cornerVT[corner[t][j]]];
        m.cornerUV(t, 2 * j) = tc.x();
        m.cornerUV(t, 2 * j + 1) = tc.y();
      }
    }

  // Half-edges sorted by undirected edge.
  std::vector<HalfEdgeKey> keys;
  keys.reserve(3 * static_cast<size_t>(nF));
  for (int f = 0; f < nF; ++f)
    if (inTopology[f])
      for (int k = 0; k < 3; ++k) {
        const uint32_t a = m.F(f, k), b = m.F(f, (k + 1) % 3);
        keys.push_back({(static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b), 3 * f + k});
      }
  std::sort(keys.begin(), keys.end());
  const size_t nKeys = keys.size();
  auto heFrom = [&](int he) { return m.F(he / 3, he % 3); };
  auto heTo = [&](int he) { return m.F(he / 3, (he % 3 + 1) % 3); };
  auto objOf = [&](int v) { return std::to_string(m.vertexToObj[v] + 1); };
  auto groupEnd = [&](size_t i) {
    size_t j = i + 1;
    while (j < nKeys && keys[j].key == keys[i].key) ++j;
    return j;
  };

  for (size_t i = 0; i < nKeys;) {
    const size_t j = groupEnd(i);
    if (j - i > 2) {
      std::vector<int> polys, tris;
      for (size_t g = i; g < j && polys.size() < 8; ++g) polys.push_back(m.faceToPolygon[keys[g].he / 3]);
      for (size_t g = i; g < j; ++g) tris.push_back(keys[g].he / 3);
      const int a = heFrom(keys[i].he), b = heTo(keys[i].he);
      if (!problems.add(ProblemKind::NonManifoldEdge, name.file(), "",
                        "non-manifold edge between vertices " + objOf(std::min(a, b)) + " and " +
                            objOf(std::max(a, b)) + ": it is shared by " + std::to_string(j - i) + " faces (" +
                            name.facesRef(polys) + "); an edge may belong to at most 2 faces",
                        Namer::lineOf(name.polyLine, polys[0]),
                        {m.vertexToObj[std::min(a, b)] + 1, m.vertexToObj[std::max(a, b)] + 1}, tris))
        return problems.first;
    }
    i = j;
  }

  int nE = 0;
  for (size_t i = 0; i < nKeys;) {
    const size_t j = groupEnd(i);
    ++nE;
    if (j - i == 2 && heFrom(keys[i].he) == heFrom(keys[i + 1].he)) {
      const int p0 = m.faceToPolygon[keys[i].he / 3], p1 = m.faceToPolygon[keys[i + 1].he / 3];
      if (!problems.add(ProblemKind::InconsistentOrientation, name.file(), "",
                        "inconsistent orientation: " + name.faceRef(p0) + " and " + name.faceRef(p1) +
                            " both traverse the edge from vertex " + objOf(heFrom(keys[i].he)) + " to vertex " +
                            objOf(heTo(keys[i].he)) +
                            " in the same direction (flip one of them so that neighbouring faces agree)",
                        Namer::lineOf(name.polyLine, p0),
                        {m.vertexToObj[heFrom(keys[i].he)] + 1, m.vertexToObj[heTo(keys[i].he)] + 1},
                        {keys[i].he / 3, keys[i + 1].he / 3}))
        return problems.first;
    }
    i = j;
  }

  // Non-manifold vertices: corners at a vertex joined across interior edges must form a single fan.
  DisjointSets corners(3 * nF), tris(nF);
  for (size_t i = 0; i < nKeys;) {
    const size_t j = groupEnd(i);
    if (j - i == 2 && heFrom(keys[i].he) != heFrom(keys[i + 1].he)) {
      const int h1 = keys[i].he, h2 = keys[i + 1].he; // h1: a->b, h2: b->a
      const int t1 = h1 / 3, k1 = h1 % 3, t2 = h2 / 3, k2 = h2 % 3;
      corners.unite(3 * t1 + k1, 3 * t2 + (k2 + 1) % 3); // at a
      corners.unite(3 * t1 + (k1 + 1) % 3, 3 * t2 + k2); // at b
    } else if (j - i == 2) {                          // inconsistently oriented: the fan still goes on across the edge
      const int h1 = keys[i].he, h2 = keys[i + 1].he; // both a->b
      const int t1 = h1 / 3, k1 = h1 % 3, t2 = h2 / 3, k2 = h2 % 3;
      corners.unite(3 * t1 + k1, 3 * t2 + k2);
      corners.unite(3 * t1 + (k1 + 1) % 3, 3 * t2 + (k2 + 1) % 3);
    }
    for (size_t g = i + 1; g < j; ++g) tris.unite(keys[i].he / 3, keys[g].he / 3);
    i = j;
  }
  // (Only when every edge is manifold: the corners of a non-manifold edge's faces are not joined across it.)
  const bool manifoldEdges = problems.strict() || report->count(ProblemKind::NonManifoldEdge) == 0;
  std::vector<int> fans(nV, 0);
  for (int c = 0; c < 3 * nF; ++c)
    if (inTopology[c / 3] && corners.find(c) == c) ++fans[m.F(c / 3, c % 3)];
  std::vector<std::vector<int>> cornersAt;
  if (manifoldEdges) {
    int nonManifold = 0;
    for (int v = 0; v < nV; ++v) nonManifold += fans[v] > 1;
    if (nonManifold > 0) {
      cornersAt.resize(nV);
      for (int c = 0; c < 3 * nF; ++c)
        if (inTopology[c / 3] && fans[m.F(c / 3, c % 3)] > 1) cornersAt[m.F(c / 3, c % 3)].push_back(c);
    }
  }
  for (int v = 0; v < nV && !cornersAt.empty(); ++v) {
    if (fans[v] <= 1) continue;
    std::vector<int> roots, polys, tris;
    for (int c : cornersAt[v]) {
      tris.push_back(c / 3);
      const int r = corners.find(c);
      if (std::find(roots.begin(), roots.end(), r) != roots.end()) continue;
      roots.push_back(r);
      polys.push_back(m.faceToPolygon[c / 3]);
    }
    if (!problems.add(ProblemKind::NonManifoldVertex, name.vertex(m.vertexToObj[v]), local.vertex(m.vertexToObj[v]),
                      "non-manifold vertex " + objOf(v) + ": its faces form " + std::to_string(fans[v]) +
                          " separate fans that touch only at this vertex (e.g. " + name.faceRef(polys[0]) + " and " +
                          name.faceRef(polys[1]) + ")",
                      Namer::lineOf(name.positionLine, m.vertexToObj[v]), {m.vertexToObj[v] + 1}, tris))
      return problems.first;
  }

  // Connected components (through edges; vertex-only contacts were refused above). A face that repeats a
  // vertex joins the part of a face it shares a vertex with, or is a part of its own.
  for (int f = 0; f < nF; ++f)
    if (!inTopology[f])
      for (int g : {f - 1, f + 1})
        if (g >= 0 && g < nF && m.faceToPolygon[g] == m.faceToPolygon[f]) tris.unite(f, g);
  std::vector<int> sizes;
  for (int f = 0; f < nF; ++f)
    if (tris.find(f) == f) sizes.push_back(tris.size[f]);
  m.faceComponent.assign(nF, -1);
  {
    std::vector<int> rootToPart(nF, -1); // parts numbered by their first face
    int parts = 0;
    for (int f = 0; f < nF; ++f) {
      int& part = rootToPart[tris.find(f)];
      if (part < 0) part = parts++;
      m.faceComponent[f] = part;
    }
  }
  m.nComponents = static_cast<int>(sizes.size());
  if (sizes.size() > 1 && problems.strict()) {
    std::sort(sizes.begin(), sizes.end(), std::greater<int>());
    std::string list;
    for (size_t i = 0; i < sizes.size() && i < 10; ++i) list += (i ? ", " : "") + std::to_string(sizes[i]);
    if (sizes.size() > 10) list += ", ...";
    return Status::invalid(name.file() + "the mesh has " + std::to_string(sizes.size()) +
                           " connected components (sizes " + list +
                           " faces); SpinPaint solves one connected surface: split the file or remove the extra parts");
  }

  // Topology. Boundary loops need manifold edges and vertices and a consistent orientation.
  const bool walkable = problems.strict() || report->empty();
  m.edges.resize(nE, 2);
  m.isBoundaryVertex.assign(nV, 0);
  std::vector<int> nextOnBoundary(nV, -1);
  int e = 0;
  for (size_t i = 0; i < nKeys; ++e) {
    const size_t j = groupEnd(i);
    m.edges(e, 0) = static_cast<int>(keys[i].key >> 32);
    m.edges(e, 1) = static_cast<int>(keys[i].key & 0xffffffffu);
    if (j - i == 1 && walkable) {
      const int a = heFrom(keys[i].he), b = heTo(keys[i].he);
      SPIN_ASSERT(nextOnBoundary[a] < 0, "a manifold vertex has one outgoing boundary half-edge");
      nextOnBoundary[a] = b;
      m.isBoundaryVertex[a] = m.isBoundaryVertex[b] = 1;
    }
    i = j;
  }
  std::vector<char> visited(nV, 0);
  for (int v = 0; v < nV; ++v) {
    if (!m.isBoundaryVertex[v] || visited[v]) continue;
    std::vector<int> loop;
    for (int w = v; !visited[w]; w = nextOnBoundary[w]) {
      SPIN_ASSERT(nextOnBoundary[w] >= 0, "boundary loops close");
      visited[w] = 1;
      loop.push_back(w);
    }
    m.boundaryLoops.push_back(std::move(loop));
  }
  m.eulerCharacteristic = nV - nE + nF;
  // The genus of each part, from its own V - E + F and boundary loops (only where the loops are known).
  m.genus = 0;
  if (walkable && m.nComponents > 0) {
    std::vector<long long> chi(m.nComponents, 0);
    std::vector<int> loops(m.nComponents, 0), partOf(nV, -1);
    for (int f = 0; f < nF; ++f) {
      const int k = m.nComponents == 1 ? 0 : m.faceComponent[f];
      chi[k] += 1;
      for (int j = 0; j < 3; ++j) partOf[m.F(f, j)] = k;
    }
    for (int v = 0; v < nV; ++v)
      if (partOf[v] >= 0) chi[partOf[v]] += 1;
    for (int i = 0; i < nE; ++i)
      if (partOf[m.edges(i, 0)] >= 0) chi[partOf[m.edges(i, 0)]] -= 1;
    for (const std::vector<int>& loop : m.boundaryLoops) loops[partOf[loop[0]]] += 1;
    m.partGenus.resize(m.nComponents);
    for (int k = 0; k < m.nComponents; ++k) {
      m.partGenus[k] = static_cast<int>((2 - loops[k] - chi[k]) / 2);
      m.genus += m.partGenus[k];
    }
  }
  if (report) m.problems = *report;

  out = std::move(m);
  return Status::success();
}

} // namespace

std::string genusText(const TriMesh& m) {
  if (!m.genusDefined()) return "genus not defined until the problems are repaired";
  if (m.partGenus.size() == 1) return "genus " + std::to_string(m.genus);
  std::map<int, int> count;
  for (int g : m.partGenus) ++count[g];
  if (count.size() == 1)
    return "genus " + std::to_string(count.begin()->first) + " in all " + std::to_string(m.partGenus.size()) + " parts";
  std::string s = "genus:";
  for (const auto& [g, n] : count)
    s += (s.size() > 6 ? ", " : " ") + std::to_string(n) + " parts of genus " + std::to_string(g);
  return s;
}

namespace {
// A model's build, named by its file's lines; `report` as in build().
Status buildModel(const ObjModel& model, TriMesh& out, MeshReport* report) {
  try {
    Namer name;
    name.path = model.sourcePath;
    name.polyLine = &model.polyLine;
    name.positionLine = &model.positionLine;
    if (model.polyStart.empty()) return Status::invalid(name.file() + "inconsistent model: polyStart is empty");
    return build(model, name, out, report);
  } catch (const std::exception& e) {
    return Status::fail(StatusCode::InternalError, model.sourcePath + ": " + e.what());
  }
}
} // namespace

Status buildTriMesh(const ObjModel& model, TriMesh& out) {
  return buildModel(model, out, nullptr);
}

Status buildTriMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, TriMesh& out) {
  try {
    ObjModel model;
    model.positions.resize(V.rows());
    for (Eigen::Index i = 0; i < V.rows(); ++i) model.positions[i] = V.row(i).transpose();
    model.polyStart.resize(F.rows() + 1);
    model.cornerV.resize(3 * F.rows());
    model.cornerVT.assign(3 * F.rows(), -1);
    model.cornerVN.assign(3 * F.rows(), -1);
    for (Eigen::Index f = 0; f < F.rows(); ++f) {
      model.polyStart[f + 1] = static_cast<int>(3 * (f + 1));
      for (int k = 0; k < 3; ++k) model.cornerV[3 * f + k] = F(f, k);
    }
    return build(model, Namer(), out, nullptr);
  } catch (const std::exception& e) {
    return Status::fail(StatusCode::InternalError, e.what());
  }
}

Status buildTriMeshReporting(const ObjModel& model, TriMesh& out) {
  MeshReport report;
  return buildModel(model, out, &report);
}

} // namespace spin
