// libFuzzer: readOff on any bytes, then the checks of fuzz_mesh_checks.h (a Status with a message, never a crash,
// a hang or a leak; an accepted model is consistent and what the repair leaves has no problem) (scripts/fuzz.sh).

#include "fuzz_mesh_checks.h"

#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  spin::ObjModel model;
  const spin::Status s = spin::readOff("/tmp/fuzz.off", text, model);
  spin::fuzz::checkRead(s, model, size);
  return 0;
}
