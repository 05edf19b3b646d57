#pragma once
// tinygltf (Debian's libtinygltf-dev 2.7, header-only use) under a namespace of our own.
// Debian's libdraco embeds another tinygltf version for its glTF transcoder, with inline
// functions of the same names (tinygltf::Model::~Model ...): two layouts of one name in a
// binary is an ODR violation that links silently and crashes. Renaming the namespace for
// every translation unit that includes the header keeps the two apart (docs/dependencies.md).
// Include this header, never <tiny_gltf.h> directly; the implementation is compiled once, in
// tiny_gltf_impl.cpp, without stb_image (images are kept as bytes, never decoded).

#include <nlohmann/json.hpp>

#define tinygltf st_tinygltf
#define TINYGLTF_NO_STB_IMAGE
#define TINYGLTF_NO_STB_IMAGE_WRITE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <tiny_gltf.h>
