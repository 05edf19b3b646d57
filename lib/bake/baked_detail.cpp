// Shared by writer and reader: the attribute table (docs/format.md "Attributes"), the
// keyframe record ("Keyframe record") and the Draco mesh (issue 8: encode from a draco::Mesh
// we build ourselves, map attributes by Draco unique id).
#include "bake/baked_detail.h"

#include <draco/attributes/attribute_quantization_transform.h>
#include <draco/compression/decode.h>
#include <draco/compression/expert_encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace st::bake_detail {

using nlohmann::json;
using nlohmann::ordered_json;

std::string ShadingOffsetName(std::size_t k) {
  return kAttrShadingOffsetPrefix + std::to_string(k);
}
std::string RidgeThresholdName(std::size_t k) {
  return kAttrRidgeThresholdPrefix + std::to_string(k);
}

const char* LineKindName(int kind) {
  static const char* const kNames[] = {"strokes", "contours", "borders"};
  return kNames[kind];
}
const BakedPolylines& LineKind(const BakedKeyframe& f, int kind) {
  return kind == 0 ? f.strokes : kind == 1 ? f.contours : f.borders;
}
BakedPolylines& LineKind(BakedKeyframe& f, int kind) {
  return kind == 0 ? f.strokes : kind == 1 ? f.contours : f.borders;
}

std::vector<AttributeRef> ListAttributes(const BakedAsset& a, const BakeWriteOptions& o) {
  std::vector<AttributeRef> r;
  auto add = [&](const std::string& name, AttrKind kind, int comps, const float* data) {
    r.push_back({name, kind, comps, data, AttributeBits(a, name, o)});
  };
  add(kAttrPosition, AttrKind::kPosition, 3, a.positions[0].data());
  add(kAttrNormal, AttrKind::kNormal, 3, a.normals[0].data());
  if (!a.curvature.empty()) add(kAttrCurvature, AttrKind::kGeneric, 2, a.curvature[0].data());
  if (!a.principal_dir.empty())
    add(kAttrPrincipalDir, AttrKind::kGeneric, 3, a.principal_dir[0].data());
  if (!a.curvature_deriv.empty())
    add(kAttrCurvatureDeriv, AttrKind::kGeneric, 4, a.curvature_deriv[0].data());
  if (!a.gauss_smooth.empty()) add(kAttrGaussSmooth, AttrKind::kGeneric, 1, a.gauss_smooth.data());
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    const BakedKeyframe& f = a.keyframes[k];
    if (!f.shading_offset.empty())
      add(ShadingOffsetName(k), AttrKind::kGeneric, 1, f.shading_offset.data());
    if (!f.ridge_threshold.empty())
      add(RidgeThresholdName(k), AttrKind::kGeneric, 1, f.ridge_threshold.data());
  }
  return r;
}

namespace {
// "_SHADING_OFFSET_12" -> 12; false unless the suffix is a plain decimal number.
bool KeyframeSuffix(const std::string& name, const char* prefix, std::size_t* k) {
  const std::size_t p = std::strlen(prefix);
  if (name.size() <= p || name.compare(0, p, prefix) != 0) return false;
  const char* b = name.data() + p;
  const char* e = name.data() + name.size();
  if (*b == '0' && e - b > 1) return false;  // no leading zeros: one spelling per index
  auto res = std::from_chars(b, e, *k);
  return res.ec == std::errc() && res.ptr == e;
}

template <class V>
float* Resize(std::vector<V>& v, std::size_t n) {
  if constexpr (std::is_floating_point_v<V>) {
    v.assign(n, V(0));
    return v.data();
  } else {
    // Fixed-size Eigen vectors of float are plain float arrays; with n == 0 data() is null
    // and must not be dereferenced (UBSan found it).
    v.assign(n, V::Zero());
    return n ? v.data()->data() : nullptr;
  }
}
}  // namespace

