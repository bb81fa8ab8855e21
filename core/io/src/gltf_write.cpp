// glTF binary (.glb) writing through tinygltf: one mesh, one primitive per material (polygons triangulated as the
// triangle mesh cuts them), positions as float (glTF has no double positions), TEXCOORD_0 with v flipped (glTF's
// origin is the top left), baseColorFactor from Kd and each material's texture embedded in the binary chunk.
// A vertex is split where its corners' UVs differ (glTF has one UV per vertex); the reader welds it again.

#include "gltf_common.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"
#include "spin/io/mesh_io.h"
#include "spin/mesh/polygon_triangulation.h"

#include "mesh_write_util.h"

#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>

namespace spin {

namespace fs = std::filesystem;

namespace {

std::size_t append(std::vector<unsigned char>& buf, const void* data, std::size_t n) {
  while (buf.size() % 4) buf.push_back(0);
  const std::size_t at = buf.size();
  const auto* p = static_cast<const unsigned char*>(data);
  buf.insert(buf.end(), p, p + n);
  return at;
}

int addView(tinygltf::Model& g, std::size_t offset, std::size_t length, int target) {
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = offset;
  v.byteLength = length;
  v.target = target;
  g.bufferViews.push_back(v);
  return static_cast<int>(g.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& g, int view, int componentType, int type, std::size_t count) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.componentType = componentType;
  a.type = type;
  a.count = count;
  g.accessors.push_back(a);
  return static_cast<int>(g.accessors.size()) - 1;
}

} // namespace

Status writeGlb(const std::string& path, const ObjModel& model, const std::vector<Eigen::Vector3d>& positions) {
  if (Status s = meshwrite::checkModel(path, model, positions); !s.ok()) return s;
  const bool uv = model.hasTexcoords();
  const int nP = model.nPolygons();
  // glTF vertices: one per (position, UV) pair, in the order of the positions (so the reader's weld gives the
  // model's order back, unused positions left out).
  std::vector<std::vector<std::pair<int, int>>> split(positions.size()); // per position: (texcoord, glTF vertex)
  std::vector<int> cornerVertex(model.cornerV.size());
  {
    std::vector<std::vector<int>> seen(positions.size());
    for (std::size_t c = 0; c < model.cornerV.size(); ++c) {
      std::vector<int>& s = seen[static_cast<std::size_t>(model.cornerV[c])];
      const int t = uv ? model.cornerVT[c] : -1;
      bool found = false;
      for (int x : s) // UVs equal in value are one vertex
        found = found || x == t ||
                (t >= 0 && x >= 0 &&
                 model.texcoords[static_cast<std::size_t>(x)] == model.texcoords[static_cast<std::size_t>(t)]);
      if (!found) s.push_back(t);
    }
    int next = 0;
    for (std::size_t v = 0; v < positions.size(); ++v)
      for (int t : seen[v]) split[v].emplace_back(t, next++);
    for (std::size_t c = 0; c < model.cornerV.size(); ++c) {
      const int t = uv ? model.cornerVT[c] : -1;
      for (const auto& [x, g] : split[static_cast<std::size_t>(model.cornerV[c])])
        if (x == t || (t >= 0 && x >= 0 &&
                       model.texcoords[static_cast<std::size_t>(x)] == model.texcoords[static_cast<std::size_t>(t)])) {
          cornerVertex[c] = g;
          break;
        }
    }
  }
  std::vector<float> P, T;
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
  for (std::size_t v = 0; v < positions.size(); ++v)
    for (const auto& [t, g] : split[v]) {
      (void)g;
      const Eigen::Vector3f p = positions[v].cast<float>();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
      P.insert(P.end(), {p.x(), p.y(), p.z()});
      if (uv) {
        const Eigen::Vector2d& st = model.texcoords[static_cast<std::size_t>(t)];
        T.insert(T.end(), {static_cast<float>(st.x()), static_cast<float>(1.0 - st.y())});
      }
    }
  if (P.empty()) return Status::invalid(path + ": the model has no faces to write");
  // Triangles per material (-1: none).
  std::map<int, std::vector<std::uint32_t>> byMaterial;
  PolygonTriangulator triangulator;
  for (int p = 0; p < nP; ++p) {
    const int s = model.polyStart[p], n = model.polyStart[p + 1] - s;
    const int mat = model.polyMaterial.empty() ? -1 : model.polyMaterial[static_cast<std::size_t>(p)];
    std::vector<std::uint32_t>& idx = byMaterial[mat];
    for (const auto& t : triangulator.triangulate(positions, model.cornerV.data() + s, n))
      for (int k = 0; k < 3; ++k)
        idx.push_back(static_cast<std::uint32_t>(cornerVertex[static_cast<std::size_t>(s + t[k])]));
  }

  tinygltf::Model g;
  g.asset.version = "2.0";
  g.asset.generator = "SpinPaint";
  g.buffers.emplace_back();
  std::vector<unsigned char>& buf = g.buffers[0].data;
  const int pv = addView(g, append(buf, P.data(), P.size() * 4), P.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
  const int pa = addAccessor(g, pv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, P.size() / 3);
  g.accessors[static_cast<std::size_t>(pa)].minValues = {lo.x(), lo.y(), lo.z()};
  g.accessors[static_cast<std::size_t>(pa)].maxValues = {hi.x(), hi.y(), hi.z()};
  int ta = -1;
  if (uv) {
    const int tv = addView(g, append(buf, T.data(), T.size() * 4), T.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER);
    ta = addAccessor(g, tv, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, T.size() / 2);
  }
  tinygltf::Mesh mesh;
  std::map<std::string, int> imageOf; // texture file -> glTF texture
  for (const auto& [mat, idx] : byMaterial) {
    if (idx.empty()) continue;
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] = pa;
    if (ta >= 0) prim.attributes["TEXCOORD_0"] = ta;
    const int iv =
        addView(g, append(buf, idx.data(), idx.size() * 4), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    prim.indices = addAccessor(g, iv, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, TINYGLTF_TYPE_SCALAR, idx.size());
    if (mat >= 0) {
      tinygltf::Material m;
      m.name = model.materialNames[static_cast<std::size_t>(mat)];
      m.doubleSided = false;
      if (static_cast<std::size_t>(mat) < model.diffuseColors.size()) {
        const Eigen::Vector3d& kd = model.diffuseColors[static_cast<std::size_t>(mat)];
        if (kd != Eigen::Vector3d::Zero()) m.pbrMetallicRoughness.baseColorFactor = {kd.x(), kd.y(), kd.z(), 1.0};
      }
      m.pbrMetallicRoughness.metallicFactor = 0.0;
      const std::string file = meshwrite::textureOf(model, mat);
      if (!file.empty() && uv) {
        auto it = imageOf.find(file);
        if (it == imageOf.end()) {
          std::string bytes;
          const Status s = readFileBounded(file, std::uint64_t(1) << 30, bytes, "texture");
          const bool png = bytes.rfind("\x89PNG", 0) == 0, jpg = bytes.rfind("\xff\xd8", 0) == 0;
          if (s.ok() && (png || jpg)) {
            tinygltf::Image img;
            img.name = fs::path(file).filename().string();
            img.mimeType = png ? "image/png" : "image/jpeg";
            img.bufferView = addView(g, append(buf, bytes.data(), bytes.size()), bytes.size(), 0);
            g.images.push_back(img);
            tinygltf::Texture tex;
            tex.source = static_cast<int>(g.images.size()) - 1;
            g.textures.push_back(tex);
            it = imageOf.emplace(file, static_cast<int>(g.textures.size()) - 1).first;
          } else {
            it = imageOf.emplace(file, -1).first; // not a PNG or JPEG: glTF embeds no other kind
          }
        }
        m.pbrMetallicRoughness.baseColorTexture.index = it->second;
      }
      g.materials.push_back(m);
      prim.material = static_cast<int>(g.materials.size()) - 1;
    }
    mesh.primitives.push_back(prim);
  }
  while (buf.size() % 4) buf.push_back(0);
  g.buffers[0].uri.clear();
  g.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  g.nodes.push_back(node);
  tinygltf::Scene scene;
  scene.nodes.push_back(0);
  g.scenes.push_back(scene);
  g.defaultScene = 0;

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  bool ok = false;
  try {
    ok = writer.WriteGltfSceneToStream(&g, out, false, true);
  } catch (const std::exception& e) {
    return Status::fail(StatusCode::IoError, path + ": cannot write glTF: " + e.what());
  }
  if (!ok) return Status::fail(StatusCode::IoError, path + ": cannot write glTF");
  return writeBytesAtomically(path, out.str());
}

} // namespace spin
