// Picture tests through OSMesa: every view of a small mesh against golden PNGs (tests/render/golden), plus
// checks that would fail on a blank or wrong image. On a mismatch the test writes NAME_actual.png and
// NAME_diff.png next to the build's test folder. Regenerate the goldens with SPIN_UPDATE_GOLDENS=1 (docs/testing.md).

#include "osmesa_context.h"
#include "spin/io/obj_io.h"
#include "spin/mesh/primitives.h"
#include "spin/mesh/stand_in.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/render/renderer.h"
#include "spin/solver/spin_solver.h"

#include <GL/gl.h>
#include <gtest/gtest.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

namespace spin::render {
namespace {

constexpr int kSize = 128;
const std::string kGolden = SPIN_GOLDEN_DIR;
const std::string kOut = std::string(SPIN_TEST_TMP_DIR) + "/render";

// The overlays the editor's tools hand the renderer: the mask tool's tint and the projection tool's ghost.
FaceTint maskTint() {
  FaceTint t;
  t.color[0] = 0.15f, t.color[1] = 0.45f, t.color[2] = 0.95f;
  t.strength = 0.45f;
  return t;
}
TranslucentSurface ghostOfTheTarget() {
  TranslucentSurface g;
  g.surface = Surface::Target;
  g.color[0] = 0.45f, g.color[1] = 0.95f, g.color[2] = 0.75f;
  g.alpha = 0.35f;
  return g;
}

struct Image {
  int w = 0, h = 0;
  std::vector<std::uint8_t> rgba;
  const std::uint8_t* at(int x, int y) const { return &rgba[(static_cast<size_t>(y) * w + x) * 4]; }
};

class RenderTest : public ::testing::Test {
protected:
  void SetUp() override {
    std::filesystem::create_directories(kOut);
    std::string error;
    context_ = headless::OsMesaContext::create(kSize, kSize, &error);
    ASSERT_TRUE(context_) << error;
    renderer_ = Renderer::create(&error);
    ASSERT_TRUE(renderer_) << error;
    ASSERT_TRUE(buildTriMesh(uvSphere(24, 12), mesh_).ok());
    renderer_->setMesh(mesh_);
    camera_.frame({0, 0, 0}, 1.0f);
  }

  Image draw(const DrawOptions& o) {
    renderer_->draw(camera_, o, {0, 0, kSize, kSize});
    glFinish();
    EXPECT_EQ(glGetError(), static_cast<GLenum>(GL_NO_ERROR));
    return {kSize, kSize, Renderer::readPixels({0, 0, kSize, kSize})};
  }