int AttributeStorage(BakedAsset& a, const std::string& name, std::size_t n, float** out) {
  if (name == kAttrPosition) return *out = Resize(a.positions, n), 3;
  if (name == kAttrNormal) return *out = Resize(a.normals, n), 3;
  if (name == kAttrCurvature) return *out = Resize(a.curvature, n), 2;
  if (name == kAttrPrincipalDir) return *out = Resize(a.principal_dir, n), 3;
  if (name == kAttrCurvatureDeriv) return *out = Resize(a.curvature_deriv, n), 4;
  if (name == kAttrGaussSmooth) return *out = Resize(a.gauss_smooth, n), 1;
  std::size_t k = 0;
  if (KeyframeSuffix(name, kAttrShadingOffsetPrefix, &k) && k < a.keyframes.size())
    return *out = Resize(a.keyframes[k].shading_offset, n), 1;
  if (KeyframeSuffix(name, kAttrRidgeThresholdPrefix, &k) && k < a.keyframes.size())
    return *out = Resize(a.keyframes[k].ridge_threshold, n), 1;
  return 0;
}

// ---------------------------------------------------------------- JSON helpers

const json& Member(const json& obj, const char* key, const std::string& what) {
  if (!obj.is_object()) throw FormatError(what + " is not a JSON object");
  auto it = obj.find(key);
  if (it == obj.end()) throw FormatError(what + " has no \"" + key + "\"");
  return *it;
}
const json* OptionalMember(const json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  if (it == obj.end() || it->is_null()) return nullptr;
  return &*it;
}
std::uint64_t AsIndex(const json& j, const std::string& what) {
  if (!j.is_number_unsigned() && !(j.is_number_integer() && j.get<std::int64_t>() >= 0))
    throw FormatError(what + " must be a non-negative integer, got " + j.dump());
  return j.get<std::uint64_t>();
}
double AsNumber(const json& j, const std::string& what) {
  if (!j.is_number()) throw FormatError(what + " must be a number, got " + j.dump());
  const double v = j.get<double>();
  if (!std::isfinite(v)) throw FormatError(what + " is not finite");
  return v;
}

namespace {
ordered_json Vec(const Eigen::Vector3d& v) {
  return ordered_json::array({v.x(), v.y(), v.z()});
}
Eigen::Vector3d ParseVec3(const json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw FormatError(what + " must be an array of 3 numbers");
  return {AsNumber(j[0], what), AsNumber(j[1], what), AsNumber(j[2], what)};
}
}  // namespace

ordered_json KeyframeJson(const BakedAsset& a, std::size_t k) {
  const BakedKeyframe& f = a.keyframes[k];
  ordered_json j;
  j["time"] = f.time;
  if (f.animation >= 0) j["animation"] = f.animation;  // absent: the rest pose
  j["camera"] = {{"eye", Vec(f.camera.eye)},
                 {"target", Vec(f.camera.target)},
                 {"up", Vec(f.camera.up)},
                 {"fov_y_deg", f.camera.fov_y_deg}};
  j["ipd"] = f.ipd;
  j["convergence"] = f.convergence;
  j["toon_threshold"] = f.toon_threshold;
  j["bright_color"] = Vec(f.bright_color);
  j["dark_color"] = Vec(f.dark_color);
  j["ratio_range"] = {f.ratio_min, f.ratio_max};
  j["light_initial"] = Vec(f.light_initial);
  j["light"] = Vec(f.light);
  j["aggressiveness"] = f.aggressiveness;
  j["shading_offset"] =
      f.shading_offset.empty() ? ordered_json(nullptr) : ordered_json(ShadingOffsetName(k));
  j["ridge_threshold"] =
      f.ridge_threshold.empty() ? ordered_json(nullptr) : ordered_json(RidgeThresholdName(k));
  // What the bake measured, for `verify` (optional on reading: absent = unknown).
  j["analysis_size"] = {f.analysis_width, f.analysis_height};
  j["segment_depth_threshold"] = f.segment_depth_threshold;
  j["segment_depth_threshold_world"] = f.segment_depth_threshold_world;
  j["segment_min_pixels"] = f.segment_min_pixels;
  j["segment_flat_k"] = f.segment_flat_k;
  j["segment_rule"] = f.segment_rule;
  j["objective"] = f.objective;
  j["solver"] = f.solver;
  j["offsets"] = f.offsets;
  ordered_json ratios = ordered_json::array();
  for (float r : f.segment_ratio) ratios.push_back(static_cast<double>(r));
  j["segment_ratio"] = std::move(ratios);
  if (!f.segment_anchor.empty()) {
    j["segment_pixels"] = f.segment_pixels;
    j["segment_anchor"] = f.segment_anchor;
  }
  return j;
}

