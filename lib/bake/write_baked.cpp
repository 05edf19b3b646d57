// The writer of baked files (issue 8; byte layout in docs/format.md). GLB container rules
// from the glTF 2.0 specification §4.4 (12-byte header, JSON chunk padded with spaces, BIN
// chunk padded with zeros, both to 4 bytes); KHR_draco_mesh_compression for the mesh.
#include "bake/write_baked.h"

#include <draco/core/encoder_buffer.h>
#include <draco/mesh/mesh.h>
#include <draco/metadata/metadata_encoder.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "bake/baked_detail.h"
#include "bake/glb_container.h"

namespace st {

using nlohmann::ordered_json;
using namespace bake_detail;

namespace {
// The fewest bits whose half step is <= rel × the median of max_c |v_c| (see write_baked.h).
int AdaptiveBits(const float* data, std::size_t n, int comps, double rel,
                 const BakeWriteOptions& o) {
  double range = 0;
  for (int c = 0; c < comps; ++c) {
    float lo = data[c], hi = data[c];
    for (std::size_t i = 0; i < n; ++i) {
      lo = std::min(lo, data[i * comps + c]);
      hi = std::max(hi, data[i * comps + c]);
    }
    range = std::max(range, static_cast<double>(hi) - lo);
  }
  std::vector<float> mag(n);
  for (std::size_t i = 0; i < n; ++i) {
    float m = 0;
    for (int c = 0; c < comps; ++c) m = std::max(m, std::abs(data[i * comps + c]));
    mag[i] = m;
  }
  std::nth_element(mag.begin(), mag.begin() + n / 2, mag.end());
  const double ref = mag[n / 2];
  if (!(range > 0) || !(ref > 0)) return o.min_bits;
  // Half a step = range / (2 (2^b − 1)) <= rel · ref.
  const double steps = range / (2.0 * rel * ref);
  const int b = static_cast<int>(std::ceil(std::log2(steps + 1.0)));
  return std::clamp(b, o.min_bits, o.max_bits);
}
}  // namespace

int AttributeBits(const BakedAsset& a, const std::string& name, const BakeWriteOptions& o) {
  if (o.lossless) return 0;
  const std::size_t n = a.vertex_count();
  if (name == kAttrPosition) return o.position_bits;
  if (name == kAttrNormal) return o.normal_bits;
  if (name == kAttrCurvature && a.curvature.size() == n && n > 0)
    return AdaptiveBits(a.curvature[0].data(), n, 2, o.curvature_rel_error, o);
  if (name == kAttrPrincipalDir) return o.direction_bits;
  if (name == kAttrCurvatureDeriv && a.curvature_deriv.size() == n && n > 0)
    return AdaptiveBits(a.curvature_deriv[0].data(), n, 4, o.deriv_rel_error, o);
  if (name == kAttrGaussSmooth && a.gauss_smooth.size() == n && n > 0)
    return AdaptiveBits(a.gauss_smooth.data(), n, 1, o.gauss_rel_error, o);
  if (name.rfind(kAttrShadingOffsetPrefix, 0) == 0) return o.offset_bits;
  if (name.rfind(kAttrRidgeThresholdPrefix, 0) == 0) return o.threshold_bits;
  return 0;
}

namespace {

constexpr int kFloat = 5126;   // glTF componentType FLOAT
constexpr int kUint32 = 5125;  // UNSIGNED_INT
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

const char* TypeName(int components) {
  static const char* const kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  return kTypes[components];
}

// Validated, and without unreferenced vertices: `a` itself when it has none (no copy).
struct Prepared {
  BakedAsset copy;
  const BakedAsset* a = nullptr;
};
Status Prepare(const BakedAsset& in, Prepared& p, const BakeWriteOptions& o) {
  if (Status s = ValidateBakedAsset(in); !s.ok()) return s;
  for (int b : {o.position_bits, o.normal_bits, o.direction_bits, o.offset_bits, o.threshold_bits,
                o.min_bits, o.max_bits})
    if (b < 1 || b > 30)
      return ProcessingError("quantization bits must be in 1..30, got " + std::to_string(b));
  if (o.min_bits > o.max_bits || !(o.curvature_rel_error > 0) || !(o.deriv_rel_error > 0) ||
      !(o.gauss_rel_error > 0))
    return ProcessingError(
        "curvature quantization: need min_bits <= max_bits and a relative "
        "error > 0");
  if (o.draco_speed < 0 || o.draco_speed > 10)
    return ProcessingError("Draco speed must be in 0..10, got " + std::to_string(o.draco_speed));
  std::vector<char> used(in.vertex_count(), 0);
  for (const Tri& t : in.triangles)
    for (std::uint32_t i : t) used[i] = 1;
  if (std::find(used.begin(), used.end(), 0) == used.end()) {
    p.a = &in;
  } else {
    p.copy = in;
    RemoveUnreferencedVertices(p.copy);
    p.a = &p.copy;
  }
  return Status::Ok();
}

// The BIN chunk under construction: every bufferView starts 4-byte aligned.
struct Bin {
  std::vector<std::uint8_t> bytes;
  ordered_json views = ordered_json::array();
  ordered_json accessors = ordered_json::array();

