// Uses only the installed headers and SpinPaint::core: a bump painted on an icosahedral sphere, solved, and the
// geometric facts that must hold checked. Exits 0 when they do, 1 with the reason otherwise.

#include <spin/base/version.h>
#include <spin/mesh/primitives.h>
#include <spin/mesh/tri_mesh.h>
#include <spin/solver/spin_solver.h>

#include <cmath>
#include <cstdio>
#include <memory>

int main() {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  spin::icosahedralSphere(8, V, F);
  auto mesh = std::make_shared<spin::TriMesh>();
  if (const spin::Status s = spin::buildTriMesh(V, F, *mesh); !s.ok())
    return std::fprintf(stderr, "buildTriMesh: %s\n", s.message.c_str()), 1;
  // A smooth bump of rho around +z: a conformal bulge, no shear.
  Eigen::VectorXd rho(mesh->F.rows());
  for (int f = 0; f < mesh->F.rows(); ++f) {
    const Eigen::Vector3d c =
        (mesh->V.row(mesh->F(f, 0)) + mesh->V.row(mesh->F(f, 1)) + mesh->V.row(mesh->F(f, 2))) / 3;
    rho[f] = 2.0 * std::exp(-8.0 * (c.normalized() - Eigen::Vector3d::UnitZ()).squaredNorm());
  }
  spin::SpinSolver solver(mesh);
  if (!solver.setupStatus().ok()) return std::fprintf(stderr, "set-up: %s\n", solver.setupStatus().message.c_str()), 1;
  const spin::SpinResult r = solver.solve(rho, spin::SpinOptions());
  if (!r.status.ok()) return std::fprintf(stderr, "solve: %s\n", r.status.message.c_str()), 1;
  const double moved = (r.positions - mesh->V).rowwise().norm().maxCoeff();
  std::printf("SpinPaint %s: %d faces, gamma %.6g, residual %.3g, Q_mean %.6f, Q_max %.6f, largest move %.4f\n",
              spin::kVersion, static_cast<int>(mesh->F.rows()), r.eigenvalue, r.eigenResidual, r.qMean, r.qMax, moved);
  if (!r.converged) return std::fprintf(stderr, "not converged\n"), 1;
  if (!(r.qMean > 1.0 && r.qMean < 1.05)) return std::fprintf(stderr, "Q_mean %g is not near-conformal\n", r.qMean), 1;
  if (!(moved > 1e-3)) return std::fprintf(stderr, "the bump moved nothing (%g)\n", moved), 1;
  return 0;
}
