#include "spin/editing/brush.h"

#include "spin/base/tolerances.h"
#include "spin/mesh/geometry.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <limits>

namespace spin {

const char* brushModeName(BrushMode mode) {
  switch (mode) {
  case BrushMode::Raise:
    return "raise";
  case BrushMode::Lower:
    return "lower";
  case BrushMode::Smooth:
    return "smooth";
  case BrushMode::Erase:
    return "erase";
  case BrushMode::Set:
    return "set";
  case BrushMode::Sharpen:
    return "sharpen";
  case BrushMode::Mask:
    return "mask";
  case BrushMode::Unmask:
    return "unmask";
  }
  return "?";
}

bool parseBrushMode(const std::string& name, BrushMode& out) {
  for (BrushMode m : {BrushMode::Raise, BrushMode::Lower, BrushMode::Smooth, BrushMode::Erase, BrushMode::Set,
                      BrushMode::Sharpen, BrushMode::Mask, BrushMode::Unmask})
    if (name == brushModeName(m)) return out = m, true;
  return false;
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
  adjacentWeight_.assign(nF, {});
  for (size_t k = 0; k + 1 < half.size(); ++k)
    if (half[k].first == half[k + 1].first) {
      const int f = half[k].second, g = half[k + 1].second;
      const long long key = half[k].first;
      const double length = (mesh.V.row(static_cast<int>(key / n)) - mesh.V.row(static_cast<int>(key % n))).norm();
      const double w = safeRatio(length, (centroid_.row(f) - centroid_.row(g)).norm());
      adjacent_[f].push_back(g);
      adjacent_[g].push_back(f);
      adjacentWeight_[f].push_back(w);
      adjacentWeight_[g].push_back(w);
    }
  buildGrid();
  stamp_.assign(nF, 0);
  local_.resize(nF);
}

void BrushPainter::regionLowPass(const Eigen::VectorXd& rho, double t, std::vector<double>& out) const {
  // (M + t L) x = M rho on the region (faces stamped currentStamp_), with the faces next to it held at rho:
  // the finite-volume heat step of rho_filters.h restricted to what the brush touches. Local index by position.
  const int n = static_cast<int>(region_.size());
  local_.resize(mesh_.nFaces());
  for (int i = 0; i < n; ++i) local_[region_[i]] = i;
  std::vector<Eigen::Triplet<double>> entries;
  entries.reserve(static_cast<size_t>(n) * 4);
  Eigen::VectorXd b(n);
  for (int i = 0; i < n; ++i) {
    const int f = region_[i];
    double diagonal = area_[f];
    b[i] = area_[f] * rho[f];
    for (size_t k = 0; k < adjacent_[f].size(); ++k) {
      const int g = adjacent_[f][k];
      const double w = t * adjacentWeight_[f][k];
      diagonal += w;
      if (stamp_[g] == currentStamp_)
        entries.emplace_back(i, local_[g], -w);
      else
        b[i] += w * rho[g];
    }
    entries.emplace_back(i, i, diagonal);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(entries.begin(), entries.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(A);
  out.assign(n, 0.0);
  if (solver.info() != Eigen::Success) { // cannot happen for a positive diagonal; keep rho then
    for (int i = 0; i < n; ++i) out[i] = rho[region_[i]];
    return;
  }
  const Eigen::VectorXd x = solver.solve(b);
  for (int i = 0; i < n; ++i) out[i] = x[i];
}

Eigen::Vector3d BrushPainter::originalPoint(const SurfaceHit& hit) const {
  if (hit.face < 0 || hit.face >= mesh_.nFaces()) return hit.point;
  return hit.barycentric[0] * mesh_.V.row(mesh_.F(hit.face, 0)).transpose() +
         hit.barycentric[1] * mesh_.V.row(mesh_.F(hit.face, 1)).transpose() +
         hit.barycentric[2] * mesh_.V.row(mesh_.F(hit.face, 2)).transpose();
}

std::vector<int> BrushPainter::dab(const SurfaceHit& hit, const Brush& brush, Eigen::VectorXd& rho) const {
  if (!hit.hit || hit.face < 0 || hit.face >= mesh_.nFaces()) return {};
  return dabAt(originalPoint(hit), hit.face, brush, rho);
}

std::vector<int> BrushPainter::dabAt(const Eigen::Vector3d& centre, int seedFace, const Brush& brush,
                                     Eigen::VectorXd& rho) const {
  std::vector<int> changed;
  work_ = 0;
  if (!(brush.radius > 0) || rho.size() != mesh_.nFaces() || mesh_.nFaces() == 0 || !centre.allFinite()) return changed;
  if (seedFace < 0 || seedFace >= mesh_.nFaces()) seedFace = nearestFace(centre);
  // The centre and its mirror images (every combination of the chosen planes), each painted once.
  std::vector<Eigen::Vector3d> centres = {centre};
  for (int axis = 0; axis < 3; ++axis) {
    if (!brush.mirror[axis]) continue;
    const size_t n = centres.size();
    for (size_t i = 0; i < n; ++i) {
      Eigen::Vector3d m = centres[i];
      m[axis] = -m[axis];
      centres.push_back(m);
    }
  }
  // Every image reads rho as it was before this call: all updates are computed first, then applied (the
  // additive modes add up where mirror images overlap, the others take the last image's value).
  std::vector<std::pair<int, double>> updates;
  const bool additive = brush.mode == BrushMode::Raise || brush.mode == BrushMode::Lower;
  for (size_t i = 0; i < centres.size(); ++i) {
    if (i > 0 && (centres[i] - centre).norm() < 1e-12 * (1 + centre.norm())) continue; // on the plane itself
    const int seed = i == 0 ? seedFace : nearestFace(centres[i]);
    if (seed < 0) continue;
    const size_t first = updates.size();
    grow(seed, centres[i], brush, rho, updates);
    if (additive)
      for (size_t k = first; k < updates.size(); ++k) updates[k].second -= rho[updates[k].first]; // as deltas
  }
  for (const auto& [f, value] : updates) {
    const double old = rho[f];
    rho[f] = additive ? rho[f] + value : value;
    if (rho[f] != old) changed.push_back(f);
  }
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  return changed;
}

void BrushPainter::grow(int seedFace, const Eigen::Vector3d& centre, const Brush& brush, const Eigen::VectorXd& rho,
                        std::vector<std::pair<int, double>>& updates) const {
  // Grow the region across edges while centroids stay within the radius (stamps instead of an O(F) clear).
  if (stamp_.size() != static_cast<size_t>(mesh_.nFaces())) stamp_.assign(mesh_.nFaces(), 0), currentStamp_ = 0;
  if (++currentStamp_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0), currentStamp_ = 1;
  region_.assign(1, seedFace);
  stamp_[seedFace] = currentStamp_;
  for (size_t k = 0; k < region_.size(); ++k)
    for (int g : adjacent_[region_[k]])
      if (++work_, stamp_[g] != currentStamp_ && (centroid_.row(g).transpose() - centre).norm() <= brush.radius) {
        stamp_[g] = currentStamp_;
        region_.push_back(g);
      }
  // Smooth and Sharpen: the heat low-pass of rho over the region, for a diffusion radius of a quarter of the brush.
  std::vector<double> low;
  if (brush.mode == BrushMode::Smooth || brush.mode == BrushMode::Sharpen)
    regionLowPass(rho, 0.0625 * brush.radius * brush.radius, low);
  for (size_t i = 0; i < region_.size(); ++i) {
    const int f = region_[i];
    const double w = falloffWeight(brush.falloff, (centroid_.row(f).transpose() - centre).norm() / brush.radius);
    const double s = std::min(1.0, std::max(0.0, brush.strength)) * w;
    double value = rho[f];
    switch (brush.mode) {
    case BrushMode::Raise:
      value += brush.strength * w;
      break;
    case BrushMode::Lower:
      value -= brush.strength * w;
      break;
    case BrushMode::Erase:
      value = rho[f] * (1 - s);
      break;
    case BrushMode::Set:
      value = rho[f] + s * (brush.value - rho[f]);
      break;
    case BrushMode::Smooth:
      value = rho[f] + s * (low[i] - rho[f]);
      break;
    case BrushMode::Sharpen:
      value = rho[f] + s * (rho[f] - low[i]);
      break;
    case BrushMode::Mask:
      value = rho[f] + s * (1.0 - rho[f]);
      break;
    case BrushMode::Unmask:
      value = rho[f] * (1 - s);
      break;
    }
    updates.emplace_back(f, value);
  }
}

std::size_t BrushPainter::memoryBytes() const {
  std::size_t bytes = sizeof(*this) + centroid_.size() * sizeof(double) + area_.size() * sizeof(double);
  for (const auto& a : adjacent_) bytes += sizeof(a) + a.capacity() * sizeof(int);
  for (const auto& w : adjacentWeight_) bytes += sizeof(w) + w.capacity() * sizeof(double);
  bytes += cellKey_.capacity() * sizeof(std::uint64_t) + cellFace_.capacity() * sizeof(int);
  bytes += stamp_.capacity() * sizeof(unsigned) + local_.capacity() * sizeof(int) + region_.capacity() * sizeof(int);
  return bytes;
}

void BrushPainter::buildGrid() {
  const Eigen::Vector3d lo = centroid_.colwise().minCoeff().transpose(),
                        hi = centroid_.colwise().maxCoeff().transpose();
  const double extent = std::max((hi - lo).maxCoeff(), 1e-12);
  // About two centroids per cell on a surface: cells of the mean spacing.
  cell_ = std::max(extent / std::max(1.0, std::sqrt(static_cast<double>(mesh_.nFaces()) / 2.0)), 1e-12);
  origin_ = lo;
  for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil((hi[k] - lo[k]) / cell_)) + 1);
  // A dense grid of these dimensions would be ~F^1.5 cells (632^3 vectors at 800k faces: 6 GB); the occupied
  // cells alone are at most F.
  std::vector<std::pair<std::uint64_t, int>> keyed(mesh_.nFaces());
  for (int f = 0; f < mesh_.nFaces(); ++f) {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k)
      c[k] = std::min(dims_[k] - 1, std::max(0, static_cast<int>((centroid_(f, k) - origin_[k]) / cell_)));
    keyed[f] = {(static_cast<std::uint64_t>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0], f};
  }
  std::sort(keyed.begin(), keyed.end());
  cellKey_.resize(keyed.size());
  cellFace_.resize(keyed.size());
  for (size_t i = 0; i < keyed.size(); ++i) cellKey_[i] = keyed[i].first, cellFace_[i] = keyed[i].second;
}

