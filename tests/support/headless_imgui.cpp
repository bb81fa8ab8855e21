#include "headless_imgui.h"

#include <imgui.h>

namespace spin::test_support {

HeadlessImGui::HeadlessImGui() {
  IMGUI_CHECKVERSION();
  context = ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.DisplaySize = ImVec2(1280, 800);
  io.DeltaTime = 1.0f / 60.0f;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
}

HeadlessImGui::~HeadlessImGui() {
  ImGui::DestroyContext(context);
}

} // namespace spin::test_support
