// What the editor's own readers cost in memory (sessions and scripts), measured as test_reader_cost.cpp does
// for the core's: the peak of the heap while a file of n bytes is read, by this executable's own malloc
// (tests/core/heap_counter.cpp). Not in sanitizer builds. The multiples are in docs/testing.md, "Hostile inputs".

#include "heap_counter.h"
#include "script.h"
#include "session.h"
#include "session_json.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace spin::app {
namespace {

namespace fs = std::filesystem;

std::string tmp(const std::string& name) {
  const fs::path dir = fs::path(SPIN_TEST_TMP_DIR) / "reader_cost_app";
  fs::create_directories(dir);
  return (dir / name).string();
}

long long sizeOf(const std::string& path) {
  return static_cast<long long>(fs::file_size(path));
}

// A session as the editor writes it, of a mesh of 200000 faces painted with rho and a mask, and 20000
// boundary vertices with base tangents: its cost is the text and the arrays' doubles, never a JSON tree of them.
TEST(ReaderCostApp, ASessionCostsItsTextAndItsArrays) {
  SessionData s;
  s.meshPath = "/nowhere/mesh.obj";
  s.nFaces = 200000, s.nVertices = 100002;
  s.rho.resize(s.nFaces), s.mask.resize(s.nFaces);
  for (int f = 0; f < s.nFaces; ++f) s.rho[f] = 0.001 * (f % 1000) - 0.37, s.mask[f] = (f % 7) / 7.0;
  nlohmann::json base = nlohmann::json::array();
  for (long v = 1; v <= 20000; ++v) base.push_back({v, 0.6, 0.8, 1e-3 * v});
  s.tools["boundary"] = {{"active", true}, {"base", std::move(base)}};
  // The base's entries reach the boundary's reader as the session's arrays (session_json.h), as the tool reads them.
  std::size_t baseEntries = 0;
  SessionSchema schema;
  schema.sections.emplace_back("boundary", [&baseEntries](SessionIn& in) -> SessionRestore {
    if (in.find("base") && in.context().arrays) baseEntries = in.context().arrays->base.size();
    return nullptr;
  });
  const std::string path = tmp("large.spinpaint");
  ASSERT_TRUE(writeSession(path, s).ok());
  const long long n = sizeOf(path);
  const long long values = 8LL * (2 * s.nFaces) + 32LL * 20000; // what SessionData holds in the end
  SessionData back;
  const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(readSession(path, back, schema).ok()); });
  EXPECT_EQ(back.rho, s.rho);
  EXPECT_EQ(baseEntries, 20000u);
  std::printf("  session of %lld bytes: peak %lld bytes (%.2f n; what it holds: %.2f n)\n", n, cost,
              static_cast<double>(cost) / n, static_cast<double>(values) / n);
  EXPECT_LE(cost, 4 * n);
}

// The texts that cost the most for their size, each in a session that claims the largest mesh: one-digit
// numbers in rho (2 bytes each, more than the mesh's faces: read into doubles, then refused), three million
// empty objects in rho and two million values elsewhere (a tree of either would cost 20 to 40 bytes a byte:
// refused at the 2^20th value outside the arrays' numbers, whatever the session claims).
TEST(ReaderCostApp, ASessionOfTheCheapestNumbersCostsAFewTimesItsText) {
  const std::string head =
      "{\"format\": \"spinpaint-session\", \"version\": 1, \"mesh\": \"m.obj\", \"mesh_vertices\": 4, "
      "\"mesh_faces\": 1073741824, ";
  std::string rho = head + "\"rho\": [0";
  for (int i = 1; i < 5000000; ++i) rho += ",0";
  rho += "]}";
  std::string junk = head + "\"rho\": [0], \"junk\": [0";
  for (int i = 1; i < 2000000; ++i) junk += ",0";
  junk += "]}";
  std::string containers = head + "\"rho\": [{}";
  for (int i = 1; i < 3000000; ++i) containers += ",{}";
  containers += "]}";
  for (const auto& [name, text] : {std::pair<const char*, const std::string*>{"digits.spinpaint", &rho},
                                   {"containers.spinpaint", &containers},
                                   {"junk.spinpaint", &junk}}) {
    const std::string path = tmp(name);
    std::ofstream(path, std::ios::binary) << *text;
    const long long n = sizeOf(path);
    SessionData back;
    const long long cost = test::heapPeakWhile([&] { EXPECT_FALSE(readSession(path, back).ok()); });
    std::printf("  %s of %lld bytes: peak %lld bytes (%.2f n)\n", name, n, cost, static_cast<double>(cost) / n);
    EXPECT_LE(cost, 16 * n + (96 << 20)); // the fixed part: 2^20 values of a tree
  }
}

// A script: each word is kept as a string until it runs (a stroke's points, the longest lines a script has);
// words of one character cost the most for their text.
TEST(ReaderCostApp, AScriptCostsAFewTimesItsText) {
  ScriptTable table;
  table.add("stroke", {3, -1, {}, {}});
  std::string typical, tight;
  for (int line = 0; line < 20000; ++line) {
    typical += "stroke";
    for (int k = 0; k < 12; ++k) typical += " " + std::to_string(0.0123456 * (line % 97 + k));
    typical += "\n";
    tight += "stroke";
    for (int k = 0; k < 40; ++k) tight += " 1";
    tight += "\n";
  }
  for (const auto& [name, text] :
       {std::pair<const char*, const std::string*>{"typical.txt", &typical}, {"tight.txt", &tight}}) {
    const std::string path = tmp(name);
    std::ofstream(path, std::ios::binary) << *text;
    const long long n = sizeOf(path);
    std::vector<ScriptCommand> commands;
    const long long cost = test::heapPeakWhile([&] { EXPECT_TRUE(parseScript(path, table, commands).ok()); });
    EXPECT_EQ(commands.size(), 20000u);
    std::printf("  script %s of %lld bytes: peak %lld bytes (%.2f n)\n", name, n, cost, static_cast<double>(cost) / n);
    EXPECT_LE(cost, (name == std::string("tight.txt") ? 24 : 8) * n);
  }
}

} // namespace
} // namespace spin::app
