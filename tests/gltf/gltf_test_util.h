#pragma once
// Test helpers for the glTF stage: a small .glb builder and a UV sphere laid out the way
// exporters write one (seam column and pole vertices duplicated, so copies differ in UV only).

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace st::test {

struct GlbBuilder {
  nlohmann::ordered_json j = {{"asset", {{"version", "2.0"}, {"generator", "stereotoon tests"}}}};
  std::vector<std::uint8_t> bin;

  int View(const void* data, std::size_t size);
  // An accessor over a new view holding `data`; `extra` is merged into its JSON.
  int Accessor(const void* data, std::size_t size, int component_type, std::size_t count,
               const char* type, const nlohmann::ordered_json& extra = nlohmann::ordered_json::object());
  int Floats(const std::vector<float>& v, const char* type, bool minmax = false);
  int Indices(const std::vector<std::uint32_t>& v);
  std::vector<std::uint8_t> Finish();
  void Write(const std::filesystem::path& path);
};

struct UvSphere {
  std::vector<float> positions, normals, uvs;
  std::vector<std::uint32_t> indices;
  std::size_t vertex_count() const { return positions.size() / 3; }
};
// rings >= 2 latitude bands, segments >= 3; (segments + 1) × (rings + 1) vertices.
UvSphere MakeUvSphere(int rings, int segments, float radius);

// A .glb with the sphere as mesh 0 (POSITION, NORMAL, TEXCOORD_0, indices), a material, and
// one node per translation/scale pair (instances of mesh 0) in scene 0.
std::vector<std::uint8_t> SphereSceneGlb(const UvSphere& s,
                                         const std::vector<std::vector<double>>& node_trs);

// /usr/share/assimp/models/glTF2/<rel>, or empty (test skipped, unless CI=true: then a failure).
std::filesystem::path AssimpModel(const std::string& rel);

}  // namespace st::test
