#include "rho_source_tool.h"

#include "../actions.h"
#include "../keys.h"
#include "../ui_widgets.h"

#include "spin/io/rho_source.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace spin::app {

RhoSourceTool::RhoSourceTool(EditorParts parts) : Tool(parts) {
  parts_.actions.define("rho.open_image", {"Open ρ image...",
                                           nullptr,
                                           [this] { openImageDialog(); },
                                           "",
                                           {{GLFW_KEY_I, true, false, "Ctrl+I"}},
                                           "open a ρ image"});
  parts_.actions.define("rho.reset", {"Reset ρ", nullptr, [this] { reset(); }});
}

void RhoSourceTool::drawMenuItems(const char* menu) {
  if (std::string(menu) != "File") return;
  const Document& doc = parts_.document;
  if (ImGui::MenuItem("Import ρ file...", nullptr, false, doc.loaded())) openImportDialog();
  if (ImGui::MenuItem("Export ρ file...", nullptr, false, doc.loaded())) openExportFileDialog();
  if (ImGui::MenuItem("Export ρ image...", nullptr, false, doc.loaded() && doc.mesh->hasUV)) openExportImageDialog();
}

// === Operations

Status RhoSourceTool::loadImage(const std::string& path, double scale, bool edit) {
  Document& doc = parts_.document;
  Messages& messages = parts_.messages;
  if (!std::isfinite(scale)) {
    const Status s = Status::invalid("the rho scale must be a finite number");
    messages.error(s.message);
    return s;
  }
  GrayImage image;
  const Status s = loadGrayImage(path, image);
  if (!s.ok()) {
    messages.error(s.message);
    return s;
  }
  if (edit) doc.beginEdit();
  const bool wasDirty = doc.dirty;
  doc.image.image = std::move(image);
  doc.image.loaded = true;
  doc.image.path = absoluteOrSame(path);
  doc.image.scale = scale;
  std::error_code ec;
  doc.image.time = fs::last_write_time(doc.image.path, ec);
  pathField_ = doc.image.path;
  const Status r = doc.recomputeRhoFromImage();
  if (!r.ok()) {
    messages.error(r.message);
    return r;
  }
  if (doc.loaded())
    messages.info("ρ from " + fileName(path) + ": [" + format("%.3g", doc.rho.minCoeff()) + ", " +
                  format("%.3g", doc.rho.maxCoeff()) + "]");
  else
    messages.info("ρ image " + fileName(path) + " loaded (applies to the next mesh)");
  if (edit)
    parts_.solve.edited(false);
  else
    doc.dirty = wasDirty; // what came with the open is not a change
  return Status::success();
}

Status RhoSourceTool::setScale(double scale) {
  Document& doc = parts_.document;
  if (!std::isfinite(scale)) return Status::invalid("the rho scale must be a finite number");
  doc.beginEdit();
  doc.image.scale = scale;
  const Status r = doc.recomputeRhoFromImage();
  if (!r.ok())
    parts_.messages.warning(r.message);
  else
    parts_.solve.edited(false);
  return r;
}

void RhoSourceTool::reset() {
  Document& doc = parts_.document;
  if (doc.loaded() && doc.mask.size() == doc.rho.size()) { // inside the mask only, blended by it
    doc.beginEdit();
    doc.rho = doc.rho.cwiseProduct((1.0 - doc.mask.array()).matrix());
    doc.rhoChanged();
    parts_.solve.edited(false);
    return;
  }
  doc.beginEdit();
  doc.image.image = GrayImage{};
  doc.image.loaded = false;
  doc.image.path.clear();
  doc.image.time = {};
  pathField_.clear();
  warnOnFailure(parts_.messages, doc.recomputeRhoFromImage());
  parts_.solve.edited(false);
}

Status RhoSourceTool::setGain(double gain) {
  Document& doc = parts_.document;
  if (!std::isfinite(gain) || std::abs(gain) > 1e6) {
    const Status s = Status::invalid("the rho gain must be a finite number of at most 1e6 in size");
    parts_.messages.error(s.message);
    return s;
  }
  if (gain == doc.gain) return Status::success();
  doc.beginEdit();
  doc.gain = gain;
  doc.rhoChanged();
  parts_.solve.edited(false);
  return Status::success();
}