  int AddView(const void* data, std::size_t size, int target) {
    while (bytes.size() % 4) bytes.push_back(0);
    ordered_json v = {{"buffer", 0}, {"byteOffset", bytes.size()}, {"byteLength", size}};
    if (target) v["target"] = target;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bytes.insert(bytes.end(), p, p + size);
    views.push_back(std::move(v));
    return static_cast<int>(views.size()) - 1;
  }
  int AddAccessor(ordered_json acc) {
    accessors.push_back(std::move(acc));
    return static_cast<int>(accessors.size()) - 1;
  }
  // A float accessor over data in a new bufferView; min/max when asked (POSITION needs them).
  int AddFloats(const float* data, std::size_t count, int comps, bool minmax) {
    const int view = AddView(data, count * comps * sizeof(float), kArrayBuffer);
    ordered_json acc = {{"bufferView", view},
                        {"componentType", kFloat},
                        {"count", count},
                        {"type", TypeName(comps)}};
    if (minmax) MinMax(acc, data, count, comps);
    return AddAccessor(std::move(acc));
  }
  int AddIndices(const std::uint32_t* data, std::size_t count) {
    const int view = AddView(data, count * sizeof(std::uint32_t), kElementArrayBuffer);
    return AddAccessor(
        {{"bufferView", view}, {"componentType", kUint32}, {"count", count}, {"type", "SCALAR"}});
  }
  static void MinMax(ordered_json& acc, const float* data, std::size_t count, int comps) {
    std::vector<float> lo(comps, std::numeric_limits<float>::infinity());
    std::vector<float> hi(comps, -std::numeric_limits<float>::infinity());
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < comps; ++c) {
        lo[c] = std::min(lo[c], data[i * comps + c]);
        hi[c] = std::max(hi[c], data[i * comps + c]);
      }
    SetMinMax(acc, lo.data(), hi.data(), comps);
  }
  // float -> double is exact, and nlohmann prints doubles so that they read back exactly:
  // the validator's float32 comparison of min/max with the data then holds bit for bit.
  static void SetMinMax(ordered_json& acc, const float* lo, const float* hi, int comps) {
    acc["min"] = ordered_json::array();
    acc["max"] = ordered_json::array();
    for (int c = 0; c < comps; ++c) {
      acc["min"].push_back(static_cast<double>(lo[c]));
      acc["max"].push_back(static_cast<double>(hi[c]));
    }
  }
};

std::vector<std::uint32_t> SegmentIndices(const BakedPolylines& p) {
  std::vector<std::uint32_t> idx;
  idx.reserve(2 * p.segment_count());
  for (std::size_t i = 0; i + 1 < p.offsets.size(); ++i)
    for (std::uint32_t v = p.offsets[i]; v + 1 < p.offsets[i + 1]; ++v) {
      idx.push_back(v);
      idx.push_back(v + 1);
    }
  return idx;
}

ordered_json OffsetsJson(const BakedPolylines& p) {
  ordered_json o = ordered_json::array();
  for (std::uint32_t v : p.offsets) o.push_back(v);
  return o;
}

// Bits per attribute as written (0 = unquantized), for readers that want the precision.
ordered_json QuantizationJson(const std::vector<AttributeRef>& attrs) {
  ordered_json q = ordered_json::object();
  for (const AttributeRef& r : attrs) q[r.name] = r.bits;
  return q;
}

}  // namespace