  // Golden comparison: channel difference <= 2 on all but 0.5 % of the pixels.
  void compareWithGolden(const std::string& name, const Image& img) {
    const std::string golden = kGolden + "/" + name + ".png";
    if (std::getenv("SPIN_UPDATE_GOLDENS")) {
      // A new golden is checked on its own before it is kept: a blank or nearly uniform picture (a lost context, a
      // shader that draws nothing) must not become the reference every later run agrees with.
      std::set<std::uint32_t> colours;
      int differ = 0;
      const std::uint8_t* corner = img.rgba.data();
      for (size_t p = 0; p < img.rgba.size() / 4; ++p) {
        const std::uint8_t* q = &img.rgba[4 * p];
        colours.insert(q[0] | q[1] << 8 | q[2] << 16);
        differ += std::abs(q[0] - corner[0]) + std::abs(q[1] - corner[1]) + std::abs(q[2] - corner[2]) > 24;
      }
      ASSERT_GE(colours.size(), 16u) << name << ": nearly uniform, not kept as a golden";
      ASSERT_GT(differ, img.w * img.h / 50) << name << ": under 2 % of the pixels differ from the background";
      std::printf("  %s: golden rewritten (%zu colours, %d pixels off the background)\n", name.c_str(), colours.size(),
                  differ);
      ASSERT_TRUE(writePng(golden, img.w, img.h, img.rgba).ok());
      std::ofstream(kGolden + "/MESA_VERSION.txt") << reinterpret_cast<const char*>(glGetString(GL_VERSION)) << "\n";
      return;
    }
    int w = 0, h = 0, c = 0;
    stbi_uc* g = stbi_load(golden.c_str(), &w, &h, &c, 4);
    ASSERT_TRUE(g) << "missing golden " << golden << " (SPIN_UPDATE_GOLDENS=1 makes it)";
    ASSERT_EQ(w, img.w);
    ASSERT_EQ(h, img.h);
    std::vector<std::uint8_t> diff(img.rgba.size(), 255);
    int bad = 0;
    for (size_t p = 0; p < img.rgba.size() / 4; ++p) {
      int worst = 0;
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(int(img.rgba[4 * p + k]) - int(g[4 * p + k])));
      if (worst > 2) ++bad;
      for (int k = 0; k < 3; ++k) diff[4 * p + k] = static_cast<std::uint8_t>(std::min(255, worst * 8));
    }
    stbi_image_free(g);
    const double fraction = static_cast<double>(bad) / (img.w * img.h);
    if (fraction > 0.005) {
      EXPECT_TRUE(writePng(kOut + "/" + name + "_actual.png", img.w, img.h, img.rgba).ok());
      EXPECT_TRUE(writePng(kOut + "/" + name + "_diff.png", img.w, img.h, diff).ok());
    }
    EXPECT_LE(fraction, 0.005) << name << ": " << bad << " pixels differ; see " << kOut << "/" << name
                               << "_actual.png and _diff.png (Mesa " << glGetString(GL_VERSION) << ")";
  }

  // Not a blank picture: the mesh covers a good part of the frame and shows many colours.
  static void expectContent(const Image& img, const DrawOptions& o, const std::string& name) {
    int covered = 0;
    std::set<int> colours;
    const int bg[3] = {int(std::lround(o.background[0] * 255)), int(std::lround(o.background[1] * 255)),
                       int(std::lround(o.background[2] * 255))};
    for (int y = 0; y < img.h; ++y)
      for (int x = 0; x < img.w; ++x) {
        const std::uint8_t* p = img.at(x, y);
        if (std::abs(p[0] - bg[0]) + std::abs(p[1] - bg[1]) + std::abs(p[2] - bg[2]) > 6) ++covered;
        colours.insert((p[0] >> 3) << 10 | (p[1] >> 3) << 5 | (p[2] >> 3));
      }
    EXPECT_GT(covered, img.w * img.h / 4) << name;
    EXPECT_LT(covered, img.w * img.h * 9 / 10) << name;
    EXPECT_GT(colours.size(), 20u) << name;
  }

  static int countPixels(const Image& img, const std::function<bool(const std::uint8_t*)>& pred) {
    int n = 0;
    for (int y = 0; y < img.h; ++y)
      for (int x = 0; x < img.w; ++x) n += pred(img.at(x, y));
    return n;
  }

  // tests/data/two_parts.obj (a checker-textured sphere and a Kd-blue one) drawn with its materials, framed
  // from the front.
  void showTwoParts(ObjModel& model, TriMesh& parts) {
    ASSERT_TRUE(readObj(std::string(SPIN_TEST_DATA_DIR) + "/two_parts.obj", model).ok());
    ASSERT_TRUE(buildTriMeshReporting(model, parts).ok());
    renderer_->setMesh(parts);
    EXPECT_TRUE(renderer_->setMaterials(materialsOf(model), faceMaterialsOf(model, parts)).empty());
    camera_.azimuth = 0;
    camera_.elevation = 0;
    camera_.frame({0, 0, 0}, 2.2f);
  }

