// The model colour of a glTF scene (issue 21). See gltf_albedo.h.
#include "gltf/gltf_albedo.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "image/jpeg_io.h"
#include "image/png_io.h"

namespace st {
namespace {

using nlohmann::ordered_json;

// The material's base colour: factor, texture (−1: none), its TEXCOORD set and transform.
struct BaseColour {
  Eigen::Vector3f factor = Eigen::Vector3f::Ones();
  int texture = -1;
  int tex_coord = 0;
  Eigen::Matrix<float, 2, 3> transform = Eigen::Matrix<float, 2, 3>::Identity();
};

const ordered_json* Child(const ordered_json& j, const char* key) {
  if (!j.is_object()) return nullptr;
  auto it = j.find(key);
  return it == j.end() ? nullptr : &*it;
}

double Number(const ordered_json* j, double fallback) {
  return j != nullptr && j->is_number() ? j->get<double>() : fallback;
}

Result<BaseColour> ReadBaseColour(const GltfAsset& a, int material) {
  BaseColour b;
  if (material < 0) return b;
  const std::string where = a.name + ": materials[" + std::to_string(material) + "]";
  const ordered_json* mats = Child(a.json, "materials");
  if (!mats || !mats->is_array() || static_cast<std::size_t>(material) >= mats->size())
    return InvalidInput(where + " does not exist: the file is corrupt; re-export it");
  const ordered_json* pbr = Child((*mats)[material], "pbrMetallicRoughness");
  if (!pbr) return b;
  if (const ordered_json* f = Child(*pbr, "baseColorFactor"); f && f->is_array() && f->size() >= 3)
    for (int c = 0; c < 3; ++c) b.factor[c] = static_cast<float>(Number(&(*f)[c], 1.0));
  const ordered_json* info = Child(*pbr, "baseColorTexture");
  if (!info) return b;
  const ordered_json* index = Child(*info, "index");
  if (!index || !index->is_number_integer())
    return InvalidInput(where + ".baseColorTexture has no index: the file is corrupt; re-export it");
  b.texture = index->get<int>();
  b.tex_coord = static_cast<int>(Number(Child(*info, "texCoord"), 0));
  const ordered_json* ext = Child(*info, "extensions");
  const ordered_json* tt = ext ? Child(*ext, "KHR_texture_transform") : nullptr;
  if (tt) {
    // KHR_texture_transform: uv' = T · R · S · uv.
    const ordered_json* off = Child(*tt, "offset");
    const ordered_json* sc = Child(*tt, "scale");
    const double ox = off && off->is_array() && off->size() == 2 ? Number(&(*off)[0], 0) : 0;
    const double oy = off && off->is_array() && off->size() == 2 ? Number(&(*off)[1], 0) : 0;
    const double sx = sc && sc->is_array() && sc->size() == 2 ? Number(&(*sc)[0], 1) : 1;
    const double sy = sc && sc->is_array() && sc->size() == 2 ? Number(&(*sc)[1], 1) : 1;
    const double r = Number(Child(*tt, "rotation"), 0);
    const double c = std::cos(r), s = std::sin(r);
    b.transform << static_cast<float>(c * sx), static_cast<float>(s * sy), static_cast<float>(ox),
        static_cast<float>(-s * sx), static_cast<float>(c * sy), static_cast<float>(oy);
    if (const ordered_json* t = Child(*tt, "texCoord"); t && t->is_number_integer())
      b.tex_coord = t->get<int>();
  }
  return b;
}

TextureWrap Wrap(const ordered_json* j) {
  const int v = j && j->is_number_integer() ? j->get<int>() : 10497;
  if (v == static_cast<int>(TextureWrap::kClampToEdge)) return TextureWrap::kClampToEdge;
  if (v == static_cast<int>(TextureWrap::kMirroredRepeat)) return TextureWrap::kMirroredRepeat;
  return TextureWrap::kRepeat;
}

// textures[t] decoded: image bytes → RGBA, sampler wrap modes.
Result<AlbedoTexture> DecodeTexture(const GltfAsset& a, int t) {
  const std::string where = a.name + ": textures[" + std::to_string(t) + "]";
  const ordered_json* texs = Child(a.json, "textures");
  if (!texs || !texs->is_array() || t < 0 || static_cast<std::size_t>(t) >= texs->size())
    return InvalidInput(where + " does not exist: the file is corrupt; re-export it");
  const ordered_json& tex = (*texs)[t];
  const ordered_json* src = Child(tex, "source");
  if (!src || !src->is_number_integer() || src->get<int>() < 0 ||
      static_cast<std::size_t>(src->get<int>()) >= a.images.size())
    return InvalidInput(where + " has no image source the reader can use (an image extension "
                        "such as KHR_texture_basisu or EXT_texture_webp only): export the base "
                        "colour texture as PNG or JPEG");
  const int im = src->get<int>();
  AlbedoTexture out;
  if (const ordered_json* s = Child(tex, "sampler"); s && s->is_number_integer()) {
    const ordered_json* samplers = Child(a.json, "samplers");
    const int si = s->get<int>();
    if (!samplers || !samplers->is_array() || si < 0 ||
        static_cast<std::size_t>(si) >= samplers->size())
      return InvalidInput(where + ".sampler " + std::to_string(si) +
                          " does not exist: the file is corrupt; re-export it");
    out.wrap_s = Wrap(Child((*samplers)[si], "wrapS"));
    out.wrap_t = Wrap(Child((*samplers)[si], "wrapT"));
  }
  const std::string iname = a.name + ": images[" + std::to_string(im) + "]";
  const std::vector<std::uint8_t>& bytes = a.images[im];
  const bool jpeg = bytes.size() >= 2 && bytes[0] == 0xFF && bytes[1] == 0xD8;
  Result<Image8> img = jpeg ? DecodeJpeg(bytes, iname) : DecodePng(bytes, iname);
  if (!img.ok()) return img.status();
  Image8& s = *img;
  out.rgba = Image8(s.width, s.height, 4);
  const std::size_t n = static_cast<std::size_t>(s.width) * s.height;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint8_t* p = &s.pixels[i * s.channels];
    std::uint8_t* q = &out.rgba.pixels[i * 4];
    const bool grey = s.channels <= 2;
    q[0] = p[0];
    q[1] = grey ? p[0] : p[1];
    q[2] = grey ? p[0] : p[2];
    q[3] = s.channels == 2 ? p[1] : (s.channels == 4 ? p[3] : 255);
  }
  return out;
}

bool AlbedoIsTrivial(const SurfaceAlbedo& s) {
  if (!s.textures.empty()) return false;
  for (const Eigen::Vector3f& c : s.colour)
    if (c != Eigen::Vector3f::Ones()) return false;
  return true;
}

}  // namespace

