// The Boundary panel on an open cap: every boundary edit is one undo step, a session brings back the handles and
// the same surface, a drag of a handle sends live previews that differ from the free boundary's and ends on the
// constrained solution, the tangent file round trip, the script commands, and bad input that changes nothing.

#include "tools/boundary_tool.h"
#include "ui_test_util.h"

#include "spin/io/tangent_file.h"
#include "spin/mesh/geometry.h"
#include "spin/solver/spin_solver.h"

namespace spin::app {
namespace {

using namespace spin::app::testing;

/// The part z > 0.2 of the icosahedral sphere (edges split in n): an open cap with one boundary loop, and only
/// the vertices it uses, so the OBJ has no unused ones.
void writeCap(const std::string& path, int n = 12) {
  Eigen::MatrixX3d V;
  Eigen::MatrixX3i F;
  icosahedralSphere(n, V, F);
  F = test_support::facesAbove(V, F, 0.2);
  test_support::dropUnusedVertices(V, F);
  ASSERT_TRUE(test_support::writeTrianglesObj(path, V, F).ok());
}

double degreesBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b)) * 180 / M_PI;
}

struct BoundaryFixture : ::testing::Test {
  void SetUp() override {
    dir = tmpDir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    writeCap(dir + "/cap.obj");
    editor = std::make_unique<Editor>(testSettings("", false));
    ASSERT_TRUE(editor->openMesh(dir + "/cap.obj").ok());
    tool = editor->tool<BoundaryTool>();
    ASSERT_TRUE(tool);
  }
  const TriMesh& mesh() const { return *editor->document().mesh; }
  const BoundarySpec& spec() const { return editor->document().boundary; }
  const std::vector<int>& loop() const { return mesh().boundaryLoops[0]; }
  std::string dir;
  std::unique_ptr<Editor> editor;
  BoundaryTool* tool = nullptr;
};

TEST_F(BoundaryFixture, EveryBoundaryEditIsOneUndoStep) {
  EXPECT_FALSE(spec().active);
  // A deformation of the cap for "target from a mesh", and a tangent file.
  {
    ObjModel model;
    ASSERT_TRUE(readObj(dir + "/cap.obj", model).ok());
    std::vector<Eigen::Vector3d> p = model.positions;
    for (Eigen::Vector3d& x : p) x.z() += 0.1 * x.x() * x.x();
    ASSERT_TRUE(writeObj(dir + "/bent.obj", model, p).ok());
    std::ofstream(dir + "/t.txt") << mesh().vertexToObj[loop()[0]] + 1 << " 0 0 1\n";
  }
  const std::vector<std::pair<const char*, std::function<Status()>>> edits = {
      {"keep", [&] { return tool->keep(); }},
      {"twist all", [&] { return tool->twistAll(15); }},
      {"tilt all", [&] { return tool->tiltAll(-10); }},
      {"add a handle", [&] { return tool->addHandle(loop()[3]) == 0 ? Status::success() : Status::invalid("add"); }},
      {"set a handle", [&] { return tool->setHandle(0, 25, 5); }},
      {"move a handle", [&] { return tool->moveHandle(0, loop()[5]); }},
      {"add another", [&] { return tool->addHandle(loop()[20]) == 1 ? Status::success() : Status::invalid("add"); }},
      {"delete a handle", [&] { return tool->deleteHandle(0); }},
      {"flatten", [&] { return tool->flatten(); }},
      {"target from a mesh", [&] { return tool->targetFromMesh(dir + "/bent.obj"); }},
      {"tangent file", [&] { return tool->loadTangentFile(dir + "/t.txt"); }},
      {"free", [&] { return tool->setFree(); }},
  };
  std::vector<BoundarySpec> before;
  for (const auto& [name, run] : edits) {
    before.push_back(spec());
    const std::size_t depth = editor->undoDepth();
    ASSERT_TRUE(run().ok()) << name;
    EXPECT_EQ(editor->undoDepth(), depth + 1) << name;
    EXPECT_TRUE(spec() != before.back()) << name << " changed nothing";
  }
  EXPECT_FALSE(spec().active);
  EXPECT_EQ(spec().baseSource, fs::absolute(dir + "/t.txt").lexically_normal().string()); // free keeps the rest
  // Undo walks back through every state, redo forward again.
  const BoundarySpec last = spec();
  for (std::size_t i = edits.size(); i-- > 0;) {
    ASSERT_TRUE(editor->undo());
    EXPECT_TRUE(spec() == before[i]) << "undo of " << edits[i].first;
  }
  for (std::size_t i = 1; i < edits.size(); ++i) {
    ASSERT_TRUE(editor->redo());
    EXPECT_TRUE(spec() == before[i]) << "redo of " << edits[i - 1].first;
  }
  ASSERT_TRUE(editor->redo());
  EXPECT_TRUE(spec() == last);
}