  std::unique_ptr<headless::OsMesaContext> context_;
  std::unique_ptr<Renderer> renderer_;
  TriMesh mesh_;
  OrbitCamera camera_;
};

TEST_F(RenderTest, EveryViewMatchesItsGolden) {
  // A rho that is positive on the northern half and negative on the southern one, and a fake quality field.
  Eigen::VectorXd rho(mesh_.nFaces()), q(mesh_.nFaces());
  for (int f = 0; f < mesh_.nFaces(); ++f) {
    const double y = (mesh_.V(mesh_.F(f, 0), 2) + mesh_.V(mesh_.F(f, 1), 2) + mesh_.V(mesh_.F(f, 2), 2)) / 3;
    rho[f] = 2.0 * y;
    q[f] = 1.0 + 0.5 * std::abs(y);
  }
  renderer_->setRho(rho);
  renderer_->setQuality(q, 1.2, 1.5);
  for (View v : {View::Texture, View::Checker, View::Grid, View::Rho, View::QuasiConformal, View::Smooth, View::Flat})
    for (bool wire : {false, true}) {
      DrawOptions o;
      o.view = v;
      o.wireframe = wire;
      o.surface = Surface::Original;
      const std::string name = std::string(viewName(v)) + (wire ? "_wire" : "");
      const Image img = draw(o);
      expectContent(img, o, name);
      compareWithGolden(name, img);
    }
}

TEST_F(RenderTest, ViewsShowWhatTheyClaim) {
  Eigen::VectorXd rho(mesh_.nFaces());
  for (int f = 0; f < mesh_.nFaces(); ++f) rho[f] = mesh_.V(mesh_.F(f, 0), 1) > 0 ? 1.0 : -1.0;
  renderer_->setRho(rho);
  DrawOptions o;
  o.surface = Surface::Original;
  o.colorBar = false;
  o.view = View::Rho;
  const Image img = draw(o);
  // Positive rho is green (g > r, b), negative purple (r, b > g): both halves are on screen.
  const int green = countPixels(img, [](const std::uint8_t* p) { return p[1] > p[0] + 30 && p[1] > p[2] + 30; });
  const int purple = countPixels(img, [](const std::uint8_t* p) { return p[0] > p[1] + 30 && p[2] > p[1] + 30; });
  EXPECT_GT(green, 500);
  EXPECT_GT(purple, 500);
  // The checker has two colours in about equal parts; smooth shading has neither.
  o.view = View::Checker;
  const Image checker = draw(o);
  const int orange = countPixels(checker, [](const std::uint8_t* p) { return p[0] > p[2] + 60; });
  const int light = countPixels(checker, [](const std::uint8_t* p) { return p[0] > 150 && p[2] > 120; });
  EXPECT_GT(orange, 1500);
  EXPECT_GT(light, 1500);
  o.view = View::Smooth;
  EXPECT_LT(countPixels(draw(o), [](const std::uint8_t* p) { return p[0] > p[2] + 60; }), 10);
  // A transparent background has alpha 0 outside the mesh.
  o.transparentBackground = true;
  const Image t = draw(o);
  EXPECT_EQ(t.at(0, 0)[3], 0);
  EXPECT_EQ(t.at(kSize / 2, kSize / 2)[3], 255);
}

TEST_F(RenderTest, TextureIsSampledWithTheImageOriginAtTheBottom) {
  // Top half red, bottom half blue: v = 0 (the south pole, below the camera) must come out blue.
  std::vector<std::uint8_t> px(64 * 64 * 4, 255);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      std::uint8_t* p = &px[(y * 64 + x) * 4];
      p[0] = y < 32 ? 230 : 20;
      p[1] = 20;
      p[2] = y < 32 ? 20 : 230;
    }
  const std::string path = kOut + "/halves.png";
  ASSERT_TRUE(writePng(path, 64, 64, px).ok());
  ASSERT_TRUE(renderer_->setTexture(path).ok());
  EXPECT_FALSE(renderer_->setTexture(kOut + "/missing.png").ok()); // keeps the previous texture
  EXPECT_TRUE(renderer_->hasTexture());
  // The UV sphere's poles are on Z. Seen from +X (azimuth 90, elevation 0, +Y up), +Z is on the left: the
  // north pole (v = 1, the image's top, red) must be left and the south pole (v = 0, blue) right.
  camera_.elevation = 0;
  camera_.azimuth = 90;
  DrawOptions o;
  o.surface = Surface::Original;
  o.view = View::Texture;
  const Image img = draw(o);
  auto redness = [&](int x) {
    const std::uint8_t* p = img.at(x, kSize / 2);
    return int(p[0]) - int(p[2]);
  };
  EXPECT_GT(redness(kSize / 4), 50);      // left: north, red
  EXPECT_LT(redness(3 * kSize / 4), -50); // right: south, blue
}

