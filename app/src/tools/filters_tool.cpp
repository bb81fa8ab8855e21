#include "filters_tool.h"

#include "../ui_widgets.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>

namespace spin::app {

namespace {
const char* const kKindNames[] = {"low-pass", "high-pass", "unsharp mask", "clamp", "gain", "invert"};
constexpr std::size_t kLowPassCacheBytes = 256u << 20;
} // namespace

/// What only the background thread touches: the filter of the current mesh (its factors per T).
struct FiltersTool::Shared {
  std::shared_ptr<const TriMesh> mesh;
  std::unique_ptr<RhoFilter> filter;
};

/// One low-pass task's answer, read by the UI once the worker says the task finished.
struct LowPassResult {
  Eigen::VectorXd rho;
  int factorizations = 0;
};

FiltersTool::FiltersTool(EditorParts parts) : Tool(parts), shared_(std::make_shared<Shared>()) {}

FiltersTool::~FiltersTool() {
  worker_.cancelAll();
}

void FiltersTool::meshChanged() {
  worker_.cancelAll();
  requested_ = 0;
  requestedTime_ = -1;
  lowPass_.clear();
  live_ = false;
  const double radius = parts_.document.info.radius;
  if (settings_.time <= 0) settings_.time = std::pow(0.05 * radius, 2); // a twentieth of the mesh's radius
  radiusSlider_ = static_cast<float>(std::log10(std::sqrt(settings_.time) / radius));
}

// === Filtering

Eigen::VectorXd FiltersTool::filtered(const FilterSettings& s, const Eigen::VectorXd& base,
                                      const Eigen::VectorXd* low) const {
  const double g = parts_.document.gain;
  switch (s.kind) {
  case FilterKind::LowPass:
    return low ? *low : base;
  case FilterKind::HighPass:
    return low ? Eigen::VectorXd(base - *low) : Eigen::VectorXd::Zero(base.size());
  case FilterKind::Unsharp:
    return low ? Eigen::VectorXd(base + s.amount * (base - *low)) : base;
  case FilterKind::Clamp: // of what the solver sees, gain x rho
    if (g == 0) return base;
    return ((g * base).cwiseMax(s.lo).cwiseMin(s.hi) / g).eval();
  case FilterKind::Gain:
    return s.gain * base;
  case FilterKind::Invert:
    return -base;
  }
  return base;
}

void FiltersTool::show(const Eigen::VectorXd& f, bool live) {
  Document& doc = parts_.document;
  const Eigen::VectorXd& base = doc.previewBase().rho;
  if (doc.mask.size() == base.size())
    doc.rho = base + doc.mask.cwiseProduct(f - base); // inside the mask only, blended by it
  else
    doc.rho = f;
  doc.rhoChanged();
  parts_.solve.edited(live);
}

void FiltersTool::request(double time) {
  if (requested_ && requestedTime_ == time) return; // already on its way
  const Document& doc = parts_.document;
  auto result = std::make_shared<LowPassResult>();
  const std::shared_ptr<Shared> shared = shared_;
  const std::shared_ptr<const TriMesh> mesh = doc.mesh;
  const Eigen::VectorXd base = doc.previewBase().rho;
  requestedTime_ = time;
  requested_ = worker_.submit([shared, mesh, base, time, result](const CancelToken&, TaskProgress& progress) {
    progress.set(0.0, "low-pass");
    if (!shared->filter || shared->mesh != mesh) {
      shared->filter = std::make_unique<RhoFilter>(*mesh);
      shared->mesh = mesh;
    }
    const Status s = shared->filter->lowPass(base, time, result->rho);
    result->factorizations = shared->filter->factorizations();
    return s.ok() ? std::string() : s.message;
  });
  // The result object travels with the generation: the UI reads it only once that task has finished.
  pendingResult_ = result;
}

std::string FiltersTool::poll() {
  std::optional<TaskWorker::Finished> done = worker_.takeFinished();
  if (!done || done->generation != requested_) return "";
  requested_ = 0;
  const std::shared_ptr<LowPassResult> result = std::static_pointer_cast<LowPassResult>(pendingResult_);
  pendingResult_.reset();
  if (!done->error.empty()) {
    parts_.messages.error("filter: " + done->error);
    return done->error;
  }
  if (!result || !previewing()) return "";
  factorizations_ = result->factorizations;
  std::size_t bytes = 0;
  for (const auto& [t, v] : lowPass_) bytes += static_cast<std::size_t>(v.size()) * sizeof(double);
  while (!lowPass_.empty() && bytes + result->rho.size() * sizeof(double) > kLowPassCacheBytes) {
    bytes -= static_cast<std::size_t>(lowPass_.begin()->second.size()) * sizeof(double);
    lowPass_.erase(lowPass_.begin());
  }
  lowPass_[requestedTime_] = std::move(result->rho);
  if (settings_.needsLowPass()) preview(settings_, live_); // shows it if it is still what is asked for
  return "";
}

std::string FiltersTool::jobText() const {
  if (!worker_.busy()) return "";
  return "filter: the low-pass (T = " + format("%.3g", requestedTime_) + ")... " +
         format("%.1f s", worker_.elapsedSeconds());
}

int FiltersTool::factorizations() const {
  return factorizations_;
}

void FiltersTool::preview(const FilterSettings& settings, bool live) {
  Document& doc = parts_.document;
  if (!doc.loaded()) return;
  settings_ = settings;
  live_ = live;
  if (!previewing()) {
    doc.beginPreview(this);
    lowPass_.clear(); // of another rho
  }
  const Eigen::VectorXd& base = doc.previewBase().rho;
  if (!settings.needsLowPass()) {
    show(filtered(settings, base, nullptr), live);
    return;
  }
  const auto known = lowPass_.find(settings.time);
  if (known == lowPass_.end()) {
    request(settings.time);
    return;
  }
  show(filtered(settings, base, &known->second), live);
}

void FiltersTool::apply() {
  if (!previewing()) return;
  parts_.document.applyPreview();
  live_ = false;
  parts_.solve.edited(false);
  parts_.messages.info(std::string("filter applied: ") + kKindNames[static_cast<int>(settings_.kind)]);
}

void FiltersTool::cancel() {
  if (!previewing()) return;
  worker_.cancelAll();
  requested_ = 0;
  parts_.document.cancelPreview();
  live_ = false;
  parts_.solve.edited(false);
}

bool FiltersTool::cancelInteraction() {
  if (!previewing()) return false;
  cancel();
  return true;
}

void FiltersTool::update() {
  poll();
  if (!previewing()) {
    live_ = false;
    if (requested_) { // the preview ended elsewhere (an undo, another edit): its low-pass is not wanted
      worker_.cancelAll();
      requested_ = 0;
    }
  }
}

// === Panel

void FiltersTool::drawPanel() {
  const Document& doc = parts_.document;
  if (!doc.loaded()) {
    ImGui::TextDisabled("open a mesh first");
    return;
  }
  FilterSettings s = settings_;
  bool changed = false, active = false;
  int kind = static_cast<int>(s.kind);
  if (ImGui::Combo("filter", &kind, kKindNames, 6)) {
    s.kind = static_cast<FilterKind>(kind);
    changed = previewing();
  }
  const double radius = doc.info.radius;
  if (s.kind == FilterKind::LowPass || s.kind == FilterKind::HighPass || s.kind == FilterKind::Unsharp) {
    // The diffusion radius sqrt(T) on a log scale from 1/1000 of the mesh's radius to its radius, in steps of
    // 1/100 of a decade (so a slider that comes back to a value finds its low-pass cached).
    // The slider follows the settings (a script or Apply may have changed them) unless it is being dragged.
    if (!live_ && s.time > 0) radiusSlider_ = static_cast<float>(std::log10(std::sqrt(s.time) / radius));
    if (ImGui::SliderFloat("radius", &radiusSlider_, -3.0f, 0.0f, "")) changed = true;
    active |= ImGui::IsItemActive();
    if (changed) {
      const double r = radius * std::pow(10.0, std::round(radiusSlider_ * 100.0) / 100.0);
      s.time = r * r;
    }
    const double r = std::sqrt(s.time);
    ImGui::SameLine();
    ImGui::TextDisabled("?");
    tooltip("the diffusion radius sqrt(T): detail smaller than about this is smoothed (low-pass) or kept "
            "(high-pass); spinpaint-cli filter --lowpass takes T");
    ImGui::Text("√T = %.4g (%.3g x radius), T = %.3g", r, r / radius, s.time);
  }
  if (s.kind == FilterKind::Unsharp) {
    float amount = static_cast<float>(s.amount);
    if (ImGui::SliderFloat("amount", &amount, 0.0f, 5.0f, "%.2f")) s.amount = amount, changed = true;
    active |= ImGui::IsItemActive();
  }
  if (s.kind == FilterKind::Clamp) {
    float range[2] = {static_cast<float>(s.lo), static_cast<float>(s.hi)};
    if (ImGui::DragFloat2("min, max", range, 0.01f)) {
      s.lo = range[0];
      s.hi = std::max(range[0], range[1]);
      changed = true;
    }
    active |= ImGui::IsItemActive();
    tooltip("clamps gain x rho (what the solver and the rho view see)");
  }
  if (s.kind == FilterKind::Gain) {
    float gain = static_cast<float>(s.gain);
    if (ImGui::DragFloat("factor", &gain, 0.01f, -20.0f, 20.0f, "%.3f")) s.gain = gain, changed = true;
    active |= ImGui::IsItemActive();
  }
  const bool released = live_ && !active;
  if (changed || released)
    preview(s, active);
  else
    settings_ = s;

  if (!previewing()) {
    if (ImGui::Button("Preview")) preview(s, false);
    tooltip("moving a slider previews too");
  } else {
    ImGui::BeginDisabled(computing());
    if (ImGui::Button("Apply")) apply();
    ImGui::EndDisabled();
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) cancel();
  }
  if (computing()) {
    ImGui::SameLine();
    ImGui::TextDisabled("computing the low-pass... %.1f s", worker_.elapsedSeconds());
  }
  ImGui::TextDisabled(doc.mask.size() ? "acts inside the mask" : "acts on the whole surface (no mask)");
}

