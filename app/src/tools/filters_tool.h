#pragma once
// Filters of rho over the surface (paper Sec. 7.1, Figure 13): low-pass and high-pass (heat diffusion for a time
// T), unsharp mask, clamp, gain and invert, inside the mask when there is one (blended by it).
//
// While a slider moves the rho view shows the filtered rho and, with auto-solve, a live preview solve runs, as
// during a stroke; Apply keeps it as one undoable edit, Cancel restores rho exactly (Document's previews). T is
// entered as a length, the diffusion radius sqrt(T). The low-pass solve runs on a background thread (latest
// wins), so the window never waits for a factorisation; RhoFilter keeps the factors of the last few T and this
// tool the low-pass results per T of the rho being filtered, so going back to a T costs nothing and moving the
// amount never refactors.

#include "../tool.h"

#include "spin/jobs/task_worker.h"
#include "spin/solver/rho_filters.h"

#include <map>
#include <memory>

namespace spin::app {

enum class FilterKind { LowPass, HighPass, Unsharp, Clamp, Gain, Invert };

struct FilterSettings {
  FilterKind kind = FilterKind::LowPass;
  double time = 0;        // T (area units); for the panel, radius = sqrt(T)
  double amount = 1.0;    // unsharp mask
  double lo = -1, hi = 1; // clamp (of gain x rho, what the solver sees)
  double gain = 2.0;      // the gain filter's factor
  bool needsLowPass() const {
    return (kind == FilterKind::LowPass || kind == FilterKind::HighPass || kind == FilterKind::Unsharp) && time > 0;
  }
};

class FiltersTool : public Tool {
public:
  explicit FiltersTool(EditorParts parts);
  ~FiltersTool() override;

  const char* id() const override { return "filters"; }

  const char* title() const override { return "Filters"; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void update() override;
  void meshChanged() override;
  bool cancelInteraction() override;
  bool busy() const override { return worker_.busy(); }
  std::string jobText() const override;

  /// Shows `settings` applied to rho as a preview (opening one when none is open). The low-pass, when it is
  /// needed and not known yet, comes from the background thread: the preview follows when it is ready.
  void preview(const FilterSettings& settings, bool live);
  /// Keeps the preview (one undoable edit) / puts rho back exactly.
  void apply();
  void cancel();
  bool previewing() const { return parts_.document.previewOpen(this); }
  /// A low-pass is being computed.
  bool computing() const { return worker_.busy(); }
  /// Takes a finished low-pass (call once per frame; update() does). @return an error text, "" when none
  std::string poll();
  /// Low-pass factorisations so far (for tests: moving the amount must not add any).
  int factorizations() const;

private:
  struct Shared; // the filter and the result the background thread works on
  Eigen::VectorXd filtered(const FilterSettings& s, const Eigen::VectorXd& base, const Eigen::VectorXd* lowPass) const;
  void show(const Eigen::VectorXd& filtered, bool live);
  void request(double time);

  FilterSettings settings_;
  std::shared_ptr<Shared> shared_;
  TaskWorker worker_;
  std::uint64_t requested_ = 0; // generation of the low-pass in flight
  double requestedTime_ = -1;
  std::shared_ptr<void> pendingResult_; // of the low-pass in flight
  int factorizations_ = 0;
  std::map<double, Eigen::VectorXd> lowPass_; // of the open preview's base rho, per T
  bool live_ = false;                         // a slider is being dragged
  float radiusSlider_ = 0;                    // log10(radius / mesh radius)
};

} // namespace spin::app