namespace {
std::string AsText(const json& j, const std::string& what) {
  if (!j.is_string()) throw FormatError(what + " must be a string, got " + j.dump());
  return j.get<std::string>();
}
}  // namespace

// The analysis record (docs/format.md "Analysis record"): the one reader of the parameters
// `verify` reproduces the analysis with. Every member is optional (absent = unknown, as in
// files written before it existed); a present member of the wrong type is an error.
namespace {
// `segment_pixels` and `segment_anchor` (optional, together): one entry per `segment_ratio`,
// each a count / a pixel index inside `analysis_size` (the counts' sum within it too), checked
// here so that readers may index the analysis image with them.
void ParseSegmentAnchors(const json& j, const std::string& w, BakedKeyframe& f) {
  const json* px = OptionalMember(j, "segment_pixels");
  const json* an = OptionalMember(j, "segment_anchor");
  if (!px && !an) return;
  if (!px || !an) throw FormatError(w + " has segment_pixels or segment_anchor without the other");
  const std::size_t n = f.segment_ratio.size();
  if (!px->is_array() || !an->is_array() || px->size() != n || an->size() != n)
    throw FormatError(w + " segment_pixels and segment_anchor must be arrays of " +
                      std::to_string(n) + " entries (one per segment_ratio)");
  const std::uint64_t area = std::uint64_t(f.analysis_width) * std::uint64_t(f.analysis_height);
  std::uint64_t total = 0;
  for (std::size_t s = 0; s < n; ++s) {
    const std::uint64_t p = AsIndex((*px)[s], w + " segment_pixels");
    const std::uint64_t a = AsIndex((*an)[s], w + " segment_anchor");
    total += p;
    if (p == 0 || p > area || total > area || a >= area)
      throw FormatError(w + " segment " + std::to_string(s) + ": pixels " + std::to_string(p) +
                        " / anchor " + std::to_string(a) + " do not fit the analysis_size " +
                        std::to_string(f.analysis_width) + "x" + std::to_string(f.analysis_height));
    f.segment_pixels.push_back(static_cast<std::int64_t>(p));
    f.segment_anchor.push_back(static_cast<std::int64_t>(a));
  }
}
}  // namespace

void ParseAnalysisRecord(const json& j, const std::string& w, BakedKeyframe& f) {
  if (const json* t = OptionalMember(j, "segment_depth_threshold"))
    f.segment_depth_threshold = AsNumber(*t, w + " segment_depth_threshold");
  if (const json* t = OptionalMember(j, "segment_depth_threshold_world"))
    f.segment_depth_threshold_world = AsNumber(*t, w + " segment_depth_threshold_world");
  if (const json* t = OptionalMember(j, "segment_min_pixels")) {
    const std::uint64_t v = AsIndex(*t, w + " segment_min_pixels");
    if (v > (1ull << 40)) throw FormatError(w + " segment_min_pixels is too large");
    f.segment_min_pixels = static_cast<std::int64_t>(v);
  }
  if (const json* t = OptionalMember(j, "segment_flat_k"))
    f.segment_flat_k = AsNumber(*t, w + " segment_flat_k");
  if (const json* t = OptionalMember(j, "segment_rule")) {
    f.segment_rule = AsText(*t, w + " segment_rule");
    if (!f.segment_rule.empty() && f.segment_rule != "mesh" && f.segment_rule != "depth_only")
      throw FormatError(w + " segment_rule must be \"mesh\" or \"depth_only\", got \"" +
                        f.segment_rule + "\"");
  }
  if (const json* t = OptionalMember(j, "objective")) f.objective = AsText(*t, w + " objective");
  if (const json* t = OptionalMember(j, "solver")) f.solver = AsText(*t, w + " solver");
  if (const json* t = OptionalMember(j, "offsets")) {
    if (!t->is_boolean()) throw FormatError(w + " offsets must be true or false");
    f.offsets = t->get<bool>();
  }
}