// The brush ring (a circle on the surface): drawn where the original surface is its radius from the centre, on the
// deformed surface too (measured on the original), nowhere when the radius is 0; matches its golden.
TEST_F(RenderTest, BrushRingSitsOnTheSurface) {
  DrawOptions o;
  o.view = View::Smooth;
  o.surface = Surface::Original;
  const Image plain = draw(o);
  // The centre: the sphere point facing the camera.
  const glm::vec3 toEye = glm::normalize(camera_.eye() - camera_.target);
  SurfaceCircle circle;
  circle.radius = 0.5f;
  for (int k = 0; k < 3; ++k) circle.center[k] = toEye[k];
  circle.color[0] = 0.1f, circle.color[1] = 0.9f, circle.color[2] = 0.2f;
  o.circles = {circle};
  const Image ring = draw(o);
  const auto green = [](const std::uint8_t* p) { return p[1] > p[0] + 60 && p[1] > p[2] + 60; };
  EXPECT_EQ(countPixels(plain, green), 0);
  const int ringPixels = countPixels(ring, green);
  EXPECT_GT(ringPixels, 100); // a closed curve about 2 pixels wide around the centre
  // Green only near the expected circle: chord 0.5 on the unit sphere facing the camera projects to a circle.
  int inside = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const double r = std::hypot(x + 0.5 - kSize / 2.0, y + 0.5 - kSize / 2.0);
      inside += green(ring.at(x, y)) && r < kSize * 0.1;
    }
  EXPECT_EQ(inside, 0); // the middle is tinted, not ringed
  compareWithGolden("brush_ring", ring);
  // The same ring on a moved surface: still drawn (it follows the original coordinates).
  Eigen::MatrixX3d moved = mesh_.V * 0.9;
  renderer_->updatePositions(Surface::Deformed, moved);
  o.surface = Surface::Deformed;
  EXPECT_GT(countPixels(draw(o), green), ringPixels / 2);
  o.circles[0].radius = 0;
  EXPECT_EQ(countPixels(draw(o), green), 0);
}

TEST_F(RenderTest, NewPositionsMoveTheSurface) {
  DrawOptions o;
  o.view = View::Smooth;
  o.surface = Surface::Deformed;
  const Image before = draw(o);
  Eigen::MatrixX3d squashed = mesh_.V;
  squashed.col(1) *= 0.3; // flatten along the view's up axis
  renderer_->updatePositions(Surface::Deformed, squashed);
  const Image after = draw(o);
  auto covered = [&](const Image& img) { return countPixels(img, [](const std::uint8_t* p) { return p[0] > 80; }); };
  EXPECT_LT(covered(after), covered(before) * 0.6);
  o.surface = Surface::Original; // the original surface is untouched
  EXPECT_EQ(draw(o).rgba, before.rgba);
}

