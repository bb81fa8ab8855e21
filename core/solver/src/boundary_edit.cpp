#include "spin/solver/boundary_edit.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace spin {

void interpolateHandles(const TriMesh& m, const std::vector<BoundaryHandle>& handles, Eigen::VectorXd& twist,
                        Eigen::VectorXd& tilt) {
  twist = Eigen::VectorXd::Zero(m.nVertices());
  tilt = Eigen::VectorXd::Zero(m.nVertices());
  std::vector<int> handleOf(m.nVertices(), -1);
  for (std::size_t h = 0; h < handles.size(); ++h)
    if (handles[h].vertex >= 0 && handles[h].vertex < m.nVertices() && m.isBoundaryVertex[handles[h].vertex])
      handleOf[handles[h].vertex] = static_cast<int>(h);
  for (const std::vector<int>& loop : m.boundaryLoops) {
    const int n = static_cast<int>(loop.size());
    // Arc length along the loop and the handles on it, in loop order.
    std::vector<double> s(n + 1, 0.0);
    for (int i = 0; i < n; ++i) s[i + 1] = s[i] + (m.V.row(loop[(i + 1) % n]) - m.V.row(loop[i])).norm();
    const double length = s[n];
    std::vector<int> on; // loop indices of handles
    for (int i = 0; i < n; ++i)
      if (handleOf[loop[i]] >= 0) on.push_back(i);
    if (on.empty()) continue;
    for (std::size_t k = 0; k < on.size(); ++k) {
      const int i0 = on[k], i1 = on[(k + 1) % on.size()];
      const BoundaryHandle &a = handles[handleOf[loop[i0]]], &b = handles[handleOf[loop[i1]]];
      double span = s[i1] - s[i0];
      if (span <= 0) span += length; // wraps around (or the one handle to itself: the whole loop)
      for (int step = 0, i = i0;; ++step) {
        double along = s[i] - s[i0];
        if (along < 0) along += length;
        const double t = span > 0 ? std::min(1.0, along / span) : 0.0;
        const double w = on.size() == 1 ? 0.0 : 0.5 * (1 - std::cos(M_PI * t)); // cosine ease: slope 0 at handles
        twist[loop[i]] = (1 - w) * a.twistDegrees + w * b.twistDegrees;
        tilt[loop[i]] = (1 - w) * a.tiltDegrees + w * b.tiltDegrees;
        i = (i + 1) % n;
        if (i == i1 || step > n) break;
      }
    }
  }
}

std::vector<Eigen::Vector3d> turnedTangents(const TriMesh& m, const Eigen::MatrixX3d& T, const Eigen::MatrixX3d& N,
                                            const Eigen::VectorXd& twist, const Eigen::VectorXd& tilt) {
  std::vector<Eigen::Vector3d> out(m.nVertices(), Eigen::Vector3d::Zero());
  for (int v = 0; v < m.nVertices(); ++v) {
    if (!m.isBoundaryVertex[v]) continue;
    const Eigen::Vector3d t = T.row(v).transpose(), n = N.row(v).transpose().normalized();
    const double a = twist[v] * M_PI / 180, b = tilt[v] * M_PI / 180;
    const Eigen::Vector3d twisted = Eigen::AngleAxisd(a, n) * t; // within the surface
    const Eigen::Vector3d axis = n.cross(twisted);               // B of the twisted tangent
    if (axis.norm() < 1e-12) {                                   // a tangent along N: no tilt axis
      out[v] = twisted.normalized();
      continue;
    }
    out[v] = (Eigen::AngleAxisd(-b, axis.normalized()) * twisted).normalized(); // up towards N for b > 0
  }
  return out;
}

std::vector<Eigen::Vector3d> flattenedTangents(const TriMesh& m, const Eigen::MatrixX3d& T) {
  std::vector<Eigen::Vector3d> out(m.nVertices(), Eigen::Vector3d::Zero());
  for (const std::vector<int>& loop : m.boundaryLoops) {
    Eigen::MatrixX3d P(static_cast<Eigen::Index>(loop.size()), 3);
    for (std::size_t i = 0; i < loop.size(); ++i) P.row(static_cast<Eigen::Index>(i)) = m.V.row(loop[i]);
    const Eigen::RowVector3d c = P.colwise().mean();
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(P.rowwise() - c, Eigen::ComputeThinV);
    const Eigen::Vector3d normal = svd.matrixV().col(2); // the plane's normal: the least-spread direction
    for (int v : loop) {
      Eigen::Vector3d t = T.row(v).transpose();
      t -= t.dot(normal) * normal;
      out[v] = t.norm() > 1e-12 ? Eigen::Vector3d(t.normalized()) : Eigen::Vector3d(normal.unitOrthogonal());
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> tangentsOf(const TriMesh& m, const Eigen::MatrixX3d& X, bool central) {
  std::vector<Eigen::Vector3d> out(m.nVertices(), Eigen::Vector3d::Zero());
  for (const std::vector<int>& loop : m.boundaryLoops)
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const int v = loop[i], next = loop[(i + 1) % loop.size()], before = loop[(i + loop.size() - 1) % loop.size()];
      out[v] = (X.row(next) - X.row(central ? before : v)).transpose().normalized();
    }
  return out;
}

bool BoundarySpec::keepsTangents() const {
  if (!active || base) return false;
  if (twistAll != 0 || tiltAll != 0) return false;
  for (const BoundaryHandle& h : handles)
    if (h.twistDegrees != 0 || h.tiltDegrees != 0) return false;
  return true;
}

bool BoundarySpec::operator==(const BoundarySpec& o) const {
  if (active != o.active || base != o.base || baseSource != o.baseSource || twistAll != o.twistAll ||
      tiltAll != o.tiltAll || handles.size() != o.handles.size())
    return false;
  for (std::size_t i = 0; i < handles.size(); ++i)
    if (handles[i].vertex != o.handles[i].vertex || handles[i].twistDegrees != o.handles[i].twistDegrees ||
        handles[i].tiltDegrees != o.handles[i].tiltDegrees)
      return false;
  return true;
}

std::vector<Eigen::Vector3d> boundaryTargets(const TriMesh& m, const BoundarySpec& spec, const Eigen::MatrixX3d& T,
                                             const Eigen::MatrixX3d& N) {
  Eigen::VectorXd twist, tilt;
  interpolateHandles(m, spec.handles, twist, tilt);
  for (int v = 0; v < m.nVertices(); ++v)
    if (m.isBoundaryVertex[v]) twist[v] += spec.twistAll, tilt[v] += spec.tiltAll;
  if (!spec.base || static_cast<int>(spec.base->size()) != m.nVertices()) return turnedTangents(m, T, N, twist, tilt);
  Eigen::MatrixX3d B = T;
  for (int v = 0; v < m.nVertices(); ++v)
    if (m.isBoundaryVertex[v] && (*spec.base)[v].stableNorm() > 1e-12)
      B.row(v) = (*spec.base)[v].stableNormalized().transpose();
  return turnedTangents(m, B, N, twist, tilt);
}

int nearestBoundaryVertex(const TriMesh& m, const Eigen::Vector3d& p) {
  int best = -1;
  double bestD = std::numeric_limits<double>::infinity();
  for (const std::vector<int>& loop : m.boundaryLoops)
    for (int v : loop) {
      const double d = (m.V.row(v).transpose() - p).squaredNorm();
      if (d < bestD) bestD = d, best = v;
    }
  return best;
}

} // namespace spin
