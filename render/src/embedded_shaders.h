#pragma once
// Shader sources from shaders/, embedded at build time (render/embed_shaders.cmake).

namespace spin::render::shaders {
extern const char* const colormap_glsl;
extern const char* const mesh_vert;
extern const char* const mesh_frag;
extern const char* const overlay_vert;
extern const char* const overlay_frag;
extern const char* const lines_vert;
extern const char* const lines_frag;
} // namespace spin::render::shaders