namespace {

// The .glb around an already encoded Draco stream of `a` (`build`/`drc_in`/`counts` from
// BuildDracoMesh/EncodeDracoMesh; unused with o.draco false).
Result<std::vector<std::uint8_t>> GlbAroundStream(const BakedAsset& a,
                                              const std::vector<AttributeRef>& attrs,
                                              const DracoBuild* build_in,
                                              const std::vector<std::uint8_t>* drc_in,
                                              const DracoCounts* counts,
                                              const BakeWriteOptions& o) {
  Bin bin;
  ordered_json meshes = ordered_json::array();
  ordered_json nodes = ordered_json::array();
  ordered_json prim = {{"attributes", ordered_json::object()}};
  std::size_t mesh_bytes = 0;
  if (o.draco) {
    try {
      const DracoBuild& build = *build_in;
      const std::vector<std::uint8_t>& drc = *drc_in;
      // Accessor counts and POSITION min/max must describe the decoded data (the decoder may
      // split points of non-manifold vertices): the encoder's counts, and the bounds of the
      // values Draco's quantization turns the positions into (no decode of our own output).
      ordered_json ext = {{"bufferView", bin.AddView(drc.data(), drc.size(), 0)},
                          {"attributes", ordered_json::object()}};
      const std::size_t np = counts->points;
      for (std::size_t i = 0; i < attrs.size(); ++i) {
        ordered_json acc = {
            {"componentType", kFloat}, {"count", np}, {"type", TypeName(attrs[i].components)}};
        if (attrs[i].kind == AttrKind::kPosition) {
          float lo[3], hi[3];
          DecodedMinMax(build, attrs, i, lo, hi);
          Bin::SetMinMax(acc, lo, hi, 3);
        }
        prim["attributes"][attrs[i].name] = bin.AddAccessor(std::move(acc));
        ext["attributes"][attrs[i].name] = build.unique_ids[i];
      }
      prim["indices"] = bin.AddAccessor({{"componentType", kUint32},
                                         {"count", counts->faces * 3},
                                         {"type", "SCALAR"}});
      prim["mode"] = 4;
      prim["extensions"] = {{"KHR_draco_mesh_compression", std::move(ext)}};
      mesh_bytes = drc.size();
    } catch (const std::exception& e) {
      return ProcessingError(std::string("encoding the mesh with Draco failed: ") + e.what());
    }
  } else {
    const std::size_t n = a.vertex_count();
    for (const AttributeRef& r : attrs)
      prim["attributes"][r.name] =
          bin.AddFloats(r.data, n, r.components, r.kind == AttrKind::kPosition);
    prim["indices"] = bin.AddIndices(a.triangles[0].data(), a.triangles.size() * 3);
    prim["mode"] = 4;
    mesh_bytes = bin.bytes.size();
  }
  meshes.push_back({{"name", "mesh"}, {"primitives", ordered_json::array({std::move(prim)})}});
  nodes.push_back({{"name", "mesh"}, {"mesh", 0}});

  ordered_json keyframes = ordered_json::array();
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const BakedKeyframe& f = a.keyframes[k];
    ordered_json kj = KeyframeJson(a, k);
    ordered_json lines = {{"mesh", nullptr}};
    ordered_json prims = ordered_json::array();
    for (int kind = 0; kind < 3; ++kind) {
      const BakedPolylines& p = LineKind(f, kind);
      if (p.empty()) {
        lines[LineKindName(kind)] = nullptr;
        continue;
      }
      const std::vector<std::uint32_t> idx = SegmentIndices(p);
      const int pos = bin.AddFloats(p.points[0].data(), p.points.size(), 3, true);
      const int ind = bin.AddIndices(idx.data(), idx.size());
      lines[LineKindName(kind)] = {{"primitive", prims.size()}, {"offsets", OffsetsJson(p)}};
      prims.push_back({{"attributes", {{"POSITION", pos}}}, {"indices", ind}, {"mode", 1}});
    }
    if (!prims.empty()) {
      lines["mesh"] = meshes.size();
      nodes.push_back(
          {{"name", "keyframe_" + std::to_string(k) + "_lines"}, {"mesh", meshes.size()}});
      meshes.push_back(
          {{"name", "keyframe_" + std::to_string(k) + "_lines"}, {"primitives", std::move(prims)}});
    }
    kj["lines"] = std::move(lines);
    keyframes.push_back(std::move(kj));
  }

