#pragma once
// Status for expected failures (bad input, failed solves, cancellation) and SPIN_ASSERT for programmer
// mistakes. Nothing in the core throws across a public API and nothing calls exit().

#include <string>
#include <utility>

namespace spin {

enum class StatusCode {
  Ok = 0,
  InvalidInput,        // unreadable or malformed file, degenerate mesh, bad parameter
  IoError,             // could not write an output file
  FactorizationFailed, // the sparse Cholesky factorisation failed
  NotConverged,        // the eigen solve hit its iteration cap above the tolerance
  Cancelled,           // a newer request made this one stale
  InternalError
};

const char* statusCodeName(StatusCode code);

struct [[nodiscard]] Status {
  StatusCode code = StatusCode::Ok;
  std::string message; // for people; empty when ok()

  bool ok() const { return code == StatusCode::Ok; }
  static Status success() { return {}; }
  static Status fail(StatusCode c, std::string msg) { return {c, std::move(msg)}; }
  static Status invalid(std::string msg) { return {StatusCode::InvalidInput, std::move(msg)}; }
  /// What a cancelled job returns (the UI says nothing for it).
  static Status cancelled(std::string msg = "cancelled") { return {StatusCode::Cancelled, std::move(msg)}; }
};

namespace detail {
[[noreturn]] void assertFailed(const char* condition, const std::string& message, const char* file, int line);
}

} // namespace spin

// Always on, Release included: a failed assertion is a bug in SpinPaint, never a user error.
#define SPIN_ASSERT(cond, msg)                                                                                         \
  do {                                                                                                                 \
    if (!(cond)) ::spin::detail::assertFailed(#cond, (msg), __FILE__, __LINE__);                                       \
  } while (0)