TEST_F(BoundaryFixture, AHandleAddedWhereTheBlendIsChangesNoTarget) {
  ASSERT_TRUE(tool->keep().ok());
  ASSERT_EQ(tool->addHandle(loop()[0]), 0);
  ASSERT_TRUE(tool->setHandle(0, 30, 0).ok());
  const std::vector<Eigen::Vector3d> one = *tool->targets();
  ASSERT_EQ(tool->addHandle(loop()[loop().size() / 2]), 1); // the blend of one handle is constant: 30 there
  EXPECT_DOUBLE_EQ(tool->handles()[1].twistDegrees, 30.0);
  const std::vector<Eigen::Vector3d> two = *tool->targets();
  for (int v : loop()) EXPECT_LT((one[v] - two[v]).norm(), 1e-12);
  // The targets are T turned by 30 degrees about N.
  const Eigen::MatrixX3d& T = tool->tangents();
  const Eigen::MatrixX3d N = vertexNormals(mesh().V, mesh().F);
  for (int v : loop()) {
    const Eigen::Vector3d t = T.row(v).transpose(), n = N.row(v).transpose().normalized();
    EXPECT_NEAR(degreesBetween(t, two[v]), 30.0, 0.01); // T leaves the tangent plane by a little
    EXPECT_GT(n.cross(t).dot(two[v]), 0.45);            // turned towards B = N x T: counter-clockwise about N
  }
  // An existing handle's vertex gives that handle back; an inner vertex gives none.
  EXPECT_EQ(tool->addHandle(loop()[0]), 0);
  int inner = 0;
  while (mesh().isBoundaryVertex[inner]) ++inner;
  EXPECT_EQ(tool->addHandle(inner), -1);
  EXPECT_EQ(tool->handles().size(), 2u);
}

