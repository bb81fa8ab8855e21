// Irregular meshes (tests/data): what opens, what the report says, what the repair gives. Every mesh there
// draws (buildTriMeshReporting succeeds); those with problems report every one of them with its count, and
// after the repair they build strictly (one part each, or several parts that the per-part solve takes).

#include "spin/io/obj_io.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/tri_mesh.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace spin {
namespace {

namespace fs = std::filesystem;
const std::string kData = SPIN_TEST_DATA_DIR;

ObjModel read(const std::string& name) {
  ObjModel m;
  const Status s = readObj(kData + "/" + name, m);
  EXPECT_TRUE(s.ok()) << s.message;
  return m;
}

TriMesh reporting(const ObjModel& m) {
  TriMesh t;
  const Status s = buildTriMeshReporting(m, t);
  EXPECT_TRUE(s.ok()) << s.message;
  return t;
}

// The repaired model builds strictly, or fails only for having several parts.
TriMesh repairedMesh(const ObjModel& m, const RepairOptions& o, RepairReport& r, ObjModel* outModel = nullptr) {
  ObjModel fixed;
  const Status s = repairModel(m, o, fixed, r);
  EXPECT_TRUE(s.ok()) << s.message;
  TriMesh t = reporting(fixed);
  EXPECT_TRUE(t.problems.empty()) << t.problems.summary();
  if (outModel) *outModel = fixed;
  return t;
}

TEST(MeshProblems, EveryProblemIsReportedNotTheFirst) {
  const TriMesh t = reporting(read("zero_area.obj"));
  EXPECT_EQ(t.problems.count(ProblemKind::ZeroArea), 2); // a collinear triangle and a sliver on the top edge
  EXPECT_EQ(t.problems.count(ProblemKind::RepeatedVertex), 1);
  EXPECT_FALSE(t.solvable());
  const MeshProblem& zero = t.problems.problems[1];
  ASSERT_EQ(zero.kind, ProblemKind::ZeroArea);
  ASSERT_EQ(zero.examples.size(), 2u);
  EXPECT_GT(zero.examples[0].line, 0);
  EXPECT_EQ(zero.examples[0].text.rfind("line ", 0), 0u) << zero.examples[0].text; // no path: the UI shows it
  EXPECT_EQ(zero.examples[0].objVertices.size(), 3u);
  ASSERT_EQ(zero.examples[0].triangles.size(), 1u);
  EXPECT_LT(zero.examples[0].triangles[0], t.nFaces());
  // The strict build still refuses with the first of them.
  TriMesh strict;
  EXPECT_FALSE(buildTriMesh(read("zero_area.obj"), strict).ok());
}

TEST(MeshProblems, EachIrregularMeshReportsItsKind) {
  struct Case {
    const char* file;
    ProblemKind kind;
    int atLeast;
  };
  for (const Case& c :
       {Case{"flipped_part.obj", ProblemKind::InconsistentOrientation, 16},
        Case{"bowtie.obj", ProblemKind::NonManifoldVertex, 1}, Case{"fin.obj", ProblemKind::NonManifoldEdge, 1},
        Case{"mobius.obj", ProblemKind::InconsistentOrientation, 1}}) {
    const TriMesh t = reporting(read(c.file));
    EXPECT_GE(t.problems.count(c.kind), c.atLeast) << c.file << ": " << t.problems.summary();
    EXPECT_FALSE(t.solvable()) << c.file;
    EXPECT_TRUE(t.boundaryLoops.empty()) << c.file; // not walked on a broken surface
  }
  // Regular but unusual meshes have no problem.
  for (const char* file : {"torus.obj", "high_valence.obj", "duplicate_seams.obj"}) {
    const TriMesh t = reporting(read(file));
    EXPECT_TRUE(t.problems.empty()) << file << ": " << t.problems.summary();
    EXPECT_TRUE(t.solvable()) << file;
  }
  const TriMesh parts = reporting(read("two_parts.obj"));
  EXPECT_TRUE(parts.problems.empty());
  EXPECT_EQ(parts.nComponents, 2);
  ASSERT_EQ(parts.faceComponent.size(), static_cast<size_t>(parts.nFaces()));
  EXPECT_EQ(parts.faceComponent.front(), 0);
  EXPECT_EQ(parts.faceComponent.back(), 1);
}

TEST(MeshRepair, ZeroAreaAndRepeatedFacesAreDropped) {
  RepairReport r;
  const TriMesh t = repairedMesh(read("zero_area.obj"), RepairOptions(), r);
  EXPECT_EQ(r.droppedZeroAreaTriangles, 2);
  EXPECT_EQ(r.droppedRepeatedFaces, 1);
  EXPECT_EQ(t.nFaces(), 200); // the grid's 10 x 10 x 2
  EXPECT_TRUE(t.solvable());
}

TEST(MeshRepair, AFlippedBlockIsFlippedBack) {
  const ObjModel m = read("flipped_part.obj");
  RepairReport r;
  ObjModel fixed;
  const TriMesh t = repairedMesh(m, RepairOptions(), r, &fixed);
  EXPECT_EQ(r.flippedFaces, 32); // the smaller set is flipped: the block, not the rest
  EXPECT_EQ(t.nFaces(), 288);
  EXPECT_TRUE(t.solvable());
  EXPECT_EQ(t.nBoundaryLoops(), 1);
  // The positions and their order are untouched.
  ASSERT_EQ(fixed.positions.size(), m.positions.size());
  for (size_t i = 0; i < m.positions.size(); ++i) EXPECT_EQ(fixed.positions[i], m.positions[i]);
}

TEST(MeshRepair, ABowTieVertexIsSplitIntoOneVertexPerFan) {
  const ObjModel m = read("bowtie.obj");
  RepairReport r;
  ObjModel fixed;
  const TriMesh t = repairedMesh(m, RepairOptions(), r, &fixed);
  EXPECT_EQ(r.splitVertices, 1);
  EXPECT_EQ(fixed.positions.size(), m.positions.size() + 1);
  EXPECT_EQ(fixed.positions.back(), m.positions[0]); // the copy sits where the vertex was
  EXPECT_EQ(t.nComponents, 2);                       // two fans: two parts now
}

TEST(MeshRepair, AFinLosesItsThirdFace) {
  RepairReport r;
  const TriMesh t = repairedMesh(read("fin.obj"), RepairOptions(), r);
  EXPECT_EQ(r.droppedNonManifoldFaces, 1);
  EXPECT_EQ(t.nFaces(), 32);
  EXPECT_TRUE(t.solvable());
}

TEST(MeshRepair, AMoebiusStripIsReportedAndLeftOut) {
  ObjModel fixed;
  RepairReport r;
  const Status s = repairModel(read("mobius.obj"), RepairOptions(), fixed, r);
  EXPECT_FALSE(s.ok()); // nothing left
  EXPECT_EQ(r.nonOrientableParts, 1);
  EXPECT_NE(s.message.find("nothing is left"), std::string::npos) << s.message;
}

TEST(MeshRepair, WeldingClosesDuplicateSeams) {
  RepairOptions o;
  o.weld = true;
  RepairReport r;
  const TriMesh t = repairedMesh(read("duplicate_seams.obj"), o, r);
  EXPECT_TRUE(t.closed());
  EXPECT_EQ(t.genus, 0);
  EXPECT_EQ(t.nVertices(), 16 * 7 + 2); // rings and poles, each position once
  EXPECT_GT(r.weldedVertices, 0);
  EXPECT_TRUE(t.hasUV); // texture coordinates are per corner: the seam stays a seam in UV space
}

TEST(MeshRepair, PartsCanBeFilteredAndTheHeaderSaysWhatWasDone) {
  RepairOptions o;
  o.keepLargestPart = true;
  RepairReport r;
  ObjModel fixed;
  const ObjModel m = read("two_parts.obj");
  const TriMesh t = repairedMesh(m, o, r, &fixed);
  EXPECT_EQ(r.partsBefore, 2);
  EXPECT_EQ(r.partsAfter, 1);
  EXPECT_EQ(r.droppedParts, 1);
  EXPECT_EQ(t.nComponents, 1);
  EXPECT_EQ(fixed.materialNames, m.materialNames); // materials survive
  o = RepairOptions();
  o.minPartFaces = 10000;
  EXPECT_FALSE(repairModel(m, o, fixed, r).ok()); // everything below the limit: nothing left

  // The written OBJ says what was repaired.
  RepairReport zr;
  ObjModel z;
  ASSERT_TRUE(repairModel(read("zero_area.obj"), RepairOptions(), z, zr).ok());
  const std::string out = std::string(SPIN_TEST_TMP_DIR) + "/repaired_zero_area.obj";
  fs::create_directories(SPIN_TEST_TMP_DIR);
  std::vector<Eigen::Vector3d> positions = z.positions;
  ASSERT_TRUE(writeObj(out, z, positions).ok());
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(text.find("# Repaired by SpinPaint:"), std::string::npos);
  EXPECT_NE(text.find("#   dropped 2 zero-area triangles"), std::string::npos);
  // And reads back as a clean mesh.
  ObjModel back;
  TriMesh bt;
  EXPECT_TRUE(loadMesh(out, back, bt).ok());
}

// Coordinates near the double range: the box's diagonal overflows, so welding is left out (the fuzzer found
// the cell index's float-to-int overflow there) and the rest of the repair goes on.
TEST(MeshRepair, WeldingHugeCoordinatesIsLeftOut) {
  ObjModel m;
  m.positions = {{1e308, 0, 0}, {-1e308, 1, 0}, {0, 1e308, 0}, {1e308, 0, 0}};
  m.cornerV = {0, 1, 2, 3, 1, 2};
  m.cornerVT.assign(6, -1), m.cornerVN.assign(6, -1);
  m.polyStart = {0, 3, 6};
  m.polyMaterial = {-1, -1}, m.polyLine = {1, 2};
  RepairOptions o;
  o.weld = true;
  ObjModel fixed;
  RepairReport r;
  // (Their areas overflow too, so the triangles count as degenerate and nothing may be left: said, not a crash.)
  const Status s = repairModel(m, o, fixed, r);
  if (!s.ok()) {
    EXPECT_NE(s.message.find("nothing is left"), std::string::npos) << s.message;
  }
  EXPECT_EQ(r.weldedVertices, 0);
}

// A polygon that touches itself (1 5 4 1 2 7 5 4) splits into two loops, and the repair flips one of them. Ear
// clipping the reversed corners of the loop that folds along the x axis gives other triangles than the checked
// ones mirrored, one of them of no area (the OBJ fuzzer found it): the repair writes such a polygon as its checked
// triangles, so what it leaves has no problem and keeps every bit of area.
TEST(MeshRepair, AFlippedFoldedPolygonKeepsTheTrianglesTheRepairChecked) {
  ObjModel m;
  m.positions = {{0, 0, 0}, {0.5, 0, 0}, {5, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 1, 1}};
  m.cornerV = {0, 4, 3, 0, 1, 6, 4, 3};
  m.cornerVT.assign(8, -1), m.cornerVN.assign(8, -1);
  m.polyStart = {0, 8};
  m.polyMaterial = {-1}, m.polyLine = {7};
  ObjModel fixed;
  RepairReport r;
  ASSERT_TRUE(repairModel(m, RepairOptions(), fixed, r).ok());
  EXPECT_EQ(r.splitRepeatedFaces, 1);
  EXPECT_EQ(r.flippedFaces, 1);
  const TriMesh before = reporting(m), after = reporting(fixed);
  EXPECT_TRUE(after.problems.empty()) << after.problems.summary();
  EXPECT_EQ(after.nFaces(), 4);
  auto area = [](const TriMesh& t) {
    double a = 0;
    for (int f = 0; f < t.nFaces(); ++f)
      a += 0.5 * (t.V.row(t.F(f, 1)) - t.V.row(t.F(f, 0))).cross(t.V.row(t.F(f, 2)) - t.V.row(t.F(f, 0))).norm();
    return a;
  };
  EXPECT_NEAR(area(after), area(before), 1e-12);
}

TEST(MeshRepair, ACleanMeshComesBackUnchanged) {
  const ObjModel m = read("torus.obj");
  RepairReport r;
  ObjModel fixed;
  ASSERT_TRUE(repairModel(m, RepairOptions(), fixed, r).ok());
  EXPECT_FALSE(r.changedAnything());
  EXPECT_EQ(fixed.cornerV, m.cornerV);
  EXPECT_EQ(fixed.cornerVT, m.cornerVT);
}

} // namespace
} // namespace spin
