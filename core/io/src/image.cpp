#include "spin/io/image.h"

#include "spin/base/atomic_write.h"
#include "spin/base/file_read.h"

#include <cctype>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <png.h>
#include <stb_image.h>
#include <stb_image_write.h>

namespace spin {

double GrayImage::sampleBilinear(double x, double y) const {
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  auto clampX = [&](double v) { return static_cast<int>(std::min<double>(std::max<double>(v, 0), width - 1)); };
  auto clampY = [&](double v) { return static_cast<int>(std::min<double>(std::max<double>(v, 0), height - 1)); };
  const int x0 = clampX(fx), x1 = clampX(fx + 1), y0 = clampY(fy), y1 = clampY(fy + 1);
  return (1 - tx) * (1 - ty) * at(x0, y0) + tx * (1 - ty) * at(x1, y0) + (1 - tx) * ty * at(x0, y1) +
         tx * ty * at(x1, y1);
}

namespace {
// Inputs that would take stb_image 2.27 into undefined behaviour, refused before it reads them (found by the
// image fuzzer under UBSan): a PNM header number too long for stb's int parser (signed overflow), and a PNG
// whose first IDAT chunk is empty (stb then copies 0 bytes into a null buffer). The file position is kept.
Status checkForStbHazards(const std::string& path, std::FILE* file) {
  const long start = std::ftell(file);
  unsigned char head[8] = {};
  const size_t got = std::fread(head, 1, sizeof head, file);
  Status s;
  if (got >= 2 && head[0] == 'P' && (head[1] == '5' || head[1] == '6')) {
    // P5/P6: width, height and maxval as decimal numbers among blanks and # comments.
    std::fseek(file, start + 2, SEEK_SET);
    int c = std::fgetc(file);
    for (int number = 0; number < 3 && c != EOF && s.ok(); ++number) {
      while (c != EOF && (std::isspace(c) || c == '#')) {
        if (c == '#')
          while (c != EOF && c != '\n' && c != '\r') c = std::fgetc(file);
        else
          c = std::fgetc(file);
      }
      int digits = 0;
      for (; c != EOF && std::isdigit(c); c = std::fgetc(file)) ++digits;
      if (digits > 9)
        s = Status::invalid(path + ": a PNM header number of " + std::to_string(digits) + " digits (at most 9)");
    }
  } else if (got == 8 && std::memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0) {
    // The chunks up to the first IDAT: each is a 4-byte big-endian length, a 4-byte type, data and a CRC.
    for (int chunk = 0; chunk < 100000 && s.ok(); ++chunk) {
      unsigned char h[8];
      if (std::fread(h, 1, 8, file) != 8) break; // stb says what is wrong with a truncated file
      const unsigned long length = (static_cast<unsigned long>(h[0]) << 24) | (h[1] << 16) | (h[2] << 8) | h[3];
      if (std::memcmp(h + 4, "IDAT", 4) == 0) {
        if (length == 0) s = Status::invalid(path + ": the PNG's first image data chunk (IDAT) is empty");
        break;
      }
      if (length > 0x7fffffffUL || std::fseek(file, static_cast<long>(length) + 4, SEEK_CUR) != 0) break;
    }
  }
  std::fseek(file, start, SEEK_SET);
  return s;
}

Status checkImageSize(const std::string& path, std::FILE* file, long long maxPixels) {
  if (const Status hazard = checkForStbHazards(path, file); !hazard.ok()) return hazard;
  int w = 0, h = 0, n = 0;
  const long at = std::ftell(file);
  const int ok = stbi_info_from_file(file, &w, &h, &n);
  std::fseek(file, at, SEEK_SET);
  if (!ok) return Status::invalid(path + ": not a readable image (" + std::string(stbi_failure_reason()) + ")");
  // stb reports a top-down BMP's height as it is stored, negative: its size is its magnitude.
  if (h < 0 && h != INT_MIN) h = -h;
  if (w <= 0 || h <= 0)
    return Status::invalid(path + ": the image header gives a size of " + std::to_string(w) + " x " +
                           std::to_string(h) + " pixels");
  if (w > kMaxImageSide || h > kMaxImageSide || static_cast<long long>(w) * h > maxPixels)
    return Status::invalid(path + ": the image is " + std::to_string(w) + " x " + std::to_string(h) +
                           " pixels, more than the " + std::to_string(maxPixels / 1000000) + " million pixels (and " +
                           std::to_string(kMaxImageSide) + " a side) read here");
  return Status::success();
}
} // namespace

Status openImageFile(const std::string& path, long long maxPixels, std::FILE*& out) {
  out = nullptr;
  std::FILE* file = nullptr;
  if (Status s = openFileBounded(path, kMaxImageFileBytes, file, nullptr, "image"); !s.ok()) return s;
  if (Status s = checkImageSize(path, file, maxPixels); !s.ok()) {
    std::fclose(file);
    return s;
  }
  out = file;
  return Status::success();
}

Status checkImageFile(const std::string& path, long long maxPixels) {
  std::FILE* file = nullptr;
  if (Status s = openImageFile(path, maxPixels, file); !s.ok()) return s;
  std::fclose(file);
  return Status::success();
}

Status checkImageDecodes(const std::string& path, long long maxPixels) {
  std::FILE* file = nullptr;
  if (Status s = openImageFile(path, maxPixels, file); !s.ok()) return s;
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_file(file, &w, &h, &channels, 4);
  std::fclose(file);
  if (!pixels) return Status::invalid(path + ": not a readable image (" + std::string(stbi_failure_reason()) + ")");
  stbi_image_free(pixels);
  return Status::success();
}

Status loadGrayImage(const std::string& path, GrayImage& out) {
  // A regular file only, checked on the file opened: a FIFO would block stb, a device never end.
  std::FILE* file = nullptr;
  if (Status s = openFileBounded(path, kMaxImageFileBytes, file, nullptr, "image"); !s.ok()) return s;
  int w = 0, h = 0, channels = 0;
  // The header first: a small file can claim a huge image (a decompression bomb).
  if (const Status s = checkImageSize(path, file, kMaxRhoImagePixels); !s.ok()) {
    std::fclose(file);
    return s;
  }
  const bool sixteen = stbi_is_16_bit_from_file(file);
  char magic[2] = {0, 0};
  const bool pnm = std::fread(magic, 1, 2, file) == 2 && magic[0] == 'P' && (magic[1] == '5' || magic[1] == '6');
  std::fseek(file, 0, SEEK_SET);
  GrayImage img;
  if (sixteen) {
    // stb_image 2.27 (Debian 12) converts 16-bit PNM channels with its 8-bit routine (a buffer half the size:
    // found by fuzzing as a heap overflow), so a PNM comes in its own channels and is made gray here.
    stbi_us* data = stbi_load_from_file_16(file, &w, &h, &channels, pnm ? 0 : 1);
    std::fclose(file);
    if (!data) return Status::invalid(path + ": not a readable image (" + stbi_failure_reason() + ")");
    const int n = pnm ? channels : 1;
    if (n != 1 && n != 3) {
      stbi_image_free(data);
      return Status::invalid(path + ": a 16-bit PNM needs 1 or 3 channels");
    }
    const size_t samples = static_cast<size_t>(w) * h * n;
    // stb_image 2.27 returns 16-bit PNM samples in file byte order, but PNM is big-endian.
    if (pnm)
      for (size_t i = 0; i < samples; ++i) data[i] = static_cast<stbi_us>((data[i] >> 8) | (data[i] << 8));
    img.values.resize(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y) // stb's first row is the top one
      for (int x = 0; x < w; ++x) {
        const stbi_us* p = data + (static_cast<size_t>(y) * w + x) * n;
        // Luminance as stb weighs it for 8 bits (77, 150, 29 / 256).
        const double v = n == 1 ? p[0] : (77.0 * p[0] + 150.0 * p[1] + 29.0 * p[2]) / 256.0;
        img.values[static_cast<size_t>(h - 1 - y) * w + x] = v / 65535.0;
      }
    stbi_image_free(data);
  } else {
    stbi_uc* data = stbi_load_from_file(file, &w, &h, &channels, 1);
    std::fclose(file);
    if (!data) return Status::invalid(path + ": not a readable image (" + stbi_failure_reason() + ")");
    img.values.resize(static_cast<size_t>(w) * h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) img.values[static_cast<size_t>(h - 1 - y) * w + x] = data[y * w + x] / 255.0;
    stbi_image_free(data);
  }
  if (w <= 0 || h <= 0) return Status::invalid(path + ": the image is empty");
  img.width = w;
  img.height = h;
  out = std::move(img);
  return Status::success();
}

Status writeRgbPng(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != static_cast<size_t>(width) * height * 3)
    return Status::invalid(path + ": the image to write is empty or inconsistent");
  return writePngPixels(path, width, height, 3, rgb.data());
}