int BrushPainter::nearestFace(const Eigen::Vector3d& p) const {
  if (cellKey_.empty() || !p.allFinite()) return -1;
  Eigen::Vector3i c;
  for (int k = 0; k < 3; ++k)
    c[k] = std::min(dims_[k] - 1, std::max(0, static_cast<int>(std::floor((p[k] - origin_[k]) / cell_))));
  int best = -1;
  double bestD = std::numeric_limits<double>::infinity();
  const auto visit = [&](int x, int y, int z) {
    ++work_;
    if (x < 0 || y < 0 || z < 0 || x >= dims_[0] || y >= dims_[1] || z >= dims_[2]) return;
    const std::uint64_t key = (static_cast<std::uint64_t>(z) * dims_[1] + y) * dims_[0] + x;
    const auto [first, last] = std::equal_range(cellKey_.begin(), cellKey_.end(), key);
    for (auto it = first; it != last; ++it) {
      const int f = cellFace_[static_cast<size_t>(it - cellKey_.begin())];
      ++work_;
      const double d = (centroid_.row(f).transpose() - p).squaredNorm();
      if (d < bestD) bestD = d, best = f;
    }
  };
  // Grow the searched shell of cells (only the shell: 6 faces of the cube of radius r) until a found face cannot
  // be beaten by a farther shell. A point far inside an empty part of the grid (a mirror image inside a model)
  // would need ~(far / cell)^3 cells: once the cells visited pass the number of faces, one pass over every
  // centroid is cheaper and ends the search.
  const std::size_t budget = static_cast<std::size_t>(mesh_.nFaces()), start = work_;
  for (int r = 0; r <= std::max({dims_[0], dims_[1], dims_[2]}); ++r) {
    for (int z = c[2] - r; z <= c[2] + r; ++z)
      for (int y = c[1] - r; y <= c[1] + r; ++y) {
        if (std::abs(z - c[2]) == r || std::abs(y - c[1]) == r) {
          for (int x = c[0] - r; x <= c[0] + r; ++x) visit(x, y, z);
        } else {
          visit(c[0] - r, y, z);
          if (r > 0) visit(c[0] + r, y, z);
        }
      }
    if (best >= 0 && std::sqrt(bestD) <= r * cell_) break;
    if (work_ - start > budget) {
      for (int f = 0; f < mesh_.nFaces(); ++f) {
        ++work_;
        const double d = (centroid_.row(f).transpose() - p).squaredNorm();
        if (d < bestD) bestD = d, best = f;
      }
      break;
    }
  }
  return best;
}

