#pragma once
// tinygltf (Debian's libtinygltf-dev, header-only, with nlohmann's json) as the glTF reader and writer use it:
// no stb (images are kept as bytes, never decoded here: the renderer's checked decoder does that), no file
// system of its own (every file goes through readFileBounded). Not a public header.

#include <fstream> // tiny_gltf.h uses std::ofstream without including it
#include <sstream>

#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_EXTERNAL_IMAGE
#define TINYGLTF_NO_FS
#include <tiny_gltf.h>
