#pragma once
// Cancellation of long work (solves, set-ups, decimations, background tasks) and where a running solve says how
// far it is: a token is polled between stages and iterations, never waited on.

#include <atomic>
#include <cstdint>

namespace spin {

/// Where a running solve publishes how far it is (read by another thread for a status line).
struct SolveCounters {
  std::atomic<int> solves{0};         // linear solves with the factor so far
  std::atomic<double> residual{-1.0}; // the eigen residual after the last step, -1 before the first
  void reset() { solves.store(0, std::memory_order_relaxed), residual.store(-1.0, std::memory_order_relaxed); }
};

/// Cheap to copy and poll. Default-constructed: never cancelled (CLI, tests). With counters, the solve reports
/// its steps there.
class CancelToken {
public:
  CancelToken() = default;
  CancelToken(const std::atomic<std::uint64_t>* latest, std::uint64_t generation, SolveCounters* counters = nullptr)
      : latest_(latest), generation_(generation), counters_(counters) {}
  bool cancelled() const { return latest_ && latest_->load(std::memory_order_relaxed) != generation_; }
  void report(int solves, double residual) const {
    if (!counters_) return;
    counters_->solves.store(solves, std::memory_order_relaxed);
    counters_->residual.store(residual, std::memory_order_relaxed);
  }

private:
  const std::atomic<std::uint64_t>* latest_ = nullptr;
  std::uint64_t generation_ = 0;
  SolveCounters* counters_ = nullptr;
};

} // namespace spin
