#pragma once
// A baked keyframe's analysis reproduced from the file alone (issue 9 `verify`, issue 23's
// never-worse test): the baked mesh (positions and normals as stored, float → double; the
// `_GAUSS_SMOOTH` attribute as each vertex's K for the segmentation, with the flat class
// restored: K = 0 exactly (flat faces of CAD parts) decodes to the quantization grid's point
// nearest 0, up to half a step away — far above the segmentation's flatness tolerance — so
// when that grid point holds a point mass of vertices (≥ 8× each of the two bins on either side,
// from the file's `quantization_bits`) they are read as 0 again), the center eye of the
// keyframe's rig at the analysis size the file records, that eye's G-buffer (GL, lib/gbuffer),
// the segmentation with the stored parameters and rule, and the toon parameters the bake ran
// with (threshold, ratio range, aggressiveness, colours). One function so that every reader
// that re-measures a bake (verify's ratio check, tests) reanalyses it the same way.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "bake/baked_asset.h"
#include "core/status.h"
#include "gbuffer/gbuffer.h"
#include "mesh/mesh.h"
#include "segment/segmentation.h"
#include "toon/toon_params.h"
#include "view/camera.h"

namespace st {

struct KeyframeReanalysis {
  Mesh mesh;                             // baked positions (double) and triangles
  std::vector<Eigen::Vector3d> normals;  // baked normals, per vertex
  std::vector<double> gauss;             // `_GAUSS_SMOOTH`, per vertex
  EyeView eye;                           // center eye at the analysis aspect
  GBuffer g;                             // at analysis_width × analysis_height
  Segmentation seg;                      // stored parameters and rule
  ToonParams toon;                       // stored toon parameters
};

// Reanalyses keyframe `k` of `asset` seen through `rig`. Preconditions (the caller reports
// them in its own words): MissingAnalysisFields(asset.keyframes[k]) is empty and
// asset.gauss_smooth has one value per vertex. Errors: the G-buffer renderer's.
Result<KeyframeReanalysis> ReanalyzeBakedKeyframe(const BakedAsset& asset, std::size_t k,
                                                  const StereoRig& rig);

}  // namespace st
