#include "gltf/read_enriched_gltf.h"

#include <cstring>

#include "bake/baked_detail.h"
#include "bake/read_baked.h"
#include "core/atomic_file.h"
#include "gltf/decode_gltf_accessor.h"
#include "gltf/gltf_albedo.h"
#include "gltf/gltf_scene_mesh.h"
#include "gltf/read_gltf.h"
#include "gltf/tiny_gltf_ns.h"

namespace st {

void ComputeAreaWeightedNormals(const Mesh& m, std::vector<Eigen::Vector3f>& out) {
  std::vector<Eigen::Vector3d> n(m.vertex_count(), Eigen::Vector3d::Zero());
  for (const Tri& t : m.triangles) {
    const Eigen::Vector3d f =
        (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
    for (std::uint32_t v : t) n[v] += f;
  }
  out.resize(n.size());
  for (std::size_t i = 0; i < n.size(); ++i) {
    const double len = n[i].norm();
    out[i] = len > 0 ? Eigen::Vector3f((n[i] / len).cast<float>()) : Eigen::Vector3f::UnitZ();
  }
}

namespace {

using nlohmann::ordered_json;
using bake_detail::FormatError;

const ordered_json* Record(const ordered_json& j, int scene) {
  const ordered_json* holder = &j;
  if (scene >= 0 && j.contains("scenes") && j["scenes"].is_array() &&
      static_cast<std::size_t>(scene) < j["scenes"].size())
    holder = &j["scenes"][scene];
  if (!holder->is_object() || !holder->contains("extras")) return nullptr;
  const ordered_json& e = (*holder)["extras"];
  if (!e.is_object() || !e.contains("stereotoon") || !e["stereotoon"].is_object()) return nullptr;
  const ordered_json& r = e["stereotoon"];
  return r.contains("primitives") && r.contains("keyframes") ? &r : nullptr;
}


BakedAsset Assemble(const GltfAsset& g, const ordered_json& rec, const ReadOptions& limits,
                    SurfaceAlbedo* albedo) {
  Result<SceneMesh> sm = BuildSceneMesh(g, limits);
  if (!sm.ok()) throw FormatError(sm.status().message());
  if (albedo != nullptr) {
    Result<SurfaceAlbedo> al = BuildSceneAlbedo(g, sm->ranges, sm->mesh.triangles);
    if (!al.ok()) throw FormatError(al.status().message());
    *albedo = std::move(*al);
  }
  const Mesh& m = sm->mesh;
  const std::size_t n = m.vertex_count();
  BakedAsset a;
  const nlohmann::json r = nlohmann::json::parse(rec.dump());
  const nlohmann::json& ks = bake_detail::Member(r, "keyframes", "extras.stereotoon");
  if (!ks.is_array() || ks.empty()) throw FormatError("extras.stereotoon.keyframes must be a non-empty array");
  a.keyframes.resize(ks.size());
  for (std::size_t k = 0; k < ks.size(); ++k) bake_detail::ParseKeyframeJson(ks[k], k, a.keyframes[k]);
  a.positions.resize(n);
  for (std::size_t i = 0; i < n; ++i) a.positions[i] = m.positions[i].cast<float>();
  if (m.has_normals()) {
    a.normals.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& v = m.normals[i];
      a.normals[i] = v.norm() > 0 ? Eigen::Vector3f(v.normalized().cast<float>()) : Eigen::Vector3f::UnitZ();
    }
  } else {
    ComputeAreaWeightedNormals(m, a.normals);
  }
  a.triangles = m.triangles;
  // Our attributes, range by range (allocated once for all vertices). POSITION and NORMAL
  // are the scene mesh's above (placed by their nodes), not the primitives' local values.
  std::vector<std::string> names;
  for (const ScenePrimitiveRange& rg : sm->ranges)
    for (const auto& [name, attr] : g.meshes[rg.mesh][rg.primitive].attributes) {
      if (name == kAttrPosition || name == kAttrNormal) continue;
      float* probe = nullptr;
      BakedAsset shape;
      shape.keyframes.resize(a.keyframes.size());
      if (bake_detail::AttributeStorage(shape, name, 0, &probe) == 0) continue;
      if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
    }
  for (const std::string& name : names) {
    float* out = nullptr;
    const int comps = bake_detail::AttributeStorage(a, name, n, &out);
    for (const ScenePrimitiveRange& rg : sm->ranges) {
      const auto& attrs = g.meshes[rg.mesh][rg.primitive].attributes;
      auto it = attrs.find(name);
      if (it == attrs.end()) throw FormatError("meshes[" + std::to_string(rg.mesh) + "].primitives[" +
                                               std::to_string(rg.primitive) + "] has no " + name);
      if (it->second.components != comps)
        throw FormatError(name + " has " + std::to_string(it->second.components) +
                          " components, expected " + std::to_string(comps));
      std::memcpy(out + std::size_t(rg.first_vertex) * comps, it->second.values.data(),
                  it->second.values.size() * sizeof(float));
    }
  }
  // Lines: the LINES primitives of each keyframe's lines mesh.
  for (std::size_t k = 0; k < ks.size(); ++k) {
    const std::string w = "keyframe " + std::to_string(k) + " lines";
    const nlohmann::json& lines = bake_detail::Member(ks[k], "lines", "keyframe " + std::to_string(k));
    const nlohmann::json* lm = bake_detail::OptionalMember(lines, "mesh");
    for (int kind = 0; kind < 3; ++kind) {
      const nlohmann::json* lk = bake_detail::OptionalMember(lines, bake_detail::LineKindName(kind));
      if (!lk) continue;
      const std::string wk = w + " " + bake_detail::LineKindName(kind);
      if (!lm) throw FormatError(w + " has line records but no mesh");
      const std::uint64_t mi = bake_detail::AsIndex(*lm, w + " mesh");
      const std::uint64_t pi = bake_detail::AsIndex(bake_detail::Member(*lk, "primitive", wk), wk);
      if (mi >= g.model->meshes.size() || pi >= g.model->meshes[mi].primitives.size())
        throw FormatError(wk + ": primitive missing");
      const auto& attrs = g.model->meshes[mi].primitives[pi].attributes;
      auto pos = attrs.find("POSITION");
      if (pos == attrs.end()) throw FormatError(wk + ": no POSITION");
      Result<GltfAttribute> f = DecodeGltfAccessor(*g.model, pos->second, wk, limits.max_vertices);
      if (!f.ok()) throw FormatError(f.status().message());
      if (f->components != 3) throw FormatError(wk + ": POSITION must be VEC3");
      BakedPolylines& p = bake_detail::LineKind(a.keyframes[k], kind);
      p.points.resize(f->values.size() / 3);
      for (std::size_t i = 0; i < p.points.size(); ++i)
        p.points[i] = Eigen::Vector3f(f->values[3 * i], f->values[3 * i + 1], f->values[3 * i + 2]);
      p.offsets = bake_detail::ParseOffsets(bake_detail::Member(*lk, "offsets", wk), p.points.size(), wk);
    }
  }
  return a;
}

}  // namespace

bool LooksLikeEnrichedGltf(std::string_view bytes) {
  if (!LooksLikeGltfDocument(bytes)) return false;
  // Cheap: the JSON is parsed again by the reader; here only the record's presence matters.
  bool binary = bytes.size() >= 4 && bytes.substr(0, 4) == "glTF";
  std::string_view text = bytes;
  if (binary) {
    std::uint32_t len;
    std::memcpy(&len, bytes.data() + 12, 4);
    text = bytes.substr(20, len);
  }
  const ordered_json j = ordered_json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return false;
  const int scene = j.contains("scene") && j["scene"].is_number_integer() ? j["scene"].get<int>() : 0;
  return Record(j, scene) != nullptr || Record(j, -1) != nullptr;
}

Result<BakedAsset> ReadEnrichedGltf(std::string_view bytes, const std::string& name,
                                    const std::filesystem::path& base_dir,
                                    const ReadOptions& limits, SurfaceAlbedo* albedo) {
  Result<GltfAsset> g = ReadGltf(bytes, name, base_dir, limits);
  if (!g.ok()) return g.status();
  const ordered_json* rec = Record(g->json, g->scene);
  if (!rec) rec = Record(g->json, -1);
  if (!rec)
    return InvalidInput(name + ": no extras.stereotoon record in the default scene: not an "
                        "output of stereotoon bake (bake it first)");
  try {
    BakedAsset a = Assemble(*g, *rec, limits, albedo);
    if (Status s = ValidateBakedAsset(a); !s.ok()) return InvalidInput(name + ": " + s.message());
    return a;
  } catch (const std::exception& e) {
    return InvalidInput(name + ": " + e.what());
  }
}

Result<BakedAsset> ReadAnyBakedFile(const std::filesystem::path& path, const ReadOptions& limits,
                                    SurfaceAlbedo* albedo) {
  if (albedo != nullptr) *albedo = {};
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  if (LooksLikeEnrichedGltf(*bytes))
    return ReadEnrichedGltf(*bytes, path.string(), path.parent_path(), limits, albedo);
  return ReadBaked(*bytes, path.string(), nullptr, limits);
}

}  // namespace st
