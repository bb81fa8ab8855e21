// Atomic writes: a write that fails part-way (here a file size limit, as a full disk would) gives a message with
// its cause, leaves the file as it was and no temporary file; a killed writer's temporary file is removed by the
// next write of the same file; a PNG is written with every write checked (stbi_write_png ignored them).

#include "spin/base/atomic_write.h"
#include "spin/io/image.h"
#include "test_util.h"

#include <gtest/gtest.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace spin {
namespace {

namespace fs = std::filesystem;

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `write` with files limited to `bytes` (writes past it fail with EFBIG, SIGXFSZ ignored).
Status withFileSizeLimit(rlim_t bytes, const std::function<Status()>& write) {
  rlimit old{};
  getrlimit(RLIMIT_FSIZE, &old);
  rlimit small = old;
  small.rlim_cur = bytes;
  void (*previous)(int) = std::signal(SIGXFSZ, SIG_IGN);
  setrlimit(RLIMIT_FSIZE, &small);
  const Status s = write();
  setrlimit(RLIMIT_FSIZE, &old);
  std::signal(SIGXFSZ, previous);
  return s;
}

TEST(AtomicWrite, AFailedWriteKeepsTheOldFileAndSaysWhy) {
  const std::string dir = test::tmpDir("atomic_full");
  const std::string path = dir + "/out.png";
  ASSERT_TRUE(writeTextAtomically(path, "the old contents").ok());
  std::vector<unsigned char> noise(512 * 512 * 3);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = static_cast<unsigned char>((i * 2654435761u) >> 13);
  const Status s = withFileSizeLimit(4096, [&] { return writePngPixels(path, 512, 512, 3, noise.data()); });
  EXPECT_FALSE(s.ok());
  EXPECT_EQ(s.code, StatusCode::IoError);
  EXPECT_NE(s.message.find("File too large"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("kept"), std::string::npos) << s.message;
  EXPECT_EQ(readAll(path), "the old contents");
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "out.png"); // no temporary
  // Without the limit it is written whole.
  ASSERT_TRUE(writePngPixels(path, 512, 512, 3, noise.data()).ok());
  EXPECT_GT(fs::file_size(path), 4096u);
}

// Files written as a group: none is in place before commit(); a group left without commit() (a failure part-way)
// leaves every target as it was, with no temporary file; an inner group joins the outer one.
TEST(AtomicWrite, AGroupRenamesAllItsFilesOrNone) {
  const std::string dir = test::tmpDir("atomic_group");
  ASSERT_TRUE(writeTextAtomically(dir + "/a.txt", "old a").ok());
  const auto onlyTargets = [&] {
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  };
  {
    OutputGroup group;
    ASSERT_TRUE(writeTextAtomically(dir + "/a.txt", "new a").ok());
    ASSERT_TRUE(writeTextAtomically(dir + "/b.txt", "new b").ok());
    EXPECT_EQ(readAll(dir + "/a.txt"), "old a"); // not yet
    EXPECT_FALSE(fs::exists(dir + "/b.txt"));
    // The third file fails: the group is given up.
    const Status s = withFileSizeLimit(4, [&] { return writeTextAtomically(dir + "/c.txt", "too long for it"); });
    EXPECT_FALSE(s.ok());
  }
  EXPECT_EQ(readAll(dir + "/a.txt"), "old a");
  EXPECT_FALSE(fs::exists(dir + "/b.txt"));
  EXPECT_FALSE(fs::exists(dir + "/c.txt"));
  onlyTargets();
  {
    OutputGroup group;
    ASSERT_TRUE(writeTextAtomically(dir + "/a.txt", "new a").ok());
    {
      OutputGroup inner; // joins: its commit does not rename
      ASSERT_TRUE(writeTextAtomically(dir + "/b.txt", "new b").ok());
      ASSERT_TRUE(inner.commit().ok());
    }
    EXPECT_FALSE(fs::exists(dir + "/b.txt"));
    ASSERT_TRUE(group.commit().ok());
  }
  EXPECT_EQ(readAll(dir + "/a.txt"), "new a");
  EXPECT_EQ(readAll(dir + "/b.txt"), "new b");
  onlyTargets();
  // Outside a group each write is in place at once.
  ASSERT_TRUE(writeTextAtomically(dir + "/a.txt", "newer a").ok());
  EXPECT_EQ(readAll(dir + "/a.txt"), "newer a");
}

// A missing folder or a folder with the file's name is said as such (not as a failed write of some file).
TEST(AtomicWrite, AMissingFolderIsNamed) {
  const std::string dir = test::tmpDir("atomic_folder");
  Status s = writeTextAtomically(dir + "/no/such/out.txt", "x");
  EXPECT_EQ(s.code, StatusCode::IoError);
  EXPECT_NE(s.message.find("the folder " + dir + "/no/such does not exist"), std::string::npos) << s.message;
  fs::create_directories(dir + "/taken.txt");
  s = writeTextAtomically(dir + "/taken.txt", "x");
  EXPECT_NE(s.message.find("a folder has that name"), std::string::npos) << s.message;
  std::ofstream(dir + "/file") << "x";
  s = writeTextAtomically(dir + "/file/out.txt", "x");
  EXPECT_NE(s.message.find("is not a folder"), std::string::npos) << s.message;
}

TEST(AtomicWrite, AKilledWritersTemporaryFileIsRemovedByTheNextWrite) {
  const std::string dir = test::tmpDir("atomic_stale");
  const pid_t child = fork();
  if (child == 0) _exit(0);
  waitpid(child, nullptr, 0); // a process id that no longer runs
  const std::string stale = dir + "/out.txt.tmp-spinpaint-" + std::to_string(child) + "-1";
  const std::string mine = dir + "/out.txt.tmp-spinpaint-" + std::to_string(getpid()) + "-999";
  const std::string other = dir + "/other.txt.tmp-spinpaint-" + std::to_string(child) + "-1";
  for (const std::string& p : {stale, mine, other}) std::ofstream(p) << "half written";
  ASSERT_TRUE(writeTextAtomically(dir + "/out.txt", "new").ok());
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(mine));  // this process's own: another write may be using it
  EXPECT_TRUE(fs::exists(other)); // another file's: left to that file's next write
  EXPECT_EQ(readAll(dir + "/out.txt"), "new");
}