// A handle dragged on screen: the live previews land during the drag, differ from the free boundary's surface,
// and the release converges to the solution of the same targets solved from scratch.
TEST_F(BoundaryFixture, ADragSendsPreviewsAndEndsOnTheConstrainedSolution) {
  HeadlessImGui imgui;
  editor->autoSolve() = true;
  editor->solveOptions().exactBoundaryEdges = true; // every new boundary tangent along its target
  editor->requestSolve();
  ASSERT_TRUE(waitForSolve(*editor));
  const Eigen::MatrixX3d free = editor->document().deformed;
  ASSERT_TRUE(tool->keep().ok());
  ASSERT_TRUE(waitForSolve(*editor));
  EXPECT_LT((editor->document().deformed - mesh().V).cwiseAbs().maxCoeff(), 1e-7); // rho = 0 and kept: the input
  for (int i = 0; i < 3; ++i) headlessFrame(*editor, true);                        // lay out the view
  // Three handles at 0: the dragged one's turn blends back to 0 at the others (a uniform turn of a closed rim
  // cannot close).
  const int n = static_cast<int>(loop().size());
  ASSERT_EQ(tool->addHandle(loop()[0]), 0);
  ASSERT_EQ(tool->addHandle(loop()[n / 3]), 1);
  ASSERT_EQ(tool->addHandle(loop()[2 * n / 3]), 2);
  ASSERT_TRUE(waitForSolve(*editor));
  const std::size_t depth = editor->undoDepth();
  const int previewsBefore = editor->previewsShown();
  // The handle's screen position, then a drag to the right and up.
  const Eigen::Vector3d p = mesh().V.row(loop()[0]).transpose();
  const std::optional<Eigen::Vector2f> at = editor->viewport().toWindow(p, render::Surface::Deformed);
  ASSERT_TRUE(at);
  // Across the arrow on screen (along the twist's direction N x T~ at its tip), 16 points: some 6 degrees (the
  // lever is at least 150 points long).
  const Eigen::Vector3d t = (*tool->targets())[loop()[0]];
  const Eigen::Vector3d nv = vertexNormals(mesh().V, mesh().F).row(loop()[0]).transpose().normalized();
  const std::optional<Eigen::Vector2f> side =
      editor->viewport().toWindow(p + 0.1 * t + 0.05 * nv.cross(t).normalized(), render::Surface::Deformed);
  const std::optional<Eigen::Vector2f> tip = editor->viewport().toWindow(p + 0.1 * t, render::Surface::Deformed);
  ASSERT_TRUE(side && tip);
  const Eigen::Vector2f across = (*side - *tip).normalized();
  ASSERT_TRUE(tool->beginDrag(0, at->x(), at->y()));
  for (int step = 1; step <= 16; ++step) {
    tool->dragTo(at->x() + across.x() * step, at->y() + across.y() * step);
    headlessFrame(*editor, true);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(waitForSolve(*editor)); // the last preview lands
  EXPECT_GT(editor->previewsShown(), previewsBefore);
  EXPECT_EQ(editor->lastSolve().kind, SolveSummary::Kind::Preview);
  const double twist = tool->handles()[0].twistDegrees, tilt = tool->handles()[0].tiltDegrees;
  EXPECT_GT(std::abs(twist) + std::abs(tilt), 5.0) << "the drag did not turn the handle";
  tool->endDrag();
  ASSERT_TRUE(waitForSolve(*editor));
  EXPECT_EQ(editor->undoDepth(), depth + 1); // the whole drag is one step
  EXPECT_EQ(editor->lastSolve().kind, SolveSummary::Kind::Solve);
  EXPECT_TRUE(editor->lastSolve().result.converged);
  const Eigen::MatrixX3d dragged = editor->document().deformed;
  EXPECT_GT((dragged - free).rowwise().norm().maxCoeff(), 1e-2);
  EXPECT_GT((dragged - mesh().V).rowwise().norm().maxCoeff(), 1e-3);
  // The same targets solved by a fresh solver.
  SpinSolver solver(editor->document().mesh);
  SpinOptions o = editor->solveOptions();
  o.boundary = BoundaryCondition::Given;
  o.targetTangents = *tool->targets();
  const SpinResult r = solver.solve(Eigen::VectorXd::Zero(mesh().nFaces()), o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LT((r.positions - dragged).rowwise().norm().maxCoeff(), 1e-6);
  EXPECT_LT(r.qMax, 5.0);
  const auto angles = tool->edgeAngles();
  ASSERT_TRUE(angles);
  std::printf("  drag: twist %.2f tilt %.2f, Q_max %.3f, worst edge %.3f deg\n", twist, tilt, r.qMax, angles->first);
  EXPECT_LT(angles->first, 0.05); // exact edges meet the targets
  // Esc during a drag puts the boundary back as it was.
  const BoundarySpec before = spec();
  ASSERT_TRUE(tool->beginDrag(0, at->x(), at->y()));
  tool->dragTo(at->x() + 30, at->y());
  EXPECT_TRUE(spec() != before);
  EXPECT_TRUE(tool->cancelInteraction());
  EXPECT_TRUE(spec() == before);
  ASSERT_TRUE(waitForSolve(*editor));
}

// With placement "original" every preview is fitted to the input's frame anew; during a drag the surface shown
// is moved so that the handle's vertex stays under the mouse, and the release's solve is placed as usual.
TEST_F(BoundaryFixture, TheHandleStaysUnderTheMouseDuringADrag) {
  HeadlessImGui imgui;
  editor->autoSolve() = true;
  editor->solveOptions().placement = Placement::Original;
  ASSERT_TRUE(tool->keep().ok());
  ASSERT_TRUE(waitForSolve(*editor));
  for (int i = 0; i < 3; ++i) headlessFrame(*editor, true);
  const int n = static_cast<int>(loop().size());
  ASSERT_EQ(tool->addHandle(loop()[0]), 0);
  ASSERT_EQ(tool->addHandle(loop()[n / 2]), 1);
  ASSERT_TRUE(waitForSolve(*editor));
  const int v = loop()[0];
  const Eigen::Vector3d p = editor->document().deformed.row(v).transpose();
  const std::optional<Eigen::Vector2f> at = editor->viewport().toWindow(p, render::Surface::Deformed);
  ASSERT_TRUE(at);
  ASSERT_TRUE(tool->beginDrag(0, at->x(), at->y()));
  const std::uint64_t revision = editor->document().deformedRevision;
  double worst = 0;
  for (int step = 1; step <= 24; ++step) {
    tool->dragTo(at->x() + 2.0f * step, at->y() - 1.0f * step);
    headlessFrame(*editor, true);
    ASSERT_TRUE(waitForSolve(*editor)); // this step's preview lands
    editor->tick();                     // as the frame loop: the tools' update after the solver's outcome
    const std::optional<Eigen::Vector2f> now =
        editor->viewport().toWindow(editor->document().deformed.row(v).transpose(), render::Surface::Deformed);
    ASSERT_TRUE(now);
    worst = std::max(worst, static_cast<double>((*now - *at).norm()));
  }
  ASSERT_TRUE(waitForSolve(*editor));
  headlessFrame(*editor, true);
  EXPECT_GT(editor->document().deformedRevision, revision) << "no preview landed during the drag";
  const double turned = std::abs(tool->handles()[0].twistDegrees) + std::abs(tool->handles()[0].tiltDegrees);
  EXPECT_GT(turned, 5.0);
  std::printf("  the handle moved at most %.3f points on screen while turned %.1f degrees\n", worst, turned);
  EXPECT_LT(worst, 0.5);
  // The release: the converged surface, placed as the solver places it (the same as a solve from scratch).
  tool->endDrag();
  ASSERT_TRUE(waitForSolve(*editor));
  headlessFrame(*editor, true);
  SpinSolver solver(editor->document().mesh);
  SpinOptions o = editor->solveOptions();
  o.boundary = BoundaryCondition::Given;
  o.targetTangents = *tool->targets();
  const SpinResult r = solver.solve(Eigen::VectorXd::Zero(mesh().nFaces()), o);
  ASSERT_TRUE(r.status.ok()) << r.status.message;
  EXPECT_LT((r.positions - editor->document().deformed).rowwise().norm().maxCoeff(), 1e-6);
}

TEST_F(BoundaryFixture, ASessionBringsBackTheHandlesAndTheSurface) {
  ASSERT_TRUE(tool->flatten().ok());
  ASSERT_EQ(tool->addHandle(loop()[2]), 0);
  ASSERT_TRUE(tool->setHandle(0, 12, 8).ok());
  ASSERT_EQ(tool->addHandle(loop()[loop().size() / 2]), 1);
  ASSERT_TRUE(tool->setHandle(1, -9, 0).ok());
  ASSERT_TRUE(tool->tiltAll(3).ok());
  editor->solveOptions().boundaryEdgeWeight = 50; // weighted edges
  editor->solveOptions().exactBoundaryEdges = true;
  editor->requestSolve();
  ASSERT_TRUE(waitForSolve(*editor));
  const Eigen::MatrixX3d solved = editor->document().deformed;
  ASSERT_TRUE(editor->saveSession(dir + "/s.spinpaint").ok());
  Editor other(testSettings("", false));
  ASSERT_TRUE(other.openSession(dir + "/s.spinpaint").ok());
  ASSERT_TRUE(waitUntilIdle(other));
  const BoundarySpec& back = other.document().boundary;
  EXPECT_TRUE(back.active);
  EXPECT_EQ(back.baseSource, "flatten");
  ASSERT_EQ(back.handles.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.handles[i].vertex, spec().handles[i].vertex);
    EXPECT_EQ(back.handles[i].twistDegrees, spec().handles[i].twistDegrees);
    EXPECT_EQ(back.handles[i].tiltDegrees, spec().handles[i].tiltDegrees);
  }
  EXPECT_EQ(back.tiltAll, 3);
  EXPECT_EQ(other.solveOptions().boundaryEdgeWeight, 50);
  const std::vector<Eigen::Vector3d>&t0 = *tool->targets(), &t1 = *other.tool<BoundaryTool>()->targets();
  for (int v : loop()) EXPECT_LT((t0[v] - t1[v]).norm(), 1e-15);
  ASSERT_TRUE(other.document().hasDeformed);
  EXPECT_LT((other.document().deformed - solved).cwiseAbs().maxCoeff(), 1e-9);
}

TEST_F(BoundaryFixture, TheTangentFileRoundTripsAndMatchesAGivenSolve) {
  ASSERT_TRUE(tool->keep().ok());
  ASSERT_EQ(tool->addHandle(loop()[1]), 0);
  ASSERT_TRUE(tool->setHandle(0, 20, -15).ok());
  const std::vector<Eigen::Vector3d> targets = *tool->targets();
  ASSERT_TRUE(tool->exportTangents(dir + "/out.txt").ok());
  // Read back the way the CLI reads it (from T), and by the editor: the same targets.
  std::vector<Eigen::Vector3d> read;
  ASSERT_TRUE(readTangentFile(dir + "/out.txt", mesh(), tool->tangents(), read).ok());
  for (int v : loop()) EXPECT_LT((read[v] - targets[v]).norm(), 1e-15);
  ASSERT_TRUE(tool->keep().ok());
  ASSERT_TRUE(tool->loadTangentFile(dir + "/out.txt").ok());
  EXPECT_TRUE(tool->handles().empty());
  for (int v : loop()) EXPECT_LT(((*tool->targets())[v] - targets[v]).norm(), 1e-15);
  // Exporting onto a folder that does not exist fails and writes nothing.
  EXPECT_FALSE(tool->exportTangents(dir + "/no/such/folder/t.txt").ok());
}

TEST_F(BoundaryFixture, ScriptCommandsAndTheirExpectations) {
  const double x = mesh().V(loop()[0], 0), y = mesh().V(loop()[0], 1), z = mesh().V(loop()[0], 2);
  const std::string at = std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(z);
  const std::string opposite = std::to_string(-x) + " " + std::to_string(-y) + " " + std::to_string(z);
  std::string script = "boundary edges exact\nboundary keep\n";
  script += "boundary handle add " + at + "\n";
  script += "boundary handle add " + opposite + "\n"; // a second one, at 0: the turn blends back to 0 there
  script += "expect boundary-handles == 2\n";
  script += "boundary handle set 1 twist 20 tilt 10\n";
  script += "solve\nwait\n"
            "expect boundary-edge-angle-max < 0.05\n"
            "expect qmax < 5\n"
            "export-tangents t.txt\n"
            "boundary free\n"
            "expect boundary-active == 0\n"
            "boundary file t.txt\n"
            "expect boundary-active == 1\n"
            "expect boundary-handles == 0\n"
            "undo\nundo\n"
            "expect boundary-handles == 2\n";
  const std::string err = runScript(*editor, script, dir, "b.txt");
  ASSERT_EQ(err, "");
  EXPECT_EQ(tool->handles()[0].vertex, loop()[0]);
  EXPECT_EQ(tool->handles()[0].twistDegrees, 20);
  // Checked before anything runs: a bad subcommand names its line.
  std::vector<ScriptCommand> commands;
  const Status s =
      parseScriptText("boundary keep\nboundary handle set 0 twist 5\n", "bad.txt", editor->scriptTable(), commands);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("bad.txt:2"), std::string::npos) << s.message;
  EXPECT_FALSE(parseScriptText("boundary twist many\n", "bad.txt", editor->scriptTable(), commands).ok());
  EXPECT_FALSE(parseScriptText("boundary edges weighted -1\n", "bad.txt", editor->scriptTable(), commands).ok());
  EXPECT_NE(runScript(*editor, "boundary handle delete 7\n", dir), "");
}

