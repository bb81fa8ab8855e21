#include "spectrum_tool.h"

#include "../file_dialog.h"
#include "../ui_widgets.h"

#include "spin/mesh/geometry.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;

namespace spin::app {

SpectrumTool::SpectrumTool(EditorParts parts) : Tool(parts) {}

SpectrumTool::~SpectrumTool() {
  worker_.cancelAll();
}

void SpectrumTool::meshChanged() {
  worker_.cancelAll();
  requested_ = 0;
  pending_.reset();
  spectrum_.reset();
  selected_ = -1;
  waiting_ = 0;
}

Status SpectrumTool::compute(int K) {
  const Document& doc = parts_.document;
  if (!doc.loaded()) return Status::invalid("open a mesh first");
  if (!doc.mesh->closed())
    return Status::invalid("the Dirac spectrum needs a closed mesh (" + fileName(doc.path) + " has " +
                           std::to_string(doc.mesh->nBoundaryLoops()) + " boundary loops)");
  if (K < 1 || K > doc.mesh->nVertices() - 1) return Status::invalid("K must be between 1 and the vertices - 1");
  K_ = K;
  auto result = std::make_shared<DiracSpectrum>();
  const std::shared_ptr<const TriMesh> mesh = doc.mesh;
  requested_ = worker_.submit([mesh, K, result](const CancelToken& cancel, TaskProgress& progress) {
    progress.set(0.0, "Dirac spectrum");
    *result = diracSpectrum(*mesh, K, 1e-6, cancel, [&](double f, const char* stage) { progress.set(f, stage); });
    return result->status.ok() || result->status.code == StatusCode::Cancelled ? std::string() : result->status.message;
  });
  pending_ = result;
  computedK_ = K;
  failed_ = false;
  return Status::success();
}

void SpectrumTool::cancel() {
  if (!worker_.busy()) return;
  worker_.cancelAll();
  requested_ = 0;
  pending_.reset();
  failed_ = true;
  parts_.messages.info("Dirac spectrum cancelled");
}

bool SpectrumTool::cancelInteraction() {
  if (!worker_.busy()) return false;
  cancel();
  return true;
}

std::string SpectrumTool::jobText() const {
  if (!worker_.busy()) return "";
  return "Dirac spectrum (" + std::to_string(K_) + " eigenvalues): " + progressText() + " (Esc cancels)";
}

// "41 % (Lanczos iteration), 3.2 s": the estimated share of the run's time, or only the stage while the
// factorisation runs.
std::string SpectrumTool::progressText() const {
  const TaskProgress& p = worker_.progress();
  const char* stage = p.stage() ? p.stage() : "starting";
  const std::string seconds = format("%.1f s", worker_.elapsedSeconds());
  if (p.fraction() <= 0) return std::string(stage) + ", " + seconds;
  return format("%.0f %%", 100 * p.fraction()) + " (" + stage + "), " + seconds;
}

void SpectrumTool::update() {
  if (std::optional<TaskWorker::Finished> done = worker_.takeFinished(); done && done->generation == requested_) {
    requested_ = 0;
    failed_ = !done->error.empty() || !pending_ || !pending_->status.ok();
    if (!done->error.empty()) {
      parts_.messages.error("Dirac spectrum: " + done->error);
    } else if (!failed_) {
      spectrum_ = pending_;
      selected_ = -1;
      parts_.messages.info("Dirac spectrum: " + std::to_string(spectrum_->eigenvalues.size()) + " eigenvalues in " +
                           format("%.2f s", spectrum_->seconds) + " (" + std::to_string(spectrum_->solves) +
                           " solves)");
    }
    pending_.reset();
  }
  const SolveSummary& last = parts_.solve.last();
  if (waiting_ && (!parts_.solve.solving() || (last.valid && last.generation >= waiting_))) waiting_ = 0;
  turnRightSideOut(last);
}

// A Dirac sphere of a negative eigenvalue covers the round sphere with its normals inward (each triangle keeps
// its orientation, the whole is the mirror image of a right-side-out sphere; its volume is negative). Shown and
// exported mirrored (x -> 2 c - x about the centroid), so that it is right side out; the panel says so.
void SpectrumTool::turnRightSideOut(const SolveSummary& last) {
  Document& doc = parts_.document;
  if (!last.valid || last.owner != this || last.generation == orientedGeneration_ || !doc.loaded() ||
      !doc.hasDeformed || doc.shownGeneration != last.generation || !doc.mesh->closed())
    return;
  orientedGeneration_ = last.generation;
  mirrored_ = rightSideOut_ && enclosedVolume(doc.deformed, doc.mesh->F) < 0;
  if (!mirrored_) return;
  const double c = doc.deformed.col(0).mean();
  doc.deformed.col(0) = (2 * c - doc.deformed.col(0).array()).matrix();
  doc.deformedChanged();
}

Status SpectrumTool::select(int index, double blend) {
  if (!spectrum_) return Status::invalid("compute the spectrum first");
  if (index < 1 || index >= static_cast<int>(spectrum_->vectors.size()))
    return Status::invalid("eigenvalue " + std::to_string(index) + " is not one of 1 .. " +
                           std::to_string(static_cast<int>(spectrum_->vectors.size()) - 1) + " (0 is the constants)");
  selected_ = index;
  blend_ = std::clamp(blend, 0.0, 1.0);
  // The eigenvector without its constant part (in the kernel of both sides), at mean |lambda|^2 = 1, blended
  // with lambda = 1 (the original surface).
  Eigen::MatrixX4d sphere = spectrum_->vectors[static_cast<std::size_t>(index)];
  sphere.rowwise() -= sphere.colwise().mean();
  sphere /= std::sqrt(std::max(sphere.rowwise().squaredNorm().mean(), 1e-300));
  Eigen::MatrixX4d identity = Eigen::MatrixX4d::Zero(sphere.rows(), 4);
  identity.col(0).setOnes();
  auto lambda = std::make_shared<Eigen::MatrixX4d>((1 - blend_) * identity + blend_ * sphere);
  const std::uint64_t g = parts_.solve.requestReconstruction(std::move(lambda), nullptr, this);
  waiting_ = g ? g : parts_.solve.newestRequest();
  return Status::success();
}

Status SpectrumTool::exportJson(const std::string& path) const {
  if (!spectrum_) return Status::invalid("nothing to export: compute the spectrum first");
  const Status s = writeTextAtomically(
      path, spectrumJson(*spectrum_, *parts_.document.mesh, parts_.document.path, computedK_) + "\n");
  if (s.ok())
    parts_.messages.info("spectrum written to " + path);
  else
    parts_.messages.error(s.message);
  return s;
}

void SpectrumTool::drawPlot() {
  const std::vector<double>& values = spectrum_->eigenvalues;
  const int n = static_cast<int>(values.size());
  double lo = 0, hi = 0;
  for (double v : values) lo = std::min(lo, v), hi = std::max(hi, v);
  lo = std::floor(lo) - 0.5, hi = std::ceil(hi) + 0.5;
  const ImVec2 size(ImGui::GetContentRegionAvail().x, 160);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  ImGui::InvisibleButton("##spectrumPlot", size);
  const bool clicked = ImGui::IsItemClicked();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  draw->AddRectFilled(origin, ImVec2(origin.x + size.x, origin.y + size.y), IM_COL32(30, 32, 36, 255));
  const auto X = [&](int k) { return origin.x + 8 + (size.x - 16) * (n > 1 ? double(k) / (n - 1) : 0.5); };
  const auto Y = [&](double v) { return origin.y + size.y - 6 - (size.y - 12) * (v - lo) / (hi - lo); };
  // The integers (the smooth sphere's spectrum), labelled every few.
  const double pixelsPerUnit = (size.y - 12) / (hi - lo);
  const int step = std::max(1, static_cast<int>(std::ceil(16.0 / pixelsPerUnit))); // labels 16 points apart
  for (int i = static_cast<int>(std::ceil(lo)); i <= static_cast<int>(std::floor(hi)); ++i) {
    const float y = static_cast<float>(Y(i));
    draw->AddLine(ImVec2(origin.x, y), ImVec2(origin.x + size.x, y), IM_COL32(90, 90, 100, i == 0 ? 200 : 90));
    if (i % step == 0)
      draw->AddText(ImVec2(origin.x + 2, y - 14), IM_COL32(150, 150, 160, 255), std::to_string(i).c_str());
  }
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  int hovered = -1;
  for (int k = 0; k < n; ++k) {
    const ImVec2 p(static_cast<float>(X(k)), static_cast<float>(Y(values[k])));
    const double off = std::abs(values[k] - std::round(values[k]));
    const ImU32 c = k == selected_ ? IM_COL32(255, 220, 80, 255)
                    : off < 0.02   ? IM_COL32(120, 210, 140, 255)
                                   : IM_COL32(230, 120, 110, 255);
    draw->AddCircleFilled(p, k == selected_ ? 4.5f : 3.0f, c);
    if (std::abs(mouse.x - p.x) < 5 && std::abs(mouse.y - p.y) < 5) hovered = k;
  }
  if (hovered >= 0) {
    ImGui::SetTooltip("%d: γ = %.6f (nearest integer %d, residual %.1e)%s", hovered, values[hovered],
                      static_cast<int>(std::round(values[hovered])), spectrum_->residuals[hovered],
                      hovered == 0 ? "\nthe constants" : "\nclick: its Dirac sphere");
    if (clicked && hovered > 0) warnOnFailure(parts_.messages, select(hovered, blend_));
  }
}

void SpectrumTool::drawPanel() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) {
    ImGui::TextDisabled("open a mesh first");
    return;
  }
  if (!doc.mesh->closed()) {
    ImGui::TextDisabled("needs a closed mesh");
    return;
  }
  ImGui::SetNextItemWidth(100);
  ImGui::InputInt("K", &K_);
  K_ = std::clamp(K_, 1, std::max(1, std::min(500, doc.mesh->nVertices() - 1)));
  ImGui::SameLine();
  if (!computing()) {
    if (ImGui::Button("Compute")) {
      const Status s = compute(K_);
      if (!s.ok()) parts_.messages.error(s.message);
    }
  } else if (ImGui::Button("Cancel##spectrum")) {
    cancel();
  }
  if (computing()) {
    // While D*D is factorised the length of the run is not known: the bar stays empty and says so.
    ImGui::ProgressBar(static_cast<float>(worker_.progress().fraction()), ImVec2(-1, 0), progressText().c_str());
  }
  if (!spectrum_) {
    hint("the eigenvalues of smallest |γ| of D*D λ = γ B*D λ");
    return;
  }
  ImGui::Text("%zu eigenvalues, %.2f s, %d solves", spectrum_->eigenvalues.size(), spectrum_->seconds,
              spectrum_->solves);
  drawPlot();
  if (ImGui::Checkbox("right side out", &rightSideOut_) && selected_ >= 1)
    warnOnFailure(parts_.messages, select(selected_, blend_));
  tooltip("a sphere of a negative eigenvalue comes out inside out (its volume negative): show and export it mirrored");
  if (mirrored_ && selected_ >= 1) hint("inside out as computed (γ < 0): shown mirrored, right side out");
  hint("green: within 0.02 of an integer; click a dot for its Dirac sphere");
  if (selected_ > 0) {
    ImGui::Text("selected %d: γ = %.6f", selected_, spectrum_->eigenvalues[static_cast<std::size_t>(selected_)]);
    float blend = static_cast<float>(blend_);
    if (ImGui::SliderFloat("blend", &blend, 0.0f, 1.0f, "%.2f"))
      warnOnFailure(parts_.messages, select(selected_, blend));
    tooltip("0: the original surface (lambda = 1); 1: the Dirac sphere");
  }
  if (ImGui::Button("Export JSON...")) {
    parts_.dialogs.open("Export the spectrum (spinpaint-cli spectrum --json)", FileDialogMode::Save, {".json"},
                        doc.besideMesh("-spectrum.json"), [this](const std::string& p) { shownToUser(exportJson(p)); });
  }
  tooltip("the selected sphere exports as any surface: File > Export deformed OBJ");
}

