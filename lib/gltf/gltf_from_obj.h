#pragma once
// OBJ with texture coordinates and a material as a glTF document (issue 21: "OBJ input with
// vt, mtllib/usemtl and map_Kd carries UVs and the base-colour texture into the .glb").
//
// The OBJ mesh reader (lib/mesh) gathers, in the same parse as the geometry, what a material
// needs (ObjTexCoords, mesh/read_mesh.h): `vt` records and which one every face corner names,
// `mtllib` and the first `usemtl`; this reads that .mtl file for the material's `Kd` and
// `map_Kd`. The OBJ itself is read once (issue 20). When every vertex record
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
#include "mesh/read_mesh.h"

namespace st {

// `mesh` and `uv` are the OBJ as read (ReadMesh with an ObjTexCoords: vertex records in file
// order, before welding); `obj_path` names the document and locates the .mtl and texture.
// Returns null (and a note in *note) when the file has nothing to carry; Code::kInvalidInput
// when the .mtl names a texture file that cannot be read.
Result<std::shared_ptr<const GltfAsset>> GltfFromObj(const std::filesystem::path& obj_path,
                                                     const Mesh& mesh, const ObjTexCoords& uv,
                                                     std::string* note);

}  // namespace st
