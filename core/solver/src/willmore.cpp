#include "spin/solver/willmore.h"

#include "spin/mesh/geometry.h"

namespace spin {

Eigen::VectorXd meanCurvature(const TriMesh& mesh, const Eigen::MatrixX3d& X) {
  TriMesh at = mesh; // the Laplacian of the surface X, with mesh's connectivity
  at.V = X;
  const Eigen::MatrixX3d LX = cotanLaplacian(at) * X;
  const Eigen::VectorXd mass = vertexAreas(X, mesh.F);
  const Eigen::MatrixX3d N = vertexNormals(X, mesh.F);
  Eigen::VectorXd H(mesh.nVertices());
  for (int v = 0; v < mesh.nVertices(); ++v)
    H[v] = mesh.isBoundaryVertex[v] ? 0.0 : 0.5 * LX.row(v).dot(N.row(v)) / mass[v];
  return H;
}

Eigen::VectorXd meanCurvaturePerFace(const TriMesh& mesh, const Eigen::MatrixX3d& X) {
  const Eigen::VectorXd H = meanCurvature(mesh, X);
  Eigen::VectorXd Hf(mesh.nFaces());
  for (int f = 0; f < mesh.nFaces(); ++f) {
    double sum = 0;
    int count = 0;
    for (int c = 0; c < 3; ++c)
      if (!mesh.isBoundaryVertex[mesh.F(f, c)]) sum += H[mesh.F(f, c)], ++count;
    Hf[f] = count ? sum / count : 0.0;
  }
  return Hf;
}

double willmoreEnergy(const TriMesh& mesh, const Eigen::MatrixX3d& X) {
  const Eigen::VectorXd H = meanCurvature(mesh, X);
  const Eigen::VectorXd mass = vertexAreas(X, mesh.F);
  return H.cwiseProduct(H).dot(mass);
}

} // namespace spin
