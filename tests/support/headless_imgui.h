#pragma once
// An ImGui context with no backend (ImGui's example_null), for the editor's headless tests and benchmarks: a
// display size, a built font atlas, no ini file. Its own small target (spin_test_imgui): only they link ImGui.

struct ImGuiContext;

namespace spin::test_support {

/// Creates the context (current from then on) in 1280 x 800 at 60 frames a second; destroys it when it goes.
struct HeadlessImGui {
  HeadlessImGui();
  ~HeadlessImGui();
  HeadlessImGui(const HeadlessImGui&) = delete;
  HeadlessImGui& operator=(const HeadlessImGui&) = delete;
  ImGuiContext* context = nullptr;
};

} // namespace spin::test_support
