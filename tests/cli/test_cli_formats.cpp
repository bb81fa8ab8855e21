// The CLI on other mesh formats: every command that takes a mesh reads PLY, STL, OFF and glTF (told from the
// content), and -o writes as its extension says: a PLY from apply carries rho and Q per face (and colours).

#include "cli_test_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <sstream>
#include <string>

namespace {

using namespace spin::cli_test;

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(Cli, MeshFormatsInAndOut) {
  // OBJ -> PLY and glb (generate and repair write by extension), read back by info with the same counts.
  ASSERT_EQ(cli("generate icosphere --resolution 6 -o " + out("ico.ply")).code, 0);
  ASSERT_EQ(cli("repair " + out("uv.obj") + " -o " + out("uv.glb")).code, 0);
  const nlohmann::json obj = nlohmann::json::parse(cli("info " + out("ico.obj") + " --json").out);
  const CliRun ply = cli("info " + out("ico.ply") + " --json");
  ASSERT_EQ(ply.code, 0) << ply.err;
  EXPECT_EQ(nlohmann::json::parse(ply.out)["vertices"], obj["vertices"]);
  const CliRun glb = cli("info " + out("uv.glb") + " --json");
  ASSERT_EQ(glb.code, 0) << glb.err;
  EXPECT_EQ(nlohmann::json::parse(glb.out)["genus"], 0);

  // apply: a PLY in, a PLY out with rho and Q per face and vertex colours of Q; a glb out.
  const CliRun a = cli("apply " + out("ico.ply") + " --rho-const 0.3 -o " + out("bent.ply") + " --ply-colors q");
  ASSERT_EQ(a.code, 0) << a.err;
  const std::string bent = readAll(out("bent.ply"));
  const std::string header = bent.substr(0, bent.find("end_header"));
  for (const char* p :
       {"format binary_little_endian", "property double rho", "property double Q", "property uchar red"})
    EXPECT_NE(header.find(p), std::string::npos) << p;
  ASSERT_EQ(cli("apply " + out("ico.ply") + " --rho-const 0.3 -o " + out("bent.glb")).code, 0);
  EXPECT_EQ(readAll(out("bent.glb")).substr(0, 4), "glTF");
  EXPECT_EQ(cli("stats " + out("bent.ply") + " " + out("bent.glb") + " --json").code, 0);

  // An OFF named .obj reads as the OFF; a file of no format read says which are.
  std::ofstream(out("off.obj")) << "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
  const CliRun off = cli("info " + out("off.obj") + " --json");
  ASSERT_EQ(off.code, 0) << off.err;
  EXPECT_EQ(nlohmann::json::parse(off.out)["faces"], 4);
  std::ofstream(out("junk.glb"), std::ios::binary) << std::string("\x01\x02junk", 6);
  const CliRun junk = cli("info " + out("junk.glb"));
  EXPECT_EQ(junk.code, 3);
  EXPECT_NE(junk.err.find("OBJ, PLY, STL, OFF, glTF 2.0"), std::string::npos) << junk.err;
  EXPECT_EQ(cli("apply " + out("ico.ply") + " --rho-const 0.3 -o " + out("x.stl")).code, 2);
  EXPECT_EQ(cli("apply " + out("ico.ply") + " --rho-const 0.3 -o " + out("x.ply") + " --ply-colors blue").code, 2);
}

} // namespace
