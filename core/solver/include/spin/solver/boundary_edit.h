#pragma once
// Editing boundary tangents (paper Sec. 5.7, 7.4): handles on the boundary loops that turn the target tangent T~
// in the surface's frame at their vertex — a twist about the normal N (the boundary bends within the surface)
// and a tilt about B = N x T (the boundary leaves the surface, the paper's saddle) — interpolated between the
// handles along each loop by arc length, so one handle turns a whole stretch smoothly.

#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace spin {

struct BoundaryHandle {
  int vertex = -1;         // a boundary vertex (TriMesh numbering)
  double twistDegrees = 0; // about the normal N
  double tiltDegrees = 0;  // about B = N x T
};

/// Twist and tilt (degrees) at every vertex (#V; 0 off the boundary): on each loop, between consecutive handles
/// (in loop order, periodic) the angles blend by arc length with a cosine ease, so they are exact at the handles,
/// continuous with a continuous slope along the loop, and constant with one handle; a loop without handles gets
/// 0 (its tangents are kept). Handles on other vertices are ignored.
void interpolateHandles(const TriMesh& mesh, const std::vector<BoundaryHandle>& handles, Eigen::VectorXd& twist,
                        Eigen::VectorXd& tilt);

/// The target tangents (#V, zero off the boundary): T turned by `twist` about N, then by `tilt`
/// about N x T, at every boundary vertex. T and N are #V by 3 unit fields (tangents, vertex normals).
std::vector<Eigen::Vector3d> turnedTangents(const TriMesh& mesh, const Eigen::MatrixX3d& T, const Eigen::MatrixX3d& N,
                                            const Eigen::VectorXd& twist, const Eigen::VectorXd& tilt);

/// The tangents of a loop projected onto its best-fit (least-squares) plane, normalised: the targets that flatten
/// the boundary (Figure 17). Only the loops' vertices are set; the rest are zero.
std::vector<Eigen::Vector3d> flattenedTangents(const TriMesh& mesh, const Eigen::MatrixX3d& T);

/// The tangents of a second immersion of the same mesh (its boundary vertices in the same loops): the target of a
/// boundary from another shape (Sec. 7.4's recipe for Figures 7 and 15), defined as `kind` defines T.
std::vector<Eigen::Vector3d> tangentsOf(const TriMesh& mesh, const Eigen::MatrixX3d& positions, bool central);

/// A boundary condition as the editor builds it: a base target per boundary vertex (the tangents T themselves,
/// or tangents flattened, taken from another mesh or read from a file), turned by the handles' interpolated
/// angles plus a twist and a tilt of every loop alike.
struct BoundarySpec {
  bool active = false; // false: the natural (free) boundary, the rest is kept for when it is turned on again
  std::shared_ptr<const std::vector<Eigen::Vector3d>> base; // #V base targets; null: T (kept tangents)
  std::string baseSource;                                   // what base came from ("flatten", a path), "" for T
  std::vector<BoundaryHandle> handles;
  double twistAll = 0, tiltAll = 0; // degrees, added to the handles' angles on every loop
  /// Whether it prescribes T~ = T (active, no base, no turn).
  bool keepsTangents() const;
  bool operator==(const BoundarySpec& o) const;
  bool operator!=(const BoundarySpec& o) const { return !(*this == o); }
};

/// The target tangents of a spec (#V, zero inside): at every boundary vertex the base target (T without a base)
/// turned by twist about N and tilt about N x base, the angles being the handles' interpolation plus the
/// whole-loop offsets. T and N are #V by 3 (SpinSolver::boundaryTangents(), vertexNormals()).
std::vector<Eigen::Vector3d> boundaryTargets(const TriMesh& mesh, const BoundarySpec& spec, const Eigen::MatrixX3d& T,
                                             const Eigen::MatrixX3d& N);

/// The nearest boundary vertex to a point (-1 without a boundary).
int nearestBoundaryVertex(const TriMesh& mesh, const Eigen::Vector3d& point);

} // namespace spin
