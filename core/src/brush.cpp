#include "spin/brush.h"

#include "spin/geometry.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>

namespace spin {

SurfaceHit raycast(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, const Ray& ray, bool frontFacesOnly) {
  SurfaceHit best;
  double bestT = std::numeric_limits<double>::infinity();
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    const Eigen::Vector3d e1 = b - a, e2 = c - a;
    if (frontFacesOnly && e1.cross(e2).dot(d) >= 0) continue; // the counter-clockwise side faces away
    const Eigen::Vector3d p = d.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;
    const Eigen::Vector3d s = o - a;
    const double u = s.dot(p) / det;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = d.dot(q) / det;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) / det;
    if (t <= 0 || t >= bestT) continue;
    bestT = t;
    best.hit = true;
    best.face = f;
    best.t = t;
    best.barycentric = Eigen::Vector3d(1 - u - v, u, v);
    best.point = o + t * d;
  }
  return best;
}

double falloffWeight(Falloff falloff, double s) {
  s = std::min(1.0, std::max(0.0, s));
  switch (falloff) {
  case Falloff::Smooth:
    return 0.5 * (1 + std::cos(M_PI * s));
  case Falloff::Linear:
    return 1 - s;
  case Falloff::Constant:
    return 1.0;
  case Falloff::Sharp:
    return (1 - s) * (1 - s) * (1 - s);
  }
  return 0.0;
}

BrushPainter::BrushPainter(const TriMesh& mesh) : mesh_(mesh) {
  const int nF = mesh.nFaces();
  area_ = faceAreas(mesh.V, mesh.F);
  centroid_.resize(nF, 3);
  for (int f = 0; f < nF; ++f)
    centroid_.row(f) = (mesh.V.row(mesh.F(f, 0)) + mesh.V.row(mesh.F(f, 1)) + mesh.V.row(mesh.F(f, 2))) / 3.0;
  // Faces sharing an edge, from sorted (edge key, face) pairs.
  const long long n = mesh.nVertices();
  std::vector<std::pair<long long, int>> half;
  half.reserve(3 * nF);
  for (int f = 0; f < nF; ++f)
    for (int c = 0; c < 3; ++c) {
      const long long a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      half.emplace_back(std::min(a, b) * n + std::max(a, b), f);
    }
  std::sort(half.begin(), half.end());
  adjacent_.assign(nF, {});
  for (size_t k = 0; k + 1 < half.size(); ++k)
    if (half[k].first == half[k + 1].first) {
      adjacent_[half[k].second].push_back(half[k + 1].second);
      adjacent_[half[k + 1].second].push_back(half[k].second);
    }
}

std::vector<int> BrushPainter::dab(const SurfaceHit& hit, const Brush& brush, Eigen::VectorXd& rho) const {
  std::vector<int> changed;
  if (!hit.hit || hit.face < 0 || hit.face >= mesh_.nFaces() || !(brush.radius > 0) || rho.size() != mesh_.nFaces())
    return changed;
  // The hit on the original surface, through the barycentric coordinates.
  const Eigen::Vector3d centre = hit.barycentric[0] * mesh_.V.row(mesh_.F(hit.face, 0)).transpose() +
                                 hit.barycentric[1] * mesh_.V.row(mesh_.F(hit.face, 1)).transpose() +
                                 hit.barycentric[2] * mesh_.V.row(mesh_.F(hit.face, 2)).transpose();
  // Grow the region across edges while centroids stay within the radius.
  std::vector<int> region = {hit.face};
  std::vector<char> seen(mesh_.nFaces(), 0);
  seen[hit.face] = 1;
  for (size_t k = 0; k < region.size(); ++k)
    for (int g : adjacent_[region[k]])
      if (!seen[g] && (centroid_.row(g).transpose() - centre).norm() <= brush.radius) {
        seen[g] = 1;
        region.push_back(g);
      }
  const Eigen::VectorXd before = rho;
  for (int f : region) {
    const double w = falloffWeight(brush.falloff, (centroid_.row(f).transpose() - centre).norm() / brush.radius);
    const double s = std::min(1.0, std::max(0.0, brush.strength)) * w;
    switch (brush.mode) {
    case BrushMode::Raise:
      rho[f] += brush.strength * w;
      break;
    case BrushMode::Lower:
      rho[f] -= brush.strength * w;
      break;
    case BrushMode::Erase:
      rho[f] = before[f] * (1 - s);
      break;
    case BrushMode::Set:
      rho[f] = before[f] + s * (brush.value - before[f]);
      break;
    case BrushMode::Smooth: {
      double sum = 0, weight = 0; // area-weighted mean over the face and its edge neighbours
      for (int g : adjacent_[f]) sum += area_[g] * before[g], weight += area_[g];
      sum += area_[f] * before[f];
      weight += area_[f];
      rho[f] = before[f] + s * (sum / weight - before[f]);
      break;
    }
    }
    if (rho[f] != before[f]) changed.push_back(f);
  }
  return changed;
}

} // namespace spin
