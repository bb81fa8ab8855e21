#include "panels.h"

#include "../ui_widgets.h"

#include <cmath>

namespace spin::app {

void drawSceneLabels(const Document& doc, const SolveController& solve, const Viewport& viewport,
                     float framebufferScaleX) {
  ImDrawList* draw = ImGui::GetBackgroundDrawList();
  const ImU32 textColor = IM_COL32(235, 235, 235, 220), dimColor = IM_COL32(200, 200, 200, 160);
  const Rect& scene = viewport.sceneRect();
  if (!doc.loaded()) {
    const char* hint = "Open a mesh: File > Open..., Open Recent, or drop a mesh file here";
    const ImVec2 size = ImGui::CalcTextSize(hint);
    draw->AddText(ImVec2(scene.x + (scene.w - size.x) / 2, scene.y + (scene.h - size.y) / 2), dimColor, hint);
    return;
  }
  const float pad = 8.0f;
  if (viewport.surfaceMode == SurfaceMode::SideBySide) {
    draw->AddText(ImVec2(scene.x + pad, scene.y + pad), textColor,
                  viewport.targetBeside && doc.target ? "target" : "original");
    draw->AddText(ImVec2(scene.x + scene.w / 2 + pad, scene.y + pad), textColor,
                  doc.hasDeformed   ? "deformed"
                  : solve.solving() ? "deformed (solving...)"
                                    : "deformed (not solved yet)");
  } else if (viewport.surfaceMode == SurfaceMode::Deformed && !doc.hasDeformed) {
    draw->AddText(ImVec2(scene.x + pad, scene.y + pad), dimColor,
                  !doc.mesh->solvable() ? "needs a repair: Mesh problems > Repair..."
                  : solve.solving()     ? "solving..." // the progress line is at the bottom
                                        : "not solved yet: press Space");
  }
  if (viewport.standIn().drewStandIn()) {
    const char* text = "stand-in while moving";
    draw->AddText(ImVec2(scene.x + scene.w - ImGui::CalcTextSize(text).x - pad, scene.y + pad), dimColor, text);
  }
  if (solve.solving()) {
    const std::string text = progressText(solve.progress());
    draw->AddText(ImVec2(scene.x + pad, scene.y + scene.h - ImGui::GetFontSize() - pad), textColor, text.c_str());
  }
  // Labels of the renderer's colour bar (NDC x from 1 - 60 / width, i.e. 30 pixels from the right; y over the
  // middle 70 %).
  const render::DrawOptions& o = viewport.draw;
  const bool bar = o.colorBar && (o.view == render::View::Rho || o.view == render::View::QuasiConformal);
  if (!bar || scene.w <= 120) return;
  std::string top, middle, bottom;
  if (o.view == render::View::Rho) {
    const double range =
        o.rhoRange > 0 ? o.rhoRange : (doc.rho.size() ? std::abs(doc.gain) * doc.rho.cwiseAbs().maxCoeff() : 0.0);
    top = format("%+.3g", range);
    middle = "0";
    bottom = format("%+.3g", -range);
  } else {
    top = "1.5";
    middle = "1.25";
    bottom = "1";
  }
  const float barLeft = scene.x + scene.w - 30.0f / framebufferScaleX; // NDC 1 - 60 / width
  const float y0 = scene.y + 0.15f * scene.h, y1 = scene.y + 0.85f * scene.h;
  const float half = ImGui::GetFontSize() / 2;
  const std::pair<float, const std::string*> labels[] = {{y0, &top}, {(y0 + y1) / 2, &middle}, {y1, &bottom}};
  for (const auto& [y, label] : labels) {
    const float w = ImGui::CalcTextSize(label->c_str()).x;
    draw->AddText(ImVec2(barLeft - w - 6, y - half), textColor, label->c_str());
  }
}

} // namespace spin::app
