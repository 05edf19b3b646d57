#pragma once
// The glTF stage's manual, part 4: the model colour of a glTF scene for the renderers' albedo
// rule (issue 21; lib/toon/surface_albedo.h; docs/gltf.md "Albedo").
//
// Per triangle of the scene mesh (gltf_scene_mesh.h, before welding): the material's
// pbrMetallicRoughness.baseColorFactor (rgb; default 1) × the primitive's COLOR_0 (default 1)
// at each corner, and the baseColorTexture: its image decoded (PNG with libpng, JPEG with
// libjpeg-turbo) to RGBA, its sampler's wrapS/wrapT, the corner's TEXCOORD_n (n = the texture
// info's texCoord, or KHR_texture_transform's texCoord when given) with KHR_texture_transform
// applied (uv' = T·R·S·uv: offset, rotation, scale). A primitive without material is white.
// Each image is decoded once, whatever the number of materials using it.
//
// A scene with no texture, every factor 1 and no COLOR_0 has no albedo: the result is empty
// and the renderers draw the two toon tones as for a mesh file.
// Code::kInvalidInput naming the element when a used image cannot be decoded or a texture,
// sampler or TEXCOORD_n referenced is missing.

#include <memory>
#include <vector>

#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "gltf/gltf_scene_mesh.h"
#include "mesh/load_mesh.h"
#include "toon/surface_albedo.h"

namespace st {

// `triangles`: the scene mesh's triangles (BuildSceneMesh), which `ranges` describe.
Result<SurfaceAlbedo> BuildSceneAlbedo(const GltfAsset& asset,
                                       const std::vector<ScenePrimitiveRange>& ranges,
                                       const std::vector<Tri>& triangles);

// The same albedo for the analysed mesh of LoadMesh (welded and repaired): each analysed
// triangle takes the corners of the scene triangle it came from (matched through the weld's
// representatives and the repair's source vertices, so dropped, flipped and split triangles
// keep the right corners). `scene` the scene mesh's triangles `albedo` was built for.
SurfaceAlbedo AlbedoForLoadedMesh(const SurfaceAlbedo& albedo, const std::vector<Tri>& scene,
                                  const LoadedMesh& loaded);

}  // namespace st
