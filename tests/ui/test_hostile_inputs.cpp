// The editor's input files (scripts, sessions, the recent-files list, the preferences) against hostile paths and
// contents: each a message naming the path, at once and in bounded memory, never a hang.

#include "file_dialog.h"
#include "preferences.h"
#include "script.h"
#include "session.h"
#include "session_json.h"
#include "ui_test_util.h"

#include <chrono>
#include <sys/stat.h>
#include <unistd.h>

namespace spin::app {
namespace {

using namespace spin::app::testing;

struct Hostile {
  std::string path, says;
};
std::vector<Hostile> hostilePaths(const std::string& dir) {
  const std::string fifo = dir + "/fifo.txt";
  EXPECT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  fs::create_directories(dir + "/folder.txt");
  return {
      {fifo, "FIFO"}, {"/dev/zero", "device"}, {dir + "/folder.txt", "folder"}, {dir + "/missing.txt", "not found"}};
}

// Fails the test (by ending the process) instead of hanging when a read blocks.
struct Deadline {
  explicit Deadline(unsigned seconds) { alarm(seconds); }
  ~Deadline() { alarm(0); }
};

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

TEST(HostileInputs, ScriptsSessionsAndTheRecentListReadOnlyRegularFiles) {
  const std::string dir = tmpDir("hostile_paths");
  const Deadline deadline(60);
  EditorSettings settings = testSettings();
  settings.autoSolve = false;
  Editor editor(settings);
  for (const Hostile& h : hostilePaths(dir)) {
    SCOPED_TRACE(h.path);
    const auto t0 = std::chrono::steady_clock::now();
    std::vector<ScriptCommand> commands(1);
    Status s = parseScript(h.path, editor.scriptTable(), commands);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_EQ(s.message.rfind(h.path + ": ", 0), 0u) << s.message;
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;
    EXPECT_TRUE(commands.empty());

    SessionData session;
    s = readSession(h.path, session);
    EXPECT_EQ(s.code, StatusCode::InvalidInput);
    EXPECT_EQ(s.message.rfind(h.path + ": ", 0), 0u) << s.message;
    EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;

    if (h.says != "not found") { // a missing list (preferences file) is an empty one (the defaults)
      RecentFiles recent(h.path);
      s = recent.load();
      EXPECT_FALSE(s.ok());
      EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;
      Preferences preferences;
      s = loadPreferences(h.path, preferences);
      EXPECT_FALSE(s.ok());
      EXPECT_NE(s.message.find(h.says), std::string::npos) << s.message;
    }
    EXPECT_LT(secondsSince(t0), 2.0);
  }
  // A script over 64 MB is refused by its size, before it is read.
  const std::string big = dir + "/big.txt";
  std::ofstream(big).close();
  ASSERT_EQ(truncate(big.c_str(), static_cast<off_t>(kMaxScriptBytes) + 1), 0); // sparse: no disk used
  std::vector<ScriptCommand> commands;
  const Status s = parseScript(big, editor.scriptTable(), commands);
  EXPECT_NE(s.message.find("more than the 64.0 MB"), std::string::npos) << s.message;
}

std::string session(const std::string& extra, int faces = 2, long long claimedFaces = -1) {
  std::string rho = "[";
  for (int f = 0; f < faces; ++f) rho += f ? ",0.5" : "0.5";
  return "{\"format\": \"spinpaint-session\", \"version\": 1, \"mesh\": \"m.obj\", \"mesh_vertices\": 4, "
         "\"mesh_faces\": " +
         std::to_string(claimedFaces < 0 ? faces : claimedFaces) + ", \"rho\": " + rho + "]" + extra + "}";
}

// A session's JSON is bounded by its size, whatever it claims: nesting deeper than 64 levels is refused from a
// pass that keeps nothing, rho's and mask's numbers go to arrays of doubles, and everything else may hold
// 2^20 values; a normal session still loads.
TEST(HostileInputs, SessionsBeyondWhatASessionHoldsAreRefusedQuickly) {
  const std::string dir = tmpDir("hostile_sessions");
  // The tools' sections are read by the tools' own readers (the editor's schema); what they accepted is looked
  // at through wrappers: the brush's radius, and the boundary's base as the session's arrays hold it.
  const Editor editor(testSettings("", false));
  SessionSchema schema = editor.sessionSchema();
  double radius = 0;
  std::vector<SessionBaseEntry> base;
  for (auto& [id, reader] : schema.sections) {
    if (id == "brush")
      reader = [real = reader, &radius](SessionIn& in) {
        SessionRestore restore = real(in);
        if (const nlohmann::json* r = in.find("radius"); r && in.ok()) radius = r->get<double>();
        return restore;
      };
    if (id == "boundary")
      reader = [real = reader, &base](SessionIn& in) {
        SessionRestore restore = real(in);
        if (in.ok() && in.find("base")) base = in.context().arrays->base;
        return restore;
      };
  }
  const auto readSession = [&schema](const std::string& path, SessionData& out) {
    return spin::app::readSession(path, out, schema);
  };
  SessionData s;
  std::ofstream(dir + "/good.spinpaint") << session(", \"brush\": {\"radius\": 0.25}");
  ASSERT_TRUE(readSession(dir + "/good.spinpaint", s).ok());
  EXPECT_EQ(s.nFaces, 2);
  EXPECT_EQ(radius, 0.25);

  // 100000 open brackets (a tree of them would cost 100000 arrays): refused at the 65th.
  std::ofstream(dir + "/deep.spinpaint") << session(", \"x\": " + std::string(100000, '['));
  auto t0 = std::chrono::steady_clock::now();
  Status st = readSession(dir + "/deep.spinpaint", s);
  EXPECT_LT(secondsSince(t0), 1.0);
  EXPECT_NE(st.message.find("nested deeper than 64 levels"), std::string::npos) << st.message;
  EXPECT_EQ(st.message.rfind(dir + "/deep.spinpaint: ", 0), 0u) << st.message;

  // Two million values under a key no session has, for a mesh of 2 faces and 4 vertices.
  std::string junk = ", \"junk\": [0";
  for (int i = 1; i < 2000000; ++i) junk += ",0";
  std::ofstream(dir + "/junk.spinpaint") << session(junk + "]");
  t0 = std::chrono::steady_clock::now();
  st = readSession(dir + "/junk.spinpaint", s);
  EXPECT_LT(secondsSince(t0), 10.0);
  EXPECT_NE(st.message.find("more than 1048576 JSON values besides rho, mask and boundary.base"), std::string::npos)
      << st.message;
  EXPECT_EQ(s.nFaces, 2); // left as it was
  // A session that claims the largest mesh gets no larger allowance for values outside its arrays.
  std::ofstream(dir + "/claims.spinpaint") << session(junk + "]", 2, 1 << 30);
  st = readSession(dir + "/claims.spinpaint", s);
  EXPECT_NE(st.message.find("more than 1048576 JSON values besides rho"), std::string::npos) << st.message;

  // A million objects in one array (nlohmann's callback parser rescans the array at each: hours) read in linear
  // time; an unknown key is ignored.
  std::string objects = ", \"junk\": [{}";
  for (int i = 1; i < 1000000; ++i) objects += ",{}";
  std::ofstream(dir + "/objects.spinpaint") << session(objects + "]");
  t0 = std::chrono::steady_clock::now();
  st = readSession(dir + "/objects.spinpaint", s);
  EXPECT_TRUE(st.ok()) << st.message;
  EXPECT_LT(secondsSince(t0), 10.0) << "quadratic?"; // 0.4 s alone

  // The arrays taken out of the tree are still checked element by element, and say which.
  const std::string bad[][2] = {
      {"{\"format\": \"spinpaint-session\", \"version\": 1, \"mesh\": \"m.obj\", \"mesh_vertices\": 4, "
       "\"mesh_faces\": 3, \"rho\": [0, \"x\", 1]}",
       "rho[1] is not a finite number"},
      {session(", \"mask\": [0.5, [1]]"), "mask[1] is not a number in [0, 1]"},
      {session(", \"mask\": [0.5]"), "mask does not hold mesh_faces (2) numbers"},
      {session(", \"boundary\": {\"base\": [[1, 1, 0, 0], [2, [1], 0, 0]]}"), "boundary.base[1] is not [vertex"},
      {session(", \"boundary\": {\"base\": [[1, 1, 0, 0], 7]}"), "boundary.base[1] is not [vertex"},
      {session(", \"boundary\": {\"base\": [[1.5, 1, 0, 0]]}"), "boundary.base[0] is not [vertex"},
      {session(", \"boundary\": {\"base\": {\"a\": 1}}"), "boundary.base is not an array"},
  };
  for (const auto& [text, says] : bad) {
    std::ofstream(dir + "/bad.spinpaint") << text;
    st = readSession(dir + "/bad.spinpaint", s);
    EXPECT_NE(st.message.find(says), std::string::npos) << text << "\n" << st.message;
  }
  std::ofstream(dir + "/base.spinpaint") << session(
      ", \"mask\": [0.25, 1], \"boundary\": {\"base\": [[1, 1, 0, 0], [3, 0, 0.5, 0]]}");
  st = readSession(dir + "/base.spinpaint", s);
  ASSERT_TRUE(st.ok()) << st.message;
  EXPECT_EQ(s.mask[0], 0.25);
  ASSERT_EQ(base.size(), 2u);
  EXPECT_EQ(base[1].v[0], 3);
  EXPECT_EQ(base[1].v[2], 0.5);

  // The budget follows the mesh: the same values as rho of a mesh that many faces have are a session.
  std::ofstream(dir + "/large.spinpaint") << session("", 2000000);
  ASSERT_TRUE(readSession(dir + "/large.spinpaint", s).ok());
  EXPECT_EQ(s.rho.size(), 2000000);
}

} // namespace
} // namespace spin::app
