// The enriched-document writer (write_enriched_gltf.h): the input JSON edited in place,
// buffers relaid into one GLB BIN chunk view by view.
#include "gltf/write_enriched_gltf.h"

#include <draco/mesh/mesh.h>

#include <algorithm>
#include <limits>
#include <set>

#include "bake/baked_detail.h"
#include "bake/glb_container.h"
#include "gltf/tiny_gltf_ns.h"

namespace st {
namespace {

using oj = nlohmann::ordered_json;
using bake_detail::AttributeRef;
using bake_detail::AttrKind;

constexpr int kFloat = 5126;
constexpr int kUint16 = 5123;
constexpr int kUint32 = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

const char* TypeName(int c) {
  static const char* const kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  return c >= 1 && c <= 4 ? kTypes[c] : (c == 9 ? "MAT3" : "MAT4");
}

bool IsJoints(const std::string& name) { return name.rfind("JOINTS_", 0) == 0; }

// A bufferView of the output: its JSON without buffer/byteOffset/byteLength (set at layout)
// and its bytes (a slice of an input buffer, or our own).
struct View {
  oj json;
  std::vector<std::uint8_t> own;
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::size_t align_mod = 0;  // byte offset modulo 16 to keep
};

struct Out {
  oj j;
  std::vector<View> views;

