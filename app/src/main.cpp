// spinpaint: the editor's platform layer. GLFW window with an OpenGL 3.3 core context, Dear ImGui with its GLFW
// and OpenGL 3 backends, key and drop callbacks mapped onto the Editor, and the frame loop. Everything the
// editor does lives in the editor library (editor.h); this file owns the window and nothing else.

#include "data_dir.h"
#include "editor.h"
#include "file_dialog.h"
#include "huge_page_heap.h"
#include "script.h"
#include "tools/rho_source_tool.h"

#include "spin/base/version.h"
#include "spin/render/renderer.h"
#include "spin/solver/ordering_cache.h"
#include "spin/solver/spin_solver.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>

#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>
#include <imgui.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <unistd.h>
#include <vector>

namespace spin::app {
namespace {

constexpr int kUsageError = 2;
constexpr int kFailure = 1;

struct CommandLine {
  std::string mesh;
  std::string rhoImage;
  double rhoScale = 5.0;
  bool solve = false;
  std::string variant;
  double tolerance = 0;  // 0 = the editor's default
  int maxIterations = 0; // 0 = the editor's default
  std::string view;
  bool sideBySide = false;
  bool wireframe = false;
  bool orthographic = false;
  std::string screenshot; // window framebuffer, after `frames` frames (and the solve, with --solve)
  int frames = 30;
  double timeout = 300.0;         // seconds to wait for the solve in --screenshot mode
  int width = 1400, height = 900; // at most; without --size, within the monitor's work area
  bool sizeGiven = false;
  bool noRecent = false;
  std::string script;   // --script FILE: run editor actions, exit 0 when all worked
  bool recover = false; // --recover: reopen the autosaved work of a run that did not end cleanly, unasked
  bool noAutosave = false;
  bool noOrderingCache = false;
  bool demo = false; // --demo: the bundled demo mesh and its rho image
  double autosaveSeconds = 30;
};

void printUsage(std::FILE* out) {
  std::fprintf(out,
               "usage: spinpaint [MESH.obj | SESSION.spinpaint | --demo] [--rho-image IMG] [--rho-scale S]\n"
               "                 [--variant %s]\n"
               "                 [--tolerance T] [--max-iterations N]\n"
               "                 [--view texture|checker|grid|rho|qc|shaded|flat] [--side-by-side] [--wireframe]\n"
               "                 [--orthographic] [--size WxH] [--solve] [--no-recent]\n"
               "                 [--screenshot OUT.png [--frames N] [--timeout SECONDS]]\n"
               "                 [--script FILE] [--recover] [--no-autosave] [--autosave-seconds S]\n"
               "                 [--no-ordering-cache]\n"
               "       spinpaint --help | --version\n"
               "\n"
               "  --demo           open the bundled demo (the textured sphere and its rho image), found beside\n"
               "                   this program (PREFIX/share/spinpaint/demo)\n"
               "  --script FILE    run the editor actions in FILE (docs/scripting.md), then exit: 0 when every\n"
               "                   command worked, 1 when one failed (its line is printed), 2 for a bad script\n"
               "  --recover        reopen the autosaved work of a run that did not end cleanly without asking\n"
               "  --no-autosave    do not write the recovery file (default: 30 s after an unsaved edit)\n"
               "  --solve          press Solve once the mesh is loaded\n"
               "  --screenshot     render N frames (default 30; with --solve, until the solve is shown), save the\n"
               "                   window as a PNG and exit: 0 when everything worked, 1 when anything failed\n"
               "  --no-recent      neither read nor write the recent-files list and the preferences\n"
               "  --no-ordering-cache  compute every mesh's fill-reducing ordering afresh (default: kept in\n"
               "                   $XDG_CACHE_HOME/spinpaint/orderings, read back for the same connectivity)\n",
               variantChoices().c_str());
}

int usageError(const char* message) {
  std::fprintf(stderr, "spinpaint: %s\n", message);
  return kUsageError;
}

bool parseNumber(const char* text, double& out) {
  char* end = nullptr;
  out = std::strtod(text, &end);
  return end != text && *end == '\0';
}

/// @return 0 to go on, else the exit code (usage printed).
int parseCommandLine(int argc, char** argv, CommandLine& cl) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "spinpaint: %s needs a value\n", name);
        return nullptr;
      }
      return argv[++i];
    };
    double number = 0;
    if (a == "-h" || a == "--help") {
      printUsage(stdout);
      return -1;
    } else if (a == "--version") {
      std::printf("spinpaint %s\n", spin::kVersion);
      return -1;
    } else if (a == "--demo") {
      cl.demo = true;
    } else if (a == "--rho-image") {
      const char* v = value("--rho-image");
      if (!v) return kUsageError;
      cl.rhoImage = v;
    } else if (a == "--rho-scale" || a == "--scale") {
      const char* v = value("--rho-scale");
      if (!v || !parseNumber(v, cl.rhoScale)) return usageError("bad --rho-scale");
    } else if (a == "--variant") {
      const char* v = value("--variant");
      EigenVariant variant;
      if (!v || !parseVariant(v, variant)) return usageError(("--variant is " + variantList()).c_str());
      cl.variant = v;
    } else if (a == "--tolerance") {
      const char* v = value("--tolerance");
      if (!v || !parseNumber(v, cl.tolerance) || !(cl.tolerance > 0))
        return usageError("--tolerance needs a value > 0");
    } else if (a == "--max-iterations") {
      const char* v = value("--max-iterations");
      if (!v || !parseNumber(v, number) || number < 1 || number > 1e6)
        return usageError("--max-iterations needs a count >= 1");
      cl.maxIterations = static_cast<int>(number);
    } else if (a == "--view") {
      const char* v = value("--view");
      render::View view;
      if (!v || !render::parseView(v, view)) return usageError("unknown --view");
      cl.view = v;
    } else if (a == "--side-by-side") {
      cl.sideBySide = true;
    } else if (a == "--wireframe") {
      cl.wireframe = true;
    } else if (a == "--orthographic") {
      cl.orthographic = true;
    } else if (a == "--solve") {
      cl.solve = true;
    } else if (a == "--no-recent") {
      cl.noRecent = true;
    } else if (a == "--script") {
      const char* v = value("--script");
      if (!v) return kUsageError;
      cl.script = v;
    } else if (a == "--recover") {
      cl.recover = true;
    } else if (a == "--no-autosave") {
      cl.noAutosave = true;
    } else if (a == "--no-ordering-cache") {
      cl.noOrderingCache = true;
    } else if (a == "--autosave-seconds") {
      const char* v = value("--autosave-seconds");
      if (!v || !parseNumber(v, cl.autosaveSeconds) || cl.autosaveSeconds < 0)
        return usageError("--autosave-seconds needs seconds >= 0");
    } else if (a == "--screenshot") {
      const char* v = value("--screenshot");
      if (!v) return kUsageError;
      cl.screenshot = v;
    } else if (a == "--frames") {
      const char* v = value("--frames");
      if (!v || !parseNumber(v, number) || number < 1 || number > 1e6) return usageError("--frames needs a count >= 1");
      cl.frames = static_cast<int>(number);
    } else if (a == "--timeout") {
      const char* v = value("--timeout");
      if (!v || !parseNumber(v, cl.timeout) || !(cl.timeout > 0)) return usageError("--timeout needs seconds > 0");
    } else if (a == "--size") {
      const char* v = value("--size");
      int w = 0, h = 0;
      if (!v || std::sscanf(v, "%dx%d", &w, &h) != 2 || w < 320 || h < 240 || w > 16384 || h > 16384)
        return usageError("--size is WIDTHxHEIGHT (at least 320x240)");
      cl.width = w;
      cl.height = h;
      cl.sizeGiven = true;
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "spinpaint: unknown option %s\n", a.c_str());
      printUsage(stderr);
      return kUsageError;
    } else if (cl.mesh.empty()) {
      cl.mesh = a;
    } else {
      std::fprintf(stderr, "spinpaint: one mesh at a time (got %s and %s)\n", cl.mesh.c_str(), a.c_str());
      return kUsageError;
    }
  }
  if (cl.demo) {
    if (!cl.mesh.empty()) return usageError("--demo opens the demo: give it or a mesh, not both");
    cl.mesh = demoMeshPath();
    if (cl.mesh.empty())
      return std::fprintf(stderr, "spinpaint: no bundled demo beside this program (looked in %s/../share/spinpaint)\n",
                          executableFolder().c_str()),
             kFailure;
    if (cl.rhoImage.empty()) cl.rhoImage = demoRhoImagePath();
  }
  return 0;
}

