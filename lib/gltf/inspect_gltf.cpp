#include "gltf/inspect_gltf.h"

namespace st {
namespace {

using oj = nlohmann::ordered_json;

std::size_t Count(const oj& j, const char* key) {
  auto it = j.find(key);
  return it != j.end() && it->is_array() ? it->size() : 0;
}

const char* ModeName(GltfMode m) {
  static const char* const kNames[] = {"points", "lines", "line_loop", "line_strip",
                                       "triangles", "triangle_strip", "triangle_fan"};
  return kNames[static_cast<int>(m)];
}

oj Names(const oj& j, const char* key) {
  oj out = oj::array();
  auto it = j.find(key);
  if (it == j.end() || !it->is_array()) return out;
  for (const oj& e : *it)
    out.push_back(e.is_object() && e.contains("name") ? e["name"] : oj(nullptr));
  return out;
}

oj StatsJson(const MeshStats& s) {
  return {{"vertices", s.vertices},
          {"vertices_used", s.vertices_used},
          {"triangles", s.triangles},
          {"components", s.components},
          {"boundary_edges", s.boundary_edges},
          {"boundary_loops", s.boundary_loops},
          {"nonmanifold_edges", s.nonmanifold_edges},
          {"closed", s.closed},
          {"genus", s.genus ? oj(*s.genus) : oj(nullptr)},
          {"bbox",
           {{s.bbox.min.x(), s.bbox.min.y(), s.bbox.min.z()},
            {s.bbox.max.x(), s.bbox.max.y(), s.bbox.max.z()}}}};
}

}  // namespace

oj InspectGltf(const LoadedInput& in) {
  const GltfAsset& a = *in.gltf;
  const oj& j = a.json;
  oj r;
  r["format"] = a.binary ? "glb" : "gltf";
  r["generator"] = j.contains("asset") && j["asset"].contains("generator") ? j["asset"]["generator"]
                                                                             : oj(nullptr);
  r["extensions_used"] = j.contains("extensionsUsed") ? j["extensionsUsed"] : oj::array();
  r["extensions_required"] = j.contains("extensionsRequired") ? j["extensionsRequired"] : oj::array();
  r["scenes"] = Count(j, "scenes");
  r["scene"] = a.scene >= 0 ? oj(a.scene) : oj(nullptr);
  r["nodes"] = Count(j, "nodes");
  r["meshes"] = Count(j, "meshes");
  r["materials"] = Names(j, "materials");
  r["textures"] = Count(j, "textures");
  r["images"] = oj::array();
  for (std::size_t i = 0; i < a.images.size(); ++i)
    r["images"].push_back({{"mime_type", a.image_mime[i]}, {"bytes", a.images[i].size()}});
  r["samplers"] = Count(j, "samplers");
  r["skins"] = Names(j, "skins");
  r["animations"] = Names(j, "animations");
  r["cameras"] = Count(j, "cameras");
  oj prims = oj::array();
  std::size_t analysed = 0;
  for (const auto& mesh : a.meshes)
    for (const GltfPrimitive& p : mesh) {
      oj attrs = oj::array();
      for (const auto& [name, at] : p.attributes) attrs.push_back(name);
      std::size_t inst = 0;
      for (const ScenePrimitiveRange& rg : in.ranges)
        if (rg.mesh == p.mesh && rg.primitive == p.index) ++inst;
      prims.push_back({{"mesh", p.mesh},
                       {"primitive", p.index},
                       {"mode", ModeName(p.mode)},
                       {"material", p.material >= 0 ? oj(p.material) : oj(nullptr)},
                       {"draco", p.draco},
                       {"vertices", p.vertex_count},
                       {"triangles", p.triangles.size()},
                       {"attributes", std::move(attrs)},
                       {"morph_targets", p.targets.size()},
                       {"instances", inst},
                       {"analysed", p.analysed && inst > 0}});
      if (p.analysed && inst > 0) ++analysed;
    }
  r["primitives"] = std::move(prims);
  r["analysed_primitives"] = analysed;
  r["instances"] = oj::array();
  for (const GltfInstance& i : a.instances)
    r["instances"].push_back({{"node", i.node},
                              {"name", a.nodes[i.node].name},
                              {"mesh", i.mesh}});
  r["referenced_files"] = oj::array();
  for (const auto& f : a.referenced_files) r["referenced_files"].push_back(f.filename().string());
  r["scene_mesh"] = StatsJson(in.loaded.input_stats);
  oj welded = StatsJson(in.loaded.welded_stats);
  welded["groups_welded"] = in.loaded.weld.groups_welded;
  welded["copies_joined"] = in.loaded.weld.copies_joined;
  r["welded"] = std::move(welded);
  r["notes"] = in.loaded.read_info.notes;
  return r;
}

}  // namespace st
