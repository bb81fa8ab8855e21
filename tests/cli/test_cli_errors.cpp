// The CLI on bad requests and bad files: usage errors, refused inputs and outputs, results that are not
// finite, writes that fail part way (cli_test_util.h runs it).

#include "cli_test_util.h"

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
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace spin::cli_test;

// Every command answers --help with its own usage and exit 0.
TEST_F(Cli, EveryCommandAnswersHelp) {
  for (const char* c :
       {"apply", "filter", "spectrum", "project", "flow", "validate", "stats", "info", "repair", "generate"}) {
    const CliRun r = cli(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find(std::string("spinpaint-cli ") + c), std::string::npos) << c << ": " << r.out;
  }
}

TEST_F(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(cli("").code, 2);
  EXPECT_EQ(cli("frobnicate").code, 2);
  EXPECT_EQ(cli("apply " + out("uv.obj") + " -o " + out("x.obj")).code, 2); // no rho source
  EXPECT_EQ(cli("apply " + out("uv.obj") + " --rho-const 1 --rho-file f -o " + out("x.obj")).code, 2);
  EXPECT_EQ(cli("apply " + out("uv.obj") + " --rho-const 1 --variant magic -o " + out("x.obj")).code, 2);
  EXPECT_EQ(cli("apply " + out("uv.obj") + " --rho-const 1 --bogus -o " + out("x.obj")).code, 2);
  EXPECT_EQ(cli("apply " + out("uv.obj") + " --rho-const 1 --tolerance -1 -o " + out("x.obj")).code, 2);
  EXPECT_FALSE(fs::exists(out("x.obj")));
  EXPECT_EQ(cli("--help").code, 0);
}

