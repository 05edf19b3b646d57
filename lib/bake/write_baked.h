#pragma once
// The bake stage's manual, part 2: the writer (issue 8; every byte in docs/format.md).
//
// - .glb: glTF 2.0 binary written by our own code (nlohmann-json for the JSON chunk). The
//   triangle mesh with all per-vertex attributes is one primitive; by default it is
//   compressed with KHR_draco_mesh_compression (listed in extensionsUsed and
//   extensionsRequired), `draco = false` stores the same attributes as plain float32
//   accessors (the "uncompressed twin", for validators and runtimes without Draco).
//   Keyframes live in scenes[0].extras.stereotoon; the lines of keyframe k are LINES
//   primitives of their own mesh and node (never Draco-compressed: the extension covers
//   triangles only).
// - .drc: one Draco bitstream of the same mesh and attributes; attribute names in attribute
//   metadata ("name"), keyframes as a JSON string in geometry metadata, line points as
//   double arrays in geometry metadata.
//
// Why not draco::GltfEncoder / tinygltf: on Debian's Draco 1.5.5 GltfEncoder drops GENERIC
// attributes that lack an application-specific-name metadata entry, GltfDecoder drops
// custom attributes, and tinygltf clashes with libdraco at link time.
//
// Quantization (Draco: one range per attribute over all its components, so values of similar
// range share an attribute): bits per attribute below; the decoded value of every component is
// within one quantization step, range / (2^bits − 1), of the stored float (range = the largest
// component range of that attribute); measured errors in docs/format.md "Precision".
// `lossless` stores every attribute unquantized (bit-exact floats, larger file).
//
// Vertices that no triangle references are not stored (Edgebreaker cannot store them); the
// writer drops them itself (RemoveUnreferencedVertices). Output is byte-identical for the same
// asset and options, at any thread count (Draco encodes on one thread; no timestamps).

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "bake/baked_asset.h"
#include "core/status.h"

namespace st {

struct BakeWriteOptions {
  bool draco = true;      // .glb only: false = uncompressed twin (--no-draco)
  bool lossless = false;  // no quantization at all (--lossless)
  // Fixed quantization bits (Draco allows 1..30), each chosen for the precision its reader
  // needs (docs/format.md "Quantization and precision").
  int position_bits = 14;
  int normal_bits = 12;     // octahedral; L·N moves by <= ~0.001
  int direction_bits = 8;   // _PRINCIPAL_DIR (unit vector components in [-1, 1]): <= 0.4°
  int offset_bits = 10;     // _SHADING_OFFSET_<k> (L·N units): half a step <= the normals'
                            // own L·N error for offset ranges up to 2
  int threshold_bits = 8;   // _RIDGE_THRESHOLD_<k>: 0.2 % of its range
  // _CURVATURE, _CURVATURE_DERIV and _GAUSS_SMOOTH get bits chosen per file: the fewest
  // (within [min_bits, max_bits]) for which half a quantization step is at most
  // <attribute>_rel_error × the median magnitude of the attribute over the vertices (the
  // median of max_c |value_c|). Curvature ranges are heavy-tailed (sharp edges, scan noise),
  // so fixed bits would be wasteful on smooth meshes and too coarse on the others.
  double curvature_rel_error = 0.0025;  // _CURVATURE
  double deriv_rel_error = 0.04;        // _CURVATURE_DERIV (only its sign along t1 matters
                                        // to apparent ridges, Judd et al. 2007, and only
                                        // the analytic Dt1q1 reads it)
  double gauss_rel_error = 0.0025;      // _GAUSS_SMOOTH
  int min_bits = 8;
  int max_bits = 24;
  // Draco speed 0 .. 10 (fastest); encoder and decoder speed alike. Below 8 the predictor of
  // each attribute is ours (bake_detail::DracoPrediction), from 8 on Draco's differences.
  int draco_speed = 0;
};

// Quantization bits of attribute `name` of `asset` under `options` (0 = unquantized: when
// lossless or the name is not ours).
int AttributeBits(const BakedAsset& asset, const std::string& name,
                  const BakeWriteOptions& options);

// The encoded file in memory. Code::kProcessing when the asset breaks an invariant of
// baked_asset.h (ValidateBakedAsset) or Draco fails.
Result<std::vector<std::uint8_t>> EncodeGlb(const BakedAsset& asset,
                                            const BakeWriteOptions& options = {});
Result<std::vector<std::uint8_t>> EncodeDrc(const BakedAsset& asset,
                                            const BakeWriteOptions& options = {});

// Both files from one Draco encode (the .drc is the .glb's Draco stream with the .drc's
// metadata section; byte-identical to EncodeGlb and EncodeDrc, tested): what `bake` calls.
// drc is empty unless with_drc.
struct BakedFiles {
  std::vector<std::uint8_t> glb, drc;
};
Result<BakedFiles> EncodeBakedFiles(const BakedAsset& asset, const BakeWriteOptions& options,
                                    bool with_drc);

}  // namespace st
