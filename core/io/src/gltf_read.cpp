// glTF 2.0 reading (.gltf with its buffers, .glb) through tinygltf: the default scene's meshes with their node
// transforms, triangle primitives (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN; points and lines are left out with a
// warning), TEXCOORD_0, each glTF material a material with its baseColorFactor and baseColorTexture. glTF splits
// a vertex wherever an attribute differs (a UV seam), so positions are welded by exact value and the surface
// comes back connected. Every accessor is checked against its buffer view before it is read.

#define TINYGLTF_IMPLEMENTATION
#include "gltf_common.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"
#include "spin/io/mesh_io.h"

#include "mesh_read_util.h"

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <set>
#include <unistd.h>

namespace spin {

namespace fs = std::filesystem;
using namespace meshread;

namespace {

constexpr std::uint64_t kMaxBufferBytes = std::uint64_t(2) << 30;

bool fileExists(const std::string& p, void*) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}
std::string expand(const std::string& p, void*) {
  return p;
}
bool readWhole(std::vector<unsigned char>* out, std::string* err, const std::string& p, void*) {
  std::string bytes;
  const Status s = readFileBounded(p, kMaxBufferBytes, bytes, "glTF buffer");
  if (!s.ok()) {
    if (err) *err += s.message + "\n";
    return false;
  }
  out->assign(bytes.begin(), bytes.end());
  return true;
}
bool noWrite(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err += "writing is not allowed while reading\n";
  return false;
}
// Images are kept as their bytes (decoded later by the renderer's checked decoder). tinygltf 2.7 hands an image's
// buffer view over without checking that it lies in its buffer (fuzz_gltf found the overflow): the bytes are
// taken only when they lie in one of the model's buffers (`model`, the one being loaded).
bool keepImage(tinygltf::Image* image, const int index, std::string* err, std::string*, int, int,
               const unsigned char* bytes, int size, void* model) {
  const std::size_t n = static_cast<std::size_t>(std::max(size, 0));
  if (image->bufferView < 0) { // a data: URI, decoded by tinygltf into its own buffer
    image->image.assign(bytes, bytes + n);
    return true;
  }
  const auto at = reinterpret_cast<std::uintptr_t>(bytes);
  for (const tinygltf::Buffer& b : static_cast<const tinygltf::Model*>(model)->buffers) {
    const auto begin = reinterpret_cast<std::uintptr_t>(b.data.data());
    if (n > 0 && at >= begin && at - begin <= b.data.size() && n <= b.data.size() - (at - begin)) {
      image->image.assign(bytes, bytes + n);
      return true;
    }
  }
  if (n == 0) return true;
  if (err) *err += "image " + std::to_string(index) + ": its buffer view lies outside its buffer\n";
  return false;
}

// An embedded image written where the texture loader finds it: the temporary folder, named by its contents.
std::string storeEmbedded(const std::vector<unsigned char>& bytes, const std::string& mime) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  std::error_code ec;
  const fs::path dir = fs::temp_directory_path(ec) / ("spinpaint-gltf-textures-" + std::to_string(getuid()));
  fs::create_directories(dir, ec);
  char name[40];
  std::snprintf(name, sizeof name, "%016llx", static_cast<unsigned long long>(h));
  const fs::path file = dir / (std::string(name) + (mime == "image/jpeg" ? ".jpg" : ".png"));
  if (fs::is_regular_file(file, ec) && fs::file_size(file, ec) == bytes.size()) return file.string();
  if (!writeBytesAtomically(file.string(), std::string(bytes.begin(), bytes.end())).ok()) return "";
  return file.string();
}

struct View {
  const unsigned char* data = nullptr;
  std::size_t stride = 0, count = 0;
  int componentType = 0, components = 0;
  bool normalized = false;
};

