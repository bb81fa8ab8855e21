// The editor without a window: document operations (open, rho, solve, export) with no renderer, and the ImGui
// panels driven by a bare ImGui context (no backend, no GL), the idea of ImGui's example_null.

#include "file_dialog.h"
#include "script.h"
#include "tools/brush_tool.h"
#include "tools/rho_source_tool.h"
#include "ui_test_util.h"

#include <sys/wait.h>
#include <unistd.h>

#include "spin/io/demo_assets.h"
#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/mesh/primitives.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <thread>

namespace spin::app {
namespace {

namespace fs = std::filesystem;
using namespace spin::app::testing;

TEST(Editor, FailedOpenKeepsTheDocumentAndShowsTheMessage) {
  const std::string dir = tmpDir("open");
  writeAssets(dir);
  Editor editor(testSettings(dir + "/recent.txt"));
  EXPECT_FALSE(editor.document().loaded());
  const Status missing = editor.openMesh(dir + "/nothing.obj");
  EXPECT_FALSE(missing.ok());
  EXPECT_TRUE(editor.loadErrorShown());
  EXPECT_FALSE(editor.document().loaded());

  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  const std::uint64_t version = editor.document().meshVersion;
  const int nVertices = editor.document().info.nVertices;
  EXPECT_GT(nVertices, 0);
  EXPECT_TRUE(editor.document().info.hasUV);
  EXPECT_EQ(editor.windowTitle(), "SpinPaint - sphere.obj");

  const Status broken = editor.openMesh(dir + "/broken.obj");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.message.find("broken.obj"), std::string::npos);
  EXPECT_EQ(editor.document().meshVersion, version);
  EXPECT_EQ(editor.document().info.nVertices, nVertices);
  EXPECT_EQ(fs::path(editor.document().path).filename(), "sphere.obj");
  EXPECT_GE(editor.errorCount(), 2);

  // The recent list holds the one good file, newest first, and survives a reload.
  ASSERT_EQ(editor.recentFiles().paths().size(), 1u);
  RecentFiles reread(dir + "/recent.txt");
  ASSERT_TRUE(reread.load().ok());
  ASSERT_EQ(reread.paths().size(), 1u);
  EXPECT_EQ(fs::path(reread.paths()[0]).filename(), "sphere.obj");
}

TEST(Editor, SolveExportAndAFailedSolveKeepsTheLastGoodSurface) {
  const std::string dir = tmpDir("solve");
  writeAssets(dir);
  Editor editor(testSettings());
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
  EXPECT_GT(editor.document().rho.maxCoeff(), 1.0);
  EXPECT_FALSE(editor.exportDeformed(dir + "/early.obj").ok()); // nothing solved yet
  EXPECT_FALSE(fs::exists(dir + "/early.obj"));

  const std::uint64_t generation = editor.requestSolve();
  EXPECT_GT(generation, 0u);
  EXPECT_TRUE(editor.solving());
  ASSERT_TRUE(waitForSolve(editor));
  ASSERT_TRUE(editor.document().hasDeformed) << editor.lastSolveError();
  EXPECT_EQ(editor.document().shownGeneration, generation);
  EXPECT_TRUE(editor.lastSolve().valid);
  EXPECT_TRUE(editor.lastSolve().result.converged);
  EXPECT_GT((editor.document().deformed - editor.document().mesh->V).norm(), 1e-3); // the bump moved it
  const Eigen::MatrixX3d good = editor.document().deformed;

  ASSERT_TRUE(editor.exportDeformed(dir + "/out.obj").ok());
  ObjModel written;
  ASSERT_TRUE(readObj(dir + "/out.obj", written).ok());
  ASSERT_EQ(written.positions.size(), editor.document().model.positions.size());
  const int v0 = editor.document().mesh->vertexToObj[0];
  EXPECT_LT((written.positions[v0] - good.row(0).transpose()).norm(), 1e-12);

  editor.solveOptions().maxIterations = 1; // cannot converge to a new rho in one solve
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->setScale(10.0).ok());
  editor.requestSolve();
  ASSERT_TRUE(waitForSolve(editor));
  EXPECT_FALSE(editor.lastSolveError().empty());
  EXPECT_EQ(editor.document().shownGeneration, generation);
  EXPECT_EQ((editor.document().deformed - good).norm(), 0.0);
}

