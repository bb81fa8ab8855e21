// The documentation against the code, so that neither drifts: every CLI command and option is in docs/cli.md,
// every script command and `expect` quantity in docs/scripting.md, the README stays a page a newcomer reads
// (at most 200 lines, the two commands first), and the demo output it quotes is what the CLI prints now.

#include "editor.h"
#include "spin/solver/variants.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const fs::path kSource = SPIN_SOURCE_DIR;

/// Whether `doc` has `name` as a code span's first word: `name`, `name ARGS...` or `name|...`.
bool documentsCode(const std::string& doc, const std::string& name) {
  for (std::size_t at = doc.find("`" + name); at != std::string::npos; at = doc.find("`" + name, at + 1)) {
    const std::size_t after = at + 1 + name.size();
    if (after >= doc.size()) continue;
    const char c = doc[after];
    if (c == '`' || c == ' ' || c == '|' || c == '=' || c == '[' || c == ',') return true;
  }
  return false;
}

std::string run(const std::string& command, int& rc) {
  std::string out;
  FILE* p = popen((command + " 2>&1").c_str(), "r");
  if (!p) return rc = -1, out;
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), p)) out.append(buffer.data(), n);
  rc = pclose(p);
  return out;
}

TEST(Docs, EveryCliCommandAndOptionIsInCliMd) {
  const std::string doc = readFile(kSource / "docs" / "cli.md");
  ASSERT_FALSE(doc.empty()) << "docs/cli.md is missing";
  // The commands: the usage's "spinpaint-cli NAME" lines come from the command table itself.
  int rc = 0;
  const std::string usage = run(std::string(SPIN_CLI) + " --help", rc);
  ASSERT_EQ(rc, 0) << usage;
  std::set<std::string> commands;
  const std::regex commandLine(R"(^  spinpaint-cli ([a-z]+))");
  std::istringstream lines(usage);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, commandLine)) commands.insert(m[1]);
  }
  EXPECT_GE(commands.size(), 11u) << usage;
  for (const std::string& c : commands)
    EXPECT_NE(doc.find("## `" + c + "`"), std::string::npos) << "docs/cli.md has no '## `" << c << "`' section";
  // The options: every "--option" string the CLI's sources compare or print.
  const std::regex option(R"re("(--[a-z0-9][a-z0-9-]*))re");
  std::set<std::string> options;
  for (const auto& entry : fs::directory_iterator(kSource / "app" / "cli")) {
    const std::string text = readFile(entry.path());
    for (auto it = std::sregex_iterator(text.begin(), text.end(), option); it != std::sregex_iterator(); ++it)
      options.insert((*it)[1]);
  }
  EXPECT_GE(options.size(), 40u);
  for (const std::string& o : options) EXPECT_TRUE(documentsCode(doc, o)) << o << " is not in docs/cli.md";
}

// The recipe "Adding a solver variant" (docs/architecture.md) against the code: every variant of the table has
// its own file core/solver/src/variant_NAME.cpp defining its entry, one line of the list in variants.cpp, and no
// other file of the solver names it; the recipe has the three steps it says, and the user docs name every
// variant.
TEST(Docs, TheVariantRecipeIsWhatAVariantTouches) {
  const fs::path src = kSource / "core" / "solver" / "src";
  const std::string list = readFile(src / "variants.cpp");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(src))
    files += entry.path().filename().string().rfind("variant_", 0) == 0;
  EXPECT_EQ(files, static_cast<int>(spin::variantTable().size())) << "one variant_NAME.cpp per variant";
  for (const spin::VariantInfo& v : spin::variantTable()) {
    const std::string name = v.name;
    const std::string own = readFile(src / ("variant_" + name + ".cpp"));
    EXPECT_NE(own.find("const Variant& " + name + "Variant()"), std::string::npos) << name << ": no own file";
    EXPECT_NE(list.find("&" + name + "Variant()"), std::string::npos) << name << " is not in variants.cpp";
    // The solver's other sources reach the variant through the table, never by its enum value.
    for (const auto& entry : fs::directory_iterator(src)) {
      const std::string file = entry.path().filename().string();
      if (file.rfind("variant", 0) == 0) continue;
      const std::string text = readFile(entry.path());
      for (const char* id : {"EigenVariant::Generalized", "EigenVariant::SpinXForm"})
        EXPECT_EQ(text.find(id), std::string::npos) << file << " names " << id;
    }
    for (const char* doc : {"cli.md", "editor.md", "python.md", "method.md"})
      EXPECT_NE(readFile(kSource / "docs" / doc).find(name), std::string::npos) << doc << " does not name " << name;
  }
  const std::string arch = readFile(kSource / "docs" / "architecture.md");
  const std::size_t at = arch.find("## Adding a solver variant"), end = arch.find("\n## ", at + 1);
  ASSERT_NE(at, std::string::npos);
  const std::string recipe = arch.substr(at, end - at);
  int steps = 0;
  std::istringstream lines(recipe);
  for (std::string line; std::getline(lines, line);) steps += std::regex_search(line, std::regex(R"(^[0-9]+\. )"));
  EXPECT_EQ(steps, 3) << recipe;
  for (const char* path : {"core/solver/include/spin/solver/variants.h", "core/solver/src/variants.cpp",
                           "core/solver/src/eigenproblem.h", "core/CMakeLists.txt"}) {
    EXPECT_TRUE(fs::exists(kSource / path)) << path;
    EXPECT_NE(recipe.find(path), std::string::npos) << "the recipe does not name " << path;
  }
}

