#pragma once
// Wavefront OBJ reading and writing (tinyobjloader does the parsing). The model keeps the file's own
// structure (polygons, per-corner texture coordinates, materials) so that a deformed mesh can be written
// back with the same vertex order, UVs, face indices and materials.

#include "spin/status.h"

#include <Eigen/Core>
#include <Eigen/Geometry> // cross products in the users of this header
#include <string>
#include <vector>

namespace spin {

/// The largest coordinate (v, vt) an OBJ may have: squares of lengths stay finite in double precision and
/// positions fit a float for drawing. Beyond it the file is refused at load with the line.
constexpr double kMaxObjCoordinate = 1e30;

/// Everything SpinPaint keeps of an OBJ file. Indices are 0-based; -1 means "absent".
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

  std::vector<std::string> mtllibs;           // `mtllib` names as written in the file (relative to its folder)
  std::vector<std::string> materialNames;     // as used by `usemtl`
  std::vector<std::string> diffuseTextures;   // per material: `map_Kd` resolved to a path, "" when none
  std::vector<Eigen::Vector3d> diffuseColors; // per material: `Kd` (zero when the material sets none)
  std::vector<std::string> warnings;          // things worth telling the user that did not stop the load
  std::vector<std::string> headerComments;    // lines writeObj puts in its comment header (what a repair did)

  int nPolygons() const { return static_cast<int>(polyStart.size()) - 1; }
  bool hasTexcoords() const; // true when every corner of every polygon has a `vt`
};

/// Reads an OBJ file. `v`, `vt`, `vn` and `f` in every index form (v, v/vt, v//vn, v/vt/vn) and negative
/// (relative) indices; polygons are kept as polygons; `mtllib`/`usemtl` are kept and the .mtl is parsed for
/// `map_Kd`. A missing .mtl or texture is a warning, not an error.
/// @return InvalidInput with "path:line: what" for an unreadable file, a malformed statement, or a face index
///         out of range. Geometry checks (degenerate, non-manifold, ...) are TriMesh's job.
Status readObj(const std::string& path, ObjModel& out);

/// Writes `model` with its positions replaced by `positions` (one per `v`, in the model's order). Texture
/// coordinates and face indices are the model's own; vertex normals are recomputed (area-weighted) and written
/// one per `v`; faces are written `v/vt/vn` (or `v//vn` without UVs). `mtllib` is rewritten relative to the
/// output's folder so the materials and their textures still resolve. The file is written to a temporary file
/// in the same folder and renamed, so a failure never leaves a partial file.
Status writeObj(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions);

/// Makes an export self-contained: copies the model's material libraries into the folder of `objPath` (as
/// STEM.mtl, STEM-2.mtl, ...), with every map statement (map_Kd, map_Ks, bump, norm, ...) pointing at a copy of
/// its image beside them, and gives back the model with `mtllib` and sourcePath set so writeObj refers to those
/// copies. Nothing is copied when the export goes to the model's own folder, or for a generated model. A
/// library or image that is missing is left out with a warning in `warnings`. Files are written atomically.
/// @return IoError naming the file when a copy cannot be written.
Status copyMaterials(const ObjModel& model, const std::string& objPath, ObjModel& out,
                     std::vector<std::string>& warnings);

} // namespace spin