Result<SurfaceAlbedo> BuildSceneAlbedo(const GltfAsset& a,
                                       const std::vector<ScenePrimitiveRange>& ranges,
                                       const std::vector<Tri>& triangles) {
  SurfaceAlbedo s;
  s.colour.assign(3 * triangles.size(), Eigen::Vector3f::Ones());
  s.texture.assign(triangles.size(), -1);
  std::map<int, int> decoded;  // glTF texture index → index in s.textures
  for (const ScenePrimitiveRange& r : ranges) {
    const GltfPrimitive& p = a.meshes[r.mesh][r.primitive];
    Result<BaseColour> bc = ReadBaseColour(a, p.material);
    if (!bc.ok()) return bc.status();
    const std::string where = a.name + ": meshes[" + std::to_string(r.mesh) + "].primitives[" +
                              std::to_string(r.primitive) + "]";
    const GltfAttribute* colour = nullptr;
    if (auto it = p.attributes.find("COLOR_0"); it != p.attributes.end()) {
      if (it->second.components != 3 && it->second.components != 4)
        return InvalidInput(where + ": COLOR_0 must be VEC3 or VEC4: re-export the asset");
      colour = &it->second;
    }
    const GltfAttribute* uv = nullptr;
    int tex = -1;
    if (bc->texture >= 0) {
      const std::string name = "TEXCOORD_" + std::to_string(bc->tex_coord);
      auto it = p.attributes.find(name);
      if (it == p.attributes.end() || it->second.components != 2)
        return InvalidInput(where + ": its material's baseColorTexture uses " + name +
                            ", which the primitive does not have as VEC2: re-export the asset");
      uv = &it->second;
      auto d = decoded.find(bc->texture);
      if (d == decoded.end()) {
        Result<AlbedoTexture> t = DecodeTexture(a, bc->texture);
        if (!t.ok()) return t.status();
        d = decoded.emplace(bc->texture, static_cast<int>(s.textures.size())).first;
        s.textures.push_back(std::move(*t));
      }
      tex = d->second;
      if (s.uv.empty()) s.uv.assign(3 * triangles.size(), Eigen::Vector2f::Zero());
    }
    for (std::uint32_t t = r.first_triangle; t < r.first_triangle + r.triangle_count; ++t) {
      s.texture[t] = tex;
      for (int c = 0; c < 3; ++c) {
        const std::size_t v = triangles[t][c] - r.first_vertex;  // the primitive's own vertex
        Eigen::Vector3f col = bc->factor;
        if (colour)
          for (int k = 0; k < 3; ++k) col[k] *= colour->values[v * colour->components + k];
        s.colour[3 * t + c] = col;
        if (uv)
          s.uv[3 * t + c] =
              bc->transform * Eigen::Vector3f(uv->values[2 * v], uv->values[2 * v + 1], 1.f);
      }
    }
  }
  if (AlbedoIsTrivial(s)) return SurfaceAlbedo{};
  return s;
}