void ParseKeyframeJson(const json& j, std::size_t k, BakedKeyframe& f) {
  const std::string w = "keyframe " + std::to_string(k);
  f.time = AsNumber(Member(j, "time", w), w + " time");
  if (const json* an = OptionalMember(j, "animation")) {
    const std::uint64_t i = AsIndex(*an, w + " animation");
    if (i > 1u << 20) throw FormatError(w + " animation index is too large");
    f.animation = static_cast<int>(i);
  }
  const json& cam = Member(j, "camera", w);
  f.camera.eye = ParseVec3(Member(cam, "eye", w + " camera"), w + " camera eye");
  f.camera.target = ParseVec3(Member(cam, "target", w + " camera"), w + " camera target");
  f.camera.up = ParseVec3(Member(cam, "up", w + " camera"), w + " camera up");
  f.camera.fov_y_deg = AsNumber(Member(cam, "fov_y_deg", w + " camera"), w + " fov_y_deg");
  f.ipd = AsNumber(Member(j, "ipd", w), w + " ipd");
  f.convergence = AsNumber(Member(j, "convergence", w), w + " convergence");
  f.toon_threshold = AsNumber(Member(j, "toon_threshold", w), w + " toon_threshold");
  f.bright_color = ParseVec3(Member(j, "bright_color", w), w + " bright_color");
  f.dark_color = ParseVec3(Member(j, "dark_color", w), w + " dark_color");
  const json& r = Member(j, "ratio_range", w);
  if (!r.is_array() || r.size() != 2) throw FormatError(w + " ratio_range must be [lo, hi]");
  f.ratio_min = AsNumber(r[0], w + " ratio_range");
  f.ratio_max = AsNumber(r[1], w + " ratio_range");
  f.light_initial = ParseVec3(Member(j, "light_initial", w), w + " light_initial");
  f.light = ParseVec3(Member(j, "light", w), w + " light");
  f.aggressiveness = AsNumber(Member(j, "aggressiveness", w), w + " aggressiveness");
  if (const json* sz = OptionalMember(j, "analysis_size")) {
    if (!sz->is_array() || sz->size() != 2) throw FormatError(w + " analysis_size must be [w, h]");
    const std::uint64_t aw = AsIndex((*sz)[0], w + " analysis_size");
    const std::uint64_t ah = AsIndex((*sz)[1], w + " analysis_size");
    if (aw > 1u << 16 || ah > 1u << 16) throw FormatError(w + " analysis_size is too large");
    f.analysis_width = static_cast<int>(aw);
    f.analysis_height = static_cast<int>(ah);
  }
  ParseAnalysisRecord(j, w, f);
  if (const json* r = OptionalMember(j, "segment_ratio")) {
    if (!r->is_array()) throw FormatError(w + " segment_ratio must be an array");
    f.segment_ratio.clear();
    for (const json& e : *r)
      f.segment_ratio.push_back(static_cast<float>(AsNumber(e, w + " segment_ratio")));
  }
  ParseSegmentAnchors(j, w, f);
}

std::vector<std::uint32_t> ParseOffsets(const json& j, std::size_t points,
                                        const std::string& what) {
  if (!j.is_array() || j.size() < 2)
    throw FormatError(what + " offsets must be an array of at least 2 integers");
  std::vector<std::uint32_t> o;
  o.reserve(j.size());
  for (const json& e : j) {
    const std::uint64_t v = AsIndex(e, what + " offset");
    if (v > points) throw FormatError(what + " offset " + std::to_string(v) + " > point count");
    if (!o.empty() && v < o.back() + 2)
      throw FormatError(what + " offsets must grow by at least 2 (polylines of >= 2 points)");
    o.push_back(static_cast<std::uint32_t>(v));
  }
  if (o.front() != 0 || o.back() != points)
    throw FormatError(what + " offsets must start at 0 and end at the point count " +
                      std::to_string(points));
  return o;
}

// ---------------------------------------------------------------- Draco

