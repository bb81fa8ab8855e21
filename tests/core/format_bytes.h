#pragma once
// An independent writer for the format tests: PLY, STL, OFF and glb laid out byte by byte from the formats'
// specifications, sharing no code with core/io's writers. Triangles only (what the tests give it).

#include "spin/mesh/obj_model.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

namespace spin::test::bytes {

inline std::string writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

template <class T>
void raw(std::string& out, T v, bool little = true) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (!little)
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(b[i], b[sizeof(T) - 1 - i]);
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

inline std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

inline std::vector<int> triangles(const ObjModel& m) {
  std::vector<int> t;
  for (int p = 0; p < m.nPolygons(); ++p)
    for (int k = m.polyStart[p] + 1; k + 1 < m.polyStart[p + 1]; ++k)
      t.insert(t.end(), {m.cornerV[m.polyStart[p]], m.cornerV[k], m.cornerV[k + 1]});
  return t;
}

// ASCII PLY; with `uv`, per-vertex texture coordinates named s and t (the model's first UV of each vertex).
inline std::string plyAscii(const ObjModel& m, const std::string& s, const std::string& t, bool uv = false) {
  std::string o = "ply\r\nformat ascii 1.0\ncomment hand written\nelement vertex " +
                  std::to_string(m.positions.size()) + "\nproperty double x\nproperty double y\nproperty double z\n";
  if (uv) o += "property float " + s + "\nproperty float " + t + "\n";
  o += "property uchar red\nproperty uchar green\nproperty uchar blue\n";
  const std::vector<int> tri = triangles(m);
  o += "element face " + std::to_string(tri.size() / 3) + "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    o += num(m.positions[v].x()) + " " + num(m.positions[v].y()) + "  " + num(m.positions[v].z());
    if (uv) o += " " + num(m.texcoords[v].x()) + " " + num(m.texcoords[v].y());
    o += " 200 10 10\n";
  }
  for (std::size_t f = 0; f < tri.size(); f += 3)
    o += "3 " + std::to_string(tri[f]) + " " + std::to_string(tri[f + 1]) + " " + std::to_string(tri[f + 2]) + "\n";
  return o;
}

// Binary PLY: float positions, a colour, an `edge` element the reader skips, int indices with a uchar count.
inline std::string plyBinary(const ObjModel& m, bool little) {
  const std::vector<int> tri = triangles(m);
  std::string o = std::string("ply\nformat ") + (little ? "binary_little_endian" : "binary_big_endian") +
                  " 1.0\nelement vertex " + std::to_string(m.positions.size()) +
                  "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
                  "property uchar blue\nelement edge 1\nproperty int vertex1\nproperty int vertex2\nelement face " +
                  std::to_string(tri.size() / 3) + "\nproperty list uchar uint vertex_indices\nend_header\n";
  for (const Eigen::Vector3d& p : m.positions) {
    for (int c = 0; c < 3; ++c) raw<float>(o, static_cast<float>(p[c]), little);
    o += "\x01\x02\x03";
  }
  raw<std::int32_t>(o, 0, little);
  raw<std::int32_t>(o, 1, little);
  for (std::size_t f = 0; f < tri.size(); f += 3) {
    o += '\x03';
    for (int k = 0; k < 3; ++k) raw<std::uint32_t>(o, static_cast<std::uint32_t>(tri[f + k]), little);
  }
  return o;
}

inline std::string stlBinary(const ObjModel& m) {
  const std::vector<int> tri = triangles(m);
  std::string o(80, ' ');
  o.replace(0, 12, "solid binary"); // a header that starts as an ASCII one: the size decides
  raw<std::uint32_t>(o, static_cast<std::uint32_t>(tri.size() / 3));
  for (std::size_t f = 0; f < tri.size(); f += 3) {
    for (int c = 0; c < 3; ++c) raw<float>(o, 0.0f);
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        raw<float>(o, static_cast<float>(m.positions[static_cast<std::size_t>(tri[f + k])][c]));
    raw<std::uint16_t>(o, 0);
  }
  return o;
}

