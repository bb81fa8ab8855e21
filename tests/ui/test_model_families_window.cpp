// A user's own models in a real window under Xvfb, one scripted run per family: textures named `.\Name` and
// with a space, many tiny open parts, and the demo at 100 and at 0.01 times its size. Each opens, takes a stroke
// of the default brush, solves without exploding (Q_max below 3: it was 10^5 on the coarse open parts before; 1.51
// here on 5-face boxes, 1.0x on the others) and exports with its textures beside it.
// Skipped where xvfb-run is missing.

#include "window_test_util.h"

#include "spin/io/obj_io.h"

#include <gtest/gtest.h>
#include <stb_image.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
const std::string kDir = std::string(SPIN_TEST_TMP_DIR) + "/model_families";
const std::string kData = std::string(SPIN_SOURCE_DIR) + "/tests/data";
const std::string kDemo = std::string(SPIN_SOURCE_DIR) + "/assets/demo";

using spin::test::readText;

// The two-part model with its checker texture named as `mapKd` says, the file at `texture`.
void twoPartsWithTexture(const fs::path& dir, const std::string& mapKd, const std::string& texture) {
  fs::create_directories(dir);
  fs::copy_file(kData + "/two_parts_checker.ppm", dir / texture, fs::copy_options::overwrite_existing);
  fs::copy_file(kData + "/two_parts.obj", dir / "model.obj", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "two_parts.mtl") << "newmtl checker\nKd 1 1 1\nmap_Kd " << mapKd
                                       << "\n\nnewmtl blue\nKd 0.2 0.35 0.9\n";
}

// 48 lidless boxes of 5 faces each (a low-poly house's small open parts), textured, in a 8 x 6 grid.
void tinyOpenParts(const fs::path& dir) {
  fs::create_directories(dir);
  fs::copy_file(kData + "/two_parts_checker.ppm", dir / "checker.ppm", fs::copy_options::overwrite_existing);
  std::ofstream(dir / "boxes.mtl") << "newmtl checker\nKd 1 1 1\nmap_Kd checker.ppm\n";
  std::ofstream obj(dir / "model.obj");
  obj << "mtllib boxes.mtl\nusemtl checker\n";
  int base = 0;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 6; ++j) {
      const double x = 0.12 * i, y = 0.12 * j, s = 0.1;
      for (int k = 0; k < 8; ++k)
        obj << "v " << x + s * (k & 1) << " " << y + s * ((k >> 1) & 1) << " " << s * ((k >> 2) & 1) << "\n";
      obj << "vt " << i / 8.0 << " " << j / 6.0 << "\nvt " << (i + 1) / 8.0 << " " << j / 6.0 << "\nvt "
          << (i + 1) / 8.0 << " " << (j + 1) / 6.0 << "\nvt " << i / 8.0 << " " << (j + 1) / 6.0 << "\n";
      // Bottom and four sides, outward; the top (z = s) is open.
      const int faces[5][4] = {{0, 2, 3, 1}, {0, 1, 5, 4}, {1, 3, 7, 5}, {3, 2, 6, 7}, {2, 0, 4, 6}};
      const int t = 4 * (i * 6 + j);
      for (const auto& f : faces) {
        obj << "f";
        for (int c = 0; c < 4; ++c) obj << " " << base + f[c] + 1 << "/" << t + c + 1;
        obj << "\n";
      }
      base += 8;
    }
}

// The demo scaled: positions times `scale`, its material and texture copied beside it.
void scaledDemo(const fs::path& dir, double scale) {
  fs::create_directories(dir);
  spin::ObjModel demo, beside;
  ASSERT_TRUE(spin::readObj(kDemo + "/demo.obj", demo).ok());
  std::vector<std::string> warnings;
  ASSERT_TRUE(spin::copyMaterials(demo, (dir / "model.obj").string(), beside, warnings).ok());
  std::vector<Eigen::Vector3d> positions = beside.positions;
  for (Eigen::Vector3d& p : positions) p *= scale;
  ASSERT_TRUE(spin::writeObj((dir / "model.obj").string(), beside, positions).ok());
}

struct Family {
  const char* name;
  void (*make)(const fs::path&);
  const char* stroke; // a polyline near the surface, in the model's coordinates (snapped onto it)
};

class ModelFamilies : public spin::test::WindowTest, public ::testing::WithParamInterface<Family> {};

TEST_P(ModelFamilies, OpensPaintsSolvesAndExportsWithItsTextures) {
  const Family f = GetParam();
  const fs::path dir = fs::path(kDir) / f.name;
  fs::remove_all(dir);
  ASSERT_NO_FATAL_FAILURE(f.make(dir));
  fs::create_directories(dir / "out");
  // The default brush (a tenth of the model's radius, strength 0.5 x R) along a path over the front.
  const std::string script = (dir / "run.txt").string();
  std::ofstream(script) << "open model.obj\nexpect solvable == 1\nview texture\nframe\n"
                        << "screenshot before.png 500x350\n"
                        << "brush enabled on\nstroke surface " << f.stroke << "\nwait\n"
                        << "expect rho-nonzero > 0\nexpect solved == 1\nexpect converged == 1\nexpect qmax < 3\n"
                        << "screenshot after.png 500x350\nexport out/model.obj\n";
  const int rc =
      spin::test::runInXvfb("cd '" + dir.string() + "' && env LIBGL_ALWAYS_SOFTWARE=1 " + std::string(SPIN_EDITOR) +
                                " --no-recent --no-autosave --size 1000x700 --script '" + script + "'",
                            script + ".log");
  ASSERT_EQ(rc, 0) << readText(script + ".log");
  // The export: every textured material's image beside it, the file the loader finds.
  spin::ObjModel out;
  ASSERT_TRUE(spin::readObj((dir / "out/model.obj").string(), out).ok());
  int textured = 0;
  for (size_t m = 0; m < out.diffuseTextures.size(); ++m) {
    if (out.diffuseTextureNames[m].empty()) continue;
    ++textured;
    EXPECT_EQ(fs::path(out.diffuseTextures[m]).parent_path(), dir / "out") << out.diffuseTextureNames[m];
    int w = 0, h = 0, c = 0;
    EXPECT_TRUE(stbi_info(out.diffuseTextures[m].c_str(), &w, &h, &c)) << out.diffuseTextures[m];
  }
  EXPECT_GE(textured, 1);
  EXPECT_TRUE(out.warnings.empty()) << out.warnings.front();
}

INSTANTIATE_TEST_SUITE_P(
    Window, ModelFamilies,
    ::testing::Values(
        Family{"dot_backslash_texture",
               [](const fs::path& d) { twoPartsWithTexture(d, ".\\checker.ppm", "checker.ppm"); },
               "-1.6 0.3 0.9 -1.2 0 1 -0.8 -0.3 0.9"},
        Family{"space_in_texture_name", [](const fs::path& d) { twoPartsWithTexture(d, "fuze uv.ppm", "fuze uv.ppm"); },
               "-1.6 0.3 0.9 -1.2 0 1 -0.8 -0.3 0.9"},
        Family{"many_tiny_open_parts", tinyOpenParts, "0.3 0.3 0.05 0.5 0.35 0.05 0.7 0.4 0.05"},
        Family{"demo_100_units", [](const fs::path& d) { scaledDemo(d, 100.0); }, "0 10 100 60 0 80"},
        Family{"demo_hundredth", [](const fs::path& d) { scaledDemo(d, 0.01); }, "0 0.001 0.01 0.006 0 0.008"}),
    [](const ::testing::TestParamInfo<Family>& i) { return std::string(i.param.name); });

} // namespace
