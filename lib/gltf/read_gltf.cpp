// The glTF reader (read_gltf.h). tinygltf parses the document and loads buffers and image
// bytes through our callbacks (file access recorded, images never decoded); geometry is
// decoded by decode_gltf_accessor.cpp and, for Draco primitives, by libdraco after the
// bitstream pre-parse of lib/bake.
#include "gltf/read_gltf.h"

#include <draco/compression/decode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <set>

#include "bake/glb_container.h"
#include "anim/pose_nodes.h"
#include "bake/read_baked.h"
#include "core/atomic_file.h"
#include "gltf/decode_gltf_accessor.h"
#include "gltf/read_gltf_animation.h"
#include "gltf/tiny_gltf_ns.h"

namespace st {
namespace {

namespace tg = st_tinygltf;
namespace fs = std::filesystem;
using nlohmann::ordered_json;

std::uint32_t Le32(const char* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// The JSON text of a GLB (header and chunk checks of glTF 2.0 §4.4), or of a .gltf.
Result<std::string_view> JsonText(std::string_view b, const std::string& name, bool* binary) {
  *binary = b.size() >= 4 && b.substr(0, 4) == "glTF";
  if (!*binary) return b;
  if (b.size() < 20)
    return InvalidInput(name + ": GLB header: " + std::to_string(b.size()) +
                        " bytes, a GLB needs at least 20: the file is truncated");
  const std::uint32_t version = Le32(b.data() + 4), length = Le32(b.data() + 8);
  if (version != 2)
    return InvalidInput(name + ": GLB header: container version " + std::to_string(version) +
                        ", expected 2: convert the file to glTF 2.0");
  if (length > b.size())
    return InvalidInput(name + ": GLB header: declares " + std::to_string(length) +
                        " bytes but the file has " + std::to_string(b.size()) +
                        ": the file is truncated");
  const std::uint32_t json_len = Le32(b.data() + 12), type = Le32(b.data() + 16);
  if (type != 0x4E4F534Au)
    return InvalidInput(name + ": GLB: the first chunk is not JSON: the file is corrupt");
  if (json_len > length - 20)
    return InvalidInput(name + ": GLB: JSON chunk of " + std::to_string(json_len) +
                        " bytes runs past the end of the file: the file is truncated");
  return b.substr(20, json_len);
}

// Nesting depth of JSON text, strings skipped (nlohmann frees values recursively, so a deep
// document would exhaust the stack).
int JsonDepth(std::string_view t) {
  int depth = 0, worst = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      worst = std::max(worst, ++depth);
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
  return worst;
}

Result<ordered_json> ParseJson(std::string_view text, const std::string& name) {
  if (JsonDepth(text) > kGltfMaxJsonDepth)
    return InvalidInput(name + ": JSON nested deeper than " + std::to_string(kGltfMaxJsonDepth) +
                        " levels: not a glTF document");
  ordered_json j = ordered_json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded())
    return InvalidInput(name + ": the glTF JSON does not parse (syntax error or invalid UTF-8)");
  if (!j.is_object()) return InvalidInput(name + ": the glTF JSON is not an object");
  return j;
}

Status CheckRequiredExtensions(const ordered_json& j, const std::string& name) {
  auto it = j.find("extensionsRequired");
  if (it == j.end()) return Status::Ok();
  if (!it->is_array()) return InvalidInput(name + ": extensionsRequired is not an array");
  for (const auto& e : *it) {
    if (!e.is_string()) return InvalidInput(name + ": extensionsRequired holds a non-string");
    const std::string ext = e.get<std::string>();
    bool known = false;
    for (const char* k : kGltfSupportedExtensions) known = known || ext == k;
    if (!known)
      return InvalidInput(name + ": extensionsRequired: " + ext +
                          " is not supported (supported: KHR_draco_mesh_compression, "
                          "KHR_mesh_quantization, KHR_texture_transform, KHR_materials_unlit): "
                          "export the asset without it");
  }
  return Status::Ok();
}

// ---- tinygltf callbacks: file access through us (recorded, no path expansion).
struct LoadContext {
  std::vector<fs::path> files;
  std::uint64_t max_file_bytes = 0;
};

bool FileExists(const std::string& path, void*) {
  std::error_code ec;
  return fs::is_regular_file(path, ec);
}
std::string ExpandFilePath(const std::string& path, void*) { return path; }
bool ReadWholeFile(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* user) {
  auto* ctx = static_cast<LoadContext*>(user);
  std::error_code ec;
  const auto size = fs::file_size(path, ec);
  if (ec || size > ctx->max_file_bytes) {
    if (err) *err += "cannot read '" + path + "'";
    return false;
  }
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) {
    if (err) *err += bytes.status().message();
    return false;
  }
  ctx->files.push_back(fs::path(path).lexically_normal());
  out->assign(bytes->begin(), bytes->end());
  return true;
}
bool WriteWholeFile(std::string*, const std::string&, const std::vector<unsigned char>&, void*) {
  return false;
}
bool KeepImageBytes(tg::Image* image, const int, std::string*, std::string*, int, int,
                    const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->as_is = true;
  return true;
}

std::string SniffMime(const std::vector<std::uint8_t>& b, const std::string& given,
                      const std::string& uri) {
  if (!given.empty()) return given;
  if (b.size() >= 8 && std::memcmp(b.data(), "\x89PNG", 4) == 0) return "image/png";
  if (b.size() >= 3 && b[0] == 0xFF && b[1] == 0xD8) return "image/jpeg";
  if (b.size() >= 12 && std::memcmp(b.data(), "RIFF", 4) == 0) return "image/webp";
  std::string ext = fs::path(uri).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  if (ext == ".ktx2") return "image/ktx2";
  return "application/octet-stream";
}

// ---- geometry

std::string PrimName(int m, int p) {
  return "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
}

Status CheckFinite(const GltfAttribute& a, const std::string& what) {
  for (std::size_t i = 0; i < a.values.size(); ++i)
    if (!std::isfinite(a.values[i]))
      return InvalidInput(what + ": vertex " + std::to_string(i / a.components) +
                          " has a non-finite value (" + std::to_string(a.values[i]) +
                          "): fix or remove it in the modelling tool");
  return Status::Ok();
}

std::vector<Tri> Triangulate(GltfMode mode, const std::vector<std::uint32_t>& idx) {
  std::vector<Tri> t;
  if (mode == GltfMode::kTriangles) {
    t.reserve(idx.size() / 3);
    for (std::size_t i = 0; i + 2 < idx.size(); i += 3) t.push_back({idx[i], idx[i + 1], idx[i + 2]});
  } else if (mode == GltfMode::kTriangleStrip) {
    // glTF 2.0 §3.7.2.1: triangle i is (i, i+1, i+2) for even i, (i+1, i, i+2) for odd i.
    for (std::size_t i = 0; i + 2 < idx.size(); ++i)
      t.push_back(i % 2 == 0 ? Tri{idx[i], idx[i + 1], idx[i + 2]}
                             : Tri{idx[i + 1], idx[i], idx[i + 2]});
  } else if (mode == GltfMode::kTriangleFan) {
    for (std::size_t i = 1; i + 1 < idx.size(); ++i) t.push_back({idx[0], idx[i], idx[i + 1]});
  }
  return t;
}

// A KHR_draco_mesh_compression primitive: positions, attributes and triangles from libdraco.
Status DecodeDracoPrimitive(const tg::Model& m, const tg::Value& ext, GltfPrimitive& out,
                            const tg::Primitive& prim, const ReadOptions& limits,
                            const std::string& w) {
  if (!ext.IsObject() || !ext.Has("bufferView") || !ext.Get("bufferView").IsInt() ||
      !ext.Has("attributes") || !ext.Get("attributes").IsObject())
    return InvalidInput(w + ": KHR_draco_mesh_compression needs bufferView and attributes");
  const int view = ext.Get("bufferView").GetNumberAsInt();
  if (view < 0 || view >= static_cast<int>(m.bufferViews.size()))
    return InvalidInput(w + ": KHR_draco_mesh_compression bufferView " + std::to_string(view) +
                        " does not exist");
  const tg::BufferView& bv = m.bufferViews[view];
  if (bv.buffer < 0 || bv.buffer >= static_cast<int>(m.buffers.size()) ||
      bv.byteOffset > m.buffers[bv.buffer].data.size() ||
      bv.byteLength > m.buffers[bv.buffer].data.size() - bv.byteOffset)
    return InvalidInput(w + ": KHR_draco_mesh_compression bufferView lies outside its buffer");
  const char* data = reinterpret_cast<const char*>(m.buffers[bv.buffer].data.data() + bv.byteOffset);
  Result<DracoHeaderInfo> pre = CheckDracoBitstream(std::string_view(data, bv.byteLength), limits);
  if (!pre.ok()) return InvalidInput(w + ": " + pre.status().message());
  draco::DecoderBuffer buf;
  buf.Init(data, bv.byteLength);
  draco::Decoder dec;
  auto r = dec.DecodeMeshFromBuffer(&buf);
  if (!r.ok()) return InvalidInput(w + ": Draco data: " + r.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> dm = std::move(r).value();
  out.vertex_count = dm->num_points();
  const tg::Value& attrs = ext.Get("attributes");
  for (const auto& [name, accessor] : prim.attributes) {
    GltfAttribute a;
    a.accessor = accessor;
    if (!attrs.Has(name)) continue;  // carried by the accessor (rare); not decoded
    const tg::Value& id = attrs.Get(name);
    if (!id.IsInt()) return InvalidInput(w + ": Draco attribute id of " + name + " is not an integer");
    const draco::PointAttribute* pa = dm->GetAttributeByUniqueId(id.GetNumberAsInt());
    if (!pa)
      return InvalidInput(w + ": " + name + ": no Draco attribute with unique id " +
                          std::to_string(id.GetNumberAsInt()));
    a.components = pa->num_components();
    if (a.components < 1 || a.components > 16)
      return InvalidInput(w + ": " + name + ": Draco attribute with " +
                          std::to_string(a.components) + " components");
    a.values.resize(out.vertex_count * a.components);
    for (std::uint32_t p = 0; p < out.vertex_count; ++p) {
      const draco::AttributeValueIndex avi = pa->mapped_index(draco::PointIndex(p));
      if (avi.value() >= pa->size() ||
          !pa->ConvertValue<float>(avi, static_cast<std::int8_t>(a.components),
                                   &a.values[std::size_t(p) * a.components]))
        return InvalidInput(w + ": " + name + ": cannot read the Draco value of point " +
                            std::to_string(p));
    }
    out.attributes[name] = std::move(a);
  }
  std::vector<std::uint32_t> idx;
  idx.reserve(std::size_t(dm->num_faces()) * 3);
  for (std::uint32_t f = 0; f < dm->num_faces(); ++f)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t v = dm->face(draco::FaceIndex(f))[c].value();
      if (v >= out.vertex_count) return InvalidInput(w + ": Draco face out of range");
      idx.push_back(v);
    }
  out.triangles = Triangulate(GltfMode::kTriangles, idx);
  return Status::Ok();
}

Result<GltfPrimitive> DecodePrimitive(const tg::Model& m, int mi, int pi, const ReadOptions& lim) {
  const tg::Primitive& prim = m.meshes[mi].primitives[pi];
  const std::string w = PrimName(mi, pi);
  GltfPrimitive out;
  out.mesh = mi;
  out.index = pi;
  out.material = prim.material;
  if (prim.material < -1 || prim.material >= static_cast<int>(m.materials.size()))
    return InvalidInput(w + ": material " + std::to_string(prim.material) + " does not exist");
  const int mode = prim.mode < 0 ? 4 : prim.mode;
  if (mode > 6) return InvalidInput(w + ": mode " + std::to_string(mode) + " is not a glTF mode");
  out.mode = static_cast<GltfMode>(mode);
  out.targets = prim.targets;
  const bool triangles = mode >= 4;
  if (!triangles || !prim.attributes.count("POSITION")) return out;  // carried through
  auto draco_it = prim.extensions.find("KHR_draco_mesh_compression");
  if (draco_it != prim.extensions.end()) {
    out.draco = true;
    if (Status s = DecodeDracoPrimitive(m, draco_it->second, out, prim, lim, w); !s.ok()) return s;
  } else {
    for (const auto& [name, accessor] : prim.attributes) {
      Result<GltfAttribute> a = DecodeGltfAccessor(m, accessor, name + " of " + w, lim.max_vertices);
      if (!a.ok()) return a.status();
      out.attributes[name] = std::move(*a);
    }
    if (out.attributes.at("POSITION").components != 3)
      return InvalidInput(w + ": POSITION must be VEC3 (accessors[" +
                          std::to_string(prim.attributes.at("POSITION")) + "] is not)");
    out.vertex_count = out.attributes.at("POSITION").values.size() / 3;
    for (const auto& [name, a] : out.attributes)
      if (a.values.size() != out.vertex_count * a.components)
        return InvalidInput(w + ": attribute " + name + " has " +
                            std::to_string(a.values.size() / a.components) +
                            " elements but POSITION has " + std::to_string(out.vertex_count) +
                            ": every attribute of a primitive needs the same count");
    std::vector<std::uint32_t> idx;
    if (prim.indices >= 0) {
      Result<std::vector<std::uint32_t>> r = DecodeGltfIndices(
          m, prim.indices, out.vertex_count, "indices of " + w, 3 * lim.max_faces);
      if (!r.ok()) return r.status();
      idx = std::move(*r);
    } else {
      idx.resize(out.vertex_count);
      for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
    }
    out.triangles = Triangulate(out.mode, idx);
  }
  auto pos = out.attributes.find("POSITION");
  if (pos == out.attributes.end() || pos->second.components != 3)
    return InvalidInput(w + ": POSITION must be VEC3");
  if (Status s = CheckFinite(pos->second, "POSITION of " + w); !s.ok()) return s;
  if (auto n = out.attributes.find("NORMAL"); n != out.attributes.end()) {
    if (n->second.components != 3) return InvalidInput(w + ": NORMAL must be VEC3");
    if (Status s = CheckFinite(n->second, "NORMAL of " + w); !s.ok()) return s;
  }
  out.analysed = !out.triangles.empty();
  return out;
}

anim::Node AnimNode(const tg::Node& n) {
  anim::Node a;
  a.name = n.name;
  a.children = n.children;
  a.mesh = n.mesh;
  a.skin = n.skin;
  a.weights = n.weights;
  if (n.matrix.size() == 16) {
    Eigen::Matrix4d m;
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[c * 4 + r];  // column-major
    a.matrix = m;
  }
  if (n.translation.size() == 3) a.translation = {n.translation[0], n.translation[1], n.translation[2]};
  if (n.rotation.size() == 4)
    a.rotation = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
  if (n.scale.size() == 3) a.scale = {n.scale[0], n.scale[1], n.scale[2]};
  return a;
}

// The node records (lib/anim), their parents (checked there: no cycles, one parent each),
// the rest pose, and the default scene's mesh instances depth first from its roots.
Status CollectInstances(GltfAsset& a, const tg::Model& m) {
  const int nn = static_cast<int>(m.nodes.size());
  for (int i = 0; i < nn; ++i) {
    const tg::Node& n = m.nodes[i];
    if (n.mesh < -1 || n.mesh >= static_cast<int>(m.meshes.size()))
      return InvalidInput(a.name + ": nodes[" + std::to_string(i) + "]: mesh " +
                          std::to_string(n.mesh) + " does not exist");
    a.nodes.push_back(AnimNode(n));
  }
  Result<std::vector<int>> parents = anim::NodeParents(a.nodes, a.name);
  if (!parents.ok()) return parents.status();
  a.parents = std::move(*parents);
  const anim::NodePose pose = anim::PoseNodes(a.nodes, a.parents, nullptr, 0.0);
  for (int i = 0; i < nn; ++i)
    if (!pose.global[i].allFinite())
      return InvalidInput(a.name + ": nodes[" + std::to_string(i) + "]: transform is not finite");
  std::vector<int> roots;
  a.scene = m.defaultScene >= 0 ? m.defaultScene : (m.scenes.empty() ? -1 : 0);
  if (a.scene >= static_cast<int>(m.scenes.size()))
    return InvalidInput(a.name + ": scene " + std::to_string(a.scene) + " does not exist");
  if (a.scene >= 0) {
    roots = m.scenes[a.scene].nodes;
  } else {
    for (int i = 0; i < nn; ++i)
      if (a.parents[i] < 0) roots.push_back(i);
  }
  std::vector<char> seen(nn, 0);
  std::vector<int> stack;
  for (auto it = roots.rbegin(); it != roots.rend(); ++it) {
    if (*it < 0 || *it >= nn)
      return InvalidInput(a.name + ": scenes[" + std::to_string(a.scene) + "]: node " +
                          std::to_string(*it) + " does not exist");
    stack.push_back(*it);
  }
  while (!stack.empty()) {
    const int i = stack.back();
    stack.pop_back();
    if (seen[i])
      return InvalidInput(a.name + ": nodes[" + std::to_string(i) +
                          "] is reached twice from the scene (a repeated root)");
    seen[i] = 1;
    if (a.nodes[i].mesh >= 0) a.instances.push_back({i, a.nodes[i].mesh, pose.global[i]});
    const auto& ch = a.nodes[i].children;
    for (auto it = ch.rbegin(); it != ch.rend(); ++it) stack.push_back(*it);
  }
  return Status::Ok();
}

}  // namespace