Status RhoSourceTool::importFile(const std::string& path) {
  Document& doc = parts_.document;
  if (!doc.loaded()) return Status::invalid("open a mesh first");
  Eigen::VectorXd rho;
  const Status s = rhoFromFile(path, doc.mesh->nFaces(), rho);
  if (!s.ok()) {
    parts_.messages.error(s.message); // rho stays as it was
    return s;
  }
  doc.beginEdit();
  doc.rho = std::move(rho);
  const bool gainReset = doc.gain != 1.0;
  doc.gain = 1.0; // what was imported is what the solver gets
  doc.rhoChanged();
  parts_.messages.info("ρ from " + fileName(path) + (gainReset ? " (gain reset to 1)" : ""));
  parts_.solve.edited(false);
  return Status::success();
}

Status RhoSourceTool::exportFile(const std::string& path) {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return Status::invalid("open a mesh first");
  const Status s = writeRhoFile(path, doc.effectiveRho());
  if (s.ok())
    parts_.messages.info("ρ written to " + fileName(path));
  else
    parts_.messages.error(s.message);
  return s;
}

Status RhoSourceTool::exportImage(const std::string& path, int bits) {
  const Document& doc = parts_.document;
  Status s = doc.loaded() ? Status::success() : Status::invalid("open a mesh first");
  GrayImage image;
  const Eigen::VectorXd rho = doc.loaded() ? doc.effectiveRho() : Eigen::VectorXd();
  if (s.ok()) {
    const int w = doc.image.loaded ? doc.image.image.width : 1024, h = doc.image.loaded ? doc.image.image.height : 1024;
    s = rhoToImage(*doc.mesh, rho, doc.image.scale, w, h, image);
  }
  if (s.ok()) s = writeGrayPng(path, image, bits);
  if (s.ok() && rho.size() && rho.cwiseAbs().maxCoeff() > std::abs(doc.image.scale))
    parts_.messages.warning("|ρ| exceeds the scale " + format("%.3g", doc.image.scale) + ": the image clips it");
  if (s.ok())
    parts_.messages.info("ρ image written to " + fileName(path) + " (" + std::to_string(bits) + " bit)");
  else
    parts_.messages.error(s.message);
  return s;
}

void RhoSourceTool::meshChanged() {
  pathField_ = parts_.document.image.path; // "" once another mesh replaced the image's
}

SessionRestore RhoSourceTool::restoreSession(SessionIn& in) {
  // No section of its own: the image is the document's (rho_image), remembered (and watched) but not re-applied:
  // the session's rho is what was painted.
  return [this, path = in.context().session->rhoImagePath] {
    Document& doc = parts_.document;
    pathField_.clear();
    if (path.empty()) return;
    GrayImage image;
    if (loadGrayImage(path, image).ok()) {
      doc.image.image = std::move(image);
      doc.image.loaded = true;
      doc.image.path = path;
      pathField_ = doc.image.path;
      std::error_code ec;
      doc.image.time = fs::last_write_time(doc.image.path, ec);
    } else {
      parts_.messages.warning("the session's ρ image " + path + " is gone (ρ is kept)");
    }
  };
}

void RhoSourceTool::update() {
  // The rho image: reloaded (an undoable edit) when its file changes, checked twice a second.
  Document& doc = parts_.document;
  const auto now = std::chrono::steady_clock::now();
  if (!doc.image.loaded || doc.image.path.empty() || doc.liveEdit ||
      std::chrono::duration<double>(now - watchedAt_).count() < 0.5)
    return;
  watchedAt_ = now;
  std::error_code ec;
  const fs::file_time_type t = fs::last_write_time(doc.image.path, ec);
  if (ec || t == doc.image.time) return;
  GrayImage image;
  if (!loadGrayImage(doc.image.path, image).ok()) return; // a half-written file: the next check tries again
  doc.image.time = t;
  doc.beginEdit();
  doc.image.image = std::move(image);
  const Status r = doc.recomputeRhoFromImage();
  if (r.ok())
    parts_.messages.info("ρ image " + fileName(doc.image.path) + " changed on disk: reloaded");
  else
    parts_.messages.warning(r.message);
  parts_.solve.edited(false);
}