// The File menu's export runs in the background from a snapshot and writes what the direct export writes.
TEST(Editor, TheBackgroundExportWritesTheSameFile) {
  const std::string dir = tmpDir("async-export");
  writeAssets(dir);
  Editor editor(testSettings());
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
  ASSERT_TRUE(waitForSolve(editor));
  ASSERT_TRUE(editor.exportDeformed(dir + "/direct.obj").ok());
  editor.exportDeformedAsync(dir + "/background.obj", ExportFrame::Original);
  EXPECT_TRUE(editor.exporting());
  ASSERT_TRUE(waitUntilIdle(editor));
  editor.tick();
  const auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  ASSERT_TRUE(fs::exists(dir + "/background.obj"));
  EXPECT_EQ(read(dir + "/background.obj"), read(dir + "/direct.obj"));
  EXPECT_EQ(editor.messages().back().text, "exported " + dir + "/background.obj");
}

// An export is its OBJ, MTL and textures, all or none: into a folder that does not exist it says so (not that a
// texture cannot be written), and when the OBJ cannot be written no MTL or texture copy is left beside it.
TEST(Editor, AnExportThatFailsLeavesNoFile) {
  const std::string dir = tmpDir("export-set");
  ASSERT_TRUE(writeDemoAssets(dir + "/in", 8).ok());
  Editor editor(testSettings());
  ASSERT_TRUE(editor.openMesh(dir + "/in/demo.obj").ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/in/demo_rho.png", 2.0).ok());
  ASSERT_TRUE(waitForSolve(editor));
  ASSERT_TRUE(editor.document().hasDeformed);

  Status s = editor.exportDeformed(dir + "/missing/out.obj");
  EXPECT_NE(s.message.find("the folder " + dir + "/missing does not exist"), std::string::npos) << s.message;
  EXPECT_EQ(s.message.find("texture"), std::string::npos) << s.message;
  fs::create_directories(dir + "/out/taken.obj"); // the OBJ's name is a folder: the textures come first, then this
  s = editor.exportDeformed(dir + "/out/taken.obj");
  EXPECT_FALSE(s.ok());
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir + "/out")) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"taken.obj"});
  editor.exportDeformedAsync(dir + "/out/taken.obj", ExportFrame::Original); // the same in the background
  ASSERT_TRUE(waitUntilIdle(editor));
  editor.tick();
  left.clear();
  for (const auto& e : fs::directory_iterator(dir + "/out")) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"taken.obj"});
  // And when it can be written, all of it is there.
  ASSERT_TRUE(editor.exportDeformed(dir + "/out/good.obj").ok());
  EXPECT_TRUE(fs::exists(dir + "/out/good.mtl"));
  EXPECT_TRUE(fs::exists(dir + "/out/good_demo_texture.png")); // the texture under the export's own name
}

