// libFuzzer target: the glTF reader (issue 21): GLB container, JSON (depth, UTF-8), tinygltf's
// parse, accessors (ranges, strides, sparse), indices, Draco primitives, the node graph, and
// the scene mesh built from what was read. External URIs resolve against a folder that does
// not exist, so the fuzzer never reads files.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "gltf/gltf_scene_mesh.h"
#include "gltf/read_gltf.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  st::ReadOptions budget;
  budget.max_vertices = 1u << 20;
  budget.max_faces = 1u << 21;
  st::Result<st::GltfAsset> a =
      st::ReadGltf(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.glb",
                   "/nonexistent-fuzz-dir", budget);
  if (a.ok()) (void)st::BuildSceneMesh(*a, budget);
  return 0;
}
