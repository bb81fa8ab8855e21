#pragma once
// Repair of an OBJ model so that it can be solved, explicitly and reproducibly: the same options on the same
// file give the same model. Works on the file's own structure (polygons, per-corner texture coordinates and
// normals, materials, lines), so these survive; the original `v` are kept in their order (vertices split off a
// non-manifold vertex are appended). The steps, in order:
//   1. weld (optional): vertices closer than weldTolerance x the bounding box's diagonal become one (the first);
//   2. faces that repeat a vertex: consecutive repeats are removed first (a b b c is the triangle a b c); a
//      face that touches itself at a vertex is split into its loops (a b X c d X e: X c d and a b X e), and one
//      with no loop of three corners left is dropped. Then zero-area triangles of the faces' triangulations
//      (PolygonTriangulator, as buildTriMesh cuts them): area <= 1e-12 x the longest edge squared (what
//      buildTriMesh refuses) or below areaThreshold x the mean triangle area; a polygon keeps its other triangles;
//   3. edges shared by more than two faces: the faces after the first two are dropped;
//   4. orientation: each part's faces are flipped by a traversal to agree with its first face's neighbours;
//      the part then keeps the orientation most of its faces had (closed parts: the one with positive volume);
//      a part that cannot be oriented (a Möbius strip) is reported and left out;
//   5. non-manifold vertices: every fan of faces around a vertex but the first gets its own copy of the vertex;
//   6. parts (optional): only the largest, or none below minPartFaces triangles.
// A polygon is written with the triangles the steps checked: one that ear clipping would cut otherwise once its
// corners are reversed (a flipped concave or folded polygon) is written as those triangles.

#include "spin/base/status.h"
#include "spin/mesh/obj_model.h"

#include <string>
#include <vector>

namespace spin {

struct RepairOptions {
  bool dropDegenerate = true;
  double areaThreshold = 1e-8; // relative to the mean triangle area
  bool fixNonManifoldEdges = true;
  bool orient = true;
  bool splitNonManifoldVertices = true;
  bool weld = false;
  double weldTolerance = 1e-6; // relative to the bounding box's diagonal
  bool keepLargestPart = false;
  int minPartFaces = 0; // parts with fewer triangles are dropped (0: none)

  bool operator==(const RepairOptions& o) const;
  bool operator!=(const RepairOptions& o) const { return !(*this == o); }
};

struct RepairReport {
  int weldedVertices = 0;           // vertices merged into another
  int droppedRepeatedFaces = 0;     // polygons that repeat a vertex with no loop of three corners left
  int splitRepeatedFaces = 0;       // polygons that touch themselves at a vertex, split into their loops
  int droppedZeroAreaTriangles = 0; // triangles (of the polygons' triangulations) with no area
  int droppedNonManifoldFaces = 0;  // faces beyond the first two on an edge
  int flippedFaces = 0;
  int nonOrientableParts = 0, droppedNonOrientableFaces = 0;
  int splitVertices = 0; // copies added for the extra fans of non-manifold vertices
  int droppedParts = 0, droppedPartFaces = 0;
  int partsBefore = 0, partsAfter = 0;
  int facesBefore = 0, facesAfter = 0; // polygons

  bool changedAnything() const;
  /// One line per step that did something ("dropped 56 zero-area triangles"), for the OBJ header and the UI.
  std::vector<std::string> lines() const;
};

/// Repairs `in` into `out` (which may not be `in`). @return a failure only when nothing is left.
Status repairModel(const ObjModel& in, const RepairOptions& options, ObjModel& out, RepairReport& report);

} // namespace spin
