// An export draws as the model it came from: models whose material libraries name their textures as modelling
// tools write them (`.\Name`, a space in the name, a `\` folder, several materials) are exported with their
// textures (copyMaterials + writeObj, what the editor's Export and the CLI do), read back and drawn through
// OSMesa: the same pixels as the original, within the golden tolerance, and not a picture of flat colours.

#include "osmesa_context.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/render/renderer.h"

#include <GL/gl.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace spin::render {
namespace {

namespace fs = std::filesystem;
constexpr int kSize = 128;

struct Picture {
  std::vector<std::uint8_t> rgba;
  int red = 0, yellow = 0, blue = 0; // the checker's two colours and the Kd-blue part
};

// Draws the model's texture view from the front, as the editor's texture view does.
Picture drawTextured(const std::string& objPath, std::vector<std::string>* warnings) {
  Picture p;
  ObjModel model;
  TriMesh mesh;
  const Status s = readObj(objPath, model);
  EXPECT_TRUE(s.ok()) << s.message;
  EXPECT_TRUE(buildTriMeshReporting(model, mesh).ok());
  std::string error;
  std::unique_ptr<Renderer> renderer = Renderer::create(&error);
  EXPECT_TRUE(renderer) << error;
  if (!renderer) return p;
  renderer->setMesh(mesh);
  *warnings = renderer->setMaterials(materialsOf(model), faceMaterialsOf(model, mesh));
  OrbitCamera camera;
  camera.azimuth = 0;
  camera.elevation = 0;
  camera.frame({0, 0, 0}, 2.2f);
  DrawOptions o;
  o.surface = Surface::Original;
  o.view = View::Texture;
  renderer->draw(camera, o, {0, 0, kSize, kSize});
  glFinish();
  p.rgba = Renderer::readPixels({0, 0, kSize, kSize});
  for (size_t i = 0; i + 3 < p.rgba.size(); i += 4) {
    const std::uint8_t* q = &p.rgba[i];
    p.red += q[0] > 120 && q[1] < 60 && q[2] < 60;
    p.yellow += q[0] > 120 && q[1] > 100 && q[2] < 60;
    p.blue += q[2] > 120 && q[0] < 80 && q[2] > q[1] + 40;
  }
  return p;
}

// The golden tolerance: channel difference <= 2 on all but 0.5 % of the pixels.
double fractionOff(const Picture& a, const Picture& b) {
  int bad = 0;
  for (size_t p = 0; p + 3 < a.rgba.size() && p + 3 < b.rgba.size(); p += 4) {
    int worst = 0;
    for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(int(a.rgba[p + k]) - int(b.rgba[p + k])));
    bad += worst > 2;
  }
  return static_cast<double>(bad) / (kSize * kSize);
}

struct Variant {
  const char* name;
  const char* mapKd;   // as the MTL writes it ("": the texture's absolute path)
  const char* texture; // where the file is, relative to the model's folder
};

class ExportRoundTrip : public ::testing::TestWithParam<Variant> {};

TEST_P(ExportRoundTrip, TheExportDrawsAsTheOriginal) {
  const Variant v = GetParam();
  std::string error;
  auto context = headless::OsMesaContext::create(kSize, kSize, &error);
  ASSERT_TRUE(context) << error;
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "export_roundtrip" / v.name;
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  const std::string data = SPIN_TEST_DATA_DIR;
  fs::create_directories((dir / v.texture).parent_path());
  fs::copy_file(data + "/two_parts_checker.ppm", dir / v.texture);
  fs::copy_file(data + "/two_parts.obj", dir / "two_parts.obj");
  const std::string mapKd = *v.mapKd ? std::string(v.mapKd) : (dir / v.texture).string(); // "": absolute
  std::ofstream(dir / "two_parts.mtl") << "newmtl checker\nKd 1 1 1\nmap_Kd " << mapKd
                                       << "\n\nnewmtl blue\nKd 0.2 0.35 0.9\n";

  std::vector<std::string> originalWarnings;
  const Picture original = drawTextured((dir / "two_parts.obj").string(), &originalWarnings);
  EXPECT_TRUE(originalWarnings.empty()) << originalWarnings.front();
  ASSERT_GT(original.red, 100) << "the original draws its texture";
  ASSERT_GT(original.blue, 500) << "and its colour";

  // The export: materials and textures beside it, then the OBJ.
  ObjModel model, exported;
  ASSERT_TRUE(readObj((dir / "two_parts.obj").string(), model).ok());
  const std::string out = (dir / "out" / "shape.obj").string();
  std::vector<std::string> warnings;
  const Status copied = copyMaterials(model, out, exported, warnings);
  ASSERT_TRUE(copied.ok()) << copied.message;
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  ASSERT_TRUE(writeObj(out, exported, exported.positions).ok());
  // Only the export's own files, and nothing outside its folder.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "out")) files += e.is_regular_file();
  EXPECT_EQ(files, 3) << "shape.obj, shape.mtl and the one texture";

  std::vector<std::string> exportWarnings;
  const Picture again = drawTextured(out, &exportWarnings);
  EXPECT_TRUE(exportWarnings.empty()) << exportWarnings.front();
  EXPECT_GT(again.red, 100) << "the export draws the texture, not a flat colour";
  EXPECT_LE(fractionOff(original, again), 0.005) << v.name;
}

INSTANTIATE_TEST_SUITE_P(TexturePaths, ExportRoundTrip,
                         ::testing::Values(Variant{"dot_backslash", ".\\checker.ppm", "checker.ppm"},
                                           Variant{"space_in_name", "fuze uv.ppm", "fuze uv.ppm"},
                                           Variant{"backslash_folder", "textures\\checker.ppm", "textures/checker.ppm"},
                                           Variant{"absolute_path_elsewhere", "", "elsewhere/checker.ppm"}),
                         [](const ::testing::TestParamInfo<Variant>& i) { return std::string(i.param.name); });

} // namespace
} // namespace spin::render