// === Callbacks: installed before ImGui's, which chain to them.

Editor* editorOf(GLFWwindow* window) {
  return static_cast<Editor*>(glfwGetWindowUserPointer(window));
}

// Input since the last drawn frame: while a solve runs, frames are drawn for input at once and otherwise paced.
bool inputSinceFrame = false;
void onCursor(GLFWwindow*, double, double) {
  inputSinceFrame = true;
}
void onButton(GLFWwindow*, int, int, int) {
  inputSinceFrame = true;
}
void onScroll(GLFWwindow*, double, double) {
  inputSinceFrame = true;
}
void onResize(GLFWwindow*, int, int) {
  inputSinceFrame = true;
}

// A key the view took is taken from ImGui too, before its next frame: Tab, which cycles the surfaces, would
// otherwise also move ImGui's keyboard focus into the first text field, and the next shortcut letter would be
// typed there. (ImGui's GLFW backend calls this callback, then records the key.)
int keyTakenByView = -1;

void onKey(GLFWwindow* window, int key, int /*scancode*/, int action, int mods) {
  inputSinceFrame = true;
  Editor* editor = editorOf(window);
  if (!editor || action != GLFW_PRESS) return;
  if (ImGui::GetCurrentContext() && ImGui::GetIO().WantCaptureKeyboard) return;
  if (editor->handleKey(key, mods) && key >= 0 && key < 512) keyTakenByView = key; // keymap.cpp
}