  ordered_json gltf;
  gltf["asset"] = {{"version", "2.0"}, {"generator", std::string("stereotoon ") + a.tool_version}};
  if (o.draco) {
    gltf["extensionsUsed"] = {"KHR_draco_mesh_compression"};
    gltf["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  }
  ordered_json scene_nodes = ordered_json::array();
  for (std::size_t i = 0; i < nodes.size(); ++i) scene_nodes.push_back(i);
  ordered_json extras = {{"format_version", a.format_version},
                         {"tool_version", a.tool_version},
                         {"mesh", 0},
                         {"quantization_bits", QuantizationJson(attrs)},
                         {"keyframes", std::move(keyframes)}};
  gltf["scene"] = 0;
  gltf["scenes"] = {{{"name", "stereotoon"},
                     {"nodes", std::move(scene_nodes)},
                     {"extras", {{"stereotoon", std::move(extras)}}}}};
  gltf["nodes"] = std::move(nodes);
  gltf["meshes"] = std::move(meshes);
  gltf["accessors"] = std::move(bin.accessors);
  gltf["bufferViews"] = std::move(bin.views);
  // byteLength = the padded chunk length: gltf-validator warns about padding bytes the
  // buffer does not cover (BUFFER_GLB_CHUNK_TOO_BIG).
  while (bin.bytes.size() % 4) bin.bytes.push_back(0);
  gltf["buffers"] = {{{"byteLength", bin.bytes.size()}}};
  (void)mesh_bytes;

  return AssembleGlb(gltf.dump(), std::move(bin.bytes));
}

// Geometry metadata of the .drc (docs/format.md ".drc"): one JSON string with the keyframe
// records, each line kind's points as a double array (x, y, z per point), and the attribute
// names BuildDracoMesh gave (AddMetadata replaces the mesh's whole metadata object).
std::unique_ptr<draco::GeometryMetadata> DrcMetadata(const BakedAsset& a,
                                                     const std::vector<AttributeRef>& attrs,
                                                     const DracoBuild& build) {
  auto gm = std::make_unique<draco::GeometryMetadata>();
  ordered_json keyframes = ordered_json::array();
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    ordered_json kj = KeyframeJson(a, k);
    ordered_json lines = ordered_json::object();
    for (int kind = 0; kind < 3; ++kind) {
      const BakedPolylines& p = LineKind(a.keyframes[k], kind);
      if (p.empty()) {
        lines[LineKindName(kind)] = nullptr;
        continue;
      }
      const std::string entry =
          "stereotoon_keyframe_" + std::to_string(k) + "_" + LineKindName(kind);
      std::vector<double> xyz;
      xyz.reserve(p.points.size() * 3);
      for (const Eigen::Vector3f& q : p.points)
        for (int c = 0; c < 3; ++c) xyz.push_back(q[c]);
      gm->AddEntryDoubleArray(entry, xyz);
      lines[LineKindName(kind)] = {{"metadata", entry}, {"offsets", OffsetsJson(p)}};
    }
    kj["lines"] = std::move(lines);
    keyframes.push_back(std::move(kj));
  }
  ordered_json root = {{"format_version", a.format_version},
                       {"tool_version", a.tool_version},
                       {"quantization_bits", QuantizationJson(attrs)},
                       {"keyframes", std::move(keyframes)}};
  gm->AddEntryString("stereotoon", root.dump());
  for (std::size_t i = 0; i < attrs.size(); ++i) {
    auto md = std::make_unique<draco::AttributeMetadata>();
    md->AddEntryString("name", attrs[i].name);
    md->set_att_unique_id(build.unique_ids[i]);
    gm->AddAttributeMetadata(std::move(md));
  }
  return gm;
}

// The Draco bitstream (2.2) is an 11-byte header ("DRACO", version, geometry type, method,
// flags), then the metadata section when the flags say so, then the geometry, which does not
// depend on the metadata. So the .drc is the .glb's stream with its metadata section (the
// attribute names only) replaced by the full one: one encode for both files. Empty when the
// stream does not start the way that needs (the caller then encodes again).
std::vector<std::uint8_t> SpliceMetadata(const std::vector<std::uint8_t>& stream,
                                         const draco::GeometryMetadata& in_stream,
                                         const draco::GeometryMetadata& wanted) {
  constexpr std::size_t kHeader = 11;
  draco::EncoderBuffer old_md, new_md;
  draco::MetadataEncoder enc;
  if (!enc.EncodeGeometryMetadata(&old_md, &in_stream) ||
      !enc.EncodeGeometryMetadata(&new_md, &wanted))
    return {};
  if (stream.size() < kHeader + old_md.size() || std::memcmp(stream.data(), "DRACO", 5) != 0 ||
      std::memcmp(stream.data() + kHeader, old_md.data(), old_md.size()) != 0)
    return {};
  std::vector<std::uint8_t> out(stream.begin(), stream.begin() + kHeader);
  out.insert(out.end(), new_md.data(), new_md.data() + new_md.size());
  out.insert(out.end(), stream.begin() + kHeader + old_md.size(), stream.end());
  return out;
}

}  // namespace

