#include "skinned_spot.h"

#include <algorithm>
#include <cmath>

#include "../gltf/gltf_test_util.h"
#include "mesh/read_mesh.h"
#include "support/test_util.h"

namespace st::test {

double NodAngle(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t <= 0.5 ? kNodDeg * t / 0.5 : kNodDeg * (1.0 - t) / 0.5;
}

Eigen::Affine3d HeadRotation(double t) {
  const double a = NodAngle(t) * M_PI / 180.0;
  return Eigen::Translation3d(kNeckPivot) * Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()) *
         Eigen::Translation3d(-kNeckPivot);
}

double HeadWeight(const Eigen::Vector3d& p) {
  const double u = std::clamp((-0.15 - p.z()) / 0.2, 0.0, 1.0);
  return u * u * (3 - 2 * u);
}

std::vector<Eigen::Vector3d> WriteSkinnedSpot(const std::filesystem::path& path,
                                              const SkinnedSpotOptions& o) {
  Result<Mesh> spot = ReadMesh(SharedMeshPath("spot.obj"));
  if (!spot.ok()) return {};
  const Mesh& m = *spot;
  std::vector<float> pos, nrm, weights;
  std::vector<std::uint16_t> joints;
  std::vector<std::uint32_t> idx;
  std::vector<Eigen::Vector3d> n(m.vertex_count(), Eigen::Vector3d::Zero());
  for (const Tri& t : m.triangles) {
    const Eigen::Vector3d fn = (m.positions[t[1]] - m.positions[t[0]])
                                   .cross(m.positions[t[2]] - m.positions[t[0]]);
    for (int c = 0; c < 3; ++c) {
      n[t[c]] += fn;
      idx.push_back(t[c]);
    }
  }
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    const Eigen::Vector3d& p = m.positions[v];
    for (int c = 0; c < 3; ++c) pos.push_back(static_cast<float>(p[c]));
    const Eigen::Vector3d nn = n[v].normalized();
    for (int c = 0; c < 3; ++c) nrm.push_back(static_cast<float>(nn[c]));
    const double h = HeadWeight(p);
    joints.insert(joints.end(), {0, 1, 0, 0});
    weights.insert(weights.end(), {static_cast<float>(o.weight_scale * (1 - h)),
                                   static_cast<float>(o.weight_scale * h), 0.f, 0.f});
  }
  GlbBuilder b;
  nlohmann::ordered_json attrs = {{"POSITION", b.Floats(pos, "VEC3", true)}};
  if (o.normals) attrs["NORMAL"] = b.Floats(nrm, "VEC3");
  using J = nlohmann::ordered_json;
  if (o.rigid) {  // the static twin: same vertices, normals and triangles (bench_anim)
    J prim = J::object({{"attributes", attrs}, {"indices", b.Indices(idx)}});
    b.j["meshes"] = J::array({J::object({{"primitives", J::array({prim})}})});
    b.j["nodes"] = J::array({J::object({{"name", "spot"}, {"mesh", 0}})});
    b.j["scenes"] = J::array({J::object({{"nodes", J::array({0})}})});
    b.j["scene"] = 0;
    b.Write(path);
    return m.positions;
  }
  attrs["JOINTS_0"] = b.Accessor(joints.data(), joints.size() * 2, 5123, m.vertex_count(), "VEC4");
  attrs["WEIGHTS_0"] = b.Floats(weights, "VEC4");
  const int ind = b.Indices(idx);
  J prim = J::object({{"attributes", attrs}, {"indices", ind}});
  b.j["meshes"] = J::array({J::object({{"primitives", J::array({prim})}})});
  // Inverse bind matrices: body at the origin (identity), head at the pivot.
  std::vector<float> ibm(32, 0.f);
  for (int i = 0; i < 4; ++i) ibm[5 * i] = ibm[16 + 5 * i] = 1.f;
  for (int c = 0; c < 3; ++c) ibm[16 + 12 + c] = static_cast<float>(-kNeckPivot[c]);
  const int ibm_acc = b.Accessor(ibm.data(), ibm.size() * 4, 5126, 2, "MAT4");
  b.j["skins"] = J::array({J::object(
      {{"joints", J::array({1, 2})}, {"inverseBindMatrices", ibm_acc}, {"skeleton", 1}})});
  J head = J::object({{"name", "head"},
                      {"translation", J::array({kNeckPivot.x(), kNeckPivot.y(), kNeckPivot.z()})}});
  if (o.cycle) head["children"] = J::array({1});
  b.j["nodes"] = J::array({J::object({{"name", "spot"}, {"mesh", 0}, {"skin", 0}}),
                           J::object({{"name", "body"}, {"children", J::array({2})}}), head});
  b.j["scenes"] = J::array({J::object({{"nodes", o.cycle ? J::array({0}) : J::array({0, 1})}})});
  b.j["scene"] = 0;
  const std::vector<float> times = {0.f, 0.5f, 1.f};
  std::vector<float> rot(12, 0.f);  // x, y, z, w per key: a rotation about +X
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double a = NodAngle(times[k]) * (o.nod_deg / kNodDeg) * M_PI / 180.0;
    rot[4 * k] = static_cast<float>(std::sin(a / 2));
    rot[4 * k + 3] = static_cast<float>(std::cos(a / 2));
  }
  const int in = b.Floats(times, "SCALAR", true), out = b.Floats(rot, "VEC4");
  J sampler = J::object({{"input", in}, {"output", out}, {"interpolation", "LINEAR"}});
  J channel = J::object(
      {{"sampler", 0}, {"target", J::object({{"node", 2}, {"path", "rotation"}})}});
  b.j["animations"] = J::array({J::object({{"name", "Nod"},
                                           {"samplers", J::array({sampler})},
                                           {"channels", J::array({channel})}})});
  b.Write(path);
  return m.positions;
}

}  // namespace st::test