Status accessorView(const tinygltf::Model& g, int index, View& v, const std::string& what) {
  const auto bad = [&](const std::string& why) { return Status::invalid(what + ": " + why); };
  if (index < 0 || index >= static_cast<int>(g.accessors.size())) return bad("no such accessor");
  const tinygltf::Accessor& a = g.accessors[static_cast<std::size_t>(index)];
  if (a.sparse.isSparse) return bad("sparse accessors are not read");
  if (a.bufferView < 0 || a.bufferView >= static_cast<int>(g.bufferViews.size())) return bad("no buffer view");
  const tinygltf::BufferView& bv = g.bufferViews[static_cast<std::size_t>(a.bufferView)];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(g.buffers.size())) return bad("no buffer");
  const std::vector<unsigned char>& buf = g.buffers[static_cast<std::size_t>(bv.buffer)].data;
  if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
    return bad("the buffer view lies outside its buffer");
  const int cs = tinygltf::GetComponentSizeInBytes(static_cast<std::uint32_t>(a.componentType));
  const int nc = tinygltf::GetNumComponentsInType(static_cast<std::uint32_t>(a.type));
  if (cs <= 0 || nc <= 0) return bad("unknown component type");
  const std::size_t elem = static_cast<std::size_t>(cs) * static_cast<std::size_t>(nc);
  const std::size_t stride = bv.byteStride ? bv.byteStride : elem;
  if (stride < elem) return bad("the stride is smaller than an element");
  if (a.byteOffset > bv.byteLength) return bad("the accessor starts outside its buffer view");
  const std::size_t room = bv.byteLength - a.byteOffset;
  if (a.count > 0 && (room < elem || (a.count - 1) > (room - elem) / stride))
    return bad(std::to_string(a.count) + " elements do not fit in the buffer view");
  v.data = buf.data() + bv.byteOffset + a.byteOffset;
  v.stride = stride;
  v.count = a.count;
  v.componentType = a.componentType;
  v.components = nc;
  v.normalized = a.normalized;
  return Status::success();
}

double component(const View& v, std::size_t i, int c) {
  const unsigned char* p = v.data + i * v.stride;
  switch (v.componentType) {
  case TINYGLTF_COMPONENT_TYPE_FLOAT: {
    float f;
    std::memcpy(&f, p + 4 * c, 4);
    return f;
  }
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
    return p[c] / (v.normalized ? 255.0 : 1.0);
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
    std::uint16_t s;
    std::memcpy(&s, p + 2 * c, 2);
    return s / (v.normalized ? 65535.0 : 1.0);
  }
  case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
    std::uint32_t u;
    std::memcpy(&u, p + 4 * c, 4);
    return u;
  }
  default:
    return std::nan("");
  }
}

Eigen::Matrix4d localMatrix(const tinygltf::Node& n) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  if (n.matrix.size() == 16) {
    for (int k = 0; k < 16; ++k) m(k % 4, k / 4) = n.matrix[static_cast<std::size_t>(k)];
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized());
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return t.matrix();
}

class Builder {
public:
  Builder(const std::string& path, const tinygltf::Model& g, ObjModel& out) : path_(path), g_(g), out_(out) {}
  int visits = 0;

  Status mesh(int meshIndex, const Eigen::Matrix4d& world) {
    if (meshIndex < 0 || meshIndex >= static_cast<int>(g_.meshes.size())) return Status::success();
    const tinygltf::Mesh& m = g_.meshes[static_cast<std::size_t>(meshIndex)];
    for (std::size_t p = 0; p < m.primitives.size(); ++p) {
      const std::string what = path_ + ": mesh " + std::to_string(meshIndex) + " primitive " + std::to_string(p);
      if (Status s = primitive(m.primitives[p], world, what); !s.ok()) return s;
    }
    return Status::success();
  }

private:
  int material(int gltfMaterial) {
    const auto it = materials_.find(gltfMaterial);
    if (it != materials_.end()) return it->second;
    const int ours = static_cast<int>(out_.materialNames.size());
    materials_[gltfMaterial] = ours;
    std::string name = "material_" + std::to_string(gltfMaterial), texName, texFile;
    Eigen::Vector3d color(1, 1, 1);
    if (gltfMaterial >= 0 && gltfMaterial < static_cast<int>(g_.materials.size())) {
      const tinygltf::Material& mat = g_.materials[static_cast<std::size_t>(gltfMaterial)];
      if (!mat.name.empty()) name = mat.name;
      const std::vector<double>& f = mat.pbrMetallicRoughness.baseColorFactor;
      if (f.size() >= 3) color = Eigen::Vector3d(f[0], f[1], f[2]);
      const int t = mat.pbrMetallicRoughness.baseColorTexture.index;
      if (t >= 0 && t < static_cast<int>(g_.textures.size())) {
        const int src = g_.textures[static_cast<std::size_t>(t)].source;
        if (src >= 0 && src < static_cast<int>(g_.images.size())) {
          const tinygltf::Image& img = g_.images[static_cast<std::size_t>(src)];
          if (!img.uri.empty() && img.uri.rfind("data:", 0) != 0) {
            texName = img.uri;
            texFile = resolveMaterialFile(fs::absolute(fs::path(path_)).parent_path(), img.uri);
          } else if (!img.image.empty()) {
            texName = img.name.empty() ? "embedded image " + std::to_string(src) : img.name;
            texFile = storeEmbedded(img.image, img.mimeType);
          }
          if (!texName.empty() && texFile.empty())
            out_.warnings.push_back("material '" + cutForMessage(name) + "': texture '" + cutForMessage(texName) +
                                    "' not found");
        }
      }
    } else if (gltfMaterial < 0) {
      name = "default";
    }
    out_.materialNames.push_back(name);
    out_.diffuseColors.push_back(color);
    out_.diffuseTextureNames.push_back(texName);
    out_.diffuseTextures.push_back(texFile);
    return ours;
  }

