// Adding a tool (docs/architecture.md): the sample tool of sample_tool.{h,cpp} is registered with one line and
// touches nothing else of the editor; its key runs its action, the action runs by its id, its script command
// works, and its section of a session is written under "tools" and read back (a bad field named in full).

#include "keymap.h"
#include "sample_tool.h"
#include "ui_test_util.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <nlohmann/json.hpp>

#include <fstream>

namespace spin::app {
namespace {

using namespace spin::app::testing;

TEST(SampleTool, ItsKeyCountsAndItsSectionOfASessionReadsBack) {
  const std::string dir = tmpDir("sample_tool");
  writeAssets(dir);
  EditorSettings settings = testSettings("", false);
  settings.tools.push_back(makeTool<SampleTool>); // the one line that registers it
  {
    Editor editor(settings);
    ASSERT_TRUE(editor.openMesh(dir + "/sphere.obj").ok());
    SampleTool* sample = editor.tool<SampleTool>();
    ASSERT_NE(sample, nullptr);
    EXPECT_EQ(editor.tool("sample"), sample);
    EXPECT_EQ(shortcutOf(editor.actions(), "sample.count"), "K"); // its default key, in the keymap and Help
    EXPECT_TRUE(editor.handleKey(GLFW_KEY_K, 0));
    EXPECT_TRUE(editor.handleKey(GLFW_KEY_K, GLFW_MOD_SHIFT)); // plain keys ignore Shift
    EXPECT_TRUE(editor.perform("sample.count"));
    EXPECT_EQ(sample->count(), 3);
    EXPECT_EQ(runScript(editor,
                        "sample-note \"three and one\"\nkey K\nexpect sample-count == 4\naction sample.count\n"
                        "save-session s.spinpaint\n",
                        dir),
              "");
    EXPECT_EQ(sample->count(), 5);
  }
  std::ifstream in(dir + "/s.spinpaint");
  nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["tools"]["sample"], (nlohmann::json{{"count", 5}, {"note", "three and one"}}));
  {
    Editor editor(settings);
    ASSERT_TRUE(editor.openSession(dir + "/s.spinpaint").ok());
    EXPECT_EQ(editor.tool<SampleTool>()->count(), 5);
    EXPECT_EQ(editor.tool<SampleTool>()->note(), "three and one");

    // A bad field: the file and the field named, nothing of the session applied.
    j["tools"]["sample"]["count"] = -1;
    std::ofstream(dir + "/bad.spinpaint") << j.dump();
    editor.tool<SampleTool>()->setNote("kept");
    const Status s = editor.openSession(dir + "/bad.spinpaint");
    EXPECT_FALSE(s.ok());
    EXPECT_NE(s.message.find(dir + "/bad.spinpaint: tools.sample.count is -1, outside"), std::string::npos)
        << s.message;
    EXPECT_EQ(editor.tool<SampleTool>()->note(), "kept");
  }
  // An editor without the tool opens the session as well: the section is not its business.
  Editor plain(testSettings("", false));
  EXPECT_EQ(plain.tool("sample"), nullptr);
  EXPECT_FALSE(plain.actions().defined("sample.count"));
  EXPECT_TRUE(plain.openSession(dir + "/s.spinpaint").ok());
}

} // namespace
} // namespace spin::app
