#pragma once
// The key codes actions declare their default keys with: GLFW's (the platform layer passes them through), without
// GLFW's OpenGL header; the editor library does not link GLFW.

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
