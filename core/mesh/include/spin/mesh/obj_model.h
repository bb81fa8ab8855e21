#pragma once
// Everything SpinPaint keeps of a Wavefront OBJ file (obj_io.h reads and writes it): the file's own structure
// (polygons, per-corner texture coordinates, materials), from which the triangle mesh is built (tri_mesh.h) and
// into which a deformed surface is written back with the same vertex order, UVs, face indices and materials.

#include <Eigen/Core>
#include <Eigen/Geometry> // cross products in the users of this header
#include <string>
#include <vector>

namespace spin {

/// Indices are 0-based; -1 means "absent".
struct ObjModel {
  std::string sourcePath; // the file it was read from; empty for generated models
  std::string originPath; // what writeObj's header names as the source when set (copyMaterials keeps the mesh's)

  std::vector<Eigen::Vector3d> positions; // every `v`, in file order (unused ones included)
  std::vector<Eigen::Vector2d> texcoords; // every `vt`
  std::vector<Eigen::Vector3d> normals;   // every `vn` (kept for reference; writing recomputes normals)
  std::vector<int> positionLine;          // 1-based line of each `v` (0 when generated)

  // Polygon p has corners polyStart[p] .. polyStart[p+1]-1 (polyStart has nPolygons()+1 entries).
  std::vector<int> polyStart{0};
  std::vector<int> cornerV, cornerVT, cornerVN; // per corner; cornerVT/VN are -1 where the file has none
  std::vector<int> polyMaterial;                // per polygon, index into materialNames, -1 for none
  std::vector<int> polyLine;                    // per polygon, 1-based line of its `f` (0 when generated)

  std::vector<std::string> mtllibs;             // `mtllib` names as written in the file (relative to its folder)
  std::vector<std::string> materialNames;       // as used by `usemtl`
  std::vector<std::string> diffuseTextures;     // per material: `map_Kd` resolved to a path, "" when none
  std::vector<std::string> diffuseTextureNames; // per material: `map_Kd` as written ("" when none), for messages
  std::vector<Eigen::Vector3d> diffuseColors;   // per material: `Kd` (zero when the material sets none)
  std::vector<std::string> warnings;            // things worth telling the user that did not stop the load
  std::vector<std::string> headerComments;      // lines writeObj puts in its comment header (what a repair did)

  int nPolygons() const { return static_cast<int>(polyStart.size()) - 1; }
  bool hasTexcoords() const; // true when every corner of every polygon has a `vt`
};

} // namespace spin