TEST_F(Cli, BadInputExitsThreeAndWritesNothing) {
  {
    std::ofstream(out("bad_index.obj")) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n";
    std::ofstream(out("empty.obj")) << "# nothing\nv 0 0 0\n";
    std::ofstream(out("short_rho.txt")) << "1\n2\n";
  }
  struct Case {
    std::string args, needle;
  };
  // Each malformed mesh: its contents and a word its message must contain.
  const std::vector<std::pair<std::string, std::string>> meshes = {
      {"v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n", "bad_nan.obj:3"},
      {"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n", "zero-area"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2\n", "repeats vertex"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n", "non-manifold edge"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 3 4\n", "inconsistent orientation"},
      {"v 0 0 0\nv 1 0 0\nf 1 2\n", "fewer than 3"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/2 3/1\n", "texture coordinate"},
  };
  std::vector<Case> cases;
  for (size_t i = 0; i < meshes.size(); ++i) {
    const std::string name = i == 0 ? "bad_nan.obj" : "bad_" + std::to_string(i) + ".obj";
    std::ofstream(out(name)) << meshes[i].first;
    cases.push_back({"apply " + out(name) + " --rho-const 0", meshes[i].second});
  }
  const std::vector<Case> more = {
      {"apply " + out("missing.obj") + " --rho-const 0", "missing.obj"},
      {"apply " + out("bad_index.obj") + " --rho-const 0", "bad_index.obj:4"},
      {"apply " + out("empty.obj") + " --rho-const 0", "no faces"},
      {"apply " + out("ico.obj") + " --rho-image " + out("nope.png"), "nope.png"},
      {"apply " + out("ico.obj") + " --rho-file " + out("short_rho.txt"), "2 values"},
  };
  cases.insert(cases.end(), more.begin(), more.end());
  for (const Case& c : cases) {
    fs::remove(out("never.obj"));
    const CliRun r = cli(c.args + " -o " + out("never.obj"));
    EXPECT_EQ(r.code, 3) << c.args << "\n" << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out("never.obj"))) << c.args;
  }
  // An image needs texture coordinates.
  {
    std::ofstream f(out("img.pgm"), std::ios::binary);
    f << "P5\n1 1\n255\n" << static_cast<char>(200);
  }
  const CliRun r = cli("apply " + out("ico.obj") + " --rho-image " + out("img.pgm") + " -o " + out("never.obj"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("texture coordinates"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out("never.obj")));
  // stats needs the same mesh twice.
  EXPECT_EQ(cli("stats " + out("uv.obj") + " " + out("ico.obj")).code, 3);
}

// Meshes with problems: info lists every kind with counts (and exits 0: the mesh draws), apply refuses with the
// first and the totals, repair writes a mesh that solves and a report of its steps, apply --repair does both in
// one go; a mesh of two parts is solved part by part.
TEST_F(Cli, InfoReportsProblemsAndRepairFixesThem) {
  const std::string data = SPIN_TEST_DATA_DIR;
  CliRun r = cli("info " + data + "/zero_area.obj --json");
  ASSERT_EQ(r.code, 0) << r.err;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_FALSE(j["solvable"].get<bool>());
  std::map<std::string, int> counts;
  for (const auto& p : j["problems"]) {
    counts[p["kind"].get<std::string>()] = p["count"].get<int>();
    EXPECT_FALSE(p["examples"].empty());
    EXPECT_GT(p["examples"][0]["line"].get<int>(), 0);
  }
  EXPECT_EQ(counts["zero_area"], 2);
  EXPECT_EQ(counts["repeated_vertex"], 1);
  // Boundary loops and genus are not counted while there are problems (a 0 would read as a closed surface).
  EXPECT_TRUE(j["boundary_loops"].is_null());
  EXPECT_TRUE(j["genus"].is_null());
  r = cli("info " + data + "/zero_area.obj");
  EXPECT_NE(r.out.find("boundary loops not counted until the problems are repaired"), std::string::npos) << r.out;

  r = cli("apply " + data + "/zero_area.obj --rho-const 0 -o " + out("never.obj"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("in all: 1 faces that repeat a vertex, 2 zero-area faces"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out("never.obj")));

  r = cli("repair " + data + "/flipped_part.obj -o " + out("fixed.obj") + " --report " + out("report.json"));
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(std::ifstream(out("report.json")));
  EXPECT_EQ(j["flipped_faces"].get<int>(), 32);
  EXPECT_FALSE(j["problems_before"].empty());
  EXPECT_TRUE(j["problems_after"].empty());
  r = cli("info " + out("fixed.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(nlohmann::json::parse(r.out)["solvable"].get<bool>());

  r = cli("apply " + data + "/zero_area.obj --rho-const 0 --repair --json -o " + out("za.obj"));
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["repair"]["dropped_zero_area_triangles"].get<int>(), 2);
  EXPECT_EQ(j["faces"].get<int>(), 200);
  EXPECT_NE(r.err.find("repair: dropped 2 zero-area triangles"), std::string::npos) << r.err;

  r = cli("apply " + data + "/two_parts.obj --rho-const 0.3 --json -o " + out("two.obj"));
  ASSERT_EQ(r.code, 0) << r.err;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["components"].get<int>(), 2);
  r = cli("apply " + data + "/two_parts.obj --rho-const 0.3 --largest-part --json -o " + out("one.obj"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out)["components"].get<int>(), 1);
  EXPECT_EQ(cli("apply " + data + "/two_parts.obj --rho-const 0 --weld -o " + out("x.obj")).code, 2); // needs --repair
}

// A result never silently replaces its input: -o naming the input (by any path) is a usage error, unless asked.
TEST_F(Cli, AnOutputThatIsTheInputIsRefused) {
  const std::string before = [&] {
    std::ifstream in(out("ico.obj"));
    return std::string(std::istreambuf_iterator<char>(in), {});
  }();
  CliRun r = cli("apply " + out("ico.obj") + " --rho-const 0.1 -o " + gDir + "/./ico.obj");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("would replace the input"), std::string::npos) << r.err;
  EXPECT_EQ(cli("repair " + out("ico.obj") + " -o " + out("ico.obj")).code, 2);
  EXPECT_EQ(cli("project " + out("ico.obj") + " " + out("uv.obj") + " -o " + out("uv.obj")).code, 2);
  {
    std::ifstream in(out("ico.obj"));
    EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), before);
  }
  r = cli("apply " + out("ico.obj") + " --rho-const 0.1 --overwrite-input -o " + out("ico.obj"));
  EXPECT_EQ(r.code, 0) << r.err;
  // The refusal is one line, without the usage text.
  r = cli("repair " + out("ico.obj") + " -o " + out("ico.obj"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

// Every command that writes refuses to write over one of its inputs, spelled any way: render's picture over the
// mesh, flow's steps and spectrum's spheres over an input named like one of them, apply over its tangent file.
TEST_F(Cli, NoCommandWritesOverItsInput) {
  ASSERT_EQ(cli("generate icosphere --resolution 3 -o " + out("x_001.obj")).code, 0);
  const auto contents = [&](const std::string& name) {
    std::ifstream in(out(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  const std::string mesh = contents("x_001.obj"), ico = contents("ico.obj");
  std::ofstream(out("t.txt")) << "# no tangents\n";
  const std::string tangents = contents("t.txt");
  const std::vector<std::string> commands = {
#ifdef SPIN_HAVE_RENDER
      "render " + out("ico.obj") + " -o " + out("ico.obj"),
      "render " + out("ico.obj") + " -o " + gDir + "/../" + fs::path(gDir).filename().string() + "/ico.obj",
#endif
      "flow " + out("x_001.obj") + " --steps 1 --dt 0.01 -o " + out("x"),
      "flow " + out("x_001.obj") + " --steps 3 --dt 0.01 -o " + gDir + "/./x",
      "spectrum " + out("x_001.obj") + " --count 4 --spheres " + out("x"),
      "apply " + out("ico.obj") + " --rho-const 0 --boundary file:" + out("t.txt") + " -o " + out("t.txt"),
  };
  for (const std::string& c : commands) {
    const CliRun r = cli(c);
    EXPECT_EQ(r.code, 2) << c << "\n" << r.err;
    EXPECT_NE(r.err.find("would replace the input"), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err; // one line, no usage text
  }
  EXPECT_EQ(contents("x_001.obj"), mesh);
  EXPECT_EQ(contents("ico.obj"), ico);
  EXPECT_EQ(contents("t.txt"), tangents);
  // An input that is not one of the outputs is fine: step 2 of a run of 1 step is not written.
  ASSERT_EQ(cli("generate icosphere --resolution 3 -o " + out("y_002.obj")).code, 0);
  EXPECT_EQ(cli("flow " + out("y_002.obj") + " --steps 1 --dt 0.01 -o " + out("y")).code, 0);
}

// The files the CLI reads beside the mesh (--rho-file, --rho-image, --boundary file:) are read only when they
// are regular files: a FIFO with no writer, a device, a folder or a missing path is bad input (exit 3) naming the
// path, at once; a tangent file that cannot be read is never taken for an empty one.
TEST_F(Cli, InputFilesThatAreNotRegularFilesAreRefused) {
  const std::string fifo = out("fifo.txt");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(out("folder.txt"));
  const std::vector<std::pair<std::string, std::string>> paths = {
      {fifo, "FIFO"}, {"/dev/zero", "device"}, {out("folder.txt"), "folder"}, {out("missing.txt"), "not found"}};
  {
    std::ofstream f(out("grid.obj"));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) f << "v " << j << " " << i << " 0\n";
    f << "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\nf 4 5 8\nf 4 8 7\nf 5 6 9\nf 5 9 8\n";
  }
  for (const auto& [path, says] : paths)
    for (const std::string& c :
         {"apply " + out("ico.obj") + " --rho-file " + path, "apply " + out("ico.obj") + " --rho-image " + path,
          "filter " + out("ico.obj") + " --rho-file " + path,
          "apply " + out("grid.obj") + " --rho-const 0 --boundary file:" + path, "info " + path}) {
      const auto t0 = std::chrono::steady_clock::now();
      // timeout: a read that blocks fails the test (exit 124) instead of hanging it.
      const CliRun q = cli(c + (c.rfind("info", 0) == 0 ? "" : " -o " + out("never.obj")), "timeout 20");
      EXPECT_EQ(q.code, 3) << c << "\n" << q.err;
      EXPECT_NE(q.err.find(path), std::string::npos) << q.err;
      EXPECT_NE(q.err.find(says), std::string::npos) << q.err;
      EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0) << c;
      EXPECT_FALSE(fs::exists(out("never.obj"))) << c;
    }
}

// filter never writes rho that is not finite: a gain, a filter or a scale that overflows is an error (exit 4)
// naming the step, and the file is not written; nor is a summary that overflows printed as inf or nan.
TEST_F(Cli, FilterRefusesResultsThatAreNotFinite) {
  const int nF = nlohmann::json::parse(cli("info " + out("uv.obj") + " --json").out)["faces"];
  {
    std::ofstream huge(out("huge.txt")), small(out("small.txt"));
    for (int i = 0; i < nF; ++i) {
      huge << (i % 2 ? 1e308 : -1e308) << "\n";
      small << (i % 3 ? 0.5 : -0.25) << "\n";
    }
  }
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--rho-file " + out("huge.txt") + " --gain 10", "--gain 10"},
      // So long a time that the areas are lost in rounding: the factorisation fails, or its result is refused.
      {"--rho-file " + out("small.txt") + " --lowpass 1e300", ""},
      {"--rho-file " + out("huge.txt") + " --unsharp 1e308,1", "--unsharp"},
      {"--rho-image " + out("gray.pgm") + " --scale 1e300 --gain 1e10", "--gain 1e+10"},
      {"--rho-file " + out("small.txt") + " --gain 1e300", "Dirichlet energy"}, // finite rho, its energy is not
      {"--rho-file " + out("huge.txt"), "mean of rho before"},
  };
  {
    std::ofstream f(out("gray.pgm"), std::ios::binary);
    f << "P5\n1 1\n255\n" << static_cast<char>(200);
  }
  for (const auto& [args, says] : cases) {
    fs::remove(out("never.txt"));
    const CliRun r = cli("filter " + out("uv.obj") + " " + args + " -o " + out("never.txt"));
    EXPECT_EQ(r.code, 4) << args << "\n" << r.err << r.out;
    EXPECT_NE(r.err.find(says), std::string::npos) << r.err;
    if (!says.empty()) {
      EXPECT_NE(r.err.find("nothing is written"), std::string::npos) << r.err;
    }
    EXPECT_EQ(r.out.find("nan"), std::string::npos) << r.out;
    EXPECT_EQ(r.out.find("inf"), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(out("never.txt"))) << args;
  }
}

// The quality of a tiny mesh is a number, not inf: a sphere of radius 1e-50 deformed by rho = 0 has Q = 1.
TEST_F(Cli, QualityOfATinyMeshIsFinite) {
  std::ifstream in(out("ico.obj"));
  std::ofstream tiny(out("tiny.obj"));
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("v ", 0) == 0) {
      double x, y, z;
      ASSERT_EQ(std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z), 3);
      char text[128];
      std::snprintf(text, sizeof text, "v %.17g %.17g %.17g", x * 1e-50, y * 1e-50, z * 1e-50);
      line = text;
    }
    tiny << line << "\n";
  }
  tiny.close();
  const CliRun r = cli("apply " + out("tiny.obj") + " --rho-const 0 -o " + out("t.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["q_mean"].is_number()) << r.out;
  EXPECT_NEAR(j["q_mean"].get<double>(), 1.0, 1e-6);
  EXPECT_NEAR(j["q_max"].get<double>(), 1.0, 1e-6);
}

// A multi-file command that fails part-way leaves every file as it was: flow's third step cannot be written (a
// folder has its name), so no step is written, and a step file from an earlier run keeps its contents.
TEST_F(Cli, AFlowThatFailsPartWayLeavesNoStep) {
  ASSERT_EQ(cli("generate icosphere --resolution 4 -o " + out("s.obj")).code, 0);
  fs::create_directories(out("step_003.obj"));
  std::ofstream(out("step_001.obj")) << "# an earlier run\n";
  const CliRun r = cli("flow " + out("s.obj") + " --steps 4 --dt 0.1 -o " + out("step"));
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("a folder has that name"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("no step is written"), std::string::npos) << r.err;
  std::ifstream earlier(out("step_001.obj"));
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(earlier), {}), "# an earlier run\n");
  EXPECT_FALSE(fs::exists(out("step_002.obj")));
  EXPECT_FALSE(fs::exists(out("step_004.obj")));
  for (const auto& e : fs::directory_iterator(gDir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-spinpaint-"), std::string::npos) << e.path();
}

// validate writes its tables, meshes and scripts as one set: a file that cannot be written (a folder has the name
// of the last figure's table) leaves none of the others, and a folder the run made is removed again.
TEST_F(Cli, AValidateThatFailsPartWayLeavesNoFile) {
  fs::create_directories(out("vb/figures_boundary.csv"));
  CliRun r = cli("validate --boundary-only -o " + out("vb"));
  EXPECT_EQ(r.code, 5) << r.err;
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(out("vb"))) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"figures_boundary.csv"});
  fs::remove(out("vb/figures_boundary.csv"));
  r = cli("validate --boundary-only -o " + out("vb"));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out("vb/figure17_t100.obj")));
  EXPECT_TRUE(fs::exists(out("vb/figures_boundary.csv")));
}

TEST_F(Cli, UnwritableOutputExitsFiveAndLeavesNothing) {
  const CliRun r = cli("apply " + out("ico.obj") + " --rho-const 0 -o " + out("no/such/dir/out.obj"));
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_FALSE(fs::exists(out("no")));
  // A read-only output is kept as it is, and a kept mode is the old file's.
  std::ofstream(out("kept.obj")) << "# read-only\n";
  fs::permissions(out("kept.obj"), fs::perms::owner_read | fs::perms::group_read);
  const CliRun k = cli("apply " + out("ico.obj") + " --rho-const 0 -o " + out("kept.obj"));
  EXPECT_EQ(k.code, 5) << k.err;
  EXPECT_NE(k.err.find("read-only (mode 0440)"), std::string::npos) << k.err;
  std::ifstream kept(out("kept.obj"));
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(kept), {}), "# read-only\n");
  fs::permissions(out("kept.obj"), fs::perms::owner_write, fs::perm_options::add);
  ASSERT_EQ(cli("apply " + out("ico.obj") + " --rho-const 0 -o " + out("kept.obj")).code, 0);
  EXPECT_EQ(fs::status(out("kept.obj")).permissions(),
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
}

} // namespace
