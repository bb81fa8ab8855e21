#pragma once
// Mesh files of every format SpinPaint reads (OBJ, PLY, STL, OFF, glTF 2.0) into the one model of obj_model.h,
// so the problem report, the repair and the per-part solve apply to each alike, and the formats it writes (OBJ,
// PLY, glTF binary). docs/formats.md lists what each keeps and its limits.

#include "spin/base/status.h"
#include "spin/mesh/obj_model.h"
#include "spin/mesh/tri_mesh.h"

#include <Eigen/Core>
#include <string>
#include <vector>

namespace spin {

enum class MeshFormat { Unknown, Obj, Ply, Stl, Off, Gltf, Glb };

/// "OBJ", "PLY", ...; "unknown" for Unknown.
const char* meshFormatName(MeshFormat format);

/// What the reader says of a file it does not read.
constexpr const char* kReadFormats = "OBJ, PLY, STL, OFF, glTF 2.0 (.gltf, .glb)";
constexpr const char* kWriteFormats = ".obj, .ply, .glb";

/// The format of a file from its first bytes (`head`, the start of the file; `size`, its length): "ply\n" (or
/// "ply\r\n"), "OFF" (also COFF, NOFF, STOFF...), glb's "glTF" magic, a JSON object with "asset" (glTF), binary
/// STL (84 + 50 n bytes with n the count at byte 80) or "solid ... facet"; the extension of `path` decides only
/// between OBJ and unknown for text that is none of these.
MeshFormat detectMeshFormat(const std::string& head, std::uint64_t size, const std::string& path);

/// Reads any supported mesh file into `out`, the format decided from the content (detectMeshFormat).
/// @return InvalidInput naming the file (and its line or element) when it is malformed, or naming the formats
///         read when it is none of them.
Status readMesh(const std::string& path, ObjModel& out);

/// The readers one by one (readMesh calls them; `text` is the whole file). Each checks every count against the
/// file's size before allocating and every index against its range.
Status readPly(const std::string& path, const std::string& text, ObjModel& out);
Status readStl(const std::string& path, const std::string& text, ObjModel& out);
Status readOff(const std::string& path, const std::string& text, ObjModel& out);
Status readGltf(const std::string& path, const std::string& text, ObjModel& out);

/// Per-face data a writer may add: values per polygon of the model (empty: none). The PLY writer writes them as
/// face properties `rho` and `Q`; with `colorBy` set, also as vertex colours (the mean over the faces around a
/// vertex, drawn through a blue-white-red map over the values' range) so viewers that colour by vertex show them.
struct MeshWriteExtras {
  std::vector<double> rho, qc;
  enum class ColorBy { None, Rho, Q } colorBy = ColorBy::None;
};

/// Writes `model` with `positions` (one per model position) in the format of the path's extension: .obj
/// (writeObj), .ply (binary little endian: positions as double, UVs per vertex `s t` when every vertex has one,
/// else per face `texcoord`), .glb (glTF binary with the textures embedded; vertices are split where a corner's
/// UV differs), any other name as OBJ. Atomic (temporary file, then renamed). @return InvalidInput for .stl,
/// .off and .gltf (read, not written).
/// Whether writeMesh writes a file named `path`: false for the extensions of formats only read (.stl, .off,
/// .gltf, in any case).
bool isWrittenMeshPath(const std::string& path);

Status writeMesh(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions,
                 const MeshWriteExtras& extras = {});
Status writePly(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions,
                const MeshWriteExtras& extras = {});
Status writeGlb(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions);

/// Per-triangle values of `mesh` (one per face, e.g. rho or the solve's qcPerFace) as per-polygon values of the
/// model it was built from: the area-weighted mean over each polygon's triangles (0 for a polygon with none).
std::vector<double> perPolygon(const ObjModel& model, const TriMesh& mesh, const Eigen::VectorXd& perTriangle);

/// readMesh + buildTriMesh.
Status loadAnyMesh(const std::string& path, ObjModel& model, TriMesh& mesh);

} // namespace spin