// Replacing a file keeps its mode; a read-only file is not replaced; a device or a FIFO at the name is never
// replaced by a file; a hard link to the old file keeps the old contents (the name gets a new file).
TEST(AtomicWrite, AReplacedFileKeepsItsModeAndAReadOnlyOneIsKept) {
  const std::string dir = test::tmpDir("atomic_mode");
  const std::string path = dir + "/out.txt";
  ASSERT_TRUE(writeTextAtomically(path, "old").ok());
  ASSERT_EQ(::chmod(path.c_str(), 0640), 0);
  ASSERT_TRUE(writeTextAtomically(path, "new").ok());
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 07777, 0640u);
  EXPECT_EQ(st.st_uid, ::getuid());
  EXPECT_EQ(readAll(path), "new");

  ASSERT_EQ(::chmod(path.c_str(), 0444), 0);
  const Status s = writeTextAtomically(path, "newer");
  EXPECT_EQ(s.code, StatusCode::IoError);
  EXPECT_EQ(s.message, path + ": cannot write: the file is read-only (mode 0444); the file as it was is kept");
  EXPECT_EQ(readAll(path), "new");
  ASSERT_EQ(::chmod(path.c_str(), 0644), 0);

  const std::string link = dir + "/link.txt";
  ASSERT_EQ(::link(path.c_str(), link.c_str()), 0);
  ASSERT_TRUE(writeTextAtomically(path, "newest").ok());
  EXPECT_EQ(readAll(path), "newest");
  EXPECT_EQ(readAll(link), "new");

  const std::string fifo = dir + "/fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(writeTextAtomically(fifo, "x").message.find("not a regular file"), std::string::npos);
  EXPECT_TRUE(fs::is_fifo(fifo));
}

} // namespace
} // namespace spin