  int AddView(const void* p, std::size_t n, int target) {
    View v;
    v.own.assign(static_cast<const std::uint8_t*>(p), static_cast<const std::uint8_t*>(p) + n);
    v.data = v.own.data();
    v.size = n;
    v.json = oj::object();
    if (target) v.json["target"] = target;
    views.push_back(std::move(v));
    return static_cast<int>(views.size()) - 1;
  }
  int AddAccessor(oj a) {
    if (!j.contains("accessors")) j["accessors"] = oj::array();
    j["accessors"].push_back(std::move(a));
    return static_cast<int>(j["accessors"].size()) - 1;
  }
  int AddFloats(const float* p, std::size_t count, int comps, bool minmax) {
    oj a = {{"bufferView", AddView(p, count * comps * sizeof(float), kArrayBuffer)},
            {"componentType", kFloat},
            {"count", count},
            {"type", TypeName(comps)}};
    if (minmax) MinMax(a, p, count, comps);
    return AddAccessor(std::move(a));
  }
  static void MinMax(oj& a, const float* p, std::size_t count, int comps) {
    std::vector<float> lo(comps, std::numeric_limits<float>::infinity()), hi(comps, -lo[0]);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < comps; ++c) {
        lo[c] = std::min(lo[c], p[i * comps + c]);
        hi[c] = std::max(hi[c], p[i * comps + c]);
      }
    a["min"] = oj::array();
    a["max"] = oj::array();
    for (int c = 0; c < comps; ++c) {
      a["min"].push_back(static_cast<double>(lo[c]));
      a["max"].push_back(static_cast<double>(hi[c]));
    }
  }
};

// Our attributes of one primitive, in its own vertex order.
struct OurAttr {
  std::string name;
  int components = 1;
  int bits = 0;
  std::vector<float> values;
};

std::vector<OurAttr> PrimitiveValues(const std::vector<AttributeRef>& refs,
                                     const ScenePrimitiveRange& r,
                                     const std::vector<std::uint32_t>& rep) {
  std::vector<OurAttr> out;
  for (const AttributeRef& a : refs) {
    if (a.kind != AttrKind::kGeneric) continue;
    OurAttr o{a.name, a.components, a.bits, {}};
    o.values.resize(std::size_t(r.vertex_count) * a.components);
    for (std::uint32_t v = 0; v < r.vertex_count; ++v) {
      const std::uint32_t src = rep[r.first_vertex + v];
      std::copy_n(a.data + std::size_t(src) * a.components, a.components,
                  o.values.data() + std::size_t(v) * a.components);
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::vector<std::uint32_t> FlatIndices(const std::vector<Tri>& t) {
  std::vector<std::uint32_t> idx;
  idx.reserve(t.size() * 3);
  for (const Tri& x : t) idx.insert(idx.end(), x.begin(), x.end());
  return idx;
}

// ---- no Draco: our attributes as float accessors; Draco input decoded to plain accessors.
void WritePlain(Out& out, oj& prim, const GltfPrimitive& gp, const std::vector<OurAttr>& ours,
                std::set<int>& replaced_views) {
  if (gp.draco) {
    replaced_views.insert(prim["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<int>());
    for (const auto& [name, a] : gp.attributes) {
      const int acc = prim["attributes"][name].get<int>();
      oj& aj = out.j["accessors"][acc];
      if (IsJoints(name)) {
        std::vector<std::uint16_t> u(a.values.begin(), a.values.end());
        aj["bufferView"] = out.AddView(u.data(), u.size() * 2, kArrayBuffer);
        aj["componentType"] = kUint16;
      } else {
        aj["bufferView"] = out.AddView(a.values.data(), a.values.size() * 4, kArrayBuffer);
        aj["componentType"] = kFloat;
      }
      aj.erase("byteOffset");
      aj.erase("normalized");
      aj.erase("sparse");
      aj["count"] = gp.vertex_count;
      if (name == "POSITION") Out::MinMax(aj, a.values.data(), gp.vertex_count, 3);
    }
    const std::vector<std::uint32_t> idx = FlatIndices(gp.triangles);
    oj ia = {{"bufferView", out.AddView(idx.data(), idx.size() * 4, kElementArrayBuffer)},
             {"componentType", kUint32},
             {"count", idx.size()},
             {"type", "SCALAR"}};
    if (prim.contains("indices"))
      out.j["accessors"][prim["indices"].get<int>()] = std::move(ia);
    else
      prim["indices"] = out.AddAccessor(std::move(ia));
    prim["mode"] = 4;
    prim["extensions"].erase("KHR_draco_mesh_compression");
    if (prim["extensions"].empty()) prim.erase("extensions");
  }
  for (const OurAttr& o : ours)
    prim["attributes"][o.name] =
        out.AddFloats(o.values.data(), o.values.size() / o.components, o.components, false);
}

draco::GeometryAttribute::Type DracoType(const std::string& name) {
  if (name == "POSITION") return draco::GeometryAttribute::POSITION;
  if (name == "NORMAL") return draco::GeometryAttribute::NORMAL;
  if (name.rfind("TEXCOORD_", 0) == 0) return draco::GeometryAttribute::TEX_COORD;
  if (name.rfind("COLOR_", 0) == 0) return draco::GeometryAttribute::COLOR;
  return draco::GeometryAttribute::GENERIC;
}

// ---- Draco: one KHR_draco_mesh_compression primitive with the original attributes and ours.
Status WriteDraco(Out& out, oj& prim, const GltfPrimitive& gp, const std::vector<OurAttr>& ours,
                  const EnrichedWriteOptions& o, std::set<int>& replaced_accessors,
                  std::set<int>& replaced_views) {
  struct Src {
    std::string name;
    int comps;
    const std::vector<float>* values;
    bool joints;
    int bits;
  };
  std::vector<Src> src;
  for (const auto& [name, a] : gp.attributes) {
    int bits = 0;
    if (!o.bake.lossless) {
      if (name == "POSITION") bits = o.bake.position_bits;
      else if (name == "NORMAL" || name.rfind("TANGENT", 0) == 0) bits = o.bake.normal_bits;
      else if (name.rfind("TEXCOORD_", 0) == 0) bits = o.texcoord_bits;
      else if (name.rfind("COLOR_", 0) == 0) bits = o.color_bits;
    }
    src.push_back({name, a.components, &a.values, IsJoints(name), bits});
  }
  for (const OurAttr& a : ours) src.push_back({a.name, a.components, &a.values, false, a.bits});

  bake_detail::DracoBuild b;
  b.mesh = std::make_unique<draco::Mesh>();
  draco::Mesh& m = *b.mesh;
  const std::size_t n = gp.vertex_count;
  m.set_num_points(static_cast<std::uint32_t>(n));
  m.SetNumFaces(gp.triangles.size());
  for (std::size_t t = 0; t < gp.triangles.size(); ++t) {
    draco::Mesh::Face f;
    for (int c = 0; c < 3; ++c) f[c] = draco::PointIndex(gp.triangles[t][c]);
    m.SetFace(draco::FaceIndex(static_cast<std::uint32_t>(t)), f);
  }
  std::vector<AttributeRef> refs;
  for (const Src& s : src) {
    draco::GeometryAttribute ga;
    const draco::DataType dt = s.joints ? draco::DT_UINT16 : draco::DT_FLOAT32;
    const int size = s.joints ? 2 : 4;
    ga.Init(s.joints ? draco::GeometryAttribute::GENERIC : DracoType(s.name), nullptr,
            static_cast<std::uint8_t>(s.comps), dt, false, size * s.comps, 0);
    const int id = m.AddAttribute(ga, true, static_cast<std::uint32_t>(n));
    draco::PointAttribute* pa = m.attribute(id);
    if (s.joints) {
      std::vector<std::uint16_t> u(s.values->begin(), s.values->end());
      pa->buffer()->Write(0, u.data(), u.size() * 2);
    } else {
      pa->buffer()->Write(0, s.values->data(), s.values->size() * 4);
    }
    b.attribute_ids.push_back(id);
    b.unique_ids.push_back(pa->unique_id());
    AttributeRef r;
    r.name = s.name;
    r.components = s.comps;
    r.bits = s.bits;
    refs.push_back(r);
  }
  std::vector<std::uint8_t> drc;
  std::unique_ptr<draco::Mesh> decoded;
  try {
    // The bake stage's encoder settings (speed, Edgebreaker, quantization): one function.
    drc = bake_detail::EncodeDracoMesh(b, refs, o.bake);
    decoded = bake_detail::DecodeDracoMesh(drc.data(), drc.size());
  } catch (const std::exception& e) {
    return ProcessingError("meshes[" + std::to_string(gp.mesh) + "].primitives[" +
                           std::to_string(gp.index) + "]: Draco encoding failed: " + e.what());
  }
  const std::size_t np = decoded->num_points();
  for (const auto& [name, acc] : prim["attributes"].items()) replaced_accessors.insert(acc.get<int>());
  if (prim.contains("indices")) replaced_accessors.insert(prim["indices"].get<int>());
  if (gp.draco) replaced_views.insert(prim["extensions"]["KHR_draco_mesh_compression"]["bufferView"].get<int>());

  oj ext = {{"bufferView", out.AddView(drc.data(), drc.size(), 0)}, {"attributes", oj::object()}};
  oj attrs = oj::object();
  for (std::size_t i = 0; i < src.size(); ++i) {
    oj acc = {{"componentType", src[i].joints ? kUint16 : kFloat},
              {"count", np},
              {"type", TypeName(src[i].comps)}};
    if (src[i].name == "POSITION") {
      const draco::PointAttribute* pa = decoded->GetAttributeByUniqueId(b.unique_ids[i]);
      std::vector<float> pos(np * 3);
      for (std::uint32_t p = 0; p < np; ++p)
        pa->ConvertValue<float>(pa->mapped_index(draco::PointIndex(p)), 3, &pos[p * 3]);
      Out::MinMax(acc, pos.data(), np, 3);
    }
    attrs[src[i].name] = out.AddAccessor(std::move(acc));
    ext["attributes"][src[i].name] = b.unique_ids[i];
  }
  prim["attributes"] = std::move(attrs);
  prim["indices"] = out.AddAccessor({{"componentType", kUint32},
                                     {"count", std::size_t(decoded->num_faces()) * 3},
                                     {"type", "SCALAR"}});
  prim["mode"] = 4;
  prim["extensions"]["KHR_draco_mesh_compression"] = std::move(ext);
  return Status::Ok();
}

// ---- removal of what only the replaced data used, with references renumbered.

bool ExtensionsAllowGc(const oj& j) {
  static const std::set<std::string> kKnown = {
      "KHR_draco_mesh_compression", "KHR_mesh_quantization", "KHR_texture_transform",
      "KHR_materials_unlit", "KHR_lights_punctual", "KHR_texture_basisu", "EXT_texture_webp",
      "KHR_materials_variants", "EXT_mesh_gpu_instancing"};
  if (!j.contains("extensionsUsed")) return true;
  for (const auto& e : j["extensionsUsed"]) {
    if (!e.is_string()) return false;
    const std::string s = e.get<std::string>();
    if (!kKnown.count(s) && s.rfind("KHR_materials_", 0) != 0) return false;
  }
  return true;
}

template <class F>
void ForEachAccessorRef(oj& j, F&& f) {
  auto ref = [&](oj& parent, const char* key) {
    if (parent.is_object() && parent.contains(key) && parent[key].is_number_integer()) f(parent[key]);
  };
  auto map_refs = [&](oj& m) {
    if (!m.is_object()) return;
    for (auto& [k, v] : m.items())
      if (v.is_number_integer()) f(v);
  };
  if (j.contains("meshes"))
    for (oj& mesh : j["meshes"]) {
      if (!mesh.contains("primitives")) continue;
      for (oj& p : mesh["primitives"]) {
        if (p.contains("attributes")) map_refs(p["attributes"]);
        ref(p, "indices");
        if (p.contains("targets"))
          for (oj& t : p["targets"]) map_refs(t);
      }
    }
  if (j.contains("skins"))
    for (oj& s : j["skins"]) ref(s, "inverseBindMatrices");
  if (j.contains("animations"))
    for (oj& a : j["animations"])
      if (a.contains("samplers"))
        for (oj& s : a["samplers"]) {
          ref(s, "input");
          ref(s, "output");
        }
  if (j.contains("nodes"))
    for (oj& n : j["nodes"])
      if (n.contains("extensions") && n["extensions"].contains("EXT_mesh_gpu_instancing"))
        map_refs(n["extensions"]["EXT_mesh_gpu_instancing"]["attributes"]);
}

template <class F>
void ForEachViewRef(oj& j, F&& f) {
  auto ref = [&](oj& parent, const char* key) {
    if (parent.is_object() && parent.contains(key) && parent[key].is_number_integer()) f(parent[key]);
  };
  if (j.contains("accessors"))
    for (oj& a : j["accessors"]) {
      ref(a, "bufferView");
      if (a.contains("sparse")) {
        ref(a["sparse"]["indices"], "bufferView");
        ref(a["sparse"]["values"], "bufferView");
      }
    }
  if (j.contains("images"))
    for (oj& im : j["images"]) ref(im, "bufferView");
  if (j.contains("meshes"))
    for (oj& mesh : j["meshes"])
      if (mesh.contains("primitives"))
        for (oj& p : mesh["primitives"])
          if (p.contains("extensions") && p["extensions"].contains("KHR_draco_mesh_compression"))
            ref(p["extensions"]["KHR_draco_mesh_compression"], "bufferView");
}

void RemoveReplaced(Out& out, const std::set<int>& replaced_accessors, std::set<int> replaced_views) {
  // Accessors: replaced and no longer referenced.
  const int na = static_cast<int>(out.j["accessors"].size());
  std::vector<int> refs(na, 0);
  ForEachAccessorRef(out.j, [&](oj& r) {
    const int i = r.get<int>();
    if (i >= 0 && i < na) ++refs[i];
  });
  std::vector<int> amap(na, -1);
  oj kept = oj::array();
  for (int i = 0; i < na; ++i) {
    if (refs[i] == 0 && replaced_accessors.count(i)) {
      const oj& a = out.j["accessors"][i];
      if (a.contains("bufferView")) replaced_views.insert(a["bufferView"].get<int>());
      continue;
    }
    amap[i] = static_cast<int>(kept.size());
    kept.push_back(std::move(out.j["accessors"][i]));
  }
  out.j["accessors"] = std::move(kept);
  ForEachAccessorRef(out.j, [&](oj& r) { r = amap[r.get<int>()]; });
  // bufferViews: formerly used by removed accessors or a replaced Draco stream, now unused.
  const int nv = static_cast<int>(out.views.size());
  std::vector<int> vrefs(nv, 0);
  ForEachViewRef(out.j, [&](oj& r) {
    const int i = r.get<int>();
    if (i >= 0 && i < nv) ++vrefs[i];
  });
  std::vector<int> vmap(nv, -1);
  std::vector<View> vkept;
  for (int i = 0; i < nv; ++i) {
    if (vrefs[i] == 0 && replaced_views.count(i)) continue;
    vmap[i] = static_cast<int>(vkept.size());
    vkept.push_back(std::move(out.views[i]));
  }
  out.views = std::move(vkept);
  ForEachViewRef(out.j, [&](oj& r) { r = vmap[r.get<int>()]; });
}

void AddToList(oj& j, const char* key, const std::string& ext) {
  if (!j.contains(key)) j[key] = oj::array();
  for (const auto& e : j[key])
    if (e == ext) return;
  j[key].push_back(ext);
}

bool AnyPrimitiveHas(const oj& j, const char* ext) {
  if (!j.contains("meshes")) return false;
  for (const oj& m : j["meshes"])
    if (m.contains("primitives"))
      for (const oj& p : m["primitives"])
        if (p.contains("extensions") && p["extensions"].contains(ext)) return true;
  return false;
}

void RemoveFromList(oj& j, const char* key, const std::string& ext) {
  if (!j.contains(key)) return;
  oj keep = oj::array();
  for (const auto& e : j[key])
    if (e != ext) keep.push_back(e);
  if (keep.empty())
    j.erase(key);
  else
    j[key] = std::move(keep);
}

std::vector<std::uint32_t> SegmentIndices(const BakedPolylines& p) {
  std::vector<std::uint32_t> idx;
  for (std::size_t i = 0; i + 1 < p.offsets.size(); ++i)
    for (std::uint32_t v = p.offsets[i]; v + 1 < p.offsets[i + 1]; ++v) {
      idx.push_back(v);
      idx.push_back(v + 1);
    }
  return idx;
}

// The keyframe records with their lines (LINES primitives of one added mesh per keyframe).
oj KeyframesJson(Out& out, const BakedAsset& a) {
  oj keyframes = oj::array();
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    oj kj = bake_detail::KeyframeJson(a, k);
    oj lines = {{"mesh", nullptr}};
    oj prims = oj::array();
    for (int kind = 0; kind < 3; ++kind) {
      const BakedPolylines& p = bake_detail::LineKind(a.keyframes[k], kind);
      if (p.empty()) {
        lines[bake_detail::LineKindName(kind)] = nullptr;
        continue;
      }
      const std::vector<std::uint32_t> idx = SegmentIndices(p);
      const int pos = out.AddFloats(p.points[0].data(), p.points.size(), 3, true);
      const int ind = out.AddAccessor(
          {{"bufferView", out.AddView(idx.data(), idx.size() * 4, kElementArrayBuffer)},
           {"componentType", kUint32},
           {"count", idx.size()},
           {"type", "SCALAR"}});
      oj offsets = oj::array();
      for (std::uint32_t v : p.offsets) offsets.push_back(v);
      lines[bake_detail::LineKindName(kind)] = {{"primitive", prims.size()},
                                                {"offsets", std::move(offsets)}};
      prims.push_back({{"attributes", {{"POSITION", pos}}}, {"indices", ind}, {"mode", 1}});
    }
    if (!prims.empty()) {
      if (!out.j.contains("meshes")) out.j["meshes"] = oj::array();
      lines["mesh"] = out.j["meshes"].size();
      out.j["meshes"].push_back({{"name", "stereotoon_keyframe_" + std::to_string(k) + "_lines"},
                                 {"primitives", std::move(prims)}});
    }
    kj["lines"] = std::move(lines);
    keyframes.push_back(std::move(kj));
  }
  return keyframes;
}

}  // namespace

Result<std::vector<std::uint8_t>> EncodeEnrichedGlb(const GltfAsset& asset,
                                                    const std::vector<ScenePrimitiveRange>& ranges,
                                                    const std::vector<std::uint32_t>& rep,
                                                    const BakedAsset& baked,
                                                    const EnrichedWriteOptions& o) {
  if (Status s = ValidateBakedAsset(baked); !s.ok()) return s;
  for (const ScenePrimitiveRange& r : ranges)
    if (std::size_t(r.first_vertex) + r.vertex_count > rep.size())
      return ProcessingError("internal: scene range outside the welded vertex map");
  for (std::uint32_t v : rep)
    if (v >= baked.vertex_count()) return ProcessingError("internal: welded vertex outside the asset");
  Out out;
  out.j = asset.json;
  // Input bufferViews as slices of their buffers (checked: the reader did not need them all).
  const auto& mv = asset.model->bufferViews;
  for (std::size_t i = 0; i < mv.size(); ++i) {
    View v;
    v.json = out.j["bufferViews"][i];
    v.json.erase("buffer");
    v.json.erase("byteOffset");
    v.json.erase("byteLength");
    if (mv[i].buffer < 0 || mv[i].buffer >= static_cast<int>(asset.buffers.size()) ||
        mv[i].byteOffset > asset.buffers[mv[i].buffer].size() ||
        mv[i].byteLength > asset.buffers[mv[i].buffer].size() - mv[i].byteOffset)
      return InvalidInput(asset.name + ": bufferViews[" + std::to_string(i) +
                          "] lies outside its buffer: the file is truncated");
    v.data = asset.buffers[mv[i].buffer].data() + mv[i].byteOffset;
    v.size = mv[i].byteLength;
    v.align_mod = mv[i].byteOffset % 16;
    out.views.push_back(std::move(v));
  }
  // Images stored by URI move into the BIN chunk, bytes unchanged.
  if (out.j.contains("images"))
    for (std::size_t i = 0; i < out.j["images"].size(); ++i) {
      oj& im = out.j["images"][i];
      if (!im.contains("uri")) continue;
      im.erase("uri");
      im["mimeType"] = asset.image_mime[i];
      im["bufferView"] = out.AddView(asset.images[i].data(), asset.images[i].size(), 0);
    }

  const std::vector<AttributeRef> refs = bake_detail::ListAttributes(baked, o.bake);
  std::set<int> replaced_accessors, replaced_views;
  bool any_draco = false;
  oj prim_records = oj::array();
  for (std::size_t mi = 0; mi < asset.meshes.size(); ++mi)
    for (std::size_t pi = 0; pi < asset.meshes[mi].size(); ++pi) {
      const GltfPrimitive& gp = asset.meshes[mi][pi];
      const ScenePrimitiveRange* r = PrimaryRange(ranges, int(mi), int(pi));
      if (!gp.analysed || !r) continue;
      oj& prim = out.j["meshes"][mi]["primitives"][pi];
      const std::vector<OurAttr> ours = PrimitiveValues(refs, *r, rep);
      if (o.bake.draco && gp.targets.empty()) {
        if (Status s = WriteDraco(out, prim, gp, ours, o, replaced_accessors, replaced_views);
            !s.ok())
          return s;
        any_draco = true;
      } else {
        WritePlain(out, prim, gp, ours, replaced_views);
      }
      prim_records.push_back({{"mesh", mi},
                              {"primitive", pi},
                              {"node", asset.instances[r->instance].node},
                              {"draco", o.bake.draco && gp.targets.empty()}});
    }

  // Keyframes in the default scene's extras (the document's when it has no scene).
  oj record = {{"format_version", baked.format_version},
               {"tool_version", baked.tool_version},
               {"primitives", std::move(prim_records)}};
  oj q = oj::object();
  for (const AttributeRef& a : refs)
    if (a.kind == AttrKind::kGeneric) q[a.name] = a.bits;
  record["quantization_bits"] = std::move(q);
  record["keyframes"] = KeyframesJson(out, baked);
  oj* holder = asset.scene >= 0 ? &out.j["scenes"][asset.scene] : &out.j;
  if (!holder->contains("extras") || !(*holder)["extras"].is_object()) {
    if (holder->contains("extras"))
      return InvalidInput(asset.name + ": the scene's extras is not an object: our keyframes "
                          "cannot be added there; make it an object or remove it");
    (*holder)["extras"] = oj::object();
  }
  (*holder)["extras"]["stereotoon"] = std::move(record);

  if (any_draco) {
    AddToList(out.j, "extensionsUsed", "KHR_draco_mesh_compression");
    AddToList(out.j, "extensionsRequired", "KHR_draco_mesh_compression");
  }
  if ((!replaced_accessors.empty() || !replaced_views.empty()) && ExtensionsAllowGc(out.j))
    RemoveReplaced(out, replaced_accessors, replaced_views);
  if (!AnyPrimitiveHas(out.j, "KHR_draco_mesh_compression")) {
    RemoveFromList(out.j, "extensionsUsed", "KHR_draco_mesh_compression");
    RemoveFromList(out.j, "extensionsRequired", "KHR_draco_mesh_compression");
  }

  // Layout: every view at a 16-aligned position plus its old offset modulo 16.
  std::vector<std::uint8_t> bin;
  oj views = oj::array();
  for (View& v : out.views) {
    std::size_t off = (bin.size() + 15) / 16 * 16 + v.align_mod;
    bin.resize(off, 0);
    bin.insert(bin.end(), v.data, v.data + v.size);
    oj vj = {{"buffer", 0}, {"byteOffset", off}, {"byteLength", v.size}};
    for (auto& [k, val] : v.json.items()) vj[k] = val;
    views.push_back(std::move(vj));
  }
  while (bin.size() % 4) bin.push_back(0);
  out.j["bufferViews"] = std::move(views);
  oj buffer = {{"byteLength", bin.size()}};
  if (out.j.contains("buffers") && !out.j["buffers"].empty()) {
    const oj& b0 = out.j["buffers"][0];
    for (const char* k : {"name", "extras"})
      if (b0.contains(k)) buffer[k] = b0[k];
  }
  out.j["buffers"] = oj::array({std::move(buffer)});
  return AssembleGlb(out.j.dump(), bin);
}

}  // namespace st
