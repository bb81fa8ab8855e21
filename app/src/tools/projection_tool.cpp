#include "projection_tool.h"

#include "../ui_widgets.h"

#include "spin/mesh/geometry.h"
#include "spin/solver/projection.h"

#include <imgui.h>

#include <filesystem>

namespace fs = std::filesystem;

namespace spin::app {

ProjectionTool::ProjectionTool(EditorParts parts) : Tool(parts) {}

void ProjectionTool::meshChanged() {
  fit_.reset();
  waiting_ = projection_ = 0;
  parts_.viewport.targetBeside = false;
}

Status ProjectionTool::loadTarget(const std::string& path) {
  Document& doc = parts_.document;
  Status s = doc.loaded() ? Status::success() : Status::invalid("open a mesh first");
  ObjModel model;
  TriMesh target;
  if (s.ok()) s = loadAnyMesh(path, model, target);
  if (s.ok() && (target.nVertices() != doc.mesh->nVertices() || target.F != doc.mesh->F))
    s = Status::invalid(
        fileName(path) + " has " + std::to_string(target.nVertices()) + " vertices and " +
        std::to_string(target.nFaces()) + " faces" +
        (target.nVertices() == doc.mesh->nVertices() && target.nFaces() == doc.mesh->nFaces() ? " in another order"
                                                                                              : "") +
        "; a projection needs a deformation of " + fileName(doc.path) + " (" + std::to_string(doc.mesh->nVertices()) +
        " vertices, " + std::to_string(doc.mesh->nFaces()) + " faces, the same faces)");
  if (!s.ok()) {
    parts_.messages.error(s.message);
    return s;
  }
  const QuasiConformalStats q =
      quasiConformalStats(quasiConformalError(doc.mesh->V, target.V, doc.mesh->F), faceAreas(doc.mesh->V, doc.mesh->F));
  targetQMean_ = q.mean;
  targetQMax_ = q.max;
  doc.target = std::make_shared<const Eigen::MatrixX3d>(target.V);
  doc.targetChanged();
  path_ = absoluteOrSame(path);
  fit_.reset();
  projection_ = 0;
  parts_.messages.info("target " + fileName(path) + ": Q_mean " + format("%.4f", q.mean) + " against " +
                       fileName(doc.path) + "; press Project");
  return Status::success();
}

Status ProjectionTool::project(double blend) {
  Document& doc = parts_.document;
  if (!doc.target) return Status::invalid("open a target mesh first");
  blend_ = std::clamp(blend, 0.0, 1.0);
  waiting_ = projection_ = parts_.solve.requestProjection(doc.target, blend_, this);
  return waiting_ ? Status::success() : Status::invalid("nothing to project: open a mesh first");
}

void ProjectionTool::setBlend(double blend, bool live) {
  blend_ = std::clamp(blend, 0.0, 1.0);
  if (!fit_ || !parts_.document.target) return;
  (void)live;
  auto lambda = std::make_shared<Eigen::MatrixX4d>((1 - blend_) * fit_->alignedLambda + blend_ * fit_->mu);
  const std::uint64_t g = parts_.solve.requestReconstruction(std::move(lambda), parts_.document.target, this);
  waiting_ = g ? g : parts_.solve.newestRequest();
}

Status ProjectionTool::applyRho() {
  Document& doc = parts_.document;
  if (!fit_) return Status::invalid("nothing to apply: project first");
  doc.beginEdit();
  doc.rho = fit_->rho;
  doc.gain = 1.0; // the fitted rho is what the solver gets
  doc.rhoChanged();
  parts_.solve.requestSolve();
  parts_.messages.info("ρ of the projection applied: paint on from here");
  return Status::success();
}

void ProjectionTool::update() {
  const Document& doc = parts_.document;
  const SolveSummary& last = parts_.solve.last();
  if (projection_ && last.valid && last.generation == projection_ && last.owner == this && last.projection)
    fit_ = last.projection;
  if (doc.deformedRevision != seenDeformed_) {
    seenDeformed_ = doc.deformedRevision;
    if (last.owner == this && doc.target && doc.hasDeformed) {
      distance_ = relativeDistance(doc.deformed, *doc.target);
      resultQMean_ = last.result.qMean;
    }
  }
  // Waiting ends with the outcome of our request, or when nothing more is coming (cancelled, failed, replaced).
  if (waiting_ && (!parts_.solve.solving() || (last.valid && last.generation >= waiting_))) waiting_ = 0;
}

void ProjectionTool::decorate(render::DrawOptions& o) const {
  if (ghost_ != Ghost::Over || !parts_.document.target) return;
  render::TranslucentSurface ghost; // the target over the surface
  ghost.surface = render::Surface::Target;
  const float color[3] = {0.45f, 0.95f, 0.75f};
  for (int k = 0; k < 3; ++k) ghost.color[k] = color[k];
  ghost.alpha = 0.35f;
  o.translucent.push_back(ghost);
}

void ProjectionTool::openTargetDialog() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return;
  parts_.dialogs.open("Open the target of a projection (same vertices and faces)", FileDialogMode::Open,
                      kMeshExtensions, path_.empty() ? doc.folder() : path_,
                      [this](const std::string& p) { shownToUser(loadTarget(p)); });
}