void SpectrumTool::addScriptCommands(ScriptTable& table) {
  table.add("spectrum",
            {1, 1,
             [](const ScriptArgs& a) -> std::string {
               double k = 0;
               return scriptNumber(a[0], k) && k >= 1 && k == std::floor(k) && k <= 100000 ? "" : "K is a count >= 1";
             },
             [this](const ScriptArgs& a, ScriptContext& ctx) {
               if (ctx.start()) {
                 double k = 0;
                 scriptNumber(a[0], k);
                 if (!ctx.check(compute(static_cast<int>(k)))) return true;
               }
               update();
               if (computing()) return false;
               return spectrum_ && !failed_ ? true : ctx.fail("the spectrum failed (see the messages)");
             }});
  table.add("spectrum-select", {1, 2,
                                [](const ScriptArgs& a) -> std::string {
                                  double i = 0, b = 1;
                                  if (!scriptNumber(a[0], i) || i < 1 || i != std::floor(i))
                                    return "the index is a count >= 1 (0 is the constants)";
                                  if (a.size() == 2 && !(scriptNumber(a[1], b) && b >= 0 && b <= 1))
                                    return "the blend is a number in [0, 1]";
                                  return "";
                                },
                                [this](const ScriptArgs& a, ScriptContext& ctx) {
                                  if (ctx.start()) {
                                    double i = 0, b = 1;
                                    scriptNumber(a[0], i);
                                    if (a.size() == 2) scriptNumber(a[1], b);
                                    if (!ctx.check(select(static_cast<int>(i), b))) return true;
                                  }
                                  update();
                                  if (waiting_) return false;
                                  return parts_.solve.lastError().empty() ? true : ctx.fail(parts_.solve.lastError());
                                }});
  table.add("export-spectrum", {1, 1, nullptr, [this](const ScriptArgs& a, ScriptContext& ctx) {
                                  return ctx.check(exportJson(ctx.resolve(a[0])));
                                }});
}

} // namespace spin::app
