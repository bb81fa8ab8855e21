// Mesh repair on the OBJ model's polygons (see mesh_repair.h for the steps). Connectivity is rebuilt per step
// from one sorted array of polygon half-edges, as in tri_mesh.cpp.

#include "spin/mesh/mesh_repair.h"

#include "spin/base/tolerances.h"
#include "spin/mesh/polygon_triangulation.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>
#include <vector>

namespace spin {

bool RepairOptions::operator==(const RepairOptions& o) const {
  return dropDegenerate == o.dropDegenerate && areaThreshold == o.areaThreshold &&
         fixNonManifoldEdges == o.fixNonManifoldEdges && orient == o.orient &&
         splitNonManifoldVertices == o.splitNonManifoldVertices && weld == o.weld && weldTolerance == o.weldTolerance &&
         keepLargestPart == o.keepLargestPart && minPartFaces == o.minPartFaces;
}

bool RepairReport::changedAnything() const {
  return weldedVertices || droppedRepeatedFaces || splitRepeatedFaces || droppedZeroAreaTriangles ||
         droppedNonManifoldFaces || flippedFaces || droppedNonOrientableFaces || splitVertices || droppedPartFaces;
}

std::vector<std::string> RepairReport::lines() const {
  std::vector<std::string> l;
  auto add = [&](int n, const std::string& what) {
    if (n > 0) l.push_back(what);
  };
  add(weldedVertices, "welded " + std::to_string(weldedVertices) + " coincident vertices");
  add(droppedRepeatedFaces, "dropped " + std::to_string(droppedRepeatedFaces) + " faces that repeat a vertex");
  add(splitRepeatedFaces,
      "split " + std::to_string(splitRepeatedFaces) + " faces that touch themselves at a vertex into their loops");
  add(droppedZeroAreaTriangles, "dropped " + std::to_string(droppedZeroAreaTriangles) + " zero-area triangles");
  add(droppedNonManifoldFaces,
      "dropped " + std::to_string(droppedNonManifoldFaces) + " faces on edges shared by more than two faces");
  add(flippedFaces, "flipped " + std::to_string(flippedFaces) + " faces to orient their parts consistently");
  add(nonOrientableParts, "left out " + std::to_string(nonOrientableParts) + " non-orientable parts (" +
                              std::to_string(droppedNonOrientableFaces) + " faces)");
  add(splitVertices,
      "split non-manifold vertices: " + std::to_string(splitVertices) + " vertices added, one per extra fan");
  add(droppedParts,
      "dropped " + std::to_string(droppedParts) + " parts (" + std::to_string(droppedPartFaces) + " faces)");
  return l;
}

namespace {

struct Poly {
  std::vector<int> v, vt, vn;
  int material = -1, line = 0;
  std::vector<std::array<int, 3>> tri; // its triangles as corner indices, as the triangle mesh will cut it
  int triangles() const { return static_cast<int>(tri.size()); }
};

void triangulate(const std::vector<Eigen::Vector3d>& x, std::vector<Poly>& polys) {
  PolygonTriangulator t;
  for (Poly& p : polys) p.tri = t.triangulate(x, p.v.data(), static_cast<int>(p.v.size()));
}

struct Sets {
  std::vector<int> parent;
  explicit Sets(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// Polygon half-edges sorted by undirected edge: groups of equal key are the edges. The diagonals of a
// polygon's triangulation are edges of the triangle mesh too, so they are in the list, once in each direction
// with corner -1: another face on a diagonal makes it an edge of three faces.
struct HalfEdge {
  uint64_t key;
  int poly, corner; // from corner `corner` to the next; -1: a diagonal
  int from;         // the vertex it leaves
  bool operator<(const HalfEdge& o) const {
    return key != o.key ? key < o.key : (poly != o.poly ? poly < o.poly : corner < o.corner);
  }
};

std::vector<HalfEdge> halfEdges(const std::vector<Poly>& polys) {
  std::vector<HalfEdge> h;
  auto add = [&](int p, int corner, uint32_t a, uint32_t b) {
    h.push_back({(static_cast<uint64_t>(std::min(a, b)) << 32) | std::max(a, b), p, corner, static_cast<int>(a)});
  };
  for (int p = 0; p < static_cast<int>(polys.size()); ++p) {
    const auto& v = polys[p].v;
    const int n = static_cast<int>(v.size());
    for (int k = 0; k < n; ++k) add(p, k, v[k], v[(k + 1) % n]);
    for (const auto& t : polys[p].tri)
      for (int j = 0; j < 3; ++j) {
        const int a = t[j], b = t[(j + 1) % 3];
        if (b != (a + 1) % n) add(p, -1, v[a], v[b]); // each diagonal is in two triangles, once each way
      }
  }
  std::sort(h.begin(), h.end());
  return h;
}

// Two half-edges of one polygon: a diagonal, inside the polygon.
bool inside(const std::vector<HalfEdge>& h, size_t i, size_t j) {
  return j - i == 2 && h[i].poly == h[i + 1].poly;
}

template <class Fn>
void forEachEdge(const std::vector<HalfEdge>& h, Fn&& fn) {
  for (size_t i = 0; i < h.size();) {
    size_t j = i + 1;
    while (j < h.size() && h[j].key == h[i].key) ++j;
    fn(i, j);
    i = j;
  }
}

std::vector<Poly> keep(const std::vector<Poly>& polys, const std::vector<char>& alive) {
  std::vector<Poly> out;
  out.reserve(polys.size());
  for (size_t p = 0; p < polys.size(); ++p)
    if (alive[p]) out.push_back(polys[p]);
  return out;
}

// Parts through shared edges: part index per polygon.
std::vector<int> parts(const std::vector<Poly>& polys, int& count) {
  Sets s(polys.size());
  const auto h = halfEdges(polys);
  forEachEdge(h, [&](size_t i, size_t j) {
    for (size_t g = i + 1; g < j; ++g) s.unite(h[i].poly, h[g].poly);
  });
  std::vector<int> part(polys.size()), index(polys.size(), -1);
  count = 0;
  for (size_t p = 0; p < polys.size(); ++p) {
    int& k = index[s.find(static_cast<int>(p))];
    if (k < 0) k = count++;
    part[p] = k;
  }
  return part;
}

bool degenerate(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, double minArea) {
  const double area = 0.5 * (b - a).cross(c - a).norm();
  const double longest2 = std::max({(b - a).squaredNorm(), (c - a).squaredNorm(), (c - b).squaredNorm()});
  return isDegenerateTriangle(area, longest2) || area < minArea;
}

void weld(std::vector<Eigen::Vector3d>& positions, std::vector<Poly>& polys, double tolerance, RepairReport& r) {
  std::vector<char> used(positions.size(), 0);
  for (const Poly& p : polys)
    for (int v : p.v) used[v] = 1;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (size_t v = 0; v < positions.size(); ++v)
    if (used[v]) lo = lo.cwiseMin(positions[v]), hi = hi.cwiseMax(positions[v]);
  // The box's diagonal without overflow (coordinates near 1e308 span more than a double), and cells no finer than
  // 2^30 per side, so the cell indices below are ints (the OBJ fuzzer found the float-to-int overflow).
  const Eigen::Vector3d span = hi - lo;
  const double diagonal = (0.5 * hi - 0.5 * lo).norm() * 2;
  const double h = tolerance * diagonal;
  if (!(h > 0) || !std::isfinite(h) || !span.allFinite() || span.maxCoeff() / h > 1073741824.0) return;
  // A grid of cells of size h: a vertex's twin lies in one of the 27 cells around it.
  auto cell = [&](const Eigen::Vector3d& x) {
    return Eigen::Vector3i(static_cast<int>(std::floor((x.x() - lo.x()) / h)),
                           static_cast<int>(std::floor((x.y() - lo.y()) / h)),
                           static_cast<int>(std::floor((x.z() - lo.z()) / h)));
  };
  auto hash = [](const Eigen::Vector3i& c) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(c.x())) * 73856093u) ^
           (static_cast<uint64_t>(static_cast<uint32_t>(c.y())) * 19349663u) ^
           (static_cast<uint64_t>(static_cast<uint32_t>(c.z())) * 83492791u);
  };
  std::unordered_multimap<uint64_t, int> grid;
  std::vector<int> to(positions.size());
  std::iota(to.begin(), to.end(), 0);
  for (size_t v = 0; v < positions.size(); ++v) {
    if (!used[v]) continue;
    const Eigen::Vector3i c = cell(positions[v]);
    int twin = -1;
    for (int dx = -1; dx <= 1 && twin < 0; ++dx)
      for (int dy = -1; dy <= 1 && twin < 0; ++dy)
        for (int dz = -1; dz <= 1 && twin < 0; ++dz) {
          const auto range = grid.equal_range(hash(c + Eigen::Vector3i(dx, dy, dz)));
          for (auto it = range.first; it != range.second; ++it)
            if ((positions[it->second] - positions[v]).norm() <= h) {
              twin = it->second;
              break;
            }
        }
    if (twin >= 0) {
      to[v] = twin;
      ++r.weldedVertices;
    } else {
      grid.emplace(hash(c), static_cast<int>(v));
    }
  }
  for (Poly& p : polys)
    for (int& v : p.v) v = to[v];
}

// The triangles' corners as vertex positions.
bool degenerateTriangle(const std::vector<Eigen::Vector3d>& x, const Poly& p, const std::array<int, 3>& t,
                        double minArea) {
  return degenerate(x[p.v[t[0]]], x[p.v[t[1]]], x[p.v[t[2]]], minArea);
}

// The polygon of some of a polygon's corners, in the given order, with its material and line.
template <class Corners>
Poly corners(const Poly& from, const Corners& c) {
  Poly q;
  q.material = from.material, q.line = from.line;
  for (int k : c) q.v.push_back(from.v[k]), q.vt.push_back(from.vt[k]), q.vn.push_back(from.vn[k]);
  return q;
}

void dropDegenerate(const std::vector<Eigen::Vector3d>& x, std::vector<Poly>& polys, double threshold,
                    RepairReport& r) {
  double total = 0;
  int triangles = 0;
  for (const Poly& p : polys)
    for (const auto& t : p.tri) {
      total += 0.5 * (x[p.v[t[1]]] - x[p.v[t[0]]]).cross(x[p.v[t[2]]] - x[p.v[t[0]]]).norm();
      ++triangles;
    }
  const double minArea = triangles > 0 ? threshold * total / triangles : 0;
  std::vector<Poly> out;
  out.reserve(polys.size());
  PolygonTriangulator triangulator;
  for (Poly& p : polys) {
    // Consecutive repeats (cyclically) go.
    std::vector<int> keep;
    const int n = static_cast<int>(p.v.size());
    for (int k = 0; k < n; ++k)
      if (!(p.v[k] == p.v[(k + n - 1) % n] && n > 1)) keep.push_back(k);
    Poly q = corners(p, keep);
    // A polygon that touches itself at a vertex becomes its loops; loops of fewer than three corners go.
    std::vector<Poly> pieces;
    std::vector<int> sorted = q.v;
    std::sort(sorted.begin(), sorted.end());
    if (q.v.size() >= 3 && std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      triangulator.triangulate(x, q.v.data(), static_cast<int>(q.v.size()));
      if (triangulator.loops() == 0) {
        ++r.droppedRepeatedFaces;
        continue;
      }
      ++r.splitRepeatedFaces;
      for (const std::vector<int>& loop : triangulator.loopCorners()) pieces.push_back(corners(q, loop));
    } else if (q.v.size() < 3) {
      ++r.droppedRepeatedFaces;
      continue;
    } else {
      pieces.push_back(std::move(q));
    }
    for (Poly& piece : pieces) {
      piece.tri = triangulator.triangulate(x, piece.v.data(), static_cast<int>(piece.v.size()));
      // Triangles with no area: a triangle goes; a polygon is replaced by its other triangles.
      int bad = 0;
      for (const auto& t : piece.tri) bad += degenerateTriangle(x, piece, t, minArea);
      if (bad == 0) {
        out.push_back(std::move(piece));
        continue;
      }
      r.droppedZeroAreaTriangles += bad;
      for (const auto& t : piece.tri) {
        if (degenerateTriangle(x, piece, t, minArea)) continue;
        Poly tri = corners(piece, t);
        tri.tri = {{0, 1, 2}};
        out.push_back(std::move(tri));
      }
    }
  }
  polys = std::move(out);
}

void dropNonManifoldEdgeFaces(std::vector<Poly>& polys, RepairReport& r) {
  for (;;) { // dropping faces cannot create a new edge of more than two faces, but one face may be on several
    const auto h = halfEdges(polys);
    std::vector<char> alive(polys.size(), 1);
    bool any = false;
    forEachEdge(h, [&](size_t i, size_t j) {
      int kept = 0;
      for (size_t g = i; g < j; ++g) {
        if (!alive[h[g].poly]) continue;
        if (kept < 2) {
          ++kept;
        } else {
          alive[h[g].poly] = 0;
          ++r.droppedNonManifoldFaces;
          any = true;
        }
      }
    });
    if (!any) return;
    polys = keep(polys, alive);
  }
}

// Reverses the corner order but keeps the first corner, so a convex polygon's fan from corner 0 keeps its
// triangles; the triangles are carried over, mirrored.
void reverse(Poly& p) {
  std::reverse(p.v.begin() + 1, p.v.end());
  std::reverse(p.vt.begin() + 1, p.vt.end());
  std::reverse(p.vn.begin() + 1, p.vn.end());
  const int n = static_cast<int>(p.v.size());
  auto mirrored = [n](int k) { return k == 0 ? 0 : n - k; };
  for (auto& t : p.tri) t = {mirrored(t[0]), mirrored(t[2]), mirrored(t[1])};
}

void orient(const std::vector<Eigen::Vector3d>& x, std::vector<Poly>& polys, RepairReport& r) {
  const auto h = halfEdges(polys);
  // Neighbours across shared edges and whether the two traverse it the same way.
  std::vector<std::vector<std::pair<int, bool>>> next(polys.size());
  std::vector<char> open(polys.size(), 0);
  forEachEdge(h, [&](size_t i, size_t j) {
    if (j - i == 1) open[h[i].poly] = 1;
    if (j - i != 2 || inside(h, i, j)) return;
    const bool same = h[i].from == h[i + 1].from;
    next[h[i].poly].push_back({h[i + 1].poly, same});
    next[h[i + 1].poly].push_back({h[i].poly, same});
  });
  std::vector<int> flip(polys.size(), -1);
  std::vector<char> alive(polys.size(), 1);
  std::vector<int> queue, part;
  for (size_t seed = 0; seed < polys.size(); ++seed) {
    if (flip[seed] >= 0) continue;
    part.clear();
    queue.assign(1, static_cast<int>(seed));
    flip[seed] = 0;
    bool orientable = true, closed = true;
    while (!queue.empty()) {
      const int p = queue.back();
      queue.pop_back();
      part.push_back(p);
      closed = closed && !open[p];
      for (const auto& [q, same] : next[p]) {
        const int want = flip[p] ^ (same ? 1 : 0);
        if (flip[q] < 0) {
          flip[q] = want;
          queue.push_back(q);
        } else if (flip[q] != want) {
          orientable = false;
        }
      }
    }
    if (!orientable) {
      ++r.nonOrientableParts;
      r.droppedNonOrientableFaces += static_cast<int>(part.size());
      for (int p : part) alive[p] = 0;
      continue;
    }
    // Which of the two orientations: a closed part encloses positive volume; an open one changes fewest faces.
    int flipped = 0;
    for (int p : part) flipped += flip[p];
    bool invert = 2 * flipped > static_cast<int>(part.size());
    if (closed) {
      double volume = 0;
      for (int p : part) {
        const auto& v = polys[p].v;
        double sv = 0;
        for (const auto& t : polys[p].tri) sv += x[v[t[0]]].dot(x[v[t[1]]].cross(x[v[t[2]]]));
        volume += flip[p] ? -sv : sv;
      }
      invert = volume < 0;
    }
    for (int p : part)
      if ((flip[p] == 1) != invert) {
        reverse(polys[p]);
        ++r.flippedFaces;
      }
  }
  polys = keep(polys, alive);
}

void splitVertices(std::vector<Eigen::Vector3d>& positions, std::vector<int>& positionLine, std::vector<Poly>& polys,
                   RepairReport& r) {
  std::vector<int> cornerStart(polys.size() + 1, 0);
  for (size_t p = 0; p < polys.size(); ++p) cornerStart[p + 1] = cornerStart[p] + static_cast<int>(polys[p].v.size());
  Sets fans(static_cast<size_t>(cornerStart.back()));
  const auto h = halfEdges(polys);
  forEachEdge(h, [&](size_t i, size_t j) {
    if (j - i != 2 || inside(h, i, j) || h[i].corner < 0 || h[i + 1].corner < 0) return;
    const HalfEdge &a = h[i], &b = h[i + 1];
    const int na = static_cast<int>(polys[a.poly].v.size()), nb = static_cast<int>(polys[b.poly].v.size());
    const int a0 = cornerStart[a.poly] + a.corner, a1 = cornerStart[a.poly] + (a.corner + 1) % na;
    const int b0 = cornerStart[b.poly] + b.corner, b1 = cornerStart[b.poly] + (b.corner + 1) % nb;
    if (a.from != b.from) {
      fans.unite(a0, b1), fans.unite(a1, b0);
    } else { // not oriented (orientation left out of the repair)
      fans.unite(a0, b0), fans.unite(a1, b1);
    }
  });
  std::unordered_map<int, int> fanVertex; // fan root -> vertex it gets
  std::vector<char> taken(positions.size(), 0);
  for (size_t p = 0; p < polys.size(); ++p)
    for (size_t k = 0; k < polys[p].v.size(); ++k) {
      int& v = polys[p].v[k];
      const int root = fans.find(cornerStart[p] + static_cast<int>(k));
      const auto it = fanVertex.find(root);
      if (it != fanVertex.end()) {
        v = it->second;
      } else if (!taken[v]) {
        taken[v] = 1;
        fanVertex.emplace(root, v);
      } else { // another fan of a vertex already taken: a copy
        const int copy = static_cast<int>(positions.size());
        positions.push_back(positions[v]);
        positionLine.push_back(0);
        taken.push_back(1);
        fanVertex.emplace(root, copy);
        v = copy;
        ++r.splitVertices;
      }
    }
}

void filterParts(std::vector<Poly>& polys, const RepairOptions& o, RepairReport& r) {
  int count = 0;
  const std::vector<int> part = parts(polys, count);
  std::vector<int> size(count, 0);
  for (size_t p = 0; p < polys.size(); ++p) size[part[p]] += polys[p].triangles();
  const int largest = static_cast<int>(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<char> keepPart(count, 1), alive(polys.size(), 1);
  for (int k = 0; k < count; ++k) {
    keepPart[k] = (!o.keepLargestPart || k == largest) && size[k] >= o.minPartFaces;
    r.droppedParts += !keepPart[k];
  }
  for (size_t p = 0; p < polys.size(); ++p)
    if (!keepPart[part[p]]) alive[p] = 0, ++r.droppedPartFaces;
  polys = keep(polys, alive);
}

// The triangles every step checked are the ones the reader will make of the written polygon: a flipped polygon's
// mirrored triangles are not always what ear clipping makes of the reversed corners (a fold can then come out as
// a zero-area triangle or a diagonal on an edge of another face, as the OBJ fuzzer found). Such a polygon is
// written as its checked triangles.
void keepCheckedTriangles(const std::vector<Eigen::Vector3d>& x, std::vector<Poly>& polys) {
  PolygonTriangulator triangulator;
  auto canonical = [](std::vector<std::array<int, 3>> tris) {
    for (auto& t : tris) std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
    std::sort(tris.begin(), tris.end());
    return tris;
  };
  std::vector<Poly> out;
  out.reserve(polys.size());
  for (Poly& p : polys) {
    if (p.v.size() <= 3 ||
        canonical(triangulator.triangulate(x, p.v.data(), static_cast<int>(p.v.size()))) == canonical(p.tri)) {
      out.push_back(std::move(p));
      continue;
    }
    for (const auto& t : p.tri) {
      Poly q = corners(p, t);
      q.tri = {{0, 1, 2}};
      out.push_back(std::move(q));
    }
  }
  polys = std::move(out);
}

} // namespace

Status repairModel(const ObjModel& in, const RepairOptions& o, ObjModel& out, RepairReport& report) {
  RepairReport r;
  std::vector<Poly> polys(in.nPolygons());
  const bool hasVT = in.cornerVT.size() == in.cornerV.size(), hasVN = in.cornerVN.size() == in.cornerV.size();
  for (int p = 0; p < in.nPolygons(); ++p) {
    Poly& q = polys[p];
    for (int c = in.polyStart[p]; c < in.polyStart[p + 1]; ++c) {
      q.v.push_back(in.cornerV[c]);
      q.vt.push_back(hasVT ? in.cornerVT[c] : -1);
      q.vn.push_back(hasVN ? in.cornerVN[c] : -1);
    }
    q.material = p < static_cast<int>(in.polyMaterial.size()) ? in.polyMaterial[p] : -1;
    q.line = p < static_cast<int>(in.polyLine.size()) ? in.polyLine[p] : 0;
  }
  for (const Poly& p : polys)
    for (int v : p.v)
      if (v < 0 || v >= static_cast<int>(in.positions.size()) || !in.positions[v].allFinite())
        return Status::invalid(in.sourcePath + ": cannot repair: a face refers to a missing or non-finite vertex");
  r.facesBefore = in.nPolygons();
  triangulate(in.positions, polys);
  parts(polys, r.partsBefore);

  std::vector<Eigen::Vector3d> positions = in.positions;
  std::vector<int> positionLine = in.positionLine;
  positionLine.resize(positions.size(), 0);
  if (o.weld) weld(positions, polys, o.weldTolerance, r);
  triangulate(positions, polys);
  if (o.dropDegenerate) dropDegenerate(positions, polys, o.areaThreshold, r);
  if (o.fixNonManifoldEdges) dropNonManifoldEdgeFaces(polys, r);
  if (o.orient) orient(positions, polys, r);
  if (o.splitNonManifoldVertices) splitVertices(positions, positionLine, polys, r);
  if (o.keepLargestPart || o.minPartFaces > 0) filterParts(polys, o, r);
  keepCheckedTriangles(positions, polys);
  report = r;
  if (polys.empty()) return Status::invalid(in.sourcePath + ": nothing is left after the repair");

  ObjModel m = in;
  m.positions = std::move(positions);
  m.positionLine = std::move(positionLine);
  m.polyStart.assign(1, 0);
  m.cornerV.clear(), m.cornerVT.clear(), m.cornerVN.clear(), m.polyMaterial.clear(), m.polyLine.clear();
  for (const Poly& p : polys) {
    m.cornerV.insert(m.cornerV.end(), p.v.begin(), p.v.end());
    m.cornerVT.insert(m.cornerVT.end(), p.vt.begin(), p.vt.end());
    m.cornerVN.insert(m.cornerVN.end(), p.vn.begin(), p.vn.end());
    m.polyStart.push_back(static_cast<int>(m.cornerV.size()));
    m.polyMaterial.push_back(p.material);
    m.polyLine.push_back(p.line);
  }
  if (!hasVT) m.cornerVT.assign(m.cornerV.size(), -1);
  if (!hasVN) m.cornerVN.assign(m.cornerV.size(), -1);
  r.facesAfter = m.nPolygons();
  parts(polys, r.partsAfter);
  m.headerComments.push_back("Repaired by SpinPaint:");
  for (const std::string& line : r.lines()) m.headerComments.push_back("  " + line);
  if (!r.changedAnything()) m.headerComments.back() += " nothing to repair";
  out = std::move(m);
  report = r;
  return Status::success();
}

} // namespace spin
