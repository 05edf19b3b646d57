#pragma once
// Decoding glTF accessors (glTF 2.0 §3.6) into plain arrays, with every range checked before
// anything is read or allocated (read_gltf.h lists the checks). Used by the reader for
// vertex attributes and indices, and meant for animation samplers, skins' inverse bind
// matrices and morph targets (issue 22).

#include <cstdint>
#include <string>
#include <vector>

#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "mesh/read_mesh.h"

namespace st {

// Accessor `index` of `model` as floats (count × components; normalized integers mapped to
// [0, 1] / [-1, 1], others converted), sparse substitution applied. `what` names the use in
// messages ("POSITION of meshes[0].primitives[1]"). `max_count` bounds the element count.
// Messages have no file name (the caller adds it).
Result<GltfAttribute> DecodeGltfAccessor(const st_tinygltf::Model& model, int index,
                                         const std::string& what, std::uint64_t max_count);

// An index accessor (SCALAR of UNSIGNED_BYTE/SHORT/INT) as uint32; every value must be below
// `vertex_count`.
Result<std::vector<std::uint32_t>> DecodeGltfIndices(const st_tinygltf::Model& model, int index,
                                                     std::size_t vertex_count,
                                                     const std::string& what,
                                                     std::uint64_t max_count);

}  // namespace st