TEST(Editor, DroppedFilesOpenTheMeshAndTheRhoImage) {
  const std::string dir = tmpDir("drop");
  writeAssets(dir);
  std::ofstream(dir + "/notes.txt") << "not a mesh";
  Editor editor(testSettings());
  // The mesh opens in the background; the image, dropped before it is there, is the rho image for it.
  editor.openDropped({dir + "/notes.txt", dir + "/sphere.obj", dir + "/rho.png"});
  EXPECT_TRUE(editor.loading());
  EXPECT_FALSE(editor.document().loaded());
  ASSERT_TRUE(waitUntilIdle(editor));
  ASSERT_TRUE(editor.document().loaded());
  EXPECT_FALSE(editor.dropQuestionShown());
  EXPECT_EQ(fs::path(editor.rhoImagePath()).filename(), "rho.png");
  EXPECT_GT(editor.document().rho.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(editor.errorCount(), 0); // the text file is a warning
  ASSERT_FALSE(editor.messages().empty());
  // An image dropped on a textured mesh: the rho image or a displacement?
  editor.tool<RhoSourceTool>()->reset();
  editor.openDropped({dir + "/rho.png"});
  ASSERT_TRUE(editor.dropQuestionShown());
  editor.answerDropQuestion(0);
  EXPECT_FALSE(editor.dropQuestionShown());
  EXPECT_GT(editor.document().rho.cwiseAbs().maxCoeff(), 0.0);
}

// Opening in the background: the document stays until the new one is ready, a bad file keeps it, a newer open
// replaces a running one, and a cancelled open changes nothing.
TEST(Editor, OpeningRunsInTheBackgroundAndKeepsTheDocumentUntilReady) {
  const std::string dir = tmpDir("async-open");
  writeAssets(dir);
  fs::create_directories(dir + "/big");
  writeAssets(dir + "/big", 48);
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  const std::uint64_t version = editor.document().meshVersion;
  editor.openAsync(dir + "/broken.obj");
  ASSERT_TRUE(waitUntilIdle(editor));
  EXPECT_EQ(editor.document().meshVersion, version); // refused: the open document stays
  EXPECT_TRUE(editor.loadErrorShown());
  editor.openAsync(dir + "/big/sphere.obj");
  EXPECT_TRUE(editor.loading());
  EXPECT_EQ(editor.document().meshVersion, version); // not yet
  editor.perform("edit.cancel");                     // Esc cancels the open
  EXPECT_FALSE(editor.loading());
  ASSERT_TRUE(waitUntilIdle(editor));
  EXPECT_EQ(editor.document().meshVersion, version);
  bool then = false;
  editor.openAsync(dir + "/sphere.obj"); // replaced by the next one before it lands
  editor.openAsync(dir + "/big/sphere.obj", [&] { then = true; });
  ASSERT_TRUE(waitUntilIdle(editor));
  EXPECT_TRUE(then);
  EXPECT_EQ(editor.document().meshVersion, version + 1);
  EXPECT_EQ(editor.document().info.nFaces, 2 * (4 * 48) * (2 * 48 - 1));
}

TEST(Editor, AnOutcomeForAClosedMeshIsDropped) {
  const std::string dir = tmpDir("stale");
  writeAssets(dir, 16);
  Editor editor(testSettings("", /*autoSolve=*/false)); // the second open must not solve again
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
  editor.requestSolve();
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok()); // a new meshVersion while the solve runs
  ASSERT_TRUE(waitForSolve(editor));
  EXPECT_FALSE(editor.document().hasDeformed);
  EXPECT_EQ(editor.document().shownGeneration, 0u);
}

// Opening asks the worker for nothing, with auto-solve on (a solve of a freshly opened mesh is of rho = 0, the
// input itself, and would cost a whole set-up); the first edit (a rho image here) starts the solve.
TEST(Editor, OpeningStartsNoSolveAndTheFirstEditDoes) {
  const std::string dir = tmpDir("no-solve-on-open");
  writeAssets(dir, 16);
  Editor editor(testSettings("", /*autoSolve=*/true));
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  EXPECT_FALSE(editor.solving());
  EXPECT_FALSE(editor.document().hasDeformed);
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
  EXPECT_TRUE(editor.solving());
  ASSERT_TRUE(waitForSolve(editor));
  EXPECT_TRUE(editor.document().hasDeformed) << editor.lastSolveError();
}

