// libFuzzer: readSession on any bytes: a Status, never a crash; a session it accepts has rho and mask of the
// sizes it claims, finite (scripts/fuzz.sh). The tools' sections are read by the tools (the UI tests' hostile
// sessions check them).

#include "session.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/spin_fuzz_session_" + std::to_string(getpid()) + ".spinpaint";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  spin::app::SessionData s;
  const spin::Status status = spin::app::readSession(path, s);
  if (!status.ok()) {
    if (status.message.empty()) std::abort();
    return 0;
  }
  if (s.rho.size() != s.nFaces || !s.rho.allFinite()) std::abort();
  if (s.mask.size() != 0 && (s.mask.size() != s.nFaces || s.mask.minCoeff() < 0 || s.mask.maxCoeff() > 1)) std::abort();
  return 0;
}
