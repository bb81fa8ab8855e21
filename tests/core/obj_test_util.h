#pragma once
// What the OBJ reader's and writer's tests share: a scratch folder, files written and read back, exact-number
// checks and views of a model's polygons.

#include "spin/io/obj_io.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace spin::objtest {

namespace fs = std::filesystem;

// A fresh folder per test (tests may run in parallel processes).
inline fs::path testDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(SPIN_TEST_TMP_DIR) / "obj_io" / (std::string(info->test_suite_name()) + "." + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

inline std::string writeFile(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
  return path.string();
}

inline std::string readText(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::string g17(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

inline bool sameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

inline std::vector<int> corners(const ObjModel& m, int p) {
  return std::vector<int>(m.cornerV.begin() + m.polyStart[p], m.cornerV.begin() + m.polyStart[p + 1]);
}

inline std::string materialOf(const ObjModel& m, int p) {
  return m.polyMaterial[p] < 0 ? std::string("<none>") : m.materialNames[m.polyMaterial[p]];
}

// Unit cube as 6 outward (counter-clockwise seen from outside) quads.
inline const char* kCubeV = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
inline const char* kCubeF = "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";

} // namespace spin::objtest