bool IsGltfPath(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".gltf" || ext == ".glb";
}

bool LooksLikeGltfDocument(std::string_view bytes) {
  bool binary = false;
  Result<std::string_view> text = JsonText(bytes, "", &binary);
  if (!text.ok()) return false;
  Result<ordered_json> j = ParseJson(*text, "");
  if (!j.ok()) return false;
  auto scenes = j->find("scenes");
  if (scenes != j->end() && scenes->is_array())
    for (const auto& sc : *scenes)
      if (sc.is_object() && sc.contains("extras") && sc["extras"].is_object() &&
          sc["extras"].contains("stereotoon") && sc["extras"]["stereotoon"].is_object() &&
          sc["extras"]["stereotoon"].contains("mesh"))
        return false;
  return j->contains("asset");
}

Result<GltfAsset> ReadGltf(std::string_view bytes, const std::string& name,
                           const fs::path& base_dir, const ReadOptions& limits) {
  GltfAsset a;
  a.name = name;
  if (bytes.empty()) return InvalidInput(name + ": file is empty: expected a glTF document");
  Result<std::string_view> text = JsonText(bytes, name, &a.binary);
  if (!text.ok()) return text.status();
  Result<ordered_json> j = ParseJson(*text, name);
  if (!j.ok()) return j.status();
  a.json = std::move(*j);
  if (Status s = CheckRequiredExtensions(a.json, name); !s.ok()) return s;

  // tinygltf 2.7 refuses a primitive whose index accessor has no bufferView, which is what
  // KHR_draco_mesh_compression primitives have (valid glTF: the indices are in the Draco
  // stream). It gets a copy of the document without those "indices"; we never read them.
  std::string patched;
  {
    ordered_json copy = a.json;
    bool changed = false;
    if (copy.contains("meshes") && copy["meshes"].is_array())
      for (auto& mesh : copy["meshes"])
        if (mesh.is_object() && mesh.contains("primitives") && mesh["primitives"].is_array())
          for (auto& p : mesh["primitives"])
            if (p.is_object() && p.contains("extensions") && p["extensions"].is_object() &&
                p["extensions"].contains("KHR_draco_mesh_compression") && p.contains("indices")) {
              p.erase("indices");
              changed = true;
            }
    if (changed) {
      if (!a.binary) {
        patched = copy.dump();
      } else {
        const std::size_t bin_at = 20 + text->size();
        std::vector<std::uint8_t> bin;
        if (bin_at + 8 <= bytes.size()) {
          const std::uint32_t len = Le32(bytes.data() + bin_at);
          const std::size_t avail = bytes.size() - bin_at - 8;
          bin.assign(bytes.begin() + bin_at + 8, bytes.begin() + bin_at + 8 + std::min<std::size_t>(len, avail));
        }
        Result<std::vector<std::uint8_t>> glb = AssembleGlb(copy.dump(), std::move(bin));
        if (!glb.ok()) return glb.status();
        patched.assign(glb->begin(), glb->end());
      }
      bytes = patched;
    }
  }
  auto model = std::make_shared<tg::Model>();
  tg::TinyGLTF loader;
  LoadContext ctx;
  // External files: bounded like the document itself (budget: 16 bytes per vertex slot).
  ctx.max_file_bytes = std::max<std::uint64_t>(std::uint64_t(1) << 31, limits.max_vertices * 16);
  loader.SetFsCallbacks({&FileExists, &ExpandFilePath, &ReadWholeFile, &WriteWholeFile, &ctx});
  loader.SetImageLoader(&KeepImageBytes, nullptr);
  std::string err, warn;
  const std::string base = base_dir.empty() ? std::string(".") : base_dir.string();
  bool ok = false;
  try {
    ok = a.binary ? loader.LoadBinaryFromMemory(
                        model.get(), &err, &warn, reinterpret_cast<const unsigned char*>(bytes.data()),
                        static_cast<unsigned int>(std::min<std::size_t>(bytes.size(), 0xFFFFFFFFu)),
                        base)
                  : loader.LoadASCIIFromString(model.get(), &err, &warn, bytes.data(),
                                               static_cast<unsigned int>(bytes.size()), base);
  } catch (const std::exception& e) {
    err = e.what();
  }
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    for (char& c : err)
      if (c == '\n') c = ';';
    return InvalidInput(name + ": " + (err.empty() ? std::string("not a valid glTF 2.0 document") : err) +
                        ": check the file with the Khronos glTF validator, and that the files it "
                        "references are next to it");
  }
  a.referenced_files = ctx.files;
  for (std::size_t i = 0; i < model->buffers.size(); ++i) a.buffers.push_back(model->buffers[i].data);
  for (std::size_t i = 0; i < model->images.size(); ++i) {
    const tg::Image& im = model->images[i];
    if (im.image.empty())
      return InvalidInput(name + ": images[" + std::to_string(i) + "]" +
                          (im.uri.empty() ? std::string() : " ('" + im.uri.substr(0, 200) + "')") +
                          ": its bytes cannot be found: put the file next to the document or "
                          "embed the image");
    a.images.emplace_back(im.image.begin(), im.image.end());
    a.image_mime.push_back(SniffMime(a.images.back(), im.mimeType, im.uri));
  }
  for (std::size_t mi = 0; mi < model->meshes.size(); ++mi) {
    std::vector<GltfPrimitive> prims;
    for (std::size_t pi = 0; pi < model->meshes[mi].primitives.size(); ++pi) {
      Result<GltfPrimitive> p = DecodePrimitive(*model, int(mi), int(pi), limits);
      if (!p.ok()) return InvalidInput(name + ": " + p.status().message());
      prims.push_back(std::move(*p));
    }
    a.meshes.push_back(std::move(prims));
  }
  if (Status s = CollectInstances(a, *model); !s.ok()) return s;
  if (Status s = ReadGltfAnimation(*model, &a, limits); !s.ok()) return s;
  a.model = std::move(model);
  return a;
}