// === Dialogs

void RhoSourceTool::openImageDialog() {
  const Document& doc = parts_.document;
  parts_.dialogs.open("Open ρ image", FileDialogMode::Open, kImageExtensions,
                      doc.image.path.empty() ? (doc.loaded() ? doc.folder() : std::string()) : doc.image.path,
                      [this](const std::string& p) { shownToUser(loadImage(p, parts_.document.image.scale)); });
}

void RhoSourceTool::openImportDialog() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return;
  parts_.dialogs.open("Import ρ (one value per face)", FileDialogMode::Open, {".txt"}, doc.folder(),
                      [this](const std::string& p) { shownToUser(importFile(p)); });
}

void RhoSourceTool::openExportFileDialog() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return;
  parts_.dialogs.open("Export ρ (one value per face)", FileDialogMode::Save, {".txt"}, doc.besideMesh("-rho.txt"),
                      [this](const std::string& p) { shownToUser(exportFile(p)); });
}

void RhoSourceTool::openExportImageDialog() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return;
  parts_.dialogs.open(
      "Export ρ image (through the UVs)", FileDialogMode::Save, {".png"}, doc.besideMesh("-rho.png"),
      [this](const std::string& p) { shownToUser(exportImage(p, imageBits_)); },
      [this] {
        ImGui::RadioButton("16 bit", &imageBits_, 16);
        ImGui::SameLine();
        ImGui::RadioButton("8 bit", &imageBits_, 8);
        ImGui::SameLine();
        ImGui::TextDisabled("gray = (ρ / %.3g + 1) / 2", parts_.document.image.scale);
      });
}

// === Panel

void RhoSourceTool::drawPanel() {
  Document& doc = parts_.document;
  hint("grayscale image at the UVs: ρ = (2g - 1) · scale");
  ImGui::SetNextItemWidth(-70);
  if (ImGui::InputTextWithHint("##rhoPath", "image path", &pathField_, ImGuiInputTextFlags_EnterReturnsTrue) &&
      !pathField_.empty())
    shownToUser(loadImage(pathField_, doc.image.scale));
  ImGui::SameLine();
  if (ImGui::Button("Browse")) openImageDialog();
  // The scale in the mesh's units (SpinXForm's meaning: ρ per unit length) and as scale x radius, the same on
  // any size of model; either field sets it.
  double scale = doc.image.scale;
  const double radius = parts_.document.modelRadius();
  ImGui::SetNextItemWidth(-100);
  if (ImGui::InputDouble("scale", &scale, 0.5, 1.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue) &&
      scale != doc.image.scale)
    warnOnFailure(parts_.messages, setScale(scale));
  tooltip("ρ = (2g - 1) x scale, ρ per unit of the mesh's length");
  double relative = doc.image.scale * radius;
  ImGui::SetNextItemWidth(-100);
  if (ImGui::InputDouble("scale x R", &relative, 0.5, 1.0, "%.3g", ImGuiInputTextFlags_EnterReturnsTrue) &&
      relative != doc.image.scale * radius)
    warnOnFailure(parts_.messages, setScale(relative / radius));
  tooltip("the scale x the model's radius R: the same number gives the same shape on a model of any size");
  ImGui::BeginDisabled(!doc.image.loaded && !(doc.rho.size() > 0 && doc.rho.cwiseAbs().maxCoeff() > 0));
  if (ImGui::Button("Reset ρ")) reset();
  ImGui::EndDisabled();
  tooltip("ρ = 0 everywhere: forgets the image and the paint (undoable)");
  // The global gain: one undo step per drag of the slider.
  float gain = static_cast<float>(doc.gain);
  ImGui::SetNextItemWidth(120);
  const bool gainChanged = ImGui::DragFloat("gain", &gain, 0.01f, -100.0f, 100.0f, "%.3f");
  if (ImGui::IsItemActivated()) gainDragStart_ = doc.gain;
  if (gainChanged) {
    doc.gain = gain;
    doc.rhoChanged();
  }
  if (ImGui::IsItemDeactivatedAfterEdit()) {
    const double finalGain = doc.gain;
    doc.gain = gainDragStart_;
    shownToUser(setGain(finalGain));
  }
  tooltip("the solver gets gain x the painted ρ; ρ is in 1 / (mesh length unit)");
  if (doc.loaded() && doc.rho.size() > 0) {
    // gain x rho without a copy (a negative gain swaps the ends); the radius was measured at load.
    const double a = doc.gain * doc.rho.minCoeff(), c = doc.gain * doc.rho.maxCoeff();
    const double lo = std::min(a, c), hi = std::max(a, c), radius = doc.info.radius;
    // Two lines, so that a narrow panel never breaks a number.
    ImGui::Text("ρ in [%.3g, %.3g] per unit", lo, hi);
    ImGui::Text("ρ x radius in [%.3g, %.3g]", lo * radius, hi * radius);
  } else if (doc.image.loaded) {
    ImGui::TextDisabled("%s (%d x %d), no mesh yet", fileName(doc.image.path).c_str(), doc.image.image.width,
                        doc.image.image.height);
  } else {
    ImGui::TextDisabled("no ρ image: ρ = 0 (the identity)");
  }
}

