#pragma once
// The Dirac spectrum explorer (paper Sec. 6.2, Figures 8 and 9): on a closed mesh, the K quaternionic
// eigenvalues of smallest |gamma| of D*D lambda = gamma B*D lambda, computed on a background thread with a
// progress bar (the fraction of eigenvalues settled) and Cancel; a plot of them with the integers marked (on the
// unit sphere they sit at the integers n with multiplicity n + 1); clicking one shows its Dirac sphere, the
// eigenvector (its constant part removed) as a spin transformation of the mesh, with a blend from the original
// surface (lambda = 1) to the sphere.

#include "../solve_controller.h"
#include "../tool.h"

#include "spin/jobs/task_worker.h"
#include "spin/solver/dirac_spectrum.h"

#include <memory>

namespace spin::app {

class SpectrumTool : public Tool {
public:
  explicit SpectrumTool(EditorParts parts);
  ~SpectrumTool() override;
  const char* id() const override { return "spectrum"; }
  const char* title() const override { return "Dirac spectrum"; }
  void drawPanel() override;
  void addScriptCommands(ScriptTable& table) override;
  void update() override;
  void meshChanged() override;
  bool busy() const override { return worker_.busy() || waiting_ != 0; }
  std::string jobText() const override;
  std::string progressText() const;
  bool cancelInteraction() override;

  /// Starts the computation of K eigenvalues (K >= 1) on the background thread.
  Status compute(int K);
  void cancel();
  bool computing() const { return worker_.busy(); }
  /// The last finished spectrum (nullptr before one).
  const DiracSpectrum* spectrum() const { return spectrum_.get(); }
  bool failed() const { return failed_; }
  /// Whether a Dirac sphere that comes out inside out (volume < 0, the negative eigenvalues) is mirrored.
  void setRightSideOut(bool on) { rightSideOut_ = on; }
  /// The surface shown was mirrored to be right side out.
  bool mirrored() const { return mirrored_; }
  /// Shows eigenvalue `index`'s Dirac sphere blended from the original surface (0) to the sphere (1).
  Status select(int index, double blend);
  /// The JSON of `spinpaint-cli spectrum --json`, written atomically.
  Status exportJson(const std::string& path) const;

private:
  void drawPlot();

  int K_ = 20;
  TaskWorker worker_;
  std::uint64_t requested_ = 0;
  std::shared_ptr<DiracSpectrum> pending_, spectrum_; // in flight / the last finished
  int computedK_ = 0;
  bool failed_ = false; // the last computation failed or was cancelled
  int selected_ = -1;
  double blend_ = 1.0;
  bool rightSideOut_ = true; // mirror a Dirac sphere whose volume is negative
  bool mirrored_ = false;    // the one shown was mirrored
  std::uint64_t orientedGeneration_ = 0;
  void turnRightSideOut(const SolveSummary& last);
  std::uint64_t waiting_ = 0; // a reconstruction in flight
};

} // namespace spin::app