void onDrop(GLFWwindow* window, int count, const char** paths) {
  Editor* editor = editorOf(window);
  if (!editor) return;
  std::vector<std::string> files(paths, paths + count);
  editor->openDropped(files);
}

void onGlfwError(int code, const char* description) {
  std::fprintf(stderr, "spinpaint: GLFW error %d: %s\n", code, description);
}

void loadFonts() {
  ImGuiIO& io = ImGui::GetIO();
  // Latin-1, Greek (rho, gamma), punctuation, arrows and math operators.
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x2000, 0x206F, 0x2190, 0x21FF, 0x2200, 0x22FF, 0};
  for (const char* path : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/TTF/DejaVuSans.ttf",
                           "/usr/share/fonts/dejavu/DejaVuSans.ttf"}) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) continue;
    if (io.Fonts->AddFontFromFileTTF(path, 15.0f, nullptr, ranges)) return;
  }
  io.Fonts->AddFontDefault(); // ProggyClean: ASCII and Latin-1 only (Greek letters show as '?')
}

/// Reads the window's back buffer (after the UI is drawn) and writes it as an opaque PNG.
Status saveWindow(const std::string& path, int width, int height) {
  glReadBuffer(GL_BACK);
  std::vector<std::uint8_t> pixels = render::Renderer::readPixels({0, 0, width, height});
  for (std::size_t i = 3; i < pixels.size(); i += 4) pixels[i] = 255;
  return render::writePng(path, width, height, pixels);
}