// A stroke with the brush: pressing and dragging the left button over the surface paints rho around the
// surface point under the cursor, sends live previews, and the release converges the solve.
TEST(Editor, BrushStrokePaintsRhoAndConvergesOnRelease) {
  const std::string dir = tmpDir("brush");
  writeAssets(dir);
  HeadlessImGui imgui;
  ImGuiIO& io = ImGui::GetIO();
  {
    Editor editor(testSettings());
    auto frame = [&] { headlessFrame(editor, true); };
    ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
    editor.setSurfaceMode(SurfaceMode::Original);
    for (int i = 0; i < 3; ++i) frame();
    editor.tool<BrushTool>()->enabled() = true;
    editor.tool<BrushTool>()->brush().radius = 0.5;
    editor.tool<BrushTool>()->brush().strength = 1.5;
    EXPECT_EQ(editor.document().rho.cwiseAbs().maxCoeff(), 0.0);
    // Press and drag across the middle of the view (the sphere is framed there).
    io.MousePos = ImVec2(620, 400);
    io.MouseDown[0] = true;
    frame();
    for (int i = 0; i < 5; ++i) {
      io.MousePos.x += 6;
      frame();
    }
    const Eigen::VectorXd painted = editor.document().rho;
    EXPECT_GT(painted.maxCoeff(), 1.0);                              // painted where the cursor was
    EXPECT_GT((painted.array() == 0.0).count(), painted.size() / 2); // and only there
    io.MouseDown[0] = false;
    frame(); // the release ends the stroke: the converged solve
    ASSERT_TRUE(waitForSolve(editor));
    frame();
    ASSERT_TRUE(editor.document().hasDeformed) << editor.lastSolveError();
    EXPECT_TRUE(editor.lastSolve().result.converged);
    EXPECT_FALSE(editor.lastSolve().result.preview);
    EXPECT_GT((editor.document().deformed - editor.document().mesh->V).norm(), 1e-3);
    // Undo and redo restore rho exactly, one step per stroke; a new stroke clears the redo list.
    io.MousePos = ImVec2(600, 380);
    io.MouseDown[0] = true;
    frame();
    io.MousePos.y += 10;
    frame();
    io.MouseDown[0] = false;
    frame();
    const Eigen::VectorXd twice = editor.document().rho;
    EXPECT_NE(twice, painted);
    EXPECT_EQ(editor.undoDepth(), 2u);
    ASSERT_TRUE(editor.undo());
    EXPECT_EQ(editor.document().rho, painted);
    ASSERT_TRUE(editor.undo());
    EXPECT_EQ(editor.document().rho.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_FALSE(editor.undo());
    ASSERT_TRUE(editor.redo());
    EXPECT_EQ(editor.document().rho, painted);
    ASSERT_TRUE(waitForSolve(editor));
    EXPECT_EQ(editor.redoDepth(), 1u);
    io.MousePos = ImVec2(640, 420);
    io.MouseDown[0] = true;
    frame();
    io.MouseDown[0] = false;
    frame();
    EXPECT_EQ(editor.redoDepth(), 0u);
    ASSERT_TRUE(editor.undo());
    EXPECT_EQ(editor.document().rho, painted);
    ASSERT_TRUE(waitForSolve(editor));
    frame();
    // rho round-trips through a per-face file; a bad file keeps rho.
    ASSERT_TRUE(editor.tool<RhoSourceTool>()->exportFile(dir + "/rho.txt").ok());
    editor.tool<RhoSourceTool>()->reset();
    EXPECT_EQ(editor.document().rho.cwiseAbs().maxCoeff(), 0.0);
    ASSERT_TRUE(editor.tool<RhoSourceTool>()->importFile(dir + "/rho.txt").ok());
    EXPECT_EQ(editor.document().rho, painted);
    std::ofstream(dir + "/short.txt") << "1\n2\n";
    EXPECT_FALSE(editor.tool<RhoSourceTool>()->importFile(dir + "/short.txt").ok());
    EXPECT_EQ(editor.document().rho, painted);
    ASSERT_TRUE(waitForSolve(editor));
    frame();
    // The brush off: a drag orbits instead of painting.
    editor.tool<BrushTool>()->enabled() = false;
    const float azimuth = editor.camera().azimuth;
    io.MouseDown[0] = true;
    frame();
    io.MousePos.x += 30;
    frame();
    io.MouseDown[0] = false;
    frame();
    EXPECT_NE(editor.camera().azimuth, azimuth);
    EXPECT_EQ(editor.document().rho, painted);
  }
}

TEST(Editor, PanelsDrawWithABareImGuiContext) {
  const std::string dir = tmpDir("panels");
  writeAssets(dir);
  HeadlessImGui imgui;
  {
    Editor editor(testSettings());
    auto frame = [&] { headlessFrame(editor, false); };
    for (int i = 0; i < 3; ++i) frame();
    ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
    ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
    editor.requestSolve();
    for (int i = 0; i < 3; ++i) frame(); // progress while solving
    ASSERT_TRUE(waitForSolve(editor));
    for (int i = 0; i < 3; ++i) frame();
    // Side by side, help, the file dialog and the load-error modal all draw.
    const float single = editor.camera().distance;
    editor.perform("view.cycle_surface");
    frame(); // side by side is framed for its half-width views, as Frame all would
    const float split = editor.camera().distance;
    editor.perform("view.frame_all");
    frame();
    EXPECT_FLOAT_EQ(editor.camera().distance, split);
    EXPECT_GT(split, 1.2f * single) << single;
    editor.perform("help.toggle");
    EXPECT_TRUE(editor.helpShown());
    editor.perform("edit.cancel"); // Esc with nothing running closes Help
    EXPECT_FALSE(editor.helpShown());
    editor.perform("help.toggle");
    editor.perform("file.open_mesh");
    for (int i = 0; i < 3; ++i) frame();
    EXPECT_FALSE(editor.openMesh(dir + "/broken.obj").ok());
    for (int i = 0; i < 3; ++i) frame();
    EXPECT_TRUE(editor.loadErrorShown());
    EXPECT_EQ(editor.surfaceMode(), SurfaceMode::SideBySide);
    // The rho image is an unsaved change: Quit asks first; Cancel keeps the editor, Don't save quits.
    ASSERT_TRUE(editor.unsavedChanges());
    editor.perform("file.quit");
    EXPECT_FALSE(editor.quitRequested());
    EXPECT_TRUE(editor.unsavedPromptShown());
    for (int i = 0; i < 3; ++i) frame(); // the prompt draws
    editor.answerUnsavedPrompt(2);
    EXPECT_FALSE(editor.quitRequested());
    EXPECT_FALSE(editor.unsavedPromptShown());
    editor.perform("file.quit");
    editor.answerUnsavedPrompt(1);
    EXPECT_TRUE(editor.quitRequested());
  }
}

// The rho image is watched: a new version on disk is reloaded (an undoable edit).
TEST(Editor, ARhoImageThatChangesOnDiskIsReloaded) {
  const std::string dir = tmpDir("watch");
  writeAssets(dir);
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
  const Eigen::VectorXd before = editor.document().rho;
  EXPECT_EQ(editor.undoDepth(), 1u); // loading the image is one edit
  // Nothing changed on disk: the watcher's checks (twice a second) must not reload it.
  for (int i = 0; i < 3; ++i) {
    editor.tick();
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
  }
  editor.tick();
  EXPECT_EQ(editor.undoDepth(), 1u);
  for (const auto& m : editor.messages()) EXPECT_EQ(m.text.find("changed on disk"), std::string::npos) << m.text;
  GrayImage flat;
  flat.width = 8;
  flat.height = 4;
  flat.values.assign(32, 0.75); // rho = (2 * 0.75 - 1) * 5 = 2.5 everywhere
  ASSERT_TRUE(writeGrayPng(dir + "/rho.png", flat).ok());
  fs::last_write_time(dir + "/rho.png", fs::last_write_time(dir + "/rho.png") + std::chrono::seconds(2));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  editor.tick();
  EXPECT_NEAR(editor.document().rho.minCoeff(), 2.5, 0.02);
  EXPECT_NEAR(editor.document().rho.maxCoeff(), 2.5, 0.02);
  EXPECT_EQ(editor.undoDepth(), 2u); // the reload is one more
  ASSERT_TRUE(editor.undo());
  EXPECT_EQ(editor.document().rho, before);
  ASSERT_TRUE(waitForSolve(editor));
}

// The gain scales what the solver and the exported rho see, not what was painted; gain changes are undoable.
// Ctrl inverts the brush for a stroke.
TEST(Editor, GainAndInvertedStrokes) {
  const std::string dir = tmpDir("gain");
  writeAssets(dir);
  HeadlessImGui imgui;
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  editor.tool<BrushTool>()->brush().radius = 0.3;
  ImGui::GetIO().KeyCtrl = true; // read at the start of the stroke
  ASSERT_TRUE(editor.tool<BrushTool>()->paintAtSurface(Eigen::Vector3d(1, 0, 0)));
  ImGui::GetIO().KeyCtrl = false;
  editor.tool<BrushTool>()->endStroke();
  const Eigen::VectorXd painted = editor.document().rho;
  EXPECT_LT(painted.minCoeff(), -0.2); // raise inverted: lowered
  EXPECT_EQ(painted.maxCoeff(), 0.0);
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->setGain(-2.0).ok());
  EXPECT_EQ(editor.document().rho, painted);
  EXPECT_TRUE(editor.effectiveRho().isApprox(-2.0 * painted));
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->exportFile(dir + "/rho.txt").ok());
  Eigen::VectorXd written;
  ASSERT_TRUE(rhoFromFile(dir + "/rho.txt", static_cast<int>(painted.size()), written).ok());
  EXPECT_TRUE(written.isApprox(-2.0 * painted));
  EXPECT_FALSE(editor.tool<RhoSourceTool>()->setGain(std::nan("")).ok());
  EXPECT_EQ(editor.rhoGain(), -2.0);
  ASSERT_TRUE(editor.undo());
  EXPECT_EQ(editor.rhoGain(), 1.0);
  EXPECT_EQ(editor.document().rho, painted);
  ASSERT_TRUE(waitForSolve(editor));
}