// === Script

void RhoSourceTool::addScriptCommands(ScriptTable& table) {
  table.add("rho-image",
            {1, 2, [](const ScriptArgs& a) { return a.size() == 2 ? expectNumber(a, 1, "the scale") : ""; },
             [this](const ScriptArgs& a, ScriptContext& ctx) {
               double scale = parts_.document.image.scale;
               if (a.size() == 2) scriptNumber(a[1], scale);
               return ctx.check(loadImage(ctx.resolve(a[0]), scale));
             }});
  table.add("rho-scale", {1, 1, [](const ScriptArgs& a) { return expectNumber(a, 0, "the scale"); },
                          [this](const ScriptArgs& a, ScriptContext& ctx) {
                            double scale = 0;
                            scriptNumber(a[0], scale);
                            return ctx.check(setScale(scale));
                          }});
  table.add("rho-scale-relative", {1, 1, [](const ScriptArgs& a) { return expectNumber(a, 0, "the scale x radius"); },
                                   [this](const ScriptArgs& a, ScriptContext& ctx) {
                                     double relative = 0;
                                     scriptNumber(a[0], relative);
                                     return ctx.check(setScale(relative / parts_.document.modelRadius()));
                                   }});
  table.add("import-rho", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                             return ctx.check(importFile(ctx.resolve(a[0])));
                           }});
  table.add("export-rho", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                             return ctx.check(exportFile(ctx.resolve(a[0])));
                           }});
  table.add("export-rho-image",
            {1, 2,
             [](const ScriptArgs& a) {
               return a.size() == 2 && a[1] != "8" && a[1] != "16" ? "the bit depth is 8 or 16" : "";
             },
             [this](const ScriptArgs& a, ScriptContext& ctx) {
               return ctx.check(exportImage(ctx.resolve(a[0]), a.size() == 2 && a[1] == "8" ? 8 : 16));
             }});
  table.add("gain", {1, 1, [](const ScriptArgs& a) { return expectNumber(a, 0, "the gain"); },
                     [this](const ScriptArgs& a, ScriptContext& ctx) {
                       double g = 0;
                       scriptNumber(a[0], g);
                       return ctx.check(setGain(g));
                     }});
  const auto rho = [this] { return parts_.document.effectiveRho(); };
  table.addQuantity("rho-min", [rho](std::string&) -> std::optional<double> {
    const Eigen::VectorXd r = rho();
    return r.size() ? r.minCoeff() : 0.0;
  });
  table.addQuantity("rho-max", [rho](std::string&) -> std::optional<double> {
    const Eigen::VectorXd r = rho();
    return r.size() ? r.maxCoeff() : 0.0;
  });
  table.addQuantity("rho-nonzero", [rho](std::string&) -> std::optional<double> {
    return static_cast<double>((rho().array() != 0.0).count());
  });
  table.addQuantity("gain", [this](std::string&) -> std::optional<double> { return parts_.document.gain; });
  table.addQuantity("rho-scale", [this](std::string&) -> std::optional<double> { return parts_.document.image.scale; });
  table.addQuantity("rho-scale-relative", [this](std::string&) -> std::optional<double> {
    return parts_.document.image.scale * parts_.document.modelRadius();
  });
}

} // namespace spin::app
