#include "gltf_test_util.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>

#include "bake/glb_container.h"

namespace st::test {

int GlbBuilder::View(const void* data, std::size_t size) {
  while (bin.size() % 4) bin.push_back(0);
  if (!j.contains("bufferViews")) j["bufferViews"] = nlohmann::ordered_json::array();
  j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}});
  const auto* p = static_cast<const std::uint8_t*>(data);
  bin.insert(bin.end(), p, p + size);
  return static_cast<int>(j["bufferViews"].size()) - 1;
}

int GlbBuilder::Accessor(const void* data, std::size_t size, int component_type, std::size_t count,
                         const char* type, const nlohmann::ordered_json& extra) {
  nlohmann::ordered_json a = {{"bufferView", View(data, size)},
                              {"componentType", component_type},
                              {"count", count},
                              {"type", type}};
  for (auto& [k, v] : extra.items()) a[k] = v;
  if (!j.contains("accessors")) j["accessors"] = nlohmann::ordered_json::array();
  j["accessors"].push_back(std::move(a));
  return static_cast<int>(j["accessors"].size()) - 1;
}

int GlbBuilder::Floats(const std::vector<float>& v, const char* type, bool minmax) {
  const int comps = std::string(type) == "SCALAR" ? 1 : type[3] - '0';
  nlohmann::ordered_json extra = nlohmann::ordered_json::object();
  if (minmax) {
    std::vector<double> lo(comps, 1e30), hi(comps, -1e30);
    for (std::size_t i = 0; i < v.size(); ++i) {
      lo[i % comps] = std::min<double>(lo[i % comps], v[i]);
      hi[i % comps] = std::max<double>(hi[i % comps], v[i]);
    }
    extra["min"] = lo;
    extra["max"] = hi;
  }
  return Accessor(v.data(), v.size() * 4, 5126, v.size() / comps, type, extra);
}

int GlbBuilder::Indices(const std::vector<std::uint32_t>& v) {
  return Accessor(v.data(), v.size() * 4, 5125, v.size(), "SCALAR");
}

std::vector<std::uint8_t> GlbBuilder::Finish() {
  while (bin.size() % 4) bin.push_back(0);
  j["buffers"] = {{{"byteLength", bin.size()}}};
  return *AssembleGlb(j.dump(), bin);
}

void GlbBuilder::Write(const std::filesystem::path& path) {
  const std::vector<std::uint8_t> b = Finish();
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(b.data()), b.size());
}

UvSphere MakeUvSphere(int rings, int segments, float radius) {
  UvSphere s;
  const double pi = 3.14159265358979323846;
  for (int r = 0; r <= rings; ++r)
    for (int k = 0; k <= segments; ++k) {
      const double th = pi * r / rings, ph = 2 * pi * (k % segments) / segments;
      // Exactly equal positions for the seam column and the pole copies.
      const double st = (r == 0 || r == rings) ? 0.0 : std::sin(th);
      const double x = st * std::cos(ph), y = std::cos(th), z = -st * std::sin(ph);
      for (double c : {x, y, z}) {
        s.positions.push_back(static_cast<float>(radius * c));
        s.normals.push_back(static_cast<float>(c));
      }
      s.uvs.push_back(static_cast<float>(double(k) / segments));
      s.uvs.push_back(static_cast<float>(double(r) / rings));
    }
  auto id = [&](int r, int k) { return static_cast<std::uint32_t>(r * (segments + 1) + k); };
  for (int r = 0; r < rings; ++r)
    for (int k = 0; k < segments; ++k) {
      const std::uint32_t a = id(r, k), b = id(r + 1, k), c = id(r + 1, k + 1), d = id(r, k + 1);
      if (r > 0) s.indices.insert(s.indices.end(), {a, b, d});
      if (r < rings - 1) s.indices.insert(s.indices.end(), {d, b, c});
    }
  return s;
}

std::vector<std::uint8_t> SphereSceneGlb(const UvSphere& s,
                                         const std::vector<std::vector<double>>& node_trs) {
  GlbBuilder g;
  const int pos = g.Floats(s.positions, "VEC3", true);
  const int nrm = g.Floats(s.normals, "VEC3");
  const int uv = g.Floats(s.uvs, "VEC2");
  const int idx = g.Indices(s.indices);
  g.j["meshes"] = {{{"name", "sphere"},
                    {"primitives",
                     {{{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
                       {"indices", idx},
                       {"material", 0}}}}}};
  g.j["materials"] = {{{"name", "red"},
                       {"pbrMetallicRoughness", {{"baseColorFactor", {0.8, 0.1, 0.1, 1.0}}}}}};
  g.j["nodes"] = nlohmann::ordered_json::array();
  g.j["scenes"] = {{{"name", "three spheres"}, {"nodes", nlohmann::ordered_json::array()}}};
  for (std::size_t i = 0; i < node_trs.size(); ++i) {
    const auto& t = node_trs[i];  // tx ty tz s
    g.j["nodes"].push_back({{"name", "sphere_" + std::to_string(i)},
                            {"mesh", 0},
                            {"translation", {t[0], t[1], t[2]}},
                            {"scale", {t[3], t[3], t[3]}}});
    g.j["scenes"][0]["nodes"].push_back(i);
  }
  g.j["scene"] = 0;
  return g.Finish();
}

std::filesystem::path AssimpModel(const std::string& rel) {
  const std::filesystem::path p = std::filesystem::path("/usr/share/assimp/models/glTF2") / rel;
  if (std::filesystem::exists(p)) return p;
  const char* ci = std::getenv("CI");
  if (ci && std::string(ci) == "true")
    ADD_FAILURE() << p << " is missing: install assimp-testmodels (scripts/install-deps.sh)";
  return {};
}

}  // namespace st::test