// The mask: a blue tint on the masked faces only (here the half x > 0, which the camera sees on its right),
// nothing without a mask or with the tint off; matches its golden.
TEST_F(RenderTest, TheMaskTintsTheMaskedFacesOnly) {
  camera_.azimuth = 0;
  camera_.elevation = 0; // looking down -Z: +X is right
  DrawOptions o;
  o.view = View::Smooth;
  o.surface = Surface::Original;
  o.faceTint = maskTint();
  const Image plain = draw(o);
  Eigen::VectorXd mask(mesh_.nFaces());
  for (int f = 0; f < mesh_.nFaces(); ++f)
    mask[f] = mesh_.V(mesh_.F(f, 0), 0) + mesh_.V(mesh_.F(f, 1), 0) + mesh_.V(mesh_.F(f, 2), 0) > 0 ? 1.0 : 0.0;
  renderer_->setFaceTint(mask);
  const Image tinted = draw(o);
  const auto blue = [](const std::uint8_t* p) { return p[2] > p[0] + 40; };
  int left = 0, right = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      if (blue(tinted.at(x, y))) (x < kSize / 2 - 4 ? left : right) += 1;
  EXPECT_EQ(countPixels(plain, blue), 0);
  EXPECT_GT(right, kSize * kSize / 8);
  EXPECT_EQ(left, 0);
  compareWithGolden("mask", tinted);
  o.faceTint.strength = 0;
  EXPECT_EQ(draw(o).rgba, plain.rgba);
  o.faceTint = maskTint();
  renderer_->setFaceTint(Eigen::VectorXd());
  EXPECT_EQ(draw(o).rgba, plain.rgba);
}

// The ghost: a target surface drawn translucent over the surface, seen where it sticks out (here a copy moved
// right), and only when asked for and when a target was uploaded.
TEST_F(RenderTest, TheGhostShowsTheTargetOverTheSurface) {
  camera_.azimuth = 0;
  camera_.elevation = 0;
  DrawOptions o;
  o.view = View::Smooth;
  o.surface = Surface::Deformed;
  const Image plain = draw(o);
  o.translucent = {ghostOfTheTarget()};
  EXPECT_EQ(draw(o).rgba, plain.rgba); // no target yet
  Eigen::MatrixX3d moved = mesh_.V;
  moved.col(0).array() += 0.6;
  renderer_->updatePositions(Surface::Target, moved);
  const Image ghost = draw(o);
  const auto background = [&](const std::uint8_t* p) { return std::abs(int(p[0]) - int(plain.at(2, 2)[0])) <= 2; };
  // Right of the sphere (x > 0.5 of the view's half-width) the background becomes the ghost's colour.
  int changed = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) changed += background(plain.at(x, y)) && !background(ghost.at(x, y));
  EXPECT_GT(changed, 200);
  compareWithGolden("ghost", ghost);
  o.translucent.clear();
  EXPECT_EQ(draw(o).rgba, plain.rgba);
}

// Every material drawn with its own map: tests/data/two_parts.obj is a checker-textured sphere (red and yellow
// squares, a PPM) and a sphere whose material has only Kd (blue). The left half of the picture has red and
// yellow and no blue, the right half blue and neither; without the texture file the textured sphere falls back to
// the checker (a warning), the blue one stays blue.
TEST_F(RenderTest, EachMaterialIsDrawnWithItsOwnTextureOrColour) {
  ObjModel model;
  TriMesh parts;
  ASSERT_NO_FATAL_FAILURE(showTwoParts(model, parts));
  DrawOptions o;
  o.surface = Surface::Original;
  o.view = View::Texture;
  const Image img = draw(o);
  auto count = [&](int x0, int x1, auto&& is) {
    int n = 0;
    for (int y = 0; y < kSize; ++y)
      for (int x = x0; x < x1; ++x) n += is(img.at(x, y));
    return n;
  };
  const auto red = [](const std::uint8_t* p) { return p[0] > 120 && p[1] < 60 && p[2] < 60; };
  const auto yellow = [](const std::uint8_t* p) { return p[0] > 120 && p[1] > 100 && p[2] < 60; };
  const auto blue = [](const std::uint8_t* p) { return p[2] > 120 && p[0] < 80 && p[2] > p[1] + 40; };
  EXPECT_GT(count(0, kSize / 2, red), 100);
  EXPECT_GT(count(0, kSize / 2, yellow), 100);
  EXPECT_EQ(count(0, kSize / 2, blue), 0);
  EXPECT_GT(count(kSize / 2, kSize, blue), 500);
  EXPECT_EQ(count(kSize / 2, kSize, red) + count(kSize / 2, kSize, yellow), 0);
  compareWithGolden("two_materials", img);

  // A texture that cannot be read: a warning, and the checker on its faces (no red, no yellow).
  std::vector<MaterialDraw> missing = materialsOf(model);
  missing[0].texturePath = kOut + "/nothing_here.png";
  EXPECT_EQ(renderer_->setMaterials(missing, faceMaterialsOf(model, parts)).size(), 1u);
  const Image fallback = draw(o);
  int redLeft = 0, blueRight = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize / 2; ++x)
      redLeft += red(fallback.at(x, y)), blueRight += blue(fallback.at(x + kSize / 2, y));
  EXPECT_EQ(redLeft, 0);
  EXPECT_GT(blueRight, 500);
}

