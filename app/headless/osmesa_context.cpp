#include "osmesa_context.h"

#include <GL/osmesa.h>

namespace spin::headless {

std::unique_ptr<OsMesaContext> OsMesaContext::create(int width, int height, std::string* error) {
  if (width <= 0 || height <= 0 || width > 16384 || height > 16384) {
    if (error) *error = "image size must be between 1x1 and 16384x16384";
    return nullptr;
  }
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx) {
    if (error) *error = "OSMesa could not create an OpenGL 3.3 core context";
    return nullptr;
  }
  std::unique_ptr<OsMesaContext> c(new OsMesaContext());
  c->context_ = ctx;
  c->width_ = width;
  c->height_ = height;
  c->buffer_.assign(static_cast<size_t>(width) * height * 4, 0);
  if (!OSMesaMakeCurrent(ctx, c->buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    if (error) *error = "OSMesa could not make the context current";
    return nullptr;
  }
  return c;
}

OsMesaContext::~OsMesaContext() {
  if (context_) OSMesaDestroyContext(static_cast<OSMesaContext>(context_));
}

} // namespace spin::headless