Result<std::vector<std::uint8_t>> EncodeGlb(const BakedAsset& in, const BakeWriteOptions& o) {
  Result<BakedFiles> f = EncodeBakedFiles(in, o, false);
  if (!f.ok()) return f.status();
  return std::move(f->glb);
}

Result<BakedFiles> EncodeBakedFiles(const BakedAsset& in, const BakeWriteOptions& o,
                                    bool with_drc) {
  Prepared prep;
  if (Status s = Prepare(in, prep, o); !s.ok()) return s;
  const BakedAsset& a = *prep.a;
  const std::vector<AttributeRef> attrs = ListAttributes(a, o);
  BakedFiles files;
  DracoBuild build;
  DracoCounts counts;
  std::vector<std::uint8_t> stream;
  if (o.draco || with_drc) {
    try {
      build = BuildDracoMesh(a, attrs);
      stream = EncodeDracoMesh(build, attrs, o, &counts);
    } catch (const std::exception& e) {
      return ProcessingError(std::string("encoding the mesh with Draco failed: ") + e.what());
    }
  }
  Result<std::vector<std::uint8_t>> glb = GlbAroundStream(a, attrs, &build, &stream, &counts, o);
  if (!glb.ok()) return glb.status();
  files.glb = std::move(*glb);
  if (!with_drc) return files;
  try {
    std::unique_ptr<draco::GeometryMetadata> gm = DrcMetadata(a, attrs, build);
    files.drc = SpliceMetadata(stream, *build.mesh->GetMetadata(), *gm);
    if (files.drc.empty()) {  // not the layout SpliceMetadata knows: encode again
      build.mesh->AddMetadata(std::move(gm));
      files.drc = EncodeDracoMesh(build, attrs, o);
    }
  } catch (const std::exception& e) {
    return ProcessingError(std::string("encoding the .drc with Draco failed: ") + e.what());
  }
  return files;
}

Result<std::vector<std::uint8_t>> EncodeDrc(const BakedAsset& in, const BakeWriteOptions& o) {
  Prepared prep;
  if (Status s = Prepare(in, prep, o); !s.ok()) return s;
  const BakedAsset& a = *prep.a;
  const std::vector<AttributeRef> attrs = ListAttributes(a, o);
  try {
    DracoBuild build = BuildDracoMesh(a, attrs);
    build.mesh->AddMetadata(DrcMetadata(a, attrs, build));
    return EncodeDracoMesh(build, attrs, o);
  } catch (const std::exception& e) {
    return ProcessingError(std::string("encoding the .drc with Draco failed: ") + e.what());
  }
}

}  // namespace st
