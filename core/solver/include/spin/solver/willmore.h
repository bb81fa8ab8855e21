#pragma once
// Mean curvature and the conformal Willmore flow (paper Sec. 7.3, Figures 16 top and 17).
//
// H from the mean-curvature normal: H N = -(1/2) Delta f with the cotan Laplacian, per interior vertex
// H_i = (L f)_i . N_i / (2 M_i), positive on a sphere with outward normals; boundary vertices (where L f carries
// the boundary term) get 0. On a disk the flow d rho/dt = -grad W has the closed form rho(t) = -t H with H the
// initial mean curvature (per face: the mean of its interior corners), and rho = -H removes all mean curvature
// in one step (a minimal surface).

#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>

namespace spin {

/// #V signed mean curvature of positions X (0 at boundary vertices).
Eigen::VectorXd meanCurvature(const TriMesh& mesh, const Eigen::MatrixX3d& X);
/// #F: the mean of each face's interior corners' H (0 for a face with only boundary corners).
Eigen::VectorXd meanCurvaturePerFace(const TriMesh& mesh, const Eigen::MatrixX3d& X);
/// The Willmore energy W = sum over interior vertices of H_i^2 M_i (the integral of H^2).
double willmoreEnergy(const TriMesh& mesh, const Eigen::MatrixX3d& X);

} // namespace spin
