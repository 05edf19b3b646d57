// `bake` of glTF input end to end (issue 21): the enriched document keeps the input, carries
// our attributes equal across seams, no border lines on seams; skins and morphs pass through;
// bad files exit 2 with nothing written.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <map>

#include "gltf/decode_gltf_accessor.h"
#include "gltf/read_gltf.h"
#include "gltf/tiny_gltf_ns.h"
#include "image/png_io.h"
#include "gltf_test_util.h"
#include "support/test_util.h"

namespace st {
namespace {

namespace fs = std::filesystem;
using oj = nlohmann::ordered_json;

fs::path Textured(const std::string& name) {
  return fs::path(STEREOTOON_SOURCE_DIR) / "../shared/assets/textured" / name;
}

// Fast analysis settings: the checks here are about the document, not the analysis quality.
std::vector<std::string> Bake(const fs::path& in, const fs::path& out, bool draco) {
  std::vector<std::string> a = {"bake", in.string(), "-o", out.string(), "--size", "192x192",
                                "--objective", "ratio", "-q"};
  if (!draco) a.push_back("--no-draco");
  return a;
}

// Every JSON element of `in` is in `out` unchanged, apart from what docs/gltf.md "Output" lists.
void ExpectKept(const oj& in, const oj& out, bool draco) {
  for (const auto& [key, value] : in.items()) {
    if (key == "buffers" || key == "bufferViews" || key == "accessors" || key == "meshes" ||
        key == "scenes" || key == "images" || key == "extensionsUsed" || key == "extensionsRequired")
      continue;
    if (draco && (key == "skins" || key == "animations")) continue;  // accessors renumbered
    EXPECT_EQ(out[key], value) << key;
  }
  // Draco: accessors only the replaced data used are removed, so references to the others are
  // renumbered (docs/gltf.md "Output"); everything else in skins and animations is kept.
  if (draco) {
    auto strip = [](oj j) {
      for (auto& s : j) {
        s.erase("inverseBindMatrices");
        if (s.contains("samplers"))
          for (auto& x : s["samplers"]) {
            x.erase("input");
            x.erase("output");
          }
      }
      return j;
    };
    for (const char* key : {"skins", "animations"})
      if (in.contains(key)) {
        EXPECT_EQ(strip(out[key]), strip(in[key])) << key;
      }
  }
  if (in.contains("images")) {
    for (std::size_t i = 0; i < in["images"].size(); ++i)
      for (const auto& [k, v] : in["images"][i].items()) {
        if (k != "uri" && k != "bufferView") {
          EXPECT_EQ(out["images"][i][k], v) << "images " << k;
        }
      }
  }
  for (std::size_t m = 0; m < in["meshes"].size(); ++m) {
    for (const auto& [k, v] : in["meshes"][m].items()) {
      if (k != "primitives") {
        EXPECT_EQ(out["meshes"][m][k], v);
      }
    }
    for (std::size_t p = 0; p < in["meshes"][m]["primitives"].size(); ++p) {
      const oj& ip = in["meshes"][m]["primitives"][p];
      const oj& op = out["meshes"][m]["primitives"][p];
      for (const auto& [k, v] : ip.items()) {
        if (k != "attributes" && k != "indices" && k != "mode" && k != "extensions") {
          EXPECT_EQ(op[k], v) << "primitive " << k;
        }
      }
      for (const auto& [name, acc] : ip["attributes"].items()) {
        ASSERT_TRUE(op["attributes"].contains(name)) << name;
        if (!draco) {
          EXPECT_EQ(op["attributes"][name], acc) << name;
        }
      }
    }
  }
  for (std::size_t s = 0; s < in["scenes"].size(); ++s) {
    oj o = out["scenes"][s];
    o["extras"].erase("stereotoon");
    if (!in["scenes"][s].contains("extras") && o["extras"].empty()) o.erase("extras");
    EXPECT_EQ(o, in["scenes"][s]);
  }
  if (in.contains("extensionsUsed")) {
    for (const auto& e : in["extensionsUsed"])
      EXPECT_NE(std::find(out["extensionsUsed"].begin(), out["extensionsUsed"].end(), e),
                out["extensionsUsed"].end());
  }
  if (!draco) {
    for (std::size_t a = 0; a < in["accessors"].size(); ++a)
      EXPECT_EQ(out["accessors"][a], in["accessors"][a]) << "accessors " << a;
  }
}

// Our attributes are equal on every pair of vertices that share a position.
void ExpectEqualAcrossSeams(const GltfPrimitive& p) {
  const std::vector<float>& pos = p.attributes.at("POSITION").values;
  std::map<std::array<float, 3>, std::uint32_t> first;
  std::size_t pairs = 0;
  for (const char* name : {"_CURVATURE", "_PRINCIPAL_DIR", "_GAUSS_SMOOTH", "_SHADING_OFFSET_0",
                           "_RIDGE_THRESHOLD_0"}) {
    ASSERT_TRUE(p.attributes.count(name)) << name;
    const GltfAttribute& a = p.attributes.at(name);
    first.clear();
    for (std::uint32_t v = 0; v < p.vertex_count; ++v) {
      const std::array<float, 3> key = {pos[3 * v], pos[3 * v + 1], pos[3 * v + 2]};
      auto [it, inserted] = first.emplace(key, v);
      if (inserted) continue;
      ++pairs;
      for (int c = 0; c < a.components; ++c)
        ASSERT_EQ(a.values[it->second * a.components + c], a.values[v * a.components + c])
            << name << " differs between copies " << it->second << " and " << v;
    }
  }
  EXPECT_GT(pairs, 0u) << "no seam copies: the test would prove nothing";
}

class GltfBake : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = test::MakeTempDir("gltf_bake"); }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(GltfBake, TexturedSpotComesBackEnrichedWithEverythingKept) {
  const fs::path in = Textured("spot_textured.glb");
  Result<GltfAsset> src = ReadGltfFile(in);
  ASSERT_TRUE(src.ok()) << src.status().message();
  for (bool draco : {true, false}) {
    const fs::path out = dir_ / (draco ? "spot_draco.glb" : "spot_plain.glb");
    auto r = test::RunCli(Bake(in, out, draco));
    ASSERT_EQ(r.code, 0) << r.err;
    Result<GltfAsset> res = ReadGltfFile(out);
    ASSERT_TRUE(res.ok()) << res.status().message();
    ExpectKept(src->json, res->json, draco);
    ASSERT_EQ(res->images.size(), src->images.size());
    for (std::size_t i = 0; i < src->images.size(); ++i) EXPECT_TRUE(res->images[i] == src->images[i]);
    const GltfPrimitive& p = res->meshes[0][0];
    EXPECT_EQ(p.draco, draco);
    ExpectEqualAcrossSeams(p);
    const oj& rec = res->json["scenes"][0]["extras"]["stereotoon"];
    ASSERT_EQ(rec["keyframes"].size(), 1u);
    EXPECT_TRUE(rec["keyframes"][0]["lines"]["borders"].is_null()) << "border lines on a closed Spot";
    // Same as the input: the Spot is one closed surface once welded.
    auto ins = test::RunCli({"inspect", out.string(), "--json"});
    ASSERT_EQ(ins.code, 0) << ins.err;
    const auto j = nlohmann::json::parse(ins.out);
    EXPECT_EQ(j["welded"]["components"], 1);
    EXPECT_EQ(j["welded"]["boundary_edges"], 0);
  }
}

TEST_F(GltfBake, SpotUvObjHasNoBorderLines) {
  const fs::path out = dir_ / "spot_uv.glb";
  auto r = test::RunCli(Bake(Textured("spot_uv.obj"), out, false));
  ASSERT_EQ(r.code, 0) << r.err;
  auto ins = test::RunCli({"inspect", out.string(), "--json"});
  ASSERT_EQ(ins.code, 0) << ins.err;
  const auto j = nlohmann::json::parse(ins.out);
  // vt + mtllib + map_Kd: the output is the OBJ as a textured glTF, enriched.
  ASSERT_TRUE(j.contains("stereotoon")) << ins.out;
  for (const auto& k : j["stereotoon"]["keyframes"])
    EXPECT_EQ(k["lines"]["borders"]["segments"], 0) << j.dump();
  EXPECT_EQ(j["welded"]["components"], 1);
  EXPECT_EQ(j["welded"]["boundary_edges"], 0);
  Result<GltfAsset> res = ReadGltfFile(out);
  ASSERT_TRUE(res.ok()) << res.status().message();
  ASSERT_EQ(res->images.size(), 1u);
  EXPECT_TRUE(res->images[0] == std::vector<std::uint8_t>(
                                    [] {
                                      const std::string b = test::ReadAll(Textured("spot_texture.png"));
                                      return std::vector<std::uint8_t>(b.begin(), b.end());
                                    }()));
  const GltfPrimitive& p = res->meshes[0][0];
  ASSERT_TRUE(p.attributes.count("TEXCOORD_0"));
  EXPECT_EQ(res->json["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
  ExpectEqualAcrossSeams(p);
}

TEST_F(GltfBake, OneMeshInstancedByThreeNodes) {
  const test::UvSphere s = test::MakeUvSphere(16, 24, 0.5f);
  const fs::path in = dir_ / "three.glb", out = dir_ / "three_out.glb";
  std::ofstream(in, std::ios::binary) << [&] {
    auto b = test::SphereSceneGlb(s, {{-1.5, 0, 0, 1}, {0, 0, 0, 1}, {1.5, 0, 0, 1}});
    return std::string(b.begin(), b.end());
  }();
  auto r = test::RunCli(Bake(in, out, true));
  ASSERT_EQ(r.code, 0) << r.err;
  Result<GltfAsset> src = ReadGltfFile(in), res = ReadGltfFile(out);
  ASSERT_TRUE(res.ok()) << res.status().message();
  ExpectKept(src->json, res->json, true);
  EXPECT_EQ(res->instances.size(), 3u);
  const oj& rec = res->json["scenes"][0]["extras"]["stereotoon"];
  ASSERT_EQ(rec["primitives"].size(), 1u);
  EXPECT_EQ(rec["primitives"][0]["node"], 0);  // first instance carries the values
  ExpectEqualAcrossSeams(res->meshes[0][0]);
  // Curvature of the first instance's sphere (radius 0.5): k1, k2 near 2 away from the poles.
  const GltfAttribute& k = res->meshes[0][0].attributes.at("_CURVATURE");
  const std::vector<float>& pos = res->meshes[0][0].attributes.at("POSITION").values;
  int checked = 0;
  for (std::size_t v = 0; v < res->meshes[0][0].vertex_count; ++v) {
    if (std::abs(pos[3 * v + 1]) > 0.3f) continue;
    EXPECT_NEAR(k.values[2 * v], 2.0, 0.2);
    EXPECT_NEAR(k.values[2 * v + 1], 2.0, 0.2);
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

// Skins, animations and morph targets pass through with their data intact.
TEST_F(GltfBake, SkinsAndMorphsPassThrough) {
  for (const char* rel : {"simple_skin/simple_skin.gltf",
                          "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf"}) {
    const fs::path in = test::AssimpModel(rel);
    if (in.empty()) GTEST_SKIP() << "assimp-testmodels not installed";
    const fs::path out = dir_ / "out.glb";
    auto r = test::RunCli(Bake(in, out, true));
    ASSERT_EQ(r.code, 0) << rel << ": " << r.err;
    Result<GltfAsset> src = ReadGltfFile(in), res = ReadGltfFile(out);
    ASSERT_TRUE(src.ok() && res.ok());
    ExpectKept(src->json, res->json, true);
    // The data behind every skin and animation accessor decodes to the same values.
    std::vector<std::pair<int, int>> pairs;  // (input accessor, output accessor)
    for (std::size_t i = 0; i < src->json.value("skins", oj::array()).size(); ++i)
      pairs.emplace_back(src->json["skins"][i]["inverseBindMatrices"].get<int>(),
                         res->json["skins"][i]["inverseBindMatrices"].get<int>());
    for (std::size_t i = 0; i < src->json.value("animations", oj::array()).size(); ++i)
      for (std::size_t k = 0; k < src->json["animations"][i]["samplers"].size(); ++k)
        for (const char* io : {"input", "output"})
          pairs.emplace_back(src->json["animations"][i]["samplers"][k][io].get<int>(),
                             res->json["animations"][i]["samplers"][k][io].get<int>());
    ASSERT_FALSE(pairs.empty()) << rel;
    for (auto [a, b] : pairs) {
      Result<GltfAttribute> x = DecodeGltfAccessor(*src->model, a, "in", 1u << 30);
      Result<GltfAttribute> y = DecodeGltfAccessor(*res->model, b, "out", 1u << 30);
      ASSERT_TRUE(x.ok() && y.ok()) << rel;
      EXPECT_EQ(x->values, y->values) << rel << " accessor " << a;
    }
    // Morph targets: the primitive stays uncompressed and keeps its targets.
    for (std::size_t m = 0; m < src->meshes.size(); ++m)
      for (std::size_t p = 0; p < src->meshes[m].size(); ++p)
        if (!src->meshes[m][p].targets.empty()) {
          EXPECT_FALSE(res->meshes[m][p].draco) << rel;
          EXPECT_EQ(res->meshes[m][p].targets.size(), src->meshes[m][p].targets.size());
        }
  }
}

// Albedo through the CLI (issue 21): BoxTextured (a coloured logo texture on a grey-free
// ground) baked, then rendered by the reference renderer. Without albedo every object pixel
// is one of the two grey tones (r = g = b); with it, the logo's colours show. The Spot's
// texture is a grey-on-cream pattern: its dark patches must be darker than the ground.
TEST_F(GltfBake, RenderShowsTheBaseColourTexture) {
  struct Case {
    fs::path in;
    const char* name;
  } cases[] = {{test::AssimpModel("BoxTextured-glTF-Binary/BoxTextured.glb"), "box"},
               {Textured("spot_textured.glb"), "spot"}};
  for (const Case& c : cases) {
    if (c.in.empty()) {
      std::printf("%s: assimp-testmodels not installed, skipped\n", c.name);
      continue;
    }
    const fs::path out = dir_ / (std::string(c.name) + ".glb");
    auto r = test::RunCli(Bake(c.in, out, true));
    ASSERT_EQ(r.code, 0) << c.name << ": " << r.err;
    const fs::path png = dir_ / (std::string(c.name) + ".png");
    r = test::RunCli({"render", out.string(), "-o", png.string(), "--mode", "left", "--size",
                      "256x256", "--lines", "off"});
    ASSERT_EQ(r.code, 0) << c.name << ": " << r.err;
    Result<Image8> img = ReadPng(png);
    ASSERT_TRUE(img.ok()) << img.status().message();
    std::size_t object = 0, coloured = 0, other = 0;
    for (std::size_t i = 0; i + 2 < img->pixels.size(); i += img->channels) {
      const std::uint8_t* p = &img->pixels[i];
      if (p[0] == 255 && p[1] == 255 && p[2] == 255) continue;  // background or bright white
      ++object;
      coloured += p[0] != p[1] || p[1] != p[2];
      other += !(p[0] == p[1] && p[1] == p[2] && (p[0] == 89 || p[0] == 255));
    }
    std::printf("%s: %zu non-white pixels, %zu coloured, %zu not a toon tone\n", c.name, object,
                coloured, other);
    ASSERT_GT(object, 1000u) << c.name;
    EXPECT_GT(coloured, object / 10) << c.name << ": the texture's colours are not in the render";
    EXPECT_GT(other, object / 2) << c.name;
  }
}

// `ridges` and `segments` take glTF like bake (issue 21): the welded textured Spot gives the
// same raw ridges as the same surface read from its OBJ (one vertex record per position and
// uv there too; welded alike), and a segmentation.
TEST_F(GltfBake, RidgesAndSegmentsTakeGltf) {
  const fs::path glb_csv = dir_ / "glb.csv", obj_csv = dir_ / "obj.csv";
  auto r = test::RunCli({"ridges", Textured("spot_textured.glb").string(), "--eye", "0,0.2,3",
                         "--csv", glb_csv.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  r = test::RunCli({"ridges", Textured("spot_uv.obj").string(), "--eye", "0,0.2,3", "--csv",
                    obj_csv.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  auto lines = [](const fs::path& p) {
    std::ifstream f(p);
    std::size_t n = 0;
    for (std::string l; std::getline(f, l);) ++n;
    return n;
  };
  EXPECT_GT(lines(glb_csv), 10u);
  EXPECT_NEAR(double(lines(glb_csv)), double(lines(obj_csv)), 0.02 * lines(obj_csv));
  r = test::RunCli({"segments", Textured("spot_textured.glb").string(), "--out-dir",
                    (dir_ / "seg").string(), "--size", "128x128"});
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_FALSE(fs::is_empty(dir_ / "seg"));
}

TEST_F(GltfBake, BadFilesExitTwoAndWriteNothing) {
  std::vector<fs::path> bad;
  for (const char* rel : {"BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
                          "IndexOutOfRange/IndexOutOfRange.gltf"})
    if (fs::path p = test::AssimpModel(rel); !p.empty()) bad.push_back(p);
  test::GlbBuilder g;
  const int p = g.Floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3", true);
  g.j["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", p}}}}}}}};
  g.j["extensionsRequired"] = {"KHR_some_future_thing"};
  g.j["extensionsUsed"] = {"KHR_some_future_thing"};
  bad.push_back(dir_ / "future.glb");
  g.Write(bad.back());
  for (const fs::path& in : bad) {
    const fs::path out = dir_ / "never.glb";
    auto r = test::RunCli(Bake(in, out, true));
    EXPECT_EQ(r.code, 2) << in;
    EXPECT_NE(r.err.find(in.string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace st
