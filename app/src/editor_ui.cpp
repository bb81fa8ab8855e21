// The editor's own windows: the menu bar (which also lays out the scene between the panels), the Tools panel
// that holds every tool's panel, and the file dialogs of the File menu.

#include "editor.h"
#include "keymap.h"

#include "panels/panels.h"
#include "tools/display_panel.h"
#include "tools/rho_source_tool.h"
#include "ui_widgets.h"

#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <filesystem>

namespace fs = std::filesystem;

namespace spin::app {

void Editor::drawUi() {
  ImGuiIO& io = ImGui::GetIO();
  viewport_.setFramebufferScale(io.DisplayFramebufferScale.x, io.DisplayFramebufferScale.y);
  drawMenuBar();
  drawToolsPanel();
  const ImGuiViewport* main = ImGui::GetMainViewport();
  const Rect& scene = viewport_.sceneRect();
  if (showInspector_)
    drawInspector(doc_, solve_, main->Pos.x + main->Size.x, scene.y, inspectorWidth_, scene.h, inspectorCollapsed_);
  std::string job = loadingText();
  if (job.empty() && exporter_.busy())
    job = "exporting " + fileName(exportingPath_) + "... " + format("%.1f s", exporter_.elapsedSeconds());
  for (const std::unique_ptr<Tool>& t : tools_)
    if (job.empty()) job = t->jobText();
  drawStatusBar(doc_, solve_, viewport_, messages_, job, showMessages_);
  for (const std::unique_ptr<Tool>& t : tools_) t->drawSceneOverlay();
  drawSceneLabels(doc_, solve_, viewport_, io.DisplayFramebufferScale.x > 0 ? io.DisplayFramebufferScale.x : 1.0f);
  if (loading()) { // over the scene's middle: what is being opened, with a spinner
    const Rect& r = viewport_.sceneRect();
    const char* spinner = "|/-\\";
    const std::string text =
        std::string(1, spinner[static_cast<int>(ImGui::GetTime() * 8.0) % 4]) + " " + loadingText();
    const ImVec2 size = ImGui::CalcTextSize(text.c_str());
    const ImVec2 at(r.x + (r.w - size.x) / 2, r.y + (r.h - size.y) / 2);
    ImDrawList* draw = ImGui::GetForegroundDrawList();
    draw->AddRectFilled(ImVec2(at.x - 10, at.y - 6), ImVec2(at.x + size.x + 10, at.y + size.y + 6),
                        IM_COL32(20, 20, 24, 220), 4.0f);
    draw->AddText(at, IM_COL32(235, 235, 235, 255), text.c_str());
  }
  if (showHelp_) drawHelpWindow(actions_, showHelp_);
  if (showPreferences_) {
    KeymapPreset keymap = preferences_.keymap;
    if (drawPreferencesWindow(keymap, showPreferences_)) shownToUser(setKeymap(keymap));
  }
  if (showMessages_) drawMessagesWindow(messages_, showMessages_);
  dialogs_.draw();
  drawModals(doc_, messages_, session_);
  drawDropQuestion();
}

void Editor::drawDropQuestion() {
  const char* title = "A dropped image";
  if (openDropPopup_) {
    ImGui::OpenPopup(title);
    openDropPopup_ = false;
  }
  ImGui::SetNextWindowPos(ImGui::GetMainViewport()->GetCenter(), ImGuiCond_Appearing, ImVec2(0.5f, 0.5f));
  if (!ImGui::BeginPopupModal(title, nullptr, ImGuiWindowFlags_AlwaysAutoResize)) return;
  ImGui::Text("Use %s as", fileName(droppedImage_).c_str());
  int answer = -1;
  if (ImGui::Button("the ρ image", ImVec2(160, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)))
    answer = 0;
  ImGui::SameLine();
  if (ImGui::Button("a displacement (bump)", ImVec2(180, 0))) answer = 1;
  ImGui::SameLine();
  if (ImGui::Button("Cancel", ImVec2(100, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape))) answer = 2;
  if (answer >= 0) {
    ImGui::CloseCurrentPopup();
    answerDropQuestion(answer);
  }
  ImGui::EndPopup();
}

void Editor::drawToolsPanel() {
  if (!showTools_) return;
  const ImGuiViewport* main = ImGui::GetMainViewport();
  const Rect& scene = viewport_.sceneRect();
  ImGui::SetNextWindowPos(ImVec2(main->Pos.x, scene.y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(toolsWidth_, scene.h), ImGuiCond_Always);
  ImGui::SetNextWindowSizeConstraints(ImVec2(220, 0), ImVec2(std::max(220.0f, main->Size.x * 0.45f), FLT_MAX));
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus;
  if (ImGui::Begin("Tools", nullptr, flags)) {
    for (const std::unique_ptr<Tool>& t : tools_) {
      ImGui::PushID(t.get());
      if (const auto it = panelOpening_.find(t->title()); it != panelOpening_.end()) {
        ImGui::SetNextItemOpen(it->second);
        panelOpening_.erase(it);
      }
      const bool open = ImGui::CollapsingHeader(t->title(), t->openByDefault() ? ImGuiTreeNodeFlags_DefaultOpen : 0);
      t->setPanelOpen(open);
      if (open) t->drawPanel();
      ImGui::PopID();
    }
  }
  toolsWidth_ = ImGui::GetWindowWidth();
  ImGui::End();
}

void Editor::drawMenuBar() {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    menuItem(actions_, "file.open_mesh");
    if (ImGui::BeginMenu("Open Recent", !recent_.paths().empty())) {
      std::string chosen;
      for (const std::string& p : recent_.paths())
        if (ImGui::MenuItem(p.c_str())) chosen = p;
      ImGui::Separator();
      if (ImGui::MenuItem("Clear list")) warnOnFailure(messages_, recent_.clear());
      ImGui::EndMenu();
      if (!chosen.empty()) requestOpen(chosen);
    }
    if (!demoMesh_.empty() && ImGui::MenuItem("Open demo")) openDemo();
    menuItem(actions_, "rho.open_image");
    ImGui::Separator();
    menuItem(actions_, "file.save_session");
    menuItem(actions_, "file.save_session_as");
    if (!session_.offeredRecovery().empty() && !session_.recoveryOffered()) { // "Later" was chosen
      if (ImGui::MenuItem("Recover autosaved work")) session_.confirmThen([this] { shownToUser(session_.recover()); });
      if (ImGui::MenuItem("Discard autosaved work")) session_.discardRecovery();
    }
    ImGui::Separator();
    for (const std::unique_ptr<Tool>& t : tools_) t->drawMenuItems("File");
    menuItem(actions_, "file.export");
    menuItem(actions_, "file.screenshot");
    ImGui::Separator();
    menuItem(actions_, "file.quit");
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    menuItem(actions_, "edit.undo");
    menuItem(actions_, "edit.redo");
    ImGui::Separator();
    ImGui::MenuItem("Preferences...", nullptr, &showPreferences_);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    render::DrawOptions& draw = viewport_.draw;
    for (int i = 0; i < 7; ++i)
      if (ImGui::MenuItem(kViewLabels[i], nullptr, draw.view == kViews[i])) draw.view = kViews[i];
    ImGui::Separator();
    // Toggles that show their state; their keys are the actions' of the same name, as the keymap binds them.
    ImGui::MenuItem("Wireframe", shortcutOf(actions_, "view.wireframe").c_str(), &draw.wireframe);
    ImGui::MenuItem("Stand-in while moving", nullptr, &viewport_.standIn().enabled);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("A mesh of 200,000 faces or more draws a 30,000-face copy while the camera or a brush\n"
                        "moves, when its own frames take over 50 ms (a software renderer); the mesh itself\n"
                        "once the view rests");
    ImGui::Separator();
    const char* const surfaceLabels[] = {"Original", "Deformed", "Side by side (Tab cycles)"};
    for (int i = 0; i < 3; ++i)
      if (ImGui::MenuItem(surfaceLabels[i], nullptr, static_cast<int>(viewport_.surfaceMode) == i))
        viewport_.surfaceMode = static_cast<SurfaceMode>(i);
    ImGui::Separator();
    ImGui::MenuItem("Orthographic", shortcutOf(actions_, "view.orthographic").c_str(), &viewport_.camera.orthographic);
    menuItem(actions_, "view.frame_all");
    ImGui::Separator();
    ImGui::SetNextItemWidth(160);
    ImGui::SliderFloat("UV scale", &draw.uvScale, 1.0f, 64.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
    ImGui::SetNextItemWidth(160);
    ImGui::DragFloat("ρ colour range", &draw.rhoRange, 0.05f, 0.0f, 1000.0f, draw.rhoRange > 0 ? "%.2f" : "auto");
    ImGui::MenuItem("Repeat texture", nullptr, &draw.textureRepeat);
    ImGui::MenuItem("Colour bar", nullptr, &draw.colorBar);
    ImGui::ColorEdit3("Background", draw.background, ImGuiColorEditFlags_NoInputs);
    for (const std::unique_ptr<Tool>& t : tools_) t->drawMenuItems("View");
    ImGui::Separator();
    ImGui::MenuItem("Tools panel", nullptr, &showTools_);
    ImGui::MenuItem("Inspector panel", nullptr, &showInspector_);
    ImGui::MenuItem("Messages", nullptr, &showMessages_);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Help")) {
    ImGui::MenuItem("Keys and mouse", "F1", &showHelp_);
    ImGui::EndMenu();
  }
  const float menuHeight = ImGui::GetWindowSize().y;
  ImGui::EndMainMenuBar();

  // The scene gets what the menu, the panels and the status bar leave.
  const ImGuiViewport* main = ImGui::GetMainViewport();
  const float statusHeight = ImGui::GetFrameHeight();
  Rect scene;
  scene.x = main->Pos.x + (showTools_ ? toolsWidth_ : 0.0f);
  scene.y = main->Pos.y + menuHeight;
  // A small window starts with narrower panels and the Inspector folded to its title bar (it floats over the
  // scene's corner then); both can be resized and folded.
  if (!layoutFitted_ && main->Size.x > 0) {
    layoutFitted_ = true;
    toolsWidth_ = std::min(toolsWidth_, std::max(220.0f, 0.3f * main->Size.x));
    inspectorWidth_ = std::min(inspectorWidth_, std::max(180.0f, 0.25f * main->Size.x));
    inspectorCollapsed_ = main->Size.x < 1200;
  }
  const float inspector = showInspector_ && !inspectorCollapsed_ ? inspectorWidth_ : 0.0f;
  scene.w = std::max(0.0f, main->Size.x - (showTools_ ? toolsWidth_ : 0.0f) - inspector);
  scene.h = std::max(0.0f, main->Size.y - menuHeight - statusHeight);
  viewport_.setSceneRect(scene);
}

// === File dialogs of the File menu

void Editor::openMeshDialog() {
  dialogs_.open("Open mesh or session", FileDialogMode::Open, kOpenExtensions,
                session_.path().empty() ? doc_.path : session_.path(),
                [this](const std::string& p) { requestOpen(p); });
}

void Editor::openExportDialog() {
  if (!doc_.hasDeformed) {
    messages_.warning("nothing to export yet: solve first");
    return;
  }
  dialogs_.open(
      "Export deformed mesh (.obj, .ply, .glb)", FileDialogMode::Save, kExportExtensions,
      doc_.besideMesh("-deformed.obj"),
      [this](const std::string& p) {
        exportDeformedAsync(p, exportNormalised_ ? ExportFrame::Normalised : ExportFrame::Original);
      },
      [this] {
        ImGui::Checkbox("normalised (centred, radius 1)", &exportNormalised_);
        if (ImGui::IsItemHovered())
          ImGui::SetTooltip("off: the original frame and units (the solve's placement); on: the bounding box centred "
                            "at the origin, the farthest vertex at distance 1");
      });
}

void Editor::openScreenshotDialog() {
  if (!viewport_.hasRenderer()) {
    messages_.warning("screenshots need a window");
    return;
  }
  dialogs_.open(
      "Screenshot", FileDialogMode::Save, {".png"}, doc_.besideMesh(".png"),
      [this](const std::string& p) { shownToUser(screenshot(p, screenshotOptions_)); },
      [this] {
        ImGui::Checkbox("Transparent background", &screenshotOptions_.transparentBackground);
        ImGui::SameLine();
        ImGui::SetNextItemWidth(140);
        int size[2] = {screenshotOptions_.width, screenshotOptions_.height};
        if (ImGui::InputInt2("size (0 = view)", size)) {
          screenshotOptions_.width = std::clamp(size[0], 0, 16384);
          screenshotOptions_.height = std::clamp(size[1], 0, 16384);
        }
      });
}

} // namespace spin::app
