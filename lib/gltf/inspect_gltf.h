#pragma once
// `inspect` of a glTF document (issue 21; docs/gltf.md "inspect"): the document's contents
// (scenes, nodes, meshes and their primitives, materials, textures, images, skins,
// animations, cameras, extensions), the mesh instances of the default scene, the statistics
// of the scene mesh as read (interfaces.md "inspect --json of a mesh": vertex records, no
// welding) and after welding (`welded`: components, boundary edges and loops).

#include <nlohmann/json.hpp>
#include <string>

#include "gltf/gltf_scene_mesh.h"

namespace st {

nlohmann::ordered_json InspectGltf(const LoadedInput& input);

}  // namespace st
