// The CLI end to end: each command's outputs, exit codes and JSON (cli_test_util.h runs it).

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

TEST_F(Cli, ApplyWritesMeshAndStableJson) {
  const CliRun r = cli("apply " + out("uv.obj") + " --rho-const 0 -o " + out("same.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key : {"q_mean", "q_max", "eigenvalue", "eigen_residual", "iterations", "vertices", "faces",
                          "seconds", "boundary_loops", "genus", "poisson_residual", "converged"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"load", "setup", "update", "write"}) EXPECT_TRUE(j["seconds"].contains(key)) << key;
  for (const char* key : {"pattern", "analysis", "laplacian"}) EXPECT_TRUE(j["seconds"]["setup"].contains(key));
  for (const char* key : {"assembly", "factorization", "iterations", "poisson"})
    EXPECT_TRUE(j["seconds"]["update"].contains(key)) << key;
  EXPECT_EQ(j["vertices"], 12 * 24 - 24 + 2);
  EXPECT_NEAR(j["q_mean"].get<double>(), 1.0, 1e-9); // rho = 0: the identity
  EXPECT_TRUE(fs::exists(out("same.obj")));
  // So is a constant on this closed sphere: no set-up, no solve, and its eigenvalue is lambda = 1's.
  const CliRun c = cli("apply " + out("uv.obj") + " --rho-const 2.5 -o " + out("same2.obj") + " --json");
  ASSERT_EQ(c.code, 0) << c.err;
  const nlohmann::json jc = nlohmann::json::parse(c.out);
  EXPECT_EQ(jc["iterations"].get<int>(), 0);
  EXPECT_GT(jc["eigenvalue"].get<double>(), 0.0);
  EXPECT_EQ(jc["seconds"]["update"]["factorization"].get<double>(), 0.0);
  // ... returned as it is, bit for bit, with no set-up and no factorisation.
  EXPECT_EQ(j["seconds"]["setup"]["analysis"].get<double>(), 0.0);
  EXPECT_EQ(j["seconds"]["update"]["factorization"].get<double>(), 0.0);
  const auto vertexLines = [](const std::string& path) { // both by writeObj: equal doubles, equal text
    std::ifstream file(path);
    std::vector<std::string> lines;
    for (std::string line; std::getline(file, line);)
      if (line.rfind("v ", 0) == 0) lines.push_back(line);
    return lines;
  };
  EXPECT_EQ(vertexLines(out("uv.obj")), vertexLines(out("same.obj")));
  EXPECT_EQ(vertexLines(out("uv.obj")).size(), 12u * 24 - 24 + 2);

  // stats of the input against itself and against the output agree on Q = 1.
  const CliRun s = cli("stats " + out("uv.obj") + " " + out("same.obj") + " --json");
  ASSERT_EQ(s.code, 0) << s.err;
  const nlohmann::json js = nlohmann::json::parse(s.out);
  EXPECT_NEAR(js["q_mean"].get<double>(), 1.0, 1e-8);
  EXPECT_NEAR(js["area_change"].get<double>(), 0.0, 1e-8);
  EXPECT_NEAR(js["volume_change"].get<double>(), 0.0, 1e-8);
}

TEST_F(Cli, ApplyWithRhoFileDeforms) {
  // rho file with one value per face: positive on half the faces.
  const CliRun info = cli("info " + out("ico.obj") + " --json");
  ASSERT_EQ(info.code, 0) << info.err;
  const int nF = nlohmann::json::parse(info.out)["faces"];
  {
    std::ofstream f(out("rho.txt"));
    for (int i = 0; i < nF; ++i) f << (i < nF / 2 ? 2.0 : 0.0) << "\n";
  }
  const CliRun r = cli("apply " + out("ico.obj") + " --rho-file " + out("rho.txt") + " -o " + out("bumped.obj") +
                       " --json --place unit");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_LT(j["eigen_residual"].get<double>(), 1e-10);
  EXPECT_TRUE(j["converged"].get<bool>());
  const CliRun s = cli("stats " + out("ico.obj") + " " + out("bumped.obj") + " --json");
  ASSERT_EQ(s.code, 0);
  const nlohmann::json js = nlohmann::json::parse(s.out);
  EXPECT_NEAR(js["q_mean"].get<double>(), j["q_mean"].get<double>(), 1e-6); // the file holds what was solved
  EXPECT_GT(std::abs(js["volume_change"].get<double>()), 1e-3);             // and it changed shape
}