  Status primitive(const tinygltf::Primitive& prim, const Eigen::Matrix4d& world, const std::string& what) {
    if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        prim.mode != TINYGLTF_MODE_TRIANGLE_FAN && prim.mode != -1) {
      out_.warnings.push_back(what + ": points or lines, left out");
      return Status::success();
    }
    const auto pos = prim.attributes.find("POSITION");
    if (pos == prim.attributes.end()) return Status::invalid(what + ": no POSITION");
    View P, T, I;
    if (Status s = accessorView(g_, pos->second, P, what + " POSITION"); !s.ok()) return s;
    if (P.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || P.components != 3)
      return Status::invalid(what + ": POSITION is not float VEC3");
    bool uv = false;
    if (const auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
      if (Status s = accessorView(g_, t->second, T, what + " TEXCOORD_0"); !s.ok()) return s;
      if (T.components != 2 || T.count != P.count)
        return Status::invalid(what + ": TEXCOORD_0 is not one VEC2 per vertex");
      if (T.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) return Status::invalid(what + ": TEXCOORD_0's type");
      uv = true;
    }
    std::vector<std::uint32_t> index;
    if (prim.indices >= 0) {
      if (Status s = accessorView(g_, prim.indices, I, what + " indices"); !s.ok()) return s;
      if (I.components != 1 || I.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT)
        return Status::invalid(what + ": the indices are not unsigned integers");
      index.reserve(I.count);
      for (std::size_t k = 0; k < I.count; ++k) {
        const double i = component(I, k, 0);
        if (!(i >= 0 && i < static_cast<double>(P.count)))
          return Status::invalid(what + ": index " + std::to_string(k) + " (" + std::to_string(i) +
                                 ") is out of range (" + std::to_string(P.count) + " vertices)");
        index.push_back(static_cast<std::uint32_t>(i));
      }
    } else {
      index.resize(P.count);
      for (std::size_t k = 0; k < P.count; ++k) index[k] = static_cast<std::uint32_t>(k);
    }
    // The primitive's vertices, transformed and welded; its UVs (v flipped: glTF's origin is the top left).
    std::vector<int> vertex(P.count), texcoord(P.count, -1);
    for (std::size_t k = 0; k < P.count; ++k) {
      Eigen::Vector4d h(component(P, k, 0), component(P, k, 1), component(P, k, 2), 1.0);
      const Eigen::Vector3d p = (world * h).head<3>();
      for (int c = 0; c < 3; ++c)
        if (!coordinateOk(p[c]))
          return Status::invalid(what + ": vertex " + std::to_string(k) +
                                 " is not a finite position of magnitude at most 1e30");
      const std::size_t before = out_.positions.size();
      vertex[k] = weld_.add(p, out_.positions);
      if (out_.positions.size() > before) out_.positionLine.push_back(0);
      if (uv) {
        const Eigen::Vector2d t(component(T, k, 0), 1.0 - component(T, k, 1));
        if (!coordinateOk(t.x()) || !coordinateOk(t.y()))
          return Status::invalid(what + ": TEXCOORD_0 " + std::to_string(k) + " is not a finite number");
        texcoord[k] = static_cast<int>(out_.texcoords.size());
        out_.texcoords.push_back(t);
      }
    }
    if (out_.cornerV.size() + index.size() > (std::size_t(1) << 30))
      return Status::invalid(what + ": the scene has more than 2^30 corners");
    const bool flip = world.topLeftCorner<3, 3>().determinant() < 0;
    const int mat = material(prim.material);
    std::vector<int> corners(3), uvs(3);
    const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      const std::uint32_t tri[3] = {a, flip ? c : b, flip ? b : c};
      for (int k = 0; k < 3; ++k) {
        corners[static_cast<std::size_t>(k)] = vertex[tri[k]];
        uvs[static_cast<std::size_t>(k)] = texcoord[tri[k]];
      }
      addPolygon(out_, corners, uv ? &uvs : nullptr, 0);
      out_.polyMaterial.back() = mat;
    };
    if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
      for (std::size_t k = 2; k < index.size(); ++k)
        k % 2 ? add(index[k - 1], index[k - 2], index[k]) : add(index[k - 2], index[k - 1], index[k]);
    } else if (prim.mode == TINYGLTF_MODE_TRIANGLE_FAN) {
      for (std::size_t k = 2; k < index.size(); ++k) add(index[0], index[k - 1], index[k]);
    } else {
      if (index.size() % 3) return Status::invalid(what + ": the index count is not a multiple of 3");
      for (std::size_t k = 0; k + 2 < index.size(); k += 3) add(index[k], index[k + 1], index[k + 2]);
    }
    return Status::success();
  }

  const std::string& path_;
  const tinygltf::Model& g_;
  ObjModel& out_;
  Welder weld_;
  std::map<int, int> materials_;
};

