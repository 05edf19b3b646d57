#include "gltf/gltf_scene_mesh.h"

#include "gltf/gltf_albedo.h"
#include "gltf/gltf_from_obj.h"
#include "gltf/read_gltf.h"

namespace st {
namespace {

// The albedo of a glTF input for its analysed mesh (gltf_albedo.h), null when it has none.
Status AttachAlbedo(LoadedInput& in, const std::vector<Tri>& scene) {
  Result<SurfaceAlbedo> a = BuildSceneAlbedo(*in.gltf, in.ranges, scene);
  if (!a.ok()) return a.status();
  if (!a->empty())
    in.albedo = std::make_shared<const SurfaceAlbedo>(AlbedoForLoadedMesh(*a, scene, in.loaded));
  return {};
}

}  // namespace

Result<SceneMesh> BuildSceneMesh(const GltfAsset& a, const ReadOptions& limits) {
  SceneMesh s;
  std::uint64_t nv = 0, nt = 0;
  bool all_normals = true;
  for (std::size_t i = 0; i < a.instances.size(); ++i)
    for (const GltfPrimitive& p : a.meshes[a.instances[i].mesh]) {
      if (!p.analysed) continue;
      nv += p.vertex_count;
      nt += p.triangles.size();
      all_normals = all_normals && p.attributes.count("NORMAL");
    }
  if (nt == 0)
    return InvalidInput(a.name + ": the default scene has no triangle primitives to analyse "
                        "(points and lines are carried through but not analysed)");
  if (nv > limits.max_vertices || nt > limits.max_faces || nv > 0xFFFFFFF0u)
    return InvalidInput(a.name + ": the scene's instances hold " + std::to_string(nv) +
                        " vertices and " + std::to_string(nt) +
                        " triangles: above the reader's budget (--max-triangles)");
  s.mesh.positions.reserve(nv);
  if (all_normals) s.mesh.normals.reserve(nv);
  s.mesh.triangles.reserve(nt);
  for (std::size_t i = 0; i < a.instances.size(); ++i) {
    const Eigen::Matrix4d& w = a.instances[i].world;
    const Eigen::Matrix3d l = w.topLeftCorner<3, 3>();
    const Eigen::Matrix3d nm = l.inverse().transpose();
    const bool flip = l.determinant() < 0;
    for (const GltfPrimitive& p : a.meshes[a.instances[i].mesh]) {
      if (!p.analysed) continue;
      ScenePrimitiveRange r;
      r.instance = static_cast<int>(i);
      r.mesh = p.mesh;
      r.primitive = p.index;
      r.first_vertex = static_cast<std::uint32_t>(s.mesh.positions.size());
      r.vertex_count = static_cast<std::uint32_t>(p.vertex_count);
      r.first_triangle = static_cast<std::uint32_t>(s.mesh.triangles.size());
      r.triangle_count = static_cast<std::uint32_t>(p.triangles.size());
      const std::vector<float>& pos = p.attributes.at("POSITION").values;
      for (std::size_t v = 0; v < p.vertex_count; ++v) {
        const Eigen::Vector4d q(pos[3 * v], pos[3 * v + 1], pos[3 * v + 2], 1.0);
        s.mesh.positions.push_back((w * q).head<3>());
      }
      if (all_normals) {
        const std::vector<float>& nrm = p.attributes.at("NORMAL").values;
        for (std::size_t v = 0; v < p.vertex_count; ++v) {
          Eigen::Vector3d n = nm * Eigen::Vector3d(nrm[3 * v], nrm[3 * v + 1], nrm[3 * v + 2]);
          const double len = n.norm();
          s.mesh.normals.push_back(len > 0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::Zero());
        }
      }
      for (std::size_t t = 0; t < p.triangles.size(); ++t) {
        Tri tri = p.triangles[t];
        if (flip) std::swap(tri[1], tri[2]);
        for (auto& v : tri) v += r.first_vertex;
        s.mesh.triangles.push_back(tri);
        s.mesh.triangle_source.push_back(static_cast<std::uint32_t>(t));
      }
      s.ranges.push_back(r);
    }
  }
  return s;
}

const ScenePrimitiveRange* PrimaryRange(const std::vector<ScenePrimitiveRange>& ranges, int mesh,
                                        int primitive) {
  for (const ScenePrimitiveRange& r : ranges)
    if (r.mesh == mesh && r.primitive == primitive) return &r;
  return nullptr;
}

Result<LoadedInput> LoadInput(const std::filesystem::path& path, const LoadOptions& options) {
  LoadedInput in;
  if (!IsGltfPath(path)) {
    ReadInfo info;
    ObjTexCoords uv;  // an OBJ's vt and material names, from the same read
    Result<Mesh> read = ReadMesh(path, options.read, &info, &uv);
    if (!read.ok()) return read.status();
    // OBJ with vt and a material: carried as a one-primitive glTF (gltf_from_obj.h).
    if (info.format == MeshFormat::kObj) {
      std::string note;
      Result<std::shared_ptr<const GltfAsset>> g = GltfFromObj(path, *read, uv, &note);
      if (!g.ok()) return g.status();
      if (!note.empty()) info.notes.push_back(note);
      in.gltf = *g;
      if (in.gltf)
        in.ranges.push_back({0, 0, 0, 0, static_cast<std::uint32_t>(read->vertex_count()), 0,
                             static_cast<std::uint32_t>(read->triangle_count())});
    }
    const std::vector<Tri> scene = in.gltf ? read->triangles : std::vector<Tri>{};
    Result<LoadedMesh> m = PrepareLoadedMesh(std::move(*read), std::move(info), path.string(), options);
    if (!m.ok()) return m.status();
    in.loaded = std::move(*m);
    if (in.gltf)
      if (Status st = AttachAlbedo(in, scene); !st.ok()) return st;
    return in;
  }
  Result<GltfAsset> a = ReadGltfFile(path, options.read);
  if (!a.ok()) return a.status();
  Result<SceneMesh> s = BuildSceneMesh(*a, options.read);
  if (!s.ok()) return s.status();
  ReadInfo info;
  info.format = MeshFormat::kUnknown;
  info.normals_from_file = s->mesh.has_normals();
  // A zero-length file normal: computed instead (as the mesh readers do).
  for (const auto& n : s->mesh.normals)
    if (n.squaredNorm() == 0) {
      s->mesh.normals.clear();
      info.normals_from_file = false;
      info.notes.push_back("file normals ignored: a zero-length NORMAL; normals are computed");
      break;
    }
  const std::vector<Tri> scene = s->mesh.triangles;
  Result<LoadedMesh> m = PrepareLoadedMesh(std::move(s->mesh), std::move(info), path.string(), options);
  if (!m.ok()) return m.status();
  in.loaded = std::move(*m);
  in.ranges = std::move(s->ranges);
  in.gltf = std::make_shared<const GltfAsset>(std::move(*a));
  if (Status st = AttachAlbedo(in, scene); !st.ok()) return st;
  return in;
}

}  // namespace st
