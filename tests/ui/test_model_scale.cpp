// Sizes are the model's: the brush's defaults and settings are relative to the mesh's bounding radius R, so the
// same stroke on the same model at any scale gives the same surface, up to that scale.

#include "script.h"
#include "tools/brush_tool.h"
#include "ui_test_util.h"

#include "spin/io/obj_io.h"
#include "spin/mesh/primitives.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace spin::app {
namespace {

using namespace spin::app::testing;

struct Painted {
  Eigen::VectorXd rho;       // x scale
  Eigen::MatrixX3d deformed; // / scale
  double brushRadius = 0;    // / scale
};

Painted paintAtScale(double scale, const std::string& brushLine) {
  const std::string dir = tmpDir("model_scale_" + std::to_string(static_cast<long long>(scale * 1000)));
  ObjModel model = texturedSphere(12);
  std::vector<Eigen::Vector3d> positions = model.positions;
  for (Eigen::Vector3d& p : positions) p *= scale;
  EXPECT_TRUE(writeObj(dir + "/model.obj", model, positions).ok());
  Editor editor(testSettings());
  // A stroke over the top, in the model's own coordinates (so scaled with it), the default brush unless told.
  auto at = [scale](double x, double y, double z) {
    return std::to_string(x * scale) + " " + std::to_string(y * scale) + " " + std::to_string(z * scale) + " ";
  };
  const std::string script = "open model.obj\n" + brushLine + "stroke surface " + at(0, 0.1, 0.995) + at(0.6, 0, 0.8) +
                             at(0.8, 0.6, 0) + "\nwait\n";
  const std::string error = runScript(editor, script, dir);
  EXPECT_EQ(error, "") << "at scale " << scale;
  Painted p;
  p.rho = editor.document().rho * scale;
  p.deformed = editor.document().deformed / scale;
  p.brushRadius = editor.tool<BrushTool>()->brush().radius; // relative
  EXPECT_TRUE(editor.document().hasDeformed) << "at scale " << scale;
  return p;
}

TEST(ModelScale, TheSameStrokeGivesTheSameSurfaceOnAModelOfAnySize) {
  const Painted unit = paintAtScale(1.0, "");
  ASSERT_GT(unit.rho.cwiseAbs().maxCoeff(), 0.1);
  const double moved = 1.0; // the unit model's radius
  for (double scale : {0.01, 100.0}) {
    const Painted p = paintAtScale(scale, "");
    ASSERT_EQ(p.rho.size(), unit.rho.size());
    EXPECT_LE((p.rho - unit.rho).cwiseAbs().maxCoeff(), 1e-9 * unit.rho.cwiseAbs().maxCoeff()) << "scale " << scale;
    EXPECT_LE((p.deformed - unit.deformed).rowwise().norm().maxCoeff(), 1e-9 * moved) << "scale " << scale;
  }
}

TEST(ModelScale, ScriptsSetSizesInTheMeshsUnitsOrRelativeToIt) {
  const std::string dir = tmpDir("model_scale_script");
  ObjModel model = texturedSphere(8);
  std::vector<Eigen::Vector3d> positions = model.positions;
  for (Eigen::Vector3d& p : positions) p *= 100.0;
  ASSERT_TRUE(writeObj(dir + "/big.obj", model, positions).ok());
  Editor editor(testSettings());
  // The default brush is a tenth of the model, whatever its size; absolute and relative forms agree.
  EXPECT_EQ(runScript(editor,
                      "open big.obj\nexpect brush-size == 0.1\n"
                      "expect brush-radius > 9.999999\nexpect brush-radius < 10.000001\n"
                      "brush radius 25\nexpect brush-size > 0.2499999\nexpect brush-size < 0.2500001\n"
                      "brush size 0.5 strength-relative 2\n"
                      "expect brush-radius > 49.99999\nexpect brush-radius < 50.00001\n"
                      "expect brush-strength > 0.0199999\nexpect brush-strength < 0.0200001\n"
                      "brush strength 0.5 mode lower\n"
                      "expect brush-strength > 0.4999999\nexpect brush-strength < 0.5000001\n",
                      dir),
            "");
}

// The rho image's scale set as scale x radius gives the same rho x radius, so the same shape, on a model of any
// size; the absolute form keeps SpinXForm's meaning (rho per unit length).
TEST(ModelScale, TheRhoImageScaleCanBeSetRelativeToTheModel) {
  auto rhoTimesRadius = [](double scale, const std::string& scaleLine, double* absolute) {
    const std::string dir = tmpDir("model_scale_image_" + std::to_string(static_cast<long long>(scale * 1000)));
    writeAssets(dir);
    ObjModel model;
    EXPECT_TRUE(readObj(dir + "/sphere.obj", model).ok());
    std::vector<Eigen::Vector3d> positions = model.positions;
    for (Eigen::Vector3d& p : positions) p *= scale;
    EXPECT_TRUE(writeObj(dir + "/sphere.obj", model, positions).ok());
    Editor editor(testSettings("", false));
    EXPECT_EQ(runScript(editor, "open sphere.obj\nrho-image rho.png\n" + scaleLine, dir), "");
    *absolute = editor.document().image.scale;
    return Eigen::VectorXd(editor.document().rho * editor.document().modelRadius());
  };
  double small = 0, big = 0;
  const Eigen::VectorXd a = rhoTimesRadius(0.01, "rho-scale-relative 3\n", &small);
  const Eigen::VectorXd b = rhoTimesRadius(100, "rho-scale-relative 3\n", &big);
  ASSERT_GT(a.cwiseAbs().maxCoeff(), 0.5);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), 1e-9 * a.cwiseAbs().maxCoeff());
  EXPECT_NEAR(small / big, 1e4, 1e-6); // the absolute scales differ by the models' sizes
  double same = 0;
  const Eigen::VectorXd c = rhoTimesRadius(100, "rho-scale 3\nexpect rho-scale == 3\n", &same);
  EXPECT_EQ(same, 3.0);
  EXPECT_NEAR(c.cwiseAbs().maxCoeff(), 100 * a.cwiseAbs().maxCoeff(), 1e-6 * c.cwiseAbs().maxCoeff()); // R = 100
}

} // namespace
} // namespace spin::app
