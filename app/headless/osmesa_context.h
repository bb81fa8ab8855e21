#pragma once
// A headless OpenGL 3.3 core context through OSMesa (Mesa's llvmpipe), rendering into a memory buffer that is
// the default framebuffer. For the CLI's render command and the picture tests: no display needed.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace spin::headless {

class OsMesaContext {
public:
  /// Creates the context and makes it current; nullptr and a message on failure.
  static std::unique_ptr<OsMesaContext> create(int width, int height, std::string* error);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  int width() const { return width_; }
  int height() const { return height_; }

private:
  OsMesaContext() = default;
  void* context_ = nullptr; // OSMesaContext
  std::vector<std::uint8_t> buffer_;
  int width_ = 0, height_ = 0;
};

} // namespace spin::headless