TEST_F(BoundaryFixture, BadInputIsRefusedAndChangesNothing) {
  ASSERT_TRUE(tool->keep().ok());
  ASSERT_TRUE(tool->twistAll(10).ok());
  const BoundarySpec before = spec();
  const std::size_t depth = editor->undoDepth();
  // A target mesh with other vertices.
  writeCap(dir + "/other.obj", 9);
  Status s = tool->targetFromMesh(dir + "/other.obj");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("vertices"), std::string::npos) << s.message;
  EXPECT_FALSE(tool->targetFromMesh(dir + "/missing.obj").ok());
  // A tangent file naming an inner vertex, a zero tangent, garbage.
  int inner = 0;
  while (mesh().isBoundaryVertex[inner]) ++inner;
  std::ofstream(dir + "/inner.txt") << mesh().vertexToObj[inner] + 1 << " 1 0 0\n";
  s = tool->loadTangentFile(dir + "/inner.txt");
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message.find("inner.txt:1"), std::string::npos) << s.message;
  std::ofstream(dir + "/zero.txt") << mesh().vertexToObj[loop()[0]] + 1 << " 0 0 0\n";
  EXPECT_FALSE(tool->loadTangentFile(dir + "/zero.txt").ok());
  std::ofstream(dir + "/junk.txt") << "\x01\x02 tangent?\n";
  EXPECT_FALSE(tool->loadTangentFile(dir + "/junk.txt").ok());
  // Handles that do not exist, a handle on an inner vertex.
  EXPECT_FALSE(tool->setHandle(3, 1, 1).ok());
  EXPECT_FALSE(tool->deleteHandle(-1).ok());
  EXPECT_EQ(tool->addHandle(inner), -1);
  EXPECT_TRUE(spec() == before);
  EXPECT_EQ(editor->undoDepth(), depth);
  EXPECT_GT(editor->errorCount(), 0);
}

TEST(BoundaryTool, AClosedMeshHasNoBoundaryToEdit) {
  const std::string dir = tmpDir("boundary-closed");
  writeAssets(dir, 6);
  Editor editor(testSettings("", false));
  ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
  BoundaryTool* tool = editor.tool<BoundaryTool>();
  EXPECT_FALSE(tool->keep().ok());
  EXPECT_FALSE(tool->flatten().ok());
  EXPECT_EQ(tool->addHandle(0), -1);
  EXPECT_FALSE(editor.document().boundary.active);
  EXPECT_NE(runScript(editor, "boundary twist 10\n", dir), "");
  std::string why;
  EXPECT_FALSE((*editor.scriptTable().quantity("boundary-edge-angle-max"))(why));
  EXPECT_NE(why.find("no boundary"), std::string::npos);
}

} // namespace
} // namespace spin::app
