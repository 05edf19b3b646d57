// glTF animations, skins and morph targets → lib/anim records (read_gltf_animation.h).
#include "gltf/read_gltf_animation.h"

#include <algorithm>
#include <climits>

#include "anim/pose_vertices.h"
#include "anim/sample_animation.h"
#include "gltf/decode_gltf_accessor.h"
#include "gltf/tiny_gltf_ns.h"

namespace st {
namespace {

namespace tg = st_tinygltf;

std::string Idx(const char* kind, std::size_t i) {
  return std::string(kind) + "[" + std::to_string(i) + "]";
}

Result<GltfAttribute> Decode(const tg::Model& m, int accessor, const std::string& what,
                             const ReadOptions& lim, int components) {
  Result<GltfAttribute> a = DecodeGltfAccessor(m, accessor, what, lim.max_vertices);
  if (!a.ok()) return a.status();
  if (components > 0 && a->components != components)
    return InvalidInput(what + ": accessors[" + std::to_string(accessor) + "] has " +
                        std::to_string(a->components) + " components, expected " +
                        std::to_string(components));
  return a;
}

// Morph-target count of the mesh a node instances (0 when none).
int TargetCount(const GltfAsset& a, int node) {
  const int mesh = a.nodes[static_cast<std::size_t>(node)].mesh;
  if (mesh < 0) return 0;
  int n = 0;
  for (const GltfPrimitive& p : a.meshes[static_cast<std::size_t>(mesh)])
    n = std::max(n, static_cast<int>(p.targets.size()));
  return n;
}

Result<anim::Animation> ReadAnimation(const tg::Model& m, const GltfAsset& a, std::size_t ai,
                                      const ReadOptions& lim) {
  const tg::Animation& src = m.animations[ai];
  const std::string w = a.name + ": " + Idx("animations", ai);
  anim::Animation out;
  out.name = src.name;
  // A sampler's path (and so its width) comes from the channels that use it.
  std::vector<int> width(src.samplers.size(), 0);
  std::vector<anim::Path> path(src.samplers.size(), anim::Path::kTranslation);
  for (std::size_t ci = 0; ci < src.channels.size(); ++ci) {
    const tg::AnimationChannel& c = src.channels[ci];
    const std::string wc = w + "." + Idx("channels", ci);
    if (c.target_node < 0) continue;  // no target: ignored (glTF 2.0 §3.11)
    if (c.target_node >= static_cast<int>(a.nodes.size()))
      return InvalidInput(wc + ": target node " + std::to_string(c.target_node) +
                          " does not exist");
    if (c.sampler < 0 || c.sampler >= static_cast<int>(src.samplers.size()))
      return InvalidInput(wc + ": sampler " + std::to_string(c.sampler) + " does not exist");
    anim::Channel ch;
    ch.node = c.target_node;
    ch.sampler = c.sampler;
    int wdt = 3;
    if (c.target_path == "translation") {
      ch.path = anim::Path::kTranslation;
    } else if (c.target_path == "rotation") {
      ch.path = anim::Path::kRotation;
      wdt = 4;
    } else if (c.target_path == "scale") {
      ch.path = anim::Path::kScale;
    } else if (c.target_path == "weights") {
      ch.path = anim::Path::kWeights;
      wdt = TargetCount(a, c.target_node);
      if (wdt == 0)
        return InvalidInput(wc + ": animates the morph weights of node " +
                            std::to_string(c.target_node) +
                            ", whose mesh has no morph targets: remove the channel");
    } else {
      continue;  // "pointer" and other extension paths: not ours to apply
    }
    const std::size_t s = static_cast<std::size_t>(c.sampler);
    if (width[s] != 0 && (width[s] != wdt || path[s] != ch.path))
      return InvalidInput(wc + ": sampler " + std::to_string(c.sampler) +
                          " is used for two different paths: give each its own sampler");
    width[s] = wdt;
    path[s] = ch.path;
    out.channels.push_back(ch);
  }
  for (std::size_t si = 0; si < src.samplers.size(); ++si) {
    const tg::AnimationSampler& s = src.samplers[si];
    const std::string ws = w + "." + Idx("samplers", si);
    anim::Sampler smp;
    smp.width = width[si] > 0 ? width[si] : 3;
    if (s.interpolation == "LINEAR") {
      smp.interpolation = anim::Interpolation::kLinear;
    } else if (s.interpolation == "STEP") {
      smp.interpolation = anim::Interpolation::kStep;
    } else if (s.interpolation == "CUBICSPLINE") {
      smp.interpolation = anim::Interpolation::kCubicSpline;
    } else {
      return InvalidInput(ws + ": interpolation '" + s.interpolation +
                          "' is not LINEAR, STEP or CUBICSPLINE");
    }
    if (width[si] > 0) {  // samplers no channel uses are not decoded
      Result<GltfAttribute> in = Decode(m, s.input, ws + ".input", lim, 1);
      if (!in.ok()) return in.status();
      Result<GltfAttribute> v = Decode(m, s.output, ws + ".output", lim, 0);
      if (!v.ok()) return v.status();
      smp.times = std::move(in->values);
      smp.values = std::move(v->values);
    }
    out.samplers.push_back(std::move(smp));
  }
  // Only samplers a channel uses are decoded and checked (unused ones stay empty).
  if (Status st = anim::ValidateAnimation(out, static_cast<int>(a.nodes.size()), w); !st.ok())
    return st;
  return out;
}

Result<anim::Skin> ReadSkin(const tg::Model& m, const GltfAsset& a, std::size_t si,
                            const ReadOptions& lim) {
  const tg::Skin& src = m.skins[si];
  const std::string w = a.name + ": " + Idx("skins", si);
  anim::Skin out;
  if (src.joints.empty()) return InvalidInput(w + ": has no joints");
  for (int j : src.joints)
    if (j < 0 || j >= static_cast<int>(a.nodes.size()))
      return InvalidInput(w + ".joints: node " + std::to_string(j) + " does not exist");
  if (src.skeleton < -1 || src.skeleton >= static_cast<int>(a.nodes.size()))
    return InvalidInput(w + ".skeleton: node " + std::to_string(src.skeleton) +
                        " does not exist");
  out.joints = src.joints;
  if (src.inverseBindMatrices >= 0) {
    Result<GltfAttribute> ibm = Decode(m, src.inverseBindMatrices, w + ".inverseBindMatrices", lim, 16);
    if (!ibm.ok()) return ibm.status();
    if (ibm->values.size() != 16 * out.joints.size())
      return InvalidInput(w + ".inverseBindMatrices: " + std::to_string(ibm->values.size() / 16) +
                          " matrices for " + std::to_string(out.joints.size()) + " joints");
    for (std::size_t j = 0; j < out.joints.size(); ++j) {
      Eigen::Matrix4d mat;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) mat(r, c) = ibm->values[16 * j + 4 * c + r];
      if (!mat.allFinite())
        return InvalidInput(w + ".inverseBindMatrices[" + std::to_string(j) + "] is not finite");
      out.inverse_bind.push_back(mat);
    }
  } else {
    out.inverse_bind.assign(out.joints.size(), Eigen::Matrix4d::Identity());
  }
  return out;
}

// JOINTS_0.., WEIGHTS_0.. of a decoded primitive, flattened (4 influences per set).
Result<anim::SkinInfluences> Influences(const GltfPrimitive& p, const std::string& w) {
  anim::SkinInfluences inf;
  int sets = 0;
  while (p.attributes.count("JOINTS_" + std::to_string(sets)) &&
         p.attributes.count("WEIGHTS_" + std::to_string(sets)))
    ++sets;
  if (sets == 0) return inf;
  inf.per_vertex = 4 * sets;
  inf.joints.resize(p.vertex_count * inf.per_vertex);
  inf.weights.resize(p.vertex_count * inf.per_vertex);
  for (int s = 0; s < sets; ++s) {
    const GltfAttribute& j = p.attributes.at("JOINTS_" + std::to_string(s));
    const GltfAttribute& wt = p.attributes.at("WEIGHTS_" + std::to_string(s));
    if (j.components != 4 || wt.components != 4)
      return InvalidInput(w + ": JOINTS_" + std::to_string(s) + " and WEIGHTS_" +
                          std::to_string(s) + " must be VEC4");
    for (std::size_t v = 0; v < p.vertex_count; ++v)
      for (int c = 0; c < 4; ++c) {
        const float jv = j.values[4 * v + c];
        inf.joints[v * inf.per_vertex + 4 * s + c] =
            jv >= 0 && jv < float(INT_MAX) ? static_cast<int>(jv) : -1;
        inf.weights[v * inf.per_vertex + 4 * s + c] = wt.values[4 * v + c];
      }
  }
  return inf;
}

Result<std::vector<Eigen::Vector3f>> Delta(const tg::Model& m, int accessor, std::size_t count,
                                           const std::string& w, const ReadOptions& lim) {
  Result<GltfAttribute> d = Decode(m, accessor, w, lim, 3);
  if (!d.ok()) return d.status();
  if (d->values.size() != 3 * count)
    return InvalidInput(w + ": " + std::to_string(d->values.size() / 3) +
                        " deltas but the primitive has " + std::to_string(count) + " vertices");
  std::vector<Eigen::Vector3f> out(count);
  for (std::size_t v = 0; v < count; ++v) {
    out[v] = {d->values[3 * v], d->values[3 * v + 1], d->values[3 * v + 2]};
    if (!out[v].allFinite()) return InvalidInput(w + ": vertex " + std::to_string(v) + " is not finite");
  }
  return out;
}

}  // namespace

