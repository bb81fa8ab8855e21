// What reading an input costs in memory, per reader: the peak of the bytes the program holds on the heap (counted
// by this executable's own operator new / delete) while a file of n bytes is read, against a bound of a small
// multiple of n plus what the mesh it describes needs. Its own executable, left out of sanitizer builds (their
// allocators replace operator new). The multiples are in docs/testing.md, "Hostile inputs".

#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/io/tangent_file.h"
#include "spin/mesh/tri_mesh.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <string>

namespace {

std::atomic<long long> live{0}, peak{0};

void* counted(std::size_t n) {
  // The size is kept in front of the block, so delete knows what to take off.
  void* p = std::malloc(n + 16);
  if (!p) throw std::bad_alloc();
  *static_cast<std::size_t*>(p) = n;
  const long long now = live += static_cast<long long>(n);
  for (long long seen = peak.load(); now > seen && !peak.compare_exchange_weak(seen, now);) {
  }
  return static_cast<char*>(p) + 16;
}

void uncounted(void* p) {
  if (!p) return;
  char* base = static_cast<char*>(p) - 16;
  live -= static_cast<long long>(*reinterpret_cast<std::size_t*>(base));
  std::free(base);
}

} // namespace

void* operator new(std::size_t n) {
  return counted(n);
}
void* operator new[](std::size_t n) {
  return counted(n);
}
void operator delete(void* p) noexcept {
  uncounted(p);
}
void operator delete[](void* p) noexcept {
  uncounted(p);
}
void operator delete(void* p, std::size_t) noexcept {
  uncounted(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  uncounted(p);
}

namespace spin {
namespace {

namespace fs = std::filesystem;

// The peak of the heap above what was held before, while `read` runs.
template <class Read>
long long peakWhile(Read&& read) {
  const long long before = live.load();
  peak = before;
  read();
  return peak.load() - before;
}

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
  const long long cost = peakWhile([&] { EXPECT_TRUE(rhoFromFile(path, nF, rho).ok()); });
  const long long junk = peakWhile([&] { (void)rhoFromFile(comments, nF, rho); });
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
  const long long cost = peakWhile([&] { EXPECT_TRUE(readTangentFile(path, *mesh, current, out).ok()); });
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
  const long long cost = peakWhile([&] { EXPECT_TRUE(loadMesh(path, model, mesh).ok()); });
  std::printf("  OBJ of %lld bytes (%d quads): peak %lld bytes (%.1f n)\n", n, g * g, cost,
              static_cast<double>(cost) / n);
  EXPECT_LE(cost, 10 * n); // measured 6.6 n: the text, tinyobjloader's arrays, the model and the mesh
}

} // namespace
} // namespace spin
