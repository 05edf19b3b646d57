#include "gltf/gltf_from_obj.h"

#include <charconv>
#include <cstring>

#include "bake/glb_container.h"
#include "core/atomic_file.h"
#include "gltf/read_gltf.h"

namespace st {
namespace {

namespace fs = std::filesystem;
using oj = nlohmann::ordered_json;

std::vector<std::string_view> Tokens(std::string_view line) {
  std::vector<std::string_view> t;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t' && line[j] != '\r') ++j;
    if (j > i) t.push_back(line.substr(i, j - i));
    i = j;
  }
  return t;
}

struct MtlMaterial {
  float kd[3] = {1, 1, 1};
  std::string map_kd;
  bool found = false;
};

MtlMaterial FindMaterial(const fs::path& dir, const ObjTexCoords& s) {
  MtlMaterial m;
  for (const std::string& lib : s.mtllibs) {
    Result<std::string> text = ReadFileBytes(dir / lib);
    if (!text.ok()) continue;
    bool in = false;
    std::size_t p = 0;
    while (p < text->size()) {
      std::size_t e = text->find('\n', p);
      if (e == std::string::npos) e = text->size();
      const std::vector<std::string_view> t = Tokens(std::string_view(*text).substr(p, e - p));
      p = e + 1;
      if (t.empty()) continue;
      if (t[0] == "newmtl") {
        in = t.size() >= 2 && (s.usemtl.empty() || t[1] == s.usemtl);
        if (in) m.found = true;
        if (!in && m.found) return m;
      } else if (in && t[0] == "Kd" && t.size() >= 4) {
        for (int c = 0; c < 3; ++c)
          std::from_chars(t[1 + c].data(), t[1 + c].data() + t[1 + c].size(), m.kd[c]);
      } else if (in && t[0] == "map_Kd" && t.size() >= 2) {
        m.map_kd = std::string(t.back());  // options (-s, -o ...) come before the file name
      }
    }
    if (m.found) return m;
  }
  return m;
}

}  // namespace

