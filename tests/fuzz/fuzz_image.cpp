// libFuzzer: loadGrayImage (the rho and displacement images: every format stb_image reads, 8 and 16 bit) and the
// texture size check on any bytes: a Status, never a crash, a read past a buffer or a decompression bomb (the
// size is checked from the header first); an accepted image has width x height values in [0, 1]
// (scripts/fuzz.sh).

#include "spin/io/image.h"

#include <cstdio>
#include <cstdlib>
#include <string>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const std::string path = "/tmp/spin_fuzz_image_" + std::to_string(getpid()) + ".img";
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return 0;
  std::fwrite(data, 1, size, f);
  std::fclose(f);
  (void)spin::checkImageFile(path, spin::kMaxTexturePixels);
  spin::GrayImage image;
  const spin::Status s = spin::loadGrayImage(path, image);
  if (!s.ok()) return s.message.empty() ? (std::abort(), 0) : 0;
  if (image.width < 1 || image.height < 1 ||
      image.values.size() != static_cast<size_t>(image.width) * static_cast<size_t>(image.height))
    std::abort();
  for (double v : image.values)
    if (!(v >= 0 && v <= 1)) std::abort();
  return 0;
}
