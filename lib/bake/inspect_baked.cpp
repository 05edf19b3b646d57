#include "bake/inspect_baked.h"

#include <algorithm>
#include <limits>

#include "bake/baked_detail.h"

namespace st {

using nlohmann::ordered_json;
using namespace bake_detail;

nlohmann::ordered_json InspectBaked(const BakedAsset& a, const BakedFileInfo& info) {
  static const char* const kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
  ordered_json j;
  j["format"] = info.container == BakedContainer::kGlb ? "glb" : "drc";
  j["draco"] = info.draco;
  j["format_version"] = a.format_version;
  j["tool_version"] = a.tool_version;
  j["file_bytes"] = info.file_bytes;
  j["mesh_bytes"] = info.mesh_bytes;
  j["vertices"] = a.vertex_count();
  j["triangles"] = a.triangles.size();
  ordered_json attrs = ordered_json::array();
  BakeWriteOptions lossless;
  lossless.lossless = true;
  for (const AttributeRef& r : ListAttributes(a, lossless)) {
    std::vector<float> lo(r.components, std::numeric_limits<float>::infinity());
    std::vector<float> hi(r.components, -std::numeric_limits<float>::infinity());
    for (std::size_t v = 0; v < a.vertex_count(); ++v)
      for (int c = 0; c < r.components; ++c) {
        lo[c] = std::min(lo[c], r.data[v * r.components + c]);
        hi[c] = std::max(hi[c], r.data[v * r.components + c]);
      }
    ordered_json e;
    e["name"] = r.name;
    e["type"] = kTypes[r.components];
    e["count"] = a.vertex_count();
    e["min"] = ordered_json::array();
    e["max"] = ordered_json::array();
    for (int c = 0; c < r.components; ++c) {
      e["min"].push_back(static_cast<double>(lo[c]));
      e["max"].push_back(static_cast<double>(hi[c]));
    }
    attrs.push_back(std::move(e));
  }
  j["attributes"] = std::move(attrs);
  ordered_json ks = ordered_json::array();
  for (std::size_t k = 0; k < a.keyframes.size(); ++k) {
    ordered_json kj = KeyframeJson(a, k);
    ordered_json lines;
    for (int kind = 0; kind < 3; ++kind) {
      const BakedPolylines& p = LineKind(a.keyframes[k], kind);
      lines[LineKindName(kind)] = {{"polylines", p.polyline_count()},
                                   {"points", p.points.size()},
                                   {"segments", p.empty() ? 0 : p.segment_count()}};
    }
    kj["lines"] = std::move(lines);
    ks.push_back(std::move(kj));
  }
  j["keyframes"] = std::move(ks);
  return j;
}

std::string InspectBakedText(const nlohmann::ordered_json& j, const std::string& name) {
  std::string s = name + "\n";
  s += "  " + j["format"].get<std::string>() +
       (j["draco"].get<bool>() ? ", Draco" : ", uncompressed") + ", format " +
       j["format_version"].dump() + ", written by stereotoon " +
       j["tool_version"].get<std::string>() + ", " + j["file_bytes"].dump() + " bytes\n";
  s += "  vertices " + j["vertices"].dump() + ", triangles " + j["triangles"].dump() + "\n";
  for (const auto& a : j["attributes"])
    s += "  attribute " + a["name"].get<std::string>() + " " + a["type"].get<std::string>() +
         " min " + a["min"].dump() + " max " + a["max"].dump() + "\n";
  for (std::size_t k = 0; k < j["keyframes"].size(); ++k) {
    const auto& f = j["keyframes"][k];
    s += "  keyframe " + std::to_string(k) + ": time " + f["time"].dump() + ", eye " +
         f["camera"]["eye"].dump() + ", light " + f["light"].dump() + ", strokes " +
         f["lines"]["strokes"]["polylines"].dump() + ", contours " +
         f["lines"]["contours"]["polylines"].dump() + ", borders " +
         f["lines"]["borders"]["polylines"].dump() + "\n";
  }
  return s;
}

}  // namespace st
