#include "spin/mesh/decimate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <queue>

namespace spin {

namespace {

struct Candidate {
  double length2;
  int a, b;
  bool operator<(const Candidate& o) const { return length2 > o.length2; } // std::priority_queue: shortest on top
};

// 4 sqrt(3) area / sum of squared edges: 1 for an equilateral triangle, 0 for a degenerate one.
double shapeQuality(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const double sum = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  if (!(sum > 0)) return 0;
  return 2.0 * std::sqrt(3.0) * (b - a).cross(c - a).norm() / sum;
}

constexpr double kMinQuality = 0.3;
constexpr double kMinNormalCosine = 0.3;

class Collapser {
public:
  Collapser(const TriMesh& mesh, const std::vector<char>* pinned)
      : mesh_(mesh), pinned_(pinned), faces_(mesh.nFaces()), alive_(mesh.nFaces(), 1) {
    around_.resize(mesh.nVertices());
    for (int f = 0; f < mesh.nFaces(); ++f)
      for (int k = 0; k < 3; ++k) {
        faces_[f][k] = mesh.F(f, k);
        around_[mesh.F(f, k)].push_back(f);
      }
    gone_.assign(mesh.nVertices(), 0);
    left_ = mesh.nFaces();
  }

  int facesLeft() const { return left_; }
  bool gone(int v) const { return gone_[v] != 0; }

  double length2(int a, int b) const { return (mesh_.V.row(a) - mesh_.V.row(b)).squaredNorm(); }

  bool adjacent(int a, int b) const {
    for (int f : around_[a])
      if (contains(f, b)) return true;
    return false;
  }

  /// The worst shape quality of the faces that merging u into v leaves, -1 when the link condition or the shape
  /// checks forbid it.
  double check(int u, int v) {
    if (mesh_.isBoundaryVertex[u] || (pinned_ && (*pinned_)[u])) return -1;
    int tips[2], shared[2], nShared = 0;
    for (int f : around_[u])
      if (contains(f, v)) {
        if (nShared == 2) return -1;
        shared[nShared] = f;
        tips[nShared++] = third(f, u, v);
      }
    if (nShared != 2 || tips[0] == tips[1]) return -1;
    neighbours(u, nu_);
    neighbours(v, nv_);
    int common = 0;
    for (size_t i = 0, j = 0; i < nu_.size() && j < nv_.size();) {
      if (nu_[i] < nv_[j])
        ++i;
      else if (nu_[i] > nv_[j])
        ++j;
      else
        ++common, ++i, ++j;
    }
    if (common != 2) return -1; // only the tips: the link condition on vertices
    double worst = 1;
    for (int f : around_[u]) {
      if (f == shared[0] || f == shared[1]) continue;
      std::array<int, 3> g = faces_[f];
      for (int& x : g)
        if (x == u) x = v;
      const Eigen::Vector3d a = mesh_.V.row(g[0]), b = mesh_.V.row(g[1]), c = mesh_.V.row(g[2]);
      const Eigen::Vector3d n1 = (b - a).cross(c - a);
      const Eigen::Vector3d n0 = (mesh_.V.row(faces_[f][1]) - mesh_.V.row(faces_[f][0]))
                                     .cross(mesh_.V.row(faces_[f][2]) - mesh_.V.row(faces_[f][0]))
                                     .transpose();
      if (!(n1.dot(n0) > kMinNormalCosine * n1.norm() * n0.norm())) return -1;
      const double q = shapeQuality(a, b, c);
      if (q < kMinQuality) return -1;
      worst = std::min(worst, q);
      // The link condition on edges: the rewired face must not exist already (a valence-3 u on a tetrahedron).
      for (int h : around_[v])
        if (contains(h, g[0]) && contains(h, g[1]) && contains(h, g[2])) return -1;
    }
    return worst;
  }