inline std::string stlAscii(const ObjModel& m) {
  const std::vector<int> tri = triangles(m);
  std::string o = "solid demo mesh\n";
  for (std::size_t f = 0; f < tri.size(); f += 3) {
    o += "  facet normal 0 0 1\n    outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = m.positions[static_cast<std::size_t>(tri[f + k])];
      o += "      vertex " + num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
    }
    o += "    endloop\n  endfacet\n";
  }
  return o + "endsolid demo mesh\n";
}

inline std::string off(const ObjModel& m) {
  const std::vector<int> tri = triangles(m);
  std::string o =
      "OFF\n# hand written\n" + std::to_string(m.positions.size()) + " " + std::to_string(tri.size() / 3) + " 0\n";
  for (const Eigen::Vector3d& p : m.positions) o += num(p.x()) + " " + num(p.y()) + " " + num(p.z()) + "\n";
  for (std::size_t f = 0; f < tri.size(); f += 3)
    o += "3 " + std::to_string(tri[f]) + " " + std::to_string(tri[f + 1]) + " " + std::to_string(tri[f + 2]) +
         " # face\n";
  return o;
}

// glb: one float position per model vertex, the triangles cut into `parts` primitives of as many materials.
inline std::string glb(const ObjModel& m, int parts) {
  const std::vector<int> tri = triangles(m);
  std::string bin;
  for (const Eigen::Vector3d& p : m.positions)
    for (int c = 0; c < 3; ++c) raw<float>(bin, static_cast<float>(p[c]));
  const std::size_t posBytes = bin.size(), nTri = tri.size() / 3;
  std::string views = "{\"buffer\":0,\"byteOffset\":0,\"byteLength\":" + std::to_string(posBytes) + "}";
  std::string accessors =
      "{\"bufferView\":0,\"componentType\":5126,\"type\":\"VEC3\",\"count\":" + std::to_string(m.positions.size()) +
      "}";
  std::string prims, materials;
  for (int k = 0; k < parts; ++k) {
    const std::size_t a = nTri * k / parts, b = nTri * (k + 1) / parts, offset = bin.size();
    for (std::size_t f = 3 * a; f < 3 * b; ++f) raw<std::uint32_t>(bin, static_cast<std::uint32_t>(tri[f]));
    views += ",{\"buffer\":0,\"byteOffset\":" + std::to_string(offset) +
             ",\"byteLength\":" + std::to_string(bin.size() - offset) + "}";
    accessors += ",{\"bufferView\":" + std::to_string(k + 1) +
                 ",\"componentType\":5125,\"type\":\"SCALAR\",\"count\":" + std::to_string(3 * (b - a)) + "}";
    prims += std::string(k ? "," : "") + "{\"attributes\":{\"POSITION\":0},\"indices\":" + std::to_string(k + 1) +
             ",\"material\":" + std::to_string(k) + "}";
    materials += std::string(k ? "," : "") + "{\"name\":\"part" + std::to_string(k) +
                 "\",\"pbrMetallicRoughness\":{\"baseColorFactor\":[1,0.5,0.5,1]}}";
  }
  std::string json =
      "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[0]}],\"nodes\":[{\"mesh\":0}],"
      "\"meshes\":[{\"primitives\":[" +
      prims + "]}],\"materials\":[" + materials + "],\"buffers\":[{\"byteLength\":" + std::to_string(bin.size()) +
      "}],\"bufferViews\":[" + views + "],\"accessors\":[" + accessors + "]}";
  while (json.size() % 4) json += ' ';
  while (bin.size() % 4) bin += '\0';
  std::string o = "glTF";
  raw<std::uint32_t>(o, 2);
  raw<std::uint32_t>(o, static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  raw<std::uint32_t>(o, static_cast<std::uint32_t>(json.size()));
  o += "JSON" + json;
  raw<std::uint32_t>(o, static_cast<std::uint32_t>(bin.size()));
  o += std::string("BIN\0", 4) + bin;
  return o;
}

} // namespace spin::test::bytes
