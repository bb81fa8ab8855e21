// Every input file of the core goes through readFileBounded (or openFileBounded): a FIFO with no writer, a
// device, a folder and a missing path each give a message naming the path, at once, and a size limit is kept.

#include "spin/base/file_read.h"
#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/io/tangent_file.h"
#include "spin/solver/ordering_cache.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <sys/stat.h>
#include <unistd.h>

namespace spin {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "file_read" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The paths no reader may read: a FIFO with no writer (a plain open would wait for one), a device that never
// ends, a folder and a missing file; with the words each message has.
struct Hostile {
  std::string path, says;
};
std::vector<Hostile> hostilePaths(const fs::path& dir) {
  const std::string fifo = (dir / "fifo.txt").string();
  fs::remove(fifo);
  EXPECT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(dir / "folder.txt");
  return {{fifo, "FIFO"},
          {"/dev/zero", "device"},
          {(dir / "folder.txt").string(), "folder"},
          {(dir / "missing.txt").string(), "not found"}};
}

// Fails the test (by ending the process) instead of hanging when a read blocks.
struct Deadline {
  explicit Deadline(unsigned seconds) { alarm(seconds); }
  ~Deadline() { alarm(0); }
};

TEST(FileRead, RefusesWhatIsNotARegularFileAtOnce) {
  const fs::path dir = scratch("kinds");
  const Deadline deadline(30);
  for (const Hostile& h : hostilePaths(dir)) {
    const auto t0 = std::chrono::steady_clock::now();
    std::string text = "left";
    const Status s = readFileBounded(h.path, 1 << 20, text, "file");
    EXPECT_EQ(s.code, StatusCode::InvalidInput) << h.path;
    EXPECT_EQ(s.message.rfind(h.path + ": ", 0), 0u) << s.message; // the path first
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;
    EXPECT_TRUE(text.empty());
    std::FILE* f = reinterpret_cast<std::FILE*>(1);
    EXPECT_FALSE(openFileBounded(h.path, 1 << 20, f).ok()) << h.path;
    EXPECT_EQ(f, nullptr);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0) << h.path;
  }
}

TEST(FileRead, ReadsARegularFileWithinItsLimit) {
  const fs::path dir = scratch("limit");
  const std::string path = (dir / "ten.txt").string();
  std::ofstream(path) << "0123456789";
  std::string text;
  ASSERT_TRUE(readFileBounded(path, 10, text).ok());
  EXPECT_EQ(text, "0123456789");
  const Status s = readFileBounded(path, 9, text, "rho file");
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.message, path + ": the rho file is 10 bytes, more than the 9 bytes a rho file may have");
  EXPECT_TRUE(text.empty());
  EXPECT_EQ(describeBytes(3u << 30), "3.0 GB (3221225472 bytes)");
  std::FILE* f = nullptr;
  std::uint64_t size = 0;
  ASSERT_TRUE(openFileBounded(path, 10, f, &size).ok());
  EXPECT_EQ(size, 10u);
  EXPECT_EQ(std::fgetc(f), '0');
  std::fclose(f);
}

TEST(FileRead, MessagesCutLongNames) {
  const std::string name(100000, 'm');
  const std::string cut = cutForMessage(name);
  EXPECT_EQ(cut, std::string(200, 'm') + "\xE2\x80\xA6(100000 bytes)");
  EXPECT_EQ(cutForMessage("short"), "short");
  // Never inside a UTF-8 letter: 199 bytes and a two-byte letter cut before the letter.
  EXPECT_EQ(cutForMessage(std::string(199, 'a') + "\xC3\xA9" + "zz"),
            std::string(199, 'a') + "\xE2\x80\xA6(203 bytes)");
  std::string text;
  const Status s = readFileBounded("/tmp/" + name, 10, text);
  EXPECT_LT(s.message.size(), kMaxPathInMessage + 200) << s.message.size();

  // An OBJ whose material library and material names are 1 MB each: its warnings say each in 200 bytes.
  const fs::path dir = scratch("names");
  const std::string big(1 << 20, 'n');
  const std::string path = (dir / "names.obj").string();
  std::ofstream(path) << "mtllib " << big << ".mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl " << big << "\nf 1 2 3\n";
  ObjModel model;
  ASSERT_TRUE(readObj(path, model).ok());
  ASSERT_GE(model.warnings.size(), 2u);
  for (const std::string& w : model.warnings) {
    EXPECT_LT(w.size(), kMaxPathInMessage + 1000) << w.substr(0, 300);
    EXPECT_NE(w.find("\xE2\x80\xA6("), std::string::npos) << w.substr(0, 300);
  }
  // So is a bad token of a line, and a rho line that is not a number.
  std::ofstream(path) << "v 0 0 " << big << "x\n";
  Status st = readObj(path, model);
  EXPECT_LT(st.message.size(), 2000u);
  std::ofstream(path) << big << "\n";
  Eigen::VectorXd rho;
  st = rhoFromFile(path, 1, rho);
  EXPECT_LT(st.message.size(), 2000u);
  EXPECT_NE(st.message.find("(1048576 bytes)"), std::string::npos) << st.message.substr(0, 300);
}

// Each reader of the core, fed each hostile path: an error naming the path, never a hang, never a silent
// fallback (a tangent file that is a folder is an error, not an empty file: never the mesh's own tangents).
TEST(FileRead, EveryCoreReaderRefusesFifosDevicesFoldersAndMissingFiles) {
  const fs::path dir = scratch("readers");
  const Deadline deadline(60);
  const auto mesh = test::diskMesh(2);
  for (const Hostile& h : hostilePaths(dir)) {
    SCOPED_TRACE(h.path);
    Eigen::VectorXd rho;
    Status s = rhoFromFile(h.path, mesh->nFaces(), rho);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find(h.path), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;

    std::vector<Eigen::Vector3d> tangents;
    s = readTangentFile(h.path, *mesh, Eigen::MatrixX3d::Ones(mesh->nVertices(), 3), tangents);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find(h.path), std::string::npos) << s.message;
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;

    GrayImage image;
    s = loadGrayImage(h.path, image);
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;
    s = checkImageFile(h.path, kMaxRhoImagePixels);
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;
    s = checkImageDecodes(h.path, kMaxRhoImagePixels);
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;

    ObjModel model;
    s = readObj(h.path, model);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;
  }
  // The ordering cache: an entry that is a FIFO or a folder is no ordering (and is not waited for).
  const auto sphere = test::sphereMesh(2);
  const fs::path cacheDir = dir / "cache";
  fs::create_directories(cacheDir);
  const std::string entry = (cacheDir / (OrderingCache::key(*sphere) + ".order")).string();
  ASSERT_EQ(mkfifo(entry.c_str(), 0600), 0);
  OrderingCache cache(cacheDir.string());
  std::vector<int> order;
  EXPECT_FALSE(cache.load(*sphere, sphere->nVertices(), order));
  fs::remove(entry);
  fs::create_directories(entry);
  EXPECT_FALSE(cache.load(*sphere, sphere->nVertices(), order));
}

// A rho file with more values than faces is refused at the first value too many, not after holding them all.
TEST(FileRead, RhoFileStopsAtTheFirstValueTooMany) {
  const fs::path dir = scratch("rho");
  const std::string path = (dir / "long.txt").string();
  {
    std::ofstream out(path);
    for (int i = 0; i < 1000; ++i) out << "0.5\n";
  }
  Eigen::VectorXd rho;
  const Status s = rhoFromFile(path, 8, rho);
  EXPECT_EQ(s.message, path + ":9: more values than the mesh's 8 faces (one value per triangle, in file order)");
}

} // namespace
} // namespace spin