  /// Merges u into v (check(u, v) passed just before); pushes v's new edges.
  void apply(int u, int v, std::priority_queue<Candidate>& heap) {
    neighbours(u, nu_);
    int shared[2], nShared = 0;
    for (int f : around_[u])
      if (contains(f, v) && nShared < 2) shared[nShared++] = f;
    for (int s : shared) {
      alive_[s] = 0;
      for (int x : faces_[s]) {
        if (x == u) continue;
        std::vector<int>& list = around_[x];
        list.erase(std::find(list.begin(), list.end(), s));
      }
    }
    for (int f : around_[u]) {
      if (!alive_[f]) continue;
      for (int& x : faces_[f])
        if (x == u) x = v;
      around_[v].push_back(f);
    }
    around_[u].clear();
    around_[u].shrink_to_fit();
    gone_[u] = 1;
    left_ -= 2;
    for (int w : nu_)
      if (w != v) heap.push({length2(v, w), v, w});
  }

  void pushEdges(std::priority_queue<Candidate>& heap) {
    for (int f = 0; f < mesh_.nFaces(); ++f) {
      if (!alive_[f]) continue;
      for (int k = 0; k < 3; ++k) {
        const int a = faces_[f][k], b = faces_[f][(k + 1) % 3];
        if (a < b || !isInteriorEdge(a, b)) heap.push({length2(a, b), a, b}); // each edge once
      }
    }
  }

  Eigen::MatrixX3i result() const {
    Eigen::MatrixX3i F(left_, 3);
    int r = 0;
    for (int f = 0; f < mesh_.nFaces(); ++f)
      if (alive_[f]) F.row(r++) << faces_[f][0], faces_[f][1], faces_[f][2];
    return F;
  }

private:
  bool contains(int f, int x) const { return faces_[f][0] == x || faces_[f][1] == x || faces_[f][2] == x; }
  int third(int f, int a, int b) const {
    for (int x : faces_[f])
      if (x != a && x != b) return x;
    return -1;
  }
  // A boundary edge has one face: it is pushed from that face whichever way it runs.
  bool isInteriorEdge(int a, int b) const {
    int n = 0;
    for (int f : around_[a]) n += contains(f, b);
    return n == 2;
  }
  void neighbours(int x, std::vector<int>& out) const {
    out.clear();
    for (int f : around_[x])
      for (int w : faces_[f])
        if (w != x) out.push_back(w);
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
  }

  const TriMesh& mesh_;
  const std::vector<char>* pinned_; // vertices that stay, besides the boundary's (null: none)
  std::vector<std::array<int, 3>> faces_;
  std::vector<char> alive_, gone_;
  std::vector<std::vector<int>> around_; // the live faces at each vertex
  std::vector<int> nu_, nv_;
  int left_ = 0;
};

} // namespace

Status decimate(const TriMesh& mesh, int targetFaces, Decimation& out, const CancelToken& cancel,
                const std::vector<char>* pinned) {
  if (!mesh.solvable() || mesh.nFaces() == 0) return Status::invalid("decimation needs a solvable surface");
  if (pinned && pinned->size() != static_cast<size_t>(mesh.nVertices()))
    return Status::invalid("the pinned vertices do not match the mesh");
  Collapser c(mesh, pinned);
  // Rounds: a collapse refused once can become possible after its neighbours moved, so the edges left are
  // queued again while a round still collapsed something.
  for (int round = 0; round < 4 && c.facesLeft() > targetFaces; ++round) {
    std::priority_queue<Candidate> heap;
    c.pushEdges(heap);
    const int before = c.facesLeft();
    long pops = 0;
    while (c.facesLeft() > targetFaces && !heap.empty()) {
      if ((++pops & 65535) == 0 && cancel.cancelled()) return Status::cancelled("the decimation was cancelled");
      const Candidate e = heap.top();
      heap.pop();
      if (c.gone(e.a) || c.gone(e.b) || !c.adjacent(e.a, e.b)) continue;
      // The direction that leaves the better triangles.
      const double ab = c.check(e.a, e.b), ba = c.check(e.b, e.a);
      if (ab < 0 && ba < 0) continue;
      if (ab >= ba)
        c.apply(e.a, e.b, heap);
      else
        c.apply(e.b, e.a, heap);
    }
    if (c.facesLeft() == before) break;
  }
  out.F = c.result();
  return Status::success();
}

} // namespace spin
