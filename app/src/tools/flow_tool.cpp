#include "flow_tool.h"

#include "../ui_widgets.h"

#include "spin/solver/willmore.h"

#include <imgui.h>

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace fs = std::filesystem;

namespace spin::app {

namespace {
constexpr std::size_t kSurfaceBytes = 1u << 30; // the kept steps' surfaces, at most
}

FlowTool::FlowTool(EditorParts parts) : Tool(parts) {}

void FlowTool::meshChanged() {
  H_.resize(0);
  flowing_ = playing_ = false;
  t_ = 0;
  waiting_ = 0;
  energies_.clear();
  surfaces_.clear();
}

const Eigen::VectorXd& FlowTool::meanCurvature() {
  const Document& doc = parts_.document;
  if (H_.size() != doc.mesh->nFaces()) H_ = meanCurvaturePerFace(*doc.mesh, doc.mesh->V);
  return H_;
}

double FlowTool::currentEnergy() const {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return 0;
  return willmoreEnergy(*doc.mesh, doc.hasDeformed ? doc.deformed : doc.mesh->V);
}

void FlowTool::begin() {
  const Document& doc = parts_.document;
  rho0_ = doc.effectiveRho();
  t_ = 0;
  flowing_ = true;
  energies_.assign(1, currentEnergy());
  surfaces_.clear();
}

void FlowTool::submit(const Eigen::VectorXd& rho) {
  Document& doc = parts_.document;
  doc.beginEdit(); // one undo entry per step
  doc.rho = rho;
  doc.gain = 1.0; // the flow's rho is what the solver gets
  doc.rhoChanged();
  waiting_ = parts_.solve.requestSolve();
}

void FlowTool::step() {
  const Document& doc = parts_.document;
  if (!doc.loaded() || waiting_) return;
  if (!flowing_) begin();
  t_ += dt;
  submit((1 - t_) * rho0_ - t_ * meanCurvature());
}

void FlowTool::minimalSurface() {
  if (!parts_.document.loaded() || waiting_) return;
  begin();
  t_ = 1;
  submit(-meanCurvature());
}

void FlowTool::stop() {
  playing_ = false;
  flowing_ = false;
}

bool FlowTool::cancelInteraction() {
  if (!playing_ && !waiting_) return false;
  playing_ = false;
  if (waiting_) parts_.solve.cancel();
  waiting_ = 0;
  return true;
}

void FlowTool::update() {
  if (!waiting_) return;
  const Document& doc = parts_.document;
  const SolveSummary& last = parts_.solve.last();
  if (parts_.solve.solving() && !(last.valid && last.generation >= waiting_)) return;
  const bool done = last.valid && last.generation == waiting_ && doc.shownGeneration == waiting_;
  waiting_ = 0;
  if (!done) { // failed, cancelled or replaced by another request: the flow pauses
    playing_ = false;
    parts_.messages.warning("the Willmore flow paused: its step's solve did not finish");
    return;
  }
  energies_.push_back(currentEnergy());
  std::size_t bytes = 0;
  for (const Eigen::MatrixX3d& s : surfaces_) bytes += static_cast<std::size_t>(s.size()) * sizeof(double);
  if (bytes + doc.deformed.size() * sizeof(double) <= kSurfaceBytes) surfaces_.push_back(doc.deformed);
  if (playing_ && t_ + dt <= 1.0 + 1e-9)
    step();
  else
    playing_ = false;
}

Status FlowTool::exportSequence(const std::string& prefix) {
  const Document& doc = parts_.document;
  if (surfaces_.empty()) return Status::invalid("no steps to export: run the flow first");
  for (std::size_t k = 0; k < surfaces_.size(); ++k) {
    std::vector<Eigen::Vector3d> positions = doc.model.positions;
    for (int v = 0; v < doc.mesh->nVertices(); ++v)
      positions[doc.mesh->vertexToObj[v]] = surfaces_[k].row(v).transpose();
    char name[32];
    std::snprintf(name, sizeof name, "_%03zu.obj", k + 1);
    const Status s = writeObj(prefix + name, doc.model, positions);
    if (!s.ok()) {
      parts_.messages.error(s.message);
      return s;
    }
  }
  parts_.messages.info("exported " + std::to_string(surfaces_.size()) + " steps as " + prefix + "_NNN.obj");
  return Status::success();
}

void FlowTool::drawPanel() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) {
    ImGui::TextDisabled("open a mesh first");
    return;
  }
  float size = static_cast<float>(dt);
  if (ImGui::SliderFloat("dt", &size, 0.01f, 1.0f, "%.3f", ImGuiSliderFlags_Logarithmic)) dt = size;
  ImGui::BeginDisabled(waiting_ != 0);
  if (ImGui::Button("Step")) step();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (!playing_) {
    ImGui::BeginDisabled(t_ + dt > 1.0 + 1e-9 && flowing_);
    if (ImGui::Button("Play")) play();
    ImGui::EndDisabled();
  } else if (ImGui::Button("Pause")) {
    pause();
  }
  ImGui::SameLine();
  ImGui::BeginDisabled(!flowing_);
  if (ImGui::Button("Stop")) stop();
  ImGui::EndDisabled();
  if (ImGui::Button("Minimal surface in one step (ρ = -H)")) minimalSurface();
  tooltip("removes all mean curvature: on a disk, the minimal surface of its boundary (Figure 16 top)");
  if (doc.mesh->closed()) hint("closed surface: the disk's closed form, not the exact flow here (Sec. 7.3)");
  // At t = 1 the disk's closed form leaves no mean curvature; on a closed surface it does not (Sec. 7.3).
  if (flowing_) ImGui::Text("t = %.3g%s", t_, t_ >= 1 - 1e-9 && !doc.mesh->closed() ? " (mean curvature gone)" : "");
  if (!energies_.empty()) {
    const std::vector<double> values(energies_.begin(), energies_.end());
    plotWithAxes("##willmore", values, "W = ∫H² dA", "step", 80.0f);
    ImGui::Text("Willmore energy %.5g -> %.5g (%zu steps)", energies_.front(), energies_.back(), energies_.size() - 1);
  }
  ImGui::BeginDisabled(surfaces_.empty());
  if (ImGui::Button("Export steps as OBJs...")) {
    parts_.dialogs.open("Export the flow's steps (PREFIX_001.obj, ...)", FileDialogMode::Save, {".obj"},
                        doc.besideMesh("-flow.obj"), [this](const std::string& p) {
                          const fs::path path(p);
                          warnOnFailure(parts_.messages, exportSequence((path.parent_path() / path.stem()).string()));
                        });
  }
  ImGui::EndDisabled();
}

