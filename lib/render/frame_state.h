#pragma once
// What one rendered frame needs, taken from a baked file at a keyframe or at any time in
// between (keyframe interpolation, docs/rendering.md — a game runtime implements the same
// rule; the web viewer does too). Plain data, no GL.
//
// Interpolation between keyframes k and k+1 at weight w = (t − t_k)/(t_{k+1} − t_k):
// - camera, an orbit about the target: target lerp; orientation slerp of the two look-at
//   rotations; eye–target distance lerp; eye = target − forward · distance; fov, ipd,
//   convergence lerp;
// - light: in each keyframe's camera frame, c_k = R_k (light_k − eye_k), lerp of c_k, back to
//   world with the interpolated camera (so a light that follows the camera stays put);
// - per-vertex shading offsets and ridge thresholds: (1 − w)·a_k + w·a_{k+1};
// - toon threshold, colours, aggressiveness, ratio range: lerp;
// - strokes, contours and borders: those of the nearer keyframe (w < 0.5: k), since lines
//   cannot be blended (runtime ridges, computed for the interpolated view, are the
//   alternative).
// Outside the keyframe range the first or last keyframe is used (clamped). At a keyframe's
// own time the result equals that keyframe exactly.

#include <Eigen/Core>
#include <vector>

#include "bake/baked_asset.h"

namespace st {

struct FrameState {
  double time = 0;
  BakedCamera camera;
  double ipd = 0;
  double convergence = 1;
  double toon_threshold = 0.5;
  Eigen::Vector3d bright_color = Eigen::Vector3d::Ones();
  Eigen::Vector3d dark_color = Eigen::Vector3d::Constant(0.35);
  Eigen::Vector3d light = Eigen::Vector3d::Zero();
  Eigen::Vector3d light_initial = Eigen::Vector3d::Zero();
  double aggressiveness = 0.5;
  std::vector<float> shading_offset;        // per vertex (empty: none)
  std::vector<float> ridge_threshold;       // per vertex (empty: none)
  const BakedPolylines* strokes = nullptr;  // point into the asset
  const BakedPolylines* contours = nullptr;
  const BakedPolylines* borders = nullptr;
  int nearest_keyframe = 0;
  // The animation whose pose the frame shows (issue 22, gltf/pose_baked_file.h): the nearest
  // keyframe's, at `time`; -1: the rest pose.
  int animation = -1;
};

// Precondition: 0 <= k < asset.keyframes.size().
FrameState FrameAtKeyframe(const BakedAsset& asset, std::size_t k);
// Precondition: the asset has at least one keyframe; times strictly increasing.
FrameState FrameAtTime(const BakedAsset& asset, double time);

// World → camera rotation of a look-at camera: rows right, up, backward (−forward).
Eigen::Matrix3d LookAtRotation(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                               const Eigen::Vector3d& up);

}  // namespace st
