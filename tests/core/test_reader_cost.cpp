// What reading an input costs in memory, per reader: the peak of the bytes the program holds on the heap (counted
// by this executable's own malloc) while a file of n bytes is read, against a bound of a small multiple of n plus
// what the mesh it describes needs. Its own executable, left out of sanitizer builds (their allocators replace
// malloc). The multiples are in docs/testing.md, "Hostile inputs".

#include "heap_counter.h"
#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/io/tangent_file.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/ordering_cache.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace spin {
namespace {

namespace fs = std::filesystem;

std::string write(const std::string& name, const std::string& text) {
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "reader_cost";
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

TEST(ReaderCost, ARhoFileCostsItsTextAndTheFacesValues) {
  auto mesh = test::sphereMesh(40); // 32,000 faces
  const int nF = mesh->nFaces();
  std::string text;
  for (int f = 0; f < nF; ++f) text += "0.123456789012345\n";
  // A second file of the same size that is all comment: the text alone.
  const std::string path = write("rho.txt", text), comments = write("comments.txt", std::string(text.size(), '#'));
  const long long n = static_cast<long long>(text.size()), need = 8LL * nF;
  Eigen::VectorXd rho;
  const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(rhoFromFile(path, nF, rho).ok()); });
  const long long junk = test::heapPeakWhile([&] { (void)rhoFromFile(comments, nF, rho); });
  std::printf("  rho file of %lld bytes for %d faces: peak %lld bytes (%.2f n + the values); all comment: %.2f n\n", n,
              nF, cost, static_cast<double>(cost - need) / n, static_cast<double>(junk) / n);
  EXPECT_LE(cost, 2 * n + need + (1 << 16));
  EXPECT_LE(junk, 2 * n + need + (1 << 16));
}

TEST(ReaderCost, ATangentFileCostsItsTextAndTheVerticesTangents) {
  auto mesh = test::diskMesh(60);
  std::string text;
  for (int v = 0; v < mesh->nVertices(); ++v)
    if (mesh->isBoundaryVertex[v])
      text += std::to_string(mesh->vertexToObj.empty() ? v + 1 : mesh->vertexToObj[v] + 1) + " 1 0 0\n";
  for (int k = 0; k < 20000; ++k) text += "# a comment line that costs nothing but its text\n";
  const std::string path = write("tangents.txt", text);
  const long long n = static_cast<long long>(text.size()), need = 3 * 24LL * mesh->nVertices();
  std::vector<Eigen::Vector3d> out;
  const Eigen::MatrixX3d current = Eigen::MatrixX3d::Zero(mesh->nVertices(), 3);
  const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(readTangentFile(path, *mesh, current, out).ok()); });
  std::printf("  tangent file of %lld bytes: peak %lld bytes (%.2f n + the tangents)\n", n, cost,
              static_cast<double>(cost - need) / n);
  EXPECT_LE(cost, 2 * n + need + (1 << 16));
}

TEST(ReaderCost, AnObjCostsAFewTimesItsTextAndTheModel) {
  // A 200 x 200 grid of quads with texture coordinates: what a modelling tool writes.
  std::string text;
  const int g = 200;
  for (int i = 0; i <= g; ++i)
    for (int j = 0; j <= g; ++j) text += "v " + std::to_string(i * 0.01) + " " + std::to_string(j * 0.01) + " 0\n";
  for (int i = 0; i <= g; ++i)
    for (int j = 0; j <= g; ++j) text += "vt " + std::to_string(i * 0.005) + " " + std::to_string(j * 0.005) + "\n";
  for (int i = 0; i < g; ++i)
    for (int j = 0; j < g; ++j) {
      const int a = i * (g + 1) + j + 1, b = a + g + 1;
      text += "f " + std::to_string(a) + "/" + std::to_string(a) + " " + std::to_string(b) + "/" + std::to_string(b) +
              " " + std::to_string(b + 1) + "/" + std::to_string(b + 1) + " " + std::to_string(a + 1) + "/" +
              std::to_string(a + 1) + "\n";
    }
  const std::string path = write("grid.obj", text);
  const long long n = static_cast<long long>(text.size());
  ObjModel model;
  TriMesh mesh;
  const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(loadMesh(path, model, mesh).ok()); });
  std::printf("  OBJ of %lld bytes (%d quads): peak %lld bytes (%.1f n)\n", n, g * g, cost,
              static_cast<double>(cost) / n);
  EXPECT_LE(cost, 10 * n); // measured 6.6 n: the text, tinyobjloader's arrays, the model and the mesh
}