// A burst of dabs without the UI polling in between: only the newest generation is delivered, and it is the
// solution of the final rho.
TEST(Editor, ABurstOfDabsDeliversOnlyTheNewestGeneration) {
  const std::string dir = tmpDir("burst");
  writeAssets(dir, 16);
  Editor editor(testSettings());
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(waitForSolve(editor)); // the identity, and the worker's set-up
  const std::uint64_t before = editor.document().shownGeneration;
  editor.tool<BrushTool>()->brush().radius = 0.3;
  editor.tool<BrushTool>()->brush().spacing = 0.1;
  for (int i = 0; i < 40; ++i)
    editor.tool<BrushTool>()->paintAtSurface(
        Eigen::Vector3d(std::cos(0.05 * i), std::sin(0.05 * i), 0.0)); // 40 previews
  editor.tool<BrushTool>()->endStroke();                               // the converged solve
  int shown = 0;
  std::uint64_t last = before;
  const auto t0 = std::chrono::steady_clock::now();
  while (editor.solving() && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    if (editor.pollSolver()) {
      ++shown;
      EXPECT_GT(editor.document().shownGeneration, last); // never an older one after a newer
      last = editor.document().shownGeneration;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  editor.pollSolver();
  EXPECT_EQ(shown, 1); // the converged solve; the previews it superseded never arrive
  EXPECT_FALSE(editor.lastSolve().result.preview);
  // The shown surface is the converged solve of the final rho.
  SpinSolver solver(editor.document().mesh);
  const SpinResult fresh = solver.solve(editor.effectiveRho(), editor.solveOptions());
  ASSERT_TRUE(fresh.status.ok());
  EXPECT_LT((fresh.positions - editor.document().deformed).cwiseAbs().maxCoeff(), 1e-6);
}

} // namespace
} // namespace spin::app

