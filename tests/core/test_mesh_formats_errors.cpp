// Hostile mesh files: truncated binaries, counts larger than the file, bad indices, NaN, unknown formats. Each
// is refused with a message that names the file and what is wrong (and where), before anything large is allocated.

#include "spin/io/mesh_io.h"

#include "format_bytes.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <unistd.h>

namespace spin {
namespace {

using test::bytes::raw;
using test::bytes::writeFile;

// readMesh's message for `bytes` written as `name`; "" when it reads.
std::string errorOf(const std::string& name, const std::string& bytes) {
  static const std::string dir = test::tmpDir("mesh_format_errors_" + std::to_string(getpid())); // one per process
  ObjModel m;
  const Status s = readMesh(writeFile(dir + "/" + name, bytes), m);
  if (!s.ok()) {
    EXPECT_NE(s.message.find(name), std::string::npos) << s.message; // names the file
  }
  return s.ok() ? "" : s.message;
}

const char* kPlyHead = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                       "element face 1\nproperty list uchar int vertex_indices\nend_header\n";

TEST(MeshFormatErrors, Ply) {
  EXPECT_EQ(errorOf("ok.ply", std::string(kPlyHead) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "");
  EXPECT_NE(errorOf("index.ply", std::string(kPlyHead) + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n").find("out of range"),
            std::string::npos);
  EXPECT_NE(errorOf("nan.ply", std::string(kPlyHead) + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n").find(":11:"),
            std::string::npos);
  EXPECT_NE(errorOf("short.ply", std::string(kPlyHead) + "0 0 0\n1 0 0\n0 1 0\n3 0 1").find("does not fit"),
            std::string::npos);
  EXPECT_NE(errorOf("huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\n"
                                "property double y\nproperty double z\nend_header\n")
                .find("do not fit"),
            std::string::npos);
  EXPECT_NE(errorOf("format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n").find("unknown format"),
            std::string::npos);
  EXPECT_NE(errorOf("noend.ply", "ply\nformat ascii 1.0\nelement vertex 1\n").find("end_header"), std::string::npos);
  // binary, truncated in the face list; a list longer than the file; a float NaN
  std::string b = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string nanB = b;
  for (int k = 0; k < 9; ++k) raw<float>(b, 0.5f * k);
  for (int k = 0; k < 9; ++k) raw<float>(nanB, k == 4 ? NAN : 0.5f * k);
  const std::string truncated = b.substr(0, b.size() - 16);
  EXPECT_NE(errorOf("truncated.ply", truncated).find("truncated"), std::string::npos);
  std::string longList = b;
  longList += '\xff';
  raw<std::int32_t>(longList, 0);
  EXPECT_NE(errorOf("longlist.ply", longList).find("does not fit"), std::string::npos);
  nanB += '\x03';
  for (int k = 0; k < 3; ++k) raw<std::int32_t>(nanB, k);
  EXPECT_NE(errorOf("nanb.ply", nanB).find("vertex 2"), std::string::npos);
}

TEST(MeshFormatErrors, Stl) {
  std::string b(80, ' ');
  raw<std::uint32_t>(b, 1000); // 1000 triangles declared, none there
  b += std::string(50, '\0');
  EXPECT_NE(errorOf("truncated.stl", b).find("84 + 50 x 1000"), std::string::npos);
  EXPECT_NE(errorOf("nan.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex nan 0 0\nvertex 0 1 0\n"
                               "endloop\nendfacet\nendsolid x\n")
                .find(":5:"),
            std::string::npos);
  EXPECT_NE(errorOf("four.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                                "vertex 1 1 0\nendloop\nendfacet\nendsolid x\n")
                .find("more than three"),
            std::string::npos);
  EXPECT_NE(errorOf("cut.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n").find("ends inside"),
            std::string::npos);
}

TEST(MeshFormatErrors, Off) {
  EXPECT_EQ(errorOf("ok.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"), "");
  EXPECT_NE(errorOf("counts.off", "OFF\n100000000 1 0\n0 0 0\n").find("do not fit"), std::string::npos);
  EXPECT_NE(errorOf("index.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n").find(":6:"), std::string::npos);
  EXPECT_NE(errorOf("neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n").find("out of range"), std::string::npos);
  EXPECT_NE(errorOf("nan.off", "OFF\n3 1 0\n0 0 0\n1 0 nan\n0 1 0\n3 0 1 2\n").find(":4:"), std::string::npos);
  EXPECT_NE(errorOf("short.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n# a comment, no face\n").find("ends at face 1"),
            std::string::npos);
  EXPECT_NE(errorOf("four.off", "4OFF\n").find("only 3D"), std::string::npos);
}

TEST(MeshFormatErrors, Gltf) {
  EXPECT_NE(errorOf("magic.glb", std::string("glTF") + std::string(30, '\x01')), "");
  const std::string json = R"({"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
    "accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":1000000}],
    "bufferViews":[{"buffer":0,"byteLength":36}],
    "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]})";
  EXPECT_NE(errorOf("count.gltf", json).find("do not fit"), std::string::npos);
  std::string badIndex = R"({"asset":{"version":"2.0"},
    "meshes":[{"primitives":[{"attributes":{"POSITION":0},"indices":1}]}],
    "accessors":[{"bufferView":0,"componentType":5126,"type":"VEC3","count":3},
                 {"bufferView":1,"componentType":5121,"type":"SCALAR","count":3}],
    "bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":3}],
    "buffers":[{"byteLength":39,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAAAAEH"}]})";
  EXPECT_NE(errorOf("index.gltf", badIndex).find("out of range"), std::string::npos);
  // tinygltf 2.7 passed an image's buffer view beyond its buffer to the image loader (fuzz_gltf's find)
  ObjModel m;
  const Status outside = readMesh(std::string(SPIN_TEST_DATA_DIR) + "/image_view_outside_buffer.glb", m);
  EXPECT_FALSE(outside.ok());
  EXPECT_NE(outside.message.find("outside its buffer"), std::string::npos) << outside.message;
  EXPECT_NE(errorOf("broken.gltf", "{\"asset\": {\"version\": \"2.0\"}, ").find("broken.gltf"), std::string::npos);
}

TEST(MeshFormatErrors, UnknownFormatSaysWhatIsRead) {
  const std::string e = errorOf("data.ply", std::string("\x00\x01\x02", 3));
  EXPECT_NE(e.find("PLY, STL, OFF, glTF"), std::string::npos) << e;
  EXPECT_NE(errorOf("thing.glb", "hello").find("OBJ, PLY"), std::string::npos);
}

TEST(MeshFormatErrors, Detection) {
  EXPECT_EQ(detectMeshFormat("ply\nformat", 100, "a.obj"), MeshFormat::Ply);
  EXPECT_EQ(detectMeshFormat("# c\nCOFF\n", 100, "a.obj"), MeshFormat::Off);
  EXPECT_EQ(detectMeshFormat("glTF\x02", 100, "a.stl"), MeshFormat::Glb);
  EXPECT_EQ(detectMeshFormat("solid x\nfacet", 100, "a.ply"), MeshFormat::Stl);
  EXPECT_EQ(detectMeshFormat("{\"asset\":{}}", 100, "a"), MeshFormat::Gltf);
  EXPECT_EQ(detectMeshFormat("v 0 0 0\nf 1 2 3\n", 100, "a.txt"), MeshFormat::Obj);
}

} // namespace
} // namespace spin
