#pragma once
// Decimation by half-edge collapses that keep the surface a manifold of the same topology (the proxy of
// proxy_preview.h). Not meshoptimizer's simplifier: its output can have edges shared by four faces, which no
// solve accepts (docs/decisions.md, "The proxy's decimation").
//
// Shortest edge first: an interior vertex u is merged into its neighbour v (u's faces are rewired to v; v does
// not move, so the result's vertices are a subset of the input's and edge lengths stay exact) when
// - the link condition holds: u and v have no common neighbour but the tips of the edge's two faces (the
//   collapse then keeps the surface a manifold of the same genus),
// - no rewired face turns over (its normal stays within about 72 degrees of the old one) or becomes a sliver
//   (4 sqrt(3) area / sum of squared edges at least 0.3); of the two directions, the one whose worst face is
//   the better.
// Boundary vertices stay (the boundary keeps its shape); the result has at least targetFaces faces where
// collapses can get there, more where none is allowed any longer.

#include "spin/base/cancel.h"
#include "spin/base/status.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <vector>

namespace spin {

struct Decimation {
  Eigen::MatrixX3i F; // the kept triangles, in the input's vertex numbers, counter-clockwise as before
};

/// Collapses edges of `mesh` (one solvable surface) until about targetFaces triangles are left. `pinned` (one
/// entry per vertex, optional) marks vertices that stay as the boundary's do (a stand-in's UV seams).
Status decimate(const TriMesh& mesh, int targetFaces, Decimation& out, const CancelToken& cancel = CancelToken(),
                const std::vector<char>* pinned = nullptr);

} // namespace spin