Result<GltfAsset> ReadGltfFile(const fs::path& path, const ReadOptions& limits) {
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  return ReadGltf(*bytes, path.string(), path.parent_path(), limits);
}

Result<std::vector<fs::path>> GltfReferencedFiles(const fs::path& path) {
  Result<std::string> bytes = ReadFileBytes(path);
  if (!bytes.ok()) return bytes.status();
  bool binary = false;
  Result<std::string_view> text = JsonText(*bytes, path.string(), &binary);
  if (!text.ok()) return text.status();
  Result<ordered_json> j = ParseJson(*text, path.string());
  if (!j.ok()) return j.status();
  std::vector<fs::path> out;
  for (const char* kind : {"buffers", "images"}) {
    auto it = j->find(kind);
    if (it == j->end() || !it->is_array()) continue;
    for (const auto& e : *it) {
      if (!e.is_object() || !e.contains("uri") || !e["uri"].is_string()) continue;
      const std::string uri = e["uri"].get<std::string>();
      if (uri.rfind("data:", 0) == 0) continue;
      std::string decoded;
      for (std::size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(static_cast<unsigned char>(uri[i + 1])) &&
            std::isxdigit(static_cast<unsigned char>(uri[i + 2]))) {
          decoded += static_cast<char>(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
          i += 2;
        } else {
          decoded += uri[i];
        }
      }
      out.push_back((path.parent_path() / decoded).lexically_normal());
    }
  }
  return out;
}

}  // namespace st