// Many materials that name one texture (an OBJ with a usemtl per face): the file is read and uploaded once and
// drawn as one range, and the picture is that of one material; a missing file is one warning.
TEST_F(RenderTest, MaterialsThatShareATextureShareItsUploadAndItsRange) {
  ObjModel model;
  TriMesh parts;
  ASSERT_NO_FATAL_FAILURE(showTwoParts(model, parts));
  DrawOptions o;
  o.surface = Surface::Original;
  o.view = View::Texture;
  const Image one = draw(o);
  EXPECT_EQ(renderer_->materialTextureCount(), 1);
  // Every face of the checker sphere its own material (all the same texture), the blue sphere's faces theirs.
  const std::vector<MaterialDraw> base = materialsOf(model);
  const std::vector<int> faceMaterial = faceMaterialsOf(model, parts);
  std::vector<MaterialDraw> many;
  std::vector<int> perFace(faceMaterial.size());
  for (size_t f = 0; f < faceMaterial.size(); ++f) {
    perFace[f] = static_cast<int>(many.size());
    many.push_back(base[faceMaterial[f]]);
  }
  EXPECT_TRUE(renderer_->setMaterials(many, perFace).empty());
  EXPECT_EQ(renderer_->materialTextureCount(), 1);
  EXPECT_EQ(renderer_->materialRangeCount(), 2); // the texture and the blue
  const Image shared = draw(o);
  EXPECT_EQ(shared.rgba, one.rgba);
  for (MaterialDraw& m : many)
    if (!m.texturePath.empty()) m.texturePath = kOut + "/nothing_here.png";
  EXPECT_EQ(renderer_->setMaterials(many, perFace).size(), 1u);
}

