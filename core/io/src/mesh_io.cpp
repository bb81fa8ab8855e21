// Which reader or writer a mesh file goes to: the format from the content (the extension can lie), the writer
// from the output's extension.

#include "spin/io/mesh_io.h"

#include "obj_io_files.h"
#include "spin/io/obj_io.h"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace spin {

const char* meshFormatName(MeshFormat format) {
  switch (format) {
  case MeshFormat::Obj:
    return "OBJ";
  case MeshFormat::Ply:
    return "PLY";
  case MeshFormat::Stl:
    return "STL";
  case MeshFormat::Off:
    return "OFF";
  case MeshFormat::Gltf:
    return "glTF";
  case MeshFormat::Glb:
    return "glTF binary";
  case MeshFormat::Unknown:
    break;
  }
  return "unknown";
}

namespace {

std::string lowerExtension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

bool isSpace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

} // namespace

MeshFormat detectMeshFormat(const std::string& head, std::uint64_t size, const std::string& path) {
  if (head.rfind("ply\n", 0) == 0 || head.rfind("ply\r\n", 0) == 0) return MeshFormat::Ply;
  if (head.rfind("glTF", 0) == 0) return MeshFormat::Glb;
  if (size >= 84 && head.size() >= 84) {
    std::uint32_t n = static_cast<unsigned char>(head[80]) | static_cast<unsigned char>(head[81]) << 8 |
                      static_cast<unsigned char>(head[82]) << 16 |
                      static_cast<std::uint32_t>(static_cast<unsigned char>(head[83])) << 24;
    if (84 + 50 * static_cast<std::uint64_t>(n) == size) return MeshFormat::Stl;
  }
  std::size_t i = 0;
  while (i < head.size() && isSpace(head[i])) ++i;
  const std::string rest = head.substr(i);
  if (rest.rfind("solid", 0) == 0 && (rest.size() == 5 || isSpace(rest[5]))) return MeshFormat::Stl;
  // OFF: the first word ends in OFF (OFF, COFF, NOFF, STOFF, ...), after comment lines.
  {
    std::size_t p = 0;
    while (p < head.size()) {
      while (p < head.size() && isSpace(head[p])) ++p;
      if (p < head.size() && head[p] == '#') {
        p = head.find('\n', p);
        if (p == std::string::npos) break;
        continue;
      }
      std::size_t e = p;
      while (e < head.size() && !isSpace(head[e]) && head[e] != '#') ++e;
      const std::string word = head.substr(p, e - p);
      if (word.size() >= 3 && word.size() <= 8 && word.compare(word.size() - 3, 3, "OFF") == 0) return MeshFormat::Off;
      break;
    }
  }
  if (rest.rfind("{", 0) == 0 && head.find("\"asset\"") != std::string::npos) return MeshFormat::Gltf;
  const std::string ext = lowerExtension(path);
  if (ext == ".gltf" && rest.rfind("{", 0) == 0) return MeshFormat::Gltf;
  if (ext == ".stl") return MeshFormat::Stl; // STL has no magic: its reader says what is wrong with the size
  if (ext == ".ply" || ext == ".off" || ext == ".glb" || ext == ".gltf") return MeshFormat::Unknown;
  // Anything else of text is read as OBJ when it is named so (or not named at all as a mesh of another kind).
  if (ext == ".obj" || head.find('\0') == std::string::npos) return MeshFormat::Obj;
  return MeshFormat::Unknown;
}

Status readMesh(const std::string& path, ObjModel& out) {
  // The format from the first 4 kB (an OBJ is then read by readObj alone: one copy of a large file at a time).
  std::FILE* file = nullptr;
  std::uint64_t size = 0;
  if (Status s = openFileBounded(path, objfiles::kMaxTextFileBytes, file, &size); !s.ok()) return s;
  std::string head(4096, '\0');
  head.resize(std::fread(head.data(), 1, head.size(), file));
  std::fclose(file);
  const MeshFormat f = detectMeshFormat(head, size, path);
  std::string text, reason;
  if (f != MeshFormat::Obj && f != MeshFormat::Unknown && !objfiles::readWholeFile(path, text, reason))
    return Status::invalid(reason);
  switch (f) {
  case MeshFormat::Obj:
    return readObj(path, out);
  case MeshFormat::Ply:
    return readPly(path, text, out);
  case MeshFormat::Stl:
    return readStl(path, text, out);
  case MeshFormat::Off:
    return readOff(path, text, out);
  case MeshFormat::Gltf:
  case MeshFormat::Glb:
    return readGltf(path, text, out);
  case MeshFormat::Unknown:
    break;
  }
  return Status::invalid(path + ": not a mesh file SpinPaint reads (it reads " + std::string(kReadFormats) +
                         "; the format is told from the content, not the name)");
}

bool isWrittenMeshPath(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext != ".stl" && ext != ".off" && ext != ".gltf";
}

Status writeMesh(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions,
                 const MeshWriteExtras& extras) {
  const std::string ext = lowerExtension(path);
  if (ext == ".ply") return writePly(path, model, positions, extras);
  if (ext == ".glb") return writeGlb(path, model, positions);
  if (!isWrittenMeshPath(path))
    return Status::invalid(path + ": " + ext.substr(1) +
                           " is read, not written: the output's extension says the format, one of " +
                           std::string(kWriteFormats));
  return writeObj(path, model, positions); // .obj, and any other name, as before there were other formats
}

std::vector<double> perPolygon(const ObjModel& model, const TriMesh& mesh, const Eigen::VectorXd& perTriangle) {
  std::vector<double> sum(static_cast<std::size_t>(model.nPolygons()), 0.0), area(sum.size(), 0.0);
  for (int f = 0; f < mesh.nFaces() && f < static_cast<int>(perTriangle.size()); ++f) {
    const int p =
        f < static_cast<int>(mesh.faceToPolygon.size()) ? mesh.faceToPolygon[static_cast<std::size_t>(f)] : -1;
    if (p < 0 || p >= model.nPolygons()) continue;
    const Eigen::Vector3d a = mesh.V.row(mesh.F(f, 0)), b = mesh.V.row(mesh.F(f, 1)), c = mesh.V.row(mesh.F(f, 2));
    const double w = std::max(0.5 * (b - a).cross(c - a).norm(), 1e-300);
    sum[static_cast<std::size_t>(p)] += w * perTriangle[f];
    area[static_cast<std::size_t>(p)] += w;
  }
  for (std::size_t p = 0; p < sum.size(); ++p) sum[p] = area[p] > 0 ? sum[p] / area[p] : 0.0;
  return sum;
}

Status loadAnyMesh(const std::string& path, ObjModel& model, TriMesh& mesh) {
  Status s = readMesh(path, model);
  if (s.ok()) s = buildTriMesh(model, mesh);
  return s;
}

} // namespace spin
