#pragma once
// The window tests' fixture (WindowTest: skipped with a message where xvfb-run is missing, failed instead where
// SPIN_REQUIRE_WINDOW_TESTS=1) and running a command in a virtual X display.

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <utility>

namespace spin::test {

/// A whole text file ("" when it cannot be read): the logs and outputs the window tests look at.
inline std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `command` (a shell command line) under `xvfb-run -a` with its output in `log`, and returns the command's
/// own exit status. xvfb-run's status is not used: its clean-up races with the X server it stops and now and
/// then exits 5 ("problem while cleaning up temporary directory") after a command that succeeded.
inline int runInXvfb(const std::string& command, const std::string& log) {
  const std::string rcFile = log + ".rc";
  std::remove(rcFile.c_str());
  std::ofstream(log + ".sh") << command << "\necho $? > '" << rcFile << "'\n";
  const std::string cmd = "xvfb-run -a -s '-screen 0 1280x800x24' sh '" + log + ".sh' > '" + log + "' 2>&1";
  const int status = std::system(cmd.c_str());
  int rc = -1;
  if (std::ifstream in(rcFile); in >> rc) return rc;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1; // the display never started: xvfb-run's own error
}

/// The fixture of every test that opens a real window, which needs xvfb-run. Where it is missing the test is
/// skipped with a message in the test log, or fails where SPIN_REQUIRE_WINDOW_TESTS=1 (scripts/test.sh sets it:
/// its set-up installs Xvfb, so a run that lost it must not pass without its window tests).
class WindowTest : public ::testing::Test {
protected:
  /// `folder` (if any) is created when the test runs, not when it is skipped.
  explicit WindowTest(std::string folder = "") : folder_(std::move(folder)) {}
  void SetUp() override {
    if (std::system("command -v xvfb-run > /dev/null 2>&1") != 0) {
      const char* require = std::getenv("SPIN_REQUIRE_WINDOW_TESTS");
      if (require && std::string(require) == "1")
        FAIL() << "xvfb-run is not installed, and SPIN_REQUIRE_WINDOW_TESTS=1 asks for the window tests to run";
      GTEST_SKIP() << "xvfb-run is not installed: window test skipped (install xvfb and xauth to run it)";
    }
    if (!folder_.empty()) std::filesystem::create_directories(folder_);
  }

private:
  std::string folder_;
};

} // namespace spin::test