// The CLI runs itself again with glibc's heap in transparent huge pages where the kernel's THP mode is
// "madvise" (app/common/huge_page_heap.h), unless SPINPAINT_HEAP_PAGES is set; the result is the same.
TEST_F(Cli, ApplyRunsWithItsHeapInHugePages) {
  std::ifstream thp("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string mode;
  if (!std::getline(thp, mode) || mode.find("[madvise]") == std::string::npos)
    GTEST_SKIP() << "the kernel's THP mode is not madvise: " << mode;
  const int nF = nlohmann::json::parse(cli("info " + out("ico.obj") + " --json").out)["faces"];
  {
    std::ofstream f(out("rho5.txt"));
    for (int i = 0; i < nF; ++i) f << (i % 5 == 0 ? 1.0 : -0.25) << "\n";
  }
  const std::string args = "apply " + out("ico.obj") + " --rho-file " + out("rho5.txt") + " --json -o ";
  const CliRun on = cli(args + out("on.obj"), "env -u GLIBC_TUNABLES -u SPINPAINT_HEAP_PAGES");
  ASSERT_EQ(on.code, 0) << on.err;
  EXPECT_TRUE(nlohmann::json::parse(on.out)["huge_page_heap"].get<bool>());
  const CliRun off = cli(args + out("off.obj"), "env -u GLIBC_TUNABLES SPINPAINT_HEAP_PAGES=0");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_FALSE(nlohmann::json::parse(off.out)["huge_page_heap"].get<bool>());
  const CliRun own = cli(args + out("own.obj"), "env -u SPINPAINT_HEAP_PAGES GLIBC_TUNABLES=glibc.malloc.hugetlb=0");
  ASSERT_EQ(own.code, 0) << own.err;
  EXPECT_FALSE(nlohmann::json::parse(own.out)["huge_page_heap"].get<bool>()); // the user's tunable is kept
  const auto body = [](const std::string& path) {
    std::ifstream in(path);
    std::string all((std::istreambuf_iterator<char>(in)), {});
    return all.substr(all.find("\nv "));
  };
  EXPECT_EQ(body(out("on.obj")), body(out("off.obj")));
}

// --ordering-cache: the first apply stores the ordering, the second reads it and writes the same mesh; a
// folder that cannot be made is a warning, and the solve goes on.
TEST_F(Cli, ApplyKeepsTheOrderingInTheGivenCache) {
  const int nF = nlohmann::json::parse(cli("info " + out("ico.obj") + " --json").out)["faces"];
  {
    std::ofstream f(out("rho7.txt")); // not a constant: a constant on the closed icosphere is not solved
    for (int i = 0; i < nF; ++i) f << (i % 7 == 0 ? 1.0 : -0.2) << "\n";
  }
  const std::string base = "apply " + out("ico.obj") + " --rho-file " + out("rho7.txt") + " --json --ordering-cache ";
  const CliRun first = cli(base + out("orderings") + " -o " + out("a.obj"));
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_FALSE(nlohmann::json::parse(first.out)["seconds"]["setup"]["ordering_cached"].get<bool>());
  const CliRun second = cli(base + out("orderings") + " -o " + out("b.obj"));
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_TRUE(nlohmann::json::parse(second.out)["seconds"]["setup"]["ordering_cached"].get<bool>());
  const auto text = [](const std::string& path) {
    std::ifstream in(path);
    std::string all((std::istreambuf_iterator<char>(in)), {});
    return all.substr(all.find("\nv ")); // after the header, which names the output
  };
  EXPECT_EQ(text(out("a.obj")), text(out("b.obj")));

  std::ofstream(out("file")) << "x";
  const CliRun unwritable = cli(base + out("file") + "/orderings -o " + out("c.obj"));
  ASSERT_EQ(unwritable.code, 0) << unwritable.err;
  EXPECT_NE(unwritable.err.find("warning: --ordering-cache"), std::string::npos) << unwritable.err;
  EXPECT_FALSE(nlohmann::json::parse(unwritable.out)["seconds"]["setup"]["ordering_cached"].get<bool>());
}

TEST_F(Cli, FilterSmoothsRhoOverTheSurface) {
  const int nF = nlohmann::json::parse(cli("info " + out("ico.obj") + " --json").out)["faces"];
  {
    std::ofstream f(out("rho.txt"));
    for (int i = 0; i < nF; ++i) f << (i % 7 == 0 ? 3.0 : -0.5) << "\n";
  }
  const CliRun r = cli("filter " + out("ico.obj") + " --rho-file " + out("rho.txt") + " --lowpass 0.05 -o " +
                       out("low.txt") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["mean_after"].get<double>(), j["mean_before"].get<double>(), 1e-12);
  EXPECT_LT(j["dirichlet_after"].get<double>(), 0.5 * j["dirichlet_before"].get<double>());
  // The filtered rho is a valid rho file for apply.
  EXPECT_EQ(cli("apply " + out("ico.obj") + " --rho-file " + out("low.txt") + " -o " + out("f.obj")).code, 0);
  EXPECT_EQ(cli("filter " + out("ico.obj") + " --rho-file " + out("rho.txt") + " --lowpass -1 -o " + out("x.txt")).code,
            2);
  EXPECT_EQ(cli("filter " + out("ico.obj") + " --rho-file " + out("rho.txt") + " --unsharp 2 -o " + out("x.txt")).code,
            2);
  EXPECT_FALSE(fs::exists(out("x.txt")));
}

TEST_F(Cli, SpectrumListsRealEigenvaluesInGroupsOfFourAndWritesDiracSpheres) {
  const CliRun r = cli("spectrum " + out("ico.obj") + " --count 7 --spheres " + out("dirac") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::vector<double> e = j["eigenvalues"];
  ASSERT_EQ(e.size(), 28u);
  for (size_t i = 0; i < e.size(); ++i) {
    EXPECT_EQ(e[i], e[i - i % 4]); // groups of 4
    if (i) {
      EXPECT_LE(std::abs(e[i - 1]), std::abs(e[i]) + 1e-12); // ascending by |gamma|
    }
  }
  EXPECT_EQ(e[0], 0.0);
  EXPECT_NEAR(e[4], 1.0, 0.05); // the coarse sphere's first non-constant eigenvalue
  EXPECT_EQ(j["spheres"].size(), 6u);
  EXPECT_TRUE(fs::exists(out("dirac_006.obj")));
  EXPECT_EQ(cli("spectrum " + out("ico.obj") + " --count 0").code, 2);
}

TEST_F(Cli, BoundaryConditionsFromTheCommandLine) {
  // An open grid: 3 x 3 vertices, the middle one inside.
  {
    std::ofstream f(out("grid.obj"));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) f << "v " << j << " " << i << " 0\n";
    f << "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\nf 4 5 8\nf 4 8 7\nf 5 6 9\nf 5 9 8\n";
    std::ofstream(out("tangents.txt")) << "# vertex tx ty tz\n1 1 0 0.2\n3 0 2 0\n";
    std::ofstream(out("bad_tangents.txt")) << "5 1 0 0\n";
    std::ofstream(out("zero_tangents.txt")) << "1 0 0 0\n";
  }
  CliRun r = cli("apply " + out("grid.obj") + " --rho-const 0 --boundary keep -o " + out("k.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out)["q_mean"].get<double>(), 1.0, 1e-9);
  EXPECT_EQ(r.err.find("warning"), std::string::npos); // no free-boundary warning with a condition
  r = cli("apply " + out("grid.obj") + " --rho-const 0 -o " + out("f.obj"));
  EXPECT_NE(r.err.find("boundary loop"), std::string::npos);
  EXPECT_EQ(cli("apply " + out("grid.obj") + " --rho-const 0 --boundary rotate:15 -o " + out("r.obj")).code, 0);
  EXPECT_EQ(
      cli("apply " + out("grid.obj") + " --rho-const 0 --boundary file:" + out("tangents.txt") + " -o " + out("t.obj"))
          .code,
      0);
  r = cli("apply " + out("grid.obj") + " --rho-const 0 --boundary file:" + out("bad_tangents.txt") + " -o " +
          out("x.obj"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("not on the boundary"), std::string::npos) << r.err;
  r = cli("apply " + out("grid.obj") + " --rho-const 0 --boundary file:" + out("zero_tangents.txt") + " -o " +
          out("x.obj"));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find(":1:"), std::string::npos) << r.err;
  EXPECT_EQ(cli("apply " + out("grid.obj") + " --rho-const 0 --boundary sideways -o " + out("x.obj")).code, 2);
  // The edge mode: soft (default), exact or weighted:K, the tangent central (default) or outgoing; anything else
  // is a usage error.
  EXPECT_EQ(
      cli("apply " + out("grid.obj") + " --rho-const 0.5 --boundary keep --boundary-edges soft -o " + out("s.obj"))
          .code,
      0);
  EXPECT_EQ(
      cli("apply " + out("grid.obj") + " --rho-const 0 --boundary keep --boundary-edges loose -o " + out("y.obj")).code,
      2);
  r = cli("apply " + out("grid.obj") +
          " --rho-const 0 --boundary keep --boundary-edges weighted:10 "
          "--boundary-tangent outgoing -o " +
          out("w.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json jw = nlohmann::json::parse(r.out);
  EXPECT_EQ(jw["boundary_edges"], "weighted");
  EXPECT_EQ(jw["boundary_tangent"], "outgoing");
  EXPECT_EQ(jw["boundary_edge_weight"].get<double>(), 10.0);
  for (const char* bad : {"--boundary-edges weighted:0", "--boundary-edges weighted:x", "--boundary-tangent left"})
    EXPECT_EQ(cli("apply " + out("grid.obj") + " --rho-const 0 --boundary keep " + bad + " -o " + out("y.obj")).code, 2)
        << bad;
  EXPECT_FALSE(fs::exists(out("x.obj")));
}

TEST_F(Cli, ProjectFindsTheNearestSpinTransformation) {
  // The deformed copy: the icosphere stretched along x (not conformal).
  {
    std::ifstream in(out("ico.obj"));
    std::ofstream o(out("stretched.obj"));
    std::string line;
    while (std::getline(in, line)) {
      double x, y, z;
      if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3)
        o << "v " << 1.6 * x << " " << y << " " << z << "\n";
      else
        o << line << "\n";
    }
  }
  const CliRun r = cli("project " + out("ico.obj") + " " + out("stretched.obj") + " -o " + out("p.obj") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GT(j["q_mean_target"].get<double>(), 1.2);
  EXPECT_LT(j["q_mean"].get<double>(), 1.05); // far more conformal than the stretch it approximates
  EXPECT_TRUE(fs::exists(out("p.obj")));
  EXPECT_EQ(cli("project " + out("ico.obj") + " " + out("uv.obj") + " -o " + out("x.obj")).code, 3);
  EXPECT_EQ(cli("project " + out("ico.obj") + " " + out("stretched.obj") + " --blend 2 -o " + out("x.obj")).code, 2);
  EXPECT_FALSE(fs::exists(out("x.obj")));
}

TEST_F(Cli, FlowWritesEachStepWithFallingWillmoreEnergy) {
  // A curved cap: the upper part of the icosphere.
  {
    std::ifstream in(out("ico.obj"));
    std::vector<std::array<double, 3>> v;
    std::vector<std::string> faces;
    std::string line;
    while (std::getline(in, line)) {
      double x, y, z;
      if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) v.push_back({x, y, z});
      if (line.rfind("f ", 0) == 0) faces.push_back(line);
    }
    std::ofstream o(out("cap.obj"));
    for (const auto& p : v) o << "v " << p[0] << " " << p[1] << " " << p[2] << "\n";
    for (const std::string& f : faces) {
      int a, b, c;
      if (std::sscanf(f.c_str(), "f %d%*[^ ] %d%*[^ ] %d", &a, &b, &c) != 3) continue;
      if (v[a - 1][2] + v[b - 1][2] + v[c - 1][2] > 0.9) o << "f " << a << " " << b << " " << c << "\n";
    }
  }
  const CliRun r = cli("flow " + out("cap.obj") + " --steps 3 --dt 0.3 -o " + out("flow") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<double> w = nlohmann::json::parse(r.out)["willmore"];
  ASSERT_EQ(w.size(), 4u);
  for (size_t i = 1; i < w.size(); ++i) EXPECT_LT(w[i], w[i - 1]) << i;
  EXPECT_TRUE(fs::exists(out("flow_003.obj")));
  EXPECT_EQ(cli("flow " + out("cap.obj") + " --steps 0 --dt 0.3 -o " + out("x")).code, 2);
}

TEST_F(Cli, ValidateReproducesFigures8And12AsCsv) {
  const CliRun r = cli("validate -o " + out("validate") + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_GE(j["figure12_slope"].get<double>(), 0.9);
  std::ifstream fig8(out("validate/figure8_spectrum.csv")), fig12(out("validate/figure12_convergence.csv"));
  std::string line;
  int rows8 = 0, rows12 = 0;
  double worst = 0;
  while (std::getline(fig8, line))
    if (rows8++ > 0) {
      double g = 0, err = 0;
      int idx = 0, n = 0;
      ASSERT_EQ(std::sscanf(line.c_str(), "%d,%lf,%d,%lf", &idx, &g, &n, &err), 4) << line;
      if (std::abs(n) <= 5) worst = std::max(worst, err);
    }
  while (std::getline(fig12, line)) ++rows12;
  EXPECT_EQ(rows8, 121); // header + 120 quaternionic eigenvalues
  EXPECT_EQ(rows12, 6);  // header + 5 refinements
  EXPECT_LT(worst, 0.01);
}

} // namespace

#ifdef SPIN_HAVE_RENDER
namespace {
TEST_F(Cli, RenderWritesAPictureWithoutADisplay) {
  const CliRun r = cli("render " + out("uv.obj") + " --rho-const 0.5 --view checker --size 160x120 -o " + out("p.png"));
  ASSERT_EQ(r.code, 0) << r.err;
  // A real PNG of the requested size (IHDR width and height, big-endian at bytes 16..23).
  std::ifstream in(out("p.png"), std::ios::binary);
  std::string head(24, '\0');
  in.read(&head[0], 24);
  ASSERT_EQ(head.substr(1, 3), "PNG");
  auto be32 = [&](int at) {
    return (uint8_t(head[at]) << 24) | (uint8_t(head[at + 1]) << 16) | (uint8_t(head[at + 2]) << 8) |
           uint8_t(head[at + 3]);
  };
  EXPECT_EQ(be32(16), 160u);
  EXPECT_EQ(be32(20), 120u);
  EXPECT_EQ(cli("render " + out("uv.obj") + " --view nope -o " + out("q.png")).code, 2);
  EXPECT_EQ(cli("render " + out("uv.obj") + " --size 0x5 -o " + out("q.png")).code, 2);
  EXPECT_EQ(cli("render " + out("missing.obj") + " -o " + out("q.png")).code, 3);
  EXPECT_FALSE(fs::exists(out("q.png")));
}
} // namespace
#endif