std::vector<Eigen::Vector3d> StrokeSpacer::next(const Eigen::Vector3d& p, double step) {
  std::vector<Eigen::Vector3d> dabs;
  if (!p.allFinite() || !(step > 0)) return dabs;
  if (!started_) {
    started_ = true;
    last_ = p;
    carried_ = 0;
    dabs.push_back(p);
    return dabs;
  }
  const Eigen::Vector3d d = p - last_;
  const double length = d.norm();
  // Dabs at path lengths step - carried, 2 step - carried, ... along the segment (at most 10000 per sample).
  double at = step - carried_;
  while (at <= length && dabs.size() < 10000) {
    dabs.push_back(last_ + (at / length) * d);
    at += step;
  }
  carried_ = length - (at - step);
  last_ = p;
  return dabs;
}

Eigen::Vector3d BrushPainter::snap(const Eigen::Vector3d& p, int* face) const {
  const int seed = nearestFace(p);
  if (face) *face = seed;
  if (seed < 0) return p;
  Eigen::Vector3d best = p;
  double bestDistance = std::numeric_limits<double>::infinity();
  auto consider = [&](int f) {
    const Eigen::Vector3d q =
        closestPointOnTriangle(p, mesh_.V.row(mesh_.F(f, 0)).transpose(), mesh_.V.row(mesh_.F(f, 1)).transpose(),
                               mesh_.V.row(mesh_.F(f, 2)).transpose());
    const double d = (q - p).squaredNorm();
    if (d < bestDistance) {
      bestDistance = d;
      best = q;
      if (face) *face = f;
    }
  };
  consider(seed);
  for (int f : adjacent_[seed]) consider(f);
  return best;
}

} // namespace spin
