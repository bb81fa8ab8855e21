// libFuzzer: rhoFromFile on any bytes (for a mesh of 4 faces): a Status, never a crash; an accepted file gives 4
// finite values, and writing them back and reading again gives the same bits (scripts/fuzz.sh).

#include "spin/io/rho_source.h"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/spin_fuzz_rho_" + std::to_string(getpid()) + ".txt";
  static const std::string back = "/tmp/spin_fuzz_rho_back_" + std::to_string(getpid()) + ".txt";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  Eigen::VectorXd rho, again;
  const spin::Status s = spin::rhoFromFile(path, 4, rho);
  if (!s.ok()) return s.message.empty() ? (std::abort(), 0) : 0;
  if (rho.size() != 4 || !rho.allFinite()) std::abort();
  if (!spin::writeRhoFile(back, rho).ok() || !spin::rhoFromFile(back, 4, again).ok()) std::abort();
  if (std::memcmp(rho.data(), again.data(), 4 * sizeof(double)) != 0) std::abort(); // bit for bit
  return 0;
}