TEST(ReaderCost, AMaterialLibraryCostsAFewTimesItsText) {
  // 20000 materials, each a colour and a texture (one file): a tinyobj material is 2.7 kB, so a library read
  // whole as tinyobj's materials would cost 50 n; the reader keeps a name, a colour and a texture of each.
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "reader_cost";
  std::string mtl, obj = "mtllib many.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int k = 0; k < 20000; ++k) mtl += "newmtl m" + std::to_string(k) + "\nKd 0.5 0.25 0.125\nmap_Kd t.ppm\n";
  for (int k = 0; k < 20000; k += 97) obj += "usemtl m" + std::to_string(k) + "\nf 1 2 3\n";
  write("many.mtl", mtl);
  write("t.ppm", "P3\n1 1\n255\n255 0 0\n");
  const std::string path = write("many.obj", obj);
  const long long n = static_cast<long long>(mtl.size() + obj.size());
  ObjModel model;
  const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(readObj(path, model).ok()); });
  EXPECT_EQ(model.materialNames.size(), 20000u);
  std::printf("  OBJ and MTL of %lld bytes (20000 materials): peak %lld bytes (%.1f n)\n", n, cost,
              static_cast<double>(cost) / n);
  EXPECT_LE(cost, 16 * n);
}

TEST(ReaderCost, AnImageCostsItsPixelsNotItsFile) {
  // A 2048 x 1024 grayscale PNG: its values (8 bytes a pixel) and the decode's bytes (1 a channel), whether
  // the file is large (noise) or tiny (one grey: 8 kB for 2M pixels). The pixel limits bound the rest
  // (docs/formats.md, "Limits").
  const int w = 2048, h = 1024;
  GrayImage noise, flat;
  noise.width = flat.width = w, noise.height = flat.height = h;
  noise.values.resize(static_cast<size_t>(w) * h);
  flat.values.assign(static_cast<size_t>(w) * h, 0.5);
  std::uint32_t x = 12345;
  for (double& v : noise.values) v = ((x = x * 1664525u + 1013904223u) >> 24) / 255.0;
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "reader_cost";
  fs::create_directories(dir);
  for (const auto& [name, image] :
       {std::pair<const char*, const GrayImage*>{"noise.png", &noise}, {"flat.png", &flat}}) {
    const std::string path = (dir / name).string();
    ASSERT_TRUE(writeGrayPng(path, *image).ok());
    const long long n = static_cast<long long>(fs::file_size(path)), pixels = static_cast<long long>(w) * h;
    GrayImage read;
    const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(loadGrayImage(path, read).ok()); });
    EXPECT_EQ(read.values.size(), static_cast<size_t>(pixels));
    std::printf("  %s, %lld bytes, %lld pixels: peak %lld bytes (%.2f bytes a pixel)\n", name, n, pixels, cost,
                static_cast<double>(cost) / pixels);
    EXPECT_LE(cost, 12 * pixels + 2 * n + (1 << 20));
  }
}

TEST(ReaderCost, AnOrderingCacheEntryCostsTheOrdering) {
  auto mesh = test::sphereMesh(40);
  const int n = mesh->nVertices();
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = static_cast<int>((i * 7919LL) % n); // a permutation: 7919 is prime to n
  const OrderingCache cache((fs::path(SPIN_TEST_TMP_DIR) / "reader_cost_orderings").string());
  ASSERT_TRUE(cache.store(*mesh, order));
  std::vector<int> back;
  const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(cache.load(*mesh, n, back)); });
  EXPECT_EQ(back, order);
  std::printf("  ordering of %d vertices: peak %lld bytes (%.2f the ordering's 4 n)\n", n, cost,
              static_cast<double>(cost) / (4.0 * n));
  EXPECT_LE(cost, 3 * 4LL * n + (1 << 16));
}

} // namespace
} // namespace spin