namespace spin::app {
namespace {

// Opening another mesh starts clean: the rho image, its rho, the gain and the history belong to the mesh
// they were made on. (The image is sampled through the old mesh's UVs; carried over, it gave every face of the new
// mesh a rho nobody painted.) A repair keeps the image: the same model, fewer faces.
TEST(Editor, OpeningAnotherMeshStartsWithRhoZeroAndNoImage) {
  const std::string dir = tmpDir("open_clean");
  writeAssets(dir);
  fs::copy_file(dir + "/sphere.obj", dir + "/other.obj");
  Editor editor(testSettings());
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0).ok());
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->setGain(2.0).ok());
  ASSERT_TRUE(waitForSolve(editor)); // the auto-solve of the edits
  ASSERT_GT(editor.document().rho.cwiseAbs().maxCoeff(), 1.0);
  ASSERT_GT(editor.undoDepth(), 0u);

  ASSERT_TRUE(editor.openMesh(dir + "/other.obj").ok());
  const Document& doc = editor.document();
  EXPECT_EQ(doc.rho.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(doc.image.path.empty());
  EXPECT_FALSE(doc.image.loaded);
  EXPECT_EQ(doc.gain, 1.0);
  EXPECT_EQ(doc.mask.size(), 0);
  EXPECT_EQ(editor.undoDepth(), 0u);
  EXPECT_FALSE(doc.dirty);

  // The image that comes with an open (--rho-image, the demo's) is part of it: not an edit, nothing to save.
  ASSERT_TRUE(editor.tool<RhoSourceTool>()->loadImage(dir + "/rho.png", 5.0, false).ok());
  EXPECT_GT(editor.document().rho.cwiseAbs().maxCoeff(), 1.0);
  EXPECT_EQ(editor.undoDepth(), 0u);
  EXPECT_FALSE(editor.document().dirty);
  EXPECT_FALSE(editor.solving());
}

} // namespace
} // namespace spin::app