int runEditor(GLFWwindow* window, const CommandLine& cl, Editor& editor, std::vector<ScriptCommand> commands) {
  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr; // the panels are laid out by the editor; nothing to remember in the working folder
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0.0f;
  loadFonts();

  int rc = 0;
  {
    glfwSetWindowUserPointer(window, &editor);
    // A finished solve wakes the frame loop at once (glfwPostEmptyEvent is thread-safe), so the new surface is
    // drawn without waiting for the event wait's timeout.
    editor.setOnSolveOutcome([] { glfwPostEmptyEvent(); });
    glfwSetKeyCallback(window, onKey);
    glfwSetDropCallback(window, onDrop);
    glfwSetCursorPosCallback(window, onCursor);
    glfwSetMouseButtonCallback(window, onButton);
    glfwSetScrollCallback(window, onScroll);
    glfwSetFramebufferSizeCallback(window, onResize);
    ImGui_ImplGlfw_InitForOpenGL(window, true); // chains to the callbacks above
    ImGui_ImplOpenGL3_Init("#version 330");

    std::string error;
    std::unique_ptr<render::Renderer> renderer = render::Renderer::create(&error);
    if (!renderer) {
      std::fprintf(stderr, "spinpaint: cannot start the renderer: %s\n", error.c_str());
      rc = kFailure;
    } else {
      editor.attachRenderer(std::move(renderer));

      // The command line, as if the user had done it. The display options are applied again once the file is
      // open, since a session brings its own; a rho image given with a mesh is part of opening it (no undo step,
      // nothing unsaved), and with a session it is an edit of the session's rho.
      const auto applyDisplay = [&editor, &cl] {
        render::View view;
        if (!cl.view.empty() && render::parseView(cl.view, view)) editor.drawOptions().view = view;
        if (cl.wireframe) editor.drawOptions().wireframe = true;
        if (cl.orthographic) editor.camera().orthographic = true;
        if (cl.sideBySide) editor.setSurfaceMode(SurfaceMode::SideBySide);
      };
      applyDisplay();
      EigenVariant variant;
      if (!cl.variant.empty() && parseVariant(cl.variant, variant)) editor.solveOptions().variant = variant;
      if (cl.tolerance > 0) editor.solveOptions().tolerance = cl.tolerance;
      if (cl.maxIterations > 0) editor.solveOptions().maxIterations = cl.maxIterations;
      if (cl.recover) {
        editor.checkForRecovery();
        if (editor.recoveryOffered() && !editor.recover().ok()) rc = kFailure;
      } else if (cl.script.empty() && cl.screenshot.empty()) {
        editor.checkForRecovery(); // offered in a modal (Recover replaces what the command line opened)
      }
      const bool session = !cl.mesh.empty() && isSessionPath(cl.mesh);
      const bool batchRun = !cl.screenshot.empty() || !cl.script.empty();
      // A rho image that cannot be read is in the message log; a batch run also exits 1 for it.
      const auto loadRhoImage = [&editor, &cl, &rc, batchRun] {
        if (!editor.tool<RhoSourceTool>()->loadImage(cl.rhoImage, cl.rhoScale, false).ok() && batchRun) rc = kFailure;
      };
      // The rho image is the mesh's: loaded once the mesh is open (with no mesh, it waits for the first one).
      if (!cl.rhoImage.empty() && cl.mesh.empty()) loadRhoImage();
      const auto afterOpen = [&editor, &cl, applyDisplay, loadRhoImage, session] {
        if (session) applyDisplay();
        if (!cl.rhoImage.empty()) loadRhoImage();
        if (cl.solve) editor.requestSolve();
      };
      if (!cl.mesh.empty() && batchRun) { // a batch run opens at once, so what follows sees the mesh
        if (editor.open(cl.mesh).ok()) afterOpen();
      } else if (!cl.mesh.empty()) { // interactive: the window draws while the file opens in the background
        editor.openAsync(cl.mesh, afterOpen);
      } else if (cl.solve) {
        editor.requestSolve();
      }

      std::unique_ptr<ScriptRunner> script;
      if (!cl.script.empty()) // checked before the window opened
        script = std::make_unique<ScriptRunner>(std::move(commands), cl.script,
                                                std::filesystem::absolute(cl.script).parent_path().string());
      const bool batch = !cl.screenshot.empty() || script;
      const auto start = std::chrono::steady_clock::now();
      std::string title;
      int frame = 0;
      bool finished = false;
      double frameSeconds = 0;                           // the last frame's own cost (UI, scene, swap)
      auto lastFrame = std::chrono::steady_clock::now(); // when it started
      // Runs the script's commands that can run now; false once it is over.
      const auto stepScript = [&] {
        if (!script || frame < 2) return true; // the panels have laid out the view
        const ScriptRunner::State state = script->step(editor.scriptTable());
        if (state == ScriptRunner::State::Failed) {
          std::fprintf(stderr, "spinpaint: %s\n", script->error().c_str());
          rc = kFailure;
          return false;
        }
        return state != ScriptRunner::State::Done;
      };
      while (!finished && !(batch && glfwWindowShouldClose(window)) && !editor.quitRequested()) {
        // Idle: wait for events (at most 50 ms). Solving: 20 wake-ups a second for the solver's outcome and the
        // script, but a frame only for input or when no more than a seventh of the time goes to drawing (6x
        // the last frame's cost, at most 2 s apart): drawn back to back, software GL's frames at 1M faces slow the
        // solve down by several times (docs/decisions.md, "The editor"). Batch: as fast as possible unless a solve
        // runs.
        if (editor.solving())
          glfwWaitEventsTimeout(1.0 / 20.0);
        else if (batch && !script)
          glfwPollEvents();
        else
          glfwWaitEventsTimeout(editor.animating() || script ? 1.0 / 60.0 : 0.05);
        if (glfwGetWindowAttrib(window, GLFW_ICONIFIED)) {
          editor.pollSolver();
          continue;
        }
        editor.pollSolver();
        editor.tick();
        if (glfwWindowShouldClose(window) && !batch) {
          glfwSetWindowShouldClose(window, GLFW_FALSE); // the close button asks about unsaved changes
          editor.perform("file.quit");
        }
        // With input (orbiting) while a converged solve runs, a frame once 3x the last one's cost has passed since
        // it started: a third of the time to drawing. Frames back to back took the CPU from the solver's BLAS
        // threads on 2 cores (docs/performance.md). A stroke's previews are not paced: its frames are the dabs.
        const double sinceFrame = std::chrono::duration<double>(std::chrono::steady_clock::now() - lastFrame).count();
        const double pace = !inputSinceFrame ? 6.0 : editor.previewing() ? 0.0 : 3.0;
        if (editor.solving() && sinceFrame < std::min(2.0, pace * frameSeconds) &&
            (!script || script->waitingWithoutFrames())) {
          finished = !stepScript(); // a wait or a sleep goes on without a frame
          continue;
        }
        inputSinceFrame = false;

        const auto frameStart = std::chrono::steady_clock::now();
        lastFrame = frameStart;
        ImGui_ImplOpenGL3_NewFrame();
        ImGui_ImplGlfw_NewFrame();
        if (keyTakenByView >= 0) ImGui::GetIO().KeysDown[keyTakenByView] = false, keyTakenByView = -1;
        ImGui::NewFrame();
        editor.drawUi();
        editor.handleSceneInput();
        ImGui::Render();

        if (editor.windowTitle() != title) {
          title = editor.windowTitle();
          glfwSetWindowTitle(window, title.c_str());
        }
        int width = 0, height = 0;
        glfwGetFramebufferSize(window, &width, &height);
        glViewport(0, 0, width, height);
        const float* bg = editor.drawOptions().background;
        glClearColor(bg[0] * 0.8f, bg[1] * 0.8f, bg[2] * 0.8f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
        editor.drawScene(width, height);
        ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
        ++frame;
        if (const std::string shot = editor.takeWindowScreenshotRequest(); !shot.empty())
          editor.windowScreenshotDone(saveWindow(shot, width, height));

        if (!stepScript()) finished = true;

        if (!cl.screenshot.empty() && frame >= cl.frames) {
          const double waited = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
          if (!editor.solving()) {
            const Status s = saveWindow(cl.screenshot, width, height);
            if (!s.ok()) {
              std::fprintf(stderr, "spinpaint: %s\n", s.message.c_str());
              rc = kFailure;
            }
            finished = true;
          } else if (waited > cl.timeout) {
            std::fprintf(stderr, "spinpaint: the solve did not finish within %.0f s\n", cl.timeout);
            rc = kFailure;
            finished = true;
          }
        }
        glfwSwapBuffers(window);
        frameSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - frameStart).count();
      }
      if (batch) {
        // Report what the UI showed, so a script can tell what failed.
        for (const Message& m : editor.messages())
          if (m.level != MessageLevel::Info) std::fprintf(stderr, "spinpaint: %s\n", m.text.c_str());
        if (editor.errorCount() > 0) rc = kFailure;
        if (cl.solve && !editor.document().hasDeformed) {
          std::fprintf(stderr, "spinpaint: no solution was shown\n");
          rc = kFailure;
        }
      }
      editor.releaseRenderer(); // while the context is current
    }
    glfwSetWindowUserPointer(window, nullptr);
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
  }
  ImGui::DestroyContext();
  return rc;
}

} // namespace
} // namespace spin::app

