#include "spin/base/status.h"

#include <cstdio>
#include <cstdlib>

namespace spin {

const char* statusCodeName(StatusCode code) {
  switch (code) {
  case StatusCode::Ok:
    return "ok";
  case StatusCode::InvalidInput:
    return "invalid input";
  case StatusCode::IoError:
    return "i/o error";
  case StatusCode::FactorizationFailed:
    return "factorization failed";
  case StatusCode::NotConverged:
    return "not converged";
  case StatusCode::Cancelled:
    return "cancelled";
  case StatusCode::InternalError:
    return "internal error";
  }
  return "unknown";
}

namespace detail {
void assertFailed(const char* condition, const std::string& message, const char* file, int line) {
  std::fprintf(stderr, "SpinPaint internal error: %s (%s) at %s:%d\n", message.c_str(), condition, file, line);
  std::abort();
}
} // namespace detail

} // namespace spin
