#pragma once
// The CLI tests' runner: each test runs spinpaint-cli in a folder of its own (CTest runs the tests in parallel
// processes) and gets its exit code, stdout and stderr. The tests check spinpaint-cli end to end: exit codes,
// messages on stderr, JSON keys, and no output file on any failure.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <sys/stat.h>
#include <sys/wait.h>
#include <vector>

namespace spin::cli_test {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string out, err;
};

// Each test has its own folder: CTest runs the tests in parallel processes.
inline std::string gDir;

// `env`: variable assignments for the shell to put before the command.
inline CliRun cli(const std::string& args, const std::string& env = "") {
  const std::string errFile = gDir + "/stderr.txt";
  const std::string cmd = env + " " + std::string(SPIN_CLI) + " " + args + " 2>" + errFile;
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(errFile);
  r.err.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

class Cli : public ::testing::Test {
protected:
  void SetUp() override {
    gDir = std::string(SPIN_TEST_TMP_DIR) + "/cli/" + ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(gDir);
    fs::create_directories(gDir);
    ASSERT_EQ(cli("generate uv-sphere --resolution 12 -o " + out("uv.obj")).code, 0);
    ASSERT_EQ(cli("generate icosphere --resolution 6 -o " + out("ico.obj")).code, 0);
  }
  std::string out(const std::string& name) { return gDir + "/" + name; }
};

} // namespace spin::cli_test