Status visit(Builder& b, const tinygltf::Model& g, int node, const Eigen::Matrix4d& parent, std::set<int>& onPath,
             const std::string& path) {
  if (node < 0 || node >= static_cast<int>(g.nodes.size()))
    return Status::invalid(path + ": no node " + std::to_string(node));
  if (++b.visits > 4096) return Status::invalid(path + ": more than 4096 mesh instances in the scene");
  if (!onPath.insert(node).second || onPath.size() > 256)
    return Status::invalid(path + ": the node hierarchy has a cycle or is deeper than 256");
  const tinygltf::Node& n = g.nodes[static_cast<std::size_t>(node)];
  const Eigen::Matrix4d world = parent * localMatrix(n);
  if (!world.allFinite())
    return Status::invalid(path + ": node " + std::to_string(node) + "'s transform is not finite");
  if (Status s = b.mesh(n.mesh, world); !s.ok()) return s;
  for (int c : n.children)
    if (Status s = visit(b, g, c, world, onPath, path); !s.ok()) return s;
  onPath.erase(node);
  return Status::success();
}

} // namespace

Status readGltf(const std::string& path, const std::string& text, ObjModel& out) {
  out = ObjModel();
  out.sourcePath = path;
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({&fileExists, &expand, &readWhole, &noWrite, nullptr});
  tinygltf::Model g;
  loader.SetImageLoader(&keepImage, &g);
  std::string err, warn;
  const std::string base = fs::absolute(fs::path(path)).parent_path().string();
  bool ok = false;
  try {
    if (text.size() >= 4 && text.compare(0, 4, "glTF") == 0) {
      if (text.size() > 0xffffffffu) return Status::invalid(path + ": a glb is at most 4 GB");
      ok = loader.LoadBinaryFromMemory(&g, &err, &warn, reinterpret_cast<const unsigned char*>(text.data()),
                                       static_cast<unsigned>(text.size()), base);
    } else {
      ok = loader.LoadASCIIFromString(&g, &err, &warn, text.data(), static_cast<unsigned>(text.size()), base);
    }
  } catch (const std::exception& e) {
    return Status::invalid(path + ": not a glTF file: " + cutForMessage(e.what()));
  }
  while (!err.empty() && (err.back() == '\n' || err.back() == '.')) err.pop_back();
  if (!ok)
    return Status::invalid(path + ": " + (err.empty() ? std::string("cannot read the glTF file") : cutForMessage(err)));
  Builder b(path, g, out);
  if (!g.scenes.empty()) {
    const int scene = g.defaultScene >= 0 && g.defaultScene < static_cast<int>(g.scenes.size()) ? g.defaultScene : 0;
    for (int n : g.scenes[static_cast<std::size_t>(scene)].nodes) {
      std::set<int> onPath;
      if (Status s = visit(b, g, n, Eigen::Matrix4d::Identity(), onPath, path); !s.ok()) return s;
    }
  } else {
    for (std::size_t m = 0; m < g.meshes.size(); ++m)
      if (Status s = b.mesh(static_cast<int>(m), Eigen::Matrix4d::Identity()); !s.ok()) return s;
  }
  if (out.polyLine.empty()) return Status::invalid(path + ": the glTF file has no triangles");
  return Status::success();
}

} // namespace spin
