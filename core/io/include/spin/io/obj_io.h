#pragma once
// Wavefront OBJ reading and writing (tinyobjloader does the parsing), into and from the model of obj_model.h,
// which keeps the file's own structure (polygons, per-corner texture coordinates, materials) so that a deformed
// mesh can be written back with the same vertex order, UVs, face indices and materials.

#include "spin/base/status.h"
#include "spin/mesh/obj_model.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

namespace spin {

/// The largest coordinate (v, vt) an OBJ may have: squares of lengths stay finite in double precision and
/// positions fit a float for drawing. Beyond it the file is refused at load with the line (the pre-scan checks);
/// the Python module holds its arrays to it too.
constexpr double kMaxObjCoordinate = 1e30;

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

/// The file a material library names (a texture's `map_Kd`, an `mtllib`), as the reader finds it: relative to
/// `folder` unless absolute; written with `\` separators (and a leading `.\`) as Windows tools write them; and,
/// on a case-sensitive disk, a file whose name differs only in case when the exact one is not there. "" when
/// there is no such regular file. Drawing and export both go through this.
std::string resolveMaterialFile(const std::filesystem::path& folder, const std::string& name);

/// Makes an export self-contained, in the folder of `objPath` and nowhere else: writes the export's own material
/// library STEM.mtl (every material's Kd, and its map_Kd where the model draws one) and copies each drawn texture
/// that decodes as an image beside it, under a name made from the export's stem and the image's own name
/// (STEM_NAME.ext: letters, digits, '.', '-' and '_' only, so it cannot be one of the export's own files and the
/// reader reads it back); a file already there with that name and other contents is never replaced (the next
/// free name STEM_NAME-2.ext is taken). A texture that was not found, does not decode as an image (a material
/// library naming /etc/passwd) or cannot be read is left out with a warning naming the material and the file.
/// No material library of the model is ever copied. Gives back the model with `mtllib` and sourcePath set so
/// writeObj refers to STEM.mtl. A generated model (no source file) is given back as it is. Files are written
/// atomically. @return IoError naming the file when a copy or the library cannot be written.
Status copyMaterials(const ObjModel& model, const std::string& objPath, ObjModel& out,
                     std::vector<std::string>& warnings);

/// Convenience: readObj + buildTriMesh.
Status loadMesh(const std::string& path, ObjModel& model, TriMesh& mesh);

} // namespace spin