Result<std::shared_ptr<const GltfAsset>> GltfFromObj(const fs::path& obj_path, const Mesh& mesh,
                                                     const ObjTexCoords& s, std::string* note) {
  const std::size_t n = mesh.vertex_count();
  if (s.vt.empty() || !s.all_corners_have_vt || s.vertex_vt.size() != n)
    return std::shared_ptr<const GltfAsset>();
  if (!s.consistent) {
    *note = "texture coordinates not carried into the output: a vertex is paired with two "
            "different vt (split the vertices at UV seams when exporting)";
    return std::shared_ptr<const GltfAsset>();
  }
  const MtlMaterial mat = FindMaterial(obj_path.parent_path(), s);
  std::vector<std::uint8_t> image;
  std::string mime;
  if (!mat.map_kd.empty()) {
    const fs::path tex = obj_path.parent_path() / mat.map_kd;
    Result<std::string> b = ReadFileBytes(tex);
    if (!b.ok())
      return InvalidInput(obj_path.string() + ": material '" + s.usemtl + "' names map_Kd " +
                          mat.map_kd + " but " + tex.string() +
                          " cannot be read: put the texture next to the .mtl file");
    image.assign(b->begin(), b->end());
    std::string ext = tex.extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    mime = ext == ".png" ? "image/png" : (ext == ".jpg" || ext == ".jpeg") ? "image/jpeg" : "";
    if (mime.empty()) {
      *note = "base-colour texture " + mat.map_kd + " not carried: glTF takes PNG or JPEG";
      image.clear();
    }
  }
  // The document: one buffer, views for positions, normals, UVs, indices and the image.
  std::vector<std::uint8_t> bin;
  oj views = oj::array(), accessors = oj::array();
  auto add_view = [&](const void* p, std::size_t size, int target) {
    while (bin.size() % 4) bin.push_back(0);
    oj v = {{"buffer", 0}, {"byteOffset", bin.size()}, {"byteLength", size}};
    if (target) v["target"] = target;
    bin.insert(bin.end(), static_cast<const std::uint8_t*>(p), static_cast<const std::uint8_t*>(p) + size);
    views.push_back(std::move(v));
    return views.size() - 1;
  };
  std::vector<float> pos(3 * n), nrm, uv(2 * n, 0.f);
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < 3; ++c) {
      pos[3 * i + c] = static_cast<float>(mesh.positions[i][c]);
      lo[c] = std::min(lo[c], pos[3 * i + c]);
      hi[c] = std::max(hi[c], pos[3 * i + c]);
    }
  for (std::size_t i = 0; i < n; ++i)
    if (s.vertex_vt[i] >= 0) {
      uv[2 * i] = s.vt[2 * s.vertex_vt[i]];
      uv[2 * i + 1] = 1.0f - s.vt[2 * s.vertex_vt[i] + 1];
    }
  oj attrs = oj::object();
  accessors.push_back({{"bufferView", add_view(pos.data(), pos.size() * 4, 34962)},
                       {"componentType", 5126}, {"count", n}, {"type", "VEC3"},
                       {"min", {lo[0], lo[1], lo[2]}}, {"max", {hi[0], hi[1], hi[2]}}});
  attrs["POSITION"] = 0;
  if (mesh.has_normals()) {
    nrm.resize(3 * n);
    for (std::size_t i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) nrm[3 * i + c] = static_cast<float>(mesh.normals[i][c]);
    accessors.push_back({{"bufferView", add_view(nrm.data(), nrm.size() * 4, 34962)},
                         {"componentType", 5126}, {"count", n}, {"type", "VEC3"}});
    attrs["NORMAL"] = accessors.size() - 1;
  }
  accessors.push_back({{"bufferView", add_view(uv.data(), uv.size() * 4, 34962)},
                       {"componentType", 5126}, {"count", n}, {"type", "VEC2"}});
  attrs["TEXCOORD_0"] = accessors.size() - 1;
  std::vector<std::uint32_t> idx;
  idx.reserve(mesh.triangles.size() * 3);
  for (const Tri& t : mesh.triangles) idx.insert(idx.end(), t.begin(), t.end());
  accessors.push_back({{"bufferView", add_view(idx.data(), idx.size() * 4, 34963)},
                       {"componentType", 5125}, {"count", idx.size()}, {"type", "SCALAR"}});
  oj material = {{"name", s.usemtl.empty() ? std::string("material") : s.usemtl},
                 {"pbrMetallicRoughness",
                  {{"baseColorFactor", {mat.kd[0], mat.kd[1], mat.kd[2], 1.0}},
                   {"metallicFactor", 0.0}}}};
  oj doc = {{"asset", {{"version", "2.0"}, {"generator", "stereotoon (from " + obj_path.filename().string() + ")"}}}};
  if (!image.empty()) {
    material["pbrMetallicRoughness"]["baseColorTexture"] = {{"index", 0}};
    doc["samplers"] = {{{"magFilter", 9729}, {"minFilter", 9987}}};
    doc["images"] = {{{"name", fs::path(mat.map_kd).filename().string()},
                      {"mimeType", mime},
                      {"bufferView", add_view(image.data(), image.size(), 0)}}};
    doc["textures"] = {{{"sampler", 0}, {"source", 0}}};
  }
  doc["materials"] = {std::move(material)};
  doc["meshes"] = {{{"name", obj_path.stem().string()},
                    {"primitives", {{{"attributes", std::move(attrs)},
                                     {"indices", accessors.size() - 1},
                                     {"material", 0}}}}}};
  doc["nodes"] = {{{"name", obj_path.stem().string()}, {"mesh", 0}}};
  doc["scenes"] = {{{"nodes", {0}}}};
  doc["scene"] = 0;
  doc["accessors"] = std::move(accessors);
  doc["bufferViews"] = std::move(views);
  while (bin.size() % 4) bin.push_back(0);
  doc["buffers"] = {{{"byteLength", bin.size()}}};
  Result<std::vector<std::uint8_t>> glb = AssembleGlb(doc.dump(), std::move(bin));
  if (!glb.ok()) return glb.status();
  ReadOptions unlimited;
  unlimited.max_vertices = std::max<std::uint64_t>(unlimited.max_vertices, n);
  unlimited.max_faces = std::max<std::uint64_t>(unlimited.max_faces, mesh.triangles.size());
  Result<GltfAsset> a = ReadGltf(std::string_view(reinterpret_cast<const char*>(glb->data()), glb->size()),
                                 obj_path.string(), obj_path.parent_path(), unlimited);
  if (!a.ok()) return a.status();
  return std::shared_ptr<const GltfAsset>(std::make_shared<GltfAsset>(std::move(*a)));
}

}  // namespace st
