#pragma once
// OBJ with texture coordinates and a material as a glTF document (issue 21: "OBJ input with
// vt, mtllib/usemtl and map_Kd carries UVs and the base-colour texture into the .glb").
//
// The OBJ mesh reader (lib/mesh) reads geometry only; this scans the same file for what a
// material needs: `vt` records and which one every face corner names, `mtllib` and the first
// `usemtl`, and in that .mtl file the material's `Kd` and `map_Kd`. When every vertex record
// is always paired with the same `vt` (what exporters write: vertices split at UV seams), the
// OBJ becomes a one-node, one-primitive glTF document — POSITION, NORMAL when the mesh has
// file normals, TEXCOORD_0 (v flipped: OBJ's origin is bottom-left, glTF's top-left), the
// triangles as read, a PBR material with baseColorFactor = Kd and the map_Kd image as
// baseColorTexture (bytes unchanged) — and the bake writes it enriched like any glTF input
// (write_enriched_gltf.h). Vertex i of the primitive is vertex record i of the OBJ.
// Otherwise (no vt, or a vertex paired with two different vt) there is no document and the
// bake writes its own format; a note says why.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "mesh/mesh.h"

namespace st {

// `mesh` is the OBJ as read (mesh/read_mesh.h: vertex records in file order, before welding).
// Returns null (and a note in *note) when the file has nothing to carry; Code::kInvalidInput
// when the .mtl names a texture file that cannot be read.
Result<std::shared_ptr<const GltfAsset>> GltfFromObj(const std::filesystem::path& obj_path,
                                                     const Mesh& mesh, std::string* note);

}  // namespace st