int main(int argc, char** argv) {
  spin::app::rerunWithHugePageHeap(argv);
  using namespace spin::app;
  CommandLine cl;
  const int parsed = parseCommandLine(argc, argv, cl);
  if (parsed < 0) return 0;
  if (parsed > 0) return parsed;
  EditorSettings settings;
  if (!cl.noRecent && !configDirectory().empty()) settings.recentFilesPath = configDirectory() + "/recent.txt";
  if (!cl.noRecent && !configDirectory().empty()) settings.preferencesPath = configDirectory() + "/preferences.json";
  if (!cl.noAutosave && !configDirectory().empty())
    // One recovery file per running editor: two windows never remove each other's autosaved work.
    settings.recoveryPath = configDirectory() + "/recovery-" + std::to_string(::getpid()) + kSessionExtension;
  settings.autosaveSeconds = cl.autosaveSeconds;
  settings.demoMesh = demoMeshPath();
  settings.demoRhoImage = demoRhoImagePath();
  if (!cl.noOrderingCache) settings.orderingCache = spin::OrderingCache::defaultFolder();
  Editor editor(settings); // its solver thread is joined when main returns
  std::vector<ScriptCommand> commands;
  if (!cl.script.empty()) { // a bad script fails before a window opens
    const spin::Status s = parseScript(cl.script, editor.scriptTable(), commands);
    if (!s.ok()) {
      std::fprintf(stderr, "spinpaint: %s\n", s.message.c_str());
      return kUsageError;
    }
  }

  glfwSetErrorCallback(onGlfwError);
  if (!glfwInit()) {
    std::fprintf(stderr, "spinpaint: cannot initialise GLFW (is there a display?)\n");
    return kFailure;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  const std::string title = cl.mesh.empty() ? "SpinPaint" : "SpinPaint - " + fileName(cl.mesh);
  // The default size fits the monitor's work area (the screen less panels and docks) with room for the title
  // bar, centred in it; --size is taken as given.
  int width = cl.width, height = cl.height, x = -1, y = -1;
  if (GLFWmonitor* monitor = glfwGetPrimaryMonitor(); monitor && !cl.sizeGiven) {
    int ax = 0, ay = 0, aw = 0, ah = 0;
    glfwGetMonitorWorkarea(monitor, &ax, &ay, &aw, &ah);
    if (aw >= 320 && ah >= 240) {
      width = std::min(width, aw - 16);
      height = std::min(height, ah - 48);
      x = ax + (aw - width) / 2, y = ay + (ah - height) / 2;
    }
  }
  glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE); // placed before it is shown
  GLFWwindow* window = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (window && x >= 0) glfwSetWindowPos(window, x, y);
  if (window) glfwShowWindow(window);
  if (!window) {
    std::fprintf(stderr, "spinpaint: cannot open a window with an OpenGL 3.3 core context\n");
    glfwTerminate();
    return kFailure;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(cl.screenshot.empty() ? 1 : 0);
  const int rc = runEditor(window, cl, editor, std::move(commands));
  glfwDestroyWindow(window);
  glfwTerminate();
  // Quitting is immediate, even during a set-up or a factorisation (docs/decisions.md). The window is gone and
  // every file is written; a solver thread still inside a factorisation, which cannot be interrupted, is not
  // waited for: the process ends here.
  if (editor.finishForExit()) {
    std::fflush(nullptr);
    std::_Exit(rc);
  }
  return rc;
}