void FlowTool::addScriptCommands(ScriptTable& table) {
  table.add("flow", {2, 2,
                     [](const ScriptArgs& a) -> std::string {
                       double n = 0, t = 0;
                       if (!scriptNumber(a[0], n) || n < 1 || n > 100000 || n != std::floor(n))
                         return "the number of steps is a count >= 1";
                       if (!scriptNumber(a[1], t) || !(t > 0)) return "dt must be a number > 0";
                       return "";
                     },
                     [this](const ScriptArgs& a, ScriptContext& ctx) {
                       if (!parts_.document.loaded()) return ctx.fail("open a mesh first");
                       if (ctx.start()) {
                         double n = 0;
                         scriptNumber(a[0], n);
                         scriptNumber(a[1], dt);
                         stop();
                         ctx.sample = static_cast<std::size_t>(n); // steps to go
                         step();
                       }
                       update();
                       if (waiting_) return false;
                       if (!parts_.solve.lastError().empty()) return ctx.fail(parts_.solve.lastError());
                       if (--ctx.sample == 0) return true;
                       step();
                       return false;
                     }});
  table.addQuantity("willmore", [this](std::string& why) -> std::optional<double> {
    if (parts_.document.loaded()) return currentEnergy();
    why = "no mesh";
    return std::nullopt;
  });
}

} // namespace spin::app
