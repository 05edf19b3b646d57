#pragma once
// Test asset of issue 22: Spot (tests' repository copy, public domain) as a skinned glTF.
// Two joints: joint 0 the body (root, at the origin), joint 1 the head, a child of the body
// at the neck pivot. Spot faces −Z (head and horns at z < −0.3, rump and tail at +Z). Skin
// weights: the head's weight is a smoothstep of −z over the neck (z from −0.15 to −0.35),
// the body's 1 − that. One animation "Nod": the head joint rotates about
// +X by NodAngle(t) — keys 0, 0.5, 1 s with angles 0, kNodDeg, 0 (LINEAR, i.e. slerp).
// Written with GlbBuilder; the test knows the pose in closed form (HeadRotation).

#include <Eigen/Geometry>
#include <filesystem>
#include <vector>

namespace st::test {

inline constexpr double kNodDeg = 30.0;
inline const Eigen::Vector3d kNeckPivot(0.0, 0.45, -0.25);

struct SkinnedSpotOptions {
  double weight_scale = 1.0;      // scales every weight (≠ 1: weights that do not sum to 1)
  bool cycle = false;             // head joint lists the body as its child (a cycle)
  bool normals = false;           // write NORMAL (area-weighted) as well
  bool rigid = false;             // the same mesh without skin, joints, weights or animation
  double nod_deg = kNodDeg;       // the head's angle at the 0.5 s key (HeadRotation: kNodDeg)
};

// The angle (degrees) of the head at time t (clamped to [0, 1]).
double NodAngle(double t);
// World transform of head vertices at t: rotation about X by NodAngle(t) around the pivot.
Eigen::Affine3d HeadRotation(double t);
// Head weight of a rest position.
double HeadWeight(const Eigen::Vector3d& p);

// Writes the asset; returns the rest positions in vertex order.
std::vector<Eigen::Vector3d> WriteSkinnedSpot(const std::filesystem::path& path,
                                              const SkinnedSpotOptions& options = {});

}  // namespace st::test
