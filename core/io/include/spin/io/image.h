#pragma once
// Images as files: grayscale images for rho and displacements, the checks every image passes before it is
// decoded (a texture, a rho image), and PNG writing (rho images, screenshots and the renderer's pictures).
// stb_image decodes; libpng writes 16 bits, stb_image_write 8.

#include "spin/base/status.h"

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

namespace spin {

/// A grayscale image, values in [0, 1], row 0 at the BOTTOM (SpinXForm's and OpenGL's origin).
struct GrayImage {
  int width = 0, height = 0;
  std::vector<double> values; // width * height, row-major from the bottom row
  double at(int x, int y) const { return values[static_cast<size_t>(y) * width + x]; }
  /// Bilinear sample at pixel coordinates (x, y): pixels floor(x), floor(x)+1 (likewise y), clamped.
  double sampleBilinear(double x, double y) const;
};

/// Image size limits, checked on the header before anything is decoded (a 1 KB file can claim 30000 x 30000
/// pixels): rho and displacement images up to 8192 x 8192 pixels' worth (held as doubles: 512 MB), textures up to
/// 16384 x 16384 (RGBA8: 1 GB), and no side above 32768.
constexpr long long kMaxRhoImagePixels = 8192LL * 8192, kMaxTexturePixels = 16384LL * 16384;
constexpr int kMaxImageSide = 32768;
/// The largest image file opened (readFileBounded's checks: a regular file, never a FIFO or a device).
constexpr std::uint64_t kMaxImageFileBytes = std::uint64_t(4) << 30;
/// A regular file whose image header stb_image reads, within the limits. @return InvalidInput naming the size
Status checkImageFile(const std::string& path, long long maxPixels);
/// checkImageFile, then the file open at its start for stb_image (the file checked is the file decoded); the
/// caller closes it.
Status openImageFile(const std::string& path, long long maxPixels, std::FILE*& out);
/// checkImageFile, then the whole image decoded as a texture is (8-bit RGBA) and thrown away: what a texture
/// copied by an export must pass. @return InvalidInput with stb's reason
Status checkImageDecodes(const std::string& path, long long maxPixels);

/// Loads any image stb_image reads (PNG, TGA, JPEG, BMP, PSD, GIF, HDR, PIC, PNM), 8 or 16 bit; colour images
/// are converted to luminance. 8-bit values are divided by 255, 16-bit ones by 65535.
Status loadGrayImage(const std::string& path, GrayImage& out); // within kMaxRhoImagePixels

/// Writes a grayscale PNG of 8 or 16 bits per pixel (values clamped to [0, 1]; row 0 of the image is the bottom
/// row), atomically. 16 bits go through libpng (stb_image_write has 8 only).
Status writeGrayPng(const std::string& path, const GrayImage& image, int bits = 8);

/// Writes an 8-bit PNG of 1 to 4 channels (top row first), atomically, every write checked.
Status writePngPixels(const std::string& path, int width, int height, int channels, const unsigned char* pixels);

/// Writes an 8-bit RGB PNG (rgb: width * height * 3 bytes, top row first), atomically.
Status writeRgbPng(const std::string& path, int width, int height, const std::vector<unsigned char>& rgb);

} // namespace spin