// === Script

namespace {
std::string checkFilter(const ScriptArgs& a) {
  const std::string& k = a[0];
  const auto need = [&](std::size_t n) {
    return a.size() == n + 1 ? "" : "'filter " + k + "' takes " + std::to_string(n) + " number(s)";
  };
  double x = 0, y = 0;
  if (k == "lowpass" || k == "highpass") {
    if (!need(1).empty()) return need(1);
    return scriptNumber(a[1], x) && x >= 0 ? "" : "the time T must be a number >= 0";
  }
  if (k == "unsharp") {
    if (!need(2).empty()) return need(2);
    return scriptNumber(a[1], x) && scriptNumber(a[2], y) && y >= 0 ? "" : "unsharp takes AMOUNT and T >= 0";
  }
  if (k == "clamp") {
    if (!need(2).empty()) return need(2);
    return scriptNumber(a[1], x) && scriptNumber(a[2], y) && x <= y ? "" : "clamp takes MIN <= MAX";
  }
  if (k == "gain") {
    if (!need(1).empty()) return need(1);
    return scriptNumber(a[1], x) ? "" : "the gain is not a number";
  }
  if (k == "invert") return need(0);
  return "the filter is lowpass, highpass, unsharp, clamp, gain or invert";
}
} // namespace

void FiltersTool::addScriptCommands(ScriptTable& table) {
  // `filter KIND ARGS`: the filter applied at once (one undoable edit), T in the CLI's units (area).
  table.add("filter", {1, 3, checkFilter, [this](const ScriptArgs& a, ScriptContext& ctx) {
                         if (!parts_.document.loaded()) return ctx.fail("open a mesh first");
                         if (ctx.start()) {
                           FilterSettings s;
                           double x = 0, y = 0;
                           if (a.size() > 1) scriptNumber(a[1], x);
                           if (a.size() > 2) scriptNumber(a[2], y);
                           const std::string& k = a[0];
                           s.kind = k == "lowpass"    ? FilterKind::LowPass
                                    : k == "highpass" ? FilterKind::HighPass
                                    : k == "unsharp"  ? FilterKind::Unsharp
                                    : k == "clamp"    ? FilterKind::Clamp
                                    : k == "gain"     ? FilterKind::Gain
                                                      : FilterKind::Invert;
                           if (k == "lowpass" || k == "highpass") s.time = x;
                           if (k == "unsharp") s.amount = x, s.time = y;
                           if (k == "clamp") s.lo = x, s.hi = y;
                           if (k == "gain") s.gain = x;
                           if (previewing()) cancel(); // a script's filter starts from the document as it is
                           preview(s, false);
                         }
                         const std::string error = poll();
                         if (!error.empty()) return ctx.fail(error);
                         if (computing()) return false;
                         apply();
                         return true;
                       }});
}

} // namespace spin::app
