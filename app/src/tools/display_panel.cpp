#include "display_panel.h"

#include "../actions.h"
#include "../keys.h"
#include "../ui_widgets.h"

#include <imgui.h>

#include <algorithm>

namespace spin::app {

const char* const kViewLabels[7] = {"Texture", "Checker", "Grid", "ρ", "Quasi-conformal error", "Smooth", "Flat"};
const render::View kViews[7] = {render::View::Texture, render::View::Checker,        render::View::Grid,
                                render::View::Rho,     render::View::QuasiConformal, render::View::Smooth,
                                render::View::Flat};

DisplayPanel::DisplayPanel(EditorParts parts) : Tool(parts) {
  Viewport& v = parts_.viewport;
  ActionTable& a = parts_.actions;
  a.define("view.frame_all", {"Frame all",
                              nullptr,
                              [&v] { v.frameAll(); },
                              "",
                              {{GLFW_KEY_HOME, false, false, "Home"}, {GLFW_KEY_KP_DECIMAL, false, false, "Num ."}},
                              "frame all"});
  a.define("view.orthographic", {"Orthographic",
                                 nullptr,
                                 [&v] { v.camera.orthographic = !v.camera.orthographic; },
                                 "",
                                 {{GLFW_KEY_5, false, false, "5"}, {GLFW_KEY_KP_5, false, false, "Num 5"}},
                                 "perspective / orthographic"});
  // The numpad views: the camera turned to look along an axis (target and distance kept), as in Blender with
  // +Y up (the OBJ convention): front from +Z, right from +X, top from +Y; Ctrl the opposite sides.
  const auto view = [&v](float azimuth, float elevation) {
    return [&v, azimuth, elevation] {
      v.camera.azimuth = azimuth;
      v.camera.elevation = elevation;
      v.keepCamera();
    };
  };
  a.define(
      "view.front",
      {"Front view", nullptr, view(0.0f, 0.0f), "", {{GLFW_KEY_KP_1, false, false, "Num 1"}}, "front view (from +Z)"});
  a.define("view.back", {"Back view",
                         nullptr,
                         view(180.0f, 0.0f),
                         "",
                         {{GLFW_KEY_KP_1, true, false, "Ctrl+Num 1"}},
                         "back view (from -Z)"});
  a.define(
      "view.right",
      {"Right view", nullptr, view(90.0f, 0.0f), "", {{GLFW_KEY_KP_3, false, false, "Num 3"}}, "right view (from +X)"});
  a.define("view.left", {"Left view",
                         nullptr,
                         view(-90.0f, 0.0f),
                         "",
                         {{GLFW_KEY_KP_3, true, false, "Ctrl+Num 3"}},
                         "left view (from -X)"});
  a.define(
      "view.top",
      {"Top view", nullptr, view(0.0f, 89.9f), "", {{GLFW_KEY_KP_7, false, false, "Num 7"}}, "top view (from +Y)"});
  a.define("view.bottom", {"Bottom view",
                           nullptr,
                           view(0.0f, -89.9f),
                           "",
                           {{GLFW_KEY_KP_7, true, false, "Ctrl+Num 7"}},
                           "bottom view (from -Y)"});
  a.define("view.wireframe", {"Wireframe",
                              nullptr,
                              [&v] { v.draw.wireframe = !v.draw.wireframe; },
                              "",
                              {{GLFW_KEY_W, false, false, "W"}},
                              "wireframe"});
  a.define("view.cycle_surface",
           {"Cycle original / deformed / side by side",
            nullptr,
            [&v] { v.surfaceMode = static_cast<SurfaceMode>((static_cast<int>(v.surfaceMode) + 1) % 3); },
            "",
            {{GLFW_KEY_TAB, false, false, "Tab"}},
            "original / deformed / side by side"});
}

void DisplayPanel::saveSession(nlohmann::json& section) const {
  const render::OrbitCamera& c = parts_.viewport.camera;
  const render::DrawOptions& d = parts_.viewport.draw;
  section = {{"view", render::viewName(d.view)},
             {"surface", static_cast<int>(parts_.viewport.surfaceMode)},
             {"wireframe", d.wireframe},
             {"uv_scale", d.uvScale},
             {"rho_range", d.rhoRange},
             {"texture_repeat", d.textureRepeat},
             {"color_bar", d.colorBar},
             {"background", {d.background[0], d.background[1], d.background[2]}},
             {"camera",
              {{"target", {c.target.x, c.target.y, c.target.z}},
               {"distance", c.distance},
               {"azimuth", c.azimuth},
               {"elevation", c.elevation},
               {"fov_y", c.fovY},
               {"orthographic", c.orthographic}}}};
}

SessionRestore DisplayPanel::restoreSession(SessionIn& in) {
  render::DrawOptions d;
  int surface = 1;
  std::string view;
  in.string("view", view);
  if (!view.empty() && !render::parseView(view, d.view))
    in.fail(in.name("view"), "is \"" + view + "\", not a known view");
  in.integer("surface", surface, 0, 2);
  in.boolean("wireframe", d.wireframe);
  in.number("uv_scale", d.uvScale, 1e-3, 1e4);
  in.number("rho_range", d.rhoRange, 0, 1e12);
  in.boolean("texture_repeat", d.textureRepeat);
  in.boolean("color_bar", d.colorBar);
  in.vec3("background", d.background, 0, 1);
  render::OrbitCamera c;
  SessionIn cr = in.child("camera");
  float target[3] = {c.target.x, c.target.y, c.target.z};
  cr.vec3("target", target, -1e30, 1e30);
  c.target = glm::vec3(target[0], target[1], target[2]);
  cr.number("distance", c.distance, 1e-12, 1e30);
  cr.number("azimuth", c.azimuth, -1e6, 1e6);
  cr.number("elevation", c.elevation, -89.9, 89.9);
  cr.number("fov_y", c.fovY, 1, 170);
  cr.boolean("orthographic", c.orthographic);
  return [this, d, surface, c] {
    Viewport& v = parts_.viewport;
    v.draw = d;
    v.surfaceMode = static_cast<SurfaceMode>(std::clamp(surface, 0, 2));
    v.camera = c;
    v.keepCamera();
  };
}

void DisplayPanel::drawPanel() {
  Viewport& v = parts_.viewport;
  int view = 0;
  for (int i = 0; i < 7; ++i)
    if (v.draw.view == kViews[i]) view = i;
  if (ImGui::Combo("view", &view, kViewLabels, 7)) v.draw.view = kViews[view];
  int mode = static_cast<int>(v.surfaceMode);
  ImGui::RadioButton("original", &mode, 0);
  ImGui::SameLine();
  ImGui::RadioButton("deformed", &mode, 1);
  ImGui::SameLine();
  ImGui::RadioButton("side by side", &mode, 2);
  v.surfaceMode = static_cast<SurfaceMode>(mode);
  ImGui::Checkbox("wireframe", &v.draw.wireframe);
  ImGui::SameLine();
  ImGui::Checkbox("orthographic", &v.camera.orthographic);
  ImGui::Checkbox("stand-in while moving", &v.standIn().enabled);
  ImGui::SliderFloat("UV scale", &v.draw.uvScale, 1.0f, 64.0f, "%.1f", ImGuiSliderFlags_Logarithmic);
  if (ImGui::Button("Frame all (Home)")) v.frameAll();
}

void DisplayPanel::addScriptCommands(ScriptTable& table) {
  Viewport& v = parts_.viewport;
  table.add("view", {1, 1, nullptr, [&v](const ScriptArgs& a, ScriptContext& ctx) {
                       render::View view;
                       if (!render::parseView(a[0], view)) return ctx.fail("unknown view '" + a[0] + "'");
                       v.draw.view = view;
                       return true;
                     }});
  table.add("stand-in", {1, 1,
                         [](const ScriptArgs& a) {
                           bool flag = false;
                           return scriptOnOff(a[0], flag) ? "" : "stand-in takes on or off";
                         },
                         [&v](const ScriptArgs& a, ScriptContext&) {
                           scriptOnOff(a[0], v.standIn().enabled);
                           return true;
                         }});
  table.add("surface", {1, 1,
                        [](const ScriptArgs& a) {
                          return a[0] != "original" && a[0] != "deformed" && a[0] != "side-by-side"
                                     ? "surface is original, deformed or side-by-side"
                                     : "";
                        },
                        [&v](const ScriptArgs& a, ScriptContext&) {
                          v.surfaceMode = a[0] == "original"   ? SurfaceMode::Original
                                          : a[0] == "deformed" ? SurfaceMode::Deformed
                                                               : SurfaceMode::SideBySide;
                          return true;
                        }});
  table.add("camera", {2, -1,
                       [](const ScriptArgs& a) -> std::string {
                         if (a.size() % 2 != 0) return "'camera' takes KEY VALUE pairs";
                         double x = 0;
                         bool flag = false;
                         for (std::size_t i = 0; i < a.size(); i += 2) {
                           const std::string &key = a[i], &value = a[i + 1];
                           const bool numeric = key == "azimuth" || key == "elevation" || key == "distance";
                           if (!numeric && key != "orthographic") return "unknown camera setting '" + key + "'";
                           if (numeric && !scriptNumber(value, x)) return key + " is not a number: '" + value + "'";
                           if (key == "distance" && !(x > 0)) return key + " must be > 0";
                           if (key == "orthographic" && !scriptOnOff(value, flag)) return key + " takes on or off";
                         }
                         return "";
                       },
                       [&v](const ScriptArgs& a, ScriptContext&) {
                         render::OrbitCamera& cam = v.camera;
                         double x = 0;
                         for (std::size_t i = 0; i + 1 < a.size(); i += 2) {
                           scriptNumber(a[i + 1], x);
                           if (a[i] == "azimuth") cam.azimuth = static_cast<float>(x);
                           if (a[i] == "elevation") cam.elevation = static_cast<float>(std::clamp(x, -89.9, 89.9));
                           if (a[i] == "distance") cam.distance = static_cast<float>(x);
                           if (a[i] == "orthographic") scriptOnOff(a[i + 1], cam.orthographic);
                         }
                         return true;
                       }});
}

} // namespace spin::app
