// The one translation unit that compiles tinygltf's implementation (tiny_gltf_ns.h).
#define TINYGLTF_IMPLEMENTATION
#include "gltf/tiny_gltf_ns.h"