Status writePngPixels(const std::string& path, int width, int height, int channels, const unsigned char* pixels) {
  // Encoded in memory, then written with every write checked (stbi_write_png ignores write errors: on a full disk
  // it left a truncated PNG that was renamed into place).
  std::string bytes;
  const auto append = [](void* context, void* data, int size) {
    static_cast<std::string*>(context)->append(static_cast<const char*>(data), static_cast<std::size_t>(size));
  };
  if (!stbi_write_png_to_func(append, &bytes, width, height, channels, pixels, width * channels))
    return Status::fail(StatusCode::IoError, path + ": the PNG could not be encoded");
  return writeBytesAtomically(path, bytes);
}

namespace {

/// A 16-bit grayscale PNG through libpng's simplified API (rows top to bottom, big-endian as PNG wants).
bool writePng16(const std::string& path, const GrayImage& image) {
  std::vector<png_uint_16> rows(image.values.size());
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      const double v = std::min(1.0, std::max(0.0, image.at(x, image.height - 1 - y)));
      rows[static_cast<size_t>(y) * image.width + x] = static_cast<png_uint_16>(std::lround(v * 65535.0));
    }
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_LINEAR_Y; // 16-bit linear gray: stored as is, no gamma conversion
  const int ok = png_image_write_to_file(&png, path.c_str(), 0, rows.data(), 0, nullptr);
  png_image_free(&png);
  return ok != 0;
}

} // namespace

Status writeGrayPng(const std::string& path, const GrayImage& image, int bits) {
  if (image.width <= 0 || image.height <= 0 || image.values.size() != static_cast<size_t>(image.width) * image.height)
    return Status::invalid(path + ": the image to write is empty or inconsistent");
  if (bits != 8 && bits != 16) return Status::invalid(path + ": a PNG is written with 8 or 16 bits per pixel");
  if (bits == 16) return writeAtomically(path, [&](const std::string& tmp) { return writePng16(tmp, image); });
  std::vector<unsigned char> bytes(image.values.size());
  for (int y = 0; y < image.height; ++y) // PNG rows run top to bottom
    for (int x = 0; x < image.width; ++x) {
      const double v = std::min(1.0, std::max(0.0, image.at(x, image.height - 1 - y)));
      bytes[static_cast<size_t>(y) * image.width + x] = static_cast<unsigned char>(std::lround(v * 255.0));
    }
  return writePngPixels(path, image.width, image.height, 1, bytes.data());
}

} // namespace spin
