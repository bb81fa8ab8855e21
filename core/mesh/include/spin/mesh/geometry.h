#pragma once
// Geometric quantities on a TriMesh: areas, mass matrices, the cotan Laplacian, normals, the quasi-conformal
// error of a map between two immersions of the same mesh, and similarity alignment.

#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace spin {

/// #F triangle areas of positions V on the faces F (the diagonal of M_F, paper Sec. 5.4).
Eigen::VectorXd faceAreas(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

/// #V one third of the area of the triangles around each vertex (the diagonal of M_V, paper Sec. 5.4).
Eigen::VectorXd vertexAreas(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

/// #E cotan weights w_ij = (cot alpha_ij + cot beta_ij) / 2 of the mesh's edges (the Hodge star *1, Sec. 5.6);
/// a boundary edge has one angle.
Eigen::VectorXd cotanWeights(const TriMesh& mesh);

/// #V by #V cotan Laplacian d0^T *1 d0 (paper Sec. 5.6): L_ii = sum_j w_ij, L_ij = -w_ij. Symmetric positive
/// semi-definite, constants in its kernel.
Eigen::SparseMatrix<double> cotanLaplacian(const TriMesh& mesh);
/// The same from the mesh's cotanWeights(), already computed.
Eigen::SparseMatrix<double> cotanLaplacian(const TriMesh& mesh, const Eigen::VectorXd& weights);

/// #V by 3 area-weighted unit vertex normals of positions V on faces F.
Eigen::MatrixX3d vertexNormals(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

/// Total surface area and enclosed volume (divergence theorem; meaningful for closed meshes only).
double totalArea(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);
double enclosedVolume(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F);

/// Per-face quasi-conformal error (paper Sec. 6.1): the ratio sigma_max / sigma_min of the singular values of
/// the affine map taking each triangle of `original` to the same triangle of `deformed`. 1 is ideal; a face
/// that collapses gets +infinity.
Eigen::VectorXd quasiConformalError(const Eigen::MatrixX3d& original, const Eigen::MatrixX3d& deformed,
                                    const Eigen::MatrixX3i& F);

struct QuasiConformalStats {
  double mean = 1.0; // area-weighted (areas of the original)
  double max = 1.0;
};
QuasiConformalStats quasiConformalStats(const Eigen::VectorXd& qPerFace, const Eigen::VectorXd& originalAreas);

/// x -> scale * R * x + t.
struct Similarity {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::MatrixX3d apply(const Eigen::MatrixX3d& X) const;
};

/// The similarity that best places `moving` onto `target` (same vertex count): weighted centroids matched,
/// the rotation of the weighted Kabsch problem (no reflection), and the scale either from the least-squares
/// fit (matchArea = false) or the ratio sqrt(areaTarget / areaMoving) (matchArea = true).
Similarity bestSimilarity(const Eigen::MatrixX3d& moving, const Eigen::MatrixX3d& target,
                          const Eigen::VectorXd& weights, bool matchArea, double areaMoving = 1.0,
                          double areaTarget = 1.0);

/// max_i |S(a_i) - b_i| / radius(b) after the least-squares best similarity S of a onto b: 0 when a is a
/// similar copy of b. For tests and `stats`.
double similarityAlignedError(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b);

} // namespace spin
