// Scripts (parsing against the editor's command table, running headless), the file browser and the recent list.

#include "file_dialog.h"
#include "script.h"
#include "ui_test_util.h"

#include <algorithm>

namespace spin::app {
namespace {

using namespace spin::app::testing;

// Scripts are checked whole before they run: every problem names its line.
TEST(Script, ParseChecksEveryLineBeforeRunning) {
  Editor editor(testSettings()); // the command table: the editor's and its tools'
  const ScriptTable& table = editor.scriptTable();
  std::vector<ScriptCommand> commands;
  ASSERT_TRUE(parseScriptText("# comment\n\nopen \"my mesh.obj\"  # trailing\nbrush radius 0.2 mode lower\n"
                              "stroke surface 0 0 1 1 0 0\nstroke screen 10 20 30 40\nexpect qmean < 1.1\nquit\n",
                              "s.txt", table, commands)
                  .ok());
  ASSERT_EQ(commands.size(), 6u);
  EXPECT_EQ(commands[0].args[0], "my mesh.obj");
  EXPECT_EQ(commands[0].line, 3);
  EXPECT_EQ(commands[2].args.size(), 7u);
  const std::pair<const char*, const char*> bad[] = {
      {"open a.obj\nexplode\n", "s.txt:2: unknown command 'explode'"},
      {"brush radius -1\n", "s.txt:1: radius must be > 0"},
      {"brush mode sideways\n", "s.txt:1: the brush mode is"},
      {"stroke surface 0 0\n", "s.txt:1: the points of a surface stroke have 3 numbers"},
      {"stroke sideways 0 0 1\n", "s.txt:1: a stroke is"},
      {"expect qmean ~ 1\n", "s.txt:1: the comparison is"},
      {"wait -3\n", "s.txt:1: the timeout"},
      {"open \"unclosed.obj\n", "s.txt:1: a quote is not closed"},
      {"undo now\n", "s.txt:1: 'undo' takes 0 argument(s), got 1"}};
  for (const auto& [text, expected] : bad) {
    commands.assign(1, ScriptCommand{});
    const Status s = parseScriptText(text, "s.txt", table, commands);
    EXPECT_FALSE(s.ok()) << text;
    EXPECT_EQ(s.message.rfind(expected, 0), 0u) << s.message;
    EXPECT_TRUE(commands.empty());
  }
}

// A script runs headless too (no renderer): strokes in surface coordinates, waits and expectations.
TEST(Script, RunsStrokesWaitsAndExpectationsOnAHeadlessEditor) {
  const std::string dir = tmpDir("script");
  writeAssets(dir);
  Editor editor(testSettings());
  std::vector<ScriptCommand> commands;
  ASSERT_TRUE(parseScriptText("open sphere.obj\nbrush radius 0.3 strength 0.5\nstroke surface 0 0 1 0.5 0 0.9\n"
                              "wait\nexpect converged == 1\nexpect rho-max > 0.4\nexpect undo-depth == 1\n"
                              "undo\nwait\nexpect rho-nonzero == 0\nexpect qmean > 5\nquit\nexpect never == 1\n",
                              "run.txt", editor.scriptTable(), commands)
                  .ok() == false); // 'never' is not a quantity: the whole script is refused
  ASSERT_TRUE(parseScriptText("open sphere.obj\nbrush radius 0.3 strength 0.5\nstroke surface 0 0 1 0.5 0 0.9\n"
                              "wait\nexpect converged == 1\nexpect rho-max > 0.4\nexpect undo-depth == 1\n"
                              "undo\nwait\nexpect rho-nonzero == 0\nexpect qmean > 5\n",
                              "run.txt", editor.scriptTable(), commands)
                  .ok());
  ScriptRunner runner(commands, "run.txt", dir);
  int frames = 0;
  while (runner.step(editor.scriptTable()) == ScriptRunner::State::Running && frames++ < 100000) {
    editor.pollSolver();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  ASSERT_EQ(runner.state(), ScriptRunner::State::Failed);
  EXPECT_EQ(runner.error().rfind("run.txt:11: expect: qmean is 1", 0), 0u) << runner.error(); // the last line
  EXPECT_EQ(runner.log().size(), 10u);
  EXPECT_GT(frames, 5); // the stroke and the waits took frames
}

TEST(FileDialog, ListsFoldersFirstAndFiltersByExtension) {
  const std::string dir = tmpDir("dialog");
  fs::create_directories(dir + "/sub");
  std::ofstream(dir + "/b.OBJ") << "";
  std::ofstream(dir + "/a.obj") << "";
  std::ofstream(dir + "/c.png") << "";
  std::ofstream(dir + "/.hidden.obj") << "";
  std::vector<DirEntry> entries;
  ASSERT_TRUE(listDirectory(dir, {".obj"}, false, entries).ok());
  ASSERT_EQ(entries.size(), 3u);
  EXPECT_TRUE(entries[0].isDirectory);
  EXPECT_EQ(entries[0].name, "sub");
  EXPECT_EQ(entries[1].name, "a.obj");
  EXPECT_EQ(entries[2].name, "b.OBJ");
  EXPECT_FALSE(listDirectory(dir + "/missing", {}, false, entries).ok());

  FileDialog dialog;
  dialog.open("Open", FileDialogMode::Open, {".obj"}, dir);
  EXPECT_EQ(dialog.directory(), fs::path(dir).lexically_normal().string());
  EXPECT_FALSE(dialog.submitPath("sub")); // a folder navigates
  EXPECT_EQ(fs::path(dialog.directory()).filename(), "sub");
  EXPECT_TRUE(dialog.goToParent());
  EXPECT_FALSE(dialog.submitPath("nothing.obj"));
  EXPECT_FALSE(dialog.error().empty());
  EXPECT_TRUE(dialog.submitPath("a.obj"));
  EXPECT_EQ(fs::path(dialog.path()).filename(), "a.obj");
  EXPECT_FALSE(dialog.isOpen());

  // Save: the extension is added, an existing file needs a second confirmation.
  dialog.open("Save", FileDialogMode::Save, {".obj"}, dir + "/a.obj");
  dialog.fileNameField() = "new";
  EXPECT_TRUE(dialog.accept());
  EXPECT_EQ(fs::path(dialog.path()).filename(), "new.obj");
  dialog.open("Save", FileDialogMode::Save, {".obj"}, dir + "/a.obj");
  EXPECT_FALSE(dialog.accept());
  EXPECT_TRUE(dialog.accept());
  EXPECT_EQ(fs::path(dialog.path()).filename(), "a.obj");
}

TEST(RecentFiles, KeepsEightNewestFirstWithoutDuplicates) {
  const std::string dir = tmpDir("recent");
  RecentFiles recent(dir + "/config/recent.txt");
  ASSERT_TRUE(recent.load().ok()); // missing file: empty
  for (int i = 0; i < 10; ++i) ASSERT_TRUE(recent.add(dir + "/m" + std::to_string(i) + ".obj").ok());
  ASSERT_TRUE(recent.add(dir + "/m5.obj").ok());
  RecentFiles reread(dir + "/config/recent.txt");
  ASSERT_TRUE(reread.load().ok());
  ASSERT_EQ(reread.paths().size(), 8u);
  EXPECT_EQ(fs::path(reread.paths()[0]).filename(), "m5.obj");
  EXPECT_EQ(fs::path(reread.paths()[1]).filename(), "m9.obj");
  EXPECT_EQ(std::count(reread.paths().begin(), reread.paths().end(), reread.paths()[0]), 1);
  for (const auto& entry : fs::directory_iterator(dir + "/config")) // no temporary file left behind
    EXPECT_EQ(entry.path().filename(), "recent.txt");
}

} // namespace
} // namespace spin::app
