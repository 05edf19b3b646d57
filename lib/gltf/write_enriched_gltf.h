#pragma once
// The glTF stage's manual, part 4: the enriched document (issue 21; docs/gltf.md "Output").
// A glTF input comes back as itself plus our data, as one .glb:
//
// - kept: every JSON element of the input (nodes, names, materials, textures, samplers,
//   images, skins, animations, cameras, extras, extensions we do not know), in its order;
//   image bytes unchanged (external and data: URI images are moved into the BIN chunk with
//   their MIME type); all buffers merged into the GLB's one buffer (bufferViews re-pointed;
//   each view keeps its byte offset modulo 16, so every accessor keeps its alignment);
// - added to every analysed primitive (read_gltf.h), in its own vertex order: _CURVATURE,
//   _PRINCIPAL_DIR, _CURVATURE_DERIV, _GAUSS_SMOOTH, _SHADING_OFFSET_<k>, _RIDGE_THRESHOLD_<k>
//   (docs/format.md "Attributes"), the values of the welded vertex each copy belongs to
//   (mesh/weld_vertices.h); a mesh used by several nodes carries the values of its first
//   instance in the default scene (which node: scene extras, "primitives");
// - the keyframes: scenes[scene].extras.stereotoon (docs/format.md "Keyframe record"), with
//   the lines of keyframe k as LINES primitives of an added mesh no node uses;
// - Draco (default): each analysed primitive without morph targets becomes one
//   KHR_draco_mesh_compression primitive holding its original attributes and ours
//   (triangle list; strips and fans are converted), with new accessors; the accessors and
//   bufferViews only the replaced data used are removed and references renumbered — unless
//   the document uses an extension we do not know (it might reference them), in which case
//   they are kept. Primitives with morph targets stay uncompressed (Draco renumbers
//   vertices; the targets would no longer match). `draco = false`: every primitive keeps its
//   data and gets our attributes as float accessors; Draco primitives of the input are
//   decoded to plain accessors.
// Byte-identical for the same input, analysis and options.

#include <cstdint>
#include <vector>

#include "bake/baked_asset.h"
#include "bake/write_baked.h"
#include "core/status.h"
#include "gltf/gltf_asset.h"
#include "gltf/gltf_scene_mesh.h"

namespace st {

struct EnrichedWriteOptions {
  BakeWriteOptions bake;  // draco on/off, lossless, bits of our attributes and positions
  int texcoord_bits = 14;  // Draco quantization of TEXCOORD_n (0 = none)
  int color_bits = 10;     // COLOR_n
};

// `baked` is the pipeline's asset of the scene mesh (bake_analysis.h): vertex i of the
// scene mesh is vertex i of `baked` for i below the scene mesh's input vertex count, and
// `representative` (LoadedMesh::weld) maps every scene-mesh vertex to the one that carries
// its results.
Result<std::vector<std::uint8_t>> EncodeEnrichedGlb(const GltfAsset& asset,
                                                    const std::vector<ScenePrimitiveRange>& ranges,
                                                    const std::vector<std::uint32_t>& representative,
                                                    const BakedAsset& baked,
                                                    const EnrichedWriteOptions& options = {});

}  // namespace st