DracoBuild BuildDracoMesh(const BakedAsset& a, const std::vector<AttributeRef>& attrs) {
  DracoBuild b;
  b.mesh = std::make_unique<draco::Mesh>();
  draco::Mesh& m = *b.mesh;
  const std::size_t n = a.vertex_count();
  m.set_num_points(static_cast<draco::PointIndex::ValueType>(n));
  m.SetNumFaces(a.triangles.size());
  for (std::size_t t = 0; t < a.triangles.size(); ++t) {
    draco::Mesh::Face face;
    for (int c = 0; c < 3; ++c) face[c] = draco::PointIndex(a.triangles[t][c]);
    m.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(t)), face);
  }
  for (const AttributeRef& r : attrs) {
    const auto type = r.kind == AttrKind::kPosition ? draco::GeometryAttribute::POSITION
                      : r.kind == AttrKind::kNormal ? draco::GeometryAttribute::NORMAL
                                                    : draco::GeometryAttribute::GENERIC;
    draco::GeometryAttribute ga;
    ga.Init(type, nullptr, static_cast<std::uint8_t>(r.components), draco::DT_FLOAT32, false,
            sizeof(float) * r.components, 0);
    // Identity mapping: point i is vertex i for every attribute, so the encoder permutes all
    // of them together (issue 8: "every per-vertex array goes through the same mapping").
    const int id = m.AddAttribute(ga, true, static_cast<std::uint32_t>(n));
    draco::PointAttribute* pa = m.attribute(id);
    pa->buffer()->Write(0, r.data, n * r.components * sizeof(float));
    auto md = std::make_unique<draco::AttributeMetadata>();
    md->AddEntryString("name", r.name);
    m.AddAttributeMetadata(id, std::move(md));
    b.attribute_ids.push_back(id);
    b.unique_ids.push_back(pa->unique_id());
  }
  return b;
}

int DracoPrediction(const std::string& name, int draco_speed) {
  if (draco_speed >= 8) return draco::PREDICTION_UNDEFINED;  // Draco's own: differences
  // Fields that vary smoothly over the surface: parallelogram prediction. The constrained
  // multi-parallelogram variant (Draco's speed-0 choice) saves 1-3 % on them for 5x the time.
  if (name == kAttrPosition || name == kAttrCurvature || name == kAttrGaussSmooth ||
      name.rfind(kAttrShadingOffsetPrefix, 0) == 0)
    return draco::MESH_PREDICTION_PARALLELOGRAM;
  // Sign-ambiguous fields (a principal direction and the derivative components expressed in
  // its frame flip sign between neighbours) and the piecewise-constant ridge threshold: a
  // parallelogram predicts them worse than the neighbour's value. Normals: the geometric
  // normal predictor saves 4 % of the file for a third of the encode time.
  return draco::PREDICTION_DIFFERENCE;
}

std::vector<std::uint8_t> EncodeDracoMesh(const DracoBuild& b,
                                          const std::vector<AttributeRef>& attrs,
                                          const BakeWriteOptions& o, DracoCounts* counts) {
  draco::ExpertEncoder enc(*b.mesh);
  enc.SetSpeedOptions(o.draco_speed, o.draco_speed);
  enc.SetEncodingMethod(draco::MESH_EDGEBREAKER_ENCODING);
  // One connectivity for all attributes: every attribute maps point i to value i (no seams),
  // so Draco's per-attribute seam tables would only cost time.
  enc.options().SetGlobalBool("split_mesh_on_seams", true);
  if (counts) enc.SetTrackEncodedProperties(true);
  for (std::size_t i = 0; i < attrs.size(); ++i) {
    if (attrs[i].bits > 0) enc.SetAttributeQuantization(b.attribute_ids[i], attrs[i].bits);
    const int scheme = DracoPrediction(attrs[i].name, o.draco_speed);
    if (scheme != draco::PREDICTION_UNDEFINED)
      enc.SetAttributePredictionScheme(b.attribute_ids[i], scheme);
  }
  draco::EncoderBuffer buf;
  const draco::Status s = enc.EncodeToBuffer(&buf);
  if (!s.ok()) throw std::runtime_error("Draco encoder failed: " + s.error_msg_string());
  if (counts) *counts = {enc.num_encoded_points(), enc.num_encoded_faces()};
  return std::vector<std::uint8_t>(buf.data(), buf.data() + buf.size());
}

