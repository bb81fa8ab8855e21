# Turns shader sources into a C++ file of raw-string constants, so no binary depends on its working folder.
# Usage: cmake -DOUT=embedded_shaders.cpp -DSOURCES="a.vert|b.frag" -P embed_shaders.cmake
set(content "// Generated from shaders/ by render/embed_shaders.cmake. Do not edit.\n#include \"embedded_shaders.h\"\n\nnamespace spin::render::shaders {\n")
string(REPLACE "|" ";" SOURCES "${SOURCES}")
foreach(src IN LISTS SOURCES)
  get_filename_component(name "${src}" NAME)
  string(MAKE_C_IDENTIFIER "${name}" id)
  file(READ "${src}" text)
  string(APPEND content "const char* const ${id} = R\"spinshader(${text})spinshader\";\n")
endforeach()
string(APPEND content "} // namespace spin::render::shaders\n")
file(WRITE "${OUT}.tmp" "${content}")
file(RENAME "${OUT}.tmp" "${OUT}")
