#include "mask_tool.h"

#include "../ui_widgets.h"
#include "brush_tool.h"

#include "spin/mesh/geometry.h"

#include <imgui.h>

namespace spin::app {

MaskTool::MaskTool(EditorParts parts, BrushTool& brush) : Tool(parts), brush_(brush) {}

void MaskTool::clear() {
  Document& doc = parts_.document;
  if (!doc.loaded() || doc.mask.size() == 0) return;
  doc.beginEdit();
  doc.mask.resize(0);
  doc.maskChanged();
}

void MaskTool::fill() {
  Document& doc = parts_.document;
  if (!doc.loaded()) return;
  doc.beginEdit();
  doc.mask = Eigen::VectorXd::Ones(doc.mesh->nFaces());
  doc.maskChanged();
}

void MaskTool::invert() {
  Document& doc = parts_.document;
  if (!doc.loaded()) return;
  doc.beginEdit();
  doc.mask = doc.mask.size() ? Eigen::VectorXd(1.0 - doc.mask.array()) : Eigen::VectorXd::Zero(doc.mesh->nFaces());
  doc.maskChanged();
}

void MaskTool::set(const Eigen::VectorXd& mask) {
  Document& doc = parts_.document;
  if (!doc.loaded() || mask.size() != doc.mesh->nFaces()) return;
  doc.beginEdit();
  doc.mask = mask.cwiseMax(0.0).cwiseMin(1.0);
  doc.maskChanged();
}

int MaskTool::maskedFaces() const {
  const Document& doc = parts_.document;
  return static_cast<int>((doc.mask.array() > 0.0).count());
}

void MaskTool::decorate(render::DrawOptions& o) const {
  if (!show_) return;
  const float blue[3] = {0.15f, 0.45f, 0.95f};
  for (int k = 0; k < 3; ++k) o.faceTint.color[k] = blue[k];
  o.faceTint.strength = 0.45f;
}

void MaskTool::drawPanel() {
  Document& doc = parts_.document;
  if (!doc.loaded()) {
    ImGui::TextDisabled("open a mesh first");
    return;
  }
  const bool painting = brush_.enabled() && brush_.brush().mode == BrushMode::Mask;
  if (ImGui::Button(painting ? "Painting the mask (B: brush off)" : "Paint the mask")) {
    brush_.enabled() = true;
    brush_.brush().mode = painting ? BrushMode::Raise : BrushMode::Mask;
  }
  tooltip("the brush in mode 'mask': left-drag masks, Ctrl + left-drag unmasks, with the brush's radius, strength "
          "and falloff (a soft edge)");
  if (ImGui::Button("Fill")) fill();
  ImGui::SameLine();
  if (ImGui::Button("Invert")) invert();
  ImGui::SameLine();
  ImGui::BeginDisabled(doc.mask.size() == 0);
  if (ImGui::Button("Clear")) clear();
  ImGui::EndDisabled();
  ImGui::Checkbox("show the mask (blue tint)", &show_);
  if (doc.mask.size() == 0) {
    ImGui::TextDisabled("no mask: filters and Reset act everywhere");
  } else {
    const Eigen::VectorXd area = faceAreas(doc.mesh->V, doc.mesh->F);
    const double fraction = area.dot(doc.mask) / area.sum();
    ImGui::Text("%d faces masked, %.1f %% of the area (weighted)", maskedFaces(), 100.0 * fraction);
  }
}

void MaskTool::addScriptCommands(ScriptTable& table) {
  table.add("mask", {1, -1,
                     [](const ScriptArgs& a) -> std::string {
                       if (a[0] == "clear" || a[0] == "invert" || a[0] == "fill")
                         return a.size() == 1 ? "" : "'mask " + a[0] + "' takes no arguments";
                       if (a[0] != "brush") return "mask is clear, invert, fill or brush add|remove X Y Z ...";
                       if (a.size() < 5 || (a[1] != "add" && a[1] != "remove") || (a.size() - 2) % 3 != 0)
                         return "mask brush takes add or remove, then points X Y Z ...";
                       double x = 0;
                       for (std::size_t i = 2; i < a.size(); ++i)
                         if (!scriptNumber(a[i], x)) return "a coordinate is not a number: '" + a[i] + "'";
                       return "";
                     },
                     [this](const ScriptArgs& a, ScriptContext& ctx) {
                       if (!parts_.document.loaded()) return ctx.fail("open a mesh first");
                       if (a[0] == "clear") clear();
                       if (a[0] == "invert") invert();
                       if (a[0] == "fill") fill();
                       if (a[0] != "brush") return true;
                       return brush_.scriptStroke(a, 2, true, a[1] == "add" ? BrushMode::Mask : BrushMode::Unmask, ctx);
                     }});
  table.addQuantity("mask-faces",
                    [this](std::string&) -> std::optional<double> { return static_cast<double>(maskedFaces()); });
}

} // namespace spin::app