SurfaceAlbedo AlbedoForLoadedMesh(const SurfaceAlbedo& albedo, const std::vector<Tri>& scene,
                                  const LoadedMesh& loaded) {
  if (albedo.empty()) return {};
  const std::vector<std::uint32_t>& rep = loaded.weld.representative;
  const std::vector<std::uint32_t>& src = loaded.repair.source_vertex;
  auto welded = [&](std::uint32_t v) {
    if (v < src.size()) v = src[v];
    return v < rep.size() ? rep[v] : v;
  };
  auto key = [](std::array<std::uint32_t, 3> k) {
    std::sort(k.begin(), k.end());
    return (static_cast<unsigned __int128>(k[0]) << 64) | (static_cast<std::uint64_t>(k[1]) << 32) |
           k[2];
  };
  struct Hash {
    std::size_t operator()(unsigned __int128 k) const {
      return std::hash<std::uint64_t>()(static_cast<std::uint64_t>(k) ^
                                        static_cast<std::uint64_t>(k >> 64) * 0x9E3779B97F4A7C15ull);
    }
  };
  std::unordered_map<unsigned __int128, std::uint32_t, Hash> by_corners;
  by_corners.reserve(scene.size());
  for (std::uint32_t t = 0; t < scene.size(); ++t)
    by_corners.emplace(key({welded(scene[t][0]), welded(scene[t][1]), welded(scene[t][2])}), t);
  const std::vector<Tri>& tris = loaded.mesh.triangles;
  SurfaceAlbedo out;
  out.textures = albedo.textures;
  out.texture.assign(tris.size(), -1);
  out.colour.assign(3 * tris.size(), Eigen::Vector3f::Ones());
  if (!albedo.uv.empty()) out.uv.assign(3 * tris.size(), Eigen::Vector2f::Zero());
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const std::array<std::uint32_t, 3> w = {welded(tris[t][0]), welded(tris[t][1]),
                                            welded(tris[t][2])};
    auto it = by_corners.find(key(w));
    if (it == by_corners.end()) continue;  // not from the scene (cannot happen): white
    const std::uint32_t s = it->second;
    out.texture[t] = albedo.texture[s];
    for (int c = 0; c < 3; ++c) {
      int sc = 0;  // the scene corner at the same (welded) vertex
      while (sc < 2 && welded(scene[s][sc]) != w[c]) ++sc;
      out.colour[3 * t + c] = albedo.colour[3 * s + sc];
      if (!out.uv.empty()) out.uv[3 * t + c] = albedo.uv[3 * s + sc];
    }
  }
  return out;
}

}  // namespace st