// What a user of a command-line tool expects: --help and --version answer and exit 0, for both programs and for
// every CLI command; the version is the project's.
TEST(Docs, HelpAndVersionExitZero) {
  int rc = 0;
  const std::string usage = run(std::string(SPIN_CLI) + " --help", rc);
  ASSERT_EQ(rc, 0) << usage;
  std::set<std::string> commands;
  const std::regex commandLine(R"(^  spinpaint-cli ([a-z]+))");
  std::istringstream lines(usage);
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (std::regex_search(line, m, commandLine)) commands.insert(m[1]);
  }
  ASSERT_GE(commands.size(), 11u);
  for (const std::string& c : commands) {
    const std::string out = run(std::string(SPIN_CLI) + " " + c + " --help", rc);
    EXPECT_EQ(rc, 0) << c << " --help: " << out;
    EXPECT_NE(out.find("spinpaint-cli " + c), std::string::npos) << c << " --help: " << out;
  }
  EXPECT_EQ(run(std::string(SPIN_CLI) + " --version", rc), std::string("spinpaint-cli ") + SPIN_VERSION + "\n");
  EXPECT_EQ(rc, 0);
  const std::string editorHelp = run(std::string(SPIN_EDITOR) + " --help", rc);
  EXPECT_EQ(rc, 0) << editorHelp;
  EXPECT_NE(editorHelp.find("usage: spinpaint"), std::string::npos) << editorHelp;
  EXPECT_EQ(run(std::string(SPIN_EDITOR) + " --version", rc), std::string("spinpaint ") + SPIN_VERSION + "\n");
  EXPECT_EQ(rc, 0);
}

TEST(Docs, EveryScriptCommandAndQuantityIsInScriptingMd) {
  const std::string doc = readFile(kSource / "docs" / "scripting.md");
  ASSERT_FALSE(doc.empty()) << "docs/scripting.md is missing";
  spin::app::Editor editor{spin::app::EditorSettings{}};
  const std::vector<std::string> commands = editor.scriptTable().commandNames();
  const std::vector<std::string> quantities = editor.scriptTable().quantityNames();
  EXPECT_GE(commands.size(), 40u);
  EXPECT_GE(quantities.size(), 20u);
  for (const std::string& c : commands) EXPECT_TRUE(documentsCode(doc, c)) << "script command " << c;
  for (const std::string& q : quantities) EXPECT_TRUE(documentsCode(doc, q)) << "expect quantity " << q;
}