void ProjectionTool::drawMenuItems(const char* menu) {
  if (std::string(menu) == "File" &&
      ImGui::MenuItem("Open projection target...", nullptr, false, parts_.document.loaded()))
    openTargetDialog();
}

void ProjectionTool::drawPanel() {
  Document& doc = parts_.document;
  if (!doc.loaded()) {
    ImGui::TextDisabled("open a mesh first");
    return;
  }
  if (ImGui::Button("Open target...")) openTargetDialog();
  tooltip("a deformation of this mesh (same vertices and faces), e.g. edited in another program");
  if (!doc.target) {
    ImGui::TextDisabled("no target");
    return;
  }
  ImGui::SameLine();
  ImGui::TextUnformatted(fileName(path_).c_str());
  int ghost = static_cast<int>(ghost_);
  ImGui::Text("target:");
  ImGui::SameLine();
  ImGui::RadioButton("hidden", &ghost, 0);
  ImGui::SameLine();
  ImGui::RadioButton("ghost over", &ghost, 1);
  ImGui::SameLine();
  ImGui::RadioButton("beside", &ghost, 2);
  if (ghost != static_cast<int>(ghost_)) {
    ghost_ = static_cast<Ghost>(ghost);
    parts_.viewport.targetBeside = ghost_ == Ghost::Beside;
    if (ghost_ == Ghost::Beside) parts_.viewport.surfaceMode = SurfaceMode::SideBySide;
  }
  ImGui::BeginDisabled(busy());
  if (ImGui::Button("Project")) warnOnFailure(parts_.messages, project(blend_));
  ImGui::EndDisabled();
  if (busy()) {
    ImGui::SameLine();
    if (ImGui::Button("Cancel##projection")) parts_.solve.cancel();
    ImGui::SameLine();
    ImGui::TextDisabled("%s", progressText(parts_.solve.progress()).c_str());
  }
  ImGui::BeginDisabled(!fit_);
  float blend = static_cast<float>(blend_);
  if (ImGui::SliderFloat("blend", &blend, 0.0f, 1.0f, "%.3f")) setBlend(blend, true);
  tooltip("0: the spin transformation (conformal); 1: the least-squares surface of the fitted similarities "
          "(closer to the target, not conformal)");
  if (ImGui::Button("Apply ρ")) warnOnFailure(parts_.messages, applyRho());
  tooltip("rho := the projection's rho (undoable): the surface becomes its spin transformation, to paint on");
  ImGui::EndDisabled();
  if (beginTable("##projection")) {
    row("target Q_mean", format("%.5f", targetQMean_) + " (max " + format("%.3f", targetQMax_) + ")");
    if (fit_) {
      row("result Q_mean", format("%.5f", resultQMean_));
      row("distance", format("%.4g", distance_) + " of the radius");
    }
    ImGui::EndTable();
  }
}

void ProjectionTool::addScriptCommands(ScriptTable& table) {
  table.add("project", {1, 2,
                        [](const ScriptArgs& a) -> std::string {
                          double t = 0;
                          if (a.size() == 2 && !(scriptNumber(a[1], t) && t >= 0 && t <= 1))
                            return "the blend is a number in [0, 1]";
                          return "";
                        },
                        [this](const ScriptArgs& a, ScriptContext& ctx) {
                          if (ctx.start()) {
                            double blend = 0;
                            if (a.size() == 2) scriptNumber(a[1], blend);
                            if (!ctx.check(loadTarget(ctx.resolve(a[0])))) return true;
                            if (!ctx.check(project(blend))) return true;
                          }
                          update();
                          if (busy()) return false;
                          if (!parts_.solve.lastError().empty()) return ctx.fail(parts_.solve.lastError());
                          return projected() ? true : ctx.fail("the projection did not finish");
                        }});
  table.add("project-apply",
            {0, 0, nullptr, [this](const ScriptArgs&, ScriptContext& ctx) { return ctx.check(applyRho()); }});
  table.addQuantity("projection-distance", [this](std::string& why) -> std::optional<double> {
    if (projected()) return distance_;
    why = "nothing projected yet";
    return std::nullopt;
  });
  table.addQuantity("target-qmean", [this](std::string& why) -> std::optional<double> {
    if (hasTarget()) return targetQMean_;
    why = "no target";
    return std::nullopt;
  });
}

} // namespace spin::app
