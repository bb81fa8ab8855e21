// libFuzzer: readGltf (tinygltf, compiled into core/io, and our accessor checks) on any bytes, as a .glb or, when
// the bytes start with '{', a .gltf; then the checks of fuzz_mesh_checks.h (scripts/fuzz.sh). External buffers
// and images name files relative to a folder of the target's own, which holds none.

#include "fuzz_mesh_checks.h"

#include <cstdint>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/spin_fuzz_gltf_" + std::to_string(getpid()) + "/in.glb";
  const std::string text(reinterpret_cast<const char*>(data), size);
  spin::ObjModel model;
  const spin::Status s = spin::readGltf(path, text, model);
  spin::fuzz::checkRead(s, model, size);
  return 0;
}