// The stand-in: drawn instead of the mesh where asked, the same surface coarser. The checker view of
// a 1056-face two-material model and of its 264-face stand-in differ in few pixels; each material keeps its
// texture or colour; new positions and rho reach the stand-in at once and the mesh at its next own draw, which
// is then the picture a renderer without a stand-in draws.
TEST_F(RenderTest, TheStandInDrawsTheSameSurfaceCoarserAndTheMeshCatchesUp) {
  ObjModel model;
  TriMesh parts;
  ASSERT_NO_FATAL_FAILURE(showTwoParts(model, parts));
  auto standIn = std::make_shared<StandIn>();
  const std::vector<int> faceMaterial = faceMaterialsOf(model, parts);
  ASSERT_TRUE(buildStandIn(parts, parts.nFaces() / 4, *standIn, CancelToken(), &faceMaterial).ok());
  DrawOptions o;
  o.surface = Surface::Deformed;
  o.view = View::Texture;
  const Image full = draw(o);
  o.standIn = true;
  EXPECT_EQ(draw(o).rgba, full.rgba); // no stand-in yet: the mesh
  renderer_->setStandIn(standIn);
  ASSERT_TRUE(renderer_->hasStandIn());
  EXPECT_EQ(renderer_->drawnFaces(true), standIn->nFaces());
  EXPECT_EQ(renderer_->drawnFaces(false), parts.nFaces());
  const Image coarse = draw(o);
  const auto covered = [&](const Image& img) {
    return countPixels(img, [&](const std::uint8_t* p) { return std::abs(p[0] - img.at(1, 1)[0]) > 6; });
  };
  EXPECT_GT(covered(full), kSize * kSize / 8);
  EXPECT_NEAR(covered(coarse), covered(full), covered(full) * 0.05); // the same surface, a little inside it
  if (std::getenv("SPIN_KEEP_PICTURES")) {
    EXPECT_TRUE(writePng(kOut + "/stand_in_full.png", kSize, kSize, full.rgba).ok());
    EXPECT_TRUE(writePng(kOut + "/stand_in_coarse.png", kSize, kSize, coarse.rgba).ok());
  }
  const auto blue = [](const std::uint8_t* p) { return p[2] > 120 && p[0] < 80 && p[2] > p[1] + 40; };
  const auto red = [](const std::uint8_t* p) { return p[0] > 120 && p[1] < 60 && p[2] < 60; };
  int differ = 0, blueRight = 0, redLeft = 0, blueLeft = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const std::uint8_t *a = full.at(x, y), *b = coarse.at(x, y);
      differ += std::abs(a[0] - b[0]) + std::abs(a[1] - b[1]) + std::abs(a[2] - b[2]) > 60;
      (x < kSize / 2 ? redLeft : blueRight) += x < kSize / 2 ? red(b) : blue(b);
      if (x < kSize / 2) blueLeft += blue(b);
    }
  std::printf("stand-in of %d faces for %d: %d of %d pixels differ\n", standIn->nFaces(), parts.nFaces(), differ,
              kSize * kSize);
  EXPECT_LT(differ, kSize * kSize / 10); // checker squares' edges move a little on the coarser surface
  EXPECT_GT(differ, 0);                  // and it is a coarser surface
  EXPECT_GT(redLeft, 100);
  EXPECT_GT(blueRight, 500);
  EXPECT_EQ(blueLeft, 0);

  // New positions and rho: the stand-in shows them at once; the mesh's next draw is the reference's picture.
  Eigen::MatrixX3d squashed = parts.V;
  squashed.col(1) *= 0.3;
  Eigen::VectorXd rho(parts.nFaces());
  for (int f = 0; f < parts.nFaces(); ++f) rho[f] = parts.V(parts.F(f, 0), 0);
  renderer_->updatePositions(Surface::Deformed, squashed);
  renderer_->setRho(rho);
  o.view = View::Rho;
  const auto lit = [](const std::uint8_t* p) { return p[0] > 80 || p[2] > 80; };
  const Image coarseMoved = draw(o);
  EXPECT_LT(countPixels(coarseMoved, lit), countPixels(coarse, lit) * 0.6);
  o.standIn = false;
  const Image fullMoved = draw(o);
  std::string error;
  std::unique_ptr<Renderer> reference = Renderer::create(&error);
  ASSERT_TRUE(reference) << error;
  reference->setMesh(parts);
  reference->updatePositions(Surface::Deformed, squashed);
  reference->setRho(rho);
  reference->draw(camera_, o, {0, 0, kSize, kSize});
  glFinish();
  EXPECT_EQ(Renderer::readPixels({0, 0, kSize, kSize}), fullMoved.rgba);

  // The same for the mask, the quality, a target (the ghost) and the original surface, after stand-in frames of
  // each: every surface and scalar the mesh waited for is the reference's.
  Eigen::VectorXd mask(parts.nFaces()), quality(parts.nFaces());
  for (int f = 0; f < parts.nFaces(); ++f)
    mask[f] = parts.V(parts.F(f, 0), 1) > 0 ? 1.0 : 0.0, quality[f] = 1.0 + 0.5 * std::abs(parts.V(parts.F(f, 0), 2));
  Eigen::MatrixX3d target = parts.V, lifted = parts.V;
  target.col(0).array() += 0.3;
  lifted.col(1).array() += 0.2;
  for (Renderer* r : {renderer_.get(), reference.get()}) {
    r->setFaceTint(mask);
    r->setQuality(quality, 0, 0);
    r->updatePositions(Surface::Target, target);
    r->updatePositions(Surface::Original, lifted);
  }
  o.view = View::QuasiConformal;
  o.faceTint = maskTint();
  o.translucent = {ghostOfTheTarget()};
  for (Surface surface : {Surface::Deformed, Surface::Original}) {
    o.surface = surface;
    o.standIn = true;
    draw(o);
    o.standIn = false;
    const Image caughtUp = draw(o);
    reference->draw(camera_, o, {0, 0, kSize, kSize});
    glFinish();
    EXPECT_EQ(Renderer::readPixels({0, 0, kSize, kSize}), caughtUp.rgba) << static_cast<int>(surface);
  }
  o.translucent.clear();

  // A stand-in of another mesh is refused; a new mesh drops the stand-in.
  renderer_->setStandIn(nullptr);
  EXPECT_FALSE(renderer_->hasStandIn());
  auto other = std::make_shared<StandIn>();
  ASSERT_TRUE(buildStandIn(mesh_, mesh_.nFaces() / 4, *other).ok());
  renderer_->setStandIn(other);
  EXPECT_FALSE(renderer_->hasStandIn());
  renderer_->setStandIn(standIn);
  EXPECT_TRUE(renderer_->hasStandIn());
  renderer_->setMesh(mesh_);
  EXPECT_FALSE(renderer_->hasStandIn());
}

