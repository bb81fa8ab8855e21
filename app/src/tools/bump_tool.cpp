#include "bump_tool.h"

#include "../ui_widgets.h"

#include "spin/io/rho_source.h"
#include "spin/solver/rho_filters.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace spin::app {

BumpTool::BumpTool(EditorParts parts) : Tool(parts) {}

void BumpTool::meshChanged() {
  unitRho_.resize(0);
  live_ = false;
  amplitude_ = 0.05 * parts_.document.info.radius;
  if (!path_.empty() && image_.width > 0 && parts_.document.mesh->hasUV)
    unitRho_ = rhoFromDisplacement(*parts_.document.mesh, displacementFromImage(*parts_.document.mesh, image_, 1.0));
}

Status BumpTool::loadImage(const std::string& path) {
  const Document& doc = parts_.document;
  Status s = doc.loaded() ? Status::success() : Status::invalid("open a mesh first");
  if (s.ok() && !doc.mesh->hasUV)
    s = Status::invalid(fileName(doc.path) + " has no texture coordinates: a displacement image needs them");
  GrayImage image;
  if (s.ok()) s = loadGrayImage(path, image);
  if (!s.ok()) {
    parts_.messages.error(s.message);
    return s;
  }
  if (previewing()) cancel();
  image_ = std::move(image);
  path_ = absoluteOrSame(path);
  unitRho_ = rhoFromDisplacement(*doc.mesh, displacementFromImage(*doc.mesh, image_, 1.0));
  parts_.messages.info("displacement image " + fileName(path) + " (" + std::to_string(image_.width) + " x " +
                       std::to_string(image_.height) + "): move the amplitude to preview the bump");
  return Status::success();
}

void BumpTool::preview(double amplitude, bool add, bool live) {
  Document& doc = parts_.document;
  if (!doc.loaded() || !hasImage()) return;
  amplitude_ = amplitude;
  add_ = add;
  live_ = live;
  doc.beginPreview(this);
  const Eigen::VectorXd& base = doc.previewBase().rho;
  // What the solver should see is gain x rho: the bump's rho goes in divided by the gain.
  const double g = doc.gain != 0 ? doc.gain : 1.0;
  const Eigen::VectorXd bump = (amplitude / g) * unitRho_;
  if (doc.mask.size() == base.size()) // inside the mask, blended by it
    doc.rho = base + doc.mask.cwiseProduct(add ? bump : Eigen::VectorXd(bump - base));
  else
    doc.rho = add ? Eigen::VectorXd(base + bump) : bump;
  doc.rhoChanged();
  parts_.solve.edited(live);
}

void BumpTool::apply() {
  if (!previewing()) return;
  parts_.document.applyPreview();
  live_ = false;
  parts_.solve.edited(false);
  parts_.messages.info("bump applied (amplitude " + format("%.4g", amplitude_) + ")");
}

void BumpTool::cancel() {
  if (!previewing()) return;
  parts_.document.cancelPreview();
  live_ = false;
  parts_.solve.edited(false);
}

bool BumpTool::cancelInteraction() {
  if (!previewing()) return false;
  cancel();
  return true;
}

void BumpTool::openImageDialog() {
  const Document& doc = parts_.document;
  parts_.dialogs.open("Open displacement image (conformal bump)", FileDialogMode::Open, kImageExtensions,
                      path_.empty() ? (doc.loaded() ? doc.folder() : "") : path_,
                      [this](const std::string& p) { shownToUser(loadImage(p)); });
}

void BumpTool::drawMenuItems(const char* menu) {
  if (std::string(menu) != "File") return;
  const Document& doc = parts_.document;
  if (ImGui::MenuItem("Open displacement image (bump)...", nullptr, false, doc.loaded() && doc.mesh->hasUV))
    openImageDialog();
}

void BumpTool::drawPanel() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) {
    ImGui::TextDisabled("open a mesh first");
    return;
  }
  if (!doc.mesh->hasUV) {
    ImGui::TextDisabled("the mesh has no texture coordinates");
    return;
  }
  ImGui::TextDisabled("displacement g = amplitude x gray at the UVs");
  ImGui::SetNextItemWidth(-70);
  std::string field = path_;
  if (ImGui::InputTextWithHint("##bumpPath", "displacement image", &field, ImGuiInputTextFlags_EnterReturnsTrue) &&
      !field.empty())
    shownToUser(loadImage(field));
  ImGui::SameLine();
  if (ImGui::Button("Browse##bump")) openImageDialog();
  if (!hasImage()) return;
  const double radius = doc.info.radius;
  float amplitude = static_cast<float>(amplitude_);
  const bool moved = ImGui::DragFloat("amplitude", &amplitude, static_cast<float>(radius / 500), -float(radius),
                                      float(radius), "%.4f");
  const bool active = ImGui::IsItemActive();
  ImGui::SameLine();
  ImGui::TextDisabled("(%.3g x radius)", amplitude / radius);
  bool add = add_;
  bool modeChanged = ImGui::RadioButton("add to ρ", add);
  if (modeChanged) add = true;
  ImGui::SameLine();
  if (ImGui::RadioButton("replace ρ", !add)) add = false, modeChanged = true;
  if (moved || modeChanged || (live_ && !active)) preview(amplitude, add, active);
  if (!previewing()) {
    if (ImGui::Button("Preview##bump")) preview(amplitude_, add_, false);
  } else {
    if (ImGui::Button("Apply##bump")) apply();
    ImGui::SameLine();
    if (ImGui::Button("Cancel##bump")) cancel();
  }
}

void BumpTool::addScriptCommands(ScriptTable& table) {
  table.add("bump", {2, 3,
                     [](const ScriptArgs& a) -> std::string {
                       const std::string n = expectNumber(a, 1, "the amplitude");
                       if (!n.empty()) return n;
                       return a.size() == 3 && a[2] != "add" && a[2] != "replace" ? "bump takes add or replace" : "";
                     },
                     [this](const ScriptArgs& a, ScriptContext& ctx) {
                       if (!ctx.check(loadImage(ctx.resolve(a[0])))) return true;
                       double amplitude = 0;
                       scriptNumber(a[1], amplitude);
                       preview(amplitude, a.size() < 3 || a[2] == "add", false);
                       apply();
                       return true;
                     }});
}

} // namespace spin::app
