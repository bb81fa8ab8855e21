#pragma once
// The triangle mesh the numerics work on: validated, compact (unused OBJ vertices dropped), immutable once
// built. Polygons of the file are split into triangles (PolygonTriangulator); the maps back to the file are kept.

#include "spin/base/status.h"
#include "spin/mesh/mesh_problems.h"
#include "spin/mesh/obj_model.h"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace spin {

struct TriMesh {
  // === Geometry and connectivity
  Eigen::MatrixX3d V; // #V by 3 positions of the used vertices
  Eigen::MatrixX3i F; // #F by 3 triangles, counter-clockwise seen from outside (indices into V)

  // === Maps to the file
  std::vector<int> vertexToObj;   // #V: index into ObjModel::positions
  std::vector<int> objToVertex;   // #positions: index into V, -1 for an unused `v`
  std::vector<int> faceToPolygon; // #F: polygon of ObjModel the triangle came from
  bool hasUV = false;             // every corner has a texture coordinate
  Eigen::MatrixXd cornerUV;       // #F by 6 (u0 v0 u1 v1 u2 v2) when hasUV, else empty

  // === Topology (filled by build)
  Eigen::MatrixX2i edges;                      // #E by 2 undirected edges, edges(e,0) < edges(e,1)
  std::vector<std::vector<int>> boundaryLoops; // each loop's vertices in order (surface on the left, see .cpp)
  std::vector<char> isBoundaryVertex;          // #V
  int nComponents = 0;
  std::vector<int> faceComponent; // #F: the connected part (through edges) of each face, numbered from 0
  int eulerCharacteristic = 0;    // V - E + F
  int genus = 0;                  // the sum of partGenus (0 when it is not defined)
  /// Each part's genus (2 - b - chi) / 2 from its own Euler characteristic chi and b boundary loops; empty when
  /// it is not defined: while there are problems (boundary loops need a manifold, consistently oriented surface).
  std::vector<int> partGenus;
  bool genusDefined() const { return !partGenus.empty(); }

  // === What blocks the solve (only from buildTriMeshReporting; empty otherwise). Boundary loops are left
  // empty while there are problems (they need a manifold, consistently oriented surface).
  MeshReport problems;

  int nVertices() const { return static_cast<int>(V.rows()); }
  int nFaces() const { return static_cast<int>(F.rows()); }
  int nEdges() const { return static_cast<int>(edges.rows()); }
  int nBoundaryLoops() const { return static_cast<int>(boundaryLoops.size()); }
  bool closed() const { return boundaryLoops.empty(); }
  /// Nothing stops a solve (several parts are solved part by part).
  bool solvable() const { return problems.empty(); }
};

/// "genus 1"; for several parts their genera counted ("genus 0 in all 275 parts", "genus: 274 parts of genus 0,
/// 1 of genus 1"); "genus not defined until the problems are repaired" where it is not defined.
std::string genusText(const TriMesh& mesh);

/// Builds and validates the mesh of an OBJ model. Checks, each with a message naming the file, line and
/// element: no faces; NaN/Inf coordinates; a face that repeats a vertex or has zero area; an edge shared by
/// more than two faces; a vertex whose faces form several fans (non-manifold vertex); two faces that
/// traverse an edge in the same direction (inconsistent orientation); several connected components
/// (refused: SpinPaint solves one connected surface). Unused `v` are ignored (their index is kept in the maps).
Status buildTriMesh(const ObjModel& model, TriMesh& out);

/// The same, for drawing what can be drawn: the problems that block the solve (degenerate faces, non-manifold
/// edges and vertices, inconsistent orientation) are collected in out.problems, every one with its count and
/// first places, and several parts are allowed (out.nComponents, out.faceComponent). Fails only for what
/// stops drawing: no faces, indices out of range, non-finite coordinates.
Status buildTriMeshReporting(const ObjModel& model, TriMesh& out);

/// Builds a mesh straight from arrays (generated meshes, tests): same checks as buildTriMesh.
Status buildTriMesh(const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F, TriMesh& out);

} // namespace spin