// Lines over a surface: a red ring around the sphere's equator, seen from above the equator, is full red where
// it passes in front of the sphere and faint where the sphere hides it; no lines, no change.
TEST_F(RenderTest, LinesAreDepthTestedAndFaintWhereHidden) {
  camera_.azimuth = 0;
  camera_.elevation = 35;
  DrawOptions o;
  o.view = View::Smooth;
  const Image plain = draw(o);
  auto ring = std::make_shared<LineSet>();
  ring->width = 3.0f;
  const float red[4] = {0.95f, 0.1f, 0.1f, 1.0f};
  const int n = 96;
  for (int i = 0; i < n; ++i) {
    const double t0 = 2 * M_PI * i / n, t1 = 2 * M_PI * (i + 1) / n;
    const float a[3] = {static_cast<float>(1.01 * std::cos(t0)), 0.0f, static_cast<float>(1.01 * std::sin(t0))};
    const float b[3] = {static_cast<float>(1.01 * std::cos(t1)), 0.0f, static_cast<float>(1.01 * std::sin(t1))};
    ring->add(a, b, red);
  }
  o.lines = ring;
  const Image lined = draw(o);
  // Columns through the middle: the ring crosses twice, once in front (lower on screen, the camera looks down)
  // and once behind the sphere (higher). Count strongly red and faintly red (reddish, not saturated) pixels.
  int strong = 0, faint = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = kSize / 2 - 10; x < kSize / 2 + 10; ++x) {
      const std::uint8_t *p = lined.at(x, y), *q = plain.at(x, y);
      const int redder = (int(p[0]) - int(p[1])) - (int(q[0]) - int(q[1]));
      if (redder > 150)
        ++strong;
      else if (redder > 20)
        ++faint;
    }
  EXPECT_GT(strong, 40); // 20 columns, a line 3 pixels wide in front
  EXPECT_GT(faint, 40);  // and behind
  compareWithGolden("lines", lined);
  // The same set drawn again is the same picture (uploaded once); a null set draws nothing.
  EXPECT_EQ(draw(o).rgba, lined.rgba);
  o.lines.reset();
  EXPECT_EQ(draw(o).rgba, plain.rgba);
  // Hidden parts can be left out.
  auto visibleOnly = std::make_shared<LineSet>(*ring);
  visibleOnly->hiddenAlpha = 0;
  o.lines = visibleOnly;
  const Image front = draw(o);
  int faintLeft = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = kSize / 2 - 10; x < kSize / 2 + 10; ++x) {
      const int redder =
          (int(front.at(x, y)[0]) - int(front.at(x, y)[1])) - (int(plain.at(x, y)[0]) - int(plain.at(x, y)[1]));
      faintLeft += redder > 20 && redder <= 150;
    }
  EXPECT_LT(faintLeft, faint / 4); // only antialiasing-free edges of the front line remain
}

} // namespace
} // namespace spin::render