void DecodedMinMax(const DracoBuild& b, const std::vector<AttributeRef>& attrs, std::size_t i,
                   float* lo, float* hi) {
  const draco::PointAttribute& pa = *b.mesh->attribute(b.attribute_ids[i]);
  const int comps = attrs[i].components;
  const std::size_t n = pa.size();
  std::vector<float> values;
  const float* v = attrs[i].data;
  if (attrs[i].bits > 0) {
    draco::AttributeQuantizationTransform q;
    if (!q.ComputeParameters(pa, attrs[i].bits))
      throw std::runtime_error("Draco quantization parameters of " + attrs[i].name);
    std::vector<draco::PointIndex> ids(n);
    for (std::size_t p = 0; p < n; ++p) ids[p] = draco::PointIndex(static_cast<std::uint32_t>(p));
    const std::unique_ptr<draco::PointAttribute> quantized = q.InitTransformedAttribute(pa, n);
    draco::PointAttribute back;
    back.Init(pa.attribute_type(), static_cast<std::int8_t>(comps), draco::DT_FLOAT32, false, n);
    if (!q.TransformAttribute(pa, ids, quantized.get()) ||
        !q.InverseTransformAttribute(*quantized, &back))
      throw std::runtime_error("Draco quantization of " + attrs[i].name);
    values.resize(n * comps);
    back.buffer()->Read(0, values.data(), values.size() * sizeof(float));
    v = values.data();
  }
  for (int c = 0; c < comps; ++c) {
    lo[c] = std::numeric_limits<float>::infinity();
    hi[c] = -std::numeric_limits<float>::infinity();
  }
  for (std::size_t p = 0; p < n; ++p)
    for (int c = 0; c < comps; ++c) {
      lo[c] = std::min(lo[c], v[p * comps + c]);
      hi[c] = std::max(hi[c], v[p * comps + c]);
    }
}

std::unique_ptr<draco::Mesh> DecodeDracoMesh(const std::uint8_t* data, std::size_t size) {
  draco::DecoderBuffer buf;
  buf.Init(reinterpret_cast<const char*>(data), size);
  auto type = draco::Decoder::GetEncodedGeometryType(&buf);
  if (!type.ok()) throw FormatError("Draco data: " + type.status().error_msg_string());
  if (type.value() != draco::TRIANGULAR_MESH)
    throw FormatError("Draco data is a point cloud, expected a triangle mesh");
  draco::Decoder dec;
  auto r = dec.DecodeMeshFromBuffer(&buf);
  if (!r.ok()) throw FormatError("Draco data: " + r.status().error_msg_string());
  std::unique_ptr<draco::Mesh> m = std::move(r).value();
  if (!m || m->num_faces() == 0 || m->num_points() == 0)
    throw FormatError("Draco data holds no triangles");
  return m;
}

void CopyDracoGeometry(const draco::Mesh& m, BakedAsset& a) {
  const std::uint32_t n = m.num_points();
  a.triangles.resize(m.num_faces());
  for (std::uint32_t f = 0; f < m.num_faces(); ++f) {
    const auto& face = m.face(draco::FaceIndex(f));
    for (int c = 0; c < 3; ++c) {
      if (face[c].value() >= n)
        throw FormatError("Draco face " + std::to_string(f) + " out of range");
      a.triangles[f][c] = face[c].value();
    }
  }
}

void CopyDracoAttribute(const draco::Mesh& m, std::uint32_t uid, const std::string& name,
                        BakedAsset& a) {
  const draco::PointAttribute* pa = m.GetAttributeByUniqueId(uid);
  if (!pa)
    throw FormatError("attribute " + name + ": no Draco attribute with unique id " +
                      std::to_string(uid));
  const std::size_t n = m.num_points();
  float* out = nullptr;
  const int comps = AttributeStorage(a, name, n, &out);
  if (comps == 0) return;  // not ours: ignored (docs/format.md)
  if (pa->num_components() != comps)
    throw FormatError("attribute " + name + " has " + std::to_string(pa->num_components()) +
                      " components in the Draco data, expected " + std::to_string(comps));
  for (std::uint32_t p = 0; p < n; ++p) {
    const draco::AttributeValueIndex avi = pa->mapped_index(draco::PointIndex(p));
    if (avi.value() >= pa->size() || !pa->ConvertValue<float>(avi, static_cast<std::int8_t>(comps),
                                                              out + std::size_t(p) * comps))
      throw FormatError("attribute " + name + ": cannot read the value of point " +
                        std::to_string(p));
  }
}

}  // namespace st::bake_detail