TEST(Docs, TheReadmeIsShortAndOpensWithTheTwoCommands) {
  const std::string readme = readFile(kSource / "README.md");
  ASSERT_FALSE(readme.empty());
  EXPECT_LE(std::count(readme.begin(), readme.end(), '\n'), 200);
  const std::size_t run = readme.find("bash scripts/run.sh"), test = readme.find("bash scripts/test.sh");
  ASSERT_NE(run, std::string::npos);
  ASSERT_NE(test, std::string::npos);
  EXPECT_LT(run, test);
  EXPECT_EQ(readme.find("```"), readme.rfind("```", run)) << "the two commands are not the first code block";
  for (const char* page :
       {"editor", "scripting", "cli", "formats", "method", "performance", "testing", "architecture", "decisions"}) {
    const std::string file = std::string("docs/") + page + ".md";
    EXPECT_TRUE(fs::is_regular_file(kSource / file)) << file;
    EXPECT_NE(readme.find(file), std::string::npos) << "the README does not link " << file;
  }
}

/// The lines of a demo-output block, with the numbers cut out (`numbers` gets them); timing lines are skipped.
std::vector<std::string> shape(const std::string& text, std::vector<double>& numbers) {
  std::vector<std::string> out;
  const std::regex number(R"([-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?)");
  std::istringstream lines(text);
  bool timing = false;
  for (std::string line; std::getline(lines, line);) {
    const bool continuation = line.rfind("            ", 0) == 0;
    if (line.find("  seconds ") == 0)
      timing = true;
    else if (!continuation)
      timing = false;
    if (timing) continue;
    std::string s;
    std::size_t last = 0;
    for (auto it = std::sregex_iterator(line.begin(), line.end(), number); it != std::sregex_iterator(); ++it) {
      s += line.substr(last, it->position() - last) + "#";
      numbers.push_back(std::stod(it->str()));
      last = it->position() + it->length();
    }
    out.push_back(s + line.substr(last));
  }
  return out;
}

TEST(Docs, TheReadmeDemoOutputIsWhatTheCliPrints) {
  const std::string readme = readFile(kSource / "README.md");
  const std::string begin = "<!-- demo-output:begin -->\n```text\n", end = "```\n<!-- demo-output:end -->";
  const std::size_t b = readme.find(begin), e = readme.find(end);
  ASSERT_TRUE(b != std::string::npos && e != std::string::npos && e > b)
      << "the README has no demo-output block (scripts/update_docs.sh writes it)";
  const std::string quoted = readme.substr(b + begin.size(), e - b - begin.size());
  // The headless demo, run here in a scratch folder on a copy of the paths the README shows.
  const fs::path scratch = fs::path(SPIN_TEST_TMP_DIR) / "docs_demo";
  fs::remove_all(scratch);
  fs::create_directories(scratch / "scripts");
  fs::create_directories(scratch / "build" / "bin");
  fs::copy(kSource / "scripts" / "demo_headless.sh", scratch / "scripts" / "demo_headless.sh");
  fs::create_directory_symlink(kSource / "assets", scratch / "assets");
  fs::create_symlink(SPIN_CLI, scratch / "build" / "bin" / "spinpaint-cli");
  int rc = 0;
  const std::string printed = run("cd '" + scratch.string() + "' && bash scripts/demo_headless.sh build", rc);
  ASSERT_EQ(rc, 0) << printed;
  std::vector<double> quotedNumbers, printedNumbers;
  const std::vector<std::string> quotedShape = shape(quoted, quotedNumbers);
  const std::vector<std::string> printedShape = shape(printed, printedNumbers);
  ASSERT_EQ(quotedShape, printedShape) << "the README's demo output has drifted; run scripts/update_docs.sh.\n"
                                       << "printed now:\n"
                                       << printed;
  ASSERT_EQ(quotedNumbers.size(), printedNumbers.size());
  for (std::size_t i = 0; i < quotedNumbers.size(); ++i) {
    const double q = quotedNumbers[i], p = printedNumbers[i];
    // Residuals near round-off differ between BLAS builds: the same order of magnitude. Every other figure to
    // its printed precision (relative 1e-4 covers the printed digits).
    if (std::abs(q) < 1e-6 && std::abs(p) < 1e-6)
      EXPECT_TRUE((q == 0 && p == 0) || (q != 0 && p != 0 && std::abs(std::log10(std::abs(q / p))) < 1.0))
          << "number " << i << ": README " << q << ", printed " << p << "\n"
          << printed;
    else
      EXPECT_LE(std::abs(q - p), 1e-4 * std::max(std::abs(q), std::abs(p)))
          << "number " << i << ": README " << q << ", printed " << p << "; run scripts/update_docs.sh\n"
          << printed;
  }
}

} // namespace