Status ReadGltfAnimation(const tg::Model& m, GltfAsset* a, const ReadOptions& lim) {
  for (std::size_t si = 0; si < m.skins.size(); ++si) {
    Result<anim::Skin> s = ReadSkin(m, *a, si, lim);
    if (!s.ok()) return s.status();
    a->skins.push_back(std::move(*s));
  }
  for (std::size_t i = 0; i < a->nodes.size(); ++i) {
    const int skin = a->nodes[i].skin;
    if (skin < -1 || skin >= static_cast<int>(a->skins.size()))
      return InvalidInput(a->name + ": " + Idx("nodes", i) + ": skin " + std::to_string(skin) +
                          " does not exist");
  }
  for (std::size_t mi = 0; mi < a->meshes.size(); ++mi) {
    a->mesh_weights.push_back(m.meshes[mi].weights);
    // The smallest joint count of the skins this mesh is instanced with (INT_MAX: none).
    int joint_count = INT_MAX;
    for (const anim::Node& n : a->nodes)
      if (n.mesh == static_cast<int>(mi) && n.skin >= 0)
        joint_count = std::min(joint_count, static_cast<int>(a->skins[n.skin].joints.size()));
    for (GltfPrimitive& p : a->meshes[mi]) {
      if (!p.analysed) continue;
      const std::string w = a->name + ": meshes[" + std::to_string(mi) + "].primitives[" +
                            std::to_string(p.index) + "]";
      if (joint_count != INT_MAX) {
        Result<anim::SkinInfluences> inf = Influences(p, w);
        if (!inf.ok()) return inf.status();
        if (inf->per_vertex > 0) {
          Result<int> off = anim::NormalizeInfluences(&*inf, joint_count, p.vertex_count, w);
          if (!off.ok()) return off.status();
          if (*off > 0)
            a->notes.push_back(w + ": skin weights of " + std::to_string(*off) +
                               " vertices did not sum to 1 (off by > 0.001): normalised");
          p.influences = std::move(*inf);
        }
      }
      for (std::size_t t = 0; t < p.targets.size(); ++t) {
        std::vector<Eigen::Vector3f> dp, dn;
        const std::string wt = w + ".targets[" + std::to_string(t) + "]";
        if (p.draco && !p.targets[t].empty())
          return InvalidInput(wt + ": morph targets on a KHR_draco_mesh_compression primitive "
                                   "are not supported: export the mesh without Draco");
        for (const char* attr : {"POSITION", "NORMAL"}) {
          auto it = p.targets[t].find(attr);
          if (it == p.targets[t].end()) continue;
          Result<std::vector<Eigen::Vector3f>> d =
              Delta(m, it->second, p.vertex_count, wt + "." + attr, lim);
          if (!d.ok()) return d.status();
          (std::string(attr) == "POSITION" ? dp : dn) = std::move(*d);
        }
        p.morph.position.push_back(std::move(dp));
        p.morph.normal.push_back(std::move(dn));
      }
    }
  }
  for (std::size_t ai = 0; ai < m.animations.size(); ++ai) {
    Result<anim::Animation> an = ReadAnimation(m, *a, ai, lim);
    if (!an.ok()) return an.status();
    a->animations.push_back(std::move(*an));
  }
  return Status::Ok();
}

Result<int> ResolveAnimation(const GltfAsset& a, const std::string& name, int index,
                             const std::string& where) {
  const int n = static_cast<int>(a.animations.size());
  std::string have;
  for (int i = 0; i < n; ++i)
    have += (i ? ", " : "") + std::to_string(i) +
            (a.animations[i].name.empty() ? "" : " '" + a.animations[i].name + "'");
  const std::string listing =
      n == 0 ? a.name + " has no animations" : a.name + " has " + std::to_string(n) + ": " + have;
  if (!name.empty()) {
    for (int i = 0; i < n; ++i)
      if (a.animations[i].name == name) return i;
    return InvalidInput(where + ": no animation named '" + name + "' (" + listing +
                        "): use one of these names or indices");
  }
  if (index < 0 || index >= n)
    return InvalidInput(where + ": animation " + std::to_string(index) + " does not exist (" +
                        listing + "): use one of these indices or names");
  return index;
}

}  // namespace st
