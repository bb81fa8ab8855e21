#include "spin/solver/rho_filters.h"

#include "spin/base/tolerances.h"
#include "spin/mesh/geometry.h"
#include "spin/numerics/cholmod_threads.h"

#include <Eigen/CholmodSupport>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <memory>
#include <vector>

namespace spin {

namespace {
Eigen::Vector3d centroid(const TriMesh& m, int f) {
  return ((m.V.row(m.F(f, 0)) + m.V.row(m.F(f, 1)) + m.V.row(m.F(f, 2))) / 3.0).transpose();
}
} // namespace

Eigen::SparseMatrix<double> faceLaplacian(const TriMesh& mesh) {
  // Faces on each undirected edge, from a sorted list of (edge key, face).
  const long long n = mesh.nVertices();
  std::vector<std::pair<long long, int>> half;
  half.reserve(3 * mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const int a = mesh.F(f, c), b = mesh.F(f, (c + 1) % 3);
      half.emplace_back(std::min(a, b) * n + std::max(a, b), f);
    }
  std::sort(half.begin(), half.end());
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k + 1 < half.size(); ++k) {
    if (half[k].first != half[k + 1].first) continue;
    const int i = half[k].second, j = half[k + 1].second;
    const long long key = half[k].first;
    const int a = static_cast<int>(key / n), b = static_cast<int>(key % n);
    const double length = (mesh.V.row(a) - mesh.V.row(b)).norm();
    const double w = safeRatio(length, (centroid(mesh, i) - centroid(mesh, j)).norm());
    t.emplace_back(i, i, w);
    t.emplace_back(j, j, w);
    t.emplace_back(i, j, -w);
    t.emplace_back(j, i, -w);
    ++k; // a manifold edge has at most two faces
  }
  Eigen::SparseMatrix<double> L(mesh.nFaces(), mesh.nFaces());
  L.setFromTriplets(t.begin(), t.end());
  return L;
}

double dirichletEnergy(const TriMesh& mesh, const Eigen::VectorXd& rho) {
  return rho.dot(faceLaplacian(mesh) * rho);
}

double areaWeightedMean(const TriMesh& mesh, const Eigen::VectorXd& rho) {
  const Eigen::VectorXd a = faceAreas(mesh.V, mesh.F);
  return a.dot(rho) / a.sum();
}

struct RhoFilter::Internals {
  using Factor = Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>;
  struct Slot {
    double time = -1;
    std::unique_ptr<Factor> factor;
    std::uint64_t used = 0;
  };
  Eigen::SparseMatrix<double> L;
  Eigen::VectorXd area;
  std::vector<Slot> slots; // the factors of the last few times (least recently used goes first)
  std::size_t maxSlots = 4;
  std::uint64_t clock = 0;
  int factorizations = 0;
};

RhoFilter::RhoFilter(const TriMesh& mesh, int cachedTimes) : d_(std::make_unique<Internals>()) {
  d_->L = faceLaplacian(mesh);
  d_->area = faceAreas(mesh.V, mesh.F);
  d_->maxSlots = static_cast<std::size_t>(std::max(1, cachedTimes));
}
RhoFilter::~RhoFilter() = default;

int RhoFilter::factorizations() const {
  return d_->factorizations;
}

Status RhoFilter::lowPass(const Eigen::VectorXd& rho, double t, Eigen::VectorXd& out) {
  if (rho.size() != d_->area.size()) return Status::invalid("rho does not have one value per face");
  if (!(t >= 0) || !std::isfinite(t)) return Status::invalid("the filter time must be a finite number >= 0");
  if (t == 0) return out = rho, Status::success();
  Internals& d = *d_;
  Internals::Slot* slot = nullptr;
  for (Internals::Slot& s : d.slots)
    if (s.time == t) slot = &s;
  if (!slot) {
    if (d.slots.size() < d.maxSlots) {
      d.slots.emplace_back();
      slot = &d.slots.back();
    } else {
      slot = &*std::min_element(d.slots.begin(), d.slots.end(),
                                [](const Internals::Slot& a, const Internals::Slot& b) { return a.used < b.used; });
    }
    slot->time = -1;
    if (!slot->factor) {
      slot->factor = std::make_unique<Internals::Factor>();
      slot->factor->cholmod().print = 0;
    }
    Eigen::SparseMatrix<double> A = d.L * t;
    for (int f = 0; f < A.rows(); ++f) A.coeffRef(f, f) += d.area[f];
    limitCholmodOpenMPThreads();
    slot->factor->compute(A);
    ++d.factorizations;
    if (slot->factor->info() != Eigen::Success)
      return Status::fail(StatusCode::FactorizationFailed, "the heat-diffusion matrix could not be factorised");
    slot->time = t;
  }
  slot->used = ++d.clock;
  out = slot->factor->solve(Eigen::VectorXd(d.area.cwiseProduct(rho)));
  // The diffusion keeps the area-weighted mean. A time so long that the areas are lost in rounding beside t L_F
  // (the matrix is then singular in all but name) gives values that do not: said, never returned as a result.
  // (Relative to the largest |rho|, so that rho near the largest double does not overflow the check.)
  const double largest = rho.cwiseAbs().maxCoeff();
  const double drift = largest > 0 && std::isfinite(largest) && out.allFinite()
                           ? std::abs(d.area.dot(out / largest) - d.area.dot(rho / largest)) / d.area.sum()
                           : 0.0;
  if (!(drift <= 1e-6)) {
    char text[200];
    std::snprintf(text, sizeof text,
                  "the filter time %g is too long for this mesh: the diffusion is lost in rounding (its result does "
                  "not keep the mean)",
                  t);
    return Status::fail(StatusCode::NotConverged, text);
  }
  return Status::success();
}

Status RhoFilter::highPass(const Eigen::VectorXd& rho, double t, Eigen::VectorXd& out) {
  Eigen::VectorXd low;
  Status s = lowPass(rho, t, low);
  if (s.ok()) out = rho - low;
  return s;
}

Status RhoFilter::unsharpMask(const Eigen::VectorXd& rho, double amount, double t, Eigen::VectorXd& out) {
  if (!std::isfinite(amount)) return Status::invalid("the unsharp amount must be finite");
  Eigen::VectorXd high;
  Status s = highPass(rho, t, high);
  if (s.ok()) out = rho + amount * high;
  return s;
}

Eigen::VectorXd rhoFromDisplacement(const TriMesh& mesh, const Eigen::VectorXd& g) {
  SPIN_ASSERT(g.size() == mesh.nVertices(), "g needs one value per vertex");
  const Eigen::VectorXd lapG = 0.5 * (cotanLaplacian(mesh) * g).cwiseQuotient(vertexAreas(mesh.V, mesh.F));
  Eigen::VectorXd rho(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f) rho[f] = (lapG[mesh.F(f, 0)] + lapG[mesh.F(f, 1)] + lapG[mesh.F(f, 2)]) / 3.0;
  return rho;
}

} // namespace spin
