#include "panels.h"

#include "../file_dialog.h"
#include "../ui_widgets.h"

namespace spin::app {

void drawInspector(const Document& doc, const SolveController& solve, float x, float y, float width, float height) {
  ImGui::SetNextWindowPos(ImVec2(x, y), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(width, height), ImGuiCond_Always);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                                 ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoBringToFrontOnFocus |
                                 ImGuiWindowFlags_NoResize;
  if (ImGui::Begin("Inspector", nullptr, flags)) {
    if (!doc.loaded()) {
      ImGui::TextDisabled("no mesh");
    } else {
      const MeshInfo& i = doc.info;
      ImGui::TextWrapped("%s", doc.path.c_str());
      if (ImGui::CollapsingHeader("Mesh", ImGuiTreeNodeFlags_DefaultOpen) && beginTable("##mesh")) {
        row("vertices", i.nVertices);
        row("faces", i.nFaces);
        row("polygons", i.nPolygons);
        row("edges", i.nEdges);
        row("boundary loops", i.nBoundaryLoops);
        row("genus", i.genus);
        row("components", i.nComponents);
        row("Euler characteristic", i.eulerCharacteristic);
        row("unused vertices", i.nUnusedVertices);
        row("texture coordinates", i.hasUV ? "yes" : "no");
        row("texture",
            i.texturePath.empty() ? "none" : fileName(i.texturePath) + (i.textureMissing ? " (missing)" : ""));
        row("OBJ warnings", i.nWarnings);
        ImGui::EndTable();
        if (!i.texturePath.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", i.texturePath.c_str());
        if (i.textureMissing) ImGui::TextColored(kWarningColor, "texture missing: %s", i.texturePath.c_str());
      }
      if (ImGui::CollapsingHeader("Solve statistics", ImGuiTreeNodeFlags_DefaultOpen)) {
        if (solve.last().valid)
          drawSolveSummary(solve.last(), true);
        else
          ImGui::TextDisabled(solve.solving() ? "solving..." : "not solved yet");
        if (!solve.lastError().empty()) ImGui::TextColored(kErrorColor, "last solve failed");
      }
    }
  }
  ImGui::End();
}

} // namespace spin::app
